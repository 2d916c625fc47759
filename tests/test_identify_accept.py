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


@pytest.mark.slow
@pytest.mark.parametrize("name", ["table_i", "asymmetric"])
def test_identified_within_tolerance_on_mujoco_logs(name: str) -> None:
    geom = Geometry.from_toml(EXAMPLES / f"{name}.toml")
    excitation = read_trajectory(ROOT / "examples" / "trajectories" / f"excitation_{name}.toml")
    ident = identify(geom, _log(geom, excitation, 48.0, 0), _log(geom, Circle(), 10.0, 1))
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
def test_computed_torque_with_the_identified_model_tracks_like_the_true_one() -> None:
    from ansmc.interop.model_comparison import compare_models, scaled_masses
    from ansmc.sim.plant import PlantOptions
    from ansmc.sim.scenario import Scenario

    geom = Geometry.table_i()
    excitation = read_trajectory(ROOT / "examples" / "trajectories" / "excitation_table_i.toml")
    robot = identify(geom, _log(geom, excitation, 48.0, 0), _log(geom, Circle(), 10.0, 1)).robot
    models = {"true": geom, "identified": robot, "+20 %": scaled_masses(geom, 1.2), "-20 %": scaled_masses(geom, 0.8)}
    errors = {}
    for friction in (True, False):
        scenario = Scenario(controller="computed_torque", mode="sampled", duration=10.0,
                            plant=PlantOptions(model_error=0.0, friction=friction, disturbance=False))
        errors[friction] = {k: float(np.mean(v)) for k, v in compare_models(geom, models, scenario).items()}
    with_friction, without = errors[True], errors[False]
    # eq. (31) friction, uncompensated by the law: the identified model within 10 % of the true one,
    # a lighter nominal model clearly worse (a heavier one raises the loop gain against the friction)
    assert abs(with_friction["identified"] / with_friction["true"] - 1.0) <= 0.10, with_friction
    assert with_friction["-20 %"] >= 1.05 * with_friction["identified"], with_friction
    # the model the only mismatch: the identified model an order of magnitude closer than either nominal one
    assert without["identified"] <= 0.1 * min(without["+20 %"], without["-20 %"]), without
