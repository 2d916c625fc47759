"""A toy controller defined outside ``src/``: the acceptance test of the plugin protocol.

PID on the joint error with model feed-forward of the reference (not a controller anyone
should use): tau = M_hat θ̈d + C_hat θ̇d + kp e + ki ∫e dt + kd ė, state xc = ∫e dt (3).
Loaded with ``ansmc --controller-file tests/plugins/toy_controller.py ...`` or
:func:`ansmc.controllers.load_file`; it defines ``CONTROLLERS`` and nothing else is needed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca

from ansmc.controllers import ControllerType


@dataclass(frozen=True)
class ToyGains:
    """kp (N m/rad), ki (N m/(rad s)), kd (N m s/rad): one value for the three joints."""

    kp: float = 40.0
    ki: float = 10.0
    kd: float = 8.0

    def __post_init__(self) -> None:
        for name in ("kp", "ki", "kd"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not (math.isfinite(value) and value > 0):
                raise ValueError(f"ToyGains.{name} must be positive and finite, got {value!r}")
            object.__setattr__(self, name, float(value))


def _layout(gains: ToyGains) -> dict[str, slice]:
    return {"integral": slice(0, 3)}


def _law(gains, layout, xc, theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a, M_hat_times, C_hat_times):
    e, de = theta_d - theta_a, dtheta_d - dtheta_a
    z = xc[layout["integral"]]
    tau = M_hat_times(ddtheta_d) + C_hat_times(dtheta_d) + gains.kp * e + gains.ki * z + gains.kd * de
    s = de + (gains.kp / gains.kd) * e
    return tau, e, s, ca.SX.zeros(3, 1)


CONTROLLERS = (ControllerType(name="toy", label="toy PID", reference=None, color="#7f7f7f", gains=ToyGains,
                              law=_law, layout=_layout,
                              description="a PID with reference feed-forward, defined outside src/ (a test)"),)
