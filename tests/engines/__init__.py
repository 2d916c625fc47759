"""Independent third-party reference engines for the 3-RRR planar robot (test tooling).

This package is deliberately independent of ``ansmc``: it reads the parsed geometry dict
of conventions §3 itself and recomputes the kinematics with plain NumPy, so that the project's
own model can be checked against Pinocchio (``pinocchio_3rrr``) and MuJoCo
(``mujoco_3rrr``) without sharing any code with it.

Conventions (conventions §1-§4)
------------------------
Full coordinates, shape (9,)::

    q = (θa1, θa2, θa3, θp1, θp2, θp3, x, y, φ)

θa_i is the absolute angle of link A_iB_i, θp_i the passive angle relative to it, and
(x, y, φ) the platform pose. Both engines map their own joint ordering onto this one.

This module only needs NumPy; the engine modules import Pinocchio / MuJoCo themselves,
so a test can ``pytest.importorskip`` them one at a time.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import numpy as np

__all__ = [
    "Geometry",
    "parse_geometry",
    "leg_ik",
    "consistent_state",
    "constraint_positions",
    "constraint_jacobian",
    "constraint_bias_acceleration",
    "acceleration_residual",
    "IDX_ACTIVE",
    "IDX_PASSIVE",
    "IDX_POSE",
]

#: Slices of the full coordinate vector q (9,).
IDX_ACTIVE = slice(0, 3)
IDX_PASSIVE = slice(3, 6)
IDX_POSE = slice(6, 9)


@dataclass(frozen=True)
class Geometry:
    """Plain-number view of the conventions §3 geometry dict (lengths in m, masses in kg).

    Attributes
    ----------
    A : np.ndarray, shape (3, 2)
        Base joint positions A_i.
    l1, l2, l3 : float
        Active link length, passive link length, platform circumradius.
    alpha : np.ndarray, shape (3,)
        Vertex angles α_i in the platform frame, rad.
    m1, c1, I1 : float
        Active link mass, centre-of-mass distance from A_i, inertia about its CoM (z).
    m2, c2, I2 : float
        Passive link mass, centre-of-mass distance from B_i, inertia about its CoM (z).
    m3, I3 : float
        Platform mass (CoM at P) and inertia about P (z).
    branch : np.ndarray, shape (3,)
        IK branch signs (+1: θp_i ∈ (0, π); −1: the mirror).
    home : np.ndarray, shape (3,)
        Home pose (x, y, φ).
    legs : np.ndarray, shape (3, 6), or None
        Per-leg (m1, c1, I1, m2, c2, I2) when the file has a ``[legs]`` table.
    """

    A: np.ndarray
    l1: float
    l2: float
    l3: float
    alpha: np.ndarray
    m1: float
    c1: float
    I1: float
    m2: float
    c2: float
    I2: float
    m3: float
    I3: float
    branch: np.ndarray
    home: np.ndarray
    legs: np.ndarray | None = None

    def leg(self, i: int) -> tuple[float, ...]:
        """(m1, c1, I1, m2, c2, I2) of leg i (0-based)."""
        if self.legs is not None:
            return tuple(float(v) for v in self.legs[i])
        return (self.m1, self.c1, self.I1, self.m2, self.c2, self.I2)


def parse_geometry(geom: Mapping[str, Any] | Geometry) -> Geometry:
    """Read the conventions §3 dict (as parsed from TOML) into a :class:`Geometry`.

    Only light validation: this is test tooling, the project's parser is the one that
    owes users good error messages.

    Parameters
    ----------
    geom : mapping or Geometry
        The parsed TOML dict (keys ``base``, ``platform``, ``active_link``,
        ``passive_link``, ``kinematics``). A :class:`Geometry` is returned unchanged.

    Returns
    -------
    Geometry
    """
    if isinstance(geom, Geometry):
        return geom
    A = np.asarray(geom["base"]["A"], dtype=float)
    if A.shape != (3, 2):
        raise ValueError(f"base.A must be 3x2, got shape {A.shape}")
    plat, act, pas = geom["platform"], geom["active_link"], geom["passive_link"]
    kin = geom.get("kinematics", {})
    branch = np.asarray(kin.get("branch", [1, 1, 1]), dtype=float)
    if branch.shape != (3,) or not np.all(np.abs(branch) == 1):
        raise ValueError(f"kinematics.branch must be three signs ±1, got {branch}")
    return Geometry(
        A=A,
        l1=float(act["length"]),
        l2=float(pas["length"]),
        l3=float(plat["circumradius"]),
        alpha=np.deg2rad(np.asarray(plat["vertex_angles_deg"], dtype=float)),
        m1=float(act["mass"]),
        c1=float(act["com"]),
        I1=float(act["inertia"]),
        m2=float(pas["mass"]),
        c2=float(pas["com"]),
        I2=float(pas["inertia"]),
        m3=float(plat["mass"]),
        I3=float(plat["inertia"]),
        branch=branch,
        home=np.asarray(kin.get("home", [np.nan] * 3), dtype=float),
        legs=_legs(geom.get("legs"), act, pas),
    )


def _legs(table: Mapping[str, Any] | None, act: Mapping[str, Any], pas: Mapping[str, Any]) -> np.ndarray | None:
    """The ``[legs]`` overrides as a (3, 6) array of (m1, c1, I1, m2, c2, I2), or None."""
    if not table:
        return None
    columns = [np.asarray(table.get(f"{part}_{key}", [shared[key]] * 3), dtype=float)
               for part, shared in (("active", act), ("passive", pas)) for key in ("mass", "com", "inertia")]
    return np.column_stack(columns)


def _wrap(angle: np.ndarray | float) -> np.ndarray:
    """Wrap to (−π, π] as conventions §2 requires for θa."""
    a = np.asarray(angle, dtype=float)
    w = np.mod(a + np.pi, 2.0 * np.pi) - np.pi  # in [−π, π)
    return np.where(w == -np.pi, np.pi, w)


def _perp(v: np.ndarray) -> np.ndarray:
    """Rotate 2-vectors (…, 2) by +90°: the planar ``ω × r`` with ω = 1."""
    return np.stack([-v[..., 1], v[..., 0]], axis=-1)


def _vertices_platform(g: Geometry, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Vertices C_i of the platform and their lever arms r_i = C_i − P.

    Returns
    -------
    C : np.ndarray, shape (3, 2)
    r : np.ndarray, shape (3, 2)
    """
    x, y, phi = X
    ang = phi + g.alpha
    r = g.l3 * np.stack([np.cos(ang), np.sin(ang)], axis=-1)
    return np.array([x, y]) + r, r


