"""The controller component: what firmware links and calls from its timer interrupt.

For one robot, controller and precision, :func:`render_component` writes
``ansmc_ctrl_<controller>.h`` and ``.c`` beside the generated model and law:
plain C99, no heap, a caller-owned context, ``defaults`` / ``init`` / ``reset`` /
``step`` and a telemetry struct. One step: the measurement and the reference
checked (finite, within the configured limits), the pose estimated by warm-started
Newton FK (``fk_step``), the controller's model ``model_scale * (M, C)``
(``mass_and_coriolis``, which checks the pose), the angle error wrapped by a
bounded formula, the law with its gains as data (``<controller>_tunable_step``,
:mod:`ansmc.controllers.tunable`), the outputs checked, then the new state
committed and the torque saturated. Anything rejected leaves the learned state
(controller state and pose estimate) as it was, outputs the configured safe
torque and latches a fault with its reason until ``reset``.

The defaults are the robot's home pose, the controller's gains and initial state
(the gains it was built with), the paper scenario's sample time and controller
model scale; torque limits are a placeholder the integrator sets.
"""

from __future__ import annotations

import dataclasses
from itertools import groupby
from string import Template

import casadi as ca

from ansmc.controllers import get, make_controller
from ansmc.controllers.gains import Gains
from ansmc.controllers.tunable import gain_signs, gain_vector, tunable_fields, tunable_law
from ansmc.derive.casadi_model import ModelTerms, model_terms
from ansmc.geometry import Geometry

from .cfloat import to_single_precision
from .guards import pose_margins
from .spec import file_stem, symbol_prefix
from .templates import banner, c_comment

__all__ = ["COMPONENT_DEFAULTS", "CONTROL_INPUTS", "CONTROL_OUTPUTS", "component_stem", "control_function",
           "render_component"]

#: Defaults of the parameters the robot's files do not give: the paper scenario's sample
#: time and controller model (1 - delta, delta = 0.1), a torque limit well above the
#: scenario's peak (28 N m in its first second: no saturation there; set the motor's),
#: and the accepted measurement and reference ranges.
COMPONENT_DEFAULTS: dict[str, float] = {
    "h": 1e-3, "model_scale": 0.9, "tau_max": 100.0, "tau_safe": 0.0,
    "theta_limit": 64.0, "rate_limit": 1000.0, "accel_limit": 1.0e5,
}

#: Inputs and outputs of the component's kernel ``<controller>_control``.
CONTROL_INPUTS = ("X_fk", "theta_a", "dtheta_a", "theta_d", "dtheta_d", "ddtheta_d", "xc", "h", "gains",
                  "model_scale")
CONTROL_OUTPUTS = ("tau", "xc_next", "s", "f_hat", "cos_p", "parallel")


def control_function(geom: Geometry, controller: str, gains: Gains | None = None,
                     terms: ModelTerms | None = None) -> ca.Function:
    """The component's kernel: model, law and pose margins in one SX function.

    ``<controller>_control(X_fk, theta_a, dtheta_a, theta_d, dtheta_d, ddtheta_d, xc, h, gains,
    model_scale) -> (tau, xc_next, s, f_hat, cos_p, parallel)``: the sampled law of
    :func:`ansmc.controllers.tunable.tunable_law` with the controller's model
    ``model_scale * M(X_fk)`` and ``model_scale * C(X_fk, dtheta_a)`` entering as products
    (``C b`` costs less than forming ``C``), and the margins of :func:`~ansmc.codegen.guards.pose_margins`
    at ``X_fk``, all on shared kinematics. The component decides on the pose by the margins
    (``ansmc_pose_status``, the test of ``kinematics.check_pose``) and checks the outputs.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.codegen import control_function
    >>> f = control_function(ansmc.Geometry.table_i(), "smc")
    >>> f.name(), f.name_in()[:3], f.name_out()
    ('smc_control', ['X_fk', 'theta_a', 'dtheta_a'], ['tau', 'xc_next', 's', 'f_hat', 'cos_p', 'parallel'])
    """
    m = model_terms(geom) if terms is None else terms
    law, p, n_state = tunable_law(controller, gains)
    xc = ca.SX.sym("xc", n_state, 1)
    theta_a, theta_d, dtheta_d, ddtheta_d = (ca.SX.sym(n, 3) for n in ("theta_a", "theta_d", "dtheta_d", "ddtheta_d"))
    h, k = ca.SX.sym("h"), ca.SX.sym("model_scale")
    M_hat = k * m.M
    tau, dxc, s, f_hat = law(xc, theta_d, dtheta_d, ddtheta_d, theta_a, m.dtheta_a,
                             lambda a: ca.mtimes(M_hat, a), lambda b: k * m.coriolis_times(b))
    cos_p, parallel = pose_margins(geom, m)(m.X)
    return ca.Function(f"{controller}_control",
                       [m.X, theta_a, m.dtheta_a, theta_d, dtheta_d, ddtheta_d, xc, h, p, k],
                       [tau, xc + h * dxc, s, f_hat, cos_p, parallel], list(CONTROL_INPUTS),
                       list(CONTROL_OUTPUTS), {"cse": True})


