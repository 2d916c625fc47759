"""Desired trajectories with exact derivatives (conventions §5, eq. 30).

The paper's reference is a circle of the platform point at constant
orientation. ``Circle.pose(xp, t)`` returns the pose and its first two time
derivatives in closed form, over an array namespace ``xp`` (NumPy or CasADi);
:func:`joint_reference` maps them to the active joints through the closed-form
IK and the velocity and acceleration maps, so ``dtheta_d`` and ``ddtheta_d``
are exact (no finite differences).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ansmc import kinematics
from ansmc.errors import GeometryError
from ansmc.geometry import Geometry
from ansmc.sim.harmonics import Harmonics
from ansmc.tomlfile import bounded, read_toml
from ansmc.tomlfile import table as checked_table

__all__ = ["Circle", "joint_reference", "joint_reference_expr", "reference_legs", "trajectory_from_toml"]


@dataclass(frozen=True)
class Circle:
    """``x = cx + r cos(w t)``, ``y = cy + r sin(w t)``, ``phi = phi0`` (eq. 30).

    Attributes
    ----------
    center : (float, float) or None
        Centre (cx, cy), m; None takes the robot's home position (the paper's
        (0.25, sqrt(3)/12) for Table I).
    radius : float
        m (paper: 0.03).
    omega : float
        Angular rate, rad/s (paper: pi, a 2 s period).
    phi : float
        Constant platform orientation, rad (paper: 0).

    Examples
    --------
    The paper's circle: 3 cm about home, one turn in 2 s:

    >>> import ansmc
    >>> from ansmc.sim import Circle
    >>> circle = Circle()
    >>> circle.radius, round(2 * 3.141592653589793 / circle.omega, 6), circle.phi      # m, s, rad
    (0.03, 2.0, 0.0)
    >>> Circle(radius=-0.01)
    Traceback (most recent call last):
    ...
    ValueError: Circle.radius must be non-negative, got -0.01
    """

    center: tuple[float, float] | None = None
    radius: float = 0.03
    omega: float = math.pi
    phi: float = 0.0

    def __post_init__(self) -> None:
        for name in ("radius", "omega", "phi"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"Circle.{name} must be finite, got {getattr(self, name)}")
        if self.radius < 0:
            raise ValueError(f"Circle.radius must be non-negative, got {self.radius}")

    def centre_for(self, geom: Geometry) -> tuple[float, float]:
        """The circle's centre (x, y) in m: :attr:`center`, or the home position of ``geom``.

        Examples
        --------
        >>> import ansmc
        >>> from ansmc.sim import Circle
        >>> geom = ansmc.Geometry.table_i()
        >>> [round(v, 6) for v in Circle().centre_for(geom)], Circle(center=(0.26, 0.15)).centre_for(geom)
        ([0.25, 0.144338], (0.26, 0.15))
        """
        return (geom.home[0], geom.home[1]) if self.center is None else self.center

    def pose(self, xp: Any, geom: Geometry, t: Any,
             harmonics: Harmonics | None = None) -> tuple[tuple[Any, Any, Any], ...]:
        """``(X, dX, ddX)``, each a triple (x, y, phi) of xp scalars or arrays.

        With ``harmonics`` (CasADi only), ``cos(w t)`` and ``sin(w t)`` are its symbols.

        Examples
        --------
        At t = 0.5 s (a quarter turn) the platform is at the top of the circle, moving in -x:

        >>> import numpy as np
        >>> import ansmc
        >>> from ansmc.sim import Circle
        >>> X, dX, ddX = Circle().pose(np, ansmc.Geometry.table_i(), 0.5)
        >>> [np.round(v, 6) + 0.0 for v in (X, dX, ddX)]       # (m, m, rad) and their rates and accelerations
        [array([0.25    , 0.174338, 0.      ]), array([-0.094248,  0.      ,  0.      ]), array([ 0.      , -0.296088,  0.      ])]
        """
        cx, cy = self.centre_for(geom)
        r, w = self.radius, self.omega
        c, s = harmonics.cos_sin(w) if harmonics is not None else (xp.cos(w * t), xp.sin(w * t))
        zero = 0.0 * t
        return ((cx + r * c, cy + r * s, self.phi + zero),
                (-r * w * s, r * w * c, zero),
                (-r * w * w * c, -r * w * w * s, zero))

    def poses(self, geom: Geometry, t: np.ndarray) -> np.ndarray:
        """Poses at times t, (n, 3).

        Examples
        --------
        >>> import numpy as np
        >>> import ansmc
        >>> from ansmc.sim import Circle
        >>> Circle().poses(ansmc.Geometry.table_i(), np.array([0.0, 1.0])).round(6)
        array([[0.28    , 0.144338, 0.      ],
               [0.22    , 0.144338, 0.      ]])
        """
        return np.stack(self.pose(np, geom, np.asarray(t, dtype=float))[0], axis=-1)


def trajectory_from_toml(path: str | Path) -> Circle:
    """The ``[trajectory]`` table of a geometry file, else the paper's circle about home.

    Keys (all optional): ``center = [x, y]`` (m), ``radius`` (m), ``omega`` (rad/s),
    ``phi`` (rad).

    Raises
    ------
    GeometryError
        Naming the file and the key, for an unknown key or a value of the wrong type.

    Examples
    --------
    >>> from pathlib import Path
    >>> import ansmc
    >>> from ansmc.sim import trajectory_from_toml
    >>> toml = ansmc.Geometry.table_i().to_toml()
    >>> _ = Path("robot.toml").write_text(toml + "[trajectory]\\nradius = 0.02\\nomega = 1.0\\n")
    >>> trajectory_from_toml("robot.toml")
    Circle(center=None, radius=0.02, omega=1.0, phi=0.0)
    >>> _ = Path("typo.toml").write_text(toml + "[trajectory]\\nradus = 0.02\\n")
    >>> trajectory_from_toml("typo.toml")
    Traceback (most recent call last):
    ...
    ansmc.errors.GeometryError: typo.toml: unknown key [trajectory].radus; known: center, omega, phi, radius
    """
    table = checked_table(read_toml(path, "geometry", GeometryError).get("trajectory", {}), f"{path}: trajectory",
                          GeometryError)
    known = {"center", "radius", "omega", "phi"}
    for key, value in table.items():
        if key not in known:
            raise GeometryError(f"{path}: unknown key [trajectory].{key}; known: {', '.join(sorted(known))}")
        if key == "center" and not (isinstance(value, list) and len(value) == 2):
            raise GeometryError(f"{path}: [trajectory].center: expected [x, y], got {value!r}")
        for j, v in enumerate(value if key == "center" else [value]):
            bounded(v, f"{path}: [trajectory].{key}" + (f"[{j}]" if key == "center" else ""), error=GeometryError)
    try:
        return Circle(center=tuple(float(v) for v in table["center"]) if "center" in table else None,
                      **{k: float(table[k]) for k in ("radius", "omega", "phi") if k in table})
    except ValueError as err:
        raise GeometryError(f"{path}: [trajectory]: {err}") from None


def joint_reference(geom: Geometry, traj: Circle, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(theta_d, dtheta_d, ddtheta_d)`` at times t, each (n, 3), rad, rad/s, rad/s^2.

    Examples
    --------
    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.sim import Circle, joint_reference
    >>> theta_d, dtheta_d, ddtheta_d = joint_reference(ansmc.Geometry.table_i(), Circle(), np.array([0.0, 0.5]))
    >>> theta_d.shape, theta_d[0].round(4)
    ((2, 3), array([-0.4557,  1.4673, -2.4254]))
    """
    X, dX, ddX = (np.stack(v, axis=-1) for v in traj.pose(np, geom, np.asarray(t, dtype=float)))
    theta_d = kinematics.ik(geom, X)[0]
    dtheta_d = kinematics.joint_rates(geom, X, dX)[0]
    ddtheta_d = kinematics.joint_accelerations(geom, X, dX, ddX)[0]
    return theta_d, dtheta_d, ddtheta_d


