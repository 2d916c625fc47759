"""Self-checks of the third-party reference engines (Pinocchio, MuJoCo) in tests/engines.

These tests do not touch ``ansmc``: they establish that the two independent engines are
wired correctly and agree with each other (and with engine-free NumPy checks), so that
they can later serve as references for the project's own closed-chain model.

Geometries: the Table I robot of conventions §1/§3, and an asymmetric one (different base,
lengths, masses, CoM offsets, vertex angles, branch [1, −1, 1]) so that no symmetry can
hide an indexing mistake (e.g. swapped legs or a θa/θp mix-up).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from engines import (
    acceleration_residual,
    consistent_state,
    constraint_bias_acceleration,
    constraint_jacobian,
    constraint_positions,
    parse_geometry,
)

SQRT3 = math.sqrt(3.0)

TABLE_I: dict[str, Any] = {
    "name": "table_i",
    "base": {"A": [[0.0, 0.0], [0.5, 0.0], [0.25, 0.4330127018922193]]},
    "platform": {
        "circumradius": 0.072,
        "vertex_angles_deg": [210.0, 330.0, 90.0],
        "mass": 1.1985,
        "inertia": 6.0742e-3,
    },
    "active_link": {"length": 0.2, "mass": 0.5028, "com": 0.1, "inertia": 1.9971e-3},
    "passive_link": {"length": 0.2, "mass": 0.5512, "com": 0.1, "inertia": 2.4823e-3},
    "kinematics": {"branch": [1, 1, 1], "home": [0.25, SQRT3 / 12.0, 0.0]},
}

ASYMMETRIC: dict[str, Any] = {
    "name": "asymmetric",
    "base": {"A": [[0.0, 0.0], [0.55, 0.02], [0.22, 0.47]]},
    "platform": {
        "circumradius": 0.08,
        "vertex_angles_deg": [205.0, 335.0, 92.0],
        "mass": 1.4,
        "inertia": 7.5e-3,
    },
    "active_link": {"length": 0.22, "mass": 0.45, "com": 0.09, "inertia": 2.3e-3},
    "passive_link": {"length": 0.19, "mass": 0.62, "com": 0.11, "inertia": 2.0e-3},
    "kinematics": {"branch": [1, -1, 1], "home": [0.26, 0.16, 0.05]},
}

GEOMETRIES = {"table_i": TABLE_I, "asymmetric": ASYMMETRIC}

N_STATES = 120  # brief: ≥ 100 random consistent states per geometry
REL_TOL = 1e-9  # brief: engines agree on M and bias to ≤ 1e-9 relative

# The brief samples around the Table I home (0.25, √3/12, 0); the asymmetric robot is
# sampled with the same box around its own home pose.
DX, DPHI = 0.04, 0.3


# ---------------------------------------------------------------------------- fixtures


@pytest.fixture(scope="module")
def pin_engine():
    pytest.importorskip("pinocchio", reason="Pinocchio (`pin`) not installed: Pinocchio engine skipped")
    from engines import pinocchio_3rrr
    return pinocchio_3rrr


@pytest.fixture(scope="module")
def mj_engine():
    pytest.importorskip("mujoco", reason="mujoco not installed: MuJoCo engine skipped")
    from engines import mujoco_3rrr
    return mujoco_3rrr


def random_states(geom: dict[str, Any], n: int, seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """n consistent (q, dq) with X uniform in the box around home and θ̇a ~ N(0, 1)."""
    rng = np.random.default_rng(seed)
    home = np.asarray(geom["kinematics"]["home"], float)
    out = []
    for _ in range(n):
        X = home + np.concatenate([rng.uniform(-DX, DX, 2), rng.uniform(-DPHI, DPHI, 1)])
        out.append(consistent_state(geom, X, rng.normal(size=3)))
    return out


@pytest.fixture(scope="module", params=list(GEOMETRIES))
def geom_states(request):
    name = request.param
    geom = GEOMETRIES[name]
    return name, geom, random_states(geom, N_STATES, seed=12345)


@pytest.fixture(scope="module")
def both_dynamics(geom_states, pin_engine, mj_engine):
    """M and bias from both engines at every sampled state (computed once per geometry)."""
    name, geom, states = geom_states
    rows = []
    for q, dq in states:
        Mp, bp = pin_engine.active_joint_dynamics(geom, q, dq)
        Mm, bm = mj_engine.active_joint_dynamics(geom, q, dq)
        rows.append((q, dq, Mp, bp, Mm, bm))
    return name, geom, rows


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    """‖a − b‖ / ‖b‖ (Frobenius for matrices)."""
    return float(np.linalg.norm(a - b) / np.linalg.norm(b))


# ------------------------------------------------------------- engine-free kinematics


def kinetic_energy(geom: dict[str, Any], q: np.ndarray, dq: np.ndarray) -> float:
    """Kinetic energy of the 7 bodies, from the geometry by hand (no engine involved)."""
    g = parse_geometry(geom)
    ta, tp = q[0:3], q[3:6]
    wa, wb = dq[0:3], dq[0:3] + dq[3:6]
    T = 0.5 * g.m3 * (dq[6] ** 2 + dq[7] ** 2) + 0.5 * g.I3 * dq[8] ** 2
    for i in range(3):
        ea = np.array([math.cos(ta[i]), math.sin(ta[i])])
        eb = np.array([math.cos(ta[i] + tp[i]), math.sin(ta[i] + tp[i])])
        pa, pb = np.array([-ea[1], ea[0]]), np.array([-eb[1], eb[0]])
        v1 = g.c1 * wa[i] * pa
        v2 = g.l1 * wa[i] * pa + g.c2 * wb[i] * pb
        T += 0.5 * g.m1 * v1 @ v1 + 0.5 * g.I1 * wa[i] ** 2
        T += 0.5 * g.m2 * v2 @ v2 + 0.5 * g.I2 * wb[i] ** 2
    return float(T)


@pytest.mark.parametrize("name", list(GEOMETRIES))
def test_consistent_state_on_loop_closure(name):
    """IK lands on the loop closure, on the requested branch, with admissible rates."""
    geom = GEOMETRIES[name]
    branch = np.asarray(geom["kinematics"]["branch"])
    for q, dq in random_states(geom, N_STATES, seed=7):
        assert np.max(np.abs(constraint_positions(geom, q))) < 1e-14
        assert np.max(np.abs(constraint_jacobian(geom, q) @ dq)) < 1e-13
        assert np.all(np.sign(q[3:6]) == branch)
        assert np.all((q[0:3] > -np.pi) & (q[0:3] <= np.pi))


@pytest.mark.parametrize("name", list(GEOMETRIES))
def test_sampled_region_reachable_and_regular(name):
    """Every pose of the sampling box is reachable on the chosen branch and far from
    both singularity types (so the ≤1e-9 comparisons are not ill-conditioned)."""
    geom = GEOMETRIES[name]
    for q, _ in random_states(geom, 400, seed=11):
        # Type 1 (leg stretched/folded): |sin θp| well away from 0.
        assert np.min(np.abs(np.sin(q[3:6]))) > 0.5
        # Type 2 (platform uncontrolled): the dependent-rate block of J stays invertible.
        assert np.linalg.cond(constraint_jacobian(geom, q)[:, 3:]) < 1e3


def test_unreachable_pose_raises():
    with pytest.raises(ValueError, match="cannot reach"):
        consistent_state(TABLE_I, [1.0, 1.0, 0.0], [0.0, 0.0, 0.0])


@pytest.mark.parametrize("name", list(GEOMETRIES))
def test_constraint_helpers_match_finite_differences(name):
    """J and J̇·q̇ of the NumPy helpers (used by the loop-closure checks) are right."""
    geom = GEOMETRIES[name]
    eps = 1e-6
    for q, dq in random_states(geom, 10, seed=3):
        J_fd = np.column_stack(
            [
                (constraint_positions(geom, q + eps * e) - constraint_positions(geom, q - eps * e)) / (2 * eps)
                for e in np.eye(9)
            ]
        )
        np.testing.assert_allclose(constraint_jacobian(geom, q), J_fd, atol=1e-9)
        Jdot_fd = (constraint_jacobian(geom, q + eps * dq) - constraint_jacobian(geom, q - eps * dq)) / (2 * eps)
        np.testing.assert_allclose(constraint_bias_acceleration(geom, q, dq), Jdot_fd @ dq, atol=1e-8)


# ------------------------------------------------------------------------ wiring


@pytest.mark.parametrize("name", list(GEOMETRIES))
def test_pinocchio_wiring(name, pin_engine):
    """Leg tip and platform vertex frames coincide at a consistent q (index map, frames)."""
    import pinocchio as pin

    geom = GEOMETRIES[name]
    rob = pin_engine.build_model(geom)
    assert rob.model.nq == 9 and rob.model.nv == 9 and len(rob.constraint_models) == 3
    for q, _ in random_states(geom, 10, seed=5):
        pin.framesForwardKinematics(rob.model, rob.data, rob.to_pin_q(q))
        for ft, fv in zip(rob.tip_frames, rob.vertex_frames):
            gap = rob.data.oMf[ft].translation - rob.data.oMf[fv].translation
            assert np.max(np.abs(gap)) < 1e-14


@pytest.mark.parametrize("name", list(GEOMETRIES))
def test_mujoco_wiring(name, mj_engine):
    """MuJoCo's sites, equalities, Jacobians and motors match the NumPy geometry."""
    geom = GEOMETRIES[name]
    rob = mj_engine.build_model(geom)
    rng = np.random.default_rng(9)
    for q, dq in random_states(geom, 10, seed=5):
        tau_a = rng.normal(size=3)
        t = mj_engine.kkt_terms(rob, q, dq, tau_a)
        d = rob.data
        for st, sv in zip(rob.tip_sites, rob.vertex_sites):
            assert np.max(np.abs(d.site_xpos[st] - d.site_xpos[sv])) < 1e-14
        assert d.nefc == 9 and np.max(np.abs(t["efc_pos"])) < 1e-14  # 3 connects × 3 rows
        np.testing.assert_allclose(t["J"], constraint_jacobian(geom, q), atol=1e-14)
        np.testing.assert_allclose(t["Jdot_v"], constraint_bias_acceleration(geom, q, dq), atol=1e-13)
        np.testing.assert_allclose(t["tau"], np.concatenate([tau_a, np.zeros(6)]), atol=0)
        np.testing.assert_allclose(t["M"], t["M"].T, atol=0)


