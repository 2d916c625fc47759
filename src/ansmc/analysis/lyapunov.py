"""Lyapunov monitoring of the closed loop (paper eqs. 21-28, conventions §8).

The paper's proof takes

    V = ½ sᵀM̂s + ½ tr(W̃ Φ⁻¹ W̃ᵀ) + ½ K̃ᵀ γ⁻¹ K̃,   W̃ = W* − Ŵ,  K̃ = ζ_N − K̂    (eq. 23)

and argues V̇ ≤ 0 (eqs. 24-28). Here V is evaluated along a simulated run and its sign is
measured, not assumed. In simulation the true lumped uncertainty f (logged as ``f_true``) is
known, so the proof's unknown constants become numbers: W* is the least-squares fit of f on the
network's activations σ(x(t)), x = [e; ė], over a window of the run (the whole run by default),
ζ = f − W*ᵀσ the residual and ζ_N its per-joint maximum over the whole run (so |ζ| ≤ ζ_N holds at
every sample, as the proof assumes).

**V̇ by automatic differentiation.** V is built as a CasADi function of (t, x) from the closed
loop's :attr:`~ansmc.sim.closed_loop.ClosedLoop.signals` (s, M̂) and the controller state (Ŵ, K̂);
V̇ = ∂V/∂t + ∂V/∂x · ẋ with ẋ the closed loop's right-hand side
:attr:`~ansmc.sim.closed_loop.ClosedLoop.rhs` (one forward-mode ``jtimes``).

**The terms of eq. (27).** Independently, V̇ is split as the proof does, with f − f̂ = W̃ᵀσ + ζ
(eq. 22) and M̂ṡ = −Ĉs + f − f̂ − τ_r (eq. 25), into

=================  ==============================================  =========================
``skew``           ½ sᵀ(dM̂/dt − 2Ĉ) s                              0 for a Christoffel Ĉ
``residual``       sᵀζ                                             the network's error
``switching``      −sᵀ diag(K̂) sgn(s) = −K̂ᵀ|s|  (κ for ``smc``)    ≤ 0
``damping``        −sᵀHs                                           ≤ 0
``weights``        sᵀW̃ᵀσ − tr(W̃ Φ⁻¹ dŴ/dtᵀ)                         0 with the update law (20)
``gain``           −K̃ᵀ γ⁻¹ dK̂/dt                                   the dead zone of eq. (19)
``regularisation`` V̇(AD) − the sum of the above                    sᵀM̂(B − B_ε), see below
=================  ==============================================  =========================

With the update laws and |s_i| > λ_i the ``switching`` and ``gain`` terms add up to −ζ_Nᵀ|s|
and eq. (28) follows; inside the dead zone (|s_i| ≤ λ_i) dK̂_i/dt = 0, the ``gain`` term is 0
and V̇ ≤ 0 needs K̂_i ≥ |ζ_i| instead. The ``regularisation`` term is what AD sees and the
proof does not: the ITSM law uses B_ε with max(|e_i|, ε)^(m−1) (conventions §6) while ṡ contains the
exact |e_i|^(m−1); it is rounding-level except at samples with |e_i| < ε. At e_i = 0 exactly
the derivative of |e_i|^m does not exist (AD returns NaN); there V̇ is taken as the sum of the
eq. (27) terms (the proof's value) and the sample is flagged in :attr:`LyapunovReport.singular`.

**Sampled mode.** Between samples τ is held and the controller states move at their forward
Euler rate. V̇ at sample t_k is the right derivative V̇(t_k⁺) along that motion. At t_k the
held torque equals the control law at x_k and the Euler rate equals the continuous rate, so
V̇(t_k⁺) is the continuous closed loop's right-hand side at the sampled state: the monitor uses
the continuous loop's ``rhs`` for both modes. The effect of the hold between samples shows in
the one-step differences (V_{k+1} − V_k)/h, also reported.

**Samples and steps.** V̇ ≤ 0 at every sample does not make the logged V monotone. When the
switching term makes the fixed-step loop chatter (sgn(s) flips within a step, |s| of the order
of h·K̂/M̂), V̇ at a sample is taken on one side of s = 0 and is not the step's mean rate: with
K̂(0) = 10 N m > ζ_N every sample has V̇ < 0 while V rises over 2-99 % of the steps (see the tests).
``fraction_step_nonincreasing`` in :meth:`LyapunovReport.summary` counts the steps over which V
does not rise.

**Skew term.** ``skew_term_max_rel`` is max |sᵀ(dM̂/dt − 2Ĉ)s| / (|s|² ‖dM̂/dt‖₂) over the run,
dM̂/dt by AD of M̂(X) along the plant's velocity: zero to rounding (conventions §4).

:func:`monitor_functions` exports the sliding energy ½sᵀM̂s and its rate for firmware.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import casadi as ca
import numpy as np
from numpy.typing import NDArray

from ansmc.controllers import ControllerType, LyapunovTerms, get
from ansmc.controllers.rbf import output, sigma, sigma_numpy
from ansmc.geometry import Geometry
from ansmc.linalg3 import symmetric_norm
from ansmc.runtime import CompilerNotFoundError, CSampleMap, closed_loop_key, compiled_sample_map, sample_map_library
from ansmc.sim.closed_loop import ClosedLoop, SimResult, build_closed_loop, simulate
from ansmc.sim.scenario import Scenario

__all__ = [
    "V_TERMS",
    "RATE_TERMS",
    "TOL",
    "RCOND",
    "REACHED",
    "DEFINITION",
    "Violation",
    "LyapunovReport",
    "fit_network",
    "lyapunov_data",
    "lyapunov_markdown",
    "lyapunov_monitor",
    "compiled_monitor",
    "monitored",
    "monitor_functions",
    "monitor_library",
]

#: The three terms of V (eq. 23), J: ½sᵀM̂s, ½tr(W̃Φ⁻¹W̃ᵀ), ½K̃ᵀγ⁻¹K̃.
V_TERMS = ("sliding", "weights", "gain")
#: The terms of V̇ (eqs. 26-27), W; see the module docstring.
RATE_TERMS = ("skew", "residual", "switching", "damping", "weights", "gain", "regularisation")
#: Default tolerance on V̇, W: a sample counts as V̇ ≤ 0 when V̇ ≤ TOL. Far above the rounding
#: of V̇ (its terms are below 1e2 W, rounding ~1e-14 W) and far below the |V̇| of the runs.
TOL = 1e-12
#: Default relative cutoff of the singular values in the fit of W* (see :func:`fit_network`).
RCOND = 1e-4
#: End of the reaching phase, s (where eq. 33's window starts); the ``*_after_reaching`` figures
#: of :meth:`LyapunovReport.summary` are over t ≥ REACHED.
REACHED = 1.0
#: What ``lyapunov.json`` reports, in words.
DEFINITION = {
    "V": "1/2 s'M_hat s + 1/2 tr(W~ Phi^-1 W~') + 1/2 K~' gamma^-1 K~ (eq. 23), W~ = W* - W_hat, "
         "K~ = zeta_N - K_hat; smc: 1/2 s'M_hat s",
    "W_star": "least-squares fit of the logged true f on sigma([e; de]) over fit.window (singular values "
              "below rcond times the largest dropped)",
    "zeta_N": "per joint max over the run of |f - W*' sigma| (N m); smc: max |f|",
    "V_dot": "dV/dt by automatic differentiation along the closed-loop right-hand side (W); sampled "
             "mode: the right derivative at each sample (tau held, controller states at their Euler rate)",
    "violations": "maximal runs of consecutive samples with V_dot > tol: first and last sample time (s), "
                  "the eq. (27) term with the largest positive mean over the run, peak V_dot",
    "rate_terms": "skew 1/2 s'(dM_hat/dt - 2 C_hat)s, residual s'zeta, switching -K_hat'|s| (kappa for "
                  "smc), damping -s'Hs, weights s'W~'sigma - tr(W~ Phi^-1 dW_hat'), gain "
                  "-K~' gamma^-1 dK_hat, regularisation V_dot - (sum of the others)",
    "skew_term_max_rel": "max over the run of |s'(dM_hat/dt - 2 C_hat)s| / (|s|^2 ||dM_hat/dt||_2)",
    "fd_check": "one-step rate (V_{k+1} - V_k)/h of the logged V minus the trapezoid mean of V_dot "
                "(continuous) or minus V_dot_k (sampled), W",
}


def _sliding_energy(s: ca.SX, M_hat: ca.SX) -> ca.SX:
    """½ sᵀM̂s."""
    return 0.5 * ca.bilin(M_hat, s, s)


def monitor_functions() -> dict[str, ca.Function]:
    """Runtime Lyapunov monitor of the sliding variable, as SX functions for code generation.

    * ``sliding_energy(s, M_hat) -> V_s``: V_s = ½ sᵀM̂s (J), the first term of eq. (23);
    * ``sliding_energy_rate(s, ds, M_hat, dM_hat) -> dV_s``: dV_s/dt = sᵀM̂ṡ + ½ sᵀ(dM̂/dt)s (W).

    s and ṡ are (3,) in rad/s and rad/s², M̂ and dM̂/dt (3, 3) in kg m² and kg m²/s. Firmware
    that has no dM̂/dt can pass Ĉ + Ĉᵀ: for a Christoffel Ĉ (conventions §4) dM̂/dt − 2Ĉ is skew, so
    dM̂/dt = Ĉ + Ĉᵀ exactly. ṡ is an estimate (for instance the filtered difference of s).

    Returns
    -------
    dict[str, casadi.Function]
        ``{"sliding_energy": ..., "sliding_energy_rate": ...}``.
    """
    s, ds = ca.SX.sym("s", 3), ca.SX.sym("ds", 3)
    M_hat, dM_hat = ca.SX.sym("M_hat", 3, 3), ca.SX.sym("dM_hat", 3, 3)
    rate = ca.bilin(M_hat, s, ds) + 0.5 * ca.bilin(dM_hat, s, s)
    fns = (
        ca.Function("sliding_energy", [s, M_hat], [_sliding_energy(s, M_hat)], ["s", "M_hat"], ["V_s"]),
        ca.Function("sliding_energy_rate", [s, ds, M_hat, dM_hat], [rate], ["s", "ds", "M_hat", "dM_hat"],
                    ["dV_s"]),
    )
    return {f.name(): f for f in fns}


def _network_input(result: SimResult) -> NDArray[np.float64]:
    """RBF input x = [e; ė] of every sample, (n, 6)."""
    de = result.signals["dtheta_d"] - result.signals["dtheta_a"]
    return np.hstack([result.e, de])


def fit_network(result: SimResult, window: tuple[float, float] | None = None,
                rcond: float = RCOND) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The proof's ideal weights W* and the residual ζ = f − W*ᵀσ(x) along a run.

    W* minimises Σ_k |f(t_k) − Wᵀσ(x(t_k))|² over the samples in ``window``: the minimum-norm
    least-squares solution with singular values of the (n, L) activation matrix below
    ``rcond`` times the largest discarded. The activations are nearly collinear once the errors
    are small (σ(x) ≈ σ(0) for |x| ≪ b): on the paper's runs the singular values relative to the
    largest are 1, 2e-4…7e-4 (the reaching transient), 1e-6, 1e-9, … The plain solution has
    weights of 5e6 N m that lower the residual by less than 1e-3 of it; the default cutoff 1e-4
    keeps the two directions the run really spans (|W*| ≈ 170 N m for 4 s and for 20 s runs).
    The cutoff moves V's W̃ term (the unidentifiable part of W*) but hardly ζ: ζ_N by < 5 %.

    Parameters
    ----------
    result : SimResult
        A run of ``ansmc_pid`` or ``ansmc_itsm``.
    window : (float, float), optional
        Fit on the samples with t in [t0, t1], s. Default: the whole run.
    rcond : float
        Relative singular value cutoff.

    Returns
    -------
    W_star : numpy.ndarray, shape (L, 3)
        N m.
    zeta : numpy.ndarray, shape (n, 3)
        Residual at every sample of the run (not only the window), N m.

    Examples
    --------
    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.analysis import fit_network
    >>> from ansmc.sim import Scenario, simulate
    >>> result = simulate(ansmc.Geometry.table_i(), Scenario(duration=0.2))
    >>> W_star, zeta = fit_network(result)
    >>> W_star.shape, zeta.shape
    ((7, 3), (201, 3))
    >>> f = result.signals["f_true"]                           # the fit explains part of f
    >>> bool(np.linalg.norm(zeta) < np.linalg.norm(f))
    True
    """
    params = result.scenario.gains.rbf
    S = sigma_numpy(_network_input(result), params)
    f = result.signals["f_true"]
    t0, t1 = (result.t[0], result.t[-1]) if window is None else window
    mask = (result.t >= t0) & (result.t <= t1)
    W_star = np.linalg.lstsq(S[mask], f[mask], rcond=rcond)[0]
    return W_star, f - S @ W_star


