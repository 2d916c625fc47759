"""Computed-torque control `computed_torque` (CTC): feedback linearisation with PD on e.

Not in the paper: the model-based reference every robot-control comparison uses::

    τ = M̂ (θ̈d + Kd ė + Kp e) + Ĉ θ̇a,        e = θd − θa

With the exact model (M̂ = M, Ĉ = C, no friction, no disturbance) the error dynamics are linear
and decoupled, ë + Kd ė + Kp e = 0 per joint; what remains of the lumped uncertainty f
(eq. 2) drives them as M̂⁻¹ f. The model enters only as the products M̂ a and Ĉ b
(:data:`~ansmc.controllers.protocol.Product`), so the law runs on whatever model the closed
loop hands it (the scenario's (1 − δ) M, or an identified one).

**Gains by rule, not tuned.** The error dynamics get a double pole at −c, c = 10 rad/s, the
bandwidth of the paper's SMC on its sliding surface (s = ė + c e = 0 gives ė = −c e with the
Table II c = 10): Kp = c² = 100 s⁻², Kd = 2c = 20 s⁻¹ (critically damped). No state, no
switching term; ``s`` is logged as ė + (Kd/2) e (the SMC's surface at that bandwidth, for
comparison only) and f̂ = 0. The Lyapunov monitor of eqs. 23-27 does not apply.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import casadi as ca

from ..gains import SMCGains, Triple, positive_per_joint
from ..protocol import ControllerType, Product

__all__ = ["BANDWIDTH", "COMPUTED_TORQUE", "CONTROLLERS", "ComputedTorqueGains"]

#: The bandwidth of the rule, rad/s: the paper's SMC surface slope c (Table II), 10.
BANDWIDTH = SMCGains().c[0]


@dataclass(frozen=True)
class ComputedTorqueGains:
    """Gains of `computed_torque`: per-joint PD on the error after feedback linearisation.

    Parameters
    ----------
    kp : tuple of 3 floats
        Kp, s⁻²; default c² = 100 (double pole at −c, c = 10 rad/s).
    kd : tuple of 3 floats
        Kd, s⁻¹; default 2c = 20.
    """

    kp: Triple = (BANDWIDTH ** 2,) * 3
    kd: Triple = (2.0 * BANDWIDTH,) * 3

    def __post_init__(self) -> None:
        positive_per_joint(self, "kp", "kd")


def _law(gains: ComputedTorqueGains, layout: Mapping[str, slice], xc: ca.SX, theta_d: ca.SX, dtheta_d: ca.SX,
         ddtheta_d: ca.SX, theta_a: ca.SX, dtheta_a: ca.SX, M_hat_times: Product,
         C_hat_times: Product) -> tuple[ca.SX, ca.SX, ca.SX, ca.SX]:
    """``(tau, dxc, s, f_hat)``: τ = M̂(θ̈d + Kd ė + Kp e) + Ĉ θ̇a; no state, f̂ = 0."""
    del layout, xc                              # no controller state
    e, de = theta_d - theta_a, dtheta_d - dtheta_a
    kp, kd = ca.DM(gains.kp), ca.DM(gains.kd)
    tau = M_hat_times(ddtheta_d + kd * de + kp * e) + C_hat_times(dtheta_a)
    s = de + 0.5 * kd * e
    return tau, ca.SX(0, 1), s, ca.SX.zeros(3, 1)


COMPUTED_TORQUE = ControllerType(
    name="computed_torque", label="CTC", reference=None, color="#9467bd", gains=ComputedTorqueGains, law=_law,
    description="computed-torque control, feedback linearisation with PD on e (not in the paper)")

CONTROLLERS = (COMPUTED_TORQUE,)
