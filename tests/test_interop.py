"""Interoperability: python-control blocks and the MuJoCo plant against the project's loop.

* python-control: the interconnected closed loop, integrated by SciPy's adaptive DOP853
  (rtol 1e-10), against the project's fixed-step ode5 (h = 1 ms) on smooth scenarios;
  the plant's linearisation (``control.linearize``) against central differences.
* MuJoCo: the MJCF for any geometry, and the compiled controllers driving MuJoCo
  instead of the project's plant on the paper's scenario (sampled mode, 20 s).
"""

from __future__ import annotations

import json
from pathlib import Path

import mujoco
import numpy as np
import pytest

from ansmc import Geometry
from ansmc.analysis.metrics import summary
from ansmc.analysis.table3 import run_controllers, table3
from ansmc.controllers import ITSMGains, SMCGains, make_controller, names
from ansmc.interop.control import closed_loop_response, closed_loop_system, linearize_plant, plant_system
from ansmc.interop.mjcf import JOINT_NAMES, MujocoSettings, build_model, mjcf_xml, spec_indices
from ansmc.interop.mujoco_plant import (MujocoResult, MujocoRobot, compiled_step, draw_mujoco_run,
                                        simulate_mujoco)
from ansmc.kinematics import ik
from ansmc.sim.closed_loop import build_closed_loop, simulate
from ansmc.sim.plant import PlantOptions
from ansmc.sim.scenario import Scenario

# ------------------------------------------------------------------ python-control

#: Smooth plant: no Coulomb friction (its sgn), the disturbance from t = 0 (rho(0) = 0,
#: so no jump at its onset). With it, smc with kappa = 1e-9 has a negligible sgn term and
#: ansmc_pid has none at all, because |s| never exceeds lambda = 2 and K_hat stays 0.
SMOOTH = PlantOptions(coulomb=(0.0, 0.0, 0.0), disturbance_onset=0.0)
SMOOTH_CASES = {"smc": SMCGains(kappa=1e-9), "ansmc_pid": None}


def _state_groups(ctrl_n_state: int) -> dict[str, slice]:
    groups = {"X": slice(0, 3), "dtheta_a": slice(3, 6)}
    if ctrl_n_state:
        groups["xc"] = slice(6, 6 + ctrl_n_state)
    return groups


@pytest.mark.parametrize("name", list(SMOOTH_CASES))
def test_closed_loop_response_matches_ode5(table_i: Geometry, name: str, record_property) -> None:
    """The interconnected python-control loop, integrated adaptively, differs from the
    project's ode5 at h = 1 ms by ode5's own discretisation error.

    ode5 is fifth order: its global error at h is (x_h - x_{h/2}) * 32/31 to leading
    order (Richardson), and DOP853 at rtol 1e-10 is far more accurate than that here. So
    the measured difference must equal the Richardson estimate, within 25 %, in every
    group of states: not merely lie below a loose bound.
    """
    scenario = Scenario(controller=name, gains=SMOOTH_CASES[name], plant=SMOOTH, duration=1.0)
    response = closed_loop_response(table_i, scenario)
    x_ivp = response.states.T
    x_h = simulate(table_i, scenario).x
    x_h2 = simulate(table_i, scenario.replace(h=scenario.h / 2)).x[::2]
    if name == "ansmc_pid":
        K = x_ivp[:, 6:][:, make_controller(name).layout["K"]]
        assert np.all(K == 0.0), "K_hat adapted: the switching term is on, the case is not smooth"
    for group, sl in _state_groups(x_h.shape[1] - 6).items():
        difference = float(np.max(np.abs(x_h[:, sl] - x_ivp[:, sl])))
        richardson = float(np.max(np.abs(x_h[:, sl] - x_h2[:, sl]))) * 32.0 / 31.0
        record_property(f"{name}_{group}_difference", difference)
        record_property(f"{name}_{group}_richardson", richardson)
        print(f"\n[{name}] {group}: |ode5(1 ms) - DOP853| = {difference:.3e}, Richardson estimate {richardson:.3e}")
        assert abs(difference / richardson - 1.0) < 0.25, (group, difference, richardson)


