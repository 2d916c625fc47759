"""Numeric evaluation of the SymPy derivation (the ``numpy`` backend).

The full-coordinate matrices of :mod:`ansmc.derive.symbolic` are compiled to
NumPy with :func:`sympy.lambdify` for one geometry; the reduction to the
active joints is then done numerically, exactly as the derivation states it:

* ``S = [I; -Phi_d^-1 Phi_a]`` spans the motions allowed by the constraints
  (``Phi_q S = 0``, ``Phi_a``, ``Phi_d`` the columns of the active and the
  dependent coordinates);
* ``dS = [0; -Phi_d^-1 dPhi_q S]`` from differentiating ``Phi_q S = 0``;
* ``M = S^T M_q S``, ``C = S^T (M_q dS + C_q S)``.

It also solves the unreduced system with Lagrange multipliers
(:meth:`SymPyModel.kkt_accelerations`), a check on the reduction itself.
"""

from __future__ import annotations

from typing import Callable

import numpy as np
import sympy as sp

from ansmc import kinematics
from ansmc.derive.symbolic import SymbolicModel, derive, parameter_values
from ansmc.geometry import Geometry

__all__ = ["SymPyModel"]


class SymPyModel:
    """The SymPy-derived model, evaluated with NumPy for one geometry.

    Configuration arguments are the platform pose ``X`` (3,); full
    coordinates ``q`` (9,) follow from the closed-form IK.

    Examples
    --------
    The SymPy derivation against the CasADi model (a second, independent derivation):

    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.derive import SymPyModel, model_functions
    >>> geom = ansmc.Geometry.table_i()
    >>> X = np.array(geom.home)
    >>> model = SymPyModel(geom)
    >>> M_sympy = model.mass_matrix(X)
    >>> bool(np.allclose(M_sympy, model_functions(geom)["mass_matrix"](X).full(), rtol=1e-12, atol=0))
    True

    The other methods, on the same model (one SymPy compilation, about 0.8 s, serves them all):
    full coordinates on the loop closure, the constrained velocity basis, the dynamics, and the
    KKT solve with multipliers that must agree with the reduced one:

    >>> q = model.full_coordinates(X)
    >>> q.shape, float(np.abs(model.constraint_residual(q)).max()) < 1e-12
    ((9,), True)
    >>> S = model.S(q)
    >>> dtheta_a = np.array([0.1, -0.2, 0.3])
    >>> S.shape, model.dS(q, S @ dtheta_a, S).shape, bool(np.allclose(S[:3], np.eye(3)))
    ((9, 3), (9, 3), True)
    >>> C = model.coriolis_matrix(X, dtheta_a)
    >>> bool(np.allclose(C, model_functions(geom)["coriolis_matrix"](X, dtheta_a).full()))
    True
    >>> tau = np.array([0.01, 0.0, -0.01])                               # N m
    >>> ddtheta_a = model.forward_dynamics(X, dtheta_a, tau)
    >>> ddq, lam = model.kkt_accelerations(X, dtheta_a, tau)
    >>> ddq.shape, lam.shape, bool(np.allclose(ddq[:3], ddtheta_a))
    ((9,), (6,), True)
    """

    def __init__(self, geom: Geometry, model: SymbolicModel | None = None) -> None:
        self.geom = geom
        model = derive() if model is None else model
        q_sym = sp.symbols("q0:9")
        dq_sym = sp.symbols("dq0:9")
        # xreplace is exact structural replacement, top down: a derivative dq(t)/dt is replaced
        # whole before q(t) inside it is reached.
        to_plain = {**dict(zip(model.dq, dq_sym)), **dict(zip(model.q, q_sym))}
        # One parameter at a time in the order subs takes a dict of symbols (default_sort_key), so
        # that the numbers combine in the same order: the expressions are those of
        # expr.subs(to_plain).subs(values) to the bit, at a twentieth of its time (0.03 s, not 0.6).
        values = parameter_values(geom)
        steps = [{symbol: sp.sympify(values[name])}
                 for name, symbol in sorted(model.params.items(), key=lambda item: sp.default_sort_key(item[1]))]

        def compile_(expr: sp.Matrix, args: tuple) -> Callable[..., np.ndarray]:
            plain = expr.xreplace(to_plain)
            for step in steps:
                plain = plain.xreplace(step)
            return sp.lambdify(args, plain, modules="numpy", cse=True)

        self._M_q = compile_(model.M_q, (q_sym,))
        self._C_q = compile_(model.C_q, (q_sym, dq_sym))
        self._Phi = compile_(model.Phi, (q_sym,))
        self._Phi_q = compile_(model.Phi_q, (q_sym,))
        self._dPhi_q = compile_(model.dPhi_q, (q_sym, dq_sym))

    # ------------------------------------------------------------ coordinates
    def full_coordinates(self, X: np.ndarray) -> np.ndarray:
        """q = (theta_a, theta_p, x, y, phi), (9,), from the pose X by IK.

        Examples
        --------
        >>> import numpy as np
        >>> import ansmc
        >>> from ansmc.derive import SymPyModel
        >>> geom = ansmc.Geometry.table_i()
        >>> model = SymPyModel(geom)                     # derive() and lambdify: seconds
        >>> model.full_coordinates(geom.home).round(4)
        array([-0.4748,  1.6196, -2.5691,  1.9967,  1.9967,  1.9967,  0.25  ,
                0.1443,  0.    ])
        """
        theta_a, theta_p = kinematics.ik(self.geom, X)
        return np.concatenate([theta_a, theta_p, np.asarray(X, dtype=float)])

    def constraint_residual(self, q: np.ndarray) -> np.ndarray:
        """Phi(q), (6,), m: zero on the loop closure.

        Examples
        --------
        >>> import numpy as np
        >>> import ansmc
        >>> from ansmc.derive import SymPyModel
        >>> geom = ansmc.Geometry.table_i()
        >>> model = SymPyModel(geom)                     # derive() and lambdify: seconds
        >>> q = model.full_coordinates(geom.home)
        >>> float(np.abs(model.constraint_residual(q)).max()) < 1e-12, float(np.abs(model.constraint_residual(q + 0.01)).max()) > 1e-3
        (True, True)
        """
        return np.asarray(self._Phi(q), dtype=float).ravel()

    def S(self, q: np.ndarray) -> np.ndarray:
        """Basis of the constrained velocities, (9, 3): ``dq = S dtheta_a``.

        Examples
        --------
        The platform rows of S are the velocity map:

        >>> import numpy as np
        >>> import ansmc
        >>> from ansmc.derive import SymPyModel
        >>> geom = ansmc.Geometry.table_i()
        >>> model = SymPyModel(geom)                     # derive() and lambdify: seconds
        >>> from ansmc import kinematics
        >>> S = model.S(model.full_coordinates(geom.home))
        >>> S.shape, bool(np.allclose(S[6:] @ [0.1, 0.0, 0.0], kinematics.velocity_map(geom, geom.home, [0.1, 0.0, 0.0])))
        ((9, 3), True)
        """
        Phi_q = np.asarray(self._Phi_q(q), dtype=float)
        S = np.zeros((9, 3))
        S[:3] = np.eye(3)
        S[3:] = -np.linalg.solve(Phi_q[:, 3:], Phi_q[:, :3])
        return S

    def dS(self, q: np.ndarray, dq: np.ndarray, S: np.ndarray) -> np.ndarray:
        """Time derivative of S, (9, 3), from ``d/dt (Phi_q S) = 0``.

        Examples
        --------
        Against a central difference of S along the motion:

        >>> import numpy as np
        >>> import ansmc
        >>> from ansmc.derive import SymPyModel
        >>> geom = ansmc.Geometry.table_i()
        >>> model = SymPyModel(geom)                     # derive() and lambdify: seconds
        >>> from ansmc import kinematics
        >>> X, v = np.array(geom.home), np.array([0.1, -0.2, 0.3])
        >>> q = model.full_coordinates(X)
        >>> S = model.S(q)
        >>> dX, h = kinematics.velocity_map(geom, X, v), 1e-6
        >>> fd = (model.S(model.full_coordinates(X + h * dX)) - model.S(model.full_coordinates(X - h * dX))) / (2 * h)
        >>> bool(np.allclose(model.dS(q, S @ v, S), fd, atol=1e-7))
        True
        """
        Phi_q = np.asarray(self._Phi_q(q), dtype=float)
        dS = np.zeros((9, 3))
        dS[3:] = -np.linalg.solve(Phi_q[:, 3:], np.asarray(self._dPhi_q(q, dq), dtype=float) @ S)
        return dS

    # --------------------------------------------------------------- dynamics
    def mass_matrix(self, X: np.ndarray) -> np.ndarray:
        """Reduced mass matrix ``S^T M_q S``, (3, 3), kg m^2.

        Examples
        --------
        >>> import numpy as np
        >>> import ansmc
        >>> from ansmc.derive import SymPyModel
        >>> geom = ansmc.Geometry.table_i()
        >>> model = SymPyModel(geom)                     # derive() and lambdify: seconds
        >>> model.mass_matrix(geom.home).round(4)
        array([[ 0.0553, -0.0045, -0.0045],
               [-0.0045,  0.0553, -0.0045],
               [-0.0045, -0.0045,  0.0553]])
        """
        q = self.full_coordinates(X)
        S = self.S(q)
        return S.T @ np.asarray(self._M_q(q), dtype=float) @ S

    def coriolis_matrix(self, X: np.ndarray, dtheta_a: np.ndarray) -> np.ndarray:
        """Reduced Coriolis matrix ``S^T (M_q dS + C_q S)``, (3, 3), kg m^2/s.

        Examples
        --------
        The same as the CasADi model's, an independent derivation:

        >>> import numpy as np
        >>> import ansmc
        >>> from ansmc.derive import SymPyModel
        >>> geom = ansmc.Geometry.table_i()
        >>> model = SymPyModel(geom)                     # derive() and lambdify: seconds
        >>> C = model.coriolis_matrix(geom.home, np.ones(3))
        >>> bool(np.allclose(C, ansmc.Robot(geom).coriolis_matrix(ansmc.Robot(geom).ik(geom.home)[0], np.ones(3)), rtol=1e-12))
        True
        """
        q = self.full_coordinates(X)
        S = self.S(q)
        dq = S @ np.asarray(dtheta_a, dtype=float)
        M_q = np.asarray(self._M_q(q), dtype=float)
        C_q = np.asarray(self._C_q(q, dq), dtype=float)
        return S.T @ (M_q @ self.dS(q, dq, S) + C_q @ S)

    def forward_dynamics(self, X: np.ndarray, dtheta_a: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """``M^-1 (tau - C dtheta_a)``, (3,), rad/s^2.

        Examples
        --------
        >>> import numpy as np
        >>> import ansmc
        >>> from ansmc.derive import SymPyModel
        >>> geom = ansmc.Geometry.table_i()
        >>> model = SymPyModel(geom)                     # derive() and lambdify: seconds
        >>> model.forward_dynamics(geom.home, np.zeros(3), [0.01, 0.0, 0.0]).round(4)       # rad/s^2
        array([0.1835, 0.0163, 0.0163])
        """
        dtheta_a = np.asarray(dtheta_a, dtype=float)
        rhs = np.asarray(tau, dtype=float) - self.coriolis_matrix(X, dtheta_a) @ dtheta_a
        return np.linalg.solve(self.mass_matrix(X), rhs)

    def kkt_accelerations(self, X: np.ndarray, dtheta_a: np.ndarray,
                          tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Solve the unreduced constrained system with Lagrange multipliers.

        ``[M_q Phi_q^T; Phi_q 0] [ddq; -lambda] = [Q - C_q dq; -dPhi_q dq]``
        with ``Q = (tau, 0, ..., 0)``.

        Returns
        -------
        ddq : ndarray, (9,)
            Accelerations of all coordinates.
        lam : ndarray, (6,)
            Constraint forces at the C_i, N.

        Examples
        --------
        The multipliers' solve gives the reduced model's accelerations:

        >>> import numpy as np
        >>> import ansmc
        >>> from ansmc.derive import SymPyModel
        >>> geom = ansmc.Geometry.table_i()
        >>> model = SymPyModel(geom)                     # derive() and lambdify: seconds
        >>> tau, v = np.array([0.01, 0.0, -0.01]), np.array([0.1, -0.2, 0.3])
        >>> ddq, lam = model.kkt_accelerations(geom.home, v, tau)
        >>> bool(np.allclose(ddq[:3], model.forward_dynamics(geom.home, v, tau), rtol=1e-10)), lam.shape
        (True, (6,))
        """
        q = self.full_coordinates(X)
        dq = self.S(q) @ np.asarray(dtheta_a, dtype=float)
        M_q = np.asarray(self._M_q(q), dtype=float)
        Phi_q = np.asarray(self._Phi_q(q), dtype=float)
        K = np.block([[M_q, Phi_q.T], [Phi_q, np.zeros((6, 6))]])
        Q = np.zeros(9)
        Q[:3] = tau
        rhs = np.concatenate([Q - np.asarray(self._C_q(q, dq), dtype=float) @ dq,
                              -np.asarray(self._dPhi_q(q, dq), dtype=float) @ dq])
        sol = np.linalg.solve(K, rhs)
        return sol[:9], -sol[9:]
