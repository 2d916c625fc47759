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
so ``dM/dt - 2C`` is skew-symmetric. Time derivatives ``dJ_X``, ``dg_i`` come
from forward-mode AD along ``dX``.

The configuration argument of every function is the platform pose ``X``: the
IK is closed form, so functions of X need no iteration; :func:`fk_functions`
provides the Newton FK that maps measured joint angles to X.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from ansmc.geometry import Geometry
from ansmc.kinematics import Leg, leg_angles, leg_ik, leg_rates

__all__ = ["ModelTerms", "model_terms", "model_functions", "fk_functions", "time_derivative"]


@dataclass(frozen=True)
class ModelTerms:
    """SX expressions of the reduced model at symbolic (X, dtheta_a).

    Attributes: ``X`` (3), ``dtheta_a`` (3) symbols; ``theta_a``, ``theta_p`` (3);
    ``J_X`` (3, 3) with ``dX = J_X dtheta_a``; ``M`` (3, 3), kg m^2; ``C`` (3, 3),
    kg m^2/s; ``legs``: closed-form IK of each leg.
    """

    X: ca.SX
    dtheta_a: ca.SX
    theta_a: ca.SX
    theta_p: ca.SX
    J_X: ca.SX
    M: ca.SX
    C: ca.SX
    legs: tuple[Leg, ...]


def time_derivative(expr: ca.SX, X: ca.SX, dX: ca.SX) -> ca.SX:
    """Time derivative of an expression of X along dX (forward-mode AD)."""
    return ca.reshape(ca.jtimes(ca.vec(expr), X, dX), expr.shape[0], expr.shape[1])


def model_terms(geom: Geometry) -> ModelTerms:
    """Build the SX expressions of the reduced model for one geometry."""
    act, pas, plat = geom.active_link, geom.passive_link, geom.platform
    X = ca.SX.sym("X", 3)
    dtheta_a = ca.SX.sym("dtheta_a", 3)
    cos_phi, sin_phi = ca.cos(X[2]), ca.sin(X[2])
    legs = tuple(leg_ik(ca, geom, i, X[0], X[1], cos_phi, sin_phi) for i in range(3))

    # Velocity map A dtheta_a = B dX (A diagonal)
    A = ca.diag(ca.vertcat(*[act.length * leg.sin_p for leg in legs]))
    B = ca.vertcat(*[ca.horzcat(leg.up_x, leg.up_y, leg.rx * leg.up_y - leg.ry * leg.up_x) for leg in legs])
    J_X = ca.solve(B, A)
    dX = J_X @ dtheta_a

    # Platform: M_P = diag(m, m, I) in X coordinates, constant
    M_P = ca.diag(ca.DM([plat.mass, plat.mass, plat.inertia]))
    M = J_X.T @ M_P @ J_X
    C = J_X.T @ M_P @ time_derivative(J_X, X, dX)

    # Legs in (theta_a_i, psi_i): the active link turns about A_i, the passive
    # link is the second link of a 2R arm.
    m_a_eff = act.inertia + act.mass * act.com ** 2 + pas.mass * act.length ** 2
    m_p_eff = pas.inertia + pas.mass * pas.com ** 2
    coupling = pas.mass * act.length * pas.com
    for i, leg in enumerate(legs):
        u_a_dC = ca.horzcat(leg.ua_x, leg.ua_y, leg.rx * leg.ua_y - leg.ry * leg.ua_x)
        g = -(u_a_dC @ J_X) / (pas.length * leg.sin_p)
        e_i = ca.DM.zeros(1, 3)
        e_i[i] = 1.0
        G = ca.vertcat(e_i, g)
        dG = ca.vertcat(ca.DM.zeros(1, 3), time_derivative(g, X, dX))
        M_leg = ca.vertcat(ca.horzcat(m_a_eff, coupling * leg.cos_p),
                           ca.horzcat(coupling * leg.cos_p, m_p_eff))
        dtheta_ai, dpsi = leg_rates(geom, leg, dX[0], dX[1], dX[2])
        h = coupling * leg.sin_p
        C_leg = ca.vertcat(ca.horzcat(0, -h * dpsi), ca.horzcat(h * dtheta_ai, 0))
        M += G.T @ M_leg @ G
        C += G.T @ (M_leg @ dG + C_leg @ G)

    angles = [leg_angles(ca, leg) for leg in legs]
    theta_a = ca.vertcat(*[a[0] for a in angles])
    theta_p = ca.vertcat(*[a[1] for a in angles])
    return ModelTerms(X, dtheta_a, theta_a, theta_p, J_X, M, C, legs)


def model_functions(geom: Geometry, terms: ModelTerms | None = None) -> dict[str, ca.Function]:
    """The model as named CasADi Functions.

    ``ik(X) -> (theta_a, theta_p)``; ``velocity_map(X, dtheta_a) -> dX``;
    ``mass_matrix(X) -> M``; ``coriolis_matrix(X, dtheta_a) -> C``;
    ``forward_dynamics(X, dtheta_a, tau) -> ddtheta_a``;
    ``inverse_dynamics(X, dtheta_a, ddtheta_a) -> tau``;
    ``kinetic_energy(X, dtheta_a) -> T``.
    """
    m = model_terms(geom) if terms is None else terms
    tau = ca.SX.sym("tau", 3)
    ddtheta_a = ca.SX.sym("ddtheta_a", 3)
    bias = m.C @ m.dtheta_a
    fns = [
        ca.Function("ik", [m.X], [m.theta_a, m.theta_p], ["X"], ["theta_a", "theta_p"]),
        ca.Function("velocity_map", [m.X, m.dtheta_a], [m.J_X @ m.dtheta_a], ["X", "dtheta_a"], ["dX"]),
        ca.Function("mass_matrix", [m.X], [m.M], ["X"], ["M"]),
        ca.Function("coriolis_matrix", [m.X, m.dtheta_a], [m.C], ["X", "dtheta_a"], ["C"]),
        ca.Function("forward_dynamics", [m.X, m.dtheta_a, tau], [ca.solve(m.M, tau - bias)],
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
    """
    m = model_terms(geom) if terms is None else terms
    theta_a = ca.SX.sym("theta_a", 3)
    # Angle difference wrapped to (-pi, pi] without evaluating IK's atan2.
    c, s = ca.cos(theta_a), ca.sin(theta_a)
    diff = ca.vertcat(*[ca.atan2(s[i] * leg.ua_x - c[i] * leg.ua_y, c[i] * leg.ua_x + s[i] * leg.ua_y)
                        for i, leg in enumerate(m.legs)])
    step = ca.Function("fk_step", [theta_a, m.X], [m.X + m.J_X @ diff], ["theta_a", "X"], ["X_next"])
    residual = ca.Function("fk_residual", [theta_a, m.X], [ca.mmax(ca.fabs(diff))])
    X = ca.SX.sym("X_guess", 3)
    Xk = X
    for _ in range(iterations):
        Xk = step(theta_a, Xk)
    fk = ca.Function("fk", [theta_a, X], [Xk, residual(theta_a, Xk)], ["theta_a", "X_guess"], ["X", "residual"])
    return {"fk_step": step, "fk": fk}
