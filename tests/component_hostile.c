/*
 * component_hostile.c: hostile measurements and references through the controller component
 * (tests/test_component.py builds it for the host and for the emulated Cortex-M4F).
 *
 * The controller: -DCTRL_SMC, -DCTRL_ANSMC_PID, -DCTRL_COMPUTED_TORQUE, -DCTRL_SUPER_TWISTING or
 * ansmc_itsm; the precision: the generated
 * folder on the include path. A context learns for WARMUP good samples along a small motion
 * about home; then each case starts from that context, corrupts some of the 15 input values
 * (NaN, +-inf, +-1e38, huge, denormal, random bit patterns, beyond a limit) and steps once.
 * Checked per case: the step returns; the torque is finite and within +-tau_max; a rejected
 * case returns the latched fault of the right reason (MEASUREMENT when a measured value is
 * bad, else REFERENCE when a reference value is, else FK, POSE or OUTPUT), outputs tau_safe
 * and leaves the learned state (controller state, pose estimate, flags) bit for bit as it was;
 * every RESET_EVERY cases reset() recovers (a good step is accepted after it).
 * With -DFENV_CHECK (host): finite inputs within the limits raise no FE_INVALID, FE_DIVBYZERO
 * or FE_OVERFLOW flag (errors of exactly 0 and denormal errors included).
 * Prints one line: R <cases> <failures> <ok> <measurement> <reference> <fk> <pose> <output>
 * <recovered> <fenv cases> <fenv flagged>, and the first failures as F lines.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#ifdef FENV_CHECK
#include <fenv.h>
#endif

#if defined(CTRL_SMC)
#include "ansmc_ctrl_smc.h"
#define CTRL(name) ANSMC_FN(smc_ctrl##name)
#elif defined(CTRL_ANSMC_PID)
#include "ansmc_ctrl_ansmc_pid.h"
#define CTRL(name) ANSMC_FN(ansmc_pid_ctrl##name)
#elif defined(CTRL_COMPUTED_TORQUE)
#include "ansmc_ctrl_computed_torque.h"
#define CTRL(name) ANSMC_FN(computed_torque_ctrl##name)
#define NAN_GAIN kp
#elif defined(CTRL_SUPER_TWISTING)
#include "ansmc_ctrl_super_twisting.h"
#define CTRL(name) ANSMC_FN(super_twisting_ctrl##name)
#else
#include "ansmc_ctrl_ansmc_itsm.h"
#define CTRL(name) ANSMC_FN(ansmc_itsm_ctrl##name)
#endif

/* The robot, as firmware/gen/ansmc_robot.h names it: -D'ANSMC_FN(name)=ansmc_<robot>_##name'
   -DANSMC_ROBOT_REAL=float -DANSMC_ROBOT_FLOAT for another; the paper's by default. */
#ifndef ANSMC_FN
#define ANSMC_FN(name) ansmc_table_i_##name
#define ANSMC_ROBOT_REAL ANSMC_TABLE_I_REAL
#if defined(ANSMC_TABLE_I_FLOAT)
#define ANSMC_ROBOT_FLOAT 1
#endif
#endif

/* A run-time gain of the controller that init() must refuse as NaN. */
#ifndef NAN_GAIN
#define NAN_GAIN H
#endif

#ifndef CASES
#define CASES 100000
#endif
#define WARMUP 300
#define RESET_EVERY 97

typedef ANSMC_ROBOT_REAL real;
typedef ANSMC_FN(ctrl_measurement_t) meas_t;
typedef ANSMC_FN(ctrl_reference_t) ref_t;
#define NXC_ALLOC (sizeof(((CTRL(_t)*)0)->xc[0]) / sizeof(real))

static uint32_t rng_state = 0x12345678u;

static uint32_t rnd(void)
{
    uint32_t x = rng_state;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    rng_state = x;
    return x;
}

/* Uniform in [-1, 1). */
static real unit(void)
{
    return (real)((double)rnd() / 2147483648.0 - 1.0);
}

static real bits(void)
{
    real v;
#if defined(ANSMC_ROBOT_FLOAT)
    uint32_t u = rnd();
#else
    uint64_t u = ((uint64_t)rnd() << 32) | rnd();
#endif
    memcpy(&v, &u, sizeof v);
    return v;
}

/* A hostile value of one of nine kinds (some are finite and within the limits: denormals,
   random bit patterns that happen to be small). */
static real hostile(real limit)
{
    const real sign = (rnd() & 1u) ? (real)1 : (real)-1;
    switch (rnd() % 9u) {
        case 0: return (real)NAN;
        case 1: return (real)INFINITY;
        case 2: return -(real)INFINITY;
        case 3: return sign * (real)1e38;
#if defined(ANSMC_ROBOT_FLOAT)
        case 4: return sign * FLT_MAX;
        case 5: return sign * FLT_MIN / (real)(2u << (rnd() % 20u)); /* denormal */
#else
        case 4: return sign * DBL_MAX;
        case 5: return sign * DBL_MIN / (real)(2u << (rnd() % 20u)); /* denormal */
#endif
        case 6: return bits();
        case 7: return sign * limit * (real)1.5;
        default: return sign * (real)1e9;
    }
}

