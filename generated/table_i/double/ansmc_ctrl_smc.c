/*
 * ansmc_ctrl_smc.c: GENERATED FILE, DO NOT EDIT. Regenerate with `ansmc codegen [--geometry FILE]`.
 * Generator: ansmc 0.1.0 (ansmc.codegen) with CasADi 3.8.2.
 * Geometry: table_i, content hash sha256:89efb69c02961a882752f55ed2bb795633bc090c90dc26741dd9eb134636d331.
 * Precision: double (casadi_real = double, casadi_int = int).
 *
 * The smc controller component of table_i: see README.md (Controller component).
 */

#include "ansmc_ctrl_smc.h"

#include <math.h>
#include <stddef.h>

/* IEEE arithmetic required: the checks below test for NaN and infinities. */
#if defined(__FAST_MATH__) || (defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__)
#error "ansmc: built with -ffast-math or -ffinite-math-only: the component's NaN/infinity checks would fold to constants and reject nothing; build without them (-fno-fast-math -fno-finite-math-only)"
#endif

#define MAGIC 0x616e736du
/* Cold-start convergence: the Newton correction at most this (m), a few units of rounding. */
#define FK_CONVERGED 1e-12
#define TWO_PI_R 6.28318530717958647692
#define INV_TWO_PI_R 0.15915494309189533577

static const ansmc_table_i_smc_ctrl_params_t defaults = {
    {{10.0, 10.0, 10.0}, {0.9, 0.9, 0.9}, {5.0, 5.0, 5.0}},
    {0.0},
    0.9, 0.001, {100.0, 100.0, 100.0}, {0.0, 0.0, 0.0},
    64.0, 1000.0, 100000.0, {0.25, 0.14433756729740643, 0.0}, 1};

void ansmc_table_i_smc_ctrl_defaults(ansmc_table_i_smc_ctrl_params_t* params)
{
    *params = defaults;
}

/* Every v[i] finite with |v[i]| <= limit (NaN fails the comparison). */
static int within(const double* v, int n, double limit)
{
    int i, ok = 1;
    for (i = 0; i < n; ++i) {
        ok &= fabs(v[i]) <= limit;
    }
    return ok;
}

/* Every v[i] finite. */
static int finite(const double* v, int n)
{
    int i, ok = 1;
    for (i = 0; i < n; ++i) {
        ok &= isfinite(v[i]) != 0;
    }
    return ok;
}

static int positive(const double* v, int n)
{
    int i, ok = 1;
    for (i = 0; i < n; ++i) {
        ok &= v[i] > 0 && isfinite(v[i]);
    }
    return ok;
}

static int valid(const ansmc_table_i_smc_ctrl_params_t* p)
{
    int i, ok = positive(p->tau_max, 3) &&
                positive(&p->model_scale, 1) && positive(&p->h, 1) && positive(&p->rate_limit, 1) &&
                positive(&p->accel_limit, 1) && positive(&p->theta_limit, 1) && p->theta_limit <= 1e4 &&
                p->h <= 1e3 && p->model_scale <= 1e3 &&
                within(p->X0, 3, 1e30) && within(p->xc0, ANSMC_TABLE_I_SMC_CTRL_NXC_ALLOC, 1e30) && p->fk_steps >= 1 &&
                p->fk_steps <= ANSMC_TABLE_I_SMC_CTRL_FK_COLD_STEPS;
    for (i = 0; i < 3 && ok; ++i) {
        ok = fabs(p->tau_safe[i]) <= p->tau_max[i];
    }
    return ok;
}

int ansmc_table_i_smc_ctrl_init(ansmc_table_i_smc_ctrl_t* ctx, const ansmc_table_i_smc_ctrl_params_t* params)
{
    int i;
    ctx->p = *params;
    ctx->magic = MAGIC;
    for (i = 0; i < 3; ++i) {
        ctx->gains[0 + i] = params->gains.c[i];
        ctx->gains[3 + i] = params->gains.kappa[i];
        ctx->gains[6 + i] = params->gains.H[i];
    }
    if (!(valid(params) && positive(ctx->gains, ANSMC_TABLE_I_SMC_CTRL_NGAINS))) {
        for (i = 0; i < 3; ++i) {
            ctx->p.tau_safe[i] = 0;
        }
        ansmc_table_i_smc_ctrl_reset(ctx);
        ctx->tm.fault = ANSMC_CTRL_FAULT_PARAMS;
        return ANSMC_CTRL_FAULT_PARAMS;
    }
    ctx->tm.fault = ANSMC_CTRL_OK;
    return ansmc_table_i_smc_ctrl_reset(ctx);
}

