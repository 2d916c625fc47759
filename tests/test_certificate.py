"""The Lyapunov certificate (ansmc.analysis.certificate) and the certified variant `ansmc_sigma`.

Runs are the paper's scenario (friction, 10 % model error, disturbance from 8 s) for 10 s in
compiled C, both modes. Measured on the 20 s runs (docs/lyapunov_map.md): `ansmc_sigma` has
V̇ ≤ tol on 100 % of the samples and none outside its set Ω; `ansmc_itsm` breaks the paper's claim
(Ω = {s = 0}) on 48 % of them.
"""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from ansmc import Geometry
from ansmc.analysis.certificate import (
    Claim,
    certificate_function,
    certificate_markdown,
    check_certificate,
    claim_of,
)
from ansmc.analysis.lyapunov import LyapunovReport, lyapunov_monitor
from ansmc.analysis.metrics import rms_errors, total_variation_rate
from ansmc.controllers import SigmaGains, default_gains, make_controller
from ansmc.controllers.rbf import sigma_numpy
from ansmc.export import load
from ansmc.sim.closed_loop import build_closed_loop, simulate
from ansmc.sim.scenario import Scenario

DURATION = 10.0       # s: past the disturbance onset at 8 s
MODES = ("continuous", "sampled")


@pytest.fixture(scope="module")
def runs(table_i: Geometry) -> dict[tuple[str, str], LyapunovReport]:
    return {(name, mode): lyapunov_monitor(table_i, simulate(
        table_i, Scenario(controller=name, mode=mode, duration=DURATION), backend="c"))
        for name in ("ansmc_itsm", "ansmc_sigma") for mode in MODES}


@pytest.mark.parametrize("mode", MODES)
def test_variant_certificate_holds(runs, mode: str) -> None:
    """No sample outside Ω with V̇ > tol, the claimed inequality and the envelope hold at every sample."""
    check = check_certificate(runs["ansmc_sigma", mode])
    m = check.summary()
    assert check.claim.sigma_K == check.claim.sigma_W == 1e-4
    assert m["n_violations_outside"] == 0
    assert m["n_inequality_violations"] == 0
    assert m["n_envelope_violations"] == 0
    assert m["final_within_ultimate_bound"]
    assert check.holds
    assert m["fraction_vdot_nonpositive"] >= 0.999           # measured 1.0
    assert m["n_outside"] > 0.5 * m["n_samples"]                 # the claim is tested (20 s runs: 70-82 % outside)
    assert 0.0 < m["rho"] < 0.1 and m["alpha"] == pytest.approx(1e-4)
    # the set's bound on |s| contains the trajectory's
    assert np.all(np.array(m["s_abs_max_final"]) < np.array(m["s_bound_of_omega"]))


@pytest.mark.parametrize("mode", MODES)
def test_paper_claim_fails_negative_control(runs, mode: str) -> None:
    """The proposed controller's claim (eq. 28, Ω = {s = 0}) is broken on about half the samples."""
    check = check_certificate(runs["ansmc_itsm", mode])
    m = check.summary()
    assert check.claim.sigma_K == check.claim.sigma_W == 0.0 and m["rho"] == 0.0
    assert not check.holds
    assert m["time_inside"] == 0.0
    assert 0.3 * m["n_samples"] < m["n_violations_outside"] < 0.7 * m["n_samples"]


@pytest.mark.parametrize("mode", MODES)
def test_variant_costs_little(runs, mode: str) -> None:
    """E per joint within 2x of ansmc_itsm's, chattering at most 2x (measured: E within 0.1 %,
    chattering +1 % continuous, +5-9 % sampled)."""
    results = {name: runs[name, mode].result for name in ("ansmc_itsm", "ansmc_sigma")}
    E = {n: np.array(rms_errors(r.t, r.e)) for n, r in results.items()}
    chat = {n: np.array(total_variation_rate(r.t, r.signals["tau"])) for n, r in results.items()}
    assert np.all(E["ansmc_sigma"] <= 2 * E["ansmc_itsm"]) and np.all(E["ansmc_sigma"] >= 0.5 * E["ansmc_itsm"])
    assert np.all(chat["ansmc_sigma"] <= 2 * chat["ansmc_itsm"])


def test_claim_of_and_gains() -> None:
    assert claim_of(default_gains("ansmc_itsm")).sigma_K == 0.0
    assert claim_of(SigmaGains(sigma_K=0.5)).sigma_K == 0.5
    with pytest.raises(ValueError, match="sigma_W"):
        SigmaGains(sigma_W=0.0)
    with pytest.raises(ValueError, match="needs SigmaGains"):
        make_controller("ansmc_sigma", default_gains("ansmc_itsm"))


