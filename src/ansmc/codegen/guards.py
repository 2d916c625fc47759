"""Checked entry points: every exported C function validates its inputs and outputs.

CasADi's generated body of a function stays a private ``static int casadi_fN(...)``;
the exported ``<symbol>`` with the same signature wraps it and returns a status
(:data:`STATUSES`), in this order:

1. every input finite, else ``ANSMC_STATUS_NONFINITE_INPUT``;
2. an input named ``X`` (a platform pose; not fk_step's iterate, :data:`NOT_A_POSE`)
   reachable and clear of both singularity types, by the group's ``pose_margins`` function (:func:`pose_margins`), else
   ``ANSMC_STATUS_UNREACHABLE`` or ``ANSMC_STATUS_SINGULAR`` (the thresholds of
   :func:`ansmc.kinematics.check_pose`);
3. the body evaluated; an output named ``residual`` (``fk``) at most
   ``ANSMC_FK_TOLERANCE``, else ``ANSMC_STATUS_FK_NOT_CONVERGED``;
4. every output finite, else ``ANSMC_STATUS_NONFINITE_OUTPUT``.

When step 1 or 2 fails the body is not evaluated and every output is set to NaN
(a caller that ignores the status cannot mistake stale values for results);
when 3 or 4 fails the outputs are as computed (fk's residual tells by how much).
Joint-angle inputs (``fk``) are checked through the residual, controller and
closed-loop steps for finiteness only: a finiteness check costs a comparison per
real, so the closed loop keeps its speed.

The status codes and the thresholds are written once, into every group header
(:func:`status_block`, one include guard), so each header stands alone.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import casadi as ca

from ansmc.derive.casadi_model import ModelTerms
from ansmc.geometry import Geometry
from ansmc.kinematics import PARALLEL_THRESHOLD, SERIAL_THRESHOLD

from .cfloat import float_literal

__all__ = ["FK_TOLERANCE", "NOT_A_POSE", "POSE_INPUT", "POSE_MARGINS", "checks_pose", "STATUSES", "Status", "add_guards", "pose_margins",
           "status_block", "statuses_of"]

#: Largest fk residual (max |wrap(theta_a - IK(X))|, rad) accepted, per precision: a
#: converged Newton iteration ends at rounding level (~1e-16 in double, ~1e-7 in float).
FK_TOLERANCE: dict[str, float] = {"double": 1e-9, "float": 1e-4}
#: Name of the inputs that are platform poses, checked for reach and singularity.
POSE_INPUT = "X"
#: Name of the function a group with pose inputs must hold.
POSE_MARGINS = "pose_margins"
#: Name of the output checked against FK_TOLERANCE.
_RESIDUAL = "residual"
#: Functions whose input X is not a pose to validate: the margins measure it, and
#: fk_step's X is a Newton iterate (an unreachable one gives NaN: NONFINITE_OUTPUT;
#: callers check the converged pose through fk's residual or the model functions).
NOT_A_POSE: dict[str, str] = {POSE_MARGINS: "measures the pose", "fk_step": "X is a Newton iterate"}


def checks_pose(f: ca.Function) -> bool:
    """Whether the checked entry point of ``f`` validates its input ``X`` as a pose."""
    return POSE_INPUT in f.name_in() and f.name() not in NOT_A_POSE


@dataclass(frozen=True)
class Status:
    """One return value of the generated functions.

    Attributes
    ----------
    code : int
    name : str
        The C macro is ``ANSMC_STATUS_<name>``.
    meaning : str
        What it says, and what the outputs hold.
    """

    code: int
    name: str
    meaning: str

    @property
    def macro(self) -> str:
        """``ANSMC_STATUS_<name>``."""
        return f"ANSMC_STATUS_{self.name}"


#: Every status a generated function returns.
STATUSES: tuple[Status, ...] = (
    Status(0, "OK", "success: every output written and finite"),
    Status(1, "NONFINITE_INPUT", "an input holds NaN or an infinity: not evaluated, outputs set to NaN"),
    Status(2, "UNREACHABLE", "the pose X is outside the workspace (a leg's cos theta_p is outside [-1, 1]): "
                             "not evaluated, outputs set to NaN"),
    Status(3, "SINGULAR", "the pose X is near a singularity (a leg's |sin theta_p| < ANSMC_SERIAL_THRESHOLD, "
                          "or the parallel measure < ANSMC_PARALLEL_THRESHOLD): not evaluated, outputs set "
                          "to NaN"),
    Status(4, "FK_NOT_CONVERGED", "forward kinematics did not converge (residual > ANSMC_FK_TOLERANCE or not "
                                  "finite): outputs as computed, X is not a solution"),
    Status(5, "NONFINITE_OUTPUT", "an output is NaN or infinite (overflow, or a state outside the model's "
                                  "domain): outputs as computed"),
)
_BY_NAME = {s.name: s for s in STATUSES}


def pose_margins(geom: Geometry, terms: ModelTerms) -> ca.Function:
    """``pose_margins(X) -> (cos_p, parallel)``: what decides whether a pose is usable.

    ``cos_p`` (3) is cos theta_p of each leg (reachable iff all lie in [-1, 1];
    ``1 - cos_p^2`` is the serial measure squared), ``parallel`` the inverse condition
    number of the dimensionless platform Jacobian, as
    :func:`ansmc.kinematics.parallel_measure`.

    The singular values come from the symmetric ``G = Bn Bn'``: its largest
    eigenvalue by the trigonometric closed form (acos spelt with atan), its smallest as the smaller
    root of ``l^2 - S l + P`` (``S``, ``P`` the sum and product of the two
    smaller eigenvalues, ``P = det(Bn)^2 / l_max``) in the cancellation-free
    form ``2P / (S + sqrt(S^2 - 4P))``, accurate in single precision too.
    """
    scale = 1.0 / geom.platform.circumradius
    Bn = ca.vertcat(*[ca.horzcat(leg.up_x, leg.up_y, (leg.rx * leg.up_y - leg.ry * leg.up_x) * scale)
                      for leg in terms.legs])
    G = Bn @ Bn.T
    q = ca.trace(G) / 3.0
    off = G[0, 1] ** 2 + G[0, 2] ** 2 + G[1, 2] ** 2
    p = ca.sqrt(((G[0, 0] - q) ** 2 + (G[1, 1] - q) ** 2 + (G[2, 2] - q) ** 2 + 2.0 * off) / 6.0)
    p_safe = ca.fmax(p, 1e-15)  # G = q I: any angle gives l_max = q
    r = ca.fmin(ca.fmax(ca.det(G - q * ca.SX.eye(3)) / (2.0 * p_safe ** 3), -1.0), 1.0)
    # acos(r) = 2 atan(sqrt((1 - r) / (1 + r))): the firmware's libm has no acos. At r = -1 the
    # divisor is 1e-30, not 0 (no divide-by-zero flag): atan of the huge root is pi/2 as atan(inf).
    l_max = q + 2.0 * p * ca.cos(2.0 * ca.atan(ca.sqrt((1.0 - r) / ca.fmax(1.0 + r, 1e-30))) / 3.0)
    product = ca.det(Bn) ** 2 / l_max
    total = 3.0 * q - l_max
    l_min = 2.0 * product / (total + ca.sqrt(ca.fmax(total * total - 4.0 * product, 0.0)))
    cos_p = ca.vertcat(*[leg.cos_p for leg in terms.legs])
    return ca.Function(POSE_MARGINS, [terms.X], [cos_p, ca.sqrt(l_min / l_max)], [POSE_INPUT],
                       ["cos_p", "parallel"])


def statuses_of(f: ca.Function) -> tuple[Status, ...]:
    """The statuses the checked entry point of ``f`` can return, OK first."""
    names = ["OK"]
    if f.n_in():
        names.append("NONFINITE_INPUT")
    if checks_pose(f):
        names += ["UNREACHABLE", "SINGULAR"]
    if _RESIDUAL in f.name_out():
        names.append("FK_NOT_CONVERGED")
    names.append("NONFINITE_OUTPUT")
    return tuple(_BY_NAME[n] for n in names)


def _c_real(value: float, real: str) -> str:
    return float_literal(value) if real == "float" else repr(float(value))


def status_block(real: str) -> str:
    """C text of the status codes, thresholds and ``ansmc_status_string()`` (one include guard)."""
    lines = [
        "/*",
        " * Status of every generated function (its return value). Shared by all groups and",
        " * robots of one precision: defined once, whichever header comes first.",
        *[f" *   {s.code} {s.macro}: {s.meaning}." for s in STATUSES],
        " * Thresholds: those of ansmc.kinematics.check_pose; ANSMC_FK_TOLERANCE in rad.",
        " */",
        "#ifndef ANSMC_STATUS_H",
        "#define ANSMC_STATUS_H",
        *[f"#define {s.macro} {s.code}" for s in STATUSES],
        f"#define ANSMC_SERIAL_THRESHOLD {_c_real(SERIAL_THRESHOLD, real)}",
        f"#define ANSMC_PARALLEL_THRESHOLD {_c_real(PARALLEL_THRESHOLD, real)}",
        f"#define ANSMC_FK_TOLERANCE {_c_real(FK_TOLERANCE[real], real)}",
        "",
        "/* The pose check of ansmc.kinematics.check_pose on the margins of a pose (pose_margins):",
        "   ANSMC_STATUS_OK, ANSMC_STATUS_UNREACHABLE or ANSMC_STATUS_SINGULAR (NaN: UNREACHABLE). */",
        f"static inline int ansmc_pose_status(const {real} cos_p[3], {real} parallel) {{",
        "  int i;",
        "  for (i = 0; i < 3; ++i) {",
        "    if (!(cos_p[i] >= -1 && cos_p[i] <= 1)) return ANSMC_STATUS_UNREACHABLE;",
        "  }",
        "  for (i = 0; i < 3; ++i) {",
        "    if (1 - cos_p[i] * cos_p[i] < ANSMC_SERIAL_THRESHOLD * ANSMC_SERIAL_THRESHOLD) return ANSMC_STATUS_SINGULAR;",
        "  }",
        "  return parallel >= ANSMC_PARALLEL_THRESHOLD ? ANSMC_STATUS_OK : ANSMC_STATUS_SINGULAR;",
        "}",
        "",
        "/* A constant string naming a status (\"ANSMC_STATUS_SINGULAR: ...\"). */",
        "static inline const char* ansmc_status_string(int status) {",
        "  switch (status) {",
        *[f"    case {s.macro}: return \"{s.macro}: {s.meaning}\";" for s in STATUSES],
        "    default: return \"unknown status\";",
        "  }",
        "}",
        "#endif /* ANSMC_STATUS_H */",
        "",
    ]
    return "\n".join(lines)


# The helpers every checked entry point calls (static: private to the file).
_HELPERS = """\
/* ansmc: checks of the exported functions' inputs and outputs (statuses: see the header). */
/* IEEE arithmetic required: under -ffast-math or -ffinite-math-only the compiler may assume no
   NaN or infinity exists and fold isfinite() to 1, so every check below would pass (NaN in,
   status OK, NaN out). */
