/*
 * harness.c: bare-metal test of the control loop: the paper's scenario closed through the
 * firmware's reference and controller component (ansmc_ctrl_reference, ansmc_ctrl_control) and
 * the true plant, sampled (torque held over h), for
 * ANSMC_HARNESS_STEPS samples; the same source runs on the M4 (QEMU, semihosting) and on
 * the host.
 *
 * Log on stdout, one record a line, reals as the hex of their IEEE bits (exact):
 *   H <platform> <controller> <precision> <steps> <fk_steps> <instructions per tick>
 *   F <bits>                         1 - 0x1.dba2f599ea5edp-33 in double: IEEE 754 gives
 *                                    3fefffffffe245d1 (libgcc 12.2 alone: ...d0, port/m4/dadd_fix.c)
 *   I <status> <correction>          ansmc_ctrl_init(): status, last Newton correction (real)
 *   S <k> <tau0> <tau1> <tau2> <e0> <e1> <e2> <fk> <ticks>
 *       tau: the torques (ansmc_real); e = theta_d - theta_a (double); fk: the pose estimate's
 *       error max |X_fk - X| against the plant (double); ticks: of the component's step
 *       (ansmc_ctrl_control(): checks, FK, model, law, saturation; the reference is a block)
 *   R rms <e0> <e1> <e2>                                    RMS of e over the run, double
 *   R fk <max |X_fk - X|> <max FK residual>                 double, m and rad
 *   R stack <bytes>                                         deepest step (painted), 0 on host
 *   B <name> <ticks> <calls>                                cost of one building block
 *   E <status>                                              0, or the controller's fault
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "ansmc_ansmc_itsm.h"
#include "ansmc_ansmc_pid.h"
#include "ansmc_ctrl.h"
#include "ansmc_reference.h"
#include "ansmc_smc.h"
#include "harness_plant.h"
#include "port.h"

#ifndef ANSMC_HARNESS_STEPS
#define ANSMC_HARNESS_STEPS 2000
#endif
#define H_S 0.001
#define PAINT_BYTES 4096u
#define PAINT_EVERY 97u

#if defined(ANSMC_ROBOT_FLOAT)
#define PRECISION "float"
#define MATH(fn) fn##f
#else
#define PRECISION "double"
#define MATH(fn) fn
#endif

static void put_real(ansmc_real x)
{
#if defined(ANSMC_ROBOT_FLOAT)
    uint32_t u;
    memcpy(&u, &x, sizeof u);
    printf(" %08lx", (unsigned long)u);
#else
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    printf(" %08lx%08lx", (unsigned long)(u >> 32), (unsigned long)(u & 0xFFFFFFFFu));
#endif
}

static void put_double(double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    printf(" %08lx%08lx", (unsigned long)(u >> 32), (unsigned long)(u & 0xFFFFFFFFu));
}

static double wrap(double a)
{
    const double pi = 3.14159265358979323846;
    while (a >= pi) {
        a -= 2.0 * pi;
    }
    while (a < -pi) {
        a += 2.0 * pi;
    }
    return a;
}

/* Max |wrap(theta_a - IK(X))| of the controller's pose estimate, rad. */
static double fk_residual(const ansmc_real theta_a[3], const ansmc_real X[3])
{
    const ansmc_real* arg[ANSMC_FN(ik_SZ_ARG)];
    ansmc_real* res[ANSMC_FN(ik_SZ_RES)];
    ansmc_real theta[3];
    double r = 0.0;
    int i;
    arg[0] = X;
    res[0] = theta;
    res[1] = NULL;
    ANSMC_FN(ik)(arg, res, NULL, NULL, 0);
    for (i = 0; i < 3; ++i) {
        double d = fabs(wrap((double)theta_a[i] - (double)theta[i]));
        r = d > r ? d : r;
    }
    return r;
}

/* ----- Cost of the building blocks, at the last sample's inputs ----- */

typedef int (*casadi_fn)(const ansmc_real** arg, ansmc_real** res, int* iw, ansmc_real* w, int mem);

static uint32_t overhead;

static void bench_fn(const char* name, casadi_fn f, const ansmc_real** arg, ansmc_real** res)
{
    enum { CALLS = 4 };
    uint32_t t0, t1;
    int i;
    t0 = port_counter_read();
    for (i = 0; i < CALLS; ++i) {
        f(arg, res, NULL, NULL, 0);
    }
    t1 = port_counter_read();
    printf("B %s %lu %d\n", name, (unsigned long)(port_counter_elapsed(t0, t1) - overhead), CALLS);
}

typedef ansmc_real (*unary_fn)(ansmc_real);

static void bench_math(void)
{
    enum { CALLS = 32 };
    static const struct { const char* name; unary_fn f; } unary[] = {
        {"sin", MATH(sin)}, {"cos", MATH(cos)}, {"atan", MATH(atan)}, {"exp", MATH(exp)}, {"log", MATH(log)},
        {"sqrt", MATH(sqrt)}};
    volatile ansmc_real sink = 0;
    uint32_t t0, t1;
    unsigned i;
    int k;
    for (i = 0; i < sizeof unary / sizeof unary[0]; ++i) {
        unary_fn volatile f = unary[i].f;
        t0 = port_counter_read();
        for (k = 0; k < CALLS; ++k) {
            sink = f((ansmc_real)0.3 + (ansmc_real)k * (ansmc_real)0.05);
        }
        t1 = port_counter_read();
        printf("B math_%s %lu %d\n", unary[i].name, (unsigned long)(port_counter_elapsed(t0, t1) - overhead), CALLS);
    }
    (void)sink;
}

