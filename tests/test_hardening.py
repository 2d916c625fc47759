"""Every bad-input class of the generated C: its status through ctypes and its Python exception.

The C is called twice per case: directly through ctypes (the status code, and the outputs
NaN when the inputs are rejected) and through :class:`ansmc.runtime.CFunction` (the
exception and its message naming the function, the argument and the problem).
"""

from __future__ import annotations

import ctypes
import subprocess

import numpy as np
import pytest

from ansmc import Geometry, Robot
from ansmc.export import group_code, load
from ansmc.codegen.guards import FK_TOLERANCE, STATUSES, statuses_of
from ansmc.kinematics import (FKConvergenceError, SingularPoseError, UnreachablePoseError, ik, parallel_measure,
                              serial_measure)
from ansmc.runtime import (CClosedLoop, CFunction, CompilerNotFoundError, NonFiniteInputError,
                           NonFiniteOutputError, find_compiler)

try:
    CC = find_compiler()
except CompilerNotFoundError as err:  # pragma: no cover - the CI has a compiler
    pytest.skip(f"needs a C compiler: {err}", allow_module_level=True)

GEOM = Geometry.table_i()
HOME = np.array(GEOM.home)
#: Found by a seeded search, and checked below with ansmc.kinematics: leg 2 almost
#: straight (|sin theta_p| = 0.042), and a pose near a parallel singularity (0.0057).
X_SERIAL = np.array([0.10394545861892415, 0.25653955852176347, -0.024466800030532365])
X_PARALLEL = np.array([0.29956860708550814, 0.03968139943286943, 0.7700270896241467])
X_UNREACHABLE = np.array([1.0, 1.0, 0.0])
THETA_NOT_CONVERGED = np.array([-0.1191646701777811, 1.2964119586631586, -3.106723335638438])
CONTROLLERS = ("smc", "ansmc_pid", "ansmc_itsm")
OK, NONFINITE_INPUT, UNREACHABLE, SINGULAR, FK_NOT_CONVERGED, NONFINITE_OUTPUT = range(6)


@pytest.fixture(scope="module", params=["double", "float"])
def real(request: pytest.FixtureRequest) -> str:
    return request.param


@pytest.fixture(scope="module")
def model(real: str) -> dict[str, CFunction]:
    return load(GEOM, "model", real)


def c_call(f: CFunction, *args: np.ndarray, null: tuple[int, ...] = ()) -> tuple[int, list[np.ndarray]]:
    """Call ``f``'s C symbol through ctypes with fresh arrays: ``(status, outputs)``.

    Outputs start at 7.0 (to see what the C wrote); those in ``null`` are passed as NULL.
    The array sizes come from the library's own ``<symbol>_work``.
    """
    sizes = [ctypes.c_int() for _ in range(4)]
    getattr(f.library, f"{f.symbol}_work")(*[ctypes.byref(s) for s in sizes])
    with np.errstate(over="ignore"):  # a double beyond float's range is meant to become inf
        ins = [np.ascontiguousarray(np.ravel(np.asarray(a, dtype=float), order="F").astype(f.dtype)) for a in args]
    outs = [np.full(r * c, 7.0, f.dtype) for r, c in f.shape_out]
    arg = (ctypes.c_void_p * max(sizes[0].value, 1))(*[a.ctypes.data for a in ins])
    res = (ctypes.c_void_p * max(sizes[1].value, 1))(*[None if i in null else o.ctypes.data
                                                       for i, o in enumerate(outs)])
    fn = getattr(f.library, f.symbol)
    fn.argtypes, fn.restype = [ctypes.c_void_p] * 4 + [ctypes.c_int], ctypes.c_int
    return fn(arg, res, None, None, 0), outs