def _terms_of(kind: ControllerType) -> LyapunovTerms:
    """The controller type's :class:`~ansmc.controllers.LyapunovTerms`, or a ValueError naming it."""
    if kind.lyapunov is None:
        raise ValueError(f"controller {kind.name!r} states no Lyapunov terms (ControllerType.lyapunov): "
                         "the monitor of eqs. 23-27 does not apply to it")
    return kind.lyapunov


def monitored(name: str) -> bool:
    """Whether the Lyapunov monitor applies to registered controller ``name`` (it states its terms)."""
    return get(name).lyapunov is not None


def _monitor(loop: ClosedLoop) -> ca.Function:
    """``(t, x, constants) -> (V_terms, V_dot_terms, rate_terms, dM_hat)``, the proof's constants an input p.

    ``p = [vec(W*); ζ_N]`` (W* (L, 3) column-major, N m) for an adaptive controller,
    ``p = ζ_N`` otherwise (V is ½sᵀM̂s alone and ζ = f). V_terms (3) as :data:`V_TERMS` and
    their rates by AD along ``loop.rhs`` (3); rate_terms (6) the analytic terms of
    :data:`RATE_TERMS` without ``regularisation``; dM_hat (9), vec of dM̂/dt (kg m²/s).
    """
    ctrl, gains = loop.controller, loop.controller.gains
    lyap = _terms_of(ctrl.kind)
    n_nodes = gains.rbf.n_nodes if lyap.adaptive else 0
    t, x, p = ca.SX.sym("t"), ca.SX.sym("x", loop.x0.size), ca.SX.sym("constants", 3 * n_nodes + 3)
    zeta_N = p[3 * n_nodes:]
    dx = loop.rhs(t, x)
    theta_a, dtheta_a, theta_d, dtheta_d, _tau, s, _f_hat, f_true, M_hat, C_hat = loop.signals(t, x)
    dM_hat = ca.reshape(ca.jtimes(ca.vec(M_hat), x, dx), 3, 3)
    V = {"sliding": _sliding_energy(s, M_hat), "weights": ca.SX(0), "gain": ca.SX(0)}
    terms = {"skew": 0.5 * ca.bilin(dM_hat - 2 * C_hat, s, s),
             "damping": -ca.dot(ca.DM(lyap.damping(gains)) * s, s), "weights": ca.SX(0), "gain": ca.SX(0)}
    xc, dxc = x[6:], dx[6:]
    terms["switching"] = -ca.dot(lyap.switching_gain(gains, ctrl.layout, xc), ca.fabs(s))
    if not lyap.adaptive:
        zeta = f_true
    else:
        W_star = ca.reshape(p[:3 * n_nodes], n_nodes, 3)
        W, dW = (ca.reshape(v[ctrl.layout["W"]], n_nodes, 3) for v in (xc, dxc))
        K, dK = xc[ctrl.layout["K"]], dxc[ctrl.layout["K"]]
        inv_phi, inv_gamma = 1.0 / ca.DM(gains.rbf.Phi), 1.0 / ca.DM(gains.adapt.gamma)
        W_tilde, K_tilde = W_star - W, zeta_N - K
        sig = sigma(ca.vertcat(theta_d - theta_a, dtheta_d - dtheta_a), gains.rbf)
        zeta = f_true - output(W_star, sig)
        V["weights"] = 0.5 * ca.dot(ca.sum1(W_tilde * W_tilde).T, inv_phi)
        V["gain"] = 0.5 * ca.dot(K_tilde * K_tilde, inv_gamma)
        terms["weights"] = ca.dot(s, output(W_tilde, sig)) - ca.dot(ca.sum1(W_tilde * dW).T, inv_phi)
        terms["gain"] = -ca.dot(K_tilde, inv_gamma * dK)
    terms["residual"] = ca.dot(s, zeta)
    V_vec = ca.vertcat(*[V[k] for k in V_TERMS])
    V_dot = ca.jtimes(V_vec, ca.vertcat(t, x), ca.vertcat(1, dx))
    return ca.Function("lyapunov_monitor", [t, x, p],
                       [V_vec, V_dot, ca.vertcat(*[terms[k] for k in RATE_TERMS[:-1]]), ca.vec(dM_hat)],
                       ["t", "x", "constants"], ["V_terms", "V_dot_terms", "rate_terms", "dM_hat"], {"cse": True})


