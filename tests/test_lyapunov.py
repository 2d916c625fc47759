"""Lyapunov monitor (ansmc.analysis.lyapunov): V of eq. (23) and V̇ along short closed-loop runs.

Measured values quoted in the comments are from these runs (Table I robot, h = 1 ms, ode5).
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from ansmc import Geometry
from ansmc.analysis.lyapunov import (
    RATE_TERMS,
    V_TERMS,
    LyapunovReport,
    lyapunov_markdown,
    lyapunov_monitor,
    monitor_functions,
)
from ansmc.analysis.lyapunov_figures import lyapunov_figure, write_lyapunov
from ansmc.controllers import default_gains, with_overrides
from ansmc.sim.closed_loop import build_closed_loop, simulate
from ansmc.sim.plant import PlantOptions
from ansmc.sim.scenario import Scenario

NEURAL = ("ansmc_pid", "ansmc_itsm")
PAPER = 2.0          # s: reaching phase, then one period of the circle


@pytest.fixture(scope="module")
def paper(table_i: Geometry) -> dict[tuple[str, str], LyapunovReport]:
    """The paper's scenario (Table II gains, friction, 10 % model error) for 2 s, every controller and mode."""
    return {(name, mode): lyapunov_monitor(table_i, Scenario(controller=name, mode=mode, duration=PAPER))
            for name in ("smc", *NEURAL) for mode in ("continuous", "sampled")}


# --------------------------------------------------------------------------- (a) the proof's assumptions

@pytest.mark.parametrize("name", NEURAL)
@pytest.mark.parametrize("mode", ["continuous", "sampled"])
@pytest.mark.parametrize("lam", ["1e-9", "2"])
def test_vdot_nonpositive_when_the_assumptions_hold(table_i: Geometry, name: str, mode: str, lam: str) -> None:
    """No disturbance and K̂(0) = 10 N m > ζ_N: V̇ ≤ tol at every sample.

    λ = 1e-9 (no dead zone): eq. (27) gives V̇ = sᵀζ − ζ_Nᵀ|s| − sᵀHs ≤ 0 since |ζ| ≤ ζ_N. λ = 2
    (the paper's dead zone, K̂ then stays at 10): V̇ = sᵀζ − K̂ᵀ|s| − sᵀHs ≤ 0 since K̂ ≥ ζ_N. The
    switching term 10·sgn(s) makes the loop chatter and raises ζ_N to 3-6 N m (f contains
    ΔM·θ̈), still below K̂. Measured: max V̇ between −0.67 and −0.02 W.

    This is V̇ at the samples. The logged V itself is not monotone: sgn(s) flips within the steps
    (a discrete sliding mode with |s| of the order of h·K̂/M̂), where V̇ at a sample, taken on one
    side of s = 0, is not the step's mean rate. With λ = 2, V(3 s) < V(0) but V rises over 2-10 %
    of the steps; with λ = 1e-9, K̂ integrates γ|s| of the chattering, ½K̃ᵀγ⁻¹K̃ grows (K̂ > ζ_N) and
    V(3 s) − V(0) = +0.7…+3.6 J although ∫V̇ dt over the samples is −3…−7 J (V rises over 52-99 %
    of the steps). In continuous time the Filippov solution slides on s = 0 and none of this
    happens; ``fraction_step_nonincreasing`` of the summary measures the fixed-step loop.
    """
    gains = with_overrides(default_gains(name), {"adapt.K0": "10", "adapt.lam": lam})
    report = lyapunov_monitor(table_i, Scenario(controller=name, gains=gains, mode=mode, duration=3.0,
                                                plant=PlantOptions(disturbance=False)))
    K = report.result.controller_state("K")
    assert np.all(K[0] > report.zeta_N) and np.all(report.zeta_N > 2.0)
    assert report.fraction_nonpositive == 1.0 and report.violations == []
    assert report.V_dot.max() < -1e-3
    if lam == "2":
        assert report.V[-1] < report.V[0]


# --------------------------------------------------------------------------- (b) the paper's case