def valid_args(f: CFunction) -> list[np.ndarray]:
    """Inputs every function accepts: home, rest, small torques, the Table II-like model."""
    theta = ik(GEOM, HOME)[0]
    values = {"X": HOME, "X_guess": HOME, "theta_a": theta, "theta_d": theta + 0.01, "M_hat": 0.05 * np.eye(3),
              "C_hat": 0.01 * np.eye(3), "h": 1e-3, "dM_hat": 0.01 * np.eye(3)}
    return [np.asarray(values.get(name, np.full(shape, 0.1)), dtype=float).reshape(shape, order="F")
            for name, shape in zip(f.name_in, f.shape_in)]


def assert_rejected(f: CFunction, args: list[np.ndarray], status: int, error: type[Exception], match: str) -> None:
    """The C returns ``status`` and NaN outputs; the runtime raises ``error`` matching ``match``."""
    got, outs = c_call(f, *args)
    assert got == status, (f.symbol, got)
    assert all(np.all(np.isnan(o)) for o in outs), (f.symbol, outs)  # rejected: nothing evaluated
    with pytest.raises(error, match=match) as info:
        f(*args)
    assert info.value.status == status and info.value.function == f.name
    assert STATUSES[status] in statuses_of(GEOM_FUNCTIONS[f.name])


GEOM_FUNCTIONS = {fn.name: fn.function for group in ("model", *CONTROLLERS)
                  for fn in group_code(GEOM, group, "double").functions}


# ----------------------------------------------------------------- the valid case
def test_valid_inputs_return_ok(model: dict[str, CFunction]) -> None:
    for f in model.values():
        status, outs = c_call(f, *valid_args(f))
        assert status == OK and all(np.all(np.isfinite(o)) for o in outs), f.symbol


def test_the_poses_are_what_they_claim() -> None:
    assert serial_measure(GEOM, X_SERIAL).min() < 0.1 < parallel_measure(GEOM, X_SERIAL)
    assert parallel_measure(GEOM, X_PARALLEL) < 0.05 < serial_measure(GEOM, X_PARALLEL).min()
    with pytest.raises(UnreachablePoseError):
        ik(GEOM, X_UNREACHABLE)


# ----------------------------------------------------------------- non-finite inputs
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf], ids=["nan", "inf", "-inf"])
def test_nonfinite_inputs_of_the_model(model: dict[str, CFunction], bad: float) -> None:
    for f in model.values():
        for i, name in enumerate(f.name_in):
            args = valid_args(f)
            args[i] = args[i].copy()
            args[i].flat[0] = bad
            assert_rejected(f, args, NONFINITE_INPUT, NonFiniteInputError,
                            rf"^{f.name}: argument {name}\[0\] is {bad!r}; every input must be finite")


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_nonfinite_inputs_of_the_controller_steps(real: str, controller: str) -> None:
    for f in load(GEOM, controller, real).values():
        if f.name == f"{controller}_control":
            continue  # the component's unchecked kernel: its checks are the component's (test_component)
        for i, name in enumerate(f.name_in):
            args = valid_args(f)
            if args[i].size == 0:
                continue  # smc has no controller state
            args[i] = args[i].copy()
            args[i].flat[-1] = np.nan
            assert_rejected(f, args, NONFINITE_INPUT, NonFiniteInputError,
                            rf"^{f.name}: argument {name}\[{args[i].size - 1}\] is nan")


def test_a_double_beyond_float_range_is_an_infinite_input() -> None:
    f = load(GEOM, "model", "float")["mass_matrix"]
    assert c_call(f, [1e300, 0.0, 0.0])[0] == NONFINITE_INPUT  # the cast to float gives inf
    with pytest.raises(NonFiniteInputError, match=r"argument X\[0\] 1e\+300 overflows float"):
        f([1e300, 0.0, 0.0])


# ----------------------------------------------------------------- poses
def pose_functions(model: dict[str, CFunction]) -> list[CFunction]:
    return [f for f in model.values() if "X" in f.name_in and f.name not in ("pose_margins", "fk_step")]


def with_pose(f: CFunction, X: np.ndarray) -> list[np.ndarray]:
    args = valid_args(f)
    args[f.name_in.index("X")] = X
    return args