def leg_ik(g: Geometry, C: np.ndarray, branch: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """Closed-form two-link IK for the three legs.

    Parameters
    ----------
    g : Geometry
    C : np.ndarray, shape (3, 2)
        Target tip positions C_i.
    branch : sequence of 3 signs
        +1 puts θp_i in (0, π) (elbow turns counter-clockwise), −1 the mirror.

    Returns
    -------
    theta_a : np.ndarray, shape (3,)
        Absolute active angles, wrapped to (−π, π].
    theta_p : np.ndarray, shape (3,)
        Passive angles relative to the active link.

    Raises
    ------
    ValueError
        If a tip is out of reach (or exactly at the boundary, a type-1 singularity).
    """
    d = C - g.A
    dist2 = np.sum(d**2, axis=1)
    cos_p = (dist2 - g.l1**2 - g.l2**2) / (2.0 * g.l1 * g.l2)
    if np.any(np.abs(cos_p) >= 1.0):
        bad = np.flatnonzero(np.abs(cos_p) >= 1.0).tolist()
        raise ValueError(f"legs {[b + 1 for b in bad]} cannot reach their vertex (cos θp = {cos_p})")
    theta_p = np.asarray(branch, dtype=float) * np.arccos(cos_p)
    theta_a = np.arctan2(d[:, 1], d[:, 0]) - np.arctan2(
        g.l2 * np.sin(theta_p), g.l1 + g.l2 * np.cos(theta_p)
    )
    return _wrap(theta_a), theta_p


def _leg_points(g: Geometry, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unit vectors of the active and passive links and the leg tips.

    Returns
    -------
    ea, eb : np.ndarray, shape (3, 2)
        Directions of A_iB_i and B_iC_i.
    C_leg : np.ndarray, shape (3, 2)
        Tip positions reached through the legs.
    """
    ta, tp = q[IDX_ACTIVE], q[IDX_PASSIVE]
    ea = np.stack([np.cos(ta), np.sin(ta)], axis=-1)
    eb = np.stack([np.cos(ta + tp), np.sin(ta + tp)], axis=-1)
    return ea, eb, g.A + g.l1 * ea + g.l2 * eb


def constraint_positions(geom: Mapping[str, Any] | Geometry, q: np.ndarray) -> np.ndarray:
    """Loop-closure residual Φ(q) = C_i(leg) − C_i(platform), stacked per leg.

    Parameters
    ----------
    geom : mapping or Geometry
    q : np.ndarray, shape (9,)

    Returns
    -------
    np.ndarray, shape (6,)
        (Φ_1x, Φ_1y, Φ_2x, Φ_2y, Φ_3x, Φ_3y).
    """
    g = parse_geometry(geom)
    q = np.asarray(q, dtype=float)
    _, _, C_leg = _leg_points(g, q)
    C_plat, _ = _vertices_platform(g, q[IDX_POSE])
    return (C_leg - C_plat).reshape(6)


def constraint_jacobian(geom: Mapping[str, Any] | Geometry, q: np.ndarray) -> np.ndarray:
    """Jacobian J = ∂Φ/∂q of :func:`constraint_positions`.

    Parameters
    ----------
    geom : mapping or Geometry
    q : np.ndarray, shape (9,)

    Returns
    -------
    np.ndarray, shape (6, 9)
    """
    g = parse_geometry(geom)
    q = np.asarray(q, dtype=float)
    ea, eb, _ = _leg_points(g, q)
    _, r = _vertices_platform(g, q[IDX_POSE])
    J = np.zeros((6, 9))
    for i in range(3):
        rows = slice(2 * i, 2 * i + 2)
        # The active angle moves both links, the passive one only the distal link.
        J[rows, i] = g.l1 * _perp(ea[i]) + g.l2 * _perp(eb[i])
        J[rows, 3 + i] = g.l2 * _perp(eb[i])
        # Minus the platform vertex velocity  Ṗ + φ̇ (ẑ × r_i).
        J[rows, 6:8] = -np.eye(2)
        J[rows, 8] = -_perp(r[i])
    return J


def constraint_bias_acceleration(
    geom: Mapping[str, Any] | Geometry, q: np.ndarray, dq: np.ndarray
) -> np.ndarray:
    """Velocity-product term J̇(q, q̇)·q̇, so that Φ̈ = J·q̈ + J̇·q̇.

    Parameters
    ----------
    geom : mapping or Geometry
    q, dq : np.ndarray, shape (9,)

    Returns
    -------
    np.ndarray, shape (6,)
    """
    g = parse_geometry(geom)
    q = np.asarray(q, dtype=float)
    dq = np.asarray(dq, dtype=float)
    ea, eb, _ = _leg_points(g, q)
    _, r = _vertices_platform(g, q[IDX_POSE])
    wa = dq[IDX_ACTIVE]
    wb = dq[IDX_ACTIVE] + dq[IDX_PASSIVE]
    wphi = dq[8]
    # Centripetal terms only: −ω² r for each rotating segment (leg side minus platform side).
    leg = -(g.l1 * ea * wa[:, None] ** 2 + g.l2 * eb * wb[:, None] ** 2)
    plat = -r * wphi**2
    return (leg - plat).reshape(6)


def acceleration_residual(
    geom: Mapping[str, Any] | Geometry, q: np.ndarray, dq: np.ndarray, ddq: np.ndarray
) -> np.ndarray:
    """Second derivative of the loop closure, Φ̈ = J·q̈ + J̇·q̇ (zero for a consistent q̈).

    Parameters
    ----------
    geom : mapping or Geometry
    q, dq, ddq : np.ndarray, shape (9,)

    Returns
    -------
    np.ndarray, shape (6,)
    """
    return constraint_jacobian(geom, q) @ np.asarray(ddq, float) + constraint_bias_acceleration(
        geom, q, dq
    )


def consistent_state(
    geom: Mapping[str, Any] | Geometry,
    X: Sequence[float] | np.ndarray,
    dtheta_a: Sequence[float] | np.ndarray,
    branch: Sequence[float] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """A state (q, q̇) on the loop closure from the platform pose and the active rates.

    q comes from the closed-form IK (exact to round-off); q̇ from solving the velocity
    constraints J·q̇ = 0 for the six dependent rates given θ̇a.

    Parameters
    ----------
    geom : mapping or Geometry
    X : array_like, shape (3,)
        Platform pose (x, y, φ).
    dtheta_a : array_like, shape (3,)
        Active joint rates θ̇a.
    branch : sequence of 3 signs, optional
        IK branch per leg; defaults to ``kinematics.branch`` of the geometry.

    Returns
    -------
    q : np.ndarray, shape (9,)
    dq : np.ndarray, shape (9,)

    Raises
    ------
    ValueError
        If the pose is unreachable, or the dependent-rate block of J is singular
        (a type-2 / parallel singularity, where θ̇a does not determine q̇).
    """
    g = parse_geometry(geom)
    X = np.asarray(X, dtype=float).reshape(3)
    dtheta_a = np.asarray(dtheta_a, dtype=float).reshape(3)
    br = g.branch if branch is None else np.asarray(branch, dtype=float)
    C, _ = _vertices_platform(g, X)
    theta_a, theta_p = leg_ik(g, C, br)
    q = np.concatenate([theta_a, theta_p, X])

    J = constraint_jacobian(g, q)
    J_dep = J[:, 3:]  # columns of (θp, x, y, φ)
    if np.linalg.cond(J_dep) > 1e10:
        raise ValueError(f"pose {X} is (nearly) singular: cond(J_dep) = {np.linalg.cond(J_dep):.3g}")
    dep = np.linalg.solve(J_dep, -J[:, :3] @ dtheta_a)
    dq = np.concatenate([dtheta_a, dep])
    return q, dq