int ansmc_table_i_smc_ctrl_reset(ansmc_table_i_smc_ctrl_t* ctx)
{
    int i;
    if (ctx->magic != MAGIC) {
        return ANSMC_CTRL_FAULT_UNINITIALISED;
    }
    for (i = 0; i < ANSMC_TABLE_I_SMC_CTRL_NXC_ALLOC; ++i) {
        ctx->xc[0][i] = ctx->p.xc0[i];
        ctx->xc[1][i] = ctx->p.xc0[i];
    }
    for (i = 0; i < 3; ++i) {
        ctx->X[i] = ctx->p.X0[i];
        ctx->tm.X[i] = ctx->p.X0[i];
        ctx->tm.s[i] = 0;
        ctx->tm.f_hat[i] = 0;
        ctx->tm.tau[i] = ctx->p.tau_safe[i];
    }
    ctx->cur = 0u;
    ctx->pose_valid = 0;
    ctx->tm.tick = 0u;
    ctx->tm.status = ANSMC_STATUS_OK;
    ctx->tm.saturated = 0u;
    ctx->tm.fk_correction = 0;
    if (ctx->tm.fault != ANSMC_CTRL_FAULT_PARAMS) {
        ctx->tm.fault = ANSMC_CTRL_OK;
    }
    return ctx->tm.fault;
}

/* a wrapped to [-pi, pi) by a bounded formula, for |a| <= 2e4 (the limits ensure it). */
static double wrap(double a)
{
    const double t = a * INV_TWO_PI_R + 0.5;
    int k = (int)t;          /* truncation; |t| < 4e3 */
    k -= (double)k > t;        /* floor */
    return a - (double)k * TWO_PI_R;
}

/* One Newton FK step from X to X_next; returns the generated function's status. */
static int newton(const double theta_a[3], const double X[3], double X_next[3], double* correction)
{
    const double* arg[ansmc_table_i_fk_step_SZ_ARG];
    double* res[ansmc_table_i_fk_step_SZ_RES];
    double size = 0;
    int j, status;
    arg[0] = theta_a;
    arg[1] = X;
    res[0] = X_next;
    status = ansmc_table_i_fk_step(arg, res, NULL, NULL, 0);
    for (j = 0; j < 3; ++j) {
        const double d = fabs(X_next[j] - X[j]);
        size = d > size ? d : size;
    }
    *correction = size;
    return status;
}

/* The pose estimate for this sample: warm (FK_STEPS from ctx->X) or cold (from X0 until
   converged, at most FK_COLD_STEPS). Returns a fault or ANSMC_CTRL_OK. */
static int estimate_pose(ansmc_table_i_smc_ctrl_t* ctx, const double theta_a[3], double X[3])
{
    double from[3], correction = 0;
    int i, j, status = ANSMC_STATUS_OK, cold = !ctx->pose_valid;
    const int steps = cold ? ANSMC_TABLE_I_SMC_CTRL_FK_COLD_STEPS : ctx->p.fk_steps;
    for (j = 0; j < 3; ++j) {
        X[j] = ctx->X[j];
    }
    for (i = 0; i < steps && status == ANSMC_STATUS_OK && !(cold && i > 0 && correction <= FK_CONVERGED); ++i) {
        for (j = 0; j < 3; ++j) {
            from[j] = X[j];
        }
        status = newton(theta_a, from, X, &correction);
    }
    ctx->tm.fk_correction = correction;
    if (status != ANSMC_STATUS_OK || (cold && !(correction <= FK_CONVERGED))) {
        ctx->tm.status = status;
        return ANSMC_CTRL_FAULT_FK;
    }
    return ANSMC_CTRL_OK;
}

static int latch(ansmc_table_i_smc_ctrl_t* ctx, int reason)
{
    if (ctx->tm.fault == ANSMC_CTRL_OK) {
        ctx->tm.fault = reason;
    }
    return ctx->tm.fault;
}

int ansmc_table_i_smc_ctrl_start(ansmc_table_i_smc_ctrl_t* ctx, const ansmc_table_i_ctrl_measurement_t* meas)
{
    double theta_a[3], X[3];
    int i;
    if (ctx->magic != MAGIC) {
        return ANSMC_CTRL_FAULT_UNINITIALISED;
    }
    if (ctx->tm.fault != ANSMC_CTRL_OK) {
        return ctx->tm.fault;
    }
    for (i = 0; i < 3; ++i) {
        theta_a[i] = meas->theta_a[i];
    }
    if (!within(theta_a, 3, ctx->p.theta_limit)) {
        return latch(ctx, ANSMC_CTRL_FAULT_MEASUREMENT);
    }
    ctx->pose_valid = 0;
    if (estimate_pose(ctx, theta_a, X) != ANSMC_CTRL_OK) {
        return latch(ctx, ANSMC_CTRL_FAULT_FK);
    }
    for (i = 0; i < 3; ++i) {
        ctx->X[i] = X[i];
        ctx->tm.X[i] = X[i];
    }
    ctx->pose_valid = 1;
    return ANSMC_CTRL_OK;
}

static int fault(ansmc_table_i_smc_ctrl_t* ctx, int reason, double tau[3])
{
    int i;
    if (ctx->magic == MAGIC) {
        reason = latch(ctx, reason);
        for (i = 0; i < 3; ++i) {
            ctx->tm.tau[i] = ctx->p.tau_safe[i];
        }
        ctx->tm.saturated = 0u;
        ctx->tm.tick++;
    }
    for (i = 0; i < 3; ++i) {
        tau[i] = ctx->magic == MAGIC ? ctx->p.tau_safe[i] : 0;
    }
    return reason;
}

