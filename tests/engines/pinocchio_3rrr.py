"""Pinocchio reference engine for the 3-RRR planar robot (test tooling, not ``ansmc``).

The closed chain is modelled the way Pinocchio wants it: an open kinematic tree plus
loop-closure constraints.

* Tree: three 2-hinge legs hanging from the universe at A_i (revolute z, then revolute z
  at distance l1), and a platform on prismatic x → prismatic y → revolute z, all from the
  universe. All motion stays in the z = 0 plane.
* Loops: one ``RigidConstraintModel(CONTACT_3D, …, LOCAL)`` per leg, between the leg tip
  (l2 along the passive link) and the platform vertex C_i. The z row of each is
  identically zero in the plane, so the constraint Jacobian has rank 6 out of 9 rows;
  the proximal solver of ``constraintDynamics`` is what makes that redundancy harmless.

``constraintDynamics`` with ``ProximalSettings(1e-14, 1e-10, 50)`` and no Baumgarte
gains returns the exact rigid-constraint accelerations (NOTES.md: ~1e-15 against an
exact reduced model).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Mapping

import numpy as np
import pinocchio as pin

from . import Geometry, parse_geometry

__all__ = ["PinRobot", "build_model", "forward_dynamics_full", "active_joint_dynamics"]

#: Settings prescribed by NOTES.md / the brief: (accuracy, mu, max_iter).
_PROX = (1e-14, 1e-10, 50)


@dataclass
class PinRobot:
    """A built Pinocchio model of the robot and the map to the coordinate order of conventions §2.

    Attributes
    ----------
    model : pin.Model
        The open tree (nq = nv = 9).
    data : pin.Data
        Work data for ``model``.
    constraint_models : pin.StdVec_RigidConstraintModel
        The three loop closures at C_i.
    constraint_datas : pin.StdVec_RigidConstraintData
        Their work data (already passed to ``initConstraintDynamics``).
    idx_q : np.ndarray of int, shape (9,)
        ``idx_q[k]`` is the index in Pinocchio's q of full coordinate ``q[k]`` (conventions §2).
    idx_v : np.ndarray of int, shape (9,)
        Same for velocities (equal to ``idx_q`` here: all joints have nq = nv = 1).
    tip_frames, vertex_frames : list of int
        Frame ids of the leg tips and of the platform vertices (for wiring checks).
    """

    model: pin.Model
    data: pin.Data
    constraint_models: Any
    constraint_datas: Any
    idx_q: np.ndarray
    idx_v: np.ndarray
    tip_frames: list[int]
    vertex_frames: list[int]

    def to_pin_q(self, q: np.ndarray) -> np.ndarray:
        """q (9,) in the order of conventions §2 → Pinocchio configuration (nq,)."""
        out = np.zeros(self.model.nq)
        out[self.idx_q] = q
        return out

    def to_pin_v(self, v: np.ndarray) -> np.ndarray:
        """velocity-like vector (9,) in the order of conventions §2 → Pinocchio tangent vector (nv,)."""
        out = np.zeros(self.model.nv)
        out[self.idx_v] = v
        return out

    def from_pin_v(self, v_pin: np.ndarray) -> np.ndarray:
        """Pinocchio tangent vector (nv,) → the order of conventions §2 (9,)."""
        return np.asarray(v_pin)[self.idx_v].copy()


def _inertia(mass: float, com_x: float, izz: float) -> pin.Inertia:
    """Spatial inertia of a body whose CoM lies on its local x axis.

    The x/y principal moments are set equal to izz: any positive values obeying the
    triangle inequality would do, since only the z moment enters planar motion.
    """
    return pin.Inertia(mass, np.array([com_x, 0.0, 0.0]), np.diag([izz, izz, izz]))


def _translation(x: float, y: float) -> pin.SE3:
    return pin.SE3(np.eye(3), np.array([x, y, 0.0]))


def _build(g: Geometry) -> PinRobot:
    model = pin.Model()
    model.name = "rrr3"
    active_ids: list[int] = []
    passive_ids: list[int] = []
    tip_frames: list[int] = []
    for i in range(3):
        # The active joint frame sits at A_i with its x axis along the link at θa = 0,
        # so the joint coordinate *is* the absolute angle θa_i.
        ja = model.addJoint(0, pin.JointModelRZ(), _translation(*g.A[i]), f"active_{i + 1}")
        m1, c1, I1, m2, c2, I2 = g.leg(i)
        model.appendBodyToJoint(ja, _inertia(m1, c1, I1), pin.SE3.Identity())
        # The passive joint sits at B_i in the active link frame: its coordinate is the
        # relative angle θp_i, exactly the convention of conventions §2.
        jp = model.addJoint(ja, pin.JointModelRZ(), _translation(g.l1, 0.0), f"passive_{i + 1}")
        model.appendBodyToJoint(jp, _inertia(m2, c2, I2), pin.SE3.Identity())
        tip_frames.append(
            model.addFrame(pin.Frame(f"tip_{i + 1}", jp, _translation(g.l2, 0.0), pin.FrameType.OP_FRAME))
        )
        active_ids.append(ja)
        passive_ids.append(jp)

    # Platform: x and y slides are massless intermediate bodies; all platform inertia
    # goes on the last (revolute) joint, whose frame origin is P.
    jx = model.addJoint(0, pin.JointModelPX(), pin.SE3.Identity(), "platform_x")
    jy = model.addJoint(jx, pin.JointModelPY(), pin.SE3.Identity(), "platform_y")
    jphi = model.addJoint(jy, pin.JointModelRZ(), pin.SE3.Identity(), "platform_phi")
    model.appendBodyToJoint(jphi, _inertia(g.m3, 0.0, g.I3), pin.SE3.Identity())
    model.gravity = pin.Motion.Zero()  # horizontal plane (conventions §1)

    vertex_frames: list[int] = []
    cmodels = pin.StdVec_RigidConstraintModel()
    for i in range(3):
        tip = _translation(g.l2, 0.0)
        vert = _translation(g.l3 * np.cos(g.alpha[i]), g.l3 * np.sin(g.alpha[i]))
        vertex_frames.append(
            model.addFrame(pin.Frame(f"vertex_{i + 1}", jphi, vert, pin.FrameType.OP_FRAME))
        )
        cm = pin.RigidConstraintModel(
            pin.ContactType.CONTACT_3D, model, passive_ids[i], tip, jphi, vert, pin.ReferenceFrame.LOCAL
        )
        cm.name = f"loop_{i + 1}"
        # No Baumgarte stabilisation: we want the exact rigid accelerations. Zero gains
        # are Pinocchio's default; assert it so a change of default cannot slip in.
        bg = cm.m_baumgarte_parameters
        assert np.all(np.asarray(bg.Kp) == 0.0) and np.all(np.asarray(bg.Kd) == 0.0)
        cmodels.append(cm)

    joint_order = active_ids + passive_ids + [jx, jy, jphi]  # q ordering of conventions §2
    idx_q = np.array([model.joints[j].idx_q for j in joint_order], dtype=int)
    idx_v = np.array([model.joints[j].idx_v for j in joint_order], dtype=int)
    assert model.nq == 9 and model.nv == 9 and sorted(idx_v.tolist()) == list(range(9))

    data = model.createData()
    cdatas = pin.StdVec_RigidConstraintData()
    for cm in cmodels:
        cdatas.append(cm.createData())
    pin.initConstraintDynamics(model, data, cmodels, cdatas)
    return PinRobot(model, data, cmodels, cdatas, idx_q, idx_v, tip_frames, vertex_frames)


def _key(g: Geometry) -> tuple:
    """Hashable fingerprint of a geometry (for the model cache)."""
    return tuple(
        np.concatenate(
            [g.A.ravel(), [g.l1, g.l2, g.l3], g.alpha, [g.m1, g.c1, g.I1, g.m2, g.c2, g.I2, g.m3, g.I3],
             np.ravel([g.leg(i) for i in range(3)])]
        ).tolist()
    )


@lru_cache(maxsize=16)
def _build_cached(key: tuple) -> PinRobot:
    k = np.asarray(key)
    g = Geometry(
        A=k[0:6].reshape(3, 2), l1=k[6], l2=k[7], l3=k[8], alpha=k[9:12],
        m1=k[12], c1=k[13], I1=k[14], m2=k[15], c2=k[16], I2=k[17], m3=k[18], I3=k[19],
        branch=np.ones(3), home=np.full(3, np.nan), legs=k[20:38].reshape(3, 6),
    )
    return _build(g)


def build_model(geom: Mapping[str, Any] | Geometry) -> PinRobot:
    """Build the Pinocchio tree and the three loop-closure constraints.

    Parameters
    ----------
    geom : mapping or Geometry
        The conventions §3 geometry dict.

    Returns
    -------
    PinRobot
        A fresh model (not shared with the internal cache).
    """
    return _build(parse_geometry(geom))


def _robot(geom: Mapping[str, Any] | Geometry) -> PinRobot:
    return _build_cached(_key(parse_geometry(geom)))


def _solve(rob: PinRobot, q: np.ndarray, dq: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """Rigid constrained forward dynamics, all vectors in the order of conventions §2 (9,)."""
    prox = pin.ProximalSettings(*_PROX)
    ddq_pin = pin.constraintDynamics(
        rob.model,
        rob.data,
        rob.to_pin_q(q),
        rob.to_pin_v(dq),
        rob.to_pin_v(tau),
        rob.constraint_models,
        rob.constraint_datas,
        prox,
    )
    # Converged means the proximal iterate stopped moving (relative criterion, reached
    # in ~3 iterations here). Do not judge by prox.absolute_residual: measured on this
    # robot it stays O(0.1) even when the accelerations are exact to round-off.
    if prox.iter >= prox.max_iter and prox.relative_residual > prox.relative_accuracy:
        raise RuntimeError(
            f"constraintDynamics did not converge in {prox.iter} iterations "
            f"(relative residual {prox.relative_residual:.3g})"
        )
    return rob.from_pin_v(ddq_pin)


def forward_dynamics_full(
    geom: Mapping[str, Any] | Geometry, q: np.ndarray, dq: np.ndarray, tau_a: np.ndarray
) -> np.ndarray:
    """Constrained forward dynamics with torques on the active joints only.

    Parameters
    ----------
    geom : mapping or Geometry
    q : np.ndarray, shape (9,)
        Full coordinates (θa, θp, x, y, φ) on the loop closure.
    dq : np.ndarray, shape (9,)
        Consistent full velocities.
    tau_a : np.ndarray, shape (3,)
        Active joint torques, N m.

    Returns
    -------
    np.ndarray, shape (9,)
        q̈ in the same ordering as q.
    """
    tau = np.zeros(9)
    tau[:3] = np.asarray(tau_a, dtype=float).reshape(3)
    return _solve(_robot(geom), np.asarray(q, float), np.asarray(dq, float), tau)


def active_joint_dynamics(
    geom: Mapping[str, Any] | Geometry, q: np.ndarray, dq: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Reduced dynamics at the active joints: M(θa)·θ̈a + bias = τa.

    The constrained forward dynamics is affine in τa, θ̈a = M⁻¹(τa − bias), so

    * the columns of M⁻¹ are the responses to unit active torques at zero velocity
      (minus the zero-torque response, which vanishes without gravity but is
      subtracted anyway so the identity does not rely on it), and
    * bias = −M·θ̈a(τa = 0) at the actual velocity.

    Parameters
    ----------
    geom : mapping or Geometry
    q : np.ndarray, shape (9,)
    dq : np.ndarray, shape (9,)

    Returns
    -------
    M : np.ndarray, shape (3, 3)
        Reduced inertia (symmetric to round-off; deliberately not symmetrised).
    bias : np.ndarray, shape (3,)
        C(θa, θ̇a)·θ̇a.
    """
    rob = _robot(geom)
    q = np.asarray(q, float)
    dq = np.asarray(dq, float)
    zero = np.zeros(9)
    base = _solve(rob, q, zero, zero)[:3]
    Minv = np.empty((3, 3))
    for j in range(3):
        tau = np.zeros(9)
        tau[j] = 1.0
        Minv[:, j] = _solve(rob, q, zero, tau)[:3] - base
    # Not symmetrised on purpose: symmetry is one of the things the tests check.
    M = np.linalg.inv(Minv)
    bias = -M @ _solve(rob, q, dq, zero)[:3]
    return M, bias