def test_unreachable_pose(model: dict[str, CFunction]) -> None:
    for f in pose_functions(model):
        assert_rejected(f, with_pose(f, X_UNREACHABLE), UNREACHABLE, UnreachablePoseError,
                        rf"^{f.name}: argument X = \[1.0, 1.0, 0.0\] is unreachable: leg 1 has cos theta_p = 21.6")


def test_a_huge_pose_is_unreachable(model: dict[str, CFunction], real: str) -> None:
    X = np.array([1e30 if real == "float" else 1e300, 0.0, 0.0])  # finite, its cos theta_p is inf
    for f in pose_functions(model):
        assert_rejected(f, with_pose(f, X), UNREACHABLE, UnreachablePoseError, "is unreachable")


def test_serial_singular_pose(model: dict[str, CFunction]) -> None:
    for f in pose_functions(model):
        assert_rejected(f, with_pose(f, X_SERIAL), SINGULAR, SingularPoseError,
                        r"is near a serial singularity: leg 2 has \|sin theta_p\| = 0.042\d* < threshold 0.1")


def test_parallel_singular_pose(model: dict[str, CFunction]) -> None:
    for f in pose_functions(model):
        assert_rejected(f, with_pose(f, X_PARALLEL), SINGULAR, SingularPoseError,
                        r"is near a parallel singularity: .* = 0.0057\d* < threshold 0.05")


def test_pose_margins_are_the_kinematics_measures(model: dict[str, CFunction], real: str) -> None:
    # The closed-form largest eigenvalue is good to sqrt(eps) relative when the two larger
    # ones are close (X_PARALLEL: 7e-9 in double), far below the threshold's resolution.
    tol = 1e-7 if real == "double" else 1e-4
    for X in (HOME, X_SERIAL, X_PARALLEL, HOME + (0.03, -0.02, 0.3)):
        cos_p, parallel = model["pose_margins"](X)
        np.testing.assert_allclose(np.sqrt(1 - np.ravel(cos_p).astype(float) ** 2), serial_measure(GEOM, X), atol=tol)
        np.testing.assert_allclose(float(parallel[0, 0]), parallel_measure(GEOM, X), rtol=tol)


# ----------------------------------------------------------------- forward kinematics
def test_fk_not_converged(model: dict[str, CFunction], real: str) -> None:
    f = model["fk"]
    unreachable = np.array([3.0, 3.0, 3.0])   # no pose has these joint angles
    for null in ((), (1,)):                   # the residual is checked even when not wanted
        status, (X, residual) = c_call(f, unreachable, HOME, null=null)
        assert status == FK_NOT_CONVERGED
    assert not residual[0] <= FK_TOLERANCE[real]
    with pytest.raises(FKConvergenceError, match=r"^fk: forward kinematics did not converge for theta_a = "
                                                 r"\[3.0, 3.0, 3.0\] from X_guess = .*: residual nan rad"):
        f(unreachable, HOME)
    # Joint angles 6 Newton steps from home do not reach (a seeded search): a finite residual.
    status, (_, residual) = c_call(f, THETA_NOT_CONVERGED, HOME)
    assert status == FK_NOT_CONVERGED and 0.1 < residual[0] < 1, residual
    with pytest.raises(FKConvergenceError, match=r"residual 0.29\d* rad > tolerance"):
        f(THETA_NOT_CONVERGED, HOME)


def test_fk_converges_with_a_null_residual(model: dict[str, CFunction]) -> None:
    X = HOME + (0.01, -0.01, 0.05)
    status, (X_fk, residual) = c_call(model["fk"], ik(GEOM, X)[0], HOME, null=(1,))
    assert status == OK and np.all(residual == 7.0)  # not written
    np.testing.assert_allclose(X_fk, X, atol=1e-5)


