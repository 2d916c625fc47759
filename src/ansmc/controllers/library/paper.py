"""The paper's three controllers: `smc` (eq. 7), `ansmc_pid` (method [20], eq. 29) and the
proposed `ansmc_itsm` (eqs. 9, 18-20), gains of Table II (conventions §6).

All three are sliding-mode laws on a surface s = ė + ρ(e, z) (:mod:`ansmc.controllers.surfaces`)::

    τ = M̂(θ̈d + ρ̇) + Ĉ(θ̇d + ρ) + f̂ + diag(k)·sgn(s) + H·s

with f̂ = 0 and k = κ for `smc`, and for the neural ones f̂ = Ŵᵀσ([e; ė]) (eq. 17) and
k = K̂, both adapted (eqs. 19-20): state xc = [z (3); vec Ŵ (3L); K̂ (3)].
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from functools import partial
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import NDArray

from .. import adaptive, rbf, surfaces
from ..gains import ITSMGains, PIDGains, SMCGains
from ..protocol import ControllerType, LyapunovTerms, Product, no_state

__all__ = ["ANSMC_ITSM", "ANSMC_PID", "CONTROLLERS", "NEURAL_LYAPUNOV", "NEURAL_TUNABLE", "SMC", "SMC_TUNABLE",
           "neural_initial_state", "neural_layout", "paper_updates", "sliding_law"]

_N = 3
Surface = Callable[[ca.SX, ca.SX, ca.SX, Any], surfaces.Surface]
#: ``(sigma, s, W, K, gains) -> (dW/dt (L, 3), dK/dt (3, 1))``: the update laws of a neural law.
Updates = Callable[[ca.SX, ca.SX, ca.SX, ca.SX, Any], tuple[ca.SX, ca.SX]]


def paper_updates(sig: ca.SX, s: ca.SX, W: ca.SX, K: ca.SX, gains: PIDGains | ITSMGains) -> tuple[ca.SX, ca.SX]:
    """The paper's update laws: dŴ/dt = σ sᵀΦ (eq. 20), dK̂/dt with the dead zone (eq. 19)."""
    del W, K
    return rbf.weight_rate(sig, s, gains.rbf), adaptive.gain_rate(s, gains.adapt)


def _linear(e: ca.SX, de: ca.SX, z: ca.SX, gains: SMCGains) -> surfaces.Surface:
    del z                                       # no integral state
    return surfaces.linear(e, de, gains)


def neural_layout(gains: PIDGains | ITSMGains) -> dict[str, slice]:
    """``integral`` (3), ``W`` (3L; vec(Ŵ), column-major of the L×3 Ŵ, N m), ``K`` (3; K̂, N m)."""
    n_w = gains.rbf.n_nodes * _N
    return {"integral": slice(0, _N), "W": slice(_N, _N + n_w), "K": slice(_N + n_w, 2 * _N + n_w)}


def neural_initial_state(gains: PIDGains | ITSMGains, layout: Mapping[str, slice]) -> NDArray[np.float64]:
    """Integrals 0, Ŵ(0) = W0·eye(L, 3), K̂(0) = K0."""
    xc = np.zeros(layout["K"].stop)
    xc[layout["W"]] = gains.rbf.W0 * np.eye(gains.rbf.n_nodes, _N).ravel(order="F")
    xc[layout["K"]] = gains.adapt.K0
    return xc


