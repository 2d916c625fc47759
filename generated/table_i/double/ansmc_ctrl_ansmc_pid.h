/*
 * ansmc_ctrl_ansmc_pid.h: GENERATED FILE, DO NOT EDIT. Regenerate with `ansmc codegen [--geometry FILE]`.
 * Generator: ansmc 0.1.0 (ansmc.codegen) with CasADi 3.8.2.
 * Geometry: table_i, content hash sha256:89efb69c02961a882752f55ed2bb795633bc090c90dc26741dd9eb134636d331.
 * Precision: double (casadi_real = double, casadi_int = int).
 *
 * The ansmc_pid controller component of table_i: see README.md (Controller component).
 */

#ifndef ANSMC_TABLE_I_ANSMC_PID_CTRL_H
#define ANSMC_TABLE_I_ANSMC_PID_CTRL_H

#include <stdint.h>

#include "ansmc_model.h"
#include "ansmc_ansmc_pid.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Controller state length (0 for smc: the arrays keep one unused element, C has no empty arrays). */
#define ANSMC_TABLE_I_ANSMC_PID_CTRL_NXC 27
#define ANSMC_TABLE_I_ANSMC_PID_CTRL_NXC_ALLOC 27
/* Length of the gains vector the law takes (the fields of ansmc_table_i_ansmc_pid_ctrl_gains_t, in order). */
#define ANSMC_TABLE_I_ANSMC_PID_CTRL_NGAINS 18
#define ANSMC_TABLE_I_ANSMC_PID_CTRL_NGAINS_ALLOC 18
/* Newton FK steps from params.X0 at the first step after init or reset (cold start), at most;
   also the largest params.fk_steps. Compile-time: it bounds a step. */
#define ANSMC_TABLE_I_ANSMC_PID_CTRL_FK_COLD_STEPS 20

#ifndef ANSMC_CTRL_FAULTS
#define ANSMC_CTRL_FAULTS
/* Why a component stopped: the step's return value and telemetry .fault. Latched: every later
   step outputs params.tau_safe and returns it, until reset() (FAULT_PARAMS: until init()). */
enum {
    ANSMC_CTRL_OK = 0,
    ANSMC_CTRL_FAULT_UNINITIALISED = 1, /* ctx not set up by init() */
    ANSMC_CTRL_FAULT_PARAMS = 2,        /* init() rejected the parameters (zero torque out) */
    ANSMC_CTRL_FAULT_MEASUREMENT = 3,   /* an angle or rate NaN, infinite or beyond its limit */
    ANSMC_CTRL_FAULT_REFERENCE = 4,     /* a reference value NaN, infinite or beyond its limit */
    ANSMC_CTRL_FAULT_FK = 5,            /* the pose estimate failed (cold start did not converge,
                                           or a Newton step gave a non-finite pose) */
    ANSMC_CTRL_FAULT_POSE = 6,          /* the model rejected the pose estimate (unreachable or near
                                           a singularity): telemetry .status says which */
    ANSMC_CTRL_FAULT_OUTPUT = 7         /* the law's torque or next state is not finite */
};
/* A constant string naming a fault. */
static inline const char* ansmc_ctrl_fault_string(int fault) {
    switch (fault) {
        case ANSMC_CTRL_OK: return "ok";
        case ANSMC_CTRL_FAULT_UNINITIALISED: return "context not initialised";
        case ANSMC_CTRL_FAULT_PARAMS: return "parameters rejected by init";
        case ANSMC_CTRL_FAULT_MEASUREMENT: return "measurement not finite or beyond its limit";
        case ANSMC_CTRL_FAULT_REFERENCE: return "reference not finite or beyond its limit";
        case ANSMC_CTRL_FAULT_FK: return "pose estimate (forward kinematics) failed";
        case ANSMC_CTRL_FAULT_POSE: return "pose unreachable or near a singularity";
        case ANSMC_CTRL_FAULT_OUTPUT: return "torque or controller state not finite";
        default: return "unknown fault";
    }
}
#endif

