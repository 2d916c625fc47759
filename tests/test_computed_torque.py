"""Computed-torque control (`computed_torque`, not in the paper): the law, its gains rule, its
friction model, the exact linearisation on an ideal plant and on the plant with friction, and its C.
"""

from __future__ import annotations

import numpy as np
import pytest

from ansmc.controllers import SMCGains, gains_from_toml, get, make_controller, names
from ansmc.controllers.library.computed_torque import BANDWIDTH, ComputedTorqueGains
from ansmc.export import load
from ansmc.geometry import Geometry
from ansmc.runtime import CompilerNotFoundError, find_compiler
from ansmc.sim.closed_loop import simulate
from ansmc.sim.plant import PlantOptions
from ansmc.sim.scenario import Scenario

try:
    find_compiler()
    HAVE_CC = True
except CompilerNotFoundError:
    HAVE_CC = False


def _inputs(rng: np.random.Generator) -> list[np.ndarray]:
    A = rng.normal(size=(3, 3))
    return [np.zeros(0), *(rng.normal(size=3) for _ in range(5)), A @ A.T + 3 * np.eye(3), rng.normal(size=(3, 3))]


def test_registered_as_a_baseline() -> None:
    kind = get("computed_torque")
    assert "computed_torque" in names() and "computed_torque" not in names(paper_only=True)
    assert kind.title == "CTC (not in the paper)" and kind.lyapunov is None


def test_gains_rule_double_pole_at_the_smc_bandwidth() -> None:
    g = ComputedTorqueGains()
    assert BANDWIDTH == SMCGains().c[0] == 10.0
    for kp, kd in zip(g.kp, g.kd):
        np.testing.assert_allclose(np.roots([1.0, kd, kp]), [-BANDWIDTH, -BANDWIDTH], atol=1e-6)
    with pytest.raises(ValueError, match=r"ComputedTorqueGains.kd\[1\] must be positive"):
        ComputedTorqueGains(kd=(20.0, -1.0, 20.0))


def test_law_is_feedback_linearisation_with_pd() -> None:
    ctrl = make_controller("computed_torque", ComputedTorqueGains(kp=(90.0, 100.0, 110.0), kd=(18.0, 20.0, 22.0)))
    kp, kd = np.array([90.0, 100.0, 110.0]), np.array([18.0, 20.0, 22.0])
    rng = np.random.default_rng(11)
    for _ in range(50):
        xc, thd, dthd, ddthd, tha, dtha, M, C = _inputs(rng)
        tau, dxc, s, f_hat = (o.full().ravel() for o in ctrl.rate(xc, thd, dthd, ddthd, tha, dtha, M, C))
        e, de = thd - tha, dthd - dtha
        np.testing.assert_allclose(tau, M @ (ddthd + kd * de + kp * e) + C @ dtha, rtol=1e-13, atol=1e-12)
        np.testing.assert_allclose(s, de + 0.5 * kd * e, rtol=1e-14)
        assert dxc.size == 0 and np.all(f_hat == 0)


def test_ideal_plant_gives_the_linear_error_dynamics(table_i: Geometry) -> None:
    """Exact model, no friction, no disturbance: e'' + Kd e' + Kp e = 0 exactly, so each joint's
    error is (e0 + (de0 + c e0) t) exp(-c t) with the double pole c = 10 rad/s."""
    ideal = PlantOptions(model_error=0.0, friction=False, disturbance=False)
    run = simulate(table_i, Scenario(controller="computed_torque", plant=ideal, duration=1.0))
    e = run.e
    de = run.signals["dtheta_d"] - run.signals["dtheta_a"]
    c, t = BANDWIDTH, run.t[:, None]
    expected = (e[0] + (de[0] + c * e[0]) * t) * np.exp(-c * t)
    assert np.max(np.abs(e[0])) > 1e-3                 # the run starts off the reference
    np.testing.assert_allclose(e, expected, rtol=0, atol=1e-9 * np.max(np.abs(e[0])) + 1e-12)


def test_friction_model_is_evaluated_at_the_mean_velocity_over_the_hold() -> None:
    gains = ComputedTorqueGains(viscous=(1.5, 2.0, 2.5), coulomb=(0.01, 0.02, 0.03), hold=2e-3)
    ctrl = make_controller("computed_torque", gains)
    fv, fc = np.array(gains.viscous), np.array(gains.coulomb)
    rng = np.random.default_rng(12)
    for _ in range(50):
        xc, thd, dthd, ddthd, tha, dtha, M, C = _inputs(rng)
        tau = ctrl.rate(xc, thd, dthd, ddthd, tha, dtha, M, C)[0].full().ravel()
        v = ddthd + 20.0 * (dthd - dtha) + 100.0 * (thd - tha)
        w = dtha + 1e-3 * v
        np.testing.assert_allclose(tau, M @ v + C @ dtha + fv * w + fc * np.sign(w), rtol=1e-13, atol=1e-12)
    # the default has no friction model: the law of test_law_is_feedback_linearisation_with_pd
    g = ComputedTorqueGains()
    assert g.viscous == g.coulomb == (0.0, 0.0, 0.0) and g.hold == 0.0
    with pytest.raises(ValueError, match=r"ComputedTorqueGains.coulomb\[2\] must be non-negative"):
        ComputedTorqueGains(coulomb=(0.01, 0.01, -0.01))
    with pytest.raises(ValueError, match=r"ComputedTorqueGains.hold must be non-negative"):
        ComputedTorqueGains(hold=-1e-3)


