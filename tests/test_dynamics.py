"""The active-joint dynamics against independent references: Pinocchio's and
MuJoCo's constrained dynamics, the Lagrange-multiplier solve of the full system,
the second (SymPy) derivation, and conservation of energy."""

from __future__ import annotations

import json

import numpy as np
import pytest
import sympy as sp

from ansmc import Geometry, Robot
from ansmc.derive import derive
from ansmc.derive.memo import MEMO_FILE, Memo
from ansmc.derive.symbolic import derive_with, parameter_values
from ansmc.derive.numeric import SymPyModel
from ansmc.kinematics import ik
from ansmc.verify import free_motion_energy
from engines import consistent_state

REL_TOL = 1e-9


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


@pytest.fixture(scope="module", params=["casadi", "numpy"])
def robot(request: pytest.FixtureRequest, geom: Geometry) -> Robot:
    return Robot(geom, backend=request.param)


@pytest.mark.parametrize("engine_name", ["pinocchio", "mujoco"])
def test_matches_third_party_engine(engine_name: str, robot: Robot, states) -> None:
    if engine_name == "pinocchio":
        pytest.importorskip("pinocchio", reason="pin (Pinocchio) not installed: pip install -e '.[test]'")
        from engines import pinocchio_3rrr as engine
    else:
        pytest.importorskip("mujoco", reason="mujoco not installed: pip install -e '.[test]'")
        from engines import mujoco_3rrr as engine
    geom_dict = robot.geom.to_dict()
    X, V = states
    worst_M = worst_bias = 0.0
    for Xk, Vk in zip(X, V):
        q, dq = consistent_state(geom_dict, Xk, Vk)
        M_ref, bias_ref = engine.active_joint_dynamics(geom_dict, q, dq)
        theta_a = q[:3]
        worst_M = max(worst_M, _rel(robot.mass_matrix(theta_a, X=Xk), M_ref))
        worst_bias = max(worst_bias, _rel(robot.coriolis_matrix(theta_a, Vk, X=Xk) @ Vk, bias_ref))
    assert len(X) >= 100
    assert worst_M <= REL_TOL and worst_bias <= REL_TOL, (worst_M, worst_bias)


def test_mass_matrix_is_spd(robot: Robot, states) -> None:
    X, _ = states
    for Xk in X:
        M = robot.mass_matrix(ik(robot.geom, Xk)[0], X=Xk)
        assert np.max(np.abs(M - M.T)) <= 1e-14 * np.max(np.abs(M))
        assert np.linalg.eigvalsh(M).min() > 0


def test_two_derivations_give_the_same_matrices(geom: Geometry, states) -> None:
    # C is not unique (only C dtheta is); both routes build the projection
    # S^T (M_q dS + C_q S), so the whole matrices must agree.
    X, V = states
    cas, sym = Robot(geom, "casadi"), Robot(geom, "numpy")
    for Xk, Vk in zip(X[:50], V[:50]):
        theta_a = ik(geom, Xk)[0]
        assert _rel(cas.mass_matrix(theta_a, X=Xk), sym.mass_matrix(theta_a, X=Xk)) < 1e-12
        assert _rel(cas.coriolis_matrix(theta_a, Vk, X=Xk), sym.coriolis_matrix(theta_a, Vk, X=Xk)) < 1e-12


def test_lagrange_multiplier_solve_agrees_with_reduced_model(geom: Geometry, states) -> None:
    X, V = states
    model, robot = SymPyModel(geom), Robot(geom)
    rng = np.random.default_rng(3)
    for Xk, Vk in zip(X[:50], V[:50]):
        tau = rng.normal(0.0, 1.0, 3)
        ddq, lam = model.kkt_accelerations(Xk, Vk, tau)
        theta_a = ik(geom, Xk)[0]
        assert _rel(ddq[:3], robot.forward_dynamics(theta_a, Vk, tau, X=Xk)) < 1e-10
        # The multipliers are the loop-closure forces: finite, and zero-free in general.
        assert np.all(np.isfinite(lam))