def component_stem(controller: str) -> str:
    """File name of the component without extension: ``ansmc_ctrl_<controller>``."""
    return f"ansmc_ctrl_{controller}"


def _c_name(path: str) -> str:
    return path.split(".")[-1]


#: The C test of each rule of :data:`ansmc.controllers.tunable.SIGNS` (``non_negative`` is
#: emitted only where a controller needs it: -Wunused-function).
_SIGN_CHECK = {"positive": "positive", "non-negative": "non_negative", "finite": "finite"}
_NON_NEGATIVE = r"""
static int non_negative(const ${R}* v, int n)
{
    int i, ok = 1;
    for (i = 0; i < n; ++i) {
        ok &= v[i] >= 0 && isfinite(v[i]);
    }
    return ok;
}
"""


def _gains_check(signs: list[str], macro_prefix: str) -> str:
    """The C expression checking ``ctx->gains`` in init: each run of fields with one rule of
    :func:`~ansmc.controllers.tunable.gain_signs` (``signs``, in field order) by its test (one
    rule, or none: one call)."""
    runs = [(sign, 3 * len(list(group))) for sign, group in groupby(signs)]
    if len(runs) <= 1:
        return f"{_SIGN_CHECK[runs[0][0] if runs else 'positive']}(ctx->gains, {macro_prefix}NGAINS)"
    starts = [sum(n for _, n in runs[:k]) for k in range(len(runs))]
    return " && ".join(f"{_SIGN_CHECK[sign]}(ctx->gains{f' + {at}' if at else ''}, {n})"
                       for (sign, n), at in zip(runs, starts))


def _list(values: object) -> str:
    return "{" + ", ".join(repr(float(v)) for v in values) + "}"  # type: ignore[attr-defined]