def test_closed_loop_system_signals(table_i: Geometry) -> None:
    """State layout [X; dtheta_a; xc] as SimResult.x, no external inputs, named outputs."""
    system, x0 = closed_loop_system(table_i, Scenario(controller="ansmc_itsm"))
    assert system.ninputs == 0
    assert system.nstates == x0.size == 6 + make_controller("ansmc_itsm").n_state
    assert system.state_labels[:6] == ["plant_x", "plant_y", "plant_phi",
                                       "plant_dtheta_a[0]", "plant_dtheta_a[1]", "plant_dtheta_a[2]"]
    assert system.state_labels[6] == "controller_integral[0]"
    assert "tau[2]" in system.output_labels and "theta_d[0]" in system.output_labels
    np.testing.assert_array_equal(x0, build_closed_loop(table_i, Scenario(controller="ansmc_itsm")).x0)


def test_sampled_scenario_refused(table_i: Geometry) -> None:
    with pytest.raises(ValueError, match="continuous"):
        closed_loop_response(table_i, Scenario(mode="sampled", duration=0.01))


def _central(fun, z0: np.ndarray, eps: float) -> np.ndarray:
    return np.column_stack([(fun(z0 + eps * e) - fun(z0 - eps * e)) / (2.0 * eps) for e in np.eye(z0.size)])


def test_linearize_plant_matches_central_differences(table_i: Geometry, record_property) -> None:
    """control.linearize about a point of the paper's run (t = 9 s: friction and the
    disturbance on) against central differences (step 1e-5) of the plant's rhs and
    outputs. control.linearize uses forward differences of step 1e-6: truncation
    ~ 5e-7 |f''|, measured below 1e-5 of every column's norm; bound 1e-4."""
    run = simulate(table_i, Scenario(controller="ansmc_itsm", duration=9.0))
    X, v, tau, t = run.x[-1, :3], run.x[-1, 3:6], run.signals["tau"][-1], float(run.t[-1])
    assert np.min(np.abs(v)) > 1e-3                       # away from the sgn of Coulomb friction
    lin = linearize_plant(table_i, X, v, tau, t=t)
    plant = plant_system(table_i)
    x0 = np.concatenate([X, v])
    A = _central(lambda x: plant.dynamics(t, x, tau), x0, 1e-5)
    B = _central(lambda u: plant.dynamics(t, x0, u), tau, 1e-5)
    C = _central(lambda x: plant.output(t, x, tau), x0, 1e-5)
    assert lin.state_labels == plant.state_labels and lin.input_labels == plant.input_labels
    for label, ours, reference in (("A", lin.A, A), ("B", lin.B, B), ("C", lin.C, C)):
        rel = np.linalg.norm(ours - reference, axis=0) / np.linalg.norm(reference, axis=0)
        record_property(f"linearize_{label}_worst_column_rel", float(rel.max()))
        print(f"\nlinearize {label}: worst column relative difference {rel.max():.2e}")
        assert rel.max() < 1e-4, (label, rel)
    np.testing.assert_array_equal(lin.D, 0.0)
    # The outputs' pose rows are the identity; dtheta_a does not enter the joint angles.
    np.testing.assert_allclose(lin.C[6:, :3], np.eye(3), atol=1e-9)
    np.testing.assert_allclose(lin.C[:3, 3:], 0.0, atol=1e-9)


# ------------------------------------------------------------------------ MJCF


def test_mjcf_any_geometry(geom: Geometry) -> None:
    """The MJCF builds for Table I and the asymmetric robot (mixed branch): 9 joints,
    3 connects, motors on the active hinges, no gravity or contacts, the masses of the
    geometry, and a keyframe assembled at the home pose on the geometry's branch."""
    m = build_model(geom)
    d = mujoco.MjData(m)
    assert (m.nq, m.nv, m.neq, m.nu) == (9, 9, 3, 3)
    assert np.all(m.opt.gravity == 0.0) and m.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    idx_q, idx_v = spec_indices(m)
    motor_joints = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in m.actuator_trnid[:, 0]]
    assert motor_joints == list(JOINT_NAMES[:3])
    expected = 3 * (geom.active_link.mass + geom.passive_link.mass) + geom.platform.mass
    assert m.body_mass.sum() == pytest.approx(expected, rel=1e-15)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    mujoco.mj_forward(m, d)
    theta_a, theta_p = ik(geom, geom.home)
    np.testing.assert_allclose(d.qpos[idx_q], np.concatenate([theta_a, theta_p, geom.home]), atol=0)
    assert d.nefc == 9 and np.max(np.abs(d.efc_pos)) < 1e-15
    robot = MujocoRobot(geom)
    assert robot.loop_closure() < 1e-15
    np.testing.assert_allclose(robot.points(d.qpos[idx_q])["A"], np.array(geom.base), atol=1e-15)
    assert f'<mujoco model="{geom.name}">' in mjcf_xml(geom)