def monitor_library(geom: Geometry, scenario: Scenario) -> Path:
    """Where the compiled monitor of ``scenario``'s runs is cached (one per continuous-mode loop)."""
    continuous = scenario.replace(mode="continuous")
    return sample_map_library(geom, "lyapunov_monitor", closed_loop_key(geom, continuous))


def compiled_monitor(geom: Geometry, scenario: Scenario) -> CSampleMap:
    """The monitor of ``scenario``'s runs compiled to C (:func:`ansmc.runtime.compiled_sample_map`).

    Cached: on a hit no CasADi function is built. The constants of the proof are an input, so
    the library serves every run of the scenario.

    Raises
    ------
    CompilerNotFoundError, CompilationError
    """
    continuous = scenario.replace(mode="continuous")
    return compiled_sample_map(geom, "lyapunov_monitor", closed_loop_key(geom, continuous),
                               lambda: _monitor(build_closed_loop(geom, continuous)))


def _evaluate_monitor(geom: Geometry, result: SimResult, p: NDArray[np.float64]) -> tuple[NDArray[np.float64], ...]:
    """The outputs of :func:`_monitor` at every sample of the run, (n, size) each.

    In compiled C where a C compiler is found (:func:`compiled_monitor`), else in CasADi's VM.
    """
    try:
        monitor = compiled_monitor(geom, result.scenario)
    except CompilerNotFoundError:
        n = result.t.size
        loop = build_closed_loop(geom, result.scenario.replace(mode="continuous"))
        return tuple(o.full().T for o in _monitor(loop).map(n)(result.t[None, :], result.x.T, p))
    return monitor(result.t, result.x, p)


