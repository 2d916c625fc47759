/*
 * ansmc_ctrl.h: the firmware's control loop of a 3-RRR robot (the paper's Table I by default; the
 * robot of gen/ansmc_robot.h, ANSMC_FN): the paper's reference circle feeding the generated
 * controller component (generated/<robot>/<real>/ansmc_ctrl_<ctrl>.h).
 *
 * One controller is compiled in, chosen with -DANSMC_CTRL_SMC, -DANSMC_CTRL_ANSMC_PID or
 * -DANSMC_CTRL_ANSMC_ITSM (default), in the precision of the generated headers on the
 * include path (generated/<robot>/float or .../double, and gen/float or gen/double).
 *
 * Use: ansmc_ctrl_init() once with the measured joint angles, then ansmc_ctrl_step() from the
 * timer interrupt at the scenario's rate (1 kHz, ANSMC_SCN_H): the reference at the current
 * sample (ansmc_ctrl_reference), then the component's step (ansmc_ctrl_control): checks, FK,
 * model, law, saturation. The context is static (no heap). Not reentrant: one context only.
 */
#ifndef ANSMC_CTRL_H
#define ANSMC_CTRL_H

#include <stdint.h>

#include "ansmc_ctrl_smc.h" /* the ANSMC_CTRL_ fault codes, shared by every component */
#include "ansmc_model.h"
#include "ansmc_robot.h" /* ANSMC_FN(name): the robot's C symbols; ANSMC_ROBOT_REAL */

#ifdef __cplusplus
extern "C" {
#endif

/* The real type of this build: float or double, as the generated code. */
typedef ANSMC_ROBOT_REAL ansmc_real;

/* Newton FK steps per sample from the previous sample's pose (1 at 1 kHz: see README.md). */
#ifndef ANSMC_CTRL_FK_STEPS
#define ANSMC_CTRL_FK_STEPS 1
#endif

/* Read-only view of the loop's signals after the last step, for telemetry. */
typedef struct {
    uint32_t tick;            /* samples since ansmc_ctrl_init() */
    int fault;                /* the component's ANSMC_CTRL_OK or ANSMC_CTRL_FAULT_ (latched) */
    ansmc_real fk_correction; /* size of the last Newton correction of the pose, m: at cold
                                 start its convergence, then about the motion per sample */
    ansmc_real X[3];          /* platform pose estimate (x, y, phi), m, m, rad */
    ansmc_real theta_d[3];    /* reference joint angles, rad */
    ansmc_real dtheta_d[3];   /* reference joint rates, rad/s */
    ansmc_real s[3];          /* sliding variable, rad/s */
    ansmc_real f_hat[3];      /* network estimate of the lumped uncertainty, N m */
    ansmc_real tau[3];        /* the torques returned, N m */
    int status;               /* the ANSMC_STATUS_ code of the generated function that rejected
                                 (ansmc_status_string() names it), else 0; latched */
} ansmc_ctrl_telemetry_t;

/* Name of the compiled-in controller ("smc", "ansmc_pid", "ansmc_itsm"). */
extern const char ansmc_ctrl_name[];

/*
 * Reset the loop: the component's defaults with the scenario's h and model scale, its cold-start
 * FK at theta_a (Newton from home until the correction is at rounding level), time 0. Returns
 * ANSMC_CTRL_OK or the component's fault (ANSMC_CTRL_FAULT_FK: Newton did not converge).
 */
int ansmc_ctrl_init(const ansmc_real theta_a[3]);

/* The reference theta_d, dtheta_d, ddtheta_d (rad, rad/s, rad/s^2) at the current sample. */
void ansmc_ctrl_reference(ansmc_real theta_d[3], ansmc_real dtheta_d[3], ansmc_real ddtheta_d[3]);

/*
 * The component's step at the current sample, the reference given: joint angles (rad) and rates
 * (rad/s) in, torques (N m) out; then the sample counter advances. Returns the (latched) fault.
 */
int ansmc_ctrl_control(const ansmc_real theta_a[3], const ansmc_real dtheta_a[3], const ansmc_real theta_d[3],
                       const ansmc_real dtheta_d[3], const ansmc_real ddtheta_d[3], ansmc_real tau[3]);

/* One control sample: ansmc_ctrl_reference() then ansmc_ctrl_control(). Returns the fault. */
int ansmc_ctrl_step(const ansmc_real theta_a[3], const ansmc_real dtheta_a[3], ansmc_real tau[3]);

/* The signals of the last step. */
const ansmc_ctrl_telemetry_t* ansmc_ctrl_telemetry(void);

#ifdef __cplusplus
}
#endif

#endif /* ANSMC_CTRL_H */
