"""Acceptance of the identification on long MuJoCo logs (slow: about a minute of MuJoCo per robot).

The paper's robot and one that is not: every well-excited base parameter within 2 % of its true
value (the geometry through the standard -> base map), friction within 5 %, the held-out torque
(the paper's circle, a trajectory the fit never saw) predicted within 3 % of its RMS."""

from __future__ import annotations

import numpy as np
import pytest

from ansmc import Geometry
from ansmc.derive.regressor import standard_parameters
from ansmc.identify.base import base_map
from ansmc.identify.log import JointLog
from ansmc.identify.report import accuracy, identify
from ansmc.sim.fourier import read_trajectory
from ansmc.sim.trajectory import Circle
from conftest import EXAMPLES, ROOT

pytest.importorskip("mujoco", reason="mujoco not installed: pip install -e '.[test]'")
from ansmc.interop.mujoco_log import RobotLogOptions, log_robot  # noqa: E402


def _log(geom, trajectory, duration, seed):
    columns, _ = log_robot(geom, trajectory, RobotLogOptions(duration=duration, seed=seed))
    return JointLog(columns["t"], columns["theta_a"], columns["tau"])


@pytest.fixture(scope="module")
def identified():
    """``name -> (geometry, identification)`` of the example robot ``name`` from its excitation's 48 s
    MuJoCo log, the circle's 10 s log held out: each robot's computed once for the module (the paper's
    robot serves two tests; 20-30 s each)."""
    done = {}

    def get(name: str):
        if name not in done:
            geom = Geometry.from_toml(EXAMPLES / f"{name}.toml")
            excitation = read_trajectory(ROOT / "examples" / "trajectories" / f"excitation_{name}.toml")
            done[name] = geom, identify(geom, _log(geom, excitation, 48.0, 0), _log(geom, Circle(), 10.0, 1))
        return done[name]

    return get


@pytest.mark.slow
@pytest.mark.parametrize("name", ["table_i", "asymmetric"])
def test_identified_within_tolerance_on_mujoco_logs(identified, name: str) -> None:
    geom, ident = identified(name)
    acc = accuracy(ident, base_map(geom) @ standard_parameters(geom))
    # the per-leg inertias, first moments and lumped masses: 12 of the 13 inertial ones (not MY_p, ZZR_P)
    assert len([n for n in acc["well_excited"] if not n.startswith("F")]) >= 9, acc["well_excited"]
    assert acc["inertial_max"] <= 0.02, acc["relative"]
    assert acc["friction_max"] <= 0.05, acc["relative"]
    assert acc["held_out_max"] <= 0.03, ident.validation
    # the robot file (per-leg [legs], centres of mass on the axes) has the identified base parameters
    beta_robot = (base_map(ident.robot) @ standard_parameters(ident.robot))[:13]
    assert np.allclose(beta_robot, ident.estimates["robot"].beta[:13], rtol=1e-6, atol=1e-9)


@pytest.mark.slow
def test_computed_torque_with_the_identified_model_tracks_like_the_true_one(identified) -> None:
    """Computed-torque control on the MuJoCo robot with eq. (31) friction, reading the robot's encoders
    (those of the log), the paper's circle (held out from the identification): each model is inertia and
    friction (``computed_torque_models``)."""
    from ansmc.interop.model_comparison import compare_models, computed_torque_models
    from ansmc.sim.plant import PlantOptions
    from ansmc.sim.scenario import Scenario

    geom, ident = identified("table_i")
    assert geom == Geometry.table_i()                   # examples/geometries/table_i.toml is the paper's robot
    plant = PlantOptions(model_error=0.0, friction=True, disturbance=False)
    scenario = Scenario(controller="computed_torque", mode="sampled", duration=10.0, plant=plant)
    models = computed_torque_models(geom, ident.robot, ident.friction, plant, hold=scenario.h)
    errors = compare_models(geom, models, scenario, counts=RobotLogOptions().counts)
    # the identified model (base parameters and friction) tracks within 10 % of the true model's error,
    # joint by joint (measured: 0.85-0.90 of it; the geometry misses that MuJoCo's friction lags by half
    # a 0.25 ms step, which the identification sees: docs/identification.md)
    assert np.all(errors["identified"] <= 1.10 * errors["true"]), errors
    # and clearly better than a model whose masses and inertias are 20 % off (with the true friction):
    # at least 10 times smaller an error, joint by joint, than either (measured: 17 and 25 times)
    for nominal in ("+20 %", "-20 %"):
        assert np.all(errors[nominal] >= 10.0 * errors["identified"]), errors