int ansmc_table_i_smc_ctrl_step(ansmc_table_i_smc_ctrl_t* ctx, const ansmc_table_i_ctrl_measurement_t* meas, const ansmc_table_i_ctrl_reference_t* ref,
                                double tau[3])
{
    const double* arg[ansmc_table_i_smc_control_SZ_ARG];
    double* res[ansmc_table_i_smc_control_SZ_RES];
    double theta_a[3], dtheta_a[3], theta_d[3], dtheta_d[3], ddtheta_d[3], X[3];
    double out[3], s[3], f_hat[3], cos_p[3], parallel;
    double* xc_next;
    uint32_t saturated = 0u;
    int i, status;

    if (ctx->magic != MAGIC) {
        return fault(ctx, ANSMC_CTRL_FAULT_UNINITIALISED, tau);
    }
    if (ctx->tm.fault != ANSMC_CTRL_OK) {
        return fault(ctx, ctx->tm.fault, tau);
    }
    /* Inputs copied first, then checked: what is checked is what is used. */
    for (i = 0; i < 3; ++i) {
        theta_a[i] = meas->theta_a[i];
        dtheta_a[i] = meas->dtheta_a[i];
        theta_d[i] = ref->theta_d[i];
        dtheta_d[i] = ref->dtheta_d[i];
        ddtheta_d[i] = ref->ddtheta_d[i];
    }
    if (!(within(theta_a, 3, ctx->p.theta_limit) & within(dtheta_a, 3, ctx->p.rate_limit))) {
        return fault(ctx, ANSMC_CTRL_FAULT_MEASUREMENT, tau);
    }
    if (!(within(theta_d, 3, ctx->p.theta_limit) & within(dtheta_d, 3, ctx->p.rate_limit) &
          within(ddtheta_d, 3, ctx->p.accel_limit))) {
        return fault(ctx, ANSMC_CTRL_FAULT_REFERENCE, tau);
    }
    if (estimate_pose(ctx, theta_a, X) != ANSMC_CTRL_OK) {
        return fault(ctx, ANSMC_CTRL_FAULT_FK, tau);
    }
    /* The law sees the error theta_d - theta_a through the angles: give it the wrapped one. */
    for (i = 0; i < 3; ++i) {
        theta_d[i] = theta_a[i] + wrap(theta_d[i] - theta_a[i]);
    }
    /* Model, law and pose margins in one call on shared kinematics; its inputs are checked
       above (measurement, reference), at init (gains, h, model_scale) or were outputs
       checked at the last accepted step (xc) or by fk_step (X). */
    xc_next = ctx->xc[ctx->cur ^ 1u];
    arg[0] = X;
    arg[1] = theta_a;
    arg[2] = dtheta_a;
    arg[3] = theta_d;
    arg[4] = dtheta_d;
    arg[5] = ddtheta_d;
    arg[6] = ANSMC_TABLE_I_SMC_CTRL_NXC > 0 ? ctx->xc[ctx->cur] : NULL;
    arg[7] = &ctx->p.h;
    arg[8] = ctx->gains;
    arg[9] = &ctx->p.model_scale;
    res[0] = out;
    res[1] = ANSMC_TABLE_I_SMC_CTRL_NXC > 0 ? xc_next : NULL;
    res[2] = s;
    res[3] = f_hat;
    res[4] = cos_p;
    res[5] = &parallel;
    ansmc_table_i_smc_control(arg, res, NULL, NULL, 0);
    status = ansmc_pose_status(cos_p, parallel);
    if (status != ANSMC_STATUS_OK) {
        ctx->tm.status = status;
        return fault(ctx, ANSMC_CTRL_FAULT_POSE, tau);
    }
    if (!(finite(out, 3) & finite(xc_next, ANSMC_TABLE_I_SMC_CTRL_NXC) & finite(s, 3) & finite(f_hat, 3))) {
        ctx->tm.status = ANSMC_STATUS_NONFINITE_OUTPUT;
        return fault(ctx, ANSMC_CTRL_FAULT_OUTPUT, tau);
    }
    /* Accepted: commit the state, saturate, report. */
    ctx->cur ^= 1u;
    ctx->pose_valid = 1;
    for (i = 0; i < 3; ++i) {
        const double lim = ctx->p.tau_max[i];
        double t = out[i];
        if (t > lim) {
            t = lim;
            saturated |= 1u << i;
        } else if (t < -lim) {
            t = -lim;
            saturated |= 1u << i;
        }
        ctx->X[i] = X[i];
        ctx->tm.X[i] = X[i];
        ctx->tm.s[i] = s[i];
        ctx->tm.f_hat[i] = f_hat[i];
        ctx->tm.tau[i] = t;
        tau[i] = t;
    }
    ctx->tm.saturated = saturated;
    ctx->tm.tick++;
    return ANSMC_CTRL_OK;
}

const ansmc_table_i_ctrl_telemetry_t* ansmc_table_i_smc_ctrl_telemetry(const ansmc_table_i_smc_ctrl_t* ctx)
{
    return &ctx->tm;
}