def _increments(result: SimResult, sliding: NDArray[np.float64], W_star: NDArray[np.float64] | None,
                zeta_N: NDArray[np.float64]) -> NDArray[np.float64]:
    """V(t_{k+1}) − V(t_k), (n − 1,), J, without cancellation.

    The quadratic terms are differenced in factored form, ½(a₁ᵀPa₁ − a₀ᵀPa₀) = ½(a₁ − a₀)ᵀP(a₁ + a₀):
    ½tr(W̃Φ⁻¹W̃ᵀ) is 1e2 J (1e5 J with a smaller rcond: W* is only determined up to directions σ(x)
    hardly spans) while it changes by 1e-7 J per step.
    """
    dV = np.diff(sliding)
    if W_star is None:
        return dV
    gains = result.scenario.gains
    n = result.t.size
    W = result.controller_state("W").reshape(n, 3, -1).transpose(0, 2, 1)       # (n, L, 3), vec is column-major
    K = result.controller_state("K")
    dV_w = -0.5 * np.sum(np.diff(W, axis=0) * (2 * W_star - W[1:] - W[:-1]) / np.asarray(gains.rbf.Phi),
                         axis=(1, 2))
    dV_k = -0.5 * np.sum(np.diff(K, axis=0) * (2 * zeta_N - K[1:] - K[:-1]) / np.asarray(gains.adapt.gamma),
                         axis=1)
    return dV + dV_w + dV_k


def _runs(mask: NDArray[np.bool_]) -> list[tuple[int, int]]:
    """First and last index of every run of consecutive True samples."""
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(edges == 1).tolist(), (np.flatnonzero(edges == -1) - 1).tolist()))