#if defined(__FAST_MATH__) || (defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__)
#error "ansmc: built with -ffast-math or -ffinite-math-only: the NaN/infinity checks of the generated functions would fold to constants (NaN in, status OK); build without them (-fno-fast-math -fno-finite-math-only)"
#endif
static int ansmc_guard_finite(const casadi_real* x, int n) {
  int i;
  if (x == 0) return 1;
  for (i = 0; i < n; ++i) {
    if (!isfinite(x[i])) return 0;
  }
  return 1;
}

static int ansmc_guard_inputs(const casadi_real** arg, const int* nnz, int n) {
  int i;
  for (i = 0; i < n; ++i) {
    if (!ansmc_guard_finite(arg[i], nnz[i])) return ANSMC_STATUS_NONFINITE_INPUT;
  }
  return ANSMC_STATUS_OK;
}

static int ansmc_guard_outputs(casadi_real** res, const int* nnz, int n) {
  int i;
  for (i = 0; i < n; ++i) {
    if (!ansmc_guard_finite(res[i], nnz[i])) return ANSMC_STATUS_NONFINITE_OUTPUT;
  }
  return ANSMC_STATUS_OK;
}

/* Rejected inputs: every output NaN, and the status passed through. */
static int ansmc_guard_reject(casadi_real** res, const int* nnz, int n, int status) {
  int i, k;
  for (i = 0; i < n; ++i) {
    if (res[i] == 0) continue;
    for (k = 0; k < nnz[i]; ++k) res[i][k] = (casadi_real)NAN;
  }
  return status;
}
"""

_POSE_HELPER = """
/* The pose X (NULL: zeros) reachable and clear of both singularities, by {margins}. */
static int {raw}(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem);
static int ansmc_guard_pose(const casadi_real* X) {{
  const casadi_real* arg[{sz_arg}];
  casadi_real* res[{sz_res}];
  casadi_real cos_p[3], parallel;
  arg[0] = X;
  res[0] = cos_p;
  res[1] = &parallel;
  {raw}(arg, res, 0, 0, 0);
  return ansmc_pose_status(cos_p, parallel);
}}
"""

_SIGNATURE = ("(const casadi_real** arg, casadi_real** res, casadi_int* iw, casadi_real* w, int mem)")


def _wrapper_pattern(symbol: str) -> re.Pattern[str]:
    return re.compile(rf"^CASADI_SYMBOL_EXPORT int {symbol}\({re.escape(_SIGNATURE[1:-1])}\)\{{\n"
                      r"  return (casadi_f\d+)\(arg, res, iw, w, mem\);\n\}\n", re.M)


def _nnz(f: ca.Function, kind: str) -> list[int]:
    n = f.n_in() if kind == "in" else f.n_out()
    return [f.nnz_in(i) if kind == "in" else f.nnz_out(i) for i in range(n)]


def _array(name: str, values: list[int]) -> str:
    return f"  static const int {name}[{max(len(values), 1)}] = {{{', '.join(map(str, values or [0]))}}};\n"


def _checked_body(f: ca.Function, raw: str, sz_res: int) -> str:
    """The body of the exported function: checks around the call of CasADi's ``raw``."""
    n_in, n_out = f.n_in(), f.n_out()
    body = _array("nnz_in", _nnz(f, "in")) + _array("nnz_out", _nnz(f, "out"))
    residual = f.name_out().index(_RESIDUAL) if _RESIDUAL in f.name_out() else None
    if residual is not None:
        body += f"  casadi_real* out[{sz_res}];\n  casadi_real residual;\n  int i;\n"
    body += f"  int status = ansmc_guard_inputs(arg, nnz_in, {n_in});\n"
    if checks_pose(f):
        body += (f"  if (status == ANSMC_STATUS_OK) status = "
                 f"ansmc_guard_pose(arg[{f.name_in().index(POSE_INPUT)}]);\n")
    body += f"  if (status != ANSMC_STATUS_OK) return ansmc_guard_reject(res, nnz_out, {n_out}, status);\n"
    if residual is None:
        body += f"  {raw}(arg, res, iw, w, mem);\n"
    else:
        body += (f"  for (i = 0; i < {sz_res}; ++i) out[i] = res[i];\n"
                 f"  if (out[{residual}] == 0) out[{residual}] = &residual;  /* read even if not wanted */\n"
                 f"  {raw}(arg, out, iw, w, mem);\n"
                 f"  if (!(out[{residual}][0] <= ANSMC_FK_TOLERANCE)) return ANSMC_STATUS_FK_NOT_CONVERGED;\n")
    return body + f"  return ansmc_guard_outputs(res, nnz_out, {n_out});\n"


