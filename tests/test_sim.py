"""Simulation: exact reference derivatives, the plant's effects, the closed loop's
wiring, the metrics, and the paper's claim (ordering of the three controllers)."""

from __future__ import annotations

import json

import casadi as ca
import numpy as np
import pytest

from ansmc import Geometry
from ansmc.analysis.metrics import convergence_time, rms_errors, summary, total_variation_rate
from ansmc.analysis.table3 import run_controllers
from ansmc.controllers import make_controller, with_overrides
from ansmc.derive.casadi_model import model_functions
from ansmc.kinematics import KinematicsError, ik
from ansmc.sim.closed_loop import LOG, build_closed_loop, progress_bar, simulate
from ansmc.sim.plant import PlantOptions, disturbance_expr, friction_expr
from ansmc.sim.scenario import Scenario
from ansmc.sim.trajectory import Circle, joint_reference, joint_reference_expr
from conftest import ROOT


def test_reference_derivatives_are_exact(table_i: Geometry) -> None:
    t = ca.SX.sym("t")
    theta, dtheta, ddtheta = joint_reference_expr(table_i, Circle(), t)
    ad = ca.Function("ad", [t], [theta, ca.jacobian(theta, t), ca.jacobian(ca.jacobian(theta, t), t),
                                 dtheta, ddtheta])
    times = np.linspace(0.0, 2.0, 101)
    theta_np, dtheta_np, ddtheta_np = joint_reference(table_i, Circle(), times)
    for k, tk in enumerate(times):
        th, d_ad, dd_ad, d_cl, dd_cl = (v.full().ravel() for v in ad(tk))
        assert np.allclose(d_cl, d_ad, rtol=0, atol=1e-13) and np.allclose(dd_cl, dd_ad, rtol=0, atol=1e-12)
        assert np.allclose(theta_np[k], th, atol=1e-15)
        assert np.allclose(dtheta_np[k], d_cl, atol=1e-14) and np.allclose(ddtheta_np[k], dd_cl, atol=1e-13)
    # The paper's circle starts 0.03 m from home: the first desired pose is not the initial one.
    assert np.allclose(Circle().poses(table_i, np.array([0.0]))[0], [0.28, np.sqrt(3) / 12, 0.0])


def test_friction_and_disturbance() -> None:
    v = ca.SX.sym("v", 3)
    t = ca.SX.sym("t")
    opts = PlantOptions()
    F = ca.Function("F", [v], [friction_expr(opts, v)])
    assert np.allclose(F([0.0, 0.5, -0.5]).full().ravel(), [0.0, 2 * 0.5 + 0.01, -2 * 0.5 - 0.01])  # sgn(0) = 0
    rho = ca.Function("rho", [t], [disturbance_expr(opts, t)])
    assert np.all(rho(7.999).full() == 0)
    assert np.allclose(rho(9.0).full().ravel(), [0.4 * np.sin(18), 0.5 * np.sin(13.5), -0.4 * np.sin(9)])
    off = PlantOptions(friction=False, disturbance=False)
    assert np.all(ca.Function("F0", [v], [friction_expr(off, v)])([1, 2, 3]).full() == 0)
    with pytest.raises(ValueError, match=r"model_error must be < 1"):
        PlantOptions(model_error=1.0)


