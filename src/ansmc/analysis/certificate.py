"""Does a controller's Lyapunov certificate hold along a run? The set check of docs/certified_variant.md.

A controller of the ANSMC family claims, for the V of eq. (23) with its three terms
V_s = ½sᵀM̂s, V_W = ½tr(W̃Φ⁻¹W̃ᵀ), V_K = ½K̃ᵀγ⁻¹K̃ (:data:`ansmc.analysis.lyapunov.V_TERMS`),

    V̇ ≤ −Q + ρ,   Q = sᵀHs + σ_K V_K + σ_W V_W,   ρ = σ_K V_K* + σ_W V_W*,

with V_K* = ½ζ_Nᵀγ⁻¹ζ_N and V_W* = ½tr(W*Φ⁻¹W*ᵀ) (the V terms of zero estimates) and σ_K, σ_W
(1/s) the leakage rates of its update laws (:class:`Claim`). So V̇ ≤ 0 outside the set

    Ω = {Q ≤ ρ}

and, with α = min(α_s, σ_K, σ_W) where α_s = min over the run of sᵀHs / V_s (≥ 2 min H / max λ(M̂)),
V̇ ≤ −αV + ρ everywhere: V(t) ≤ V(0)e^{−αt} + (ρ/α)(1 − e^{−αt}), the ultimate bound V ≤ ρ/α
(uniform ultimate boundedness). The paper's proof (eq. 28) is the case σ_K = σ_W = 0: ρ = 0,
Ω = {s = 0}, V̇ ≤ −sᵀHs everywhere, and no ultimate bound beyond V(t) ≤ V(0).

:func:`check_certificate` evaluates the claim on a :class:`~ansmc.analysis.lyapunov.LyapunovReport`
with the run's own bounds (ζ_N, W* of the monitor's fit, α_s): the samples outside Ω with
V̇ > tol (the claim fails if there is one), the time spent inside Ω, the samples where the claimed
inequality V̇ ≤ −Q + ρ itself is broken, and the logged V against the envelope and the ultimate bound.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Sequence

import casadi as ca
import numpy as np
from numpy.typing import NDArray

from ansmc.analysis.lyapunov import LyapunovReport
from ansmc.analysis.metrics import rms_errors, total_variation_rate
from ansmc.controllers import SigmaGains, get, make_controller

__all__ = ["Claim", "CertificateReport", "FINAL", "certificate_function", "certificate_markdown",
           "certificate_summary_markdown", "check_certificate",
           "claim_of"]

#: s: the trajectory's ultimate bound is the largest V (and |s|) over the last FINAL s of the run.
FINAL = 5.0
#: Relative slack of the envelope check, on V(0) (the logged V is rounded to ~1e-16 of it).
ENVELOPE_RTOL = 1e-9


@dataclass(frozen=True)
class Claim:
    """A controller's Lyapunov claim V̇ ≤ −sᵀHs − σ_K(V_K − V_K*) − σ_W(V_W − V_W*).

    Attributes
    ----------
    H : numpy.ndarray, (3,)
        Damping gains of the law, N m s/rad.
    sigma_K, sigma_W : float
        Leakage rates of the K̂ and Ŵ update laws, 1/s (0: none, the paper's eqs. 19-20).
    source : str
        Where the claim is derived.

    Examples
    --------
    >>> import numpy as np
    >>> from ansmc.analysis import Claim
    >>> Claim(np.full(3, 5.0), 1e-4, 1e-4, "docs/certified_variant.md").sigma_K
    0.0001
    """

    H: NDArray[np.float64]
    sigma_K: float
    sigma_W: float
    source: str


def claim_of(gains: Any) -> Claim:
    """The claim of a controller with these gains: its H and leakage rates (0 when it has none).

    Parameters
    ----------
    gains : SMCGains | PIDGains | ITSMGains | any gains with ``H`` and optionally ``sigma_K``, ``sigma_W``

    Returns
    -------
    Claim

    Examples
    --------
    >>> from ansmc.analysis import claim_of
    >>> from ansmc.controllers import SigmaGains, default_gains
    >>> paper = claim_of(default_gains("ansmc_itsm"))
    >>> paper.H, paper.sigma_K, paper.source
    (array([5., 5., 5.]), 0.0, "the paper's eq. (28): V_dot <= -s'Hs")
    >>> claim_of(SigmaGains()).source
    'docs/certified_variant.md (sigma-modification)'
    """
    sigma_K, sigma_W = float(getattr(gains, "sigma_K", 0.0)), float(getattr(gains, "sigma_W", 0.0))
    source = ("docs/certified_variant.md (sigma-modification)" if sigma_K or sigma_W
              else "the paper's eq. (28): V_dot <= -s'Hs")
    return Claim(np.asarray(gains.H, dtype=float), sigma_K, sigma_W, source)


@dataclass(frozen=True)
class CertificateReport:
    """The claim of :class:`Claim` checked along one run.

    Attributes
    ----------
    claim : Claim
    Q : numpy.ndarray, (n,)
        sᵀHs + σ_K V_K + σ_W V_W at every sample, W.
    rho : float
        σ_K V_K* + σ_W V_W*, W.
    alpha : float
        min(α_s, σ_K, σ_W), 1/s (0 when a leakage rate is 0).
    alpha_s : float
        min over the run of sᵀHs / V_s, 1/s.
    V_star : float
        V_K* + V_W*, J.
    envelope : numpy.ndarray, (n,)
        V(0)e^{−αt} + (ρ/α)(1 − e^{−αt}) (V(0) + ρt when α = 0), J.
    outside : numpy.ndarray of bool, (n,)
        Q > ρ (outside Ω).
    report : LyapunovReport

    Examples
    --------
    200 ms of the certified variant `ansmc_sigma`: the claim holds at every sample, so none of
    the three kinds of violation occurs:

    >>> import ansmc
    >>> from ansmc.analysis import check_certificate, lyapunov_monitor
    >>> from ansmc.sim import Scenario
    >>> geom = ansmc.Geometry.table_i()
    >>> check = check_certificate(lyapunov_monitor(geom, Scenario(controller="ansmc_sigma", duration=0.2)))
    >>> check.holds, int(check.violations.sum()), int(check.inequality_violations.sum())
    (True, 0, 0)
    >>> int(check.envelope_violations.sum()), round(check.ultimate_bound, 3), round(check.rho, 5)      # J, W
    (0, 142.383, 0.01424)
    """

    claim: Claim
    Q: NDArray[np.float64]
    rho: float
    alpha: float
    alpha_s: float
    V_star: float
    envelope: NDArray[np.float64]
    outside: NDArray[np.bool_]
    report: LyapunovReport

    @property
    def violations(self) -> NDArray[np.bool_]:
        """Samples outside Ω with V̇ > tol, (n,)."""
        return self.outside & (self.report.V_dot > self.report.tol)

    @property
    def inequality_violations(self) -> NDArray[np.bool_]:
        """Samples with V̇ > −Q + ρ + tol (the claimed inequality broken), (n,)."""
        return self.report.V_dot > -self.Q + self.rho + self.report.tol

    @property
    def ultimate_bound(self) -> float:
        """The claimed ultimate bound of V, J: ρ/α; V(0) when ρ = 0 (V non-increasing); inf otherwise."""
        if self.alpha > 0:
            return self.rho / self.alpha
        return float(self.report.V[0]) if self.rho == 0 else float("inf")

    @property
    def holds(self) -> bool:
        """No sample outside Ω with V̇ > tol and the logged V within the envelope."""
        return not self.violations.any() and not self.envelope_violations.any()

    @property
    def envelope_violations(self) -> NDArray[np.bool_]:
        """Samples where the logged V exceeds the envelope (by more than ENVELOPE_RTOL·V(0)), (n,)."""
        V = self.report.V
        return V > self.envelope + ENVELOPE_RTOL * abs(V[0])

    def summary(self) -> dict[str, Any]:
        """JSON-ready figures of the check (see the module docstring).

        Examples
        --------
        >>> import ansmc
        >>> from ansmc.analysis import check_certificate, lyapunov_monitor
        >>> from ansmc.sim import Scenario
        >>> report = lyapunov_monitor(ansmc.Geometry.table_i(), Scenario(controller="smc", duration=1.0))
        >>> figures = check_certificate(report).summary()
        >>> figures["holds"], figures["claim"]["sigma_K"], figures["n_samples"]
        (False, 0.0, 1001)
        """
        rep = self.report
        t, h = rep.t, rep.result.scenario.h
        s = rep.result.signals["s"]
        final = t >= t[-1] - FINAL - 1e-9
        after = rep.after_reaching
        ultimate = self.ultimate_bound
        return {
            "claim": {"H": self.claim.H.tolist(), "sigma_K": self.claim.sigma_K, "sigma_W": self.claim.sigma_W,
                      "source": self.claim.source},
            "holds": self.holds,
            "tol": rep.tol,
            "rho": self.rho, "alpha": self.alpha, "alpha_s": self.alpha_s, "V_star": self.V_star,
            "fraction_vdot_nonpositive": rep.fraction_nonpositive,
            "n_samples": int(t.size),
            "n_outside": int(np.sum(self.outside)),
            "fraction_inside": float(1.0 - np.mean(self.outside)),
            "time_inside": float(np.sum(~self.outside) * h),
            "n_violations_outside": int(np.sum(self.violations)),
            "n_inequality_violations": int(np.sum(self.inequality_violations)),
            "n_envelope_violations": int(np.sum(self.envelope_violations)),
            "V0": float(rep.V[0]),
            "V_final_max": float(np.max(rep.V[final])),
            "ultimate_bound": ultimate if np.isfinite(ultimate) else None,
            "final_within_ultimate_bound": bool(np.max(rep.V[final]) <= ultimate + ENVELOPE_RTOL * abs(rep.V[0])),
            "s_bound_of_omega": np.sqrt(self.rho / self.claim.H).tolist(),
            "s_abs_max_after_reaching": np.max(np.abs(s[after]), axis=0).tolist(),
            "s_abs_max_final": np.max(np.abs(s[final]), axis=0).tolist(),
        }


def _zero_estimate_terms(report: LyapunovReport) -> tuple[float, float]:
    """V_K* = ½ζ_Nᵀγ⁻¹ζ_N and V_W* = ½tr(W*Φ⁻¹W*ᵀ), J (0, 0 without a network)."""
    if report.W_star is None:
        return 0.0, 0.0
    gains = report.result.scenario.gains
    V_K = 0.5 * float(np.sum(report.zeta_N ** 2 / np.asarray(gains.adapt.gamma)))
    V_W = 0.5 * float(np.sum(report.W_star ** 2 / np.asarray(gains.rbf.Phi)))
    return V_K, V_W


def check_certificate(report: LyapunovReport, claim: Claim | None = None) -> CertificateReport:
    """Check a Lyapunov claim along the run of ``report`` with the run's own bounds.

    Parameters
    ----------
    report : LyapunovReport
        From :func:`ansmc.analysis.lyapunov.lyapunov_monitor` (ζ_N, W* and V̇ of the run).
    claim : Claim, optional
        Default: the claim of the run's controller, :func:`claim_of` of its gains.

    Returns
    -------
    CertificateReport

    Examples
    --------
    The paper's claim (eq. 28) on a run of `smc`, and a claim with a leakage the law lacks:

    >>> import dataclasses
    >>> import ansmc
    >>> from ansmc.analysis import check_certificate, claim_of, lyapunov_monitor
    >>> from ansmc.sim import Scenario
    >>> report = lyapunov_monitor(ansmc.Geometry.table_i(), Scenario(controller="smc", duration=0.2))
    >>> check = check_certificate(report)
    >>> check.claim.source, check.alpha, check.Q.shape
    ("the paper's eq. (28): V_dot <= -s'Hs", 0.0, (201,))
    >>> leaky = dataclasses.replace(claim_of(report.result.scenario.gains), sigma_K=0.5)
    >>> check_certificate(report, leaky).claim.sigma_K
    0.5
    """
    claim = claim_of(report.result.scenario.gains) if claim is None else claim
    s = report.result.signals["s"]
    sHs = np.sum(claim.H * s * s, axis=1)
    V_K_star, V_W_star = _zero_estimate_terms(report)
    Q = sHs + claim.sigma_K * report.V_terms["gain"] + claim.sigma_W * report.V_terms["weights"]
    rho = claim.sigma_K * V_K_star + claim.sigma_W * V_W_star
    V_s = report.V_terms["sliding"]
    moving = V_s > 0
    alpha_s = float(np.min(sHs[moving] / V_s[moving])) if moving.any() else float("inf")
    rates = [alpha_s, claim.sigma_K, claim.sigma_W] if report.W_star is not None else [alpha_s, claim.sigma_K]
    alpha = min(rates) if all(r > 0 for r in rates) else 0.0
    t = report.t - report.t[0]
    V0 = float(report.V[0])
    if alpha > 0:
        decay = np.exp(-alpha * t)
        envelope = V0 * decay + (rho / alpha) * (1.0 - decay)
    else:
        envelope = V0 + rho * t
    return CertificateReport(claim, Q, float(rho), float(alpha), alpha_s, V_K_star + V_W_star, envelope,
                             Q > rho, report)


def certificate_markdown(checks: Sequence[CertificateReport]) -> str:
    """Markdown table of certificate checks side by side (one row per run), and what it shows.

    Parameters
    ----------
    checks : sequence of CertificateReport
        Any controllers and modes, in the order of the rows.

    Returns
    -------
    str

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.analysis import certificate_markdown, check_certificate, lyapunov_monitor
    >>> from ansmc.sim import Scenario
    >>> report = lyapunov_monitor(ansmc.Geometry.table_i(), Scenario(controller="smc", duration=2.0))
    >>> lines = certificate_markdown([check_certificate(report)]).splitlines()
    >>> lines[0][:44], lines[2][:20]
    ('| controller | mode | claim | samples with V', '| smc | continuous |')
    """
    return _table(checks, _FULL)


def certificate_summary_markdown(checks: Sequence[CertificateReport]) -> str:
    """The few columns of :func:`certificate_markdown` that compare controllers at a glance: the
    share of samples with V̇ ≤ tol, the violations of the claim, tracking and chattering.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.analysis import certificate_summary_markdown, check_certificate, lyapunov_monitor
    >>> from ansmc.sim import Scenario
    >>> report = lyapunov_monitor(ansmc.Geometry.table_i(), Scenario(controller="smc", duration=2.0))
    >>> certificate_summary_markdown([check_certificate(report)]).splitlines()[2].split(" | ")[:3]
    ['| SMC (eq. 7)', 'continuous', 'V̇ ≤ −sᵀHs (eq. 28)']
    """
    return _table(checks, _SUMMARY)


#: A column of the certificate tables: its header, and its cell from a check and its summary().
_Column = tuple[str, Callable[[CertificateReport, dict[str, Any]], str]]


def _paper_claim(c: CertificateReport) -> bool:
    return not (c.claim.sigma_K or c.claim.sigma_W)


def _per_joint(values: Sequence[float]) -> str:
    return ", ".join(f"{v:.3g}" for v in values)


_MODE: _Column = ("mode", lambda c, m: c.report.result.scenario.mode)
_SHARE: _Column = ("samples with V̇ ≤ tol", lambda c, m: f"{m['fraction_vdot_nonpositive']:.1%}")
_TRACKING: tuple[_Column, ...] = (
    ("E per joint (rad)", lambda c, m: _per_joint(rms_errors(c.report.result.t, c.report.result.e))),
    ("chattering per joint (N m/s)",
     lambda c, m: _per_joint(total_variation_rate(c.report.result.t, c.report.result.signals["tau"]))))
_HOLDS: _Column = ("claim holds", lambda c, m: "yes" if c.holds else "no")

#: The columns of :func:`certificate_markdown`.
_FULL: tuple[_Column, ...] = (
    ("controller", lambda c, m: c.report.result.scenario.controller), _MODE,
    ("claim", lambda c, m: "V̇ ≤ −sᵀHs (eq. 28), Ω = {s = 0}" if _paper_claim(c) else
     f"V̇ ≤ −Q + ρ, σ_K = {c.claim.sigma_K:g}, σ_W = {c.claim.sigma_W:g} /s, ρ = {c.rho:.3g} W"),
    _SHARE,
    ("samples outside Ω", lambda c, m: f"{m['n_outside']} of {m['n_samples']}"),
    ("outside Ω with V̇ > tol", lambda c, m: f"{m['n_violations_outside']}"),
    ("time inside Ω (s)", lambda c, m: f"{m['time_inside']:.2f}"),
    ("max V, last 5 s / claimed bound (J)", lambda c, m: f"{m['V_final_max']:.6g} / "
     + ("–" if m["ultimate_bound"] is None else f"{m['ultimate_bound']:.6g}")),
    ("max \\|s\\|, last 5 s / bound of Ω (rad/s)",
     lambda c, m: f"{max(m['s_abs_max_final']):.2g} / {max(m['s_bound_of_omega']):.2g}"),
    *_TRACKING, _HOLDS)
#: The columns of :func:`certificate_summary_markdown`.
_SUMMARY: tuple[_Column, ...] = (
    ("controller", lambda c, m: get(c.report.result.scenario.controller).title), _MODE,
    ("claim", lambda c, m: "V̇ ≤ −sᵀHs (eq. 28)" if _paper_claim(c) else "V̇ ≤ −Q + ρ outside Ω"),
    _SHARE,
    ("samples outside Ω with V̇ > tol", lambda c, m: f"{m['n_violations_outside']} of {m['n_samples']}"),
    *_TRACKING, _HOLDS)


def _table(checks: Sequence[CertificateReport], columns: Sequence[_Column]) -> str:
    """A Markdown table of ``checks``, one row each, with ``columns``."""
    lines = ["| " + " | ".join(header for header, _ in columns) + " |", "|---" * len(columns) + "|"]
    for c in checks:
        m = c.summary()
        lines.append("| " + " | ".join(cell(c, m) for _, cell in columns) + " |")
    return "\n".join(lines) + "\n"


def certificate_function(gains: SigmaGains | None = None) -> ca.Function:
    """The certificate check for firmware: V, V̇, the margin Q − ρ and a fault flag at one sample.

    ``certificate_check(s, ds, M_hat, dM_hat, xc, dxc, W_star, zeta_N, sigma, tol)
    -> (V, dV, margin, fault)``, with V of eq. (23) (J), its rate by the chain rule
    V̇ = sᵀM̂ṡ + ½sᵀ(dM̂/dt)s − tr(W̃Φ⁻¹(dŴ/dt)ᵀ) − K̃ᵀγ⁻¹dK̂/dt (W), the margin
    Q − ρ of the claim (W; positive outside Ω) and fault = 1 when margin > 0 and V̇ > tol, else 0.
    ``xc`` and ``dxc`` are the controller state and its rate (the ``_rate`` function's ``dxc``),
    ``W_star`` (3L, the column-major vec of the L×3 W*) and ``zeta_N`` (3) the bounds calibrated
    from a logged run (:func:`ansmc.analysis.lyapunov.fit_network`), ``sigma`` = (σ_K, σ_W) in 1/s
    ((0, 0): the paper's claim), ``tol`` in W. H, γ, Φ and the state layout are compiled in from
    ``gains`` (default: :class:`~ansmc.controllers.SigmaGains`, whose H, γ, Φ are Table II's).

    Returns
    -------
    casadi.Function

    Examples
    --------
    At rest on the surface (s = 0, zero rates and estimates at their bounds) there is no fault:

    >>> import numpy as np
    >>> from ansmc.analysis import certificate_function
    >>> f = certificate_function()
    >>> f.name(), f.name_out()
    ('certificate_check', ['V', 'dV', 'margin', 'fault'])
    >>> xc = np.zeros(f.size1_in(4))
    >>> V, dV, margin, fault = f(np.zeros(3), np.zeros(3), np.eye(3), np.zeros((3, 3)), xc, xc,
    ...                          np.zeros(21), np.zeros(3), [1e-4, 1e-4], 1e-12)
    >>> float(V), float(dV), float(fault)
    (0.0, 0.0, 0.0)
    """
    gains = SigmaGains() if gains is None else gains
    ctrl = make_controller("ansmc_sigma", gains)
    n_w = gains.rbf.n_nodes
    s, ds = ca.SX.sym("s", 3), ca.SX.sym("ds", 3)
    M_hat, dM_hat = ca.SX.sym("M_hat", 3, 3), ca.SX.sym("dM_hat", 3, 3)
    xc, dxc = ca.SX.sym("xc", ctrl.n_state), ca.SX.sym("dxc", ctrl.n_state)
    W_star, zeta_N = ca.SX.sym("W_star", 3 * n_w), ca.SX.sym("zeta_N", 3)
    sigma, tol = ca.SX.sym("sigma", 2), ca.SX.sym("tol")
    inv_phi, inv_gamma, H = 1.0 / ca.DM(gains.rbf.Phi), 1.0 / ca.DM(gains.adapt.gamma), ca.DM(gains.H)
    W, dW = (ca.reshape(v[ctrl.layout["W"]], n_w, 3) for v in (xc, dxc))
    K, dK = xc[ctrl.layout["K"]], dxc[ctrl.layout["K"]]
    W_st = ca.reshape(W_star, n_w, 3)
    W_tilde, K_tilde = W_st - W, zeta_N - K

    def weighted(A: ca.SX, B: ca.SX) -> ca.SX:          # tr(A Φ⁻¹ Bᵀ)
        return ca.dot(ca.sum1(A * B).T, inv_phi)

    V_W, V_K = 0.5 * weighted(W_tilde, W_tilde), 0.5 * ca.dot(K_tilde * K_tilde, inv_gamma)
    V = 0.5 * ca.bilin(M_hat, s, s) + V_W + V_K
    dV = (ca.bilin(M_hat, s, ds) + 0.5 * ca.bilin(dM_hat, s, s) - weighted(W_tilde, dW)
          - ca.dot(K_tilde, inv_gamma * dK))
    Q = ca.dot(H * s, s) + sigma[0] * V_K + sigma[1] * V_W
    rho = sigma[0] * 0.5 * ca.dot(zeta_N * zeta_N, inv_gamma) + sigma[1] * 0.5 * weighted(W_st, W_st)
    margin = Q - rho
    fault = ca.if_else(ca.logic_and(margin > 0, dV > tol), 1.0, 0.0)
    return ca.Function("certificate_check", [s, ds, M_hat, dM_hat, xc, dxc, W_star, zeta_N, sigma, tol],
                       [V, dV, margin, fault],
                       ["s", "ds", "M_hat", "dM_hat", "xc", "dxc", "W_star", "zeta_N", "sigma", "tol"],
                       ["V", "dV", "margin", "fault"], {"cse": True})