/* Good inputs at sample k: a small motion about the home joint angles. */
static void good(const real home[3], unsigned k, meas_t* m, ref_t* r)
{
    const real t = (real)(k % 1000u) * (real)0.001;
    int i;
    for (i = 0; i < 3; ++i) {
        const real w = (real)(2 + i), a = (real)0.02;
        r->theta_d[i] = home[i] + a * (real)sin((double)(w * t));
        r->dtheta_d[i] = a * w * (real)cos((double)(w * t));
        r->ddtheta_d[i] = -a * w * w * (real)sin((double)(w * t));
        m->theta_a[i] = r->theta_d[i] + (real)0.001 * unit();
        m->dtheta_a[i] = r->dtheta_d[i] + (real)0.01 * unit();
    }
}

static int bad(real v, real limit)
{
    return !(fabs((double)v) <= (double)limit);
}

/* What must be bit-identical after a rejected step. */
typedef struct {
    real xc[NXC_ALLOC];
    real X[3];
    unsigned cur;
    int pose_valid;
} learned_t;

static learned_t learned(const CTRL(_t)* c)
{
    learned_t s;
    memset(&s, 0, sizeof s);
    memcpy(s.xc, c->xc[c->cur], sizeof s.xc);
    memcpy(s.X, c->X, sizeof s.X);
    s.cur = c->cur;
    s.pose_valid = c->pose_valid;
    return s;
}

static unsigned long failures;

static void fail(unsigned long n, const char* what, int ret)
{
    if (++failures <= 10u) {
        printf("F %lu %s %d\n", n, what, ret);
    }
}