# ----------------------------------------------------------------- non-finite outputs
def test_nonfinite_output_of_the_model(model: dict[str, CFunction], real: str) -> None:
    f = model["kinetic_energy"]
    big = np.full(3, 1e200 if real == "double" else 1e20)  # T ~ big^2 overflows
    status, (T,) = c_call(f, HOME, big)
    assert status == NONFINITE_OUTPUT and np.isinf(T[0])
    with pytest.raises(NonFiniteOutputError, match=r"^kinetic_energy: output T is not finite for finite inputs"):
        f(HOME, big)


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_nonfinite_output_of_the_controller_steps(real: str, controller: str) -> None:
    f = load(GEOM, controller, real)[f"{controller}_step"]
    args = valid_args(f)
    args[f.name_in.index("M_hat")] = np.full((3, 3), 1e300 if real == "double" else 1e37)
    args[f.name_in.index("ddtheta_d")] = np.full(3, 1e10)
    assert c_call(f, *args)[0] == NONFINITE_OUTPUT
    with pytest.raises(NonFiniteOutputError, match=rf"^{controller}_step: output tau is not finite"):
        f(*args)


# ----------------------------------------------------------------- closed loop, robot, header
@pytest.fixture(scope="module")
def closed_loop() -> tuple[CClosedLoop, np.ndarray]:
    from ansmc.sim.closed_loop import build_closed_loop
    from ansmc.sim.scenario import Scenario

    sc = Scenario()
    loop = build_closed_loop(GEOM, sc)
    return CClosedLoop(loop.step, GEOM, sc.h), np.asarray(loop.x0, dtype=float)


def test_closed_loop_rejects_a_nonfinite_start(closed_loop: tuple[CClosedLoop, np.ndarray]) -> None:
    run, x0 = closed_loop
    bad = x0.copy()
    bad[4] = np.nan
    with pytest.raises(NonFiniteInputError, match=r"^closed-loop step 0 \(t = 0 s\) returned status 1 "
                                                  r"\(NONFINITE_INPUT\): the state is not finite") as info:
        run.run(bad, 0, 10)
    assert info.value.step == 0 and info.value.status == NONFINITE_INPUT


def test_closed_loop_reports_the_step_that_diverged(closed_loop: tuple[CClosedLoop, np.ndarray]) -> None:
    run, x0 = closed_loop
    fast = x0.copy()
    fast[3:6] = 1e150            # joint rates: their squares overflow within a step
    with pytest.raises(NonFiniteOutputError, match=r"^closed-loop step 0 .*NONFINITE_OUTPUT.*diverged") as info:
        run.run(fast, 0, 100)
    assert info.value.step == 0 and info.value.states.shape == (1, x0.size)
    xs, logs = run.run(x0, 0, 5)  # the same object still runs
    assert np.all(np.isfinite(xs)) and logs.shape[0] == 5


def test_robot_with_the_c_backend_raises_the_same_errors() -> None:
    robot = Robot(GEOM, backend="c")
    theta_a = ik(GEOM, X_PARALLEL)[0]
    with pytest.raises(SingularPoseError, match="mass_matrix: argument X = .* parallel singularity"):
        robot.mass_matrix(theta_a, X=X_PARALLEL)
    with pytest.raises(SingularPoseError, match="coriolis_matrix: .* serial singularity"):
        robot.coriolis_matrix(ik(GEOM, X_SERIAL)[0], np.zeros(3), X=X_SERIAL)
    with pytest.raises(ValueError, match="must be finite"):
        robot.mass_matrix([np.nan, 0.0, 0.0])