@dataclass(frozen=True)
class Violation:
    """A maximal run of consecutive samples with V̇ > tol.

    Attributes
    ----------
    start, end : float
        First and last sample time of the run, s (equal for a single sample).
    dominant : str
        The term of :data:`RATE_TERMS` with the largest positive mean over the run.
    peak : float
        max V̇ over the run, W.
    mean_terms : dict[str, float]
        Mean of each term of :data:`RATE_TERMS` over the run, W.

    Examples
    --------
    >>> from ansmc.analysis import Violation
    >>> v = Violation(0.012, 0.015, "residual", 3e-4, {"residual": 2e-4, "damping": -1e-4})
    >>> round(v.end - v.start, 6), v.dominant
    (0.003, 'residual')
    """

    start: float
    end: float
    dominant: str
    peak: float
    mean_terms: dict[str, float]

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready: ``start``, ``end``, ``dominant``, ``peak_V_dot``, ``mean_terms``.

        Examples
        --------
        >>> from ansmc.analysis import Violation
        >>> Violation(0.012, 0.015, "residual", 3e-4, {"residual": 2e-4}).as_dict()
        {'start': 0.012, 'end': 0.015, 'dominant': 'residual', 'peak_V_dot': 0.0003, 'mean_terms': {'residual': 0.0002}}
        """
        return {"start": self.start, "end": self.end, "dominant": self.dominant, "peak_V_dot": self.peak,
                "mean_terms": self.mean_terms}


@dataclass(frozen=True)
class LyapunovReport:
    """V and V̇ of eqs. (23)-(27) along one run.

    Attributes
    ----------
    result : SimResult
        The run.
    V_terms : dict[str, numpy.ndarray]
        Each of :data:`V_TERMS`, (n,), J.
    V_dot : numpy.ndarray, (n,)
        dV/dt by AD along the closed loop (the right derivative in sampled mode), W; the sum of the
        eq. (27) terms at :attr:`singular` samples.
    rate_terms : dict[str, numpy.ndarray]
        Each of :data:`RATE_TERMS`, (n,), W; they add up to ``V_dot``.
    V_dot_fd : numpy.ndarray, (n − 1,)
        One-step rate (V(t_{k+1}) − V(t_k)) / h of the logged V, W.
    fd_residual : numpy.ndarray, (n − 1,)
        ``V_dot_fd`` minus the trapezoid mean ½(V̇_k + V̇_{k+1}) (continuous mode: the trapezoid
        rule's error h²/12·V⃛ plus ode5's local error over h) or minus the right derivative V̇_k
        (sampled mode: O(h), the hold included), W.
    skew_rel : numpy.ndarray, (n,)
        |sᵀ(dM̂/dt − 2Ĉ)s| / (|s|² ‖dM̂/dt‖₂), 0 where s = 0.
    singular : numpy.ndarray of bool, (n,)
        Samples where AD of |e_i|^m is not finite (e_i = 0 exactly).
    zeta : numpy.ndarray, (n, 3)
        ζ = f − W*ᵀσ(x), N m (f for ``smc``).
    zeta_N : numpy.ndarray, (3,)
        max_t |ζ_i|, N m.
    W_star : numpy.ndarray, (L, 3), or None
        N m; None for ``smc``.
    fit_window : (float, float)
        Window of the fit of W*, s.
    rcond : float
        Singular value cutoff of the fit.
    tol : float
        A sample counts as V̇ ≤ 0 when V̇ ≤ tol, W.

    Examples
    --------
    200 ms of `smc` on the paper's scenario: V rises while the reference pulls away from home,
    in the intervals listed in ``violations``:

    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.analysis import lyapunov_monitor
    >>> from ansmc.sim import Scenario
    >>> report = lyapunov_monitor(ansmc.Geometry.table_i(), Scenario(controller="smc", duration=0.2))
    >>> report.t.shape, report.V.shape, sorted(report.V_terms), report.W_star
    ((201,), (201,), ['gain', 'sliding', 'weights'], None)
    >>> round(report.fraction_nonpositive, 3), len(report.violations), bool(report.regularised.any())
    (1.0, 0, False)
    >>> bool(np.allclose(sum(report.rate_terms.values()), report.V_dot))
    True
    """

    result: SimResult
    V_terms: dict[str, NDArray[np.float64]]
    V_dot: NDArray[np.float64]
    rate_terms: dict[str, NDArray[np.float64]]
    V_dot_fd: NDArray[np.float64]
    fd_residual: NDArray[np.float64]
    skew_rel: NDArray[np.float64]
    singular: NDArray[np.bool_]
    zeta: NDArray[np.float64]
    zeta_N: NDArray[np.float64]
    W_star: NDArray[np.float64] | None
    fit_window: tuple[float, float]
    rcond: float
    tol: float

    @property
    def t(self) -> NDArray[np.float64]:
        """Sample times, (n,), s."""
        return self.result.t

    @property
    def V(self) -> NDArray[np.float64]:
        """V of eq. (23), (n,), J."""
        return sum(self.V_terms.values())

    @property
    def fraction_nonpositive(self) -> float:
        """Fraction of the samples with V̇ ≤ tol."""
        return float(np.mean(self.V_dot <= self.tol))

    @property
    def violations(self) -> list[Violation]:
        """The runs of consecutive samples with V̇ > tol, in time order."""
        out = []
        for i0, i1 in _runs(self.V_dot > self.tol):
            means = {k: float(np.mean(v[i0:i1 + 1])) for k, v in self.rate_terms.items()}
            out.append(Violation(float(self.t[i0]), float(self.t[i1]), max(means, key=means.get),
                                 float(np.max(self.V_dot[i0:i1 + 1])), means))
        return out

    @property
    def regularised(self) -> NDArray[np.bool_]:
        """Samples where the ITSM law's B uses ε (some |e_i| < ε), (n,); all False otherwise."""
        eps = getattr(self.result.scenario.gains, "eps", None)
        if eps is None:
            return np.zeros(self.t.size, dtype=bool)
        return np.any(np.abs(self.result.e) < eps, axis=1)

    @property
    def after_reaching(self) -> NDArray[np.bool_]:
        """Samples with t ≥ :data:`REACHED`, (n,), where the summaries' "after reaching" figures are taken.

        Raises
        ------
        ValueError
            For a run that ends before :data:`REACHED`.

        Examples
        --------
        >>> import ansmc
        >>> from ansmc.analysis import lyapunov_monitor
        >>> from ansmc.sim import Scenario
        >>> report = lyapunov_monitor(ansmc.Geometry.table_i(), Scenario(controller="smc", duration=1.5))
        >>> int(report.after_reaching.sum()), report.t.size              # t = 1.0 ... 1.5 s at 1 ms
        (501, 1501)
        """
        after = self.t >= REACHED
        if not after.any():
            raise ValueError(f"the summary of a run needs at least {REACHED:g} s (its 'after reaching' figures "
                             f"start there), this one ends at t = {self.t[-1]:g} s: simulate longer "
                             "(Scenario(duration=...))")
        return after

    def summary(self) -> dict[str, Any]:
        """The ``lyapunov.json`` entry of this run (see :func:`lyapunov_data`).

        Examples
        --------
        A run of at least 1 s (the figures "after reaching" start at t = 1 s):

        >>> import ansmc
        >>> from ansmc.analysis import lyapunov_monitor
        >>> from ansmc.sim import Scenario
        >>> entry = lyapunov_monitor(ansmc.Geometry.table_i(), Scenario(controller="smc", duration=1.0)).summary()
        >>> entry["controller"], entry["duration"], round(entry["fraction_vdot_nonpositive"], 3), entry["n_violations"]
        ('smc', 1.0, 0.998, 2)
        """
        result, sc = self.result, self.result.scenario
        t, s = self.t, result.signals["s"]
        violations = self.violations
        after = self.after_reaching
        k_max = int(np.argmax(self.V_dot))
        regular = ~self.singular & ~self.regularised
        out: dict[str, Any] = {
            "controller": sc.controller, "mode": sc.mode, "duration": sc.duration, "h": sc.h, "tol": self.tol,
            "fraction_vdot_nonpositive": self.fraction_nonpositive,
            "fraction_step_nonincreasing": float(np.mean(self.V_dot_fd <= self.tol)),
            "n_violations": len(violations),
            "violation_time": float(sum(v.end - v.start + sc.h for v in violations)),
            "violations": [v.as_dict() for v in violations],
            "dominant_terms": {k: sum(v.dominant == k for v in violations)
                               for k in RATE_TERMS if any(v.dominant == k for v in violations)},
            "V0": float(self.V[0]), "V_end": float(self.V[-1]),
            "V_terms_0": {k: float(v[0]) for k, v in self.V_terms.items()},
            "V_terms_end": {k: float(v[-1]) for k, v in self.V_terms.items()},
            "V_dot_max": float(self.V_dot[k_max]), "t_V_dot_max": float(t[k_max]),
            "rate_terms_rms_after_reaching": {k: float(np.sqrt(np.mean(v[after] ** 2)))
                                              for k, v in self.rate_terms.items()},
            "skew_term_max_rel": float(np.max(self.skew_rel)),
            "zeta_N": self.zeta_N.tolist(),
            "zeta_rms": np.sqrt(np.mean(self.zeta ** 2, axis=0)).tolist(),
            "f_rms": np.sqrt(np.mean(result.signals["f_true"] ** 2, axis=0)).tolist(),
            "s_abs_max_after_reaching": np.max(np.abs(s[after]), axis=0).tolist(),
            "ad_minus_eq27_max": float(np.max(np.abs(self.rate_terms["regularisation"][regular]), initial=0.0)),
            "regularisation_max": float(np.max(np.abs(self.rate_terms["regularisation"]))),
            "n_samples_e_below_eps": int(np.sum(self.regularised)),
            "n_singular": int(np.sum(self.singular)),
            "fd_check": {"rule": "trapezoid" if sc.mode == "continuous" else "forward (right derivative)",
                         "residual_median": float(np.median(np.abs(self.fd_residual))),
                         "residual_max": float(np.max(np.abs(self.fd_residual))),
                         "V_dot_median_abs": float(np.median(np.abs(self.V_dot)))},
        }
        plant = sc.plant
        if plant.disturbance and plant.disturbance_onset < sc.duration:
            before = t < plant.disturbance_onset
            out["disturbance_onset"] = plant.disturbance_onset
            out["fraction_vdot_nonpositive_before_onset"] = float(np.mean(self.V_dot[before] <= self.tol))
            out["fraction_vdot_nonpositive_after_onset"] = float(np.mean(self.V_dot[~before] <= self.tol))
        if self.W_star is not None:
            K = result.controller_state("K")
            lam = np.asarray(sc.gains.adapt.lam)
            outside = np.any(np.abs(s) > lam, axis=1)
            out["fit"] = {"window": list(self.fit_window), "rcond": self.rcond,
                          "W_star_max_abs": float(np.max(np.abs(self.W_star)))}
            out["K_hat_0"] = K[0].tolist()
            out["K_hat_max"] = np.max(K, axis=0).tolist()
            out["dead_zone"] = {"lambda": lam.tolist(), "fraction_inside": float(1.0 - np.mean(outside)),
                                "t_last_adaptation": float(t[np.flatnonzero(outside)[-1]]) if outside.any() else None}
        return out