@pytest.mark.parametrize("name", list(GEOMETRIES))
def test_mujoco_soft_solution_close_to_rigid(name, mj_engine):
    """MuJoCo's own soft qacc is near the rigid KKT solution (NOTES: ~5e-5): a wiring
    check of the MJCF equalities and motors, not a precision test."""
    geom = GEOMETRIES[name]
    rng = np.random.default_rng(2)
    worst = 0.0
    for q, dq in random_states(geom, 10, seed=6):
        tau_a = 0.2 * rng.normal(size=3)
        rigid = mj_engine.forward_dynamics_full(geom, q, dq, tau_a)
        worst = max(worst, _rel(mj_engine.soft_qacc(geom, q, dq, tau_a), rigid))
    assert worst < 1e-3, worst


# ---------------------------------------------------------------------- dynamics


def test_engines_agree_on_reduced_dynamics(both_dynamics, record_property):
    """Pinocchio and MuJoCo give the same M and bias to ≤ 1e-9 relative."""
    name, _, rows = both_dynamics
    assert len(rows) >= 100
    rel_M = max(_rel(Mp, Mm) for _, _, Mp, _, Mm, _ in rows)
    rel_b = max(_rel(bp, bm) for _, _, _, bp, _, bm in rows)
    record_property(f"{name}_worst_rel_M", rel_M)
    record_property(f"{name}_worst_rel_bias", rel_b)
    print(f"\n[{name}] worst relative disagreement: M {rel_M:.3e}, bias {rel_b:.3e}")
    assert rel_M <= REL_TOL, rel_M
    assert rel_b <= REL_TOL, rel_b


