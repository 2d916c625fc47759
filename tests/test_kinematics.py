"""Kinematics: IK closes the loops, FK inverts it, the velocity and acceleration
maps match differentiation, and the singularity measures see singularities."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from ansmc import Geometry, kinematics
from ansmc.derive.casadi_model import model_functions
from engines import constraint_positions


def test_ik_closes_the_loops_on_the_chosen_branch(geom: Geometry, states) -> None:
    X, _ = states
    theta_a, theta_p = kinematics.ik(geom, X)
    q = np.concatenate([theta_a, theta_p, X], axis=1)
    # Loop closure measured by the reference engines' own geometry code.
    residual = np.array([constraint_positions(geom.to_dict(), qk) for qk in q])
    assert np.max(np.abs(residual)) < 1e-14
    assert np.all(np.sign(np.sin(theta_p)) == np.array(geom.branch))
    assert np.all((theta_a > -np.pi) & (theta_a <= np.pi))


def test_ik_home_table_i(table_i: Geometry) -> None:
    theta_a, theta_p = kinematics.ik(table_i, table_i.home)
    # Three-fold symmetry of the paper's robot at home: equal elbows, legs 120° apart.
    assert np.ptp(theta_p) < 1e-14
    assert np.allclose(np.diff(np.unwrap(theta_a)), 2 * np.pi / 3, atol=1e-14)


def test_ik_matches_casadi(geom: Geometry, states) -> None:
    X, _ = states
    f = model_functions(geom)["ik"]
    theta_a, theta_p = kinematics.ik(geom, X)
    for k in range(len(X)):
        ta, tp = f(X[k])
        assert np.max(np.abs(ta.full().ravel() - theta_a[k])) < 1e-14
        assert np.max(np.abs(tp.full().ravel() - theta_p[k])) < 1e-14


def test_fk_inverts_ik_with_warm_start(geom: Geometry, states) -> None:
    X, _ = states
    for Xk in X[:40]:
        theta_a = kinematics.ik(geom, Xk)[0]
        assert np.max(np.abs(kinematics.fk(geom, theta_a) - Xk)) < 1e-11
        assert np.max(np.abs(kinematics.fk(geom, theta_a, X_guess=Xk + 1e-3) - Xk)) < 1e-11


def test_fk_reports_non_convergence(table_i: Geometry) -> None:
    with pytest.raises(kinematics.FKConvergenceError, match=r"FK did not converge for theta_a"):
        kinematics.fk(table_i, np.array([2.0, 2.0, 2.0]))
    with pytest.raises(ValueError, match=r"theta_a must be 3 finite"):
        kinematics.fk(table_i, np.array([np.nan, 0.0, 0.0]))


def test_casadi_fk_converges_in_fixed_iterations(geom: Geometry, states) -> None:
    X, _ = states
    from ansmc.derive.casadi_model import fk_functions

    fk = fk_functions(geom)["fk"]
    for Xk in X[:40]:
        theta_a = kinematics.ik(geom, Xk)[0]
        X_fk, residual = fk(theta_a, np.asarray(geom.home))
        assert np.max(np.abs(X_fk.full().ravel() - Xk)) < 1e-11 and float(residual) < 1e-12


def test_velocity_map_matches_central_differences(geom: Geometry, states) -> None:
    X, V = states
    rng = np.random.default_rng(1)
    for Xk in X[:30]:
        dX = rng.normal(0.0, 0.2, 3)
        dtheta_a, dtheta_p = kinematics.joint_rates(geom, Xk, dX)
        eps = 1e-6
        plus, minus = kinematics.ik(geom, Xk + eps * dX), kinematics.ik(geom, Xk - eps * dX)
        assert np.allclose(dtheta_a, (plus[0] - minus[0]) / (2 * eps), atol=1e-8)
        assert np.allclose(dtheta_p, (plus[1] - minus[1]) / (2 * eps), atol=1e-8)
        # ... and velocity_map is its inverse.
        assert np.allclose(kinematics.velocity_map(geom, Xk, dtheta_a), dX, atol=1e-14)


def test_acceleration_map_matches_automatic_differentiation(geom: Geometry, states) -> None:
    X, _ = states
    # theta_a(X(t)) along X(t) = X0 + t dX + t^2/2 ddX, differentiated twice by CasADi.
    t = ca.SX.sym("t")
    X0, dX, ddX = ca.SX.sym("X0", 3), ca.SX.sym("dX", 3), ca.SX.sym("ddX", 3)
    theta = model_functions(geom)["ik"](X0 + t * dX + 0.5 * t ** 2 * ddX)[0]
    acc = ca.Function("acc", [X0, dX, ddX, t], [ca.jacobian(ca.jacobian(theta, t), t)])
    rng = np.random.default_rng(2)
    for Xk in X[:30]:
        dXk, ddXk = rng.normal(0.0, 0.3, 3), rng.normal(0.0, 1.0, 3)
        expected = acc(Xk, dXk, ddXk, 0.0).full().ravel()
        got = kinematics.joint_accelerations(geom, Xk, dXk, ddXk)[0]
        assert np.max(np.abs(got - expected)) <= 1e-12 * max(1.0, np.max(np.abs(expected)))


def test_singularity_measures_on_the_paper_circle(table_i: Geometry) -> None:
    t = np.linspace(0.0, 2.0, 2001)
    X = np.stack([0.25 + 0.03 * np.cos(np.pi * t), np.sqrt(3) / 12 + 0.03 * np.sin(np.pi * t), 0 * t], axis=-1)
    # NOTES.md: min |sin theta_p| ~ 0.83, conditioning >= 0.74 on the circle.
    assert kinematics.serial_measure(table_i, X).min() == pytest.approx(0.8255, abs=1e-3)
    assert kinematics.parallel_measure(table_i, X).min() == pytest.approx(0.7418, abs=1e-3)


def test_the_closed_form_parallel_measure_is_the_svd_ratio(table_i: Geometry) -> None:
    # Poses from the home box through orientations to within 2e-3 of the parallel singularity
    # at phi = 0.72717 (test below), against LAPACK's singular values of the same matrices.
    phi = np.linspace(-0.7, 0.7271, 4001)
    X = np.stack([0.25 + 0.01 * np.cos(7 * phi), np.sqrt(3) / 12 + 0.01 * np.sin(5 * phi), phi], axis=-1)
    _, B = kinematics.jacobian_matrices(table_i, X)
    sv = np.linalg.svd(B * np.array([1.0, 1.0, 1.0 / table_i.platform.circumradius]), compute_uv=False)
    expected = sv[:, -1] / sv[:, 0]
    got = kinematics.parallel_measure(table_i, X)
    assert expected.min() < 2e-3 and expected.max() > 0.8
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=0.0)


def test_singularity_measures_vanish_at_singularities(table_i: Geometry) -> None:
    # Parallel: the orientation found by minimising the measure at the home position.
    assert kinematics.parallel_measure(table_i, np.array([0.25, np.sqrt(3) / 12, 0.72717])) < 1e-4
    # Serial: leg 1 stretched out, C1 at distance l1 + l2 (minus a hair) from A1.
    d = 0.4 - 1e-9
    theta = np.deg2rad(30.0)
    c1 = np.array(table_i.vertex_offsets()[0])
    X = np.array([d * np.cos(theta) - c1[0], d * np.sin(theta) - c1[1], 0.0])
    assert kinematics.serial_measure(table_i, X)[0] < 1e-3
    with pytest.raises(kinematics.SingularPoseError, match=r"serial singularity: leg 1"):
        kinematics.check_pose(table_i, X)


def test_unreachable_pose_names_the_leg(table_i: Geometry) -> None:
    with pytest.raises(kinematics.UnreachablePoseError, match=r"leg 1 cannot reach"):
        kinematics.ik(table_i, np.array([0.6, 0.0, 0.0]))
    with pytest.raises(ValueError, match=r"X must be finite"):
        kinematics.ik(table_i, np.array([np.inf, 0.0, 0.0]))
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3\)"):
        kinematics.ik(table_i, np.zeros(2))


def test_sample_workspace_is_the_one_pose_at_a_time_rejection_loop(geom: Geometry) -> None:
    """The batched sampler keeps the poses, and leaves the generator where, a loop drawing one pose
    at a time and keeping those check_pose accepts leaves it (the checks' random states rest on it)."""
    for half_width in ((0.05, 0.05, 0.4), (0.2, 0.2, 1.5)):        # the default box; many rejections
        rng, reference = np.random.default_rng(3), np.random.default_rng(3)
        poses = kinematics.sample_workspace(geom, 60, rng, half_width)
        kept = []
        while len(kept) < 60:
            X = np.asarray(geom.home) + reference.uniform(-1.0, 1.0, 3) * np.asarray(half_width)
            try:
                kinematics.check_pose(geom, X)
            except kinematics.KinematicsError:
                continue
            kept.append(X)
        assert np.array_equal(poses, np.array(kept))
        assert rng.uniform() == reference.uniform()
