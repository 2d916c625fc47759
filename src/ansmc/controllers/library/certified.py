"""`ansmc_sigma`: the proposed controller with σ-modification and no dead zone (a certified variant),
in one file: its gains, its update laws and its registration.

The surface, the equivalent control and the network are those of `ansmc_itsm` (eqs. 9, 17, 18);
only the update laws change (Ioannou and Kokotović's σ-modification, see Ioannou and Sun,
*Robust Adaptive Control*, 1996, §8.5.2, and docs/certified_variant.md for the derivation):

    dK̂/dt = γ|s| − σ_K K̂          (eq. 19 without the dead zone, with leakage σ_K)
    dŴ/dt = σ(x)sᵀΦ − σ_W Ŵ       (eq. 20 with leakage σ_W)

With V of eq. (23) unchanged, V = V_s + V_W + V_K, the laws give

    V̇ ≤ −sᵀHs − σ_K (V_K − V_K*) − σ_W (V_W − V_W*),

V_K* = ½ζ_Nᵀγ⁻¹ζ_N and V_W* = ½tr(W*Φ⁻¹W*ᵀ): V̇ ≤ 0 outside the compact set
Ω = {sᵀHs + σ_K V_K + σ_W V_W ≤ σ_K V_K* + σ_W V_W*}, and V is ultimately bounded by
(σ_K V_K* + σ_W V_W*)/min(α_s, σ_K, σ_W). :func:`ansmc.analysis.certificate.check_certificate`
checks this claim along a run. The dead zone half width ``adapt.lam`` is not used.

Registered for use by name (``listed=False``): the Lyapunov map and the certificate study it
beside `ansmc_itsm`; the commands that run every controller side by side leave it out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import partial

import casadi as ca

from .. import surfaces
from ..gains import ITSMGains
from ..protocol import ControllerType
from ..rbf import weight_rate
from .paper import NEURAL_LYAPUNOV, neural_initial_state, neural_layout, sliding_law

__all__ = ["ANSMC_SIGMA", "CONTROLLERS", "SigmaGains", "update_rates"]


@dataclass(frozen=True)
class SigmaGains(ITSMGains):
    """Gains of `ansmc_sigma`: those of :class:`~ansmc.controllers.gains.ITSMGains` and two leakage rates.

    Parameters
    ----------
    sigma_K : float
        Leakage rate of K̂ in dK̂/dt = γ|s| − σ_K K̂, 1/s, positive. Default 1e-4 (a time constant
        of 10⁴ s: K̂ stays bounded by max(K̂(0), γ max|s| / σ_K), the tracking is that of `ansmc_itsm`;
        with a smaller σ the set Ω of the claim is smaller, see docs/certified_variant.md).
    sigma_W : float
        Leakage rate of Ŵ in dŴ/dt = σsᵀΦ − σ_W Ŵ, 1/s, positive. Default 1e-4.

    Examples
    --------
    >>> from ansmc.controllers import SigmaGains, controller_of
    >>> g = SigmaGains()
    >>> g.sigma_K, g.sigma_W, g.c, controller_of(g)
    (0.0001, 0.0001, (10.0, 10.0, 10.0), 'ansmc_sigma')
    >>> SigmaGains(sigma_K=0.0)
    Traceback (most recent call last):
    ...
    ValueError: SigmaGains.sigma_K must be positive and finite, got 0.0
    """

    sigma_K: float = 1e-4
    sigma_W: float = 1e-4

    def __post_init__(self) -> None:
        super().__post_init__()
        for name in ("sigma_K", "sigma_W"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not (
                    math.isfinite(value) and value > 0):
                raise ValueError(f"SigmaGains.{name} must be positive and finite, got {value!r}")
            object.__setattr__(self, name, float(value))


def update_rates(sig: ca.SX, s: ca.SX, W: ca.SX, K: ca.SX, gains: SigmaGains) -> tuple[ca.SX, ca.SX]:
    """dŴ/dt = σsᵀΦ − σ_W Ŵ and dK̂/dt = γ|s| − σ_K K̂ (no dead zone).

    Parameters
    ----------
    sig : casadi.SX, shape (L, 1)
        Activations σ(x).
    s : casadi.SX, shape (3, 1)
        Sliding variable, rad/s.
    W : casadi.SX, shape (L, 3)
        Ŵ, N m.
    K : casadi.SX, shape (3, 1)
        K̂, N m.
    gains : SigmaGains

    Returns
    -------
    W_dot : casadi.SX, shape (L, 3)
        N m/s.
    K_dot : casadi.SX, shape (3, 1)
        N m/s; K̂ ≥ 0 is kept by the leakage (forward Euler keeps it for h σ_K < 1).
    """
    W_dot = weight_rate(sig, s, gains.rbf) - gains.sigma_W * W
    K_dot = ca.DM(gains.adapt.gamma) * ca.fabs(s) - gains.sigma_K * K
    return W_dot, K_dot


ANSMC_SIGMA = ControllerType(
    name="ansmc_sigma", label="ANSMC-σ, certified variant", reference=None, color="#17becf", gains=SigmaGains,
    law=partial(sliding_law, surfaces.itsm, update_rates), layout=neural_layout,
    initial_state=neural_initial_state, lyapunov=NEURAL_LYAPUNOV, listed=False,
    description="the proposed controller with sigma-modification and no dead zone (certified variant)")

CONTROLLERS = (ANSMC_SIGMA,)