int main(void)
{
    static CTRL(_t) base, c;
    CTRL(_params_t) p;
    meas_t m;
    ref_t r;
    real home[3], tau[3];
    unsigned long n, count[8] = {0, 0, 0, 0, 0, 0, 0, 0}, recovered = 0, fenv_cases = 0, flagged = 0;
    unsigned k;
    int i, ret;

    CTRL(_defaults)(&p);
    {
        const real* arg[ANSMC_FN(ik_SZ_ARG)];
        real* res[ANSMC_FN(ik_SZ_RES)];
        arg[0] = p.X0;
        res[0] = home;
        res[1] = NULL;
        ANSMC_FN(ik)(arg, res, NULL, NULL, 0);
    }
    /* A context never initialised, and parameters init() must refuse. */
    memset(&c, 0, sizeof c);
    good(home, 0u, &m, &r);
    tau[0] = tau[1] = tau[2] = (real)1;
    if (CTRL(_step)(&c, &m, &r, tau) != ANSMC_CTRL_FAULT_UNINITIALISED || tau[0] != 0 || tau[1] != 0 || tau[2] != 0) {
        fail(0u, "uninitialised context", -1);
    }
    {
        CTRL(_params_t) q = p;
        q.tau_max[1] = -(real)1;
        q.tau_safe[0] = (real)NAN;
        if (CTRL(_init)(&c, &q) != ANSMC_CTRL_FAULT_PARAMS || CTRL(_reset)(&c) != ANSMC_CTRL_FAULT_PARAMS ||
            CTRL(_step)(&c, &m, &r, tau) != ANSMC_CTRL_FAULT_PARAMS || tau[0] != 0 || tau[1] != 0 || tau[2] != 0) {
            fail(0u, "bad parameters accepted", -1);
        }
        q = p;
        q.gains.NAN_GAIN[2] = (real)NAN;
        if (CTRL(_init)(&c, &q) != ANSMC_CTRL_FAULT_PARAMS) {
            fail(0u, "NaN gain accepted", -1);
        }
    }
    if (CTRL(_init)(&base, &p) != ANSMC_CTRL_OK) {
        printf("F 0 init %d\n", base.tm.fault);
        return 1;
    }
    for (k = 0; k < WARMUP; ++k) {
        good(home, k, &m, &r);
        ret = CTRL(_step)(&base, &m, &r, tau);
        if (ret != ANSMC_CTRL_OK) {
            printf("F %u warmup %d\n", k, ret);
            return 1;
        }
    }

    for (n = 0; n < CASES; ++n) {
        const real lim[5] = {p.theta_limit, p.rate_limit, p.theta_limit, p.rate_limit, p.accel_limit};
        real* field[5];
        int meas_bad = 0, ref_bad = 0, corrupt = 0;
        learned_t before;
        c = base;
        if (n % 101u == 0u) {
            CTRL(_reset)(&c); /* some cases from a cold start */
        }
        good(home, (unsigned)n, &m, &r);
        field[0] = m.theta_a;
        field[1] = m.dtheta_a;
        field[2] = r.theta_d;
        field[3] = r.dtheta_d;
        field[4] = r.ddtheta_d;
        /* 1 to 3 values corrupted; every 8th case only the reference. */
        while (corrupt == 0) {
            int j;
            for (j = 0; j < 1 + (int)(rnd() % 3u); ++j) {
                const unsigned f = n % 8u == 7u ? 2u + rnd() % 3u : rnd() % 5u;
                field[f][rnd() % 3u] = hostile(lim[f]);
                corrupt = 1;
            }
        }
        for (i = 0; i < 3; ++i) {
            meas_bad |= bad(m.theta_a[i], p.theta_limit) | bad(m.dtheta_a[i], p.rate_limit);
            ref_bad |= bad(r.theta_d[i], p.theta_limit) | bad(r.dtheta_d[i], p.rate_limit) |
                       bad(r.ddtheta_d[i], p.accel_limit);
        }
        before = learned(&c);
        ret = CTRL(_step)(&c, &m, &r, tau);
        for (i = 0; i < 3; ++i) {
            if (!isfinite(tau[i]) || !(fabs((double)tau[i]) <= (double)p.tau_max[i])) {
                fail(n, "torque", ret);
            }
        }
        if (ret < 0 || ret > ANSMC_CTRL_FAULT_OUTPUT) {
            fail(n, "return", ret);
            continue;
        }
        count[ret]++;
        if (meas_bad && ret != ANSMC_CTRL_FAULT_MEASUREMENT) {
            fail(n, "measurement not rejected", ret);
        } else if (!meas_bad && ref_bad && ret != ANSMC_CTRL_FAULT_REFERENCE) {
            fail(n, "reference not rejected", ret);
        }
        if (ret != ANSMC_CTRL_OK) {
            learned_t after = learned(&c);
            if (memcmp(&before, &after, sizeof before) != 0) {
                fail(n, "learned state changed", ret);
            }
            if (c.tm.fault != ret || CTRL(_telemetry)(&c)->fault != ret) {
                fail(n, "fault not latched", ret);
            }
            for (i = 0; i < 3; ++i) {
                if (memcmp(&tau[i], &p.tau_safe[i], sizeof tau[i]) != 0) {
                    fail(n, "not the safe torque", ret);
                }
            }
            if (n % RESET_EVERY == 0u) {
                good(home, (unsigned)n, &m, &r);
                if (CTRL(_step)(&c, &m, &r, tau) != ret) {
                    fail(n, "fault not kept", ret);
                }
                if (CTRL(_reset)(&c) == ANSMC_CTRL_OK && CTRL(_step)(&c, &m, &r, tau) == ANSMC_CTRL_OK) {
                    recovered++;
                } else {
                    fail(n, "reset did not recover", ret);
                }
            }
        }
    }

#ifdef FENV_CHECK
    /* Finite inputs within the limits, errors of exactly 0 and denormal ones included. */
    for (n = 0; n < CASES / 10u; ++n) {
        c = base;
        good(home, (unsigned)n, &m, &r);
        for (i = 0; i < 3; ++i) {
            switch (rnd() % 4u) {
                case 0: r.theta_d[i] = m.theta_a[i]; break;                       /* e = 0 */
                case 1: r.theta_d[i] = m.theta_a[i] + (real)1e-30 * unit(); break; /* tiny */
                case 2: r.theta_d[i] = m.theta_a[i] + (real)0.5 * unit(); break;
                default: r.theta_d[i] = m.theta_a[i] + (real)3 * unit(); break; /* large: |e| > 1 */
            }
            m.dtheta_a[i] = (real)2 * unit();
            r.dtheta_d[i] = (n % 5u == 0u) ? m.dtheta_a[i] : (real)2 * unit();
        }
        feclearexcept(FE_ALL_EXCEPT);
        ret = CTRL(_step)(&c, &m, &r, tau);
        fenv_cases++;
        if (fetestexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW)) {
            flagged++;
            if (flagged <= 5u) {
                printf("F %lu fenv %d %d %d\n", n, !!fetestexcept(FE_INVALID), !!fetestexcept(FE_DIVBYZERO),
                       !!fetestexcept(FE_OVERFLOW));
            }
        }
        if (ret != ANSMC_CTRL_OK) {
            fail(n, "in-range input rejected", ret);
        }
    }
#endif
    printf("R %lu %lu %lu %lu %lu %lu %lu %lu %lu %lu %lu\n", (unsigned long)CASES, failures, count[0],
           count[ANSMC_CTRL_FAULT_MEASUREMENT], count[ANSMC_CTRL_FAULT_REFERENCE], count[ANSMC_CTRL_FAULT_FK],
           count[ANSMC_CTRL_FAULT_POSE], count[ANSMC_CTRL_FAULT_OUTPUT], recovered, fenv_cases, flagged);
    return failures != 0u;
}
