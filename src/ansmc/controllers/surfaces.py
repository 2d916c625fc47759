"""Sliding surfaces of the three controllers (eqs. 6, 8, 9).

Every surface has the form s = ė + ρ(e, z), where z is the controller's integral state (absent
for `smc`). A surface returns ρ, its time derivative ρ̇ (the term B of eq. 12, with the
switching exponents held piecewise constant), and ż. The control laws are then all

    τ = M̂(θ̈d + ρ̇) + Ĉ(θ̇d + ρ) + f̂ + diag(k)·sgn(s) + H·s,

since θ̇d + ρ = θ̇a + s is the paper's A (eq. 11) and θ̈d + ρ̇ = θ̈a + ṡ.
"""

from __future__ import annotations

from typing import NamedTuple

import casadi as ca

from .gains import ITSMGains, PIDGains, SMCGains


class Surface(NamedTuple):
    """Sliding-surface terms, all casadi.SX column vectors.

    Attributes
    ----------
    rho : shape (3, 1)
        ρ = s − ė (rad/s).
    rho_dot : shape (3, 1)
        ρ̇ = ṡ − ë (rad/s²).
    z_dot : shape (n_z, 1)
        Rate of the integral state z (n_z = 0 for `smc`, else 3).
    """

    rho: ca.SX
    rho_dot: ca.SX
    z_dot: ca.SX


def linear(e: ca.SX, de: ca.SX, gains: SMCGains) -> Surface:
    """Linear surface s = ė + c·e (eq. 6); no integral state.

    Parameters
    ----------
    e, de : casadi.SX, shape (3, 1)
        Position error (rad) and velocity error (rad/s).
    gains : SMCGains
        Provides c (1/s).
    """
    c = ca.vertcat(*gains.c)
    return Surface(rho=c * e, rho_dot=c * de, z_dot=ca.SX(0, 1))


def pid(e: ca.SX, de: ca.SX, z: ca.SX, gains: PIDGains) -> Surface:
    """PID surface s = ė + c·e + β·z, z = ∫e dt (eq. 8).

    Parameters
    ----------
    e, de : casadi.SX, shape (3, 1)
        Position error (rad) and velocity error (rad/s).
    z : casadi.SX, shape (3, 1)
        Integral ∫e dt (rad s).
    gains : PIDGains
        Provides c (1/s) and β (1/s²).
    """
    c, beta = ca.vertcat(*gains.c), ca.vertcat(*gains.beta)
    return Surface(rho=c * e + beta * z, rho_dot=c * de + beta * e, z_dot=e)


def itsm(e: ca.SX, de: ca.SX, z: ca.SX, gains: ITSMGains) -> Surface:
    """Integral terminal surface s_i = ė_i + c_i|e_i|^m_i sgn(e_i) + β_i z_i (eq. 9).

    z_i = ∫|e_i|^n_i sgn(e_i) dt, with m_i = p if |e_i| > 1 else q and n_i = l if |e_i| > 1
    else r. ρ̇_i = m_i c_i max(|e_i|, ε)^(m_i−1) ė_i + β_i|e_i|^n_i sgn(e_i) (the paper's B_i,
    regularised at e_i = 0 where m_i − 1 < 0). |e_i|^m_i is exactly 0 at e_i = 0.

    Parameters
    ----------
    e, de : casadi.SX, shape (3, 1)
        Position error (rad) and velocity error (rad/s).
    z : casadi.SX, shape (3, 1)
        Integral state (rad^n s).
    gains : ITSMGains
        Provides c, β, p, q, l, r and ε.
    """
    c, beta = ca.vertcat(*gains.c), ca.vertcat(*gains.beta)
    abs_e, sgn_e = ca.fabs(e), ca.sign(e)
    large = abs_e > 1.0
    m = ca.if_else(large, gains.p, gains.q)
    n = ca.if_else(large, gains.l, gains.r)
    # |e|^k as exp(k log|e|): one log shared by both powers, and log + exp cost
    # less than pow in the generated code. At e = 0 the log is taken of 1, not 0
    # (log 0 raises the divide-by-zero flag): the power is then 1, and sgn(0) = 0
    # makes both terms exactly 0, as |0|^k sgn(0) is.
    log_e = ca.log(ca.if_else(abs_e > 0.0, abs_e, 1.0))
    pow_m = ca.exp(m * log_e)
    term_m = pow_m * sgn_e
    term_n = ca.exp(n * log_e) * sgn_e
    # max(|e|, eps)^(m-1) without a second pow: |e|^m / |e| above eps; below it
    # m = q (eps < 1), so the value is the constant eps^(q-1). The divisor is
    # max(|e|, eps), which is |e| where the quotient is used: the branch not
    # taken divides by eps, not by 0 (no divide-by-zero or invalid flag at e = 0).
    floor = gains.eps ** (gains.q - 1.0)
    slope = m * c * ca.if_else(abs_e > gains.eps, pow_m / ca.fmax(abs_e, gains.eps), floor * ca.DM.ones(abs_e.shape))
    return Surface(rho=c * term_m + beta * z, rho_dot=slope * de + beta * term_n, z_dot=term_n)
