/*
 * ansmc_ctrl.c: the fixed-rate control loop (see ansmc_ctrl.h).
 *
 * Per sample: FK (ANSMC_CTRL_FK_STEPS Newton steps from the previous pose), reference
 * theta_d(t), dtheta_d(t), ddtheta_d(t) at t = k h (k modulo the reference's period),
 * model M(X), C(X, dtheta_a) scaled to the controller's (1 - delta) M, (1 - delta) C,
 * and the sampled control law: torque and the controller state of the next sample.
 */
#include "ansmc_ctrl.h"

#include <math.h>
#include <stddef.h>

#include "ansmc_reference.h"
#include "ansmc_scenario.h"

#if defined(ANSMC_ROBOT_FLOAT)
#define ANSMC_R(x) x##f
#else
#define ANSMC_R(x) x
#endif

#if defined(ANSMC_CTRL_SMC)
#include "ansmc_smc.h"
#define CTRL_LAW ANSMC_FN(smc_step)
#define CTRL_SZ_ARG ANSMC_FN(smc_step_SZ_ARG)
#define CTRL_SZ_RES ANSMC_FN(smc_step_SZ_RES)
#define CTRL_NAME "smc"
#define CTRL_NXC ANSMC_SCN_SMC_NXC
#define CTRL_XC0 ANSMC_SCN_SMC_XC0
#elif defined(ANSMC_CTRL_ANSMC_PID)
#include "ansmc_ansmc_pid.h"
#define CTRL_LAW ANSMC_FN(ansmc_pid_step)
#define CTRL_SZ_ARG ANSMC_FN(ansmc_pid_step_SZ_ARG)
#define CTRL_SZ_RES ANSMC_FN(ansmc_pid_step_SZ_RES)
#define CTRL_NAME "ansmc_pid"
#define CTRL_NXC ANSMC_SCN_ANSMC_PID_NXC
#define CTRL_XC0 ANSMC_SCN_ANSMC_PID_XC0
#else
#include "ansmc_ansmc_itsm.h"
#define CTRL_LAW ANSMC_FN(ansmc_itsm_step)
#define CTRL_SZ_ARG ANSMC_FN(ansmc_itsm_step_SZ_ARG)
#define CTRL_SZ_RES ANSMC_FN(ansmc_itsm_step_SZ_RES)
#define CTRL_NAME "ansmc_itsm"
#define CTRL_NXC ANSMC_SCN_ANSMC_ITSM_NXC
#define CTRL_XC0 ANSMC_SCN_ANSMC_ITSM_XC0
#endif

/* A zero-length state (smc) still gets one element: C has no empty arrays. */
#define CTRL_NXC_ALLOC (CTRL_NXC > 0 ? CTRL_NXC : 1)

/* Cold-start FK: at most FK_COLD_STEPS Newton steps, converged when the correction is
   at most FK_CONVERGED (m): a few units of the precision's rounding at the pose's scale. */
#define FK_COLD_STEPS 20
#if defined(ANSMC_ROBOT_FLOAT)
#define FK_CONVERGED 1e-6f
#define fabs_r fabsf
#else
#define FK_CONVERGED 1e-12
#define fabs_r fabs
#endif

#define PI_R ANSMC_R(3.14159265358979323846)

const char ansmc_ctrl_name[] = CTRL_NAME;

/* The loop's state: all static, nothing on the heap. */
static struct {
    ansmc_real xc[2][CTRL_NXC_ALLOC]; /* controller state, ping-pong: xc[cur] now, xc[!cur] next */
    unsigned cur;
    uint32_t phase;                   /* sample index modulo the reference's period */
    ansmc_real M_hat[9], C_hat[9];    /* the controller's model at the current pose, column-major */
    ansmc_real ddtheta_d[3];
    ansmc_ctrl_telemetry_t tm;
} g;

/* Angle difference wrapped to [-pi, pi). */
static ansmc_real wrap(ansmc_real a)
{
    while (a >= PI_R) {
        a -= 2 * PI_R;
    }
    while (a < -PI_R) {
        a += 2 * PI_R;
    }
    return a;
}

static int all_finite(const ansmc_real* v, int n)
{
    int i;
    for (i = 0; i < n; ++i) {
        if (!isfinite(v[i])) {
            return 0;
        }
    }
    return 1;
}

/* A generated function's status: the first nonzero one of a run is kept in the telemetry. */
static void check(int status)
{
    if (status != ANSMC_STATUS_OK && g.tm.status == ANSMC_STATUS_OK) {
        g.tm.status = status;
    }
}

/* One Newton step of FK from the current estimate; returns the size of the correction, m. */
static ansmc_real newton_step(const ansmc_real theta_a[3])
{
    const ansmc_real* arg[ANSMC_FN(fk_step_SZ_ARG)];
    ansmc_real* res[ANSMC_FN(fk_step_SZ_RES)];
    ansmc_real X_next[3], size = 0;
    int j;

    arg[0] = theta_a;
    arg[1] = g.tm.X;
    res[0] = X_next;
    check(ANSMC_FN(fk_step)(arg, res, NULL, NULL, 0));
    for (j = 0; j < 3; ++j) {
        const ansmc_real d = fabs_r(X_next[j] - g.tm.X[j]);
        size = d > size ? d : size;
        g.tm.X[j] = X_next[j];
    }
    return size;
}