@pytest.mark.parametrize("name", NEURAL)
@pytest.mark.parametrize("mode", ["continuous", "sampled"])
def test_paper_case_reports_where_vdot_is_positive(paper, name: str, mode: str) -> None:
    """Measured on 2 s: V̇ ≤ tol on 47-55 % of the samples; three long intervals (≈0.2-0.4, 0.8-1.1,
    1.4-1.8 s) with V̇ > 0, all dominated by the residual term sᵀζ; K̂ never leaves 0 by more than
    5e-4 N m (|s| stays inside λ = 2) while ζ_N > 1 N m."""
    report = paper[name, mode]
    t, h = report.t, report.result.scenario.h
    assert 0.4 < report.fraction_nonpositive < 0.6
    violations = report.violations
    starts = np.array([v.start for v in violations])
    ends = np.array([v.end for v in violations])
    assert np.all(t[0] <= starts) and np.all(starts <= ends) and np.all(ends <= t[-1])
    assert np.all(starts[1:] > ends[:-1] + h / 2)                # sorted and separated
    positive = report.V_dot > report.tol
    for v in violations:                                          # maximal runs of V̇ > tol
        inside = (t >= v.start - h / 2) & (t <= v.end + h / 2)
        assert positive[inside].all()
        i0, i1 = np.flatnonzero(inside)[[0, -1]]
        assert (i0 == 0 or not positive[i0 - 1]) and (i1 == t.size - 1 or not positive[i1 + 1])
        assert v.dominant == "residual" and v.mean_terms["residual"] > 0
        assert v.peak == pytest.approx(report.V_dot[inside].max())
    assert np.sum(ends - starts + h) == pytest.approx(np.sum(positive) * h)
    long = [(v.start, v.end) for v in violations if v.end - v.start > 0.2]
    assert len(long) == 3 and all(a < 1.6 < b or a < 1.0 < b or a < 0.3 < b for a, b in long)
    summary = report.summary()
    assert max(summary["K_hat_max"]) < 1e-3 and min(report.zeta_N) > 1.0
    assert summary["dead_zone"]["t_last_adaptation"] in (None, 0.001)
    assert summary["violations"][0] == violations[0].as_dict()
    # Outside the violations only the residual term can be positive: the others are ≤ 0 (or rounding).
    for term in ("switching", "damping", "gain"):
        assert report.rate_terms[term].max() <= 0.0
    assert np.abs(report.rate_terms["weights"]).max() < 1e-10


def test_smc_monitor_is_the_sliding_energy(paper) -> None:
    report = paper["smc", "continuous"]
    assert report.W_star is None
    assert np.all(report.V_terms["weights"] == 0) and np.all(report.V_terms["gain"] == 0)
    assert np.allclose(report.zeta, report.result.signals["f_true"])
    assert 0.9 < report.fraction_nonpositive <= 1.0            # measured 0.99: κ = 0.9 ≈ |f|
    assert "fit" not in report.summary()


# --------------------------------------------------------------------------- (c) skew term

@pytest.mark.parametrize("key", [(n, m) for n in ("smc", *NEURAL) for m in ("continuous", "sampled")])
def test_skew_term_vanishes_along_the_run(paper, key) -> None:
    """|sᵀ(dM̂/dt − 2Ĉ)s| ≤ 1e-10 |s|²‖dM̂/dt‖₂ at every sample (measured ≤ 1e-15)."""
    report = paper[key]
    assert np.max(report.skew_rel) <= 1e-10
    assert np.mean(np.sum(report.result.signals["s"] ** 2, axis=1) > 0) == 1.0   # the ratio is defined


# --------------------------------------------------------------------------- (d) V̇ against V

def test_ad_rate_equals_eq27(paper) -> None:
    """V̇ by AD equals the sum of the eq. (27) terms to rounding: ≤ 1e-10 W where every |e_i| ≥ ε
    (V̇ reaches 50 W in the reaching phase; measured ≤ 3e-13 W)."""
    for (name, _), report in paper.items():
        regular = ~report.regularised & ~report.singular
        assert np.abs(report.rate_terms["regularisation"][regular]).max() <= 1e-10
        total = sum(report.rate_terms[k] for k in RATE_TERMS)
        assert np.allclose(total, report.V_dot, rtol=0, atol=1e-15)


