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
