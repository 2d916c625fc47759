"""The dynamics in regressor form: ``tau_a = Y(theta_a, dtheta_a, ddtheta_a) pi``.

The reduced active-joint dynamics ``M ddtheta_a + C dtheta_a + F_a = tau_a``
(conventions §4, friction of eq. 31) are linear in the *standard parameters* of the
seven bodies and in the friction coefficients. Each planar body b carries four
standard parameters in its own frame (origin O_b, x axis along the link):

* ``ZZ`` the inertia about O_b, about z, kg m^2 (``I_com + m |r_com|^2``);
* ``MX``, ``MY`` the first moments ``m r_com`` in the body frame, kg m;
* ``M`` the mass, kg.

Body frames: active link i at A_i (angle theta_a_i), passive link i at B_i
(angle psi_i = theta_a_i + theta_p_i), platform at P (angle phi). Its kinetic
energy is linear in them::

    T_b = 1/2 M |dO|^2 + w dO . (E R(angle) [MX, MY]) + 1/2 ZZ w^2

(``w`` the body's angular rate, ``E`` the 90° rotation). Then per joint i the
friction columns ``dtheta_a_i`` (viscous, N m s/rad) and ``sgn(dtheta_a_i)``
(Coulomb, N m). The parameter vector (:data:`PARAMETER_NAMES`, 34 entries) is
``[ZZ, MX, MY, M]`` of active links 1-3, passive links 1-3, the platform,
then ``FV_1..3``, ``FC_1..3``.

Two independent routes, as for the model itself:

* **SymPy** (:func:`symbolic_regressor`, :class:`SymPyRegressor`): every column
  is Lagrange's operator ``d/dt dT_p/dqd - dT_p/dq`` applied to the
  coefficient ``T_p`` of parameter p in the full 9-coordinate kinetic energy,
  giving ``Y_q(q, qd, qdd)`` (9, 28); the reduction is
  ``Y = S^T Y_q(q, S dtheta_a, S ddtheta_a + dS dtheta_a)`` with the S of
  :mod:`ansmc.derive.numeric` (the multipliers drop out as they do for M, C).
* **CasADi** (:func:`regressor_function`): each body's Lagrange operator in its
  own coordinates (``theta_a_i``; ``(theta_a_i, psi_i)``; ``X``) by automatic
  differentiation, mapped to the active joints by the closed-form velocity and
  acceleration maps of :mod:`ansmc.kinematics` (virtual work:
  ``tau_a = sum_b G_b^T f_b``).
"""

from __future__ import annotations

from functools import lru_cache
from typing import Callable

import casadi as ca
import numpy as np
import sympy as sp

from ansmc import kinematics
from ansmc.derive.casadi_model import model_terms, time_derivative
from ansmc.derive.numeric import SymPyModel
from ansmc.derive.symbolic import parameter_values
from ansmc.geometry import Geometry

__all__ = ["BODY_NAMES", "BODY_PARAMETERS", "PARAMETER_NAMES", "N_INERTIAL", "N_PARAMETERS",
           "standard_parameters", "friction_parameters", "geometry_substitution", "symbolic_regressor", "SymPyRegressor",
           "regressor_function"]

#: The seven bodies, in parameter order.
BODY_NAMES: tuple[str, ...] = ("a1", "a2", "a3", "p1", "p2", "p3", "P")
#: The four standard parameters of a body, in order.
BODY_PARAMETERS: tuple[str, ...] = ("ZZ", "MX", "MY", "M")
#: Names of the 34 standard parameters (``ZZ_a1`` ... ``M_P``, ``FV_1`` ... ``FC_3``).
PARAMETER_NAMES: tuple[str, ...] = (tuple(f"{p}_{b}" for b in BODY_NAMES for p in BODY_PARAMETERS)
                                    + tuple(f"FV_{i + 1}" for i in range(3)) + tuple(f"FC_{i + 1}" for i in range(3)))
#: Number of inertial standard parameters (7 bodies x 4).
N_INERTIAL = 4 * len(BODY_NAMES)
#: Number of standard parameters, friction included.
N_PARAMETERS = len(PARAMETER_NAMES)


def _body_parameters(mass: float, com_x: float, com_y: float, inertia_com: float) -> list[float]:
    """``[ZZ, MX, MY, M]`` of a body from its mass, centre of mass (body frame, m) and inertia about it."""
    return [inertia_com + mass * (com_x ** 2 + com_y ** 2), mass * com_x, mass * com_y, mass]


