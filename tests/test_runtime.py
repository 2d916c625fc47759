"""The compiled C against the CasADi functions it was generated from (ansmc.runtime)."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from functools import lru_cache
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

import ansmc
from ansmc import Geometry
from ansmc.export import catalogue, load
from ansmc.derive.casadi_model import model_functions
from ansmc.kinematics import ik, sample_workspace
from ansmc.runtime import (
    CFunction,
    CModel,
    CompilerNotFoundError,
    cache_dir,
    UNCOMPILED,
    compile_library,
    find_compiler,
)


def _compiler_missing() -> str | None:
    try:
        find_compiler()
    except CompilerNotFoundError as err:
        return str(err)
    return None


MISSING = _compiler_missing()
needs_cc = pytest.mark.skipif(MISSING is not None, reason=f"needs a C compiler: {MISSING}")

N = 1000
DOUBLE_RTOL = 1e-13
FLOAT_RTOL = 1e-5
# A closed-loop step chains model, controller and six ode5 stages: in single precision its
# torque log differs by up to 1.3e-5 of the log's largest entry (measured over 1000 random
# states; the model functions alone stay within 2e-6). The embedded functions keep 1e-5.
FLOAT_RTOL_CLOSED_LOOP = 5e-5
# fk's residual is a convergence diagnostic at rounding level (1e-16 rad in double,
# 1e-7 in float): checked absolutely.
RESIDUAL_ATOL = {"double": 1e-13, "float": 1e-5}


@lru_cache(maxsize=None)
def _reference(group: str) -> dict[str, ca.Function]:
    """The CasADi functions of catalogue group ``group`` for table_i, built once per process (the
    closed-loop group builds five closed loops, 0.5 s; 68 comparisons rebuilt them each time)."""
    return catalogue()[group](Geometry.table_i()).functions


FUNCTIONS = [(group, name) for group in catalogue() for name in _reference(group)]


@pytest.fixture(scope="module")
def samples(table_i: Geometry) -> dict[str, np.ndarray]:
    """N random values of every argument name, (N, rows*cols), matrices column-major.

    Poses in the workspace; theta_a = IK(X); X_guess within 1 cm, 0.05 rad of X;
    controller errors theta_d - theta_a up to ±2 rad; M_hat SPD; random controller states.
    """
    rng = np.random.default_rng(20240613)
    X = sample_workspace(table_i, N, rng)
    theta_a = np.array([ik(table_i, x)[0] for x in X])
    A = rng.normal(size=(N, 3, 3))
    M_hat = 0.01 * A @ A.transpose(0, 2, 1) + 0.03 * np.eye(3)
    xc = np.hstack([rng.normal(0.0, 0.1, (N, 3)), rng.normal(0.0, 1.0, (N, 21)), rng.uniform(0.0, 2.0, (N, 3))])
    dtheta_a = rng.normal(0.0, 1.0, (N, 3))
    return {
        "X": X,
        # closed loop: state [X; dtheta_a; xc] (smc uses the first 6 columns), and a time in the
        # first period of the circle: absolute time in single precision resolves only ~1e-7 t,
        # and the reference phase pi t carries that error (2e-5 at t = 12 s, measured).
        "x": np.hstack([X, dtheta_a, xc]),
        "t": rng.uniform(0.0, 2.0, (N, 1)),
        "X_guess": X + rng.uniform(-1.0, 1.0, (N, 3)) * (0.01, 0.01, 0.05),
        "theta_a": theta_a,
        "dtheta_a": dtheta_a,
        "ddtheta_a": rng.normal(0.0, 5.0, (N, 3)),
        "tau": rng.normal(0.0, 0.5, (N, 3)),
        # integral (3), vec(W) (21), K >= 0 (3); smc uses the first 0 columns
        "xc": xc,
        "theta_d": theta_a + rng.uniform(-2.0, 2.0, (N, 3)),
        "dtheta_d": rng.normal(0.0, 1.0, (N, 3)),
        "ddtheta_d": rng.normal(0.0, 5.0, (N, 3)),
        "M_hat": M_hat.transpose(0, 2, 1).reshape(N, 9),
        "C_hat": rng.normal(0.0, 0.05, (N, 9)),
        "h": rng.uniform(1e-4, 1e-2, (N, 1)),
        # Lyapunov monitor: sliding variable and its rate, dM_hat = C_hat + C_hat'
        "s": rng.normal(0.0, 0.1, (N, 3)),
        "ds": rng.normal(0.0, 1.0, (N, 3)),
        "dM_hat": rng.normal(0.0, 0.05, (N, 9)),
        # certificate check: state rate, the fitted weights and residual bound, leakages, tolerance
        "dxc": rng.normal(0.0, 1.0, (N, 27)),
        "W_star": rng.normal(0.0, 1.0, (N, 21)),
        "zeta_N": rng.uniform(0.0, 2.0, (N, 3)),
        "sigma": rng.uniform(0.0, 1e-2, (N, 2)),
        "tol": np.full((N, 1), 1e-12),
        # the components' kernels (<ctrl>_control): the pose FK found, run-time gains, model scaling
        "X_fk": X,
        "gains": rng.uniform(0.1, 10.0, (N, 18)),
        "model_scale": rng.uniform(0.5, 1.0, (N, 1)),
    }


def _arguments(f: CFunction, samples: dict[str, np.ndarray]) -> list[np.ndarray]:
    """Per input, the (N, rows*cols) samples; fk_step starts from X_guess, not the exact X."""
    columns = []
    for name, (rows, cols) in zip(f.name_in, f.shape_in):
        key = "X_guess" if (f.name, name) == ("fk_step", "X") else name
        columns.append(samples[key][:, :rows * cols])
    return columns


def _relative_errors(mine: list[np.ndarray], ref: list[np.ndarray]) -> np.ndarray:
    """Per sample, ||mine - ref||_inf / ||ref||_inf (absolute where ref is 0)."""
    c = np.array([np.ravel(m) for m in mine], dtype=float)
    r = np.array([np.ravel(x) for x in ref])
    scale, diff = np.abs(r).max(axis=1), np.abs(c - r).max(axis=1)
    return np.where(scale > 0, diff / np.where(scale > 0, scale, 1.0), diff)


def _outputs(f: CFunction, reference, columns: list[np.ndarray]) -> tuple[list, list]:
    """Per output, the N results of the C function and of the CasADi function (mapped)."""
    args = [[col[k].reshape(shape, order="F") for col, shape in zip(columns, f.shape_in)] for k in range(N)]
    calls = [f(*a) for a in args]
    mine = [[call[j] if f.n_out > 1 else call for call in calls] for j in range(f.n_out)]
    batch = reference.map(N)(*[np.hstack([a[i] for a in args]) for i in range(f.n_in)])
    batch = batch if f.n_out > 1 else [batch]
    return mine, [np.split(b.full(), N, axis=1) for b in batch]


def _sliding_rate_scale(columns: list[np.ndarray]) -> np.ndarray:
    """|s' M_hat ds| + |1/2 s' dM_hat s| per sample (inputs s, ds, M_hat, dM_hat)."""
    s, ds, M_hat, dM_hat = columns
    M_hat, dM_hat = M_hat.reshape(-1, 3, 3), dM_hat.reshape(-1, 3, 3)   # transposes: quadratic forms
    return (np.abs(np.einsum("ni,nij,nj->n", s, M_hat, ds))
            + np.abs(0.5 * np.einsum("ni,nij,nj->n", s, dM_hat, s)))


def _sensitivity_scale(reference, columns: list[np.ndarray], out: int) -> np.ndarray:
    """Per sample, sum_i |d f_out / d x_i * x_i|: the size of the terms a result is the sum of.

    Rounding (of the inputs and of each intermediate) perturbs every term relatively, so an output
    that cancels (a Lyapunov rate, a margin Q - rho) is accurate relative to this, not to itself.
    """
    x = [reference.mx_in(i) for i in range(reference.n_in())]
    jac = ca.Function("term_sensitivity", x, [ca.jacobian(reference(*x)[out], xi) for xi in x])
    scale = np.zeros(N)
    for k in range(N):
        args = [col[k].reshape(reference.size_in(i), order="F") for i, col in enumerate(columns)]
        parts = jac(*args)
        scale[k] = sum(float((np.abs(np.asarray(J)) * np.abs(np.ravel(a, order="F"))).sum())
                       for J, a in zip(parts, args))
    return scale


def _compare(group: str, name: str, real: str, samples: dict[str, np.ndarray], record_property) -> None:
    """Assert the C of ``real`` precision agrees with CasADi; record the worst case."""
    geom = Geometry.table_i()
    reference = _reference(group)[name]
    f = load(geom, group, real)[name]
    exact = _arguments(f, samples)
    # The float build rounds its inputs: against the reference at the rounded inputs its
    # arithmetic alone shows; at the exact inputs, what a caller sees. Both are bounded.
    cases = {"exact inputs": exact}
    if real == "float":
        cases["rounded inputs"] = [col.astype(np.float32).astype(float) for col in exact]
    tol = DOUBLE_RTOL if real == "double" else (FLOAT_RTOL_CLOSED_LOOP if name.endswith("closed_loop_step")
                                                 else FLOAT_RTOL)
    worst = (0.0, "")
    for label, columns in cases.items():
        mine, ref = _outputs(f, reference, columns)
        for out_name, m, r in zip(f.name_out, mine, ref):
            if out_name == "residual":
                err = np.abs(np.ravel(m) - np.ravel(r)).max()
                assert err <= RESIDUAL_ATOL[real], f"{real} {name}.residual differs by {err:.3g} rad"
                continue
            if np.size(r[0]) == 0:
                continue
            err = _relative_errors(m, r)
            if name == "sliding_energy_rate":
                # dV_s = s' M_hat ds + 1/2 s' dM_hat s is a sum of terms of either sign: its
                # rounding is relative to the terms' size, not to a result that may cancel.
                err = np.abs(np.ravel(m) - np.ravel(r)) / _sliding_rate_scale(columns)
            if name == "certificate_check":
                # V_dot and the margin Q - rho are sums of terms of either sign (as above); the
                # fault flag is compared where neither decision lies within rounding of its threshold.
                j = list(f.name_out).index(out_name)
                if out_name in ("dV", "margin"):
                    err = np.abs(np.ravel(m) - np.ravel(r)) / _sensitivity_scale(reference, columns, j)
                elif out_name == "fault":
                    i_dv, i_margin = list(f.name_out).index("dV"), list(f.name_out).index("margin")
                    dv, margin = np.ravel(ref[i_dv]), np.ravel(ref[i_margin])
                    clear = ((np.abs(margin) > tol * _sensitivity_scale(reference, columns, i_margin))
                             & (np.abs(dv - 1e-12) > tol * _sensitivity_scale(reference, columns, i_dv)))
                    err = np.where(clear, err, 0.0)
            k = int(np.argmax(err))
            assert err[k] <= tol, (f"{real} {name}.{out_name}: relative error {err[k]:.3g} at sample {k} "
                                   f"({label}): inputs {[col[k].tolist() for col in columns]}")
            if err[k] >= worst[0]:
                worst = (float(err[k]), f"{out_name}, sample {k}, {label}")
    record_property(f"worst_{real}_{name}", f"{worst[0]:.3g} ({worst[1]})")
    print(f"{real} {name}: worst relative error {worst[0]:.3g} at {worst[1]}")


@needs_cc
@pytest.mark.parametrize("group, name", FUNCTIONS, ids=[n for _, n in FUNCTIONS])
def test_double_c_equals_casadi(group: str, name: str, samples, record_property) -> None:
    _compare(group, name, "double", samples, record_property)


@needs_cc
@pytest.mark.parametrize("group, name", FUNCTIONS, ids=[n for _, n in FUNCTIONS])
def test_float_c_within_1e5_of_casadi(group: str, name: str, samples, record_property) -> None:
    _compare(group, name, "float", samples, record_property)


@needs_cc
@pytest.mark.parametrize("real", ["double", "float"])
def test_metadata_matches_casadi_and_library(real: str, table_i: Geometry) -> None:
    import ctypes

    for group in catalogue():
        functions = _reference(group)
        loaded = load(table_i, group, real)
        assert list(loaded) == list(functions)
        for name, ref in functions.items():
            f = loaded[name]
            assert (f.n_in, f.n_out) == (ref.n_in(), ref.n_out())
            assert f.name_in == tuple(ref.name_in()) and f.name_out == tuple(ref.name_out())
            assert f.shape_in == tuple(ref.sparsity_in(i).shape for i in range(ref.n_in()))
            assert f.shape_out == tuple(ref.sparsity_out(i).shape for i in range(ref.n_out()))
            assert f.dtype == (np.float64 if real == "double" else np.float32)
            # The library describes itself the same way.
            name_in = getattr(f.library, f"{f.symbol}_name_in")
            name_in.restype = ctypes.c_char_p
            assert getattr(f.library, f"{f.symbol}_n_in")() == f.n_in
            assert [name_in(i).decode() for i in range(f.n_in)] == list(f.name_in)
            sizes = [ctypes.c_int() for _ in range(4)]
            getattr(f.library, f"{f.symbol}_work")(*[ctypes.byref(v) for v in sizes])
            assert [v.value for v in sizes] == [ref.sz_arg(), ref.sz_res(), 0, 0]


@needs_cc
def test_cmodel_is_a_model_backend(table_i: Geometry) -> None:
    ref = model_functions(table_i)
    X, dtheta_a = np.array(table_i.home) + (0.01, -0.02, 0.1), np.array([0.3, -1.0, 0.5])
    for real, rtol in (("double", 1e-14), ("float", 1e-5)):
        model = CModel(table_i, real)
        M, C = model.mass_matrix(X), model.coriolis_matrix(X, dtheta_a)
        assert M.shape == C.shape == (3, 3)
        np.testing.assert_allclose(M, ref["mass_matrix"](X).full(), rtol=rtol, atol=rtol * 0.06)
        np.testing.assert_allclose(C, ref["coriolis_matrix"](X, dtheta_a).full(), rtol=rtol, atol=rtol * 0.06)
        assert set(model.functions) == set(ref) | {"fk", "fk_step", "pose_margins"}


@needs_cc
def test_arguments_are_checked_and_empty_state_works(table_i: Geometry) -> None:
    f = load(table_i, "model")["mass_matrix"]
    with pytest.raises(ValueError, match="takes 1 arguments"):
        f()
    with pytest.raises(ValueError, match=r"X must have shape \(3, 1\)"):
        f(np.zeros(4))
    ctrl = load(table_i, "smc")["smc_step"]
    z = np.zeros(3)
    tau, xc_next, s, f_hat = ctrl(np.zeros((0, 1)), z + 0.1, z, z, z, z, np.eye(3), np.zeros((3, 3)), 0.001)
    assert xc_next.shape == (0, 1) and tau.shape == (3, 1)
    np.testing.assert_allclose(s.ravel(), 10 * 0.1)  # s = de + c e with c = 10


def test_missing_compiler_is_explained(monkeypatch: pytest.MonkeyPatch, tmp_path: Path, table_i: Geometry) -> None:
    monkeypatch.setenv("CC", "/nonexistent")
    monkeypatch.setenv("ANSMC_CACHE", str(tmp_path))
    with pytest.raises(CompilerNotFoundError, match=r"CC='/nonexistent'.*apt-get install gcc.*CC"):
        load(table_i, "smc")


@needs_cc
def test_cache_is_keyed_by_sources_and_flags(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setenv("ANSMC_CACHE", str(tmp_path))
    assert cache_dir() == tmp_path
    source = {"f.c": "int f(void) { return 1; }\n"}
    first = compile_library(source, "t")
    mtime = first.stat().st_mtime_ns
    assert compile_library(source, "t") == first and first.stat().st_mtime_ns == mtime
    assert compile_library({"f.c": "int f(void) { return 2; }\n"}, "t") != first
    monkeypatch.setenv("CC", f"{find_compiler()[0]} -DUNUSED")
    assert compile_library(source, "t") != first
    assert not list(tmp_path.glob(".build-*"))  # temporary folders cleaned


@needs_cc
def test_parallel_processes_share_the_cache(tmp_path: Path) -> None:
    code = ("from ansmc import Geometry; from ansmc.export import load; "
            "print(load(Geometry.table_i(), 'smc')['smc_rate'].symbol)")
    env = {**os.environ, "ANSMC_CACHE": str(tmp_path)}
    procs = [subprocess.Popen([sys.executable, "-c", code], env=env, stdout=subprocess.PIPE, text=True)
             for _ in range(3)]
    outs = [p.communicate(timeout=120)[0].strip() for p in procs]
    assert [p.returncode for p in procs] == [0, 0, 0]
    assert outs == ["ansmc_table_i_smc_rate"] * 3
    assert len(list(tmp_path.glob("*.so"))) == 1


# ----------------------------------------------------------------- the cache checks itself
_SOURCE = {"f.c": "int f(void) { return 7; }\n"}


def _call_f(path: Path) -> int:
    import ctypes

    return ctypes.CDLL(str(path)).f()


@needs_cc
def test_cache_entry_has_a_manifest_of_hashes(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    import hashlib
    import json

    monkeypatch.setenv("ANSMC_CACHE", str(tmp_path))
    path = compile_library(_SOURCE, "m", meta={"answer": 7})
    manifest = json.loads(path.with_suffix(".json").read_text())
    assert manifest["files"] == {path.name: {"sha256": hashlib.sha256(path.read_bytes()).hexdigest(),
                                             "size": path.stat().st_size}}
    assert manifest["meta"] == {"answer": 7}


@needs_cc
@pytest.mark.parametrize("damage", ["truncated", "overwritten", "manifest missing", "manifest garbled",
                                    "library missing"])
def test_a_damaged_cache_entry_is_rebuilt(monkeypatch: pytest.MonkeyPatch, tmp_path: Path, damage: str) -> None:
    monkeypatch.setenv("ANSMC_CACHE", str(tmp_path))
    path = compile_library(_SOURCE, "d")
    manifest = path.with_suffix(".json")
    good = path.read_bytes()
    if damage == "truncated":
        path.write_bytes(good[:len(good) // 3])
    elif damage == "overwritten":
        path.write_bytes(bytes(len(good)))          # same size, other content
    elif damage == "manifest missing":
        manifest.unlink()
    elif damage == "manifest garbled":
        manifest.write_text("{not json")
    else:
        path.unlink()
    again = compile_library(_SOURCE, "d")
    assert again == path and again.read_bytes() == good and manifest.is_file()
    assert _call_f(again) == 7


@needs_cc
def test_a_truncated_closed_loop_is_rebuilt_and_runs(monkeypatch: pytest.MonkeyPatch, tmp_path: Path,
                                                     table_i: Geometry) -> None:
    from ansmc.runtime import compiled_closed_loop
    from ansmc.sim.closed_loop import simulate
    from ansmc.sim.scenario import Scenario

    # Another process built the entry (a process must not truncate a library it has loaded).
    code = ("from ansmc import Geometry; from ansmc.runtime import compiled_closed_loop; "
            "from ansmc.sim.scenario import Scenario; "
            "compiled_closed_loop(Geometry.table_i(), Scenario(controller='smc'))")
    subprocess.run([sys.executable, "-c", code], env={**os.environ, "ANSMC_CACHE": str(tmp_path)}, check=True)
    (library,) = tmp_path.glob("closed_loop_*.so")
    library.write_bytes(library.read_bytes()[:4096])
    monkeypatch.setenv("ANSMC_CACHE", str(tmp_path))
    scenario = Scenario(controller="smc", duration=0.05)
    loop, x0 = compiled_closed_loop(table_i, scenario)
    xs, logs = loop.run(x0, 0, 50)
    reference = simulate(table_i, scenario, backend="casadi")
    np.testing.assert_allclose(xs, reference.x, rtol=0, atol=1e-12)
    np.testing.assert_allclose(logs[:, 12:15], reference.signals["tau"][:50], rtol=0, atol=1e-9)


@needs_cc
def test_a_cached_closed_loop_is_loaded_without_building_the_graph(monkeypatch: pytest.MonkeyPatch,
                                                                    tmp_path: Path, table_i: Geometry) -> None:
    import ansmc.runtime as runtime
    from ansmc.sim.closed_loop import simulate
    from ansmc.sim.scenario import Scenario

    monkeypatch.setenv("ANSMC_CACHE", str(tmp_path))
    scenario = Scenario(controller="ansmc_pid", duration=0.2)
    first = simulate(table_i, scenario, backend="c")

    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError("build_closed_loop called on a cache hit")

    monkeypatch.setattr(runtime, "build_closed_loop", refuse)
    second = simulate(table_i, scenario.replace(duration=0.3), backend="c")   # the duration is not in the key
    assert np.array_equal(second.x[:first.t.size], first.x)
    assert np.array_equal(second.signals["tau"][:first.t.size], first.signals["tau"])
    with pytest.raises(AssertionError, match="cache hit"):       # other gains: another graph
        simulate(table_i, scenario.replace(h=2e-3), backend="c")


@needs_cc
def test_the_unoptimised_closed_loop_gives_the_optimised_states(monkeypatch: pytest.MonkeyPatch, tmp_path: Path,
                                                                table_i: Geometry) -> None:
    """generate's smoke run of a file's own reference builds its loop at -O0 (runtime.UNOPTIMISED_FLAGS):
    the states and the log are the -O3 build's to the bit, from a cache entry of its own."""
    from ansmc.runtime import c_runner, unoptimised_c_runner
    from ansmc.sim.closed_loop import simulate
    from ansmc.sim.scenario import Scenario

    monkeypatch.setenv("ANSMC_CACHE", str(tmp_path))
    scenario = Scenario(controller="ansmc_itsm", duration=0.3)
    quick, optimised = simulate(table_i, scenario, backend=unoptimised_c_runner), simulate(table_i, scenario, backend=c_runner)
    assert np.array_equal(quick.x, optimised.x)
    assert all(np.array_equal(quick.signals[name], optimised.signals[name]) for name in quick.signals)
    assert len(list(tmp_path.glob("*closed_loop-*.so"))) == 2