def test_ad_rate_matches_the_finite_difference_of_v(table_i: Geometry) -> None:
    """(V_{k+1} − V_k)/h − ½(V̇_k + V̇_{k+1}) is the trapezoid rule's error h²/12·V⃛ plus ode5's local
    error; it is second order in h. Asserted on t ≥ 0.5 s (after the reaching phase):

    * median residual ≤ 1e-4 · median |V̇| at h = 1 ms (measured 1.2e-5 for ansmc_itsm);
    * halving h divides the median residual by ≥ 3 (second order gives 4; measured 3.7);
    * at ≥ 99 % of the steps |residual| ≤ ½ max(|Δ²V̇|) over the step's neighbours, the trapezoid
      error for a smooth V̇ (|Δ²V̇|/12) or for a jump of V̇ inside the step (≤ jump/2). The rest
      (measured 0.4 %) are steps next to a kink of V̇ (Coulomb friction sgn(θ̇a), sgn(s)).

    A missing term in V̇ (∂V/∂t, the W̃ or K̃ rate) would leave a residual of the size of V̇.
    """
    medians = []
    for h in (1e-3, 5e-4):
        report = lyapunov_monitor(table_i, Scenario(controller="ansmc_itsm", duration=PAPER, h=h))
        window = report.t[1:] >= 0.5
        residual = np.abs(report.fd_residual[window])
        medians.append(np.median(residual))
        if h == 1e-3:
            assert medians[0] <= 1e-4 * np.median(np.abs(report.V_dot[1:][window]))
            d2 = np.abs(np.diff(report.V_dot, 2))
            bound = 0.5 * np.maximum(np.r_[d2, d2[-1]], np.r_[d2[0], d2])[window]
            assert np.mean(residual <= bound + 1e-13) >= 0.99
    assert medians[1] <= medians[0] / 3


def test_sampled_right_derivative_is_the_continuous_rhs(table_i: Geometry) -> None:
    """At a sample the held torque is the law at x_k and the Euler rate the continuous rate, so the
    sampled loop's right derivative is the continuous closed loop's rhs (what the monitor uses)."""
    scenario = Scenario(controller="ansmc_itsm", mode="sampled", duration=0.2)
    result = simulate(table_i, scenario)
    sampled = build_closed_loop(table_i, scenario)
    continuous = build_closed_loop(table_i, scenario.replace(mode="continuous"))
    for k in (0, 57, 200):
        t, x = result.t[k], result.x[k]
        tau = sampled.signals(t, x)[4]
        xc_rate = (sampled.step(x, t)[0].full().ravel()[6:] - x[6:]) / scenario.h
        rhs = continuous.rhs(t, x).full().ravel()
        assert np.allclose(sampled.rhs(t, x[:6], tau).full().ravel(), rhs[:6], rtol=1e-13, atol=1e-13)
        assert np.allclose(xc_rate, rhs[6:], rtol=1e-9, atol=1e-9)


def test_exact_zero_error_gives_a_finite_rate(table_i: Geometry) -> None:
    """At e_i = 0 exactly the law guards |e_i|^0.8 before the logarithm (no log(0), no 0/0), so AD
    of the closed loop is finite there: no sample is flagged and V̇ is the sum of its terms."""
    scenario = Scenario(controller="ansmc_itsm", duration=1.0)
    result = simulate(table_i, scenario)
    x, k = result.x.copy(), 500
    x[k, :3] = scenario.trajectory.poses(table_i, result.t[k:k + 1])[0]   # on the reference: e = 0
    report = lyapunov_monitor(table_i, dataclasses.replace(result, x=x))
    assert not report.singular.any()
    assert np.isfinite(report.V_dot).all()
    assert report.V_dot[k] == pytest.approx(sum(report.rate_terms[name][k] for name in RATE_TERMS), rel=1e-9)


# --------------------------------------------------------------------------- (e) runtime monitor

def test_monitor_functions_against_numpy() -> None:
    fns = monitor_functions()
    assert set(fns) == {"sliding_energy", "sliding_energy_rate"}
    assert fns["sliding_energy"].name_in() == ["s", "M_hat"] and fns["sliding_energy"].name_out() == ["V_s"]
    assert fns["sliding_energy_rate"].name_in() == ["s", "ds", "M_hat", "dM_hat"]
    rng = np.random.default_rng(7)
    for _ in range(20):
        s, ds = rng.normal(size=3), rng.normal(size=3)
        A, B = rng.normal(size=(3, 3)), rng.normal(size=(3, 3))
        M, dM = A @ A.T + np.eye(3), B + B.T
        V = float(fns["sliding_energy"](s, M))
        dV = float(fns["sliding_energy_rate"](s, ds, M, dM))
        assert V == pytest.approx(0.5 * s @ M @ s, rel=1e-14)
        assert dV == pytest.approx(s @ M @ ds + 0.5 * s @ dM @ s, rel=1e-13, abs=1e-14)


