/*
 * ansmc_ctrl.h: the fixed-rate control loop of a 3-RRR robot (Table I's by default), as firmware.
 *
 * One controller is compiled in, chosen with -DANSMC_CTRL_SMC, -DANSMC_CTRL_ANSMC_PID or
 * -DANSMC_CTRL_ANSMC_ITSM (default), in the precision of the generated headers on the
 * include path (generated/<robot>/float or .../double, and gen/float or gen/double); gen/ansmc_robot.h
 * names the robot's generated functions (ANSMC_FN).
 *
 * Use: call ansmc_ctrl_init() once with the measured joint angles, then ansmc_ctrl_step()
 * from the timer interrupt at the scenario's rate (1 kHz, ANSMC_SCN_H): it reads the joint
 * angles and rates, estimates the platform pose by a warm-started Newton FK, evaluates the
 * model M, C there, the reference at the current sample, the control law, and returns the
 * joint torques. All state is static (no heap); one step uses only the stack of its calls.
 * Not reentrant: call from one context only.
 */
#ifndef ANSMC_CTRL_H
#define ANSMC_CTRL_H

#include <stdint.h>

#include "ansmc_model.h"
#include "ansmc_robot.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The real type of this build: float or double, as the generated code. */
typedef ANSMC_ROBOT_REAL ansmc_real;

/* Newton FK steps per sample from the previous sample's pose (1 at 1 kHz: see README.md). */
#ifndef ANSMC_CTRL_FK_STEPS
#define ANSMC_CTRL_FK_STEPS 1
#endif

/* Fault codes (ansmc_ctrl_telemetry_t.fault); a faulted controller outputs zero torque. */
enum {
    ANSMC_CTRL_OK = 0,
    ANSMC_CTRL_FAULT_FK = 1,        /* cold-start FK did not converge */
    ANSMC_CTRL_FAULT_NONFINITE = 2, /* a torque or the pose estimate is not finite */
    ANSMC_CTRL_FAULT_MODEL = 3      /* a generated function returned a nonzero status
                                       (ansmc_ctrl_telemetry_t.status says which) */
};

/* Read-only view of the loop's signals after the last step, for telemetry. */
typedef struct {
    uint32_t tick;            /* samples since ansmc_ctrl_init() */
    int fault;                /* ANSMC_CTRL_OK or a fault code (latched) */
    ansmc_real fk_correction; /* size of the last Newton correction of the pose, m: at cold
                                 start its convergence, then about the motion per sample */
    ansmc_real X[3];          /* platform pose estimate (x, y, phi), m, m, rad */
    ansmc_real theta_d[3];    /* reference joint angles, rad */
    ansmc_real dtheta_d[3];   /* reference joint rates, rad/s */
    ansmc_real s[3];          /* sliding variable, rad/s */
    ansmc_real f_hat[3];      /* network estimate of the lumped uncertainty, N m */
    ansmc_real tau[3];        /* the torques returned, N m */
    int status;               /* the first nonzero ANSMC_STATUS_ code a generated function
                                 returned (ansmc_status_string() names it), else 0; latched */
} ansmc_ctrl_telemetry_t;

/* Name of the compiled-in controller ("smc", "ansmc_pid", "ansmc_itsm"). */
extern const char ansmc_ctrl_name[];

/*
 * Reset the loop: pose by a cold-start FK (Newton from home until the correction is at the
 * precision's rounding level), controller state xc(0), time 0. Returns ANSMC_CTRL_OK or
 * ANSMC_CTRL_FAULT_FK (Newton did not converge, or a step was rejected: telemetry .status).
 */
int ansmc_ctrl_init(const ansmc_real theta_a[3]);

/*
 * One control sample: joint angles (rad) and rates (rad/s) in, joint torques (N m) out.
 * Call at the rate 1 / ANSMC_SCN_H from the timer interrupt. Returns the (latched) fault:
 * ANSMC_CTRL_OK, or a fault code and zero torque. ANSMC_CTRL_FAULT_MODEL when a generated
 * function rejected its inputs or outputs (NaN or infinite angles or rates, a pose estimate
 * unreachable or near a singularity...): telemetry .status holds its ANSMC_STATUS_ code.
 */
int ansmc_ctrl_step(const ansmc_real theta_a[3], const ansmc_real dtheta_a[3], ansmc_real tau[3]);

/* The signals of the last step. */
const ansmc_ctrl_telemetry_t* ansmc_ctrl_telemetry(void);

#ifdef __cplusplus
}
#endif

#endif /* ANSMC_CTRL_H */