#ifndef ANSMC_TABLE_I_CTRL_TYPES
#define ANSMC_TABLE_I_CTRL_TYPES
/* What the sensors give, each sample. */
typedef struct {
    double theta_a[3];  /* active joint angles, rad (absolute; any multiple of 2 pi within theta_limit) */
    double dtheta_a[3]; /* active joint rates, rad/s */
} ansmc_table_i_ctrl_measurement_t;

/* The desired motion at this sample, in the active joints (the caller's trajectory generator). */
typedef struct {
    double theta_d[3];   /* rad; the error theta_d - theta_a is wrapped to [-pi, pi) */
    double dtheta_d[3];  /* rad/s */
    double ddtheta_d[3]; /* rad/s^2 */
} ansmc_table_i_ctrl_reference_t;

/* The signals of the last step, read-only. */
typedef struct {
    uint32_t tick;           /* steps since init() or reset() */
    int fault;               /* ANSMC_CTRL_OK or the latched ANSMC_CTRL_FAULT_ */
    int status;              /* the ANSMC_STATUS_ of the generated function that rejected (latched) */
    uint32_t saturated;      /* bit i: joint i's torque was clipped to tau_max[i] this step */
    double X[3];               /* platform pose estimate (x, y, phi), m, m, rad */
    double fk_correction;      /* size of the last Newton correction, m */
    double s[3];               /* sliding variable, rad/s */
    double f_hat[3];           /* network estimate of the lumped uncertainty, N m (0 for smc) */
    double tau[3];             /* the torques returned, N m */
} ansmc_table_i_ctrl_telemetry_t;
#endif

/* The gains of ansmc_pid that are data (the law's input 'gains', in this order). Compiled in:
   RBF width 5.0, centres [-0.75, -0.5, -0.25, 0.0, 0.25, 0.5, 0.75]. */
typedef struct {
    double c[3]; /* surface slope c (smc, ansmc_pid) or terminal-term gain c (ansmc_itsm), 1/s or rad^(1-m)/s */
    double beta[3]; /* integral surface gain beta, 1/s^2 or rad^(1-n)/s^2 */
    double H[3]; /* linear reaching gain H of H s, N m s/rad */
    double Phi[3]; /* learning rates Phi of the RBF weights, N m/rad */
    double gamma[3]; /* adaptation rate gamma of the switching gain K, N m/rad */
    double lam[3]; /* dead-zone half width lambda of the K adaptation, rad/s */
} ansmc_table_i_ansmc_pid_ctrl_gains_t;

/* Parameters: ansmc_table_i_ansmc_pid_ctrl_defaults() fills them; change any before init(). */
typedef struct {
    ansmc_table_i_ansmc_pid_ctrl_gains_t gains;
    double xc0[ANSMC_TABLE_I_ANSMC_PID_CTRL_NXC_ALLOC]; /* controller state at init/reset: integral = xc[0:3], W = xc[3:24], K = xc[24:27] */
    double model_scale;     /* the controller's model is model_scale * (M, C), 1 (0.9 in the paper) */
    double h;               /* sample time, s (the rate step() is called at) */
    double tau_max[3];      /* torque saturation |tau_i| <= tau_max[i], N m, > 0 */
    double tau_safe[3];     /* torque output while faulted, N m (|tau_safe| <= tau_max; 0 by default) */
    double theta_limit;     /* accepted |theta_a|, |theta_d|, rad, in (0, 1e4] */
    double rate_limit;      /* accepted |dtheta_a|, |dtheta_d|, rad/s */
    double accel_limit;     /* accepted |ddtheta_d|, rad/s^2 */
    double X0[3];           /* cold-start pose of the FK (the robot's home), m, m, rad */
    int fk_steps;         /* Newton FK steps per sample from the previous pose, 1..ANSMC_TABLE_I_ANSMC_PID_CTRL_FK_COLD_STEPS
                             (1 at 1 kHz: the pose moves little in a sample) */
} ansmc_table_i_ansmc_pid_ctrl_params_t;