@needs_cc
def test_an_unwritable_cache_is_bypassed_with_a_warning(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    import ansmc.runtime as runtime
    from ansmc.runtime import CacheWarning

    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder\n")
    monkeypatch.setenv("ANSMC_CACHE", str(blocker / "cache"))     # mkdir fails: NotADirectoryError, even as root
    monkeypatch.setattr(runtime, "_TEMPORARY", [])
    with pytest.warns(CacheWarning, match=r"cannot be written.*set ANSMC_CACHE to a writable folder"):
        path = compile_library(_SOURCE, "u")
    assert _call_f(path) == 7 and blocker.read_text() == "not a folder\n"
    assert path.parent == runtime._TEMPORARY[0] and path.with_suffix(".json").is_file()
    assert compile_library(_SOURCE, "u") == path                   # reused within the process, warned once
    shutil.rmtree(runtime._TEMPORARY[0])


def test_without_a_compiler_simulate_runs_on_casadi_with_a_note(monkeypatch: pytest.MonkeyPatch, tmp_path: Path,
                                                               capsys: pytest.CaptureFixture[str]) -> None:
    import json

    from ansmc import cli

    monkeypatch.setenv("CC", "/nonexistent/cc")
    monkeypatch.setenv("ANSMC_CACHE", str(tmp_path / "cache"))
    assert cli.main(["simulate", "--controller", "smc", "--duration", "2", "--out", str(tmp_path / "out")]) == 0
    err = capsys.readouterr().err
    notes = [line for line in err.splitlines() if line.startswith("note:")]
    assert len(notes) == 1 and "CasADi's VM" in notes[0] and "CC='/nonexistent/cc'" in notes[0]
    table = json.loads((tmp_path / "out" / "table3.json").read_text())
    assert set(table["controllers"]) == {"smc"}
    assert not list(tmp_path.rglob("*.so"))                     # nothing was compiled


def test_the_modules_left_out_of_the_cache_key_build_nothing() -> None:
    """Each module of UNCOMPILED exists and does not import CasADi: it builds no expression a
    library is compiled from, so the key leaves it out."""
    root = Path(ansmc.__file__).parent
    for name in UNCOMPILED:
        text = (root / name).read_text(encoding="utf-8")
        assert not re.search(r"^\s*(import casadi|from casadi)", text, re.M), name