def friction_parameters(viscous: tuple[float, ...] = (2.0, 2.0, 2.0),
                        coulomb: tuple[float, ...] = (0.01, 0.01, 0.01)) -> np.ndarray:
    """``[FV_1..3, FC_1..3]``, (6,): N m s/rad and N m (default: eq. 31).

    Examples
    --------
    >>> from ansmc.derive import friction_parameters
    >>> friction_parameters()
    array([2.  , 2.  , 2.  , 0.01, 0.01, 0.01])
    >>> friction_parameters(viscous=(1.0, 1.5, 2.0), coulomb=(0.0, 0.0, 0.0))
    array([1. , 1.5, 2. , 0. , 0. , 0. ])
    """
    return np.array([*viscous, *coulomb], dtype=float)


def standard_parameters(geom: Geometry, viscous: tuple[float, ...] = (2.0, 2.0, 2.0),
                        coulomb: tuple[float, ...] = (0.01, 0.01, 0.01)) -> np.ndarray:
    """The standard parameter vector of a geometry, (34,), in :data:`PARAMETER_NAMES` order.

    The centres of mass lie on the link axes (``MY = 0``) and at P for the
    platform; friction defaults to eq. (31).

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.derive import PARAMETER_NAMES, standard_parameters
    >>> geom = ansmc.Geometry.table_i()
    >>> pi = standard_parameters(geom)
    >>> pi.shape, {name: round(float(p), 6) for name, p in zip(PARAMETER_NAMES[:4], pi[:4])}   # kg m^2, kg m, kg
    ((34,), {'ZZ_a1': 0.007025, 'MX_a1': 0.05028, 'MY_a1': 0.0, 'M_a1': 0.5028})
    >>> float(pi[3]) == geom.active_link.mass, PARAMETER_NAMES[-6:]
    (True, ('FV_1', 'FV_2', 'FV_3', 'FC_1', 'FC_2', 'FC_3'))
    """
    plat = geom.platform
    out: list[float] = []
    for link in (*geom.active_links, *geom.passive_links):            # per leg ([legs] of the geometry)
        out += _body_parameters(link.mass, link.com, 0.0, link.inertia)
    out += _body_parameters(plat.mass, 0.0, 0.0, plat.inertia)
    return np.concatenate([out, friction_parameters(viscous, coulomb)])


# ---------------------------------------------------------------- SymPy route
def geometry_substitution(geom: Geometry) -> dict[sp.Symbol, float]:
    """Values of the geometry symbols (``l_1``, ``a_1x``, ``c_1x``, ...) used here, for ``subs``."""
    return {sp.Symbol(k, positive=True) if k in ("l_1", "l_2") else sp.Symbol(k, real=True): v
            for k, v in parameter_values(geom).items()}


def _unit(angle: sp.Expr) -> sp.Matrix:
    return sp.Matrix([sp.cos(angle), sp.sin(angle)])


@lru_cache(maxsize=1)
def symbolic_regressor() -> tuple[sp.Matrix, tuple[sp.Symbol, ...], tuple[sp.Symbol, ...], tuple[sp.Symbol, ...]]:
    """The full-coordinate inertial regressor ``Y_q`` with ``M_q qdd + C_q qd = Y_q pi_inertial``.

    Returns
    -------
    Y_q : sympy.Matrix, (9, 28)
        In plain symbols ``q0..q8``, ``dq0..dq8``, ``ddq0..ddq8`` (the order of conventions §2:
        theta_a1..3, theta_p1..3, x, y, phi) and the geometry symbols of
        :func:`ansmc.derive.symbolic.parameter_values` (``l_1``, ``a_1x``, ...).
    q, dq, ddq : tuple of sympy.Symbol, 9 each

    Examples
    --------
    About 4 s (cached per process); the platform's column of ``M_P`` in the x row is ``ddx``:

    >>> from ansmc.derive import PARAMETER_NAMES, symbolic_regressor
    >>> Y_q, q, dq, ddq = symbolic_regressor()
    >>> Y_q.shape, len(q), Y_q[6, PARAMETER_NAMES.index("M_P")]
    ((9, 28), 9, ddq6)
    """
    q, dq, ddq = (sp.symbols(f"{n}0:9", real=True) for n in ("q", "dq", "ddq"))
    l1 = sp.Symbol("l_1", positive=True)
    A = [sp.Matrix(sp.symbols(f"a_{i + 1}x a_{i + 1}y", real=True)) for i in range(3)]
    E = sp.Matrix([[0, -1], [1, 0]])
    # (origin, d origin/dt, angle, angular rate) of each body in BODY_NAMES order
    frames = [(A[i], sp.zeros(2, 1), q[i], dq[i]) for i in range(3)]
    for i in range(3):
        frames.append((A[i] + l1 * _unit(q[i]), l1 * dq[i] * E * _unit(q[i]), q[i] + q[3 + i], dq[i] + dq[3 + i]))
    frames.append((sp.Matrix([q[6], q[7]]), sp.Matrix([dq[6], dq[7]]), q[8], dq[8]))
    columns = []
    for _origin, v, angle, w in frames:
        R = sp.Matrix([[sp.cos(angle), -sp.sin(angle)], [sp.sin(angle), sp.cos(angle)]])
        coefficients = [sp.Rational(1, 2) * w ** 2,                       # ZZ
                        w * (v.T * E * R * sp.Matrix([1, 0]))[0],         # MX
                        w * (v.T * E * R * sp.Matrix([0, 1]))[0],         # MY
                        sp.Rational(1, 2) * (v.T * v)[0]]                 # M
        for T_p in coefficients:
            columns.append([sp.simplify(sum(T_p.diff(dq[j]).diff(q[k]) * dq[k] + T_p.diff(dq[j]).diff(dq[k]) * ddq[k]
                                            for k in range(9)) - T_p.diff(q[j])) for j in range(9)])
    return sp.Matrix(columns).T, q, dq, ddq