def lyapunov_monitor(geom: Geometry, run: SimResult | Scenario, tol: float = TOL,
                     fit_window: tuple[float, float] | None = None, rcond: float = RCOND) -> LyapunovReport:
    """V, V̇ and the terms of eq. (27) along a run of ``ansmc_itsm``, ``ansmc_pid`` or ``smc``.

    Parameters
    ----------
    geom : Geometry
        The robot of the run.
    run : SimResult or Scenario
        A run, or a scenario to simulate first.
    tol : float
        V̇ ≤ tol counts as non-increasing, W.
    fit_window : (float, float), optional
        Window of the least-squares fit of W*, s (default: the whole run). ζ_N is the maximum of
        |ζ| over the whole run in every case, so that |ζ| ≤ ζ_N holds at every sample.
    rcond : float
        Singular value cutoff of the fit (see :func:`fit_network`).

    Returns
    -------
    LyapunovReport

    Examples
    --------
    200 ms of the proposed controller: V̇ ≤ 0 at most samples during the reaching phase, and the
    proof's constants fitted from the run:

    >>> import ansmc
    >>> from ansmc.analysis import lyapunov_monitor
    >>> from ansmc.sim import Scenario
    >>> report = lyapunov_monitor(ansmc.Geometry.table_i(), Scenario(duration=0.2))
    >>> report.W_star.shape, report.zeta_N.shape, round(report.fraction_nonpositive, 2) > 0.5
    ((7, 3), (3,), True)
    """
    result = run if isinstance(run, SimResult) else simulate(geom, run)
    sc = result.scenario
    window = (float(result.t[0]), float(result.t[-1])) if fit_window is None else fit_window
    if _terms_of(result.controller.kind).adaptive:
        W_star, zeta = fit_network(result, window, rcond)
    else:
        W_star, zeta = None, result.signals["f_true"]
    zeta_N = np.max(np.abs(zeta), axis=0)
    n = result.t.size
    p = zeta_N if W_star is None else np.concatenate([W_star.ravel(order="F"), zeta_N])
    V_terms, V_dot_terms, rate_terms, dM = _evaluate_monitor(geom, result, p)
    ad = np.sum(V_dot_terms, axis=1)
    eq27 = np.sum(rate_terms, axis=1)
    singular = ~np.isfinite(ad)
    V_dot = np.where(singular, eq27, ad)
    terms = dict(zip(RATE_TERMS, [*rate_terms.T, V_dot - eq27]))
    s = result.signals["s"]
    scale = np.sum(s ** 2, axis=1) * symmetric_norm(dM.reshape(n, 3, 3))      # dM/dt is symmetric
    skew_rel = np.divide(np.abs(2 * terms["skew"]), scale, out=np.zeros(n), where=scale > 0)
    V_dot_fd = _increments(result, V_terms[:, 0], W_star, zeta_N) / sc.h
    ref = 0.5 * (V_dot[1:] + V_dot[:-1]) if sc.mode == "continuous" else V_dot[:-1]
    return LyapunovReport(result, dict(zip(V_TERMS, V_terms.T)), V_dot, terms, V_dot_fd, V_dot_fd - ref,
                          skew_rel, singular, zeta, zeta_N, W_star, window, rcond, tol)