static void bench_blocks(const ansmc_real theta_a[3], const ansmc_real dtheta_a[3])
{
    const ansmc_ctrl_telemetry_t* tm = ansmc_ctrl_telemetry();
    static ansmc_real X[3], t, td[3], dtd[3], ddtd[3], M[9], C[9], tau[3], s[3], f_hat[3];
    static ansmc_real xc[27], xc_next[27];
    static const ansmc_real h = (ansmc_real)H_S;
    const ansmc_real* arg[9];
    ansmc_real* res[4];
    memcpy(X, tm->X, sizeof X);
    arg[0] = theta_a; arg[1] = X; res[0] = X;
    bench_fn("fk_step", ANSMC_FN(fk_step), arg, res);
    arg[0] = theta_a; arg[1] = tm->X; res[0] = X; res[1] = td;
    bench_fn("fk_6_newton", ANSMC_FN(fk), arg, res);
    t = (ansmc_real)0.5;
    arg[0] = &t; res[0] = td; res[1] = dtd; res[2] = ddtd;
    bench_fn("reference", ANSMC_FN(reference), arg, res);
    arg[0] = tm->X; arg[1] = dtheta_a; res[0] = M;
    bench_fn("mass_matrix", ANSMC_FN(mass_matrix), arg, res);
    res[0] = C;
    bench_fn("coriolis_matrix", ANSMC_FN(coriolis_matrix), arg, res);
    res[0] = M; res[1] = C;
    bench_fn("mass_and_coriolis", ANSMC_FN(mass_and_coriolis), arg, res);
    xc[3] = xc[11] = xc[19] = (ansmc_real)0.1;
    arg[0] = xc; arg[1] = td; arg[2] = dtd; arg[3] = ddtd; arg[4] = theta_a; arg[5] = dtheta_a;
    arg[6] = M; arg[7] = C; arg[8] = &h;
    res[0] = tau; res[1] = xc_next; res[2] = s; res[3] = f_hat;
    bench_fn("smc_step", ANSMC_FN(smc_step), arg, res);
    bench_fn("ansmc_pid_step", ANSMC_FN(ansmc_pid_step), arg, res);
    bench_fn("ansmc_itsm_step", ANSMC_FN(ansmc_itsm_step), arg, res);
    bench_math();
}

int main(void)
{
    static double xp[6];
    double theta[3], dtheta[3], tau_d[3], sum_e2[3] = {0.0, 0.0, 0.0};
    double fk_err = 0.0, fk_res = 0.0;
    ansmc_real theta_a[3], dtheta_a[3], tau[3], theta_d[3], dtheta_d[3], ddtheta_d[3];
    const ansmc_ctrl_telemetry_t* tm = ansmc_ctrl_telemetry();
    uint32_t t0, t1, stack = 0u;
    unsigned long k;
    int i, status;

    port_counter_start();
    t0 = port_counter_read();
    t1 = port_counter_read();
    overhead = port_counter_elapsed(t0, t1);

    plant_init(xp);
    plant_output(xp, theta, dtheta);
    for (i = 0; i < 3; ++i) {
        theta_a[i] = (ansmc_real)theta[i];
    }
    status = ansmc_ctrl_init(theta_a);
    printf("H %s %s %s %d %d %lu\n", port_name, ansmc_ctrl_name, PRECISION, ANSMC_HARNESS_STEPS,
           ANSMC_CTRL_FK_STEPS, (unsigned long)port_instructions_per_tick);
    {
        volatile double one = 1.0, small = 0x1.dba2f599ea5edp-33;
        printf("F");
        put_double(one - small);
        printf("\n");
    }
    printf("I %d", status);
    put_real(tm->fk_correction);
    printf("\n");

    for (k = 0; k < ANSMC_HARNESS_STEPS && status == ANSMC_CTRL_OK; ++k) {
        int painted;
        plant_output(xp, theta, dtheta);
        for (i = 0; i < 3; ++i) {
            theta_a[i] = (ansmc_real)theta[i];
            dtheta_a[i] = (ansmc_real)dtheta[i];
        }
        ansmc_ctrl_reference(theta_d, dtheta_d, ddtheta_d);
        painted = k % PAINT_EVERY == 0u && port_stack_paint(PAINT_BYTES);
        t0 = port_counter_read();
        ansmc_ctrl_control(theta_a, dtheta_a, theta_d, dtheta_d, ddtheta_d, tau);
        t1 = port_counter_read();
        if (painted && port_stack_used() > stack) {
            stack = port_stack_used();
        }
        printf("S %lu", k);
        for (i = 0; i < 3; ++i) {
            put_real(tau[i]);
        }
        for (i = 0; i < 3; ++i) {
            double e = wrap((double)tm->theta_d[i] - theta[i]);
            sum_e2[i] += e * e;
            put_double(e);
        }
        {
            double d_max = 0.0, r = fk_residual(theta_a, tm->X);
            for (i = 0; i < 3; ++i) {
                double d = fabs((double)tm->X[i] - xp[i]);
                d_max = d > d_max ? d : d_max;
            }
            put_double(d_max);
            fk_err = d_max > fk_err ? d_max : fk_err;
            fk_res = r > fk_res ? r : fk_res;
        }
        printf(" %lu\n", (unsigned long)(port_counter_elapsed(t0, t1) - overhead));
        for (i = 0; i < 3; ++i) {
            tau_d[i] = (double)tau[i];
        }
        plant_step(xp, tau_d, (double)k * H_S);
        status = tm->fault;
    }
    printf("R rms");
    for (i = 0; i < 3; ++i) {
        put_double(sqrt(sum_e2[i] / (double)(k > 0 ? k : 1)));
    }
    printf("\nR fk");
    put_double(fk_err);
    put_double(fk_res);
    printf("\nR stack %lu\n", (unsigned long)stack);
    bench_blocks(theta_a, dtheta_a);
    printf("E %d\n", status);
    return status;
}