class SymPyRegressor:
    """The SymPy regressor reduced to the active joints for one geometry (NumPy evaluation).

    ``regressor(X, dtheta_a, ddtheta_a)`` -> (3, 34) with
    ``Y pi = M ddtheta_a + C dtheta_a + F_a``.

    Examples
    --------
    The SymPy regressor agrees with the CasADi one (:func:`regressor_function`), an
    independent route:

    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.derive import SymPyRegressor, regressor_function
    >>> geom = ansmc.Geometry.table_i()
    >>> X, v, a = np.array(geom.home), np.array([0.2, -0.1, 0.3]), np.array([1.0, 0.5, -2.0])
    >>> Y = SymPyRegressor(geom).regressor(X, v, a)
    >>> Y.shape, bool(np.allclose(Y, regressor_function(geom)(X, v, a).full(), atol=1e-12))
    ((3, 34), True)
    """

    def __init__(self, geom: Geometry, model: SymPyModel | None = None) -> None:
        self.model = SymPyModel(geom) if model is None else model
        Y_q, q, dq, ddq = symbolic_regressor()
        self._Y_q: Callable[..., np.ndarray] = sp.lambdify((q, dq, ddq), Y_q.subs(geometry_substitution(geom)),
                                                           modules="numpy", cse=True)

    def regressor(self, X: np.ndarray, dtheta_a: np.ndarray, ddtheta_a: np.ndarray) -> np.ndarray:
        """``Y``, (3, 34), at pose X (3,), rates (3,) rad/s and accelerations (3,) rad/s^2.

        Examples
        --------
        The friction columns are ``diag(dtheta_a)`` and ``diag(sign(dtheta_a))``:

        >>> import numpy as np
        >>> import ansmc
        >>> from ansmc.derive import SymPyRegressor
        >>> geom = ansmc.Geometry.table_i()
        >>> Y = SymPyRegressor(geom).regressor(np.array(geom.home), np.array([0.2, -0.1, 0.3]), np.zeros(3))
        >>> Y[:, -6:]
        array([[ 0.2,  0. ,  0. ,  1. ,  0. ,  0. ],
               [ 0. , -0.1,  0. ,  0. , -1. ,  0. ],
               [ 0. ,  0. ,  0.3,  0. ,  0. ,  1. ]])
        """
        m = self.model
        q = m.full_coordinates(X)
        S = m.S(q)
        dq = S @ np.asarray(dtheta_a, dtype=float)
        ddq = S @ np.asarray(ddtheta_a, dtype=float) + m.dS(q, dq, S) @ np.asarray(dtheta_a, dtype=float)
        inertial = S.T @ np.asarray(self._Y_q(q, dq, ddq), dtype=float)
        return np.hstack([inertial, np.diag(dtheta_a), np.diag(np.sign(dtheta_a))])


# --------------------------------------------------------------- CasADi route
def _lagrange(T: ca.SX, z: ca.SX, dz: ca.SX, ddz: ca.SX) -> ca.SX:
    """``d/dt dT/ddz - dT/dz`` along (dz, ddz), a column like z."""
    p = ca.gradient(T, dz)
    return ca.jtimes(p, z, dz) + ca.jtimes(p, dz, ddz) - ca.gradient(T, z)