def add_guards(text: str, functions: dict[str, ca.Function], sz_res: dict[str, int],
               unchecked: frozenset[str] = frozenset()) -> str:
    """Turn CasADi's exported wrappers in ``text`` into checked entry points.

    Parameters
    ----------
    text : str
        CasADi's C file, in its style.
    functions : dict
        C symbol -> the CasADi function generated under it.
    sz_res : dict
        C symbol -> its SZ_RES.
    unchecked : frozenset of str
        C symbols left as CasADi wrote them (a kernel whose caller does the checks, such as
        the controller component's ``<controller>_control``): they return 0.

    Returns
    -------
    str
        The file with the guard helpers before the first function body and every
        ``<symbol>`` wrapper checked.

    Raises
    ------
    ValueError
        If CasADi's text is not in the expected style, or a group with a pose input
        has no ``pose_margins`` function.
    """
    raws = {}
    for symbol in functions:
        m = _wrapper_pattern(symbol).search(text)
        if m is None:
            raise ValueError(f"no wrapper of {symbol} in CasADi's style")
        raws[symbol] = m.group(1)
    helpers = _HELPERS
    margins = [s for s, f in functions.items() if f.name() == POSE_MARGINS]
    if any(checks_pose(f) for s, f in functions.items() if s not in unchecked):
        if not margins:
            raise ValueError(f"a function has a pose input {POSE_INPUT!r} but the group has no "
                             f"{POSE_MARGINS!r} (add ansmc.codegen.guards.pose_margins)")
        f = functions[margins[0]]
        helpers += _POSE_HELPER.format(margins=margins[0], raw=raws[margins[0]], sz_arg=f.sz_arg(),
                                       sz_res=f.sz_res())
    first = re.search(r"^/\* \w+:\(.*\*/\nstatic int casadi_f\d+\(", text, re.M)
    if first is None:
        raise ValueError("no function body in CasADi's style")
    text = text[:first.start()] + helpers + "\n" + text[first.start():]
    for symbol, f in functions.items():
        if symbol in unchecked:
            continue
        text = _wrapper_pattern(symbol).sub(
            lambda m, f=f, s=symbol: (f"CASADI_SYMBOL_EXPORT int {s}{_SIGNATURE} {{\n"
                                      + _checked_body(f, m.group(1), sz_res[s]) + "}\n"), text, count=1)
    return text

