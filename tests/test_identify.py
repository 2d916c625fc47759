"""Identification end to end on data MuJoCo wrote: the excitation trajectory, the log
format and filters, the estimators, and their accuracy against the true base parameters."""

from __future__ import annotations

import numpy as np
import pytest

from ansmc import Geometry
from ansmc.derive.regressor import regressor_function, standard_parameters
from ansmc.identify.base import BASE_NAMES, base_map, base_regressor
from ansmc.identify.design import DesignLimits, DesignOptions, design_excitation, excitation_metrics
from ansmc.identify.estimate import consistent, is_feasible, ols, pseudo_inertia, rows_in_motion, stacked_regressor, wls
from ansmc.identify.log import JointLog, LogError, prepare, read_log, write_log
from ansmc.kinematics import check_path, fk, fk_batch
from ansmc.sim.fourier import read_trajectory, write_trajectory
from conftest import ROOT

mujoco = pytest.importorskip("mujoco", reason="mujoco not installed: pip install -e '.[test]'")
from ansmc.interop.mujoco_log import RobotLogOptions, log_robot  # noqa: E402

EXCITATION = ROOT / "examples" / "trajectories" / "excitation_table_i.toml"


@pytest.fixture(scope="module")
def table_i() -> Geometry:
    return Geometry.table_i()


@pytest.fixture(scope="module")
def short_log(table_i):
    """One period (8 s) of the MuJoCo robot on the committed excitation, with the paper's friction."""
    return log_robot(table_i, read_trajectory(EXCITATION), RobotLogOptions(duration=8.0))


def _identify(geom, columns):
    samples = prepare(geom, JointLog(columns["t"], columns["theta_a"], columns["tau"]))
    W = stacked_regressor(regressor_function(geom), samples)
    return samples, W, base_regressor(W)


def test_trajectory_file_round_trip_and_errors(tmp_path, table_i) -> None:
    traj = read_trajectory(EXCITATION)
    t = np.linspace(0.0, traj.period, 2001)
    X, dX, ddX = traj.states(t)
    assert np.allclose(X[0], table_i.home, atol=1e-15) and np.max(np.abs(dX[0])) < 1e-15   # starts at rest at home
    assert np.allclose(X[0], X[-1], atol=1e-12)                                              # periodic
    # derivatives: against central differences
    h = t[1] - t[0]
    assert np.max(np.abs((X[2:] - X[:-2]) / (2 * h) - dX[1:-1])) < 1e-4 * np.max(np.abs(dX))
    assert np.max(np.abs((dX[2:] - dX[:-2]) / (2 * h) - ddX[1:-1])) < 1e-4 * np.max(np.abs(ddX))
    again = read_trajectory(write_trajectory(traj, tmp_path / "t.toml", {"note": "test"}))
    assert again == traj
    bad = tmp_path / "bad.toml"
    bad.write_text(EXCITATION.read_text().replace("period", "periode"))
    with pytest.raises(Exception, match="unknown key 'periode'"):
        read_trajectory(bad)


def test_design_respects_the_limits(table_i) -> None:
    limits = DesignLimits(speed=1.5, torque=4.0)
    design = design_excitation(table_i, limits, DesignOptions(harmonics=3, restarts=1, evaluations=300, samples=60))
    m = design.metrics
    assert m["speed_max"] <= 1.01 * limits.speed and m["torque_max"] <= 1.01 * limits.torque
    assert m["serial_min"] >= 0.99 * limits.serial_margin and m["parallel_min"] >= 0.99 * limits.parallel_margin
    t = np.linspace(0.0, design.trajectory.period, 4001)
    margins = check_path(table_i, design.trajectory.poses(table_i, t), t)
    assert margins["serial_min"] >= 0.98 * limits.serial_margin
    # the committed excitation: the condition number its file states
    committed = excitation_metrics(table_i, read_trajectory(EXCITATION))
    assert committed is not None and committed["condition_number"] < 30


def test_fk_batch_matches_fk(table_i) -> None:
    traj = read_trajectory(EXCITATION)
    X = traj.poses(table_i, np.linspace(0.0, 8.0, 400))
    from ansmc.kinematics import ik

    theta = ik(table_i, X)[0]
    Xb = fk_batch(table_i, theta)
    assert np.max(np.abs(Xb - X)) < 1e-10
    assert np.max(np.abs(fk(table_i, theta[123]) - Xb[123])) < 1e-10


def test_log_files_round_trip(tmp_path, short_log) -> None:
    columns, _ = short_log
    log = JointLog(columns["t"], columns["theta_a"], columns["tau"])
    for suffix in (".csv", ".parquet"):
        back = read_log(write_log(log, tmp_path / f"log{suffix}"))
        assert np.array_equal(back.t, log.t) and np.array_equal(back.theta_a, log.theta_a)
        assert np.array_equal(back.tau, log.tau) and back.dtheta_a is None
    text = (tmp_path / "log.csv").read_text().replace("tau_a2", "torque2", 1)
    (tmp_path / "bad.csv").write_text(text)
    with pytest.raises(LogError, match="bad.csv: missing column 'tau_a2'"):
        read_log(tmp_path / "bad.csv")