_HEADER = Template(r"""
#ifndef ${GUARD}
#define ${GUARD}

#include <stdint.h>

#include "ansmc_model.h"
#include "${law_stem}.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Controller state length (0 for smc: the arrays keep one unused element, C has no empty arrays). */
#define ${BU}NXC ${nxc}
#define ${BU}NXC_ALLOC ${nxc_alloc}
/* Length of the gains vector the law takes (the fields of ${base}_gains_t, in order). */
#define ${BU}NGAINS ${ngains}
#define ${BU}NGAINS_ALLOC ${ngains_alloc}
/* Newton FK steps from params.X0 at the first step after init or reset (cold start), at most;
   also the largest params.fk_steps. Compile-time: it bounds a step. */
#define ${BU}FK_COLD_STEPS 20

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

#ifndef ${PU}CTRL_TYPES
#define ${PU}CTRL_TYPES
/* What the sensors give, each sample. */
typedef struct {
    ${R} theta_a[3];  /* active joint angles, rad (absolute; any multiple of 2 pi within theta_limit) */
    ${R} dtheta_a[3]; /* active joint rates, rad/s */
} ${P}ctrl_measurement_t;

/* The desired motion at this sample, in the active joints (the caller's trajectory generator). */
typedef struct {
    ${R} theta_d[3];   /* rad; the error theta_d - theta_a is wrapped to [-pi, pi) */
    ${R} dtheta_d[3];  /* rad/s */
    ${R} ddtheta_d[3]; /* rad/s^2 */
} ${P}ctrl_reference_t;

/* The signals of the last step, read-only. */
typedef struct {
    uint32_t tick;           /* steps since init() or reset() */
    int fault;               /* ANSMC_CTRL_OK or the latched ANSMC_CTRL_FAULT_ */
    int status;              /* the ANSMC_STATUS_ of the generated function that rejected (latched) */
    uint32_t saturated;      /* bit i: joint i's torque was clipped to tau_max[i] this step */
    ${R} X[3];               /* platform pose estimate (x, y, phi), m, m, rad */
    ${R} fk_correction;      /* size of the last Newton correction, m */
    ${R} s[3];               /* sliding variable, rad/s */
    ${R} f_hat[3];           /* network estimate of the lumped uncertainty, N m (0 for smc) */
    ${R} tau[3];             /* the torques returned, N m */
} ${P}ctrl_telemetry_t;
#endif

/* The gains of ${ctrl} that are data (the law's input 'gains', in this order). Compiled in:
   ${structure}. */
typedef struct {
${gain_fields}
} ${base}_gains_t;

/* Parameters: ${base}_defaults() fills them; change any before init(). */
typedef struct {
    ${base}_gains_t gains;
    ${R} xc0[${BU}NXC_ALLOC]; /* controller state at init/reset: ${layout} */
    ${R} model_scale;     /* the controller's model is model_scale * (M, C), 1 (0.9 in the paper) */
    ${R} h;               /* sample time, s (the rate step() is called at) */
    ${R} tau_max[3];      /* torque saturation |tau_i| <= tau_max[i], N m, > 0 */
    ${R} tau_safe[3];     /* torque output while faulted, N m (|tau_safe| <= tau_max; 0 by default) */
    ${R} theta_limit;     /* accepted |theta_a|, |theta_d|, rad, in (0, 1e4] */
    ${R} rate_limit;      /* accepted |dtheta_a|, |dtheta_d|, rad/s */
    ${R} accel_limit;     /* accepted |ddtheta_d|, rad/s^2 */
    ${R} X0[3];           /* cold-start pose of the FK (the robot's home), m, m, rad */
    int fk_steps;         /* Newton FK steps per sample from the previous pose, 1..${BU}FK_COLD_STEPS
                             (1 at 1 kHz: the pose moves little in a sample) */
} ${base}_params_t;

/* The context: caller-owned (static, or on a stack that outlives its use), opaque. */
typedef struct {
    ${base}_params_t p;
    ${R} gains[${BU}NGAINS_ALLOC];
    ${R} xc[2][${BU}NXC_ALLOC]; /* controller state, ping-pong: xc[cur] now */
    unsigned cur;
    int pose_valid;           /* 0: the next step cold-starts the FK from p.X0 */
    ${R} X[3];                /* pose estimate of the last accepted step */
    ${P}ctrl_telemetry_t tm;
    uint32_t magic;
} ${base}_t;

/* The defaults: ${defaults_doc}. */
void ${base}_defaults(${base}_params_t* params);

/*
 * Check params and set up ctx (params are copied; ctx is written whole). Returns ANSMC_CTRL_OK,
 * or ANSMC_CTRL_FAULT_PARAMS (a value not finite or out of its range): then every step outputs
 * zero torque and returns it until a successful init().
 */
int ${base}_init(${base}_t* ctx, const ${base}_params_t* params);

/* Back to the state of init(): xc = xc0, FK cold start at the next step, fault cleared (not
   FAULT_PARAMS). Returns the fault left (ANSMC_CTRL_OK normally). */
int ${base}_reset(${base}_t* ctx);

/*
 * Optional, before the first step (outside the interrupt): the FK cold start from params.X0 at
 * the measured angles, so that the first step costs what the others do. Returns ANSMC_CTRL_OK,
 * or a latched fault (FAULT_MEASUREMENT, FAULT_FK). Without it the first step does the same.
 */
int ${base}_start(${base}_t* ctx, const ${P}ctrl_measurement_t* meas);

/*
 * One sample: writes tau[3] (N m) and returns ANSMC_CTRL_OK or the latched fault. Bounded time
 * for every bit pattern of the inputs (no data-dependent loop; the first step after init/reset
 * runs up to ${BU}FK_COLD_STEPS Newton steps, the others params.fk_steps). A rejected input or
 * result leaves the controller state and the pose estimate bit for bit as they were, writes
 * params.tau_safe and latches the fault. The torque is saturated to +-tau_max.
 * Aliasing: tau must not overlap *ctx, *meas or *ref; meas and ref may overlap each other.
 * Not reentrant for one ctx; distinct contexts are independent.
 */
int ${base}_step(${base}_t* ctx, const ${P}ctrl_measurement_t* meas, const ${P}ctrl_reference_t* ref,
${pad}${R} tau[3]);

/* The signals of the last step. */
const ${P}ctrl_telemetry_t* ${base}_telemetry(const ${base}_t* ctx);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* ${GUARD} */
""")