def test_inverse_and_forward_dynamics_are_inverse(robot: Robot, states) -> None:
    X, V = states
    rng = np.random.default_rng(4)
    for Xk, Vk in zip(X[:20], V[:20]):
        theta_a = ik(robot.geom, Xk)[0]
        acc = rng.normal(0.0, 1.0, 3)
        tau = robot.inverse_dynamics(theta_a, Vk, acc, X=Xk)
        assert np.allclose(robot.forward_dynamics(theta_a, Vk, tau, X=Xk), acc, atol=1e-12)


def test_free_motion_conserves_energy(geom: Geometry) -> None:
    energy = free_motion_energy(geom, np.asarray(geom.home), np.array([0.3, -0.2, 0.25]), duration=1.0, h=1e-3)
    assert len(energy) == 1001
    assert np.max(np.abs(energy - energy[0])) / energy[0] <= 1e-9


def test_robot_api_resolves_and_checks_the_pose(table_i: Geometry) -> None:
    robot = Robot(table_i)
    X = np.array(table_i.home) + [0.01, -0.005, 0.05]
    theta_a = robot.ik(X)[0]
    # Without X the pose comes from FK from home.
    assert np.allclose(robot.mass_matrix(theta_a), robot.mass_matrix(theta_a, X=X), atol=1e-14)
    with pytest.raises(ValueError, match=r"is not the pose of theta_a"):
        robot.mass_matrix(theta_a, X=np.array(table_i.home))
    with pytest.raises(ValueError, match=r"dtheta_a must have shape \(3,\)"):
        robot.coriolis_matrix(theta_a, np.zeros(2))
    with pytest.raises(ValueError, match=r"tau must be finite"):
        robot.forward_dynamics(theta_a, np.zeros(3), np.array([np.nan, 0, 0]))
    with pytest.raises(ValueError, match=r"unknown backend 'cuda'; available: casadi, numpy"):
        Robot(table_i, backend="cuda")
    assert robot.kinetic_energy(theta_a, np.ones(3)) > 0


def test_the_stored_simplifications_are_what_sympy_gives() -> None:
    """memo.json is fresh: every sp.simplify of the derivation, run again, gives the stored result,
    and the model derived from the stored results is the model SymPy derives."""
    recording = Memo({})
    fresh = derive_with(recording)
    stored = json.loads(MEMO_FILE.read_text(encoding="utf-8"))["results"]
    assert recording.made == stored, "src/ansmc/derive/memo.json is stale: run `ansmc derive --write-memo`"
    assert fresh.M_q == derive().M_q and fresh.C_q == derive().C_q
    assert len(stored) > 10 and all(fresh.M_q[r, r] != 0 for r in range(9))



def test_the_numpy_model_substitutes_as_subs_does(table_i: Geometry, monkeypatch: pytest.MonkeyPatch) -> None:
    """SymPyModel puts q(t), its rates and the geometry into the matrices by xreplace, one
    parameter at a time in subs' order: the very expressions ``expr.subs(...).subs(values)`` gives."""
    model = derive()
    q, dq = sp.symbols("q0:9"), sp.symbols("dq0:9")
    plain = {**dict(zip(model.dq, dq)), **dict(zip(model.q, q))}
    values = {model.params[k]: v for k, v in parameter_values(table_i).items()}
    compiled: list[sp.Matrix] = []
    lambdify = sp.lambdify
    monkeypatch.setattr(sp, "lambdify", lambda args, expr, **options: (compiled.append(expr),
                                                                        lambdify(args, expr, **options))[1])
    SymPyModel(table_i)
    for expr, matrix in zip(compiled, (model.M_q, model.C_q, model.Phi, model.Phi_q, model.dPhi_q)):
        assert sp.srepr(expr) == sp.srepr(matrix.subs(plain).subs(values))