def test_M_symmetric_positive_definite(both_dynamics):
    name, _, rows = both_dynamics
    for _, _, Mp, _, Mm, _ in rows:
        for M in (Mp, Mm):
            assert np.linalg.norm(M - M.T) <= 1e-12 * np.linalg.norm(M)
            eig = np.linalg.eigvalsh(0.5 * (M + M.T))
            assert eig.min() > 0.0
            assert eig.max() / eig.min() < 50.0  # far from singular (NOTES: ≈ 1.6 on the circle)


def test_reduced_inertia_matches_hand_kinetic_energy(both_dynamics):
    """½ θ̇aᵀ M θ̇a equals the kinetic energy summed body by body in plain NumPy: checks
    masses, CoM offsets and inertias in both engines without trusting either."""
    _, geom, rows = both_dynamics
    for q, dq, Mp, _, Mm, _ in rows:
        T = kinetic_energy(geom, q, dq)
        w = dq[:3]
        assert abs(0.5 * w @ Mp @ w - T) <= 1e-12 * T
        assert abs(0.5 * w @ Mm @ w - T) <= 1e-12 * T


def test_bias_power_balance(both_dynamics, pin_engine):
    """Without friction the bias does the power ½ θ̇ᵀṀθ̇ (from d/dt ½θ̇ᵀMθ̇ = θ̇ᵀτ);
    Ṁ by central differences of M along the motion, staying on the loop closure."""
    _, geom, rows = both_dynamics
    branch = geom["kinematics"]["branch"]
    h = 1e-5
    for q, dq, _, bp, _, bm in rows[:15]:
        X, Xdot, w = q[6:9], dq[6:9], dq[:3]
        qp, _ = consistent_state(geom, X + h * Xdot, np.zeros(3), branch)
        qm, _ = consistent_state(geom, X - h * Xdot, np.zeros(3), branch)
        Mdot = (
            pin_engine.active_joint_dynamics(geom, qp, np.zeros(9))[0]
            - pin_engine.active_joint_dynamics(geom, qm, np.zeros(9))[0]
        ) / (2 * h)
        power = 0.5 * w @ Mdot @ w
        scale = abs(power) + 1e-3 * float(np.linalg.norm(Mdot) * (w @ w))
        assert abs(w @ bp - power) <= 1e-6 * scale
        assert abs(w @ bm - power) <= 1e-6 * scale