def test_mujoco_settings_validated() -> None:
    with pytest.raises(ValueError, match="below 2 timestep"):
        MujocoSettings(timestep=1e-3, solref=(1e-3, 1.0))
    with pytest.raises(ValueError, match="integrator"):
        MujocoSettings(integrator="ode5")
    with pytest.raises(ValueError, match="solimp"):
        MujocoSettings(solimp=(0.9, 0.95))


# ------------------------------------------------------------------ MuJoCo plant

#: Bound on max_i |C_i(leg) - C_i(platform)| along a run, m. Measured with the default
#: settings (RK4, 0.25 ms, solref (0.5 ms, 1), solimp 0.9999): <= 2e-9 m at the start
#: (the reaching phase), ~2e-11 m afterwards.
LOOP_CLOSURE_BOUND = 1e-8
#: MuJoCo plant against the model plant, both sampled: RMS errors within this ratio.
#: Measured within 0.07 %; the brief asks for a factor of 3, RK4 earns 1 %.
PLANT_RATIO = 1.01
#: The baselines not in the paper: super_twisting measured 1.3 % (its torque chatters at the
#: sample rate in the sampled mode, so the plants' integrators differ more), computed_torque 0.01 %.
BASELINE_PLANT_RATIO = 1.03


@pytest.fixture(scope="module")
def runs(table_i: Geometry) -> dict[str, dict]:
    """The paper's scenario, sampled, 20 s, on MuJoCo and on the model plant."""
    scenario = Scenario(mode="sampled")
    mujoco_runs = run_controllers(table_i, scenario, progress=False, simulate_fn=simulate_mujoco)
    model_runs = run_controllers(table_i, scenario, progress=False,
                                 simulate_fn=lambda g, s, p: simulate(g, s, p, backend="c"))
    return {"mujoco": mujoco_runs, "model": model_runs}


def test_mujoco_ordering_and_model_plant(runs: dict[str, dict], record_property) -> None:
    """On MuJoCo, smc > ansmc_pid > ansmc_itsm on every joint, and every RMS error is
    within PLANT_RATIO of the model plant's (BASELINE_PLANT_RATIO for the baselines)."""
    E = {plant: {name: np.array(summary(r)["E"]) for name, r in results.items()} for plant, results in runs.items()}
    for name in names():
        ratio = E["mujoco"][name] / E["model"][name]
        record_property(f"{name}_E_mujoco", E["mujoco"][name].tolist())
        record_property(f"{name}_E_ratio_mujoco_over_model", ratio.tolist())
        print(f"\n{name}: E MuJoCo {E['mujoco'][name]}, model {E['model'][name]}, ratio {ratio}")
        bound = PLANT_RATIO if name in names(paper_only=True) else BASELINE_PLANT_RATIO
        assert np.all(np.abs(ratio - 1.0) < bound - 1.0), (name, ratio)
    assert np.all(E["mujoco"]["smc"] > E["mujoco"]["ansmc_pid"])
    assert np.all(E["mujoco"]["ansmc_pid"] > E["mujoco"]["ansmc_itsm"])


def test_mujoco_loop_closure(runs: dict[str, dict], record_property) -> None:
    """The soft connects hold the loops closed along every 20 s run."""
    for name, result in runs["mujoco"].items():
        worst = float(result.mujoco.loop_closure.max())
        record_property(f"{name}_loop_closure_max", worst)
        print(f"\n{name}: max loop-closure error {worst:.2e} m")
        assert worst < LOOP_CLOSURE_BOUND, (name, worst)