def reference_legs(geom: Geometry, traj: Circle, t: Any,
                   harmonics: Harmonics | None = None) -> tuple[list[kinematics.Leg], Any, Any]:
    """The reference's solved legs and ``(dtheta_d, ddtheta_d)`` as CasADi SX of a symbol t
    (and of the ``harmonics`` symbols when given)."""
    import casadi as ca

    X, dX, ddX = traj.pose(ca, geom, t, harmonics)
    cos_phi, sin_phi = ca.cos(X[2]), ca.sin(X[2])
    legs = [kinematics.leg_ik(ca, geom, i, X[0], X[1], cos_phi, sin_phi) for i in range(3)]
    dtheta = ca.vertcat(*[kinematics.leg_rates(geom, leg, *dX)[0] for leg in legs])
    ddtheta = ca.vertcat(*[kinematics.leg_accelerations(geom, leg, dX, ddX)[0] for leg in legs])
    return legs, dtheta, ddtheta


def joint_reference_expr(geom: Geometry, traj: Circle, t: Any) -> tuple[Any, Any, Any]:
    """The same as :func:`joint_reference` as CasADi SX column vectors of a symbol t."""
    import casadi as ca

    legs, dtheta, ddtheta = reference_legs(geom, traj, t)
    return ca.vertcat(*[kinematics.leg_angles(ca, leg)[0] for leg in legs]), dtheta, ddtheta