def test_status_string_and_codes_in_the_header(tmp_path, real: str) -> None:
    code = group_code(GEOM, "smc", real)
    (tmp_path / f"{code.stem}.h").write_text(code.header)
    main = tmp_path / "main.c"
    main.write_text(f'#include <stdio.h>\n#include "{code.stem}.h"\n'
                    "int main(void) { int i; for (i = 0; i <= 6; ++i) printf(\"%s\\n\", ansmc_status_string(i));"
                    " return ANSMC_STATUS_NONFINITE_OUTPUT; }\n")
    build = subprocess.run([*CC, "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", f"-I{tmp_path}",
                            str(main), "-o", str(tmp_path / "main")], capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    run = subprocess.run([str(tmp_path / "main")], capture_output=True, text=True)
    assert run.returncode == 5
    assert run.stdout.splitlines() == [f"{s.macro}: {s.meaning}" for s in STATUSES] + ["unknown status"]


def test_every_function_documents_its_statuses() -> None:
    for group in ("model", *CONTROLLERS, "lyapunov_monitor"):
        code = group_code(GEOM, group, "float")
        for fn in code.functions:
            block = code.header[code.header.index(f" * {fn.symbol}: "):code.header.index(f"int {fn.symbol}(")]
            if fn.checked:
                assert "Returns: " + ", ".join(s.macro for s in statuses_of(fn.function)) + "." in block
            else:  # the component's kernel
                assert fn.name == f"{group}_control" and "Returns: ANSMC_STATUS_OK always: no checks" in block
    fk = next(fn for fn in group_code(GEOM, "model", "double").functions if fn.name == "fk")
    assert [s.name for s in statuses_of(fk.function)] == ["OK", "NONFINITE_INPUT", "FK_NOT_CONVERGED",
                                                         "NONFINITE_OUTPUT"]


# ----------------------------------------------------------------- firmware
_FIRMWARE_MAIN = """#include <math.h>
#include <stdio.h>
#include "ansmc_ctrl.h"

/* Start at home, run 5 good samples, then feed one bad rate and 5 more good samples. */
int main(void) {
  const ansmc_ctrl_telemetry_t* tm = ansmc_ctrl_telemetry();
  ansmc_real theta_a[3] = THETA_HOME, dtheta_a[3] = {0, 0, 0}, tau[3];
  int k, fault = ansmc_ctrl_init(theta_a), first = -1;
  for (k = 0; k < 11; ++k) {
    dtheta_a[1] = k == 5 ? (ansmc_real)NAN : 0;
    fault = ansmc_ctrl_step(theta_a, dtheta_a, tau);
    if (fault && first < 0) first = k;
  }
  printf("%d %d %d %g %g %g\\n", fault, first, tm->status, (double)tau[0], (double)tau[1], (double)tau[2]);
  return 0;
}
"""


@pytest.mark.parametrize("real_", ["double", "float"])
def test_firmware_step_returns_the_status_of_a_rejected_input(tmp_path, real_: str) -> None:
    """ansmc_ctrl_step latches the component's ANSMC_CTRL_FAULT_MEASUREMENT at a NaN rate, and zero torque."""
    from ansmc.mcu import firmware_dir

    fw = firmware_dir()
    gen = fw.parent / "generated" / "table_i" / real_
    home = ", ".join(f"(ansmc_real){float(v)!r}" for v in ik(GEOM, HOME)[0])
    main = tmp_path / "main.c"
    main.write_text(_FIRMWARE_MAIN.replace("THETA_HOME", f"{{{home}}}"))
    sources = [main, fw / "src" / "ansmc_ctrl.c", gen / "ansmc_model.c", gen / "ansmc_ansmc_itsm.c",
               gen / "ansmc_ctrl_ansmc_itsm.c", fw / "gen" / real_ / "ansmc_reference.c"]
    build = subprocess.run([*CC, "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O1", "-DANSMC_CTRL_ANSMC_ITSM",
                            f"-I{fw / 'include'}", f"-I{fw / 'src'}", f"-I{gen}", f"-I{fw / 'gen' / real_}",
                            f"-I{fw / 'gen'}", *map(str, sources), "-lm", "-o", str(tmp_path / "fw")],
                           capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    out = subprocess.run([str(tmp_path / "fw")], capture_output=True, text=True, check=True).stdout.split()
    fault, first, status = map(int, out[:3])
    # ANSMC_CTRL_FAULT_MEASUREMENT at the bad sample, found by the component before any generated call
    assert (fault, first, status) == (3, 5, 0)
    assert [float(v) for v in out[3:]] == [0.0, 0.0, 0.0]
