"""The three control laws as CasADi functions with one common signature (conventions §6).

:func:`make_controller` builds, for `smc` (eq. 7), `ansmc_pid` (method [20], eq. 29) or
`ansmc_itsm` (proposed, eqs. 9, 18-20), the continuous-time function

    rate(xc, theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a, M_hat, C_hat) -> (tau, dxc, s, f_hat)

and the sampled update

    step(xc, theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a, M_hat, C_hat, h)
        -> (tau, xc_next, s, f_hat),   xc_next = xc + h·dxc (forward Euler).

Only SX operations are used, so the same functions can be code-generated to C.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import partial
from types import MappingProxyType

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import adaptive, rbf, sigma, surfaces
from .gains import Gains, ITSMGains, PIDGains, SMCGains, gains_class

_N = 3
#: Inputs of every controller function, in order.
INPUT_NAMES: tuple[str, ...] = (
    "xc", "theta_d", "dtheta_d", "ddtheta_d", "theta_a", "dtheta_a", "M_hat", "C_hat",
)
#: Outputs of every controller function, in order.
OUTPUT_NAMES: tuple[str, ...] = ("tau", "dxc", "s", "f_hat")
#: How a law sees the controller's model: ``a -> M_hat a`` or ``b -> C_hat b``, (3,) -> (3,).
Product = Callable[[ca.SX], ca.SX]


@dataclass(frozen=True, eq=False)
class Controller:
    """A control law compiled to CasADi functions.

    Attributes
    ----------
    name : str
        Controller name, one of ``CONTROLLER_NAMES``.
    gains : SMCGains | PIDGains | ITSMGains
        The gains the functions were built with.
    n_state : int
        Length of the controller state xc (0 for `smc`, 3 + 3L + 3 = 27 for the neural ones).
    layout : Mapping[str, slice]
        Slices of xc: ``"integral"`` (3; ∫e dt for `ansmc_pid`, ∫|e|^n sgn(e) dt for
        `ansmc_itsm`), ``"W"`` (3L; vec(Ŵ), column-major of the L×3 Ŵ, N m), ``"K"``
        (3; K̂, N m). Empty for `smc`.
    rate : casadi.Function
        ``(xc, theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a, M_hat, C_hat)`` ->
        ``(tau, dxc, s, f_hat)``. Joint vectors are (3, 1) in rad, rad/s, rad/s²; M_hat,
        C_hat are the controller's 3×3 model (kg m², kg m²/s); tau and f_hat in N m,
        s in rad/s, dxc the state rate (n_state, 1).
    step : casadi.Function
        Same inputs plus the sample time ``h`` (s) -> ``(tau, xc_next, s, f_hat)`` with
        xc_next = xc + h·dxc.
    law : callable
        The SX expressions behind ``rate``, with the model entering as products:
        ``law(xc, theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a, M_hat_times, C_hat_times)
        -> (tau, dxc, s, f_hat)`` with ``M_hat_times(a) = M_hat a`` (:data:`Product`). A closed
        loop that forms ``C_hat b`` more cheaply than ``C_hat`` itself builds on this.
    """

    name: str
    gains: Gains
    n_state: int
    layout: Mapping[str, slice]
    rate: ca.Function
    step: ca.Function
    law: Callable[..., tuple[ca.SX, ca.SX, ca.SX, ca.SX]]

    def initial_state(self) -> NDArray[np.float64]:
        """Controller state at t = 0: integrals 0, Ŵ(0) = W0·eye(L, 3), K̂(0) = K0.

        Returns
        -------
        numpy.ndarray, shape (n_state,)
        """
        xc = np.zeros(self.n_state)
        if self.n_state:
            g = self.gains
            xc[self.layout["W"]] = g.rbf.W0 * np.eye(g.rbf.n_nodes, _N).ravel(order="F")
            xc[self.layout["K"]] = g.adapt.K0
        return xc

    def unpack(self, xc: ArrayLike) -> dict[str, NDArray[np.float64]]:
        """Split a controller state into its parts.

        Parameters
        ----------
        xc : array_like, shape (n_state,)

        Returns
        -------
        dict
            ``"integral"`` (3,), ``"W"`` (L, 3) and ``"K"`` (3,); empty for `smc`.
        """
        xc = np.asarray(xc, dtype=float).reshape(self.n_state)
        parts = {key: xc[sl] for key, sl in self.layout.items()}
        if "W" in parts:
            parts["W"] = parts["W"].reshape((-1, _N), order="F")
        return parts


def _layout(gains: Gains) -> dict[str, slice]:
    """State slices of the controller with these gains (empty without a neural network)."""
    if isinstance(gains, SMCGains):
        return {}
    n_w = gains.rbf.n_nodes * _N
    return {"integral": slice(0, _N), "W": slice(_N, _N + n_w), "K": slice(_N + n_w, 2 * _N + n_w)}


def _surface(gains: Gains, e: ca.SX, de: ca.SX, z: ca.SX) -> surfaces.Surface:
    if isinstance(gains, ITSMGains):
        return surfaces.itsm(e, de, z, gains)
    if isinstance(gains, PIDGains):
        return surfaces.pid(e, de, z, gains)
    return surfaces.linear(e, de, gains)


def _law(gains: Gains, layout: Mapping[str, slice], xc: ca.SX, theta_d: ca.SX, dtheta_d: ca.SX,
         ddtheta_d: ca.SX, theta_a: ca.SX, dtheta_a: ca.SX, M_hat_times: Product,
         C_hat_times: Product) -> tuple[ca.SX, ca.SX, ca.SX, ca.SX]:
    """``(tau, dxc, s, f_hat)`` of the control law as SX, the model entering as products."""
    e, de = theta_d - theta_a, dtheta_d - dtheta_a
    integral = xc[layout["integral"]] if layout else ca.SX(0, 1)
    surf = _surface(gains, e, de, integral)
    s = de + surf.rho

    if layout:  # neural controllers: f̂ = Ŵᵀσ, adaptive K̂ (eqs. 17-20)
        W = ca.reshape(xc[layout["W"]], gains.rbf.n_nodes, _N)
        K = xc[layout["K"]]
        sig = rbf.sigma(ca.vertcat(e, de), gains.rbf)
        f_hat = rbf.output(W, sig)
        if isinstance(gains, sigma.SigmaGains):
            W_dot, K_dot = sigma.update_rates(sig, s, W, K, gains)
        else:
            W_dot, K_dot = rbf.weight_rate(sig, s, gains.rbf), adaptive.gain_rate(s, gains.adapt)
        dxc = ca.vertcat(surf.z_dot, ca.vec(W_dot), K_dot)
        switching = K * ca.sign(s)
    else:
        f_hat = ca.SX.zeros(_N, 1)
        dxc = ca.SX(0, 1)
        switching = ca.DM(gains.kappa) * ca.sign(s)

    tau = (
        M_hat_times(ddtheta_d + surf.rho_dot)
        + C_hat_times(dtheta_d + surf.rho)
        + f_hat
        + switching
        + ca.DM(gains.H) * s
    )
    return tau, dxc, s, f_hat


def make_controller(name: str, gains: Gains | None = None) -> Controller:
    """Build controller ``name`` with ``gains`` (Table II defaults when None).

    Parameters
    ----------
    name : str
        ``"smc"``, ``"ansmc_pid"`` or ``"ansmc_itsm"``.
    gains : SMCGains | PIDGains | ITSMGains, optional
        Gains of the matching class.

    Returns
    -------
    Controller

    Raises
    ------
    ValueError
        Unknown ``name``, or ``gains`` of the wrong class for ``name``.
    """
    cls = gains_class(name)
    if gains is None:
        gains = cls()
    elif type(gains) is not cls:
        raise ValueError(f"controller {name!r} needs {cls.__name__}, got {type(gains).__name__}")
    layout = _layout(gains)
    n_state = sum(sl.stop - sl.start for sl in layout.values())

    law = partial(_law, gains, layout)
    xc = ca.SX.sym("xc", n_state, 1)
    theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a = (
        ca.SX.sym(key, _N) for key in INPUT_NAMES[1:6]
    )
    M_hat, C_hat = ca.SX.sym("M_hat", _N, _N), ca.SX.sym("C_hat", _N, _N)
    inputs = [xc, theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a, M_hat, C_hat]
    tau, dxc, s, f_hat = law(*inputs[:6], lambda a: ca.mtimes(M_hat, a), lambda b: ca.mtimes(C_hat, b))
    rate = ca.Function(
        f"{name}_rate", inputs, [tau, dxc, s, f_hat], list(INPUT_NAMES), list(OUTPUT_NAMES)
    )
    h = ca.SX.sym("h")
    step = ca.Function(
        f"{name}_step",
        [*inputs, h],
        [tau, xc + h * dxc, s, f_hat],
        [*INPUT_NAMES, "h"],
        ["tau", "xc_next", "s", "f_hat"],
    )
    return Controller(name, gains, n_state, MappingProxyType(layout), rate, step, law)
