"""Kinematics of the 3-RRR robot: closed-form IK, Newton FK, velocity and
acceleration maps, singularity measures.

The per-leg formulas (``leg_*``) are written once over an array namespace
``xp``: :mod:`numpy` (vectorised over leading axes) or :mod:`casadi` (SX
expressions for code generation). They avoid inverse trigonometric functions
except where an angle itself is wanted, which keeps the generated code lean.

Shapes: a pose ``X = (x, y, phi)`` is (..., 3) in m, m, rad; joint angles
``theta_a`` (absolute, active) and ``theta_p`` (passive, relative to the
active link) are (..., 3) in rad.

Velocity map, per leg i (conventions §2 conventions, ``u_a``, ``u_p`` the unit
vectors of the active and passive links, ``r_i = R(phi) c_i``)::

    l1 sin(theta_p_i) * dtheta_a_i = u_p_i . dC_i,      dC_i = dP + dphi * E r_i

so ``A dtheta_a = B dX`` with ``A = diag(l1 sin theta_p)`` (serial
singularity where it vanishes) and rows ``B_i = [u_p_i, r_i x u_p_i]``
(parallel singularity where B is singular).

Examples
--------
IK and FK invert each other; every leg is far from straight or folded at home:

>>> import ansmc
>>> from ansmc import kinematics
>>> geom = ansmc.Geometry.table_i()
>>> theta_a, theta_p = kinematics.ik(geom, [0.26, 0.15, 0.05])
>>> theta_a.round(4), kinematics.fk(geom, theta_a).round(9)
(array([-0.456,  1.54 , -2.555]), array([0.26, 0.15, 0.05]))
>>> kinematics.serial_measure(geom, geom.home).round(4)       # |sin theta_p| per leg
array([0.9107, 0.9107, 0.9107])
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from ansmc import leanmath
from ansmc.errors import FKConvergenceError, KinematicsError, SingularPoseError, UnreachablePoseError
from ansmc.linalg3 import inverse_condition

if TYPE_CHECKING:   # kinematics reads a geometry's fields; geometry.py checks its home pose with check_pose
    from ansmc.geometry import Geometry

__all__ = [
    "KinematicsError", "UnreachablePoseError", "SingularPoseError", "FKConvergenceError",
    "SERIAL_THRESHOLD", "PARALLEL_THRESHOLD",
    "Leg", "leg_ik", "leg_angles", "leg_rates", "leg_accelerations",
    "ik", "fk", "fk_batch", "jacobian_matrices", "velocity_map", "joint_rates", "joint_accelerations",
    "serial_measure", "parallel_measure", "check_pose", "singularity_problem", "check_path", "sample_workspace",
    "wrap_angle",
]

#: Minimum |sin theta_p| on any leg before a pose counts as near a serial singularity.
SERIAL_THRESHOLD = 0.1
#: Minimum inverse condition number of the dimensionless B before a pose counts
#: as near a parallel singularity.
PARALLEL_THRESHOLD = 0.05


class Leg(NamedTuple):
    """Closed-form IK of one leg; every field is a scalar (or array) of xp.

    Fields: vertex offset ``r = R(phi) c_i`` (rx, ry) in m; ``cos_p``,
    ``sin_p`` of the passive angle; unit vectors ``ua`` (active link) and
    ``up`` (passive link) as (x, y) pairs.

    Examples
    --------
    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc import kinematics
    >>> geom = ansmc.Geometry.table_i()
    >>> x, y, phi = geom.home
    >>> leg = kinematics.leg_ik(np, geom, 0, x, y, np.cos(phi), np.sin(phi))
    >>> round(float(leg.cos_p), 4), round(float(np.hypot(leg.ua_x, leg.ua_y)), 12)
    (-0.4131, 1.0)
    """

    rx: Any
    ry: Any
    cos_p: Any
    sin_p: Any
    ua_x: Any
    ua_y: Any
    up_x: Any
    up_y: Any


def leg_ik(xp: Any, geom: Geometry, i: int, x: Any, y: Any, cos_phi: Any, sin_phi: Any) -> Leg:
    """Closed-form inverse kinematics of leg ``i`` (0-based) for pose (x, y, phi).

    ``cos_p`` outside [-1, 1] means the leg cannot reach (NaN follows in
    ``sin_p``); callers that need an error check it.

    Examples
    --------
    The same formulas build a NumPy value or a CasADi expression:

    >>> import casadi as ca
    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc import kinematics
    >>> geom = ansmc.Geometry.table_i()
    >>> leg = kinematics.leg_ik(np, geom, 0, 0.25, 0.144338, 1.0, 0.0)
    >>> round(float(leg.cos_p), 4)
    -0.4131
    >>> x = ca.SX.sym("x")
    >>> type(kinematics.leg_ik(ca, geom, 0, x, 0.144338, 1.0, 0.0).cos_p).__name__
    'SX'
    >>> with np.errstate(invalid="ignore"):     # sin_p = sqrt(1 - cos_p^2) is NaN
    ...     far = kinematics.leg_ik(np, geom, 0, 0.9, 0.1, 1.0, 0.0)
    >>> float(far.cos_p) > 1.0, bool(np.isnan(far.sin_p))   # out of reach
    (True, True)
    """
    l1, l2 = geom.active_link.length, geom.passive_link.length
    ax, ay = geom.base[i]
    cx, cy = geom.vertex_offsets()[i]
    rx = cos_phi * cx - sin_phi * cy
    ry = sin_phi * cx + cos_phi * cy
    dx = x + rx - ax
    dy = y + ry - ay
    r2 = dx * dx + dy * dy
    cos_p = (r2 - l1 * l1 - l2 * l2) * (0.5 / (l1 * l2))
    sin_p = geom.branch[i] * xp.sqrt(1.0 - cos_p * cos_p)
    # Rotate d by minus the angle of (l1 + l2 cos_p, l2 sin_p): no atan2 needed.
    # Reciprocals are taken once: divisions are the costly operations in generated code.
    inv_r2 = leanmath.reciprocal(r2)
    k1 = (l1 + l2 * cos_p) * inv_r2
    k2 = l2 * sin_p * inv_r2
    ua_x = k1 * dx + k2 * dy
    ua_y = k1 * dy - k2 * dx
    up_x = (dx - l1 * ua_x) * (1.0 / l2)
    up_y = (dy - l1 * ua_y) * (1.0 / l2)
    return Leg(rx, ry, cos_p, sin_p, ua_x, ua_y, up_x, up_y)


def leg_angles(xp: Any, leg: Leg) -> tuple[Any, Any]:
    """``(theta_a_i, theta_p_i)`` of a solved leg, rad, in (-pi, pi].

    Examples
    --------
    The angles of leg 1 at home, as :func:`ik` gives them:

    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc import kinematics
    >>> geom = ansmc.Geometry.table_i()
    >>> leg = kinematics.leg_ik(np, geom, 0, *geom.home[:2], 1.0, 0.0)
    >>> [round(float(a), 4) for a in kinematics.leg_angles(np, leg)]
    [-0.4748, 1.9967]
    >>> [round(float(a[0]), 4) for a in kinematics.ik(geom, geom.home)]
    [-0.4748, 1.9967]
    """
    atan2 = np.arctan2 if xp is np else leanmath.atan2
    return atan2(leg.ua_y, leg.ua_x), atan2(leg.sin_p, leg.cos_p)


def _vertex_velocity(leg: Leg, dx: Any, dy: Any, dphi: Any) -> tuple[Any, Any]:
    return dx - dphi * leg.ry, dy + dphi * leg.rx


def leg_rates(geom: Geometry, leg: Leg, dx: Any, dy: Any, dphi: Any) -> tuple[Any, Any]:
    """Rates of the active angle and of the passive link's absolute angle psi.

    Returns ``(dtheta_a_i, dpsi_i)`` in rad/s; ``dtheta_p_i = dpsi_i - dtheta_a_i``.

    Examples
    --------
    Leg 1's share of :func:`joint_rates`:

    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc import kinematics
    >>> geom = ansmc.Geometry.table_i()
    >>> leg = kinematics.leg_ik(np, geom, 0, *geom.home[:2], 1.0, 0.0)
    >>> dtheta_a, dpsi = kinematics.leg_rates(geom, leg, 0.01, 0.0, 0.0)
    >>> round(float(dtheta_a), 4), round(float(dpsi), 4)
    (0.0027, -0.0488)
    >>> round(float(kinematics.joint_rates(geom, geom.home, [0.01, 0.0, 0.0])[0][0]), 4)
    0.0027
    """
    l1, l2 = geom.active_link.length, geom.passive_link.length
    vx, vy = _vertex_velocity(leg, dx, dy, dphi)
    inv_sp = leanmath.reciprocal(leg.sin_p)
    dtheta_a = (leg.up_x * vx + leg.up_y * vy) * inv_sp * (1.0 / l1)
    dpsi = -(leg.ua_x * vx + leg.ua_y * vy) * inv_sp * (1.0 / l2)
    return dtheta_a, dpsi


def leg_accelerations(geom: Geometry, leg: Leg, dX: tuple[Any, Any, Any],
                      ddX: tuple[Any, Any, Any]) -> tuple[Any, Any]:
    """Accelerations ``(ddtheta_a_i, ddpsi_i)`` in rad/s^2 from the platform's.

    Differentiates ``l1 sin(theta_p) dtheta_a = u_p . dC`` and
    ``-l2 sin(theta_p) dpsi = u_a . dC`` once more in time.

    Examples
    --------
    Leg 1's share of :func:`joint_accelerations` (platform at rest, accelerating along x):

    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc import kinematics
    >>> geom = ansmc.Geometry.table_i()
    >>> leg = kinematics.leg_ik(np, geom, 0, *geom.home[:2], 1.0, 0.0)
    >>> ddtheta_a, ddpsi = kinematics.leg_accelerations(geom, leg, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0))
    >>> round(float(ddtheta_a), 4), round(float(ddpsi), 4)
    (0.2681, -4.8833)
    """
    l1, l2 = geom.active_link.length, geom.passive_link.length
    dx, dy, dphi = dX
    ddx, ddy, ddphi = ddX
    vx, vy = _vertex_velocity(leg, dx, dy, dphi)
    acc_x = ddx - ddphi * leg.ry - dphi * dphi * leg.rx
    acc_y = ddy + ddphi * leg.rx - dphi * dphi * leg.ry
    dtheta_a, dpsi = leg_rates(geom, leg, dx, dy, dphi)
    dtheta_p = dpsi - dtheta_a
    # d/dt u_p = dpsi * E u_p and d/dt u_a = dtheta_a * E u_a, E the 90° rotation.
    up_dot_v = dpsi * (leg.up_x * vy - leg.up_y * vx)
    ua_dot_v = dtheta_a * (leg.ua_x * vy - leg.ua_y * vx)
    inv_sp = leanmath.reciprocal(leg.sin_p)
    ddtheta_a = (leg.up_x * acc_x + leg.up_y * acc_y + up_dot_v
                 - l1 * leg.cos_p * dtheta_p * dtheta_a) * inv_sp * (1.0 / l1)
    ddpsi = -(leg.ua_x * acc_x + leg.ua_y * acc_y + ua_dot_v
              + l2 * leg.cos_p * dtheta_p * dpsi) * inv_sp * (1.0 / l2)
    return ddtheta_a, ddpsi


# ---------------------------------------------------------------- NumPy API
def wrap_angle(angle: np.ndarray) -> np.ndarray:
    """Wrap angles to (-pi, pi], rad.

    Examples
    --------
    >>> import numpy as np
    >>> from ansmc import kinematics
    >>> kinematics.wrap_angle([np.pi, -np.pi, 1.5 * np.pi]).round(4)
    array([ 3.1416,  3.1416, -1.5708])
    """
    return np.pi - np.mod(np.pi - np.asarray(angle, dtype=float), 2.0 * np.pi)


def _legs(geom: Geometry, X: np.ndarray) -> list[Leg]:
    X = _as_pose(X)
    c, s = np.cos(X[..., 2]), np.sin(X[..., 2])
    with np.errstate(invalid="ignore"):
        return [leg_ik(np, geom, i, X[..., 0], X[..., 1], c, s) for i in range(3)]


def _as_pose(X: Any, name: str = "X") -> np.ndarray:
    X = np.asarray(X, dtype=float)
    if X.shape[-1:] != (3,):
        raise ValueError(f"{name} must have shape (..., 3) = (x, y, phi), got {X.shape}")
    if not np.all(np.isfinite(X)):
        raise ValueError(f"{name} must be finite, got {X}")
    return X


def _check_reach(legs: list[Leg], X: np.ndarray) -> None:
    for i, leg in enumerate(legs):
        bad = np.abs(leg.cos_p) > 1.0
        if np.any(bad):
            where = X if X.ndim == 1 else X[bad][0]
            raise UnreachablePoseError(
                f"leg {i + 1} cannot reach pose {np.round(where, 6).tolist()}: the distance "
                f"A{i + 1}-C{i + 1} is outside [|l1 - l2|, l1 + l2] (cos theta_p = "
                f"{float(np.ravel(leg.cos_p[bad] if X.ndim > 1 else leg.cos_p)[0]):.4g})")


def ik(geom: Geometry, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Inverse kinematics on the geometry's branch.

    Parameters
    ----------
    X : array_like, shape (..., 3)
        Platform pose (x, y, phi), m, m, rad.

    Returns
    -------
    theta_a, theta_p : ndarray, shape (..., 3)
        Active (absolute) and passive (relative) joint angles, rad, in (-pi, pi].

    Raises
    ------
    UnreachablePoseError
        Naming the leg that cannot reach.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc import kinematics
    >>> geom = ansmc.Geometry.table_i()
    >>> theta_a, theta_p = kinematics.ik(geom, [0.26, 0.15, 0.05])
    >>> theta_a.round(4), theta_p.round(4)
    (array([-0.456,  1.54 , -2.555]), array([1.9268, 2.0281, 2.0291]))
    >>> kinematics.ik(geom, [0.25, 0.5, 0.0])
    Traceback (most recent call last):
    ...
    ansmc...UnreachablePoseError: leg 1 cannot reach pose [0.25, 0.5, 0.0]: ...
    """
    X = _as_pose(X)
    legs = _legs(geom, X)
    _check_reach(legs, X)
    angles = [leg_angles(np, leg) for leg in legs]
    return np.stack([a[0] for a in angles], axis=-1), np.stack([a[1] for a in angles], axis=-1)