def sliding_law(surface: Surface, updates: Updates, gains: Any, layout: Mapping[str, slice], xc: ca.SX,
                theta_d: ca.SX, dtheta_d: ca.SX, ddtheta_d: ca.SX, theta_a: ca.SX, dtheta_a: ca.SX,
                M_hat_times: Product, C_hat_times: Product) -> tuple[ca.SX, ca.SX, ca.SX, ca.SX]:
    """``(tau, dxc, s, f_hat)`` of the sliding-mode law on ``surface``, the model entering as products;
    a neural one (a layout) adapts Ŵ and K̂ by ``updates``."""
    e, de = theta_d - theta_a, dtheta_d - dtheta_a
    integral = xc[layout["integral"]] if layout else ca.SX(0, 1)
    surf = surface(e, de, integral, gains)
    s = de + surf.rho

    if layout:  # neural controllers: f̂ = Ŵᵀσ, adaptive K̂ (eqs. 17-20)
        W = ca.reshape(xc[layout["W"]], gains.rbf.n_nodes, _N)
        K = xc[layout["K"]]
        sig = rbf.sigma(ca.vertcat(e, de), gains.rbf)
        f_hat = rbf.output(W, sig)
        W_dot, K_dot = updates(sig, s, W, K, gains)
        dxc = ca.vertcat(surf.z_dot, ca.vec(W_dot), K_dot)
        switching = K * ca.sign(s)
    else:
        f_hat = ca.SX.zeros(_N, 1)
        dxc = ca.SX(0, 1)
        switching = ca.vertcat(*gains.kappa) * ca.sign(s)

    tau = (
        M_hat_times(ddtheta_d + surf.rho_dot)
        + C_hat_times(dtheta_d + surf.rho)
        + f_hat
        + switching
        + ca.vertcat(*gains.H) * s
    )
    return tau, dxc, s, f_hat


#: The run-time gains of the firmware component (``ControllerType.tunable``): the surface
#: and reaching gains, and for the neural laws the learning rates and the dead zone; the
#: ITSM exponents, eps and the network's width and centres stay compiled in.
_C = {"c": "surface slope c (smc, ansmc_pid) or terminal-term gain c (ansmc_itsm), 1/s or rad^(1-m)/s"}
_H = {"H": "linear reaching gain H of H s, N m s/rad"}
SMC_TUNABLE = {**_C, "kappa": "switching gain kappa of kappa sgn(s), N m", **_H}
NEURAL_TUNABLE = {**_C, "beta": "integral surface gain beta, 1/s^2 or rad^(1-n)/s^2", **_H,
                  "rbf.Phi": "learning rates Phi of the RBF weights, N m/rad",
                  "adapt.gamma": "adaptation rate gamma of the switching gain K, N m/rad",
                  "adapt.lam": "dead-zone half width lambda of the K adaptation, rad/s"}


def _damping(gains: Any) -> tuple[float, ...]:
    return gains.H


NEURAL_LYAPUNOV = LyapunovTerms(switching_gain=lambda gains, layout, xc: xc[layout["K"]],
                                 damping=_damping, adaptive=True)

SMC = ControllerType(
    name="smc", label="SMC", reference="eq. 7", color="#d62728", gains=SMCGains,
    law=partial(sliding_law, _linear, paper_updates), layout=no_state,
    lyapunov=LyapunovTerms(switching_gain=lambda gains, layout, xc: ca.DM(gains.kappa), damping=_damping),
    description="classic sliding mode control (eq. 7)", tunable=SMC_TUNABLE)
ANSMC_PID = ControllerType(
    name="ansmc_pid", label="ANSMC-PID, method [20]", reference="eq. 29", color="#1f77b4", gains=PIDGains,
    law=partial(sliding_law, surfaces.pid, paper_updates), layout=neural_layout, initial_state=neural_initial_state,
    lyapunov=NEURAL_LYAPUNOV,
    description="adaptive neural PID sliding mode control, method [20] (eq. 29)", tunable=NEURAL_TUNABLE)
ANSMC_ITSM = ControllerType(
    name="ansmc_itsm", label="ANSMC-ITSM, proposed", reference="eqs. 9, 18-20", color="#2ca02c", gains=ITSMGains,
    law=partial(sliding_law, surfaces.itsm, paper_updates), layout=neural_layout, initial_state=neural_initial_state,
    lyapunov=NEURAL_LYAPUNOV,
    description="adaptive neural integral terminal sliding mode control (eqs. 9, 18-20)", tunable=NEURAL_TUNABLE)

#: Registered in this order: the columns of the paper's comparison.
CONTROLLERS = (SMC, ANSMC_PID, ANSMC_ITSM)
