"""Computed-torque control `computed_torque` (CTC): feedback linearisation with PD on e.

Not in the paper: the model-based reference every robot-control comparison uses::

    τ = M̂ v + Ĉ θ̇a + F̂v w + F̂c sgn(w),     v = θ̈d + Kd ė + Kp e,    e = θd − θa,
    w = θ̇a + (T/2) v

With the exact model (M̂ = M, Ĉ = C, F̂ the plant's friction, no disturbance) the error
dynamics are linear and decoupled, ë + Kd ė + Kp e = 0 per joint; what remains of the lumped
uncertainty f (eq. 2) drives them as M̂⁻¹ f. The inertial model enters only as the products
M̂ a and Ĉ b (:data:`~ansmc.controllers.protocol.Product`), so the law runs on whatever model
the closed loop hands it (the scenario's (1 − δ) M, or an identified one).

**The friction model** is part of the gains: per joint the viscous F̂v (N m s/rad) and Coulomb
F̂c (N m) coefficients of eq. (31), for instance those ``ansmc identify`` writes to
``identification.json``. The default is no friction model at all (F̂v = F̂c = 0: the law above
without its friction terms, and the generated C without them), so that on the paper's
scenario the friction stays part of the uncertainty every controller faces, as in Table III.

**The hold T** (s) is the zero-order hold the law is sampled with. A drive holds τ from one
sample to the next while the velocity, and with it the friction to cancel, keeps changing at
the commanded acceleration v: over the hold the mean velocity is θ̇a + (T/2) v, which is the
velocity w the friction model is evaluated at. Evaluated at θ̇a instead (T = 0, the continuous
law and the default), F̂v (T/2) v stays uncompensated: at T = 1 ms and the eq. (31)
F̂v = 2 N m s/rad that is 1e-3 kg m² of missing inertia per joint, about 2 % of the paper's
active-link inertia about A_i, enough to hide the inertial model's errors.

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

from ..gains import SMCGains, Triple, non_negative, non_negative_per_joint, positive_per_joint
from ..protocol import ControllerType, Product

__all__ = ["BANDWIDTH", "COMPUTED_TORQUE", "CONTROLLERS", "ComputedTorqueGains"]

#: The bandwidth of the rule, rad/s: the paper's SMC surface slope c (Table II), 10.
BANDWIDTH = SMCGains().c[0]


@dataclass(frozen=True)
class ComputedTorqueGains:
    """Gains of `computed_torque`: per-joint PD on the error after feedback linearisation, and
    the friction model it cancels.

    Parameters
    ----------
    kp : tuple of 3 floats
        Kp, s⁻²; default c² = 100 (double pole at −c, c = 10 rad/s).
    kd : tuple of 3 floats
        Kd, s⁻¹; default 2c = 20.
    viscous : tuple of 3 floats
        F̂v, the viscous friction of each active joint in the model, N m s/rad, ≥ 0; default 0
        (no friction model; eq. 31 has 2).
    coulomb : tuple of 3 floats
        F̂c, the Coulomb friction of each active joint in the model, N m, ≥ 0; default 0
        (eq. 31 has 0.01).
    hold : float
        T, the zero-order hold the law is sampled with, s, ≥ 0: the friction model is evaluated
        at the mean velocity over the hold, θ̇a + (T/2) v. Default 0 (the continuous law); set
        it to the sample time h in a sampled loop. Without a friction model it has no effect.

    Examples
    --------
    The friction of the paper's plant (eq. 31), compensated in a loop sampled at 1 kHz:

    >>> from ansmc.controllers.library.computed_torque import ComputedTorqueGains
    >>> ComputedTorqueGains(viscous=2.0, coulomb=0.01, hold=1e-3).viscous
    (2.0, 2.0, 2.0)
    """

    kp: Triple = (BANDWIDTH ** 2,) * 3
    kd: Triple = (2.0 * BANDWIDTH,) * 3
    viscous: Triple = (0.0,) * 3
    coulomb: Triple = (0.0,) * 3
    hold: float = 0.0

    def __post_init__(self) -> None:
        positive_per_joint(self, "kp", "kd")
        non_negative_per_joint(self, "viscous", "coulomb")
        non_negative(self, "hold")


def _law(gains: ComputedTorqueGains, layout: Mapping[str, slice], xc: ca.SX, theta_d: ca.SX, dtheta_d: ca.SX,
         ddtheta_d: ca.SX, theta_a: ca.SX, dtheta_a: ca.SX, M_hat_times: Product,
         C_hat_times: Product) -> tuple[ca.SX, ca.SX, ca.SX, ca.SX]:
    """``(tau, dxc, s, f_hat)``: τ = M̂ v + Ĉ θ̇a + F̂v w + F̂c sgn(w); no state, f̂ = 0."""
    del layout, xc                              # no controller state
    e, de = theta_d - theta_a, dtheta_d - dtheta_a
    kp, kd = ca.vertcat(*gains.kp), ca.vertcat(*gains.kd)
    v = ddtheta_d + kd * de + kp * e
    tau = M_hat_times(v) + C_hat_times(dtheta_a)
    # The friction term is left out only when the friction gains are numbers all 0 (no friction
    # model: the default, and its compiled-in C has no such term); run-time gains (SX symbols of
    # the firmware component) or non-zero numbers keep it.
    friction = (*gains.viscous, *gains.coulomb)
    if not all(isinstance(g, (int, float)) and g == 0.0 for g in friction):
        w = dtheta_a + 0.5 * gains.hold * v
        tau = tau + ca.vertcat(*gains.viscous) * w + ca.vertcat(*gains.coulomb) * ca.sign(w)
    s = de + 0.5 * kd * e
    return tau, ca.SX(0, 1), s, ca.SX.zeros(3, 1)


COMPUTED_TORQUE = ControllerType(
    name="computed_torque", label="CTC", reference=None, color="#9467bd", gains=ComputedTorqueGains, law=_law,
    description="computed-torque control, feedback linearisation with PD on e (not in the paper)",
    tunable={"kp": "proportional gain Kp of v = ddtheta_d + Kd de + Kp e, 1/s^2",
             "kd": "derivative gain Kd of v, 1/s",
             "viscous": "viscous friction Fv of the friction model, N m s/rad, >= 0",
             "coulomb": "Coulomb friction Fc of the friction model, N m, >= 0"})

CONTROLLERS = (COMPUTED_TORQUE,)