_SOURCE = Template(r"""
#include "${stem}.h"

#include <math.h>
#include <stddef.h>

/* IEEE arithmetic required: the checks below test for NaN and infinities. */
#if defined(__FAST_MATH__) || (defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__)
#error "ansmc: built with -ffast-math or -ffinite-math-only: the component's NaN/infinity checks would fold to constants and reject nothing; build without them (-fno-fast-math -fno-finite-math-only)"
#endif

#define MAGIC 0x616e736du
/* Cold-start convergence: the Newton correction at most this (m), a few units of rounding. */
#define FK_CONVERGED ${fk_converged}
#define TWO_PI_R 6.28318530717958647692
#define INV_TWO_PI_R 0.15915494309189533577

static const ${base}_params_t defaults = {
    {${gain_values}},
    ${xc0},
    ${model_scale}, ${h}, ${tau_max}, ${tau_safe},
    ${theta_limit}, ${rate_limit}, ${accel_limit}, ${X0}, 1};

void ${base}_defaults(${base}_params_t* params)
{
    *params = defaults;
}

/* Every v[i] finite with |v[i]| <= limit (NaN fails the comparison). */
static int within(const ${R}* v, int n, ${R} limit)
{
    int i, ok = 1;
    for (i = 0; i < n; ++i) {
        ok &= fabs(v[i]) <= limit;
    }
    return ok;
}

/* Every v[i] finite. */
static int finite(const ${R}* v, int n)
{
    int i, ok = 1;
    for (i = 0; i < n; ++i) {
        ok &= isfinite(v[i]) != 0;
    }
    return ok;
}

static int positive(const ${R}* v, int n)
{
    int i, ok = 1;
    for (i = 0; i < n; ++i) {
        ok &= v[i] > 0 && isfinite(v[i]);
    }
    return ok;
}
${non_negative}
static int valid(const ${base}_params_t* p)
{
    int i, ok = positive(p->tau_max, 3) &&
                positive(&p->model_scale, 1) && positive(&p->h, 1) && positive(&p->rate_limit, 1) &&
                positive(&p->accel_limit, 1) && positive(&p->theta_limit, 1) && p->theta_limit <= 1e4 &&
                p->h <= 1e3 && p->model_scale <= 1e3 &&
                within(p->X0, 3, 1e30) && within(p->xc0, ${BU}NXC_ALLOC, 1e30) && p->fk_steps >= 1 &&
                p->fk_steps <= ${BU}FK_COLD_STEPS;
    for (i = 0; i < 3 && ok; ++i) {
        ok = fabs(p->tau_safe[i]) <= p->tau_max[i];
    }
    return ok;
}

int ${base}_init(${base}_t* ctx, const ${base}_params_t* params)
{
    int i;
    ctx->p = *params;
    ctx->magic = MAGIC;
    for (i = 0; i < 3; ++i) {
${pack}
    }
    if (!(valid(params) && ${gains_check})) {
        for (i = 0; i < 3; ++i) {
            ctx->p.tau_safe[i] = 0;
        }
        ${base}_reset(ctx);
        ctx->tm.fault = ANSMC_CTRL_FAULT_PARAMS;
        return ANSMC_CTRL_FAULT_PARAMS;
    }
    ctx->tm.fault = ANSMC_CTRL_OK;
    return ${base}_reset(ctx);
}

int ${base}_reset(${base}_t* ctx)
{
    int i;
    if (ctx->magic != MAGIC) {
        return ANSMC_CTRL_FAULT_UNINITIALISED;
    }
    for (i = 0; i < ${BU}NXC_ALLOC; ++i) {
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
static ${R} wrap(${R} a)
{
    const ${R} t = a * INV_TWO_PI_R + 0.5;
    int k = (int)t;          /* truncation; |t| < 4e3 */
    k -= (${R})k > t;        /* floor */
    return a - (${R})k * TWO_PI_R;
}

/* One Newton FK step from X to X_next; returns the generated function's status. */
static int newton(const ${R} theta_a[3], const ${R} X[3], ${R} X_next[3], ${R}* correction)
{
    const ${R}* arg[${P}fk_step_SZ_ARG];
    ${R}* res[${P}fk_step_SZ_RES];
    ${R} size = 0;
    int j, status;
    arg[0] = theta_a;
    arg[1] = X;
    res[0] = X_next;
    status = ${P}fk_step(arg, res, NULL, NULL, 0);
    for (j = 0; j < 3; ++j) {
        const ${R} d = fabs(X_next[j] - X[j]);
        size = d > size ? d : size;
    }
    *correction = size;
    return status;
}

/* The pose estimate for this sample: warm (FK_STEPS from ctx->X) or cold (from X0 until
   converged, at most FK_COLD_STEPS). Returns a fault or ANSMC_CTRL_OK. */
static int estimate_pose(${base}_t* ctx, const ${R} theta_a[3], ${R} X[3])
{
    ${R} from[3], correction = 0;
    int i, j, status = ANSMC_STATUS_OK, cold = !ctx->pose_valid;
    const int steps = cold ? ${BU}FK_COLD_STEPS : ctx->p.fk_steps;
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

static int latch(${base}_t* ctx, int reason)
{
    if (ctx->tm.fault == ANSMC_CTRL_OK) {
        ctx->tm.fault = reason;
    }
    return ctx->tm.fault;
}

int ${base}_start(${base}_t* ctx, const ${P}ctrl_measurement_t* meas)
{
    ${R} theta_a[3], X[3];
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

static int fault(${base}_t* ctx, int reason, ${R} tau[3])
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

int ${base}_step(${base}_t* ctx, const ${P}ctrl_measurement_t* meas, const ${P}ctrl_reference_t* ref,
${pad}${R} tau[3])
{
    const ${R}* arg[${P}${ctrl}_control_SZ_ARG];
    ${R}* res[${P}${ctrl}_control_SZ_RES];
    ${R} theta_a[3], dtheta_a[3], theta_d[3], dtheta_d[3], ddtheta_d[3], X[3];
    ${R} out[3], s[3], f_hat[3], cos_p[3], parallel;
    ${R}* xc_next;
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
    arg[6] = ${BU}NXC > 0 ? ctx->xc[ctx->cur] : NULL;
    arg[7] = &ctx->p.h;
    arg[8] = ctx->gains;
    arg[9] = &ctx->p.model_scale;
    res[0] = out;
    res[1] = ${BU}NXC > 0 ? xc_next : NULL;
    res[2] = s;
    res[3] = f_hat;
    res[4] = cos_p;
    res[5] = &parallel;
    ${P}${ctrl}_control(arg, res, NULL, NULL, 0);
    status = ansmc_pose_status(cos_p, parallel);
    if (status != ANSMC_STATUS_OK) {
        ctx->tm.status = status;
        return fault(ctx, ANSMC_CTRL_FAULT_POSE, tau);
    }
    if (!(finite(out, 3) & finite(xc_next, ${BU}NXC) & finite(s, 3) & finite(f_hat, 3))) {
        ctx->tm.status = ANSMC_STATUS_NONFINITE_OUTPUT;
        return fault(ctx, ANSMC_CTRL_FAULT_OUTPUT, tau);
    }
    /* Accepted: commit the state, saturate, report. */
    ctx->cur ^= 1u;
    ctx->pose_valid = 1;
    for (i = 0; i < 3; ++i) {
        const ${R} lim = ctx->p.tau_max[i];
        ${R} t = out[i];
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

const ${P}ctrl_telemetry_t* ${base}_telemetry(const ${base}_t* ctx)
{
    return &ctx->tm;
}
""")