def test_short_log_identifies_the_inertial_base_parameters(table_i, short_log) -> None:
    columns, truth = short_log
    assert truth.loop_closure_max < 1e-8
    samples, W, W_b = _identify(table_i, columns)
    true = base_map(table_i) @ standard_parameters(table_i)
    est = wls(W_b, samples.tau, rows_in_motion(samples))
    rel_std = est.std / np.abs(est.beta)
    well = rel_std <= 0.015
    # which parameters one period excites well: every inertial one but MY_p (true 0) and ZZR_P
    names = {n for n, w in zip(BASE_NAMES, well) if w}
    assert {"ZZR_a1", "MXR_p2", "ZZR_p3", "FV_1"} <= names
    rel = np.abs(est.beta - true) / np.where(true == 0, 1.0, np.abs(true))
    assert np.all(rel[well] <= 0.03), dict(zip(np.array(BASE_NAMES)[well], rel[well]))
    fv = [BASE_NAMES.index(f"FV_{i}") for i in (1, 2, 3)]
    assert np.all(rel[fv] <= 0.01)


def test_consistent_estimate_is_feasible_where_ols_is_not(table_i) -> None:
    # 3 s (81 samples after trim and decimation) with 10 % torque noise
    columns, _ = log_robot(table_i, read_trajectory(EXCITATION), RobotLogOptions(duration=3.0, noise=0.1, seed=1))
    samples, W, W_b = _identify(table_i, columns)
    K, nominal = base_map(table_i), standard_parameters(table_i)
    mask = rows_in_motion(samples)
    est = ols(W_b, samples.tau, mask)
    assert is_feasible(est.beta, K) == (False, "infeasible")
    phys = consistent(W, samples.tau, K, nominal, wls(W_b, samples.tau, mask).sigma, mask)
    assert phys.status.startswith("optimal") and is_feasible(phys.beta, K)[0]
    assert np.allclose(K @ phys.standard, phys.beta, rtol=1e-6, atol=1e-9)
    for b in range(7):
        assert np.linalg.eigvalsh(pseudo_inertia(phys.standard[4 * b:4 * b + 4])).min() > 0
    assert np.all(phys.standard[28:] >= -1e-9)                   # friction >= 0


def test_cli_identifies_from_a_log_file_and_writes_the_robot_file(tmp_path, table_i, short_log) -> None:
    from ansmc import cli

    columns, _ = short_log
    log = write_log(JointLog(columns["t"], columns["theta_a"], columns["tau"]), tmp_path / "log.parquet")
    assert cli.main(["identify", str(log), "--out", str(tmp_path / "id")]) == 0
    for name in ("identified.toml", "identification.json", "identification.md", "validation.png"):
        assert (tmp_path / "id" / name).is_file(), name
    robot = Geometry.from_toml(tmp_path / "id" / "identified.toml")
    assert robot.legs and len(robot.passive_links) == 3
    assert all(abs(p.mass - table_i.passive_link.mass) < 0.1 * table_i.passive_link.mass for p in robot.passive_links)
    # the identified file is a robot for the simulator and the controllers: 1.2 closed-loop seconds on it
    assert cli.main(["simulate", "--geometry", str(tmp_path / "id" / "identified.toml"), "--duration", "1.2",
                     "--trajectory", str(EXCITATION), "--out", str(tmp_path / "sim")]) == 0
    assert (tmp_path / "sim" / "table3.json").is_file()
    # a bad log is one line naming the file and the column
    bad = tmp_path / "bad.csv"
    bad.write_text("t,theta_a1\n0,0\n")
    assert cli.main(["identify", str(bad), "--out", str(tmp_path / "id2")]) != 0


def test_mujoco_plant_takes_the_controllers_model_from_another_robot_file(table_i) -> None:
    from ansmc.interop.model_comparison import scaled_masses
    from ansmc.interop.mujoco_plant import simulate_mujoco
    from ansmc.sim.scenario import Scenario

    scenario = Scenario(controller="smc", mode="sampled", duration=0.3)
    same = simulate_mujoco(table_i, scenario)
    heavier = simulate_mujoco(table_i, scenario, model_geom=scaled_masses(table_i, 1.2))
    # the plant is the same robot; the law's model M_hat grows by 20 %, so the torques differ from the first sample
    assert np.array_equal(same.signals["theta_a"][0], heavier.signals["theta_a"][0])
    assert not np.allclose(same.signals["tau"][1:], heavier.signals["tau"][1:], rtol=1e-3)
    other = Geometry.from_toml(ROOT / "examples" / "geometries" / "asymmetric.toml")
    with pytest.raises(ValueError, match="other kinematics"):
        simulate_mujoco(table_i, scenario, model_geom=other)
    # with encoders the controller reads rounded angles and their backward difference; the log is MuJoCo's
    counts = 2 ** 16
    read = simulate_mujoco(table_i, scenario, counts=counts)
    np.testing.assert_allclose(read.signals["theta_a"], read.mujoco.qpos[:, :3], rtol=0, atol=1e-12)
    assert not np.allclose(read.signals["tau"][1:], same.signals["tau"][1:], rtol=1e-6)
    for bad in (0, 2.5, True):
        with pytest.raises(ValueError, match="encoder counts per revolution must be a positive integer"):
            simulate_mujoco(table_i, scenario, counts=bad)