@pytest.mark.parametrize("mode", ["continuous", "sampled"])
def test_closed_loop_shares_one_model_between_plant_and_controller(table_i: Geometry, mode: str) -> None:
    scenario = Scenario(controller="ansmc_itsm", mode=mode)
    loop = build_closed_loop(table_i, scenario)
    ctrl = make_controller("ansmc_itsm")
    fns = model_functions(table_i)
    rng = np.random.default_rng(5)
    X = np.asarray(table_i.home) + [0.01, 0.02, -0.05]
    v = rng.normal(0, 0.5, 3)
    xc = ctrl.initial_state() + rng.normal(0, 0.1, ctrl.n_state)
    t = 9.3
    _, log = loop.step(np.concatenate([X, v, xc]), t)
    log = dict(zip(LOG, np.split(log.full().ravel(), len(LOG))))
    theta_d, dtheta_d, ddtheta_d = (a[0] for a in joint_reference(table_i, Circle(), np.array([t])))
    theta_a = ik(table_i, X)[0]
    M, C = fns["mass_matrix"](X).full(), fns["coriolis_matrix"](X, v).full()
    expected = ctrl.rate(xc, theta_d, dtheta_d, ddtheta_d, theta_a, v, 0.9 * M, 0.9 * C)
    assert np.allclose(log["tau"], expected[0].full().ravel(), rtol=1e-12, atol=1e-12)
    assert np.allclose(log["theta_a"], theta_a, atol=1e-14)
    # f is the lumped uncertainty of eq. (2): tau = M_hat ddtheta + C_hat dtheta + f on the true plant.
    friction = 2 * v + 0.01 * np.sign(v)
    rho = np.array([0.4 * np.sin(2 * t), 0.5 * np.sin(1.5 * t), -0.4 * np.sin(t)])
    ddtheta = np.linalg.solve(M, log["tau"] - C @ v - friction - rho)
    assert np.allclose(log["f_true"], log["tau"] - 0.9 * (M @ ddtheta + C @ v), atol=1e-12)


def test_initial_state_is_at_rest_at_home(table_i: Geometry) -> None:
    loop = build_closed_loop(table_i, Scenario(controller="ansmc_pid"))
    assert np.array_equal(loop.x0[:3], table_i.home) and np.all(loop.x0[3:6] == 0)
    W = loop.controller.unpack(loop.x0[6:])["W"]
    assert np.array_equal(W, 0.1 * np.eye(7, 3))


def test_metrics_on_known_signals() -> None:
    t = np.arange(0, 20001) * 1e-3
    e = np.stack([np.full_like(t, 2.0), np.sin(t), 1e-4 * np.ones_like(t)], axis=1)
    E = rms_errors(t, e)
    assert E[0] == pytest.approx(2.0) and E[2] == pytest.approx(1e-4)
    assert E[1] == pytest.approx(np.sqrt(np.mean(np.sin(t[1000:]) ** 2)))
    tau = np.stack([np.where(np.arange(t.size) % 2, 1.0, -1.0), t, 0 * t], axis=1)
    tv = total_variation_rate(t, tau)
    assert tv[0] == pytest.approx(2.0 * 19000 / 19.0) and tv[1] == pytest.approx(1.0) and tv[2] == 0
    decaying = np.exp(-5 * t)[:, None] * np.ones(3)
    assert convergence_time(t, decaying) == pytest.approx(np.log(1000) / 5, abs=1e-3)
    assert convergence_time(t, np.ones((t.size, 3))) is None


@pytest.fixture(scope="module", params=["continuous", "sampled"])
def paper_runs(request: pytest.FixtureRequest, table_i: Geometry) -> dict:
    return {name: summary(r) for name, r in
            run_controllers(table_i, Scenario(mode=request.param), progress=False).items()}


def test_ordering_of_the_controllers_on_every_joint(paper_runs: dict) -> None:
    E = {name: np.array(m["E"]) for name, m in paper_runs.items()}
    assert np.all(E["smc"] > E["ansmc_pid"]) and np.all(E["ansmc_pid"] > E["ansmc_itsm"])
    # The neural controllers chatter far less than SMC and converge faster than it.
    assert sum(paper_runs["ansmc_itsm"]["tv"]) < 0.05 * sum(paper_runs["smc"]["tv"])
    assert paper_runs["ansmc_itsm"]["t_conv"] < paper_runs["ansmc_pid"]["t_conv"]


def test_invalid_options_are_refused_before_any_simulation(table_i: Geometry) -> None:
    calls = []

    def never(*args):
        calls.append(args)
        raise AssertionError("simulated")

    with pytest.raises(ValueError, match=r"step h must be positive"):
        Scenario(h=0.0)
    with pytest.raises(ValueError, match=r"unknown controller 'pd'"):
        Scenario(controller="pd")
    with pytest.raises(ValueError, match=r"SMCGains.kappa\[0\] must be positive"):
        with_overrides(Scenario(controller="smc").gains, {"kappa": "-1"})
    with pytest.raises(ValueError, match=r"not a whole number of steps"):
        Scenario(duration=1.0005, h=1e-3)
    with pytest.raises(KinematicsError, match=r"leg \d cannot reach the path at t = "):
        run_controllers(table_i, Scenario(trajectory=Circle(radius=0.25)), simulate_fn=never)
    assert not calls


