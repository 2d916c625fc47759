"""Super-twisting sliding mode control `super_twisting` (STA): continuous second-order SMC.

Not in the paper: the standard answer to chattering. The paper's SMC (eq. 7) with its
discontinuous switching term κ sgn(s) replaced by the super-twisting algorithm (Levant), whose
torque is continuous (the discontinuity is integrated)::

    τ = M̂(θ̈d + c ė) + Ĉ(θ̇d + c e) + H s + k1 |s|^½ sgn(s) + v,    v̇ = k2 sgn(s),
    s = ė + c e,   e = θd − θa,   state xc = v (3, N m).

**Gains by rule, not tuned.** Everything the SMC has keeps its Table II value (c = 10 rad/s,
the same surface and bandwidth; H = 5 N m s/rad). The super-twisting gains follow Levant's
rule k1 = 1.5 √L, k2 = 1.1 L (A. Levant, *Int. J. Control* 58 (1993) and *Automatica* 34
(1998)) for a perturbation whose rate is bounded by L, taken as the SMC's own bound on the
uncertainty, κ = 0.9 N m, changing at the surface's bandwidth c: L = κ c = 9 N m/s, so
k1 = 4.5 N m (rad/s)^-½ and k2 = 9.9 N m/s. v(0) = 0. The Lyapunov monitor of eqs. 23-27
does not apply (the algorithm's Lyapunov function is not the paper's V).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import casadi as ca

from ..gains import SMCGains, Triple, positive_per_joint
from ..protocol import ControllerType, Product

__all__ = ["CONTROLLERS", "SUPER_TWISTING", "SuperTwistingGains"]

#: The rule's inputs: the paper's SMC (Table II): surface slope c (rad/s), switching gain κ (N m), H.
_SMC = SMCGains()
#: L = κ c, the bound on the rate of the perturbation, N m/s.
_L = _SMC.kappa[0] * _SMC.c[0]


@dataclass(frozen=True)
class SuperTwistingGains:
    """Gains of `super_twisting` (per joint).

    Parameters
    ----------
    c : tuple of 3 floats
        Surface slope in s = ė + c e, 1/s; default 10 (the SMC's).
    H : tuple of 3 floats
        Linear reaching gain, N m s/rad; default 5 (the SMC's).
    k1 : tuple of 3 floats
        Gain of |s|^½ sgn(s), N m (rad/s)^-½; default 1.5 √L = 4.5.
    k2 : tuple of 3 floats
        Rate of v, v̇ = k2 sgn(s), N m/s; default 1.1 L = 9.9.
    """

    c: Triple = _SMC.c
    H: Triple = _SMC.H
    k1: Triple = (1.5 * math.sqrt(_L),) * 3
    k2: Triple = (1.1 * _L,) * 3

    def __post_init__(self) -> None:
        positive_per_joint(self, "c", "H", "k1", "k2")


def _layout(gains: SuperTwistingGains) -> dict[str, slice]:
    """``v``: the integral term of the algorithm (3, N m)."""
    return {"v": slice(0, 3)}


def _law(gains: SuperTwistingGains, layout: Mapping[str, slice], xc: ca.SX, theta_d: ca.SX, dtheta_d: ca.SX,
         ddtheta_d: ca.SX, theta_a: ca.SX, dtheta_a: ca.SX, M_hat_times: Product,
         C_hat_times: Product) -> tuple[ca.SX, ca.SX, ca.SX, ca.SX]:
    """``(tau, dxc, s, f_hat)`` of the super-twisting law; f̂ = 0."""
    e, de = theta_d - theta_a, dtheta_d - dtheta_a
    c = ca.vertcat(*gains.c)
    v = xc[layout["v"]]
    s = de + c * e
    sgn = ca.sign(s)
    tau = (M_hat_times(ddtheta_d + c * de) + C_hat_times(dtheta_d + c * e) + ca.vertcat(*gains.H) * s
           + ca.vertcat(*gains.k1) * ca.sqrt(ca.fabs(s)) * sgn + v)
    return tau, ca.vertcat(*gains.k2) * sgn, s, ca.SX.zeros(3, 1)


SUPER_TWISTING = ControllerType(
    name="super_twisting", label="STA", reference=None, color="#ff7f0e", gains=SuperTwistingGains, law=_law,
    layout=_layout, description="super-twisting sliding mode control, continuous second order (not in the paper)",
    tunable={"c": "surface slope c of s = de + c e, 1/s",
             "H": "linear reaching gain H of H s, N m s/rad",
             "k1": "gain k1 of k1 |s|^(1/2) sgn(s), N m (rad/s)^(-1/2)",
             "k2": "rate k2 of the integral term, dv/dt = k2 sgn(s), N m/s"})

CONTROLLERS = (SUPER_TWISTING,)