def _body_columns(w: ca.SX, v: ca.SX, angle: ca.SX) -> list[ca.SX]:
    """Energy coefficients ``[T_ZZ, T_MX, T_MY, T_M]`` of a body (rate w, origin velocity v)."""
    c, s = ca.cos(angle), ca.sin(angle)
    # w v . E R e_x and w v . E R e_y, E R e_x = (-s, c), E R e_y = (-c, -s)
    return [0.5 * w * w, w * (-v[0] * s + v[1] * c), w * (-v[0] * c - v[1] * s), 0.5 * (v[0] * v[0] + v[1] * v[1])]


def regressor_function(geom: Geometry) -> ca.Function:
    """``regressor(X, dtheta_a, ddtheta_a) -> Y`` (3, 34), a CasADi Function.

    Per leg, the coordinates ``z = (theta_a_i, psi_i)`` with rates
    ``dz = G_i dtheta_a`` and accelerations from
    :func:`ansmc.kinematics.leg_accelerations`; the platform's ``z = X`` with
    ``dX = J_X dtheta_a``, ``ddX = J_X ddtheta_a + dJ_X dtheta_a``. Each body's
    column of generalized forces ``f`` enters as ``G^T f``.

    Examples
    --------
    ``Y pi`` is the inverse dynamics plus the friction of eq. (31):

    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.derive import model_functions, regressor_function, standard_parameters
    >>> geom = ansmc.Geometry.table_i()
    >>> Y_of = regressor_function(geom)
    >>> X, v, a = np.array(geom.home), np.array([0.2, -0.1, 0.3]), np.array([1.0, 0.5, -2.0])
    >>> Y = Y_of(X, v, a).full()
    >>> tau = model_functions(geom)["inverse_dynamics"](X, v, a).full().ravel()
    >>> friction = 2.0 * v + 0.01 * np.sign(v)                        # N m
    >>> Y.shape, bool(np.allclose(Y @ standard_parameters(geom), tau + friction))
    ((3, 34), True)
    """
    m = model_terms(geom)
    X, v = m.X, m.dtheta_a
    a = ca.SX.sym("ddtheta_a", 3)
    l1 = geom.active_link.length
    dX = m.J_X @ v
    ddX = m.J_X @ a + time_derivative(m.J_X, X, dX) @ v
    dXt, ddXt = tuple(dX[k] for k in range(3)), tuple(ddX[k] for k in range(3))
    # Symbols of each body's own coordinates, replaced by their values below.
    z, dz, ddz = ca.SX.sym("z", 2), ca.SX.sym("dz", 2), ca.SX.sym("ddz", 2)
    zP, dzP, ddzP = ca.SX.sym("zP", 3), ca.SX.sym("dzP", 3), ca.SX.sym("ddzP", 3)
    active = ca.horzcat(*[_lagrange(T, z, dz, ddz) for T in _body_columns(dz[0], ca.SX.zeros(2), z[0])])
    origin_rate = l1 * dz[0] * ca.vertcat(-ca.sin(z[0]), ca.cos(z[0]))
    passive = ca.horzcat(*[_lagrange(T, z, dz, ddz) for T in _body_columns(dz[1], origin_rate, z[1])])
    platform = ca.horzcat(*[_lagrange(T, zP, dzP, ddzP) for T in _body_columns(dzP[2], dzP[:2], zP[2])])
    leg_fn = ca.Function("leg_columns", [z, dz, ddz], [active, passive])
    platform_fn = ca.Function("platform_columns", [zP, dzP, ddzP], [platform])

    Y = ca.SX.zeros(3, 34)
    for i, leg in enumerate(m.legs):
        dpsi = kinematics.leg_rates(geom, leg, *dXt)[1]
        ddpsi = kinematics.leg_accelerations(geom, leg, dXt, ddXt)[1]
        psi = m.theta_a[i] + m.theta_p[i]
        f_active, f_passive = leg_fn(ca.vertcat(m.theta_a[i], psi), ca.vertcat(v[i], dpsi), ca.vertcat(a[i], ddpsi))
        # G_i^T f = e_i f_0 + g_i^T f_1, g_i = d dpsi / d dtheta_a
        g = ca.jacobian(dpsi, v)
        for cols, f in ((slice(4 * i, 4 * i + 4), f_active), (slice(12 + 4 * i, 16 + 4 * i), f_passive)):
            contribution = g.T @ f[1, :]
            contribution[i, :] += f[0, :]
            Y[:, cols] = contribution
    Y[:, 24:28] = m.J_X.T @ platform_fn(X, dX, ddX)
    for i in range(3):
        Y[i, 28 + i] = v[i]
        Y[i, 31 + i] = ca.sign(v[i])
    return ca.Function("regressor", [X, v, a], [Y], ["X", "dtheta_a", "ddtheta_a"], ["Y"])