def lyapunov_data(reports: Mapping[str, LyapunovReport]) -> dict[str, Any]:
    """The content of ``lyapunov.json``: the mode, :data:`DEFINITION` and each report's
    :meth:`LyapunovReport.summary` (``ansmc.analysis.lyapunov_figures.write_lyapunov`` writes it
    with the figures).

    Parameters
    ----------
    reports : Mapping[str, LyapunovReport]
        ``{controller_name: report}``, all of one mode.

    Raises
    ------
    ValueError
        Reports of several modes, or a key that is not its report's controller.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.analysis.lyapunov import lyapunov_data, lyapunov_monitor
    >>> from ansmc.sim import Scenario
    >>> report = lyapunov_monitor(ansmc.Geometry.table_i(), Scenario(controller="smc", duration=1.0))
    >>> data = lyapunov_data({"smc": report})
    >>> list(data), data["mode"], list(data["controllers"])
    (['mode', 'definition', 'controllers'], 'continuous', ['smc'])
    """
    modes = {r.result.scenario.mode for r in reports.values()}
    if len(modes) != 1:
        raise ValueError(f"lyapunov.json needs reports of one mode, got {sorted(modes) or 'none'}")
    for name, report in reports.items():
        if report.result.scenario.controller != name:
            raise ValueError(f"reports[{name!r}] is a run of {report.result.scenario.controller!r}")
    return {"mode": modes.pop(), "definition": DEFINITION,
            "controllers": {name: r.summary() for name, r in reports.items()}}


def _vector(values: Sequence[float], fmt: str = ".2g") -> str:
    return ", ".join(f"{v:{fmt}}" for v in values)