int ansmc_ctrl_init(const ansmc_real theta_a[3])
{
    static const ansmc_real home[3] = ANSMC_SCN_HOME;
    static const ansmc_real xc0[CTRL_NXC_ALLOC] = CTRL_XC0;
    int i;

    /* Cold start: Newton from home until the correction is below FK_CONVERGED. (The
       generated 6-step fk would cost 7.5 KiB of flash for this one call.) */
    for (i = 0; i < 3; ++i) {
        g.tm.X[i] = home[i];
    }
    g.tm.fk_correction = FK_CONVERGED + 1;
    g.tm.status = ANSMC_STATUS_OK;
    for (i = 0; i < FK_COLD_STEPS && !(g.tm.fk_correction <= FK_CONVERGED) && g.tm.status == ANSMC_STATUS_OK;
         ++i) {
        g.tm.fk_correction = newton_step(theta_a);
    }
    for (i = 0; i < CTRL_NXC_ALLOC; ++i) {
        g.xc[0][i] = xc0[i];
    }
    g.cur = 0u;
    g.phase = 0u;
    g.tm.tick = 0u;
    g.tm.fault = (g.tm.fk_correction <= FK_CONVERGED && g.tm.status == ANSMC_STATUS_OK && all_finite(g.tm.X, 3))
                     ? ANSMC_CTRL_OK
                     : ANSMC_CTRL_FAULT_FK;
    return g.tm.fault;
}

/* Platform pose: Newton steps from the previous sample's pose. */
static void estimate_pose(const ansmc_real theta_a[3])
{
    int i;
    for (i = 0; i < ANSMC_CTRL_FK_STEPS; ++i) {
        g.tm.fk_correction = newton_step(theta_a);
    }
}

/* theta_d, dtheta_d, ddtheta_d at the current sample. */
static void reference(void)
{
    const ansmc_real t = (ansmc_real)g.phase * ANSMC_SCN_H;
    const ansmc_real* arg[ANSMC_FN(reference_SZ_ARG)];
    ansmc_real* res[ANSMC_FN(reference_SZ_RES)];

    arg[0] = &t;
    res[0] = g.tm.theta_d;
    res[1] = g.tm.dtheta_d;
    res[2] = g.ddtheta_d;
    check(ANSMC_FN(reference)(arg, res, NULL, NULL, 0));
}

/* The controller's model (1 - delta) M, (1 - delta) C at the estimated pose. */
static void model(const ansmc_real dtheta_a[3])
{
    /* One call for both: the kinematics and the pose check are shared. */
    const ansmc_real* arg[ANSMC_FN(mass_and_coriolis_SZ_ARG)];
    ansmc_real* res[ANSMC_FN(mass_and_coriolis_SZ_RES)];
    int i;

    arg[0] = g.tm.X;
    arg[1] = dtheta_a;
    res[0] = g.M_hat;
    res[1] = g.C_hat;
    check(ANSMC_FN(mass_and_coriolis)(arg, res, NULL, NULL, 0));
    for (i = 0; i < 9; ++i) {
        g.M_hat[i] *= ANSMC_SCN_MODEL_SCALE;
        g.C_hat[i] *= ANSMC_SCN_MODEL_SCALE;
    }
}

/* The control law: torque, and the controller state of the next sample. */
static void law(const ansmc_real theta_a[3], const ansmc_real dtheta_a[3])
{
    static const ansmc_real h = ANSMC_SCN_H;
    const ansmc_real* arg[CTRL_SZ_ARG];
    ansmc_real* res[CTRL_SZ_RES];
    ansmc_real theta_d[3];
    int i;

    /* The law sees the error theta_d - theta_a through the angles: give it the wrapped one. */
    for (i = 0; i < 3; ++i) {
        theta_d[i] = theta_a[i] + wrap(g.tm.theta_d[i] - theta_a[i]);
    }
    arg[0] = CTRL_NXC > 0 ? g.xc[g.cur] : NULL;
    arg[1] = theta_d;
    arg[2] = g.tm.dtheta_d;
    arg[3] = g.ddtheta_d;
    arg[4] = theta_a;
    arg[5] = dtheta_a;
    arg[6] = g.M_hat;
    arg[7] = g.C_hat;
    arg[8] = &h;
    res[0] = g.tm.tau;
    res[1] = CTRL_NXC > 0 ? g.xc[g.cur ^ 1u] : NULL;
    res[2] = g.tm.s;
    res[3] = g.tm.f_hat;
    check(CTRL_LAW(arg, res, NULL, NULL, 0));
    g.cur ^= 1u;
}

int ansmc_ctrl_step(const ansmc_real theta_a[3], const ansmc_real dtheta_a[3], ansmc_real tau[3])
{
    int i;

    if (g.tm.fault == ANSMC_CTRL_OK) {
        estimate_pose(theta_a);
        reference();
        model(dtheta_a);
        law(theta_a, dtheta_a);
        if (g.tm.status != ANSMC_STATUS_OK) {
            g.tm.fault = ANSMC_CTRL_FAULT_MODEL;
        } else if (!all_finite(g.tm.tau, 3) || !all_finite(g.tm.X, 3)) {
            g.tm.fault = ANSMC_CTRL_FAULT_NONFINITE;
        }
    }
    if (g.tm.fault != ANSMC_CTRL_OK) {
        for (i = 0; i < 3; ++i) {
            g.tm.tau[i] = 0;
        }
    }
    for (i = 0; i < 3; ++i) {
        tau[i] = g.tm.tau[i];
    }
    g.tm.tick++;
    if (++g.phase == ANSMC_SCN_PERIOD_TICKS) {
        g.phase = 0u;
    }
    return g.tm.fault;
}

const ansmc_ctrl_telemetry_t* ansmc_ctrl_telemetry(void)
{
    return &g.tm;
}