def jacobian_matrices(geom: Geometry, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The velocity-map matrices ``A`` (diagonal) and ``B`` with ``A dtheta_a = B dX``.

    Returns
    -------
    A : ndarray, shape (..., 3, 3), m
    B : ndarray, shape (..., 3, 3), columns (x, y) dimensionless, column phi in m

    Examples
    --------
    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc import kinematics
    >>> geom = ansmc.Geometry.table_i()
    >>> A, B = kinematics.jacobian_matrices(geom, geom.home)
    >>> A.shape, B.shape, bool(np.allclose(A, np.diag(np.diag(A))))
    ((3, 3), (3, 3), True)
    >>> np.diag(A).round(4)       # l1 sin(theta_p) per leg, m
    array([0.1821, 0.1821, 0.1821])
    """
    X = _as_pose(X)
    legs = _legs(geom, X)
    _check_reach(legs, X)
    l1 = geom.active_link.length
    A = np.zeros(X.shape[:-1] + (3, 3))
    B = np.empty(X.shape[:-1] + (3, 3))
    for i, leg in enumerate(legs):
        A[..., i, i] = l1 * leg.sin_p
        B[..., i, 0] = leg.up_x
        B[..., i, 1] = leg.up_y
        B[..., i, 2] = leg.rx * leg.up_y - leg.ry * leg.up_x
    return A, B


def velocity_map(geom: Geometry, X: np.ndarray, dtheta_a: np.ndarray) -> np.ndarray:
    """Platform velocity ``dX = B^-1 A dtheta_a``, (..., 3) in m/s, m/s, rad/s.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc import kinematics
    >>> geom = ansmc.Geometry.table_i()
    >>> kinematics.velocity_map(geom, geom.home, [0.1, 0.0, 0.0]).round(4)
    array([ 0.0006,  0.0121, -0.1003])
    """
    A, B = jacobian_matrices(geom, X)
    return np.linalg.solve(B, (A @ np.asarray(dtheta_a, dtype=float)[..., None]))[..., 0]


def joint_rates(geom: Geometry, X: np.ndarray, dX: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Joint rates ``(dtheta_a, dtheta_p)`` for a platform velocity dX, rad/s, (..., 3) each.

    Examples
    --------
    The inverse of :func:`velocity_map`:

    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc import kinematics
    >>> geom = ansmc.Geometry.table_i()
    >>> dtheta_a, _ = kinematics.joint_rates(geom, geom.home, [0.01, 0.0, 0.0])
    >>> bool(np.allclose(kinematics.velocity_map(geom, geom.home, dtheta_a), [0.01, 0.0, 0.0]))
    True
    """
    X, dX = _as_pose(X), _as_pose(dX, "dX")
    legs = _legs(geom, X)
    _check_reach(legs, X)
    rates = [leg_rates(geom, leg, dX[..., 0], dX[..., 1], dX[..., 2]) for leg in legs]
    dtheta_a = np.stack([r[0] for r in rates], axis=-1)
    dtheta_p = np.stack([r[1] - r[0] for r in rates], axis=-1)
    return dtheta_a, dtheta_p


def joint_accelerations(geom: Geometry, X: np.ndarray, dX: np.ndarray,
                        ddX: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Joint accelerations ``(ddtheta_a, ddtheta_p)``, rad/s^2, (..., 3) each.

    The acceleration map ``ddtheta_a = J ddX + dJ dX`` in closed form.

    Examples
    --------
    Checked against a central difference of :func:`joint_rates` along a straight path:

    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc import kinematics
    >>> geom = ansmc.Geometry.table_i()
    >>> X, dX = np.array(geom.home), np.array([0.01, -0.02, 0.1])
    >>> ddtheta_a, _ = kinematics.joint_accelerations(geom, X, dX, [0.0, 0.0, 0.0])
    >>> h = 1e-5
    >>> fd = (kinematics.joint_rates(geom, X + h * dX, dX)[0] - kinematics.joint_rates(geom, X - h * dX, dX)[0]) / (2 * h)
    >>> ddtheta_a.shape, bool(np.allclose(ddtheta_a, fd, atol=1e-8))
    ((3,), True)
    """
    X, dX, ddX = _as_pose(X), _as_pose(dX, "dX"), _as_pose(ddX, "ddX")
    legs = _legs(geom, X)
    _check_reach(legs, X)
    acc = [leg_accelerations(geom, leg, tuple(np.moveaxis(dX, -1, 0)),
                             tuple(np.moveaxis(ddX, -1, 0))) for leg in legs]
    ddtheta_a = np.stack([a[0] for a in acc], axis=-1)
    ddtheta_p = np.stack([a[1] - a[0] for a in acc], axis=-1)
    return ddtheta_a, ddtheta_p


def serial_measure(geom: Geometry, X: np.ndarray) -> np.ndarray:
    """|sin theta_p| of each leg, (..., 3): 0 at a serial (type I) singularity.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc import kinematics
    >>> geom = ansmc.Geometry.table_i()
    >>> kinematics.serial_measure(geom, geom.home).round(4)
    array([0.9107, 0.9107, 0.9107])
    """
    X = _as_pose(X)
    legs = _legs(geom, X)
    _check_reach(legs, X)
    return np.stack([np.abs(leg.sin_p) for leg in legs], axis=-1)


def parallel_measure(geom: Geometry, X: np.ndarray) -> np.ndarray:
    """Inverse condition number of the dimensionless platform Jacobian, (...,).

    ``B diag(1, 1, 1/l3)`` (its rotation column made dimensionless by the
    platform's circumradius); 0 at a parallel (type II) singularity, 1 at best.
    In closed form (:func:`ansmc.linalg3.inverse_condition`).

    Examples
    --------
    >>> import ansmc
    >>> from ansmc import kinematics
    >>> geom = ansmc.Geometry.table_i()
    >>> round(float(kinematics.parallel_measure(geom, geom.home)), 4)
    0.8412
    """
    _, B = jacobian_matrices(geom, X)
    return inverse_condition(B * np.array([1.0, 1.0, 1.0 / geom.platform.circumradius]))


def check_pose(geom: Geometry, X: np.ndarray) -> None:
    """Raise if pose X is unreachable or within the singularity thresholds.

    Raises
    ------
    UnreachablePoseError, SingularPoseError
        Naming the leg or the singularity type, the measure and the threshold.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc import kinematics
    >>> geom = ansmc.Geometry.table_i()
    >>> kinematics.check_pose(geom, geom.home)  # clear: returns None
    >>> kinematics.check_pose(geom, [0.25, 0.38, 0.0])
    Traceback (most recent call last):
    ...
    ansmc...SingularPoseError: near a serial singularity: leg 3 has |sin theta_p| = 0.0948 < threshold 0.1 (...)
    """
    X = _as_pose(X)
    problem = singularity_problem(serial_measure(geom, X), float(parallel_measure(geom, X)))
    if problem is not None:
        raise SingularPoseError(problem)


def singularity_problem(serial: np.ndarray, parallel: float) -> str | None:
    """Why a reachable pose is too near a singularity, or None if it is clear.

    ``serial`` is |sin theta_p| per leg (3,), ``parallel`` the parallel measure
    (see :func:`serial_measure`, :func:`parallel_measure`). The message names the
    leg or the singularity type, the measure and the threshold.

    Examples
    --------
    >>> from ansmc import kinematics
    >>> kinematics.singularity_problem([0.9, 0.8, 0.7], 0.4) is None
    True
    >>> kinematics.singularity_problem([0.9, 0.05, 0.7], 0.4)
    'near a serial singularity: leg 2 has |sin theta_p| = 0.05 < threshold 0.1 (the leg is almost straight or folded)'
    >>> kinematics.singularity_problem([0.9, 0.8, 0.7], 0.01)
    'near a parallel singularity: inverse condition number of the dimensionless platform Jacobian = 0.01 < threshold 0.05'
    """
    i = int(np.argmin(serial))
    if serial[i] < SERIAL_THRESHOLD:
        return (f"near a serial singularity: leg {i + 1} has |sin theta_p| = {serial[i]:.3g} "
                f"< threshold {SERIAL_THRESHOLD} (the leg is almost straight or folded)")
    if parallel < PARALLEL_THRESHOLD:
        return (f"near a parallel singularity: inverse condition number of the dimensionless "
                f"platform Jacobian = {parallel:.3g} < threshold {PARALLEL_THRESHOLD}")
    return None


def check_path(geom: Geometry, X: np.ndarray, t: np.ndarray) -> dict[str, float]:
    """Check that a path of poses stays reachable and clear of both singularities.

    Parameters
    ----------
    X : ndarray, shape (n, 3)
        Poses along the path, m, m, rad.
    t : ndarray, shape (n,)
        Their times, s (for the messages).

    Returns
    -------
    dict
        The margins along the path: ``serial_min`` (min |sin theta_p|) and
        ``parallel_min`` (min inverse condition number), with their thresholds.

    Raises
    ------
    UnreachablePoseError, SingularPoseError
        Naming the first time, the leg or the singularity type, the margin and the threshold.

    Examples
    --------
    The paper's circle (eq. 30) about the home pose:

    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc import kinematics
    >>> geom = ansmc.Geometry.table_i()
    >>> t = np.linspace(0.0, 2.0, 201)
    >>> X = np.stack([0.25 + 0.03 * np.cos(np.pi * t), geom.home[1] + 0.03 * np.sin(np.pi * t), 0 * t], axis=-1)
    >>> margins = kinematics.check_path(geom, X, t)
    >>> round(margins["serial_min"], 4), round(margins["parallel_min"], 4)
    (0.8255, 0.7418)
    """
    X = _as_pose(X)
    legs = _legs(geom, X)
    for i, leg in enumerate(legs):
        bad = np.flatnonzero(np.abs(leg.cos_p) > 1.0)
        if bad.size:
            k = bad[0]
            raise UnreachablePoseError(f"leg {i + 1} cannot reach the path at t = {t[k]:.4g} s, "
                                       f"pose {np.round(X[k], 6).tolist()}")
    serial = serial_measure(geom, X)
    parallel = parallel_measure(geom, X)
    for name, measure, threshold in (("serial", serial.min(axis=-1), SERIAL_THRESHOLD),
                                     ("parallel", parallel, PARALLEL_THRESHOLD)):
        bad = np.flatnonzero(measure < threshold)
        if bad.size:
            k = bad[0]
            which = f" (leg {int(np.argmin(serial[k])) + 1})" if name == "serial" else ""
            raise SingularPoseError(f"the path comes near a {name} singularity{which} at t = {t[k]:.4g} s, "
                                    f"pose {np.round(X[k], 6).tolist()}: margin {measure[k]:.3g} < "
                                    f"threshold {threshold}")
    return {"serial_min": float(serial.min()), "serial_threshold": SERIAL_THRESHOLD,
            "parallel_min": float(parallel.min()), "parallel_threshold": PARALLEL_THRESHOLD}


def fk(geom: Geometry, theta_a: np.ndarray, X_guess: np.ndarray | None = None,
       tol: float = 1e-13, max_iter: int = 30) -> np.ndarray:
    """Forward kinematics by Newton's method on the closed-form IK.

    Iterates ``X <- X + (B^-1 A)(theta_a - IK(X))``, halving the step when an
    iterate leaves the workspace.

    Parameters
    ----------
    theta_a : array_like, shape (3,)
        Active joint angles, rad.
    X_guess : array_like, shape (3,), optional
        Starting pose (warm start, e.g. the previous solution); default home.
    tol : float
        Convergence tolerance on max |theta_a - IK(X)|, rad.

    Returns
    -------
    X : ndarray, shape (3,)
        The pose in the assembly mode reached from the guess.

    Raises
    ------
    FKConvergenceError
        If Newton does not converge in ``max_iter`` iterations.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc import kinematics
    >>> geom = ansmc.Geometry.table_i()
    >>> theta_a, _ = kinematics.ik(geom, [0.26, 0.15, 0.05])
    >>> kinematics.fk(geom, theta_a).round(9)
    array([0.26, 0.15, 0.05])
    """
    theta_a = np.asarray(theta_a, dtype=float)
    if theta_a.shape != (3,) or not np.all(np.isfinite(theta_a)):
        raise ValueError(f"theta_a must be 3 finite angles, got {theta_a}")
    X = _as_pose(geom.home if X_guess is None else X_guess, "X_guess").copy()
    residual = _fk_residual(geom, theta_a, X)
    if residual is None:
        raise FKConvergenceError(f"FK: the starting guess {X.tolist()} is not reachable")
    for _ in range(max_iter):
        if np.max(np.abs(residual)) < tol:
            return X
        A, B = jacobian_matrices(geom, X)
        step = np.linalg.solve(B, A @ residual)
        for _halving in range(30):
            trial = X + step
            trial_residual = _fk_residual(geom, theta_a, trial)
            if trial_residual is not None and np.max(np.abs(trial_residual)) < np.max(np.abs(residual)):
                break
            step = 0.5 * step
        else:
            break
        X, residual = trial, trial_residual
    raise FKConvergenceError(
        f"FK did not converge for theta_a = {theta_a.tolist()} from X = "
        f"{np.round(_as_pose(geom.home if X_guess is None else X_guess), 6).tolist()}: "
        f"residual {np.max(np.abs(residual)):.3g} rad after {max_iter} iterations "
        f"(the joints may be outside the workspace, or near a singularity)")


def _fk_residual(geom: Geometry, theta_a: np.ndarray, X: np.ndarray) -> np.ndarray | None:
    try:
        return wrap_angle(theta_a - ik(geom, X)[0])
    except UnreachablePoseError:
        return None


def sample_workspace(geom: Geometry, n: int, rng: np.random.Generator,
                     half_width: tuple[float, float, float] = (0.05, 0.05, 0.4)) -> np.ndarray:
    """Random poses around home that pass :func:`check_pose`, (n, 3).

    Poses are drawn uniformly in the box ``home +- half_width`` (m, m, rad)
    and kept only when reachable and clear of both singularity types.

    Examples
    --------
    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc import kinematics
    >>> geom = ansmc.Geometry.table_i()
    >>> poses = kinematics.sample_workspace(geom, 5, np.random.default_rng(0))
    >>> poses.shape, bool(np.all(np.abs(poses - geom.home) <= [0.05, 0.05, 0.4]))
    ((5, 3), True)
    """
    home, width = np.asarray(geom.home), np.asarray(half_width)
    # The draws are checked in batches, then the generator is left where a loop drawing one pose
    # at a time and stopping at the n-th valid one leaves it: the same poses and the same later
    # draws as that loop (0.15 s -> 5 ms for 1000 poses).
    start, limit = rng.bit_generator.state, 200 * n
    tried, found = 0, []
    while tried < limit:
        X = home + rng.uniform(-1.0, 1.0, (min(max(2 * n, 64), limit - tried), 3)) * width
        found += [(tried + k, X[k]) for k in np.flatnonzero(_clear(geom, X))]
        tried += len(X)
        if len(found) >= n:
            rng.bit_generator.state = start
            rng.uniform(-1.0, 1.0, (found[n - 1][0] + 1, 3))
            return np.array([pose for _, pose in found[:n]])
    raise KinematicsError(f"fewer than {n} valid poses found within {half_width} of home")


def _clear(geom: Geometry, X: np.ndarray) -> np.ndarray:
    """Which poses of ``X`` (m, 3) :func:`check_pose` accepts, (m,) bool: the same tests on the batch."""
    legs = _legs(geom, X)
    clear = ~np.any([np.abs(leg.cos_p) > 1.0 for leg in legs], axis=0)          # _check_reach
    reach = X[clear]
    worst = serial_measure(geom, reach).min(axis=-1)                          # singularity_problem
    clear[clear] = ~(worst < SERIAL_THRESHOLD) & ~(parallel_measure(geom, reach) < PARALLEL_THRESHOLD)
    return clear


def fk_batch(geom: Geometry, theta_a: np.ndarray, X_guess: np.ndarray | None = None,
             tol: float = 1e-12, iterations: int = 12) -> np.ndarray:
    """Forward kinematics of many samples at once, (n, 3).

    Newton's iteration of :func:`fk` run on every sample together from one guess
    (default home; a path near home converges in a few steps); samples that do
    not converge then go through :func:`fk` one by one, each warm-started from
    the previous sample's pose.

    Parameters
    ----------
    theta_a : array_like, shape (n, 3)
        Active joint angles, rad.
    X_guess : array_like, shape (3,), optional

    Raises
    ------
    FKConvergenceError
        If a sample does not converge from its warm start either.

    Examples
    --------
    IK then batch FK along a short path returns the poses:

    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc import kinematics
    >>> geom = ansmc.Geometry.table_i()
    >>> X = geom.home + np.linspace(0.0, 0.02, 5)[:, None] * [1.0, 1.0, 2.0]
    >>> theta_a, _ = kinematics.ik(geom, X)
    >>> X_fk = kinematics.fk_batch(geom, theta_a)
    >>> X_fk.shape, float(np.abs(X_fk - X).max()) < 1e-10
    ((5, 3), True)
    """
    theta_a = np.asarray(theta_a, dtype=float)
    X = np.tile(_as_pose(geom.home if X_guess is None else X_guess, "X_guess"), (theta_a.shape[0], 1))
    done = np.zeros(theta_a.shape[0], dtype=bool)

    def residual_of(poses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Residuals (n, 3) and the mask of reachable poses (n,)."""
        with np.errstate(invalid="ignore"):
            legs = _legs(geom, poses)
            reach = np.all([np.abs(leg.cos_p) <= 1.0 for leg in legs], axis=0)
            angles = np.stack([leg_angles(np, leg)[0] for leg in legs], axis=-1)
        return wrap_angle(np.where(reach[:, None], theta_a - np.nan_to_num(angles), 0.0)), reach

    residual, reach = residual_of(X)
    if reach.all():
        for _ in range(iterations):
            done = np.max(np.abs(residual), axis=-1) < tol
            if done.all():
                return X
            A, B = jacobian_matrices(geom, X)
            step = np.linalg.solve(B, A @ residual[..., None])[..., 0]
            for _halving in range(20):                   # halve the step of samples that leave the workspace
                trial = X + step
                trial_residual, reach = residual_of(trial)
                if reach.all():
                    break
                step[~reach] *= 0.5
            X, residual = np.where(reach[:, None], trial, X), np.where(reach[:, None], trial_residual, residual)
        done = np.max(np.abs(residual), axis=-1) < tol
    for k in np.flatnonzero(~done):
        X[k] = fk(geom, theta_a[k], X[k - 1] if k else X_guess)
    return X
