"""The true plant of the paper's scenario (conventions §5, eqs. 1, 31, 32).

``M theta_dd + C theta_d + F_a + rho(t) = tau``, where M and C are the exact
rigid model, ``F_a`` the joint friction and ``rho`` the external
disturbance. The controllers see ``M_hat = (1 - delta) M``,
``C_hat = (1 - delta) C`` with ``delta`` the model error. Each effect can be
switched off or scaled. The expressions are CasADi SX, for the simulation and
for code generation alike.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import casadi as ca

from ansmc.sim.harmonics import Harmonics

__all__ = ["PlantOptions", "friction_expr", "disturbance_expr"]


@dataclass(frozen=True)
class PlantOptions:
    """Uncertainties of the true plant.

    Attributes
    ----------
    model_error : float
        delta: the controllers use ``(1 - delta) M`` and ``(1 - delta) C``
        (paper: Delta M = 0.1 M, Delta C = 0.1 C).
    friction : bool
        Joint friction ``F_a = viscous * dtheta + coulomb * sgn(dtheta)`` (eq. 31) on or off.
    friction_scale : float
        Multiplies both friction coefficients.
    viscous, coulomb : tuple of 3 float
        N m s/rad and N m (paper: 2 and 0.01 on every joint).
    disturbance : bool
        External torque (eq. 32) on or off.
    disturbance_scale : float
        Multiplies its amplitudes.
    disturbance_onset : float
        s; the disturbance acts for ``t >= onset`` (paper: 8 s).

    Examples
    --------
    >>> from ansmc.sim import PlantOptions
    >>> PlantOptions()
    PlantOptions(model_error=0.1, friction=True, friction_scale=1.0, viscous=(2.0, 2.0, 2.0), coulomb=(0.01, 0.01, 0.01), disturbance=True, disturbance_scale=1.0, disturbance_onset=8.0)
    """

    model_error: float = 0.1
    friction: bool = True
    friction_scale: float = 1.0
    viscous: tuple[float, float, float] = (2.0, 2.0, 2.0)
    coulomb: tuple[float, float, float] = (0.01, 0.01, 0.01)
    disturbance: bool = True
    disturbance_scale: float = 1.0
    disturbance_onset: float = 8.0

    def __post_init__(self) -> None:
        for name in ("model_error", "friction_scale", "disturbance_scale", "disturbance_onset"):
            value = getattr(self, name)
            if not math.isfinite(value) or value < 0:
                raise ValueError(f"PlantOptions.{name} must be finite and non-negative, got {value}")
        if self.model_error >= 1:
            raise ValueError(f"PlantOptions.model_error must be < 1 (M_hat = (1 - delta) M), got {self.model_error}")
        for name in ("viscous", "coulomb"):
            value = getattr(self, name)
            if len(value) != 3 or not all(math.isfinite(v) and v >= 0 for v in value):
                raise ValueError(f"PlantOptions.{name} must be 3 finite non-negative values, got {value}")


def friction_expr(options: PlantOptions, dtheta_a: Any, scale: Any = None) -> Any:
    """Joint friction torque (3,), N m, with sgn(0) = 0.

    ``scale`` (a number or an SX symbol) replaces ``options.friction_scale``.
    """
    if not options.friction:
        return ca.DM.zeros(3)
    k = options.friction_scale if scale is None else scale
    return ca.vertcat(*[k * (options.viscous[i] * dtheta_a[i] + options.coulomb[i] * ca.sign(dtheta_a[i]))
                        for i in range(3)])


def disturbance_expr(options: PlantOptions, t: Any, harmonics: Harmonics | None = None,
                     scale: Any = None, onset: Any = None) -> Any:
    """External disturbance torque (3,), N m: eq. (32) for t >= onset, else 0.

    With ``harmonics``, ``cos(t/2)`` and ``sin(t/2)`` are its symbols. ``scale``
    and ``onset`` (numbers or SX symbols) replace the options' values.
    """
    if not options.disturbance:
        return ca.DM.zeros(3)
    k = options.disturbance_scale if scale is None else scale
    onset = options.disturbance_onset if onset is None else onset
    # sin t, sin 1.5t, sin 2t from one sine-cosine pair of t/2 (angle sums): one math
    # call instead of three in the generated code.
    c, s = harmonics.cos_sin(0.5) if harmonics is not None else (ca.cos(0.5 * t), ca.sin(0.5 * t))
    sin_t, cos_t = 2.0 * s * c, c * c - s * s
    rho = ca.vertcat(0.4 * (2.0 * sin_t * cos_t), 0.5 * (sin_t * c + cos_t * s), -0.4 * sin_t)
    return ca.if_else(t >= onset, k * rho, ca.DM.zeros(3))
