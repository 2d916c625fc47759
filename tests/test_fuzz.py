"""Fuzz: more than 100,000 random and hostile inputs through the compiled functions, no crash.

Every function of the model group, of the three controllers (rate and step) and of the
Lyapunov monitor, in double and float, is called through
:meth:`ansmc.runtime.CFunction.evaluate` with inputs of one of these classes per argument:
plausible values, random values of any magnitude, special values element-wise (NaN, +-inf,
+-0, huge, tiny, denormals, float's overflow), plausible values with one element replaced by
a special one, poses far out of the workspace and poses near a serial or a parallel
singularity. Each call must return a status the function documents, with
finite outputs on OK, NaN outputs when the inputs were rejected, and NONFINITE_INPUT exactly
when an input is not finite after the cast to the build's precision; every 10th call also
goes through ``__call__``, which must raise the status' exception with a message naming the
function. The calls run in a subprocess, so that a crash fails the test instead of killing
the test session.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time
from collections import Counter

import numpy as np
import pytest

from ansmc.runtime import CompilerNotFoundError, find_compiler

CALLS_PER_FUNCTION = 5000          # x 38 functions = 190,000 calls
GROUPS = ("model", "smc", "ansmc_pid", "ansmc_itsm", "lyapunov_monitor")
SPECIAL = np.array([np.nan, np.inf, -np.inf, 0.0, -0.0, 1e308, -1e308, 5e-324, 1e-310, -2.2e-308, 3.5e38, -1e39,
                    1.4e-45, 1e-40, 1e15, -1e30, np.pi, 1e-300])
CLASSES = ("plausible", "random", "special", "one_special", "far_pose", "singular_pose")


def _singular_poses(geom, rng: np.random.Generator, n: int = 400) -> np.ndarray:
    """Poses near home that are reachable but within a singularity threshold (vectorised search)."""
    from ansmc import kinematics as k

    X = np.asarray(geom.home) + rng.uniform(-1.0, 1.0, (50_000, 3)) * (0.15, 0.15, 1.5)
    legs = k._legs(geom, X)
    reach = np.all([np.abs(leg.cos_p) <= 1.0 for leg in legs], axis=0)
    X = X[reach]
    serial = k.serial_measure(geom, X).min(axis=-1)
    parallel = k.parallel_measure(geom, X)
    near = X[(serial < 1.5 * k.SERIAL_THRESHOLD) | (parallel < 1.5 * k.PARALLEL_THRESHOLD)]
    return near[rng.integers(0, len(near), n)]


def _inputs(f, n: int, rng: np.random.Generator, plausible: dict, singular: np.ndarray) -> list[np.ndarray]:
    """n draws of every input of f, (n, rows, cols), each argument of a random class."""
    columns = []
    for name, (rows, cols) in zip(f.name_in, f.shape_in):
        size = rows * cols
        base = plausible.get(name)
        good = (base[rng.integers(0, len(base), n)] if base is not None
                else rng.normal(0.0, 1.0, (n, size)))[:, :size]
        kind = rng.integers(0, len(CLASSES), n)
        values = good.copy()
        scale = 10.0 ** rng.uniform(-12, 12, (n, 1))
        values[kind == 1] = (rng.normal(0.0, 1.0, (n, size)) * scale)[kind == 1]
        values[kind == 2] = SPECIAL[rng.integers(0, len(SPECIAL), (n, size))][kind == 2]
        one = np.flatnonzero(kind == 3)
        if size:
            values[one, rng.integers(0, size, one.size)] = SPECIAL[rng.integers(0, len(SPECIAL), one.size)]
        if name == "X":
            far = np.flatnonzero(kind == 4)
            values[far] = rng.uniform(-1.0, 1.0, (far.size, 3)) * (10.0 ** rng.uniform(-0.5, 3, (far.size, 1)))
            sing = np.flatnonzero(kind == 5)
            values[sing] = singular[rng.integers(0, len(singular), sing.size)]
        columns.append(values.reshape(n, cols, rows).transpose(0, 2, 1))  # column-major vec -> matrix
    return columns


def run(calls_per_function: int, seed: int = 0) -> dict:
    """The fuzz loop (in the subprocess): counts of calls and statuses, and the time."""
    from ansmc import Geometry
    from ansmc.export import build_group, load
    from ansmc.codegen.guards import statuses_of
    from ansmc.kinematics import ik, sample_workspace
    from ansmc.runtime import STATUS_ERRORS

    geom = Geometry.table_i()
    rng = np.random.default_rng(seed)
    X = sample_workspace(geom, 500, rng)
    theta = ik(geom, X)[0]
    plausible = {"X": X, "X_guess": X + rng.normal(0.0, 0.01, X.shape), "theta_a": theta,
                 "theta_d": theta + rng.normal(0.0, 0.1, theta.shape),
                 "M_hat": np.tile((0.05 * np.eye(3)).ravel(), (500, 1)), "h": np.full((500, 1), 1e-3)}
    singular = _singular_poses(geom, rng)
    statuses: Counter[str] = Counter()
    calls, start = 0, time.perf_counter()
    for real in ("double", "float"):
        dtype = np.float32 if real == "float" else np.float64
        for group in GROUPS:
            group_ = build_group(geom, group)
            built = group_.functions
            for name, f in load(geom, group, real).items():
                if name in group_.unchecked:
                    continue  # the component's kernel: fuzzed through the component (test_component)
                allowed = {s.code for s in statuses_of(built[name])}
                columns = _inputs(f, calls_per_function, rng, plausible, singular)
                with np.errstate(over="ignore"):  # NONFINITE_INPUT expected where the cast is not finite
                    nonfinite = np.zeros(calls_per_function, bool)
                    for col in columns:
                        nonfinite |= ~np.all(np.isfinite(col.astype(dtype)), axis=(1, 2))
                for k in range(calls_per_function):
                    args = [col[k] for col in columns]
                    status, out = f.evaluate(*args)
                    outs = out if isinstance(out, tuple) else (out,)
                    assert status in allowed, (f.symbol, status, args)
                    assert (status == 1) == nonfinite[k], (f.symbol, status, args)
                    if status == 0:
                        assert all(np.all(np.isfinite(o)) for o in outs), (f.symbol, args)
                    elif status in (1, 2, 3):
                        assert all(np.all(np.isnan(o)) for o in outs), (f.symbol, status, args)
                    if k % 10 == 0:
                        try:
                            f(*args)
                        except Exception as err:  # noqa: BLE001 - the type is what is checked
                            assert isinstance(err, STATUS_ERRORS[status][1]) and err.status == status, (f.symbol, err)
                            assert str(err).startswith(f"{f.name}: "), str(err)
                        else:
                            assert status == 0, (f.symbol, status)
                    statuses[STATUS_ERRORS.get(status, ("OK",))[0]] += 1
                    calls += 1
    return {"calls": calls, "statuses": dict(statuses), "seconds": time.perf_counter() - start}


def test_fuzz_the_compiled_functions() -> None:
    try:
        find_compiler()
    except CompilerNotFoundError as err:
        pytest.skip(f"needs a C compiler: {err}")
    proc = subprocess.run([sys.executable, __file__, str(CALLS_PER_FUNCTION)], capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, f"the fuzz process failed (exit {proc.returncode}):\n{proc.stderr[-4000:]}"
    result = json.loads(proc.stdout.strip().splitlines()[-1])
    print(result)
    assert result["calls"] >= 100_000
    # Every class of status was met, so every check above was exercised.
    assert set(result["statuses"]) == {"OK", "NONFINITE_INPUT", "UNREACHABLE", "SINGULAR", "FK_NOT_CONVERGED",
                                       "NONFINITE_OUTPUT"}, result["statuses"]


if __name__ == "__main__":
    print(json.dumps(run(int(sys.argv[1]))))