/* The context: caller-owned (static, or on a stack that outlives its use), opaque. */
typedef struct {
    ansmc_table_i_ansmc_pid_ctrl_params_t p;
    double gains[ANSMC_TABLE_I_ANSMC_PID_CTRL_NGAINS_ALLOC];
    double xc[2][ANSMC_TABLE_I_ANSMC_PID_CTRL_NXC_ALLOC]; /* controller state, ping-pong: xc[cur] now */
    unsigned cur;
    int pose_valid;           /* 0: the next step cold-starts the FK from p.X0 */
    double X[3];                /* pose estimate of the last accepted step */
    ansmc_table_i_ctrl_telemetry_t tm;
    uint32_t magic;
} ansmc_table_i_ansmc_pid_ctrl_t;

/* The defaults: the gains and xc0 of ansmc_pid as generated (PIDGains), X0 = the home pose of table_i, h = 0.001 s, model_scale = 0.9, tau_max = 100.0 N m (a placeholder: set the motors'), tau_safe = 0, theta_limit = 64.0 rad, rate_limit = 1000.0 rad/s, accel_limit = 100000.0 rad/s^2, fk_steps = 1. */
void ansmc_table_i_ansmc_pid_ctrl_defaults(ansmc_table_i_ansmc_pid_ctrl_params_t* params);

/*
 * Check params and set up ctx (params are copied; ctx is written whole). Returns ANSMC_CTRL_OK,
 * or ANSMC_CTRL_FAULT_PARAMS (a value not finite or out of its range): then every step outputs
 * zero torque and returns it until a successful init().
 */
int ansmc_table_i_ansmc_pid_ctrl_init(ansmc_table_i_ansmc_pid_ctrl_t* ctx, const ansmc_table_i_ansmc_pid_ctrl_params_t* params);

/* Back to the state of init(): xc = xc0, FK cold start at the next step, fault cleared (not
   FAULT_PARAMS). Returns the fault left (ANSMC_CTRL_OK normally). */
int ansmc_table_i_ansmc_pid_ctrl_reset(ansmc_table_i_ansmc_pid_ctrl_t* ctx);

/*
 * Optional, before the first step (outside the interrupt): the FK cold start from params.X0 at
 * the measured angles, so that the first step costs what the others do. Returns ANSMC_CTRL_OK,
 * or a latched fault (FAULT_MEASUREMENT, FAULT_FK). Without it the first step does the same.
 */
int ansmc_table_i_ansmc_pid_ctrl_start(ansmc_table_i_ansmc_pid_ctrl_t* ctx, const ansmc_table_i_ctrl_measurement_t* meas);

/*
 * One sample: writes tau[3] (N m) and returns ANSMC_CTRL_OK or the latched fault. Bounded time
 * for every bit pattern of the inputs (no data-dependent loop; the first step after init/reset
 * runs up to ANSMC_TABLE_I_ANSMC_PID_CTRL_FK_COLD_STEPS Newton steps, the others params.fk_steps). A rejected input or
 * result leaves the controller state and the pose estimate bit for bit as they were, writes
 * params.tau_safe and latches the fault. The torque is saturated to +-tau_max.
 * Aliasing: tau must not overlap *ctx, *meas or *ref; meas and ref may overlap each other.
 * Not reentrant for one ctx; distinct contexts are independent.
 */
int ansmc_table_i_ansmc_pid_ctrl_step(ansmc_table_i_ansmc_pid_ctrl_t* ctx, const ansmc_table_i_ctrl_measurement_t* meas, const ansmc_table_i_ctrl_reference_t* ref,
                                      double tau[3]);

/* The signals of the last step. */
const ansmc_table_i_ctrl_telemetry_t* ansmc_table_i_ansmc_pid_ctrl_telemetry(const ansmc_table_i_ansmc_pid_ctrl_t* ctx);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* ANSMC_TABLE_I_ANSMC_PID_CTRL_H */