def render_component(geom: Geometry, controller: str, real: str, gains: Gains | None = None,
                     ) -> dict[str, str]:
    """The component's header and source for one robot, controller and precision.

    Parameters
    ----------
    geom : Geometry
    controller : str
        A registered controller (``"smc"``, ``"ansmc_pid"``, ``"ansmc_itsm"``...); its
        ``ControllerType.tunable`` gains are the fields of ``<base>_gains_t``.
    real : {"double", "float"}
    gains : Gains, optional
        The defaults of the gains and of xc0 (Table II when None).

    Returns
    -------
    dict
        ``{"<real>/ansmc_ctrl_<controller>.h": text, "<real>/ansmc_ctrl_<controller>.c": text}``.
    """
    ctrl = make_controller(controller, gains)
    prefix = symbol_prefix(geom)
    stem = component_stem(controller)
    base = f"{prefix}{controller}_ctrl"
    fields = tunable_fields(controller)
    docs, signs = get(controller).tunable, list(gain_signs(controller).values())
    values = gain_vector(controller, ctrl.gains)
    xc0 = ctrl.initial_state() if ctrl.n_state else [0.0]
    d = COMPONENT_DEFAULTS
    g = ctrl.gains
    # Compiled in: the gains' own values not taken as data (the ITSM exponents and eps, the CTC's
    # hold...), and the network's structure; its initial weights and K0 are xc0.
    structure = ", ".join(f"{f.name} = {getattr(g, f.name)!r}" for f in dataclasses.fields(g)
                          if f.name not in fields and not dataclasses.is_dataclass(getattr(g, f.name)))
    if hasattr(g, "rbf"):
        structure += (", " if structure else "") + f"RBF width {g.rbf.width!r}, centres {list(g.rbf.centers)!r}"
    layout = (", ".join(f"{k} = xc[{sl.start}:{sl.stop}]" for k, sl in ctrl.layout.items())
              if ctrl.n_state else f"none ({controller} has no state)")
    subs = {
        "GUARD": f"{base.upper()}_H", "P": prefix, "PU": prefix.upper(), "BU": base.upper() + "_",
        "base": base, "ctrl": controller, "stem": stem, "law_stem": file_stem(controller), "R": real,
        "nxc": ctrl.n_state, "nxc_alloc": max(ctrl.n_state, 1), "ngains": len(values), "ngains_alloc": max(len(values), 1),
        "gain_fields": "\n".join(f"    {real} {_c_name(f)}[3]; /* {docs[f]} */"
                                 for f in fields) or f"    {real} unused; /* no tunable gains: all compiled in */",
        "structure": structure or "nothing", "layout": layout,
        "defaults_doc": (f"the gains and xc0 of {controller} as generated ({type(g).__name__}), X0 = the home "
                         f"pose of {geom.name}, h = {d['h']!r} s, model_scale = {d['model_scale']!r}, tau_max = "
                         f"{d['tau_max']!r} N m (a placeholder: set the motors'), tau_safe = 0, theta_limit = "
                         f"{d['theta_limit']!r} rad, rate_limit = {d['rate_limit']!r} rad/s, accel_limit = "
                         f"{d['accel_limit']!r} rad/s^2, fk_steps = 1"),
        "pad": " " * len(f"int {base}_step("),
        "gains_check": _gains_check(signs, base.upper() + "_"),
        "non_negative": Template(_NON_NEGATIVE).substitute(R=real) if "non-negative" in signs else "",
        "pack": "\n".join(f"        ctx->gains[{3 * k} + i] = params->gains.{_c_name(f)}[i];"
                           for k, f in enumerate(fields)),
        "gain_values": ", ".join(_list(values[3 * k:3 * k + 3]) for k in range(len(fields))) or "0",
        "xc0": _list(xc0), "model_scale": repr(d["model_scale"]), "h": repr(d["h"]),
        "tau_max": _list([d["tau_max"]] * 3), "tau_safe": _list([d["tau_safe"]] * 3),
        "theta_limit": repr(d["theta_limit"]), "rate_limit": repr(d["rate_limit"]),
        "accel_limit": repr(d["accel_limit"]), "X0": _list(geom.home),
        "fk_converged": "1e-6" if real == "float" else "1e-12",
    }
    files = {}
    for ext, template in ((".h", _HEADER), (".c", _SOURCE)):
        name = f"{stem}{ext}"
        text = c_comment(banner(geom, name, real) + [
            "", f"The {controller} controller component of {geom.name}: see README.md (Controller component)."
        ]) + template.substitute(subs)
        if real == "float":
            text = to_single_precision(text)
        files[f"{real}/{name}"] = text
    return files
