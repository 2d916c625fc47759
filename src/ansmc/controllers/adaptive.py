"""Adaptive switching gain K̂ shared by both neural controllers (eq. 19)."""

from __future__ import annotations

import casadi as ca

from .gains import AdaptParams


def gain_rate(s: ca.SX, params: AdaptParams) -> ca.SX:
    """Dead-zone adaptation K̂̇_i = γ_i|s_i| if |s_i| > λ_i else 0.

    Parameters
    ----------
    s : casadi.SX, shape (3, 1)
        Sliding variable (rad/s).
    params : AdaptParams
        Rates γ (N m/rad) and dead-zone half widths λ (rad/s).

    Returns
    -------
    casadi.SX, shape (3, 1)
        K̂̇ (N m/s); exactly 0 inside the dead zone.
    """
    abs_s = ca.fabs(s)
    return ca.if_else(abs_s > ca.vertcat(*params.lam), ca.vertcat(*params.gamma) * abs_s, 0.0)
