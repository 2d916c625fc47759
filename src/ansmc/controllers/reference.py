"""Plain NumPy implementation of the three control laws, straight from conventions §6.

Loops over joints on purpose: this is the reference the CasADi laws are tested
against term by term, and the controller of the NumPy reference loop
(:mod:`ansmc.sim.reference`). It shares no code with :mod:`ansmc.controllers.laws`.
"""

from __future__ import annotations

import math

import numpy as np

from .gains import AdaptParams, RBFParams

__all__ = ["ref_sigma", "ref_neural", "ref_law"]


def ref_sigma(x, p: RBFParams):
    out = np.empty(len(p.centers))
    for j, z in enumerate(p.centers):
        out[j] = math.exp(-sum((x[k] - z) ** 2 for k in range(6)) / p.width**2)
    return out


def ref_neural(e, de, s, W, p: RBFParams, a: AdaptParams):
    """f̂ = Ŵᵀσ, Ŵ̇ = σ sᵀ Φ, K̂̇ with dead zone."""
    sig = ref_sigma(np.concatenate([e, de]), p)
    L = len(sig)
    f_hat = np.array([sum(W[j, k] * sig[j] for j in range(L)) for k in range(3)])
    W_dot = np.array([[sig[j] * s[k] * p.Phi[k] for k in range(3)] for j in range(L)])
    K_dot = np.array([a.gamma[i] * abs(s[i]) if abs(s[i]) > a.lam[i] else 0.0 for i in range(3)])
    return f_hat, W_dot, K_dot


def ref_law(name, g, xc, thd, dthd, ddthd, tha, dtha, M, C):
    """Return (tau, dxc, s, f_hat) as NumPy arrays."""
    e, de = thd - tha, dthd - dtha
    c, H = np.array(g.c), np.array(g.H)
    if name == "smc":
        s = de + c * e
        tau = M @ (ddthd + c * de) + C @ (dthd + c * e) + np.array(g.kappa) * np.sign(s) + H * s
        return tau, np.zeros(0), s, np.zeros(3)

    L = len(g.rbf.centers)
    integ, W, K = xc[:3], xc[3 : 3 + 3 * L].reshape((L, 3), order="F"), xc[3 + 3 * L :]
    beta = np.array(g.beta)
    if name == "ansmc_pid":
        s = de + c * e + beta * integ
        tau_eq = M @ (ddthd + c * de + beta * e) + C @ (dthd + c * e + beta * integ)
        integ_dot = e
    else:
        s, A, B, integ_dot = (np.zeros(3) for _ in range(4))
        for i in range(3):
            m = g.p if abs(e[i]) > 1 else g.q
            n = g.l if abs(e[i]) > 1 else g.r
            term_m = abs(e[i]) ** m * np.sign(e[i])
            term_n = abs(e[i]) ** n * np.sign(e[i])
            s[i] = de[i] + c[i] * term_m + beta[i] * integ[i]
            A[i] = dthd[i] + c[i] * term_m + beta[i] * integ[i]
            B[i] = m * c[i] * max(abs(e[i]), g.eps) ** (m - 1) * de[i] + beta[i] * term_n
            integ_dot[i] = term_n
        tau_eq = M @ (ddthd + B) + C @ A
    f_hat, W_dot, K_dot = ref_neural(e, de, s, W, g.rbf, g.adapt)
    tau = tau_eq + f_hat + K * np.sign(s) + H * s
    dxc = np.concatenate([integ_dot, W_dot.ravel(order="F"), K_dot])
    return tau, dxc, s, f_hat