def lyapunov_markdown(reports: Sequence[LyapunovReport]) -> str:
    """Markdown for the README: one table row per report and a paragraph of what it shows.

    Every number comes from the reports. The paragraph's statements about the dead zone and the
    disturbance are made only when the reports show them (no adaptation after the reaching phase;
    a disturbance onset within the run).

    Parameters
    ----------
    reports : sequence of LyapunovReport
        Any controllers and modes, in the order of the rows.

    Returns
    -------
    str

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.analysis import lyapunov_markdown, lyapunov_monitor
    >>> from ansmc.sim import Scenario
    >>> report = lyapunov_monitor(ansmc.Geometry.table_i(), Scenario(controller="smc", duration=1.0))
    >>> lines = lyapunov_markdown([report]).splitlines()
    >>> lines[0][:60], lines[2][:26]
    ('| controller | mode | samples with V̇ ≤ tol | steps with ΔV ', '| smc | continuous | 99.8%')
    """
    rows = [r.summary() for r in reports]
    lines = ["| controller | mode | samples with V̇ ≤ tol | steps with ΔV ≤ tol·h | intervals with V̇ > tol "
             "| time with V̇ > tol (s) | dominant term | ζ_N (N m) | max K̂ (N m) "
             "| max \\|s\\|, t ≥ 1 s (rad/s) | skew term (rel.) |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for m in rows:
        dominant = ", ".join(f"{k} ({n})" for k, n in m["dominant_terms"].items()) or "none"
        k_max = _vector(m["K_hat_max"]) if "K_hat_max" in m else "κ (fixed)"
        lines.append(f"| {m['controller']} | {m['mode']} | {m['fraction_vdot_nonpositive']:.1%} "
                     f"| {m['fraction_step_nonincreasing']:.1%} | {m['n_violations']} | {m['violation_time']:.2f} "
                     f"| {dominant} | {_vector(m['zeta_N'])} | {k_max} | {_vector(m['s_abs_max_after_reaching'])} "
                     f"| {m['skew_term_max_rel']:.0e} |")
    neural = [m for m in rows if "fit" in m]
    text = [f"V is eq. (23) with W* the least-squares fit of the logged true f on σ([e; ė]) over the run and "
            f"ζ_N the per-joint maximum of |f − W*ᵀσ|; V̇ is differentiated automatically along the closed-loop "
            f"right-hand side (sampled mode: the right derivative at each sample) and counted as non-positive "
            f"when V̇ ≤ {rows[0]['tol']:g} W. The skew term sᵀ(dM̂/dt − 2Ĉ)s stays below "
            f"{max(m['skew_term_max_rel'] for m in rows):.0e} of |s|²‖dM̂/dt‖₂ (rounding), as conventions §4 requires."]
    if neural:
        weights = max(float(np.max(np.abs(r.rate_terms["weights"]))) for r in reports if r.W_star is not None)
        share = [1.0 - m["fraction_vdot_nonpositive"] for m in neural]
        ratio = [m["rate_terms_rms_after_reaching"]["residual"] / m["rate_terms_rms_after_reaching"]["damping"]
                 for m in neural]
        text.append(f"For the neural controllers the W̃ term cancels to {weights:.0e} W, as the update law (20) "
                    f"makes it, yet V̇ > 0 on {min(share):.0%}–{max(share):.0%} of the samples. After t = "
                    f"{REACHED:g} s the residual term sᵀζ is {min(ratio):.0f}–{max(ratio):.0f} times the damping "
                    f"−sᵀHs (RMS), and |ζ| reaches ζ_N ≈ {min(min(m['zeta_N']) for m in neural):.2f}–"
                    f"{max(max(m['zeta_N']) for m in neural):.2f} N m; ζ keeps an RMS of "
                    f"{min(min(m['zeta_rms']) for m in neural):.2f}–{max(max(m['zeta_rms']) for m in neural):.2f} "
                    f"N m against f's {min(min(m['f_rms']) for m in neural):.2f}–"
                    f"{max(max(m['f_rms']) for m in neural):.2f} N m: once [e; ė] is small σ(x) is nearly constant, "
                    f"so no constant W* follows f(t) (Ŵ(t) does, by adapting).")
        frozen = [m for m in neural if (m["dead_zone"]["t_last_adaptation"] or 0.0) < REACHED]
        if frozen:
            s_max = max(max(m["s_abs_max_after_reaching"]) for m in frozen)
            k_max = max(max(m["K_hat_max"]) for m in frozen)
            lam = min(min(m["dead_zone"]["lambda"]) for m in frozen)
            runs = f"all {len(frozen)}" if len(frozen) == len(neural) else f"{len(frozen)} of the {len(neural)}"
            text.append(f"In {runs} runs |s| ≤ {s_max:.2g} rad/s after the reaching phase, far "
                        f"inside the dead zone λ = {lam:g} rad/s of eq. (19): K̂ stops adapting (max K̂ = "
                        f"{k_max:.1g} N m), so the step from eq. (27) to (28), which needs dK̂/dt = γ|s| to turn "
                        f"−K̂ᵀ|s| into −ζ_Nᵀ|s|, does not apply: V̇ = sᵀζ − K̂ᵀ|s| − sᵀHs, positive whenever "
                        f"sᵀζ > K̂ᵀ|s| + sᵀHs, which with K̂ ≈ 0 is about whenever s and ζ point the same way.")
        onset = [m for m in neural if "disturbance_onset" in m]
        if onset:
            text.append("The disturbance switched on at {:g} s changes the share of samples with V̇ ≤ tol from "
                        "{} before to {} after.".format(
                            onset[0]["disturbance_onset"],
                            _vector([m["fraction_vdot_nonpositive_before_onset"] for m in onset], ".0%"),
                            _vector([m["fraction_vdot_nonpositive_after_onset"] for m in onset], ".0%")))
    return "\n".join(lines) + "\n\n" + " ".join(text) + "\n"