@pytest.mark.parametrize("name", list(GEOMETRIES))
def test_forward_dynamics_full_closes_loops(name, pin_engine, mj_engine):
    """q̈ from forward_dynamics_full satisfies J·q̈ + J̇·q̇ = 0, its active part is
    M⁻¹(τa − bias), and the two engines agree on the whole q̈."""
    geom = GEOMETRIES[name]
    rng = np.random.default_rng(4)
    for q, dq in random_states(geom, 30, seed=8):
        tau_a = 0.3 * rng.normal(size=3)
        for eng in (pin_engine, mj_engine):
            ddq = eng.forward_dynamics_full(geom, q, dq, tau_a)
            # Scale of the two terms that must cancel in Φ̈ (J·q̈ and J̇·q̇).
            scale = np.linalg.norm(constraint_jacobian(geom, q), 2) * np.linalg.norm(ddq)
            scale += np.linalg.norm(constraint_bias_acceleration(geom, q, dq))
            assert np.max(np.abs(acceleration_residual(geom, q, dq, ddq))) <= 1e-13 * scale
            M, bias = eng.active_joint_dynamics(geom, q, dq)
            assert _rel(ddq[:3], np.linalg.solve(M, tau_a - bias)) <= 1e-12
        ddq_p = pin_engine.forward_dynamics_full(geom, q, dq, tau_a)
        ddq_m = mj_engine.forward_dynamics_full(geom, q, dq, tau_a)
        assert _rel(ddq_p, ddq_m) <= REL_TOL