def test_divergence_is_reported(table_i: Geometry) -> None:
    # A step far beyond ode5's stability region for H = 5000 makes the loop blow up.
    scenario = Scenario(controller="smc", gains=with_overrides(Scenario(controller="smc").gains, {"H": "5000"}),
                        duration=1.0, h=0.01)
    with pytest.raises(FloatingPointError, match=r"smc: the closed loop diverged before t = "):
        simulate(table_i, scenario)



def test_committed_reproduction_is_fresh(paper_runs: dict, request: pytest.FixtureRequest) -> None:
    """docs/reproduction (the source of the README's tables) holds what the code computes now."""
    mode = request.node.callspec.params["paper_runs"]
    report = json.loads((ROOT / "docs" / "reproduction" / "report.json").read_text())
    committed = report["settings"][f"{mode}, friction on"]
    for name, fresh in paper_runs.items():
        for key in ("E", "tv", "tau_peak"):
            assert np.allclose(committed[name][key], fresh[key], rtol=1e-9, atol=0), (mode, name, key)
    if mode == "continuous":
        table = json.loads((ROOT / "docs" / "reproduction" / "table3.json").read_text())
        for name, fresh in paper_runs.items():
            assert np.allclose(table["controllers"][name]["E"], fresh["E"], rtol=1e-9, atol=0)


@pytest.mark.parametrize("controller", ["smc", "ansmc_itsm"])
def test_numpy_reference_loop_agrees_with_the_compiled_step(table_i: Geometry, controller: str) -> None:
    """The NumPy loop (SymPy model, NumPy law) and the CasADi/C step share no evaluation code."""
    from ansmc.sim.reference import simulate_numpy

    scenario = Scenario(controller=controller, duration=0.3)
    x_numpy = simulate_numpy(table_i, scenario)
    for backend in ("casadi", "c"):
        x = simulate(table_i, scenario, backend=backend).x
        assert np.max(np.abs(x - x_numpy)) < 1e-10, backend


@pytest.mark.parametrize("mode", ["continuous", "sampled"])
def test_c_backend_reproduces_table_iii(table_i: Geometry, mode: str) -> None:
    """Table III through the compiled loop equals the CasADi path's (docs/reproduction, ≤ 1e-9)."""
    from functools import partial

    report = json.loads((ROOT / "docs" / "reproduction" / "report.json").read_text())
    committed = tuple(report["settings"][f"{mode}, friction on"])      # the controllers the report has
    runs = run_controllers(table_i, Scenario(mode=mode), committed, progress=False,
                           simulate_fn=partial(simulate, backend="c"))
    for name, result in runs.items():
        fresh = summary(result)
        for key in ("E", "tv", "tau_peak"):
            assert np.allclose(fresh[key], report["settings"][f"{mode}, friction on"][name][key],
                               rtol=1e-9, atol=0), (mode, name, key)


@pytest.mark.parametrize("log_lines", [1, 10])
def test_progress_in_a_log_writes_its_lines_at_each_step(log_lines: int, capsys: pytest.CaptureFixture[str]) -> None:
    """stderr not a terminal: ``log_lines`` whole lines (no carriage return), at each tenth for a
    sweep's ten, the last at 100 %, whatever the number of updates (48 batches here)."""
    show = progress_bar("sweep quick", log_lines)
    for done in range(1, 49):
        show(done / 48)
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == log_lines and "\r" not in "".join(lines)
    assert lines[-1].endswith("100.0 %") and lines[0].startswith("sweep quick ")
    if log_lines == 10:
        assert [float(line.split()[-2]) for line in lines[:3]] == [10.4, 20.8, 31.2]
