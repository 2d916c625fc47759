"""The user-facing robot model: one API over the model backends.

Shapes, documented once: joint angles ``theta_a`` (active, absolute) and
``theta_p`` (passive, relative), rates ``dtheta_a``, accelerations
``ddtheta_a`` and torques ``tau`` are (3,) in rad, rad/s, rad/s^2, N m; a pose
``X = (x, y, phi)`` is (3,) in m, m, rad; ``M`` and ``C`` are (3, 3).

Functions of ``theta_a`` alone find the platform pose by forward kinematics
from the home pose; pass ``X=`` to give a known pose (it is checked against
``theta_a``).

Every backend checks the same way, here, before and after it computes: a
non-finite input raises :class:`~ansmc.errors.NonFiniteInputError`, a pose
that is unreachable or near a singularity (the thresholds of the generated C's
guards) :class:`~ansmc.errors.UnreachablePoseError` or
:class:`~ansmc.errors.SingularPoseError`, and a NaN or infinite result (a
huge input) :class:`~ansmc.errors.NonFiniteOutputError`.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from ansmc import kinematics
from ansmc.derive.casadi_model import model_functions
from ansmc.errors import KinematicsError, NonFiniteInputError, NonFiniteOutputError
from ansmc.geometry import Geometry
from ansmc.runtime import CModel

__all__ = ["Robot", "BACKENDS"]

#: Model backends: ``casadi`` (the CasADi functions code is generated from),
#: ``numpy`` (the SymPy derivation evaluated with NumPy) and ``c`` (the C
#: generated from the CasADi functions, compiled on demand).
BACKENDS = ("casadi", "numpy", "c")


class _Backend(Protocol):
    def mass_matrix(self, X: np.ndarray) -> np.ndarray: ...
    def coriolis_matrix(self, X: np.ndarray, dtheta_a: np.ndarray) -> np.ndarray: ...


class _CasadiBackend:
    def __init__(self, geom: Geometry) -> None:
        self.functions = model_functions(geom)

    def mass_matrix(self, X: np.ndarray) -> np.ndarray:
        return self.functions["mass_matrix"](X).full()

    def coriolis_matrix(self, X: np.ndarray, dtheta_a: np.ndarray) -> np.ndarray:
        return self.functions["coriolis_matrix"](X, dtheta_a).full()


class _NumpyBackend:
    def __init__(self, geom: Geometry) -> None:
        # Imported on use for start-up time only (SymPy loads in ~0.5 s); no cycle: derive is below.
        from ansmc.derive.numeric import SymPyModel

        self.model = SymPyModel(geom)

    def mass_matrix(self, X: np.ndarray) -> np.ndarray:
        return self.model.mass_matrix(X)

    def coriolis_matrix(self, X: np.ndarray, dtheta_a: np.ndarray) -> np.ndarray:
        return self.model.coriolis_matrix(X, dtheta_a)


def _backend(name: str, geom: Geometry) -> _Backend:
    if name == "c":
        return CModel(geom)
    return (_CasadiBackend if name == "casadi" else _NumpyBackend)(geom)


class Robot:
    """Kinematics and active-joint dynamics ``M ddtheta_a + C dtheta_a = tau``.

    Parameters
    ----------
    geom : Geometry, optional
        Default :meth:`Geometry.table_i`.
    backend : {"casadi", "numpy", "c"}
        What evaluates the dynamics (see :data:`BACKENDS`).

    Examples
    --------
    >>> import numpy as np
    >>> import ansmc
    >>> robot = ansmc.Robot(ansmc.Geometry.table_i())
    >>> robot
    Robot('table_i', backend='casadi')
    >>> theta_a, theta_p = robot.ik(robot.geom.home)
    >>> M = robot.mass_matrix(theta_a)
    >>> M.shape, bool(np.allclose(M, M.T)), bool(np.linalg.eigvalsh(M).min() > 0)
    ((3, 3), True, True)
    """

    def __init__(self, geom: Geometry | None = None, backend: str = "casadi") -> None:
        if backend not in BACKENDS:
            raise ValueError(f"unknown backend {backend!r}; available: {', '.join(BACKENDS)}")
        self.geom = Geometry.table_i() if geom is None else geom
        self.backend = backend
        self._model: _Backend = _backend(backend, self.geom)

    def __repr__(self) -> str:
        return f"Robot({self.geom.name!r}, backend={self.backend!r})"

    # ------------------------------------------------------------ kinematics
    def ik(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Closed-form inverse kinematics on the geometry's branch.

        Parameters
        ----------
        X : array_like, (3,)
            Platform pose (x, y, phi) in m, m, rad.

        Returns
        -------
        theta_a, theta_p : ndarray, (3,)
            Active (absolute) and passive (relative) joint angles, rad.

        Examples
        --------
        >>> import ansmc
        >>> robot = ansmc.Robot()
        >>> theta_a, theta_p = robot.ik(robot.geom.home)
        >>> theta_a.round(4), theta_p.round(4)
        (array([-0.4748,  1.6196, -2.5691]), array([1.9967, 1.9967, 1.9967]))
        """
        return kinematics.ik(self.geom, X)

    def fk(self, theta_a: np.ndarray, X_guess: np.ndarray | None = None) -> np.ndarray:
        """Forward kinematics by Newton from ``X_guess`` (default: the home pose).

        Parameters
        ----------
        theta_a : array_like, (3,)
            Active joint angles, rad.
        X_guess : array_like, (3,), optional
            Starting pose; it selects the assembly mode.

        Returns
        -------
        X : ndarray, (3,)
            Platform pose (x, y, phi), m, m, rad.

        Raises
        ------
        FKConvergenceError
            If Newton does not converge.

        Examples
        --------
        >>> import ansmc
        >>> robot = ansmc.Robot()
        >>> theta_a, _ = robot.ik([0.26, 0.15, 0.05])
        >>> robot.fk(theta_a).round(9)
        array([0.26, 0.15, 0.05])
        """
        return kinematics.fk(self.geom, theta_a, X_guess)

    def pose(self, theta_a: np.ndarray, X: np.ndarray | None = None, function: str = "pose") -> np.ndarray:
        """The platform pose for ``theta_a``: FK from home, or ``X`` checked against it.

        ``function`` names the caller in the messages (as the generated C's errors do).

        Raises
        ------
        ValueError
            If a given ``X`` does not belong to ``theta_a`` (IK differs by more than 1e-8 rad).
        NonFiniteInputError, UnreachablePoseError, SingularPoseError, FKConvergenceError
            A non-finite input, or a pose the generated C would reject.

        Examples
        --------
        >>> import ansmc
        >>> robot = ansmc.Robot()
        >>> theta_a, _ = robot.ik(robot.geom.home)
        >>> robot.pose(theta_a).round(6)
        array([0.25    , 0.144338, 0.      ])
        >>> robot.pose(theta_a, X=[0.26, 0.14, 0.0])
        Traceback (most recent call last):
        ...
        ValueError: X = [0.26, 0.14, 0.0] is not the pose of theta_a = [...]: IK(X) differs by 0.0588 rad
        """
        theta_a = _vector(theta_a, "theta_a")
        if X is None:
            X = self.fk(theta_a)
        else:
            X = _vector(X, "X")
            mismatch = np.max(np.abs(kinematics.wrap_angle(self.ik(X)[0] - theta_a)))
            if mismatch > 1e-8:
                raise ValueError(f"X = {X.tolist()} is not the pose of theta_a = {theta_a.tolist()}: "
                                 f"IK(X) differs by {mismatch:.3g} rad")
        try:  # what the C guards reject, rejected on every backend with the C's message
            kinematics.check_pose(self.geom, X)
        except KinematicsError as err:
            raise type(err)(f"{function}: argument X = {[float(v) for v in X]} {err}") from None
        return X

    # -------------------------------------------------------------- dynamics
    def mass_matrix(self, theta_a: np.ndarray, X: np.ndarray | None = None) -> np.ndarray:
        """Mass matrix M(theta_a), (3, 3), kg m^2, symmetric positive definite.

        Examples
        --------
        >>> import ansmc
        >>> robot = ansmc.Robot()
        >>> theta_a, _ = robot.ik(robot.geom.home)
        >>> robot.mass_matrix(theta_a).round(4)
        array([[ 0.0553, -0.0045, -0.0045],
               [-0.0045,  0.0553, -0.0045],
               [-0.0045, -0.0045,  0.0553]])
        """
        return _finite(self._model.mass_matrix(self.pose(theta_a, X, "mass_matrix")), "mass_matrix")

    def coriolis_matrix(self, theta_a: np.ndarray, dtheta_a: np.ndarray,
                        X: np.ndarray | None = None) -> np.ndarray:
        """Coriolis matrix C(theta_a, dtheta_a), (3, 3), kg m^2/s; ``dM/dt - 2C`` is skew.

        Only ``C dtheta_a`` is fixed by the dynamics; this C is the one for which ``dM/dt - 2C``
        is skew-symmetric (conventions §4).

        Examples
        --------
        >>> import numpy as np
        >>> import ansmc
        >>> robot = ansmc.Robot()
        >>> theta_a, _ = robot.ik(robot.geom.home)
        >>> robot.coriolis_matrix(theta_a, np.ones(3)).round(4)
        array([[-0.0217, -0.0476,  0.0041],
               [ 0.0041, -0.0217, -0.0476],
               [-0.0476,  0.0041, -0.0217]])
        """
        X = self.pose(theta_a, X, "coriolis_matrix")
        return _finite(self._model.coriolis_matrix(X, _vector(dtheta_a, "dtheta_a")), "coriolis_matrix")

    def forward_dynamics(self, theta_a: np.ndarray, dtheta_a: np.ndarray, tau: np.ndarray,
                         X: np.ndarray | None = None) -> np.ndarray:
        """Accelerations of the ideal robot ``M^-1 (tau - C dtheta_a)``, (3,), rad/s^2.

        Examples
        --------
        >>> import numpy as np
        >>> import ansmc
        >>> robot = ansmc.Robot()
        >>> theta_a, _ = robot.ik(robot.geom.home)
        >>> robot.forward_dynamics(theta_a, np.zeros(3), [0.1, 0.0, 0.0]).round(4)
        array([1.8347, 0.1627, 0.1627])
        """
        X = self.pose(theta_a, X, "forward_dynamics")
        dtheta_a = _vector(dtheta_a, "dtheta_a")
        with np.errstate(over="ignore", invalid="ignore"):
            rhs = _vector(tau, "tau") - self._model.coriolis_matrix(X, dtheta_a) @ dtheta_a
            return _finite(np.linalg.solve(self._model.mass_matrix(X), rhs), "forward_dynamics")

    def inverse_dynamics(self, theta_a: np.ndarray, dtheta_a: np.ndarray, ddtheta_a: np.ndarray,
                         X: np.ndarray | None = None) -> np.ndarray:
        """Torques ``M ddtheta_a + C dtheta_a`` of the ideal robot, (3,), N m.

        Examples
        --------
        The inverse of :meth:`forward_dynamics`:

        >>> import numpy as np
        >>> import ansmc
        >>> robot = ansmc.Robot()
        >>> theta_a, _ = robot.ik(robot.geom.home)
        >>> dtheta_a, tau = np.array([0.3, -0.2, 0.1]), np.array([0.1, 0.0, -0.2])
        >>> ddtheta_a = robot.forward_dynamics(theta_a, dtheta_a, tau)
        >>> bool(np.allclose(robot.inverse_dynamics(theta_a, dtheta_a, ddtheta_a), tau, atol=1e-12))
        True
        """
        X = self.pose(theta_a, X, "inverse_dynamics")
        dtheta_a = _vector(dtheta_a, "dtheta_a")
        with np.errstate(over="ignore", invalid="ignore"):
            return _finite(self._model.mass_matrix(X) @ _vector(ddtheta_a, "ddtheta_a")
                           + self._model.coriolis_matrix(X, dtheta_a) @ dtheta_a, "inverse_dynamics")

    def kinetic_energy(self, theta_a: np.ndarray, dtheta_a: np.ndarray,
                       X: np.ndarray | None = None) -> float:
        """``1/2 dtheta_a^T M dtheta_a``, J.

        Examples
        --------
        >>> import ansmc
        >>> robot = ansmc.Robot()
        >>> theta_a, _ = robot.ik(robot.geom.home)
        >>> round(robot.kinetic_energy(theta_a, [1.0, 0.0, 0.0]), 6)
        0.027652
        """
        dtheta_a = _vector(dtheta_a, "dtheta_a")
        with np.errstate(over="ignore", invalid="ignore"):
            return float(_finite(np.asarray(0.5 * (dtheta_a @ self.mass_matrix(theta_a, X) @ dtheta_a)),
                                 "kinetic_energy"))


def _vector(value: np.ndarray, name: str) -> np.ndarray:
    v = np.asarray(value, dtype=float)
    if v.shape != (3,):
        raise ValueError(f"{name} must have shape (3,), got {v.shape}")
    if not np.all(np.isfinite(v)):
        raise NonFiniteInputError(f"{name} must be finite, got {v.tolist()}")
    return v


def _finite(value: np.ndarray, name: str) -> np.ndarray:
    """``value`` when every entry is finite; else the error the generated C raises."""
    if not np.all(np.isfinite(value)):
        raise NonFiniteOutputError(f"{name}: the result is not finite (NaN or infinity): an input too large "
                                   "for double precision")
    return value