def test_gains_file_carries_the_friction_model(tmp_path) -> None:
    path = tmp_path / "ctc.toml"
    path.write_text('controller = "computed_torque"\nviscous = [2.0, 2.0003, 2.0]\ncoulomb = 0.01\nhold = 1e-3\n')
    assert gains_from_toml(path) == ComputedTorqueGains(viscous=(2.0, 2.0003, 2.0), coulomb=0.01, hold=1e-3)


def test_friction_compensated_exactly_gives_the_linear_error_dynamics(table_i: Geometry) -> None:
    """The plant's eq. (31) friction (viscous and Coulomb) in the model, continuous law (hold 0): the
    friction cancels and the error is again (e0 + (de0 + c e0) t) exp(-c t); without the friction
    model it is not."""
    plant = PlantOptions(model_error=0.0, friction=True, disturbance=False)
    gains = ComputedTorqueGains(viscous=plant.viscous, coulomb=plant.coulomb)
    errors = []
    for g in (gains, None):
        run = simulate(table_i, Scenario(controller="computed_torque", gains=g, plant=plant, duration=1.0))
        de = run.signals["dtheta_d"] - run.signals["dtheta_a"]
        c, t = BANDWIDTH, run.t[:, None]
        errors.append(np.max(np.abs(run.e - (run.e[0] + (de[0] + c * run.e[0]) * t) * np.exp(-c * t))))
    assert errors[0] <= 1e-9 * np.max(np.abs(run.e[0])) + 1e-12, errors
    assert errors[1] > 1e-3, errors


def test_friction_model_mid_hold_leaves_the_frictionless_sampling_error(table_i: Geometry) -> None:
    """Sampled at h = 1 ms on the plant with eq. (31) friction (integrated continuously): with the
    friction model evaluated mid-hold (hold = h) the error is that of the frictionless plant (the
    sampling's own); evaluated at the sample (hold = 0), F_v (h/2) v is left over and the error is
    several times larger (measured: 1.00-1.02x and about 10x)."""
    plant = PlantOptions(model_error=0.0, friction=True, disturbance=False)

    def rms(gains, options):
        run = simulate(table_i, Scenario(controller="computed_torque", gains=gains, plant=options, mode="sampled",
                                         duration=3.0))
        return np.sqrt(np.mean(run.e[run.t > 1.0] ** 2, axis=0))

    frictionless = rms(None, PlantOptions(model_error=0.0, friction=False, disturbance=False))
    mid_hold = rms(ComputedTorqueGains(viscous=plant.viscous, coulomb=plant.coulomb, hold=1e-3), plant)
    at_sample = rms(ComputedTorqueGains(viscous=plant.viscous, coulomb=plant.coulomb), plant)
    np.testing.assert_allclose(mid_hold, frictionless, rtol=0.05)
    assert np.all(at_sample >= 5.0 * mid_hold), (at_sample, mid_hold)


@pytest.mark.skipif(not HAVE_CC, reason="no C compiler")
def test_compiled_c_agrees_with_casadi(table_i: Geometry) -> None:
    ctrl = make_controller("computed_torque")
    step = load(table_i, "computed_torque")["computed_torque_step"]
    rng = np.random.default_rng(4)
    for _ in range(50):
        args = [*_inputs(rng), np.array([1e-3])]
        for mine, ref in zip(step(*args), ctrl.step(*args)):
            np.testing.assert_allclose(np.ravel(mine), ref.full().ravel(), rtol=1e-13, atol=1e-13)


@pytest.mark.skipif(not HAVE_CC, reason="no C compiler")
def test_compiled_c_with_a_friction_model_agrees_with_casadi(table_i: Geometry) -> None:
    """The friction model is compiled in: the library of those gains (what the MuJoCo plant runs)."""
    from ansmc.interop.mujoco_plant import compiled_step

    ctrl = make_controller("computed_torque", ComputedTorqueGains(viscous=2.0, coulomb=0.01, hold=1e-3))
    step = compiled_step(table_i, ctrl)
    rng = np.random.default_rng(5)
    for _ in range(50):
        args = [*_inputs(rng), np.array([1e-3])]
        for mine, ref in zip(step(*args), ctrl.step(*args)):
            np.testing.assert_allclose(np.ravel(mine), ref.full().ravel(), rtol=1e-13, atol=1e-13)