def test_mujoco_result_layout(runs: dict[str, dict], table_i: Geometry) -> None:
    """Same layout as the model plant's SimResult: table3.json is written unchanged."""
    mj, model = runs["mujoco"]["ansmc_itsm"], runs["model"]["ansmc_itsm"]
    assert isinstance(mj, MujocoResult)
    assert mj.x.shape == model.x.shape and mj.signals.keys() == model.signals.keys()
    np.testing.assert_array_equal(mj.t, model.t)
    for key in ("theta_a", "dtheta_a", "theta_d", "dtheta_d", "tau", "s", "f_hat"):   # same start, at rest at home
        np.testing.assert_allclose(mj.signals[key][0], model.signals[key][0], rtol=1e-12, atol=1e-12)
    # f_true uses MuJoCo's accelerations, soft-constrained (NOTES: ~5e-5 from rigid).
    np.testing.assert_allclose(mj.signals["f_true"][0], model.signals["f_true"][0], rtol=1e-3)
    table = json.loads(json.dumps(table3(runs["mujoco"])))
    assert table["mode"] == "sampled" and set(table["controllers"]) == set(names())
    # The platform pose in x is MuJoCo's, which the controller's FK of the joints tracks.
    assert np.max(np.abs(mj.x[:, :3] - mj.mujoco.qpos[:, 6:])) == 0.0
    assert np.max(np.abs(mj.mujoco.qpos[:, :3] - mj.signals["theta_a"])) < 1e-12


def test_mujoco_refuses_continuous_mode_and_odd_steps(table_i: Geometry) -> None:
    with pytest.raises(ValueError, match="sampled"):
        simulate_mujoco(table_i, Scenario(mode="continuous", duration=0.01))
    with pytest.raises(ValueError, match="whole number"):
        simulate_mujoco(table_i, Scenario(mode="sampled", duration=0.01),
                        settings=MujocoSettings(timestep=3e-4, solref=(6e-4, 1.0)))


def test_compiled_step_with_other_gains(table_i: Geometry) -> None:
    """A scenario's own gains are compiled too; the C step equals the CasADi step."""
    ctrl = make_controller("ansmc_itsm", ITSMGains(c=12.0, H=4.0))
    step = compiled_step(table_i, ctrl)
    rng = np.random.default_rng(1)
    M = np.diag([0.05, 0.06, 0.07])
    args = (ctrl.initial_state(), rng.normal(size=3) * 0.01, rng.normal(size=3), rng.normal(size=3), np.zeros(3),
            rng.normal(size=3), M, 0.01 * M, 1e-3)
    for ours, reference in zip(step(*args), ctrl.step(*args)):
        np.testing.assert_allclose(ours, reference.full(), rtol=1e-13, atol=1e-15)


def test_mujoco_asymmetric_geometry(record_property) -> None:
    """The MuJoCo plant runs any geometry: the asymmetric robot (branch [1, -1, 1]) tracks
    like on its model plant, with the loops closed."""
    geom = Geometry.from_toml(Path(__file__).resolve().parents[1] / "examples" / "geometries" / "asymmetric.toml")
    scenario = Scenario(controller="ansmc_itsm", mode="sampled", duration=2.0)
    mj, model = simulate_mujoco(geom, scenario), simulate(geom, scenario)
    window = mj.t >= 1.0
    rms = [np.sqrt(np.mean(r.e[window] ** 2, axis=0)) for r in (mj, model)]
    record_property("asymmetric_rms_ratio", (rms[0] / rms[1]).tolist())
    np.testing.assert_allclose(rms[0], rms[1], rtol=0.01)
    assert mj.mujoco.loop_closure.max() < LOOP_CLOSURE_BOUND


def test_draw_mujoco_run(runs: dict[str, dict], table_i: Geometry, tmp_path) -> None:
    result = runs["mujoco"]["ansmc_itsm"]
    for source, name in ((result, "from_result.png"), (result.mujoco, "from_log.png")):
        path = draw_mujoco_run(source, table_i, tmp_path / name)
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and path.stat().st_size > 50_000