def test_variant_update_laws() -> None:
    """dK̂/dt = γ|s| − σ_K K̂ and dŴ/dt = σsᵀΦ − σ_W Ŵ with no dead zone, against NumPy."""
    gains = SigmaGains(sigma_K=0.2, sigma_W=0.3)
    ctrl = make_controller("ansmc_sigma", gains)
    rng = np.random.default_rng(1)
    xc = rng.normal(size=ctrl.n_state)
    args = [xc, *rng.normal(size=(5, 3)) * 0.01, np.eye(3), np.zeros((3, 3))]
    _tau, dxc, s, _f = (np.asarray(v).ravel() for v in ctrl.rate(*args))
    parts = ctrl.unpack(xc)
    e, de = args[1] - args[4], args[2] - args[5]
    sig = sigma_numpy(np.concatenate([e, de]), gains.rbf)
    W_dot = np.outer(sig, s * np.asarray(gains.rbf.Phi)) - 0.3 * parts["W"]
    K_dot = np.asarray(gains.adapt.gamma) * np.abs(s) - 0.2 * parts["K"]
    np.testing.assert_allclose(dxc[ctrl.layout["W"]], W_dot.ravel(order="F"), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(dxc[ctrl.layout["K"]], K_dot, rtol=1e-12, atol=1e-15)


def _exact_rates(geom: Geometry, report: LyapunovReport) -> tuple[np.ndarray, ...]:
    """ṡ, dM̂/dt and dxc at every sample, by AD along the continuous closed loop's rhs."""
    loop = build_closed_loop(geom, report.result.scenario.replace(mode="continuous"))
    t, x = ca.SX.sym("t"), ca.SX.sym("x", loop.x0.size)
    dx = loop.rhs(t, x)
    out = loop.signals(t, x)
    s, M_hat = out[5], out[8]
    f = ca.Function("rates", [t, x], [ca.jtimes(s, ca.vertcat(t, x), ca.vertcat(1, dx)),
                                      ca.vec(ca.jtimes(ca.vec(M_hat), x, dx)), ca.vec(M_hat), dx[6:]])
    n = report.t.size
    return tuple(o.full().T for o in f.map(n)(report.t[None, :], report.result.x.T))


@pytest.mark.parametrize("name", ["ansmc_itsm", "ansmc_sigma"])
def test_firmware_check_agrees_with_the_monitor(table_i: Geometry, runs, name: str) -> None:
    """certificate_check (chain rule, as firmware computes it) gives the monitor's V and V̇ (AD) and
    its fault flags are the check's violations; the generated C gives the same as CasADi."""
    report = runs[name, "sampled"]
    check = check_certificate(report)
    ds, dM, M, dxc = _exact_rates(table_i, report)
    fn = certificate_function()
    n = report.t.size
    W_star = report.W_star.ravel(order="F")
    sigma = np.array([check.claim.sigma_K, check.claim.sigma_W])
    def side_by_side(vecs: np.ndarray) -> np.ndarray:          # (n, 9) column-major vecs -> (3, 3n)
        return np.hstack(list(vecs.reshape(n, 3, 3).transpose(0, 2, 1)))

    V, dV, margin, fault = (o.full().ravel() for o in fn.map(n)(
        report.result.signals["s"].T, ds.T, side_by_side(M), side_by_side(dM), report.result.x[:, 6:].T, dxc.T,
        W_star, report.zeta_N, sigma, report.tol))
    regular = ~report.singular & ~report.regularised
    scale = np.max(np.abs(report.V_dot))
    np.testing.assert_allclose(V, report.V, rtol=1e-12)
    np.testing.assert_allclose(dV[regular], report.V_dot[regular], rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(margin, check.Q - check.rho, rtol=0, atol=1e-12 * np.max(np.abs(check.Q)))
    assert np.array_equal(fault[regular] == 1.0, check.violations[regular])
    assert fault.any() == (name == "ansmc_itsm")
    c_check = load(table_i, "lyapunov_monitor")["certificate_check"]
    for k in np.linspace(0, n - 1, 7).astype(int):
        out = c_check(report.result.signals["s"][k], ds[k], M[k].reshape(3, 3, order="F"),
                      dM[k].reshape(3, 3, order="F"), report.result.x[k, 6:], dxc[k], W_star, report.zeta_N,
                      sigma, np.array([report.tol]))
        np.testing.assert_allclose(np.concatenate([np.ravel(o) for o in out]), [V[k], dV[k], margin[k], fault[k]],
                                   rtol=1e-12, atol=1e-15)


def test_certificate_markdown(runs) -> None:
    text = certificate_markdown([check_certificate(runs[k]) for k in sorted(runs)])
    assert text.count("\n| ansmc_") == 4
    assert "| no |" in text and "| yes |" in text


def test_custom_claim_is_checked(runs) -> None:
    """Any claim can be checked: the variant against the paper's eq. (28), V̇ ≤ −sᵀHs, Ω = {s = 0}.

    It holds too (measured: no sample breaks it): the leakage terms σ_K K̃ᵀγ⁻¹K̂ + σ_W tr(W̃Φ⁻¹Ŵᵀ)
    stay below the slack ζ_Nᵀ|s| − sᵀζ of the residual term, so the variant's V̇ ≤ 0 everywhere,
    not only outside its own Ω. The proposed controller breaks the same claim (its dead zone).
    """
    strict = Claim(np.full(3, 5.0), 0.0, 0.0, "eq. 28")
    variant = check_certificate(runs["ansmc_sigma", "continuous"], strict).summary()
    paper = check_certificate(runs["ansmc_itsm", "continuous"], strict).summary()
    assert variant["rho"] == 0.0 and variant["n_outside"] == variant["n_samples"]
    assert variant["n_inequality_violations"] == 0 and variant["holds"]
    assert paper["n_inequality_violations"] > 0.3 * paper["n_samples"] and not paper["holds"]
