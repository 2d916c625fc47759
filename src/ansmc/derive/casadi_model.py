"""The reduced dynamics as CasADi SX functions (the model code is generated from).

This is the second, independent derivation of the model: instead of
reducing SymPy's 9-coordinate matrices, it writes the kinetic energy of each
leg in the coordinates ``(theta_a_i, psi_i)`` (``psi_i`` the passive link's
absolute angle) and of the platform in ``X``, and maps every body velocity to
the active joint rates through closed-form Jacobians:

* active joint rates -> platform velocity: ``dX = J_X dtheta_a``,
  ``J_X = B^-1 A`` (:mod:`ansmc.kinematics`);
* active joint rates -> leg coordinates: ``(dtheta_a_i, dpsi_i) = G_i dtheta_a``,
  ``G_i = [e_i^T; g_i]``, ``g_i = -(u_a . dC_i/dX) J_X / (l2 sin theta_p_i)``.

Then ``M = sum_i G_i^T M_i G_i + J_X^T M_P J_X`` and
``C = sum_i G_i^T (M_i dG_i + C_i G_i) + J_X^T M_P dJ_X``, where ``M_i`` and
``C_i`` (Christoffel) are the 2x2 leg matrices and ``M_P = diag(m, m, I)``. This
is exactly ``S^T (M_q dS + C_q S)`` of :mod:`ansmc.derive.symbolic` (the
Christoffel form is preserved by the constant change ``psi = theta_a + theta_p``),
so ``dM/dt - 2C`` is skew-symmetric. The time derivatives ``dJ_X``, ``dg_i``
are written out in closed form.

The configuration argument of every function is the platform pose ``X``: the
IK is closed form, so functions of X need no iteration; :func:`fk_functions`
provides the Newton FK that maps measured joint angles to X.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import casadi as ca

from ansmc import leanmath
from ansmc.geometry import Geometry
from ansmc.kinematics import Leg, leg_angles, leg_ik

__all__ = ["ModelTerms", "model_terms", "model_functions", "fk_functions", "inverse3", "solve_symmetric3",
           "time_derivative"]


@dataclass(frozen=True)
class ModelTerms:
    """SX expressions of the reduced model at symbolic (X, dtheta_a).

    Attributes: ``X`` (3), ``dtheta_a`` (3) symbols; ``theta_a``, ``theta_p`` (3);
    ``J_X`` (3, 3) with ``dX = J_X dtheta_a``; ``M`` (3, 3), kg m^2; ``C`` (3, 3),
    kg m^2/s; ``coriolis_times(w)``: ``C w`` (3,) for any (3,) w, cheaper than
    ``C @ w``; ``legs``: closed-form IK of each leg.

    Examples
    --------
    >>> import casadi as ca
    >>> import ansmc
    >>> from ansmc.derive import model_terms
    >>> terms = model_terms(ansmc.Geometry.table_i())
    >>> terms.X.shape, terms.M.shape, terms.C.shape, len(terms.legs)
    ((3, 1), (3, 3), (3, 3), 3)
    >>> M = ca.Function("M", [terms.X], [terms.M])
    >>> M(ansmc.Geometry.table_i().home).full().round(4)[0]
    array([ 0.0553, -0.0045, -0.0045])
    """

    X: ca.SX
    dtheta_a: ca.SX
    theta_a: ca.SX
    theta_p: ca.SX
    J_X: ca.SX
    M: ca.SX
    C: ca.SX
    coriolis_times: Callable[[ca.SX], ca.SX]
    legs: tuple[Leg, ...]


def time_derivative(expr: ca.SX, X: ca.SX, dX: ca.SX) -> ca.SX:
    """Time derivative of an expression of X along dX (forward-mode AD)."""
    return ca.reshape(ca.jtimes(ca.vec(expr), X, dX), expr.shape[0], expr.shape[1])


def inverse3(A: ca.SX) -> ca.SX:
    """Inverse of a 3x3 matrix by its adjugate: one division, no pivoting.

    Fine for the well-conditioned matrices here (B away from parallel
    singularities, M symmetric positive definite).
    """
    cof = ca.SX(3, 3)
    for r in range(3):
        for c in range(3):
            r1, r2 = [k for k in range(3) if k != r]
            c1, c2 = [k for k in range(3) if k != c]
            cof[r, c] = (-1) ** (r + c) * (A[r1, c1] * A[r2, c2] - A[r1, c2] * A[r2, c1])
    det = A[0, 0] * cof[0, 0] + A[0, 1] * cof[0, 1] + A[0, 2] * cof[0, 2]
    # cof / det entry by entry (CasADi turns the product into divisions): near a parallel
    # singularity this keeps B^-1 within 0.5 ulp, which the float build needs.
    return cof.T * (1.0 / det)


def solve_symmetric3(A: ca.SX, b: ca.SX) -> ca.SX:
    """``A^-1 b`` for a symmetric 3x3 A by its adjugate: six cofactors, one division.

    For the mass matrix (symmetric positive definite, well conditioned away from
    singular poses); cheaper than ``casadi.solve``, which divides by every pivot.
    """
    c00 = A[1, 1] * A[2, 2] - A[1, 2] * A[1, 2]
    c01 = A[0, 2] * A[1, 2] - A[0, 1] * A[2, 2]
    c02 = A[0, 1] * A[1, 2] - A[0, 2] * A[1, 1]
    c11 = A[0, 0] * A[2, 2] - A[0, 2] * A[0, 2]
    c12 = A[0, 1] * A[0, 2] - A[0, 0] * A[1, 2]
    c22 = A[0, 0] * A[1, 1] - A[0, 1] * A[0, 1]
    inv_det = leanmath.reciprocal(A[0, 0] * c00 + A[0, 1] * c01 + A[0, 2] * c02)
    return ca.vertcat(c00 * b[0] + c01 * b[1] + c02 * b[2],
                      c01 * b[0] + c11 * b[1] + c12 * b[2],
                      c02 * b[0] + c12 * b[1] + c22 * b[2]) * inv_det


def _cross_row(leg: Leg, ux: ca.SX, uy: ca.SX) -> ca.SX:
    """``[u_x, u_y, r x u]``: how the vertex velocity projects on u, per dX."""
    return ca.horzcat(ux, uy, leg.rx * uy - leg.ry * ux)


def _cross_row_rate(leg: Leg, ux: ca.SX, uy: ca.SX, du: ca.SX, dphi: ca.SX) -> ca.SX:
    """Time derivative of :func:`_cross_row` for u turning at du and r at dphi."""
    return ca.horzcat(-du * uy, du * ux, (du - dphi) * (leg.rx * ux + leg.ry * uy))


def model_terms(geom: Geometry) -> ModelTerms:
    """Build the SX expressions of the reduced model for one geometry.

    Time derivatives of the Jacobians are written out (``dJ_X = B^-1 (dA - dB J_X)``
    and the like) rather than left to AD: that keeps divisions and operations
    few in the generated code. The tests check them against AD.

    Examples
    --------
    ``C w`` from :attr:`ModelTerms.coriolis_times` equals ``C @ w``:

    >>> import casadi as ca
    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.derive import model_terms
    >>> geom = ansmc.Geometry.table_i()
    >>> m = model_terms(geom)
    >>> w = ca.SX.sym("w", 3)
    >>> f = ca.Function("f", [m.X, m.dtheta_a, w], [m.coriolis_times(w) - m.C @ w])
    >>> float(np.abs(f(geom.home, [0.1, 0.2, 0.3], [1.0, -1.0, 0.5]).full()).max()) < 1e-15
    True
    """
    act, pas, plat = geom.active_link, geom.passive_link, geom.platform
    X = ca.SX.sym("X", 3)
    v = ca.SX.sym("dtheta_a", 3)
    cos_phi, sin_phi = ca.cos(X[2]), ca.sin(X[2])
    legs = tuple(leg_ik(ca, geom, i, X[0], X[1], cos_phi, sin_phi) for i in range(3))
    inv_sp = [leanmath.reciprocal(leg.sin_p) for leg in legs]

    # Velocity map A dtheta_a = B dX, A = diag(l1 sin theta_p): J_X = B^-1 A
    B = ca.vertcat(*[_cross_row(leg, leg.up_x, leg.up_y) for leg in legs])
    B_inv = inverse3(B)
    J_X = B_inv @ ca.diag(ca.vertcat(*[act.length * leg.sin_p for leg in legs]))
    dX = J_X @ v
    dphi = dX[2]

    # Passive links: dpsi_i = g_i dtheta_a, g_i = -(u_a . dC_i/dX) J_X / (l2 sin theta_p)
    a_rows = [_cross_row(leg, leg.ua_x, leg.ua_y) for leg in legs]
    aJ = [a @ J_X for a in a_rows]
    g = [-(1.0 / pas.length) * inv_sp[i] * aJ[i] for i in range(3)]
    dpsi = [g[i] @ v for i in range(3)]
    dtheta_p = [dpsi[i] - v[i] for i in range(3)]

    # Their time derivatives, as products with a vector w: C is only ever needed
    # as C w (plant and controllers), and forming it costs twice as much.
    dA = ca.vertcat(*[act.length * leg.cos_p * dtheta_p[i] for i, leg in enumerate(legs)])
    dB = ca.vertcat(*[_cross_row_rate(leg, leg.up_x, leg.up_y, dpsi[i], dphi) for i, leg in enumerate(legs)])
    da = [_cross_row_rate(leg, leg.ua_x, leg.ua_y, v[i], dphi) for i, leg in enumerate(legs)]
    d_inv_sp = [-leg.cos_p * dtheta_p[i] * inv_sp[i] * inv_sp[i] for i, leg in enumerate(legs)]

    # Platform: M_P = diag(m, m, I) in X coordinates, constant.
    M_P = ca.diag(ca.DM([plat.mass, plat.mass, plat.inertia]))
    # Legs in (theta_a_i, psi_i): the active link turns about A_i, the passive
    # link is the second link of a 2R arm.
    # Per leg (the [legs] table of the geometry may give each leg its own mass data).
    m_a_eff = [a.inertia + a.mass * a.com ** 2 + p.mass * a.length ** 2
               for a, p in zip(geom.active_links, geom.passive_links)]
    m_p_eff = [p.inertia + p.mass * p.com ** 2 for p in geom.passive_links]
    coupling = [p.mass * act.length * p.com for p in geom.passive_links]
    M = J_X.T @ M_P @ J_X
    for i, leg in enumerate(legs):
        e_i = ca.DM.zeros(1, 3)
        e_i[i] = 1.0
        G = ca.vertcat(e_i, g[i])
        M_leg = ca.vertcat(ca.horzcat(m_a_eff[i], coupling[i] * leg.cos_p),
                           ca.horzcat(coupling[i] * leg.cos_p, m_p_eff[i]))
        M += G.T @ M_leg @ G

    def coriolis_times(w: ca.SX) -> ca.SX:
        """``C w`` without forming C: dJ_X w = B^-1 (dA w - dB J_X w), and so on."""
        Jw = J_X @ w
        dJw = B_inv @ (dA * w - dB @ Jw)
        out = J_X.T @ (M_P @ dJw)
        for i, leg in enumerate(legs):
            gw = g[i] @ w
            # (a_i J_X) w = -l2 sin(theta_p) g_i w
            aJw = -pas.length * leg.sin_p * gw
            dgw = -(1.0 / pas.length) * ((da[i] @ Jw + a_rows[i] @ dJw) * inv_sp[i] + aJw * d_inv_sp[i])
            h = coupling[i] * leg.sin_p
            # M_leg dG w + C_leg G w, with G w = [w_i; g_i w] and dG w = [0; dg_i w]
            y0 = coupling[i] * leg.cos_p * dgw - h * dpsi[i] * gw
            y1 = m_p_eff[i] * dgw + h * v[i] * w[i]
            out[i] += y0
            out += g[i].T * y1
        return out

    C = ca.horzcat(*[coriolis_times(ca.DM.eye(3)[:, j]) for j in range(3)])

    # M is symmetric: keep the upper triangle and mirror it, so the lower one is
    # never computed (and M is symmetric to the bit).
    M = ca.densify(ca.triu(M) + ca.triu(M, False).T)
    angles = [leg_angles(ca, leg) for leg in legs]
    theta_a = ca.vertcat(*[a[0] for a in angles])
    theta_p = ca.vertcat(*[a[1] for a in angles])
    return ModelTerms(X, v, theta_a, theta_p, J_X, M, C, coriolis_times, legs)


def model_functions(geom: Geometry, terms: ModelTerms | None = None) -> dict[str, ca.Function]:
    """The model as named CasADi Functions.

    ``ik(X) -> (theta_a, theta_p)``; ``velocity_map(X, dtheta_a) -> dX``;
    ``mass_matrix(X) -> M``; ``coriolis_matrix(X, dtheta_a) -> C``;
    ``mass_and_coriolis(X, dtheta_a) -> (M, C)`` (one call for a control loop: the
    kinematics and, in the generated C, the pose check are shared);
    ``forward_dynamics(X, dtheta_a, tau) -> ddtheta_a``;
    ``inverse_dynamics(X, dtheta_a, ddtheta_a) -> tau``;
    ``kinetic_energy(X, dtheta_a) -> T``.

    Examples
    --------
    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.derive import model_functions
    >>> geom = ansmc.Geometry.table_i()
    >>> f = model_functions(geom)
    >>> sorted(f)
    ['coriolis_matrix', 'forward_dynamics', 'ik', 'inverse_dynamics', 'kinetic_energy', 'mass_and_coriolis', 'mass_matrix', 'velocity_map']
    >>> f["mass_matrix"](np.array(geom.home)).full().round(4)
    array([[ 0.0553, -0.0045, -0.0045],
           [-0.0045,  0.0553, -0.0045],
           [-0.0045, -0.0045,  0.0553]])
    """
    m = model_terms(geom) if terms is None else terms
    tau = ca.SX.sym("tau", 3)
    ddtheta_a = ca.SX.sym("ddtheta_a", 3)
    bias = m.coriolis_times(m.dtheta_a)
    fns = [
        ca.Function("ik", [m.X], [m.theta_a, m.theta_p], ["X"], ["theta_a", "theta_p"]),
        ca.Function("velocity_map", [m.X, m.dtheta_a], [m.J_X @ m.dtheta_a], ["X", "dtheta_a"], ["dX"]),
        ca.Function("mass_matrix", [m.X], [m.M], ["X"], ["M"]),
        ca.Function("coriolis_matrix", [m.X, m.dtheta_a], [m.C], ["X", "dtheta_a"], ["C"]),
        ca.Function("mass_and_coriolis", [m.X, m.dtheta_a], [m.M, m.C], ["X", "dtheta_a"], ["M", "C"]),
        ca.Function("forward_dynamics", [m.X, m.dtheta_a, tau], [solve_symmetric3(m.M, tau - bias)],
                    ["X", "dtheta_a", "tau"], ["ddtheta_a"]),
        ca.Function("inverse_dynamics", [m.X, m.dtheta_a, ddtheta_a], [m.M @ ddtheta_a + bias],
                    ["X", "dtheta_a", "ddtheta_a"], ["tau"]),
        ca.Function("kinetic_energy", [m.X, m.dtheta_a], [0.5 * m.dtheta_a.T @ m.M @ m.dtheta_a],
                    ["X", "dtheta_a"], ["T"]),
    ]
    return {f.name(): f for f in fns}


def fk_functions(geom: Geometry, iterations: int = 6, terms: ModelTerms | None = None) -> dict[str, ca.Function]:
    """Newton forward kinematics as CasADi Functions (for embedded use).

    ``fk_step(theta_a, X) -> X_next`` is one Newton step
    ``X + J_X(X) wrap(theta_a - IK(X))``; ``fk(theta_a, X_guess) -> (X, residual)``
    runs ``iterations`` steps from a warm start and returns the final
    max |theta_a - IK(X)| in rad, so a caller can reject a non-converged pose.

    Examples
    --------
    Six Newton steps from home recover a pose from its joint angles:

    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc import kinematics
    >>> from ansmc.derive import fk_functions
    >>> geom = ansmc.Geometry.table_i()
    >>> f = fk_functions(geom)
    >>> sorted(f)
    ['fk', 'fk_step']
    >>> X = np.array([0.26, 0.15, 0.05])
    >>> X_fk, residual = f["fk"](kinematics.ik(geom, X)[0], geom.home)
    >>> bool(np.allclose(X_fk.full().ravel(), X, atol=1e-12)), float(residual) < 1e-12
    (True, True)
    """
    m = model_terms(geom) if terms is None else terms
    theta_a = ca.SX.sym("theta_a", 3)
    # Angle difference wrapped to (-pi, pi] without evaluating IK's atan2.
    c, s = ca.cos(theta_a), ca.sin(theta_a)
    diff = ca.vertcat(*[leanmath.atan2(s[i] * leg.ua_x - c[i] * leg.ua_y, c[i] * leg.ua_x + s[i] * leg.ua_y)
                        for i, leg in enumerate(m.legs)])
    step = ca.Function("fk_step", [theta_a, m.X], [m.X + m.J_X @ diff], ["theta_a", "X"], ["X_next"])
    residual = ca.Function("fk_residual", [theta_a, m.X], [ca.mmax(ca.fabs(diff))])
    X = ca.SX.sym("X_guess", 3)
    Xk = X
    for _ in range(iterations):
        Xk = step(theta_a, Xk)
    fk = ca.Function("fk", [theta_a, X], [Xk, residual(theta_a, Xk)], ["theta_a", "X_guess"], ["X", "residual"])
    return {"fk_step": step, "fk": fk}