def test_monitor_functions_along_a_run(table_i: Geometry, paper) -> None:
    """sliding_energy is V's first term; firmware's dM̂/dt = Ĉ + Ĉᵀ is exact (skew property)."""
    report = paper["ansmc_itsm", "continuous"]
    loop = build_closed_loop(table_i, report.result.scenario)
    fns = monitor_functions()
    t, x = ca.SX.sym("t"), ca.SX.sym("x", loop.x0.size)
    M_hat = loop.signals(t, x)[8]
    dM_hat = ca.Function("dM", [t, x], [ca.jtimes(M_hat, x, loop.rhs(t, x))])
    for k in range(0, report.t.size, 100):
        tk, xk = report.t[k], report.result.x[k]
        out = loop.signals(tk, xk)
        s, M, C = out[5], out[8], out[9].full()
        assert float(fns["sliding_energy"](s, M)) == pytest.approx(report.V_terms["sliding"][k], rel=1e-13)
        dM = dM_hat(tk, xk).full()
        assert np.abs(dM - (C + C.T)).max() <= 1e-12 * np.abs(dM).max()


# --------------------------------------------------------------------------- output

def test_write_lyapunov(paper, tmp_path: Path) -> None:
    import matplotlib.pyplot as plt

    before = plt.get_fignums()
    reports = {name: paper[name, "continuous"] for name in ("smc", *NEURAL)}
    written = write_lyapunov(reports, tmp_path / "out")
    assert [p.name for p in written] == ["lyapunov.json", "lyapunov_smc.png", "lyapunov_ansmc_pid.png",
                                         "lyapunov_ansmc_itsm.png"]
    assert plt.get_fignums() == before
    for path in written[1:]:
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    data = json.loads(written[0].read_text())
    assert data["mode"] == "continuous" and set(data["controllers"]) == set(reports)
    for name, entry in data["controllers"].items():
        assert 0.0 <= entry["fraction_vdot_nonpositive"] <= 1.0
        assert len(entry["zeta_N"]) == 3 and entry["skew_term_max_rel"] <= 1e-10
        assert all(v["start"] <= v["end"] for v in entry["violations"])
        assert set(entry["V_terms_0"]) == set(V_TERMS)
        assert entry["V0"] == pytest.approx(sum(entry["V_terms_0"].values()))
    assert data["controllers"]["ansmc_itsm"]["fit"]["window"] == [0.0, PAPER]
    with pytest.raises(ValueError, match="one mode"):
        write_lyapunov({"smc": paper["smc", "continuous"], "ansmc_pid": paper["ansmc_pid", "sampled"]}, tmp_path)
    with pytest.raises(ValueError, match="is a run of 'smc'"):
        write_lyapunov({"ansmc_pid": paper["smc", "continuous"]}, tmp_path)


def test_figure_panels(paper) -> None:
    fig = lyapunov_figure(paper["ansmc_itsm", "sampled"])
    ax_v, ax_dv, ax_terms = fig.axes
    assert ax_v.get_yscale() == "log" and ax_dv.get_yscale() == "symlog"
    shaded = [c for c in ax_dv.collections if c.get_label() == "V̇ > tol (shaded)"]
    assert len(shaded) == 1 and len(shaded[0].get_paths()) == len(paper["ansmc_itsm", "sampled"].violations)
    assert "sampled mode" in fig._suptitle.get_text()
    fig.canvas.draw()


def test_markdown(paper) -> None:
    reports = [paper[name, mode] for name in NEURAL for mode in ("continuous", "sampled")]
    text = lyapunov_markdown(reports)
    for name in NEURAL:
        for mode in ("continuous", "sampled"):
            assert f"| {name} | {mode} | " in text
    share = f"{paper['ansmc_itsm', 'continuous'].fraction_nonpositive:.1%}"
    assert share in text and "dead zone λ = 2 rad/s" in text
