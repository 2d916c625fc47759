"""Tests of the three controllers against an independent NumPy transcription of conventions §6."""

from __future__ import annotations

import math
import pickle
import re
from dataclasses import replace

import casadi as ca
import numpy as np
import pytest

from ansmc.controllers import (
    INPUT_NAMES,
    AdaptParams,
    ITSMGains,
    PIDGains,
    RBFParams,
    SMCGains,
    default_gains,
    from_dict,
    gains_from_toml,
    make_controller,
    names,
)
from ansmc.controllers import adaptive, rbf
from ansmc.controllers.reference import ref_law, ref_sigma

N_RANDOM = 250
RTOL = 1e-12


# ---------------------------------------------------------------------------------------------
# Helpers
# ---------------------------------------------------------------------------------------------


def random_inputs(rng, ctrl):
    """Random controller state and inputs; e up to ±2 rad so both exponent regimes occur."""
    tha = rng.uniform(-np.pi, np.pi, 3)
    thd = tha + rng.uniform(-2.0, 2.0, 3)
    dtha, dthd = rng.uniform(-3, 3, 3), rng.uniform(-3, 3, 3)
    ddthd = rng.uniform(-10, 10, 3)
    A = rng.normal(size=(3, 3))
    M = 0.05 * (A @ A.T + 0.1 * np.eye(3))
    C = 0.05 * rng.normal(size=(3, 3))
    xc = rng.uniform(-1, 1, ctrl.n_state)
    if ctrl.n_state:
        xc[ctrl.layout["K"]] = rng.uniform(0, 3, 3)
    return [xc, thd, dthd, ddthd, tha, dtha, M, C]


def evaluate(fun, args):
    return [np.array(v, dtype=float).ravel() for v in fun(*args)]


def assert_close(got, ref, what):
    scale = max(1.0, float(np.max(np.abs(ref)))) if ref.size else 1.0
    np.testing.assert_allclose(got, ref, rtol=RTOL, atol=RTOL * scale, err_msg=what)


@pytest.fixture(scope="module", params=names(paper_only=True))  # ref_law: the paper's
def ctrl(request):
    return make_controller(request.param)


# ---------------------------------------------------------------------------------------------
# Control laws
# ---------------------------------------------------------------------------------------------


def test_rate_matches_numpy_reference(ctrl):
    rng = np.random.default_rng(20240607)
    regimes, dead_zone = set(), set()
    for _ in range(N_RANDOM):
        args = random_inputs(rng, ctrl)
        got = evaluate(ctrl.rate, args)
        ref = ref_law(ctrl.name, ctrl.gains, *args)
        for key, g, r in zip(("tau", "dxc", "s", "f_hat"), got, ref):
            assert g.shape == r.shape, key
            assert_close(g, r, f"{ctrl.name}: {key}")
        regimes.update(np.abs(args[1] - args[4]) > 1)
        dead_zone.update(np.abs(ref[2]) > 2.0)
    assert regimes == {True, False}  # both exponent regimes were exercised
    assert dead_zone == {True, False}  # both sides of the K̂ dead zone were exercised


def test_a_pickled_controller_is_the_same_law(ctrl):
    """Pickled as its name and gains and rebuilt: the same layout, gains and outputs to the bit
    (a run travels to the figures' process this way)."""
    original = make_controller(ctrl.name, default_gains(ctrl.name))
    copy = pickle.loads(pickle.dumps(original))
    assert (copy.name, copy.gains, dict(copy.layout), copy.n_state) == \
        (original.name, original.gains, dict(original.layout), original.n_state)
    args = random_inputs(np.random.default_rng(5), original)
    for got, ref in zip(evaluate(copy.rate, args), evaluate(original.rate, args)):
        assert np.array_equal(got, ref)


def test_step_is_forward_euler(ctrl):
    rng = np.random.default_rng(7)
    for _ in range(20):
        args = random_inputs(rng, ctrl)
        h = rng.uniform(1e-4, 1e-2)
        tau, dxc, s, f_hat = evaluate(ctrl.rate, args)
        tau_k, xc_next, s_k, f_hat_k = evaluate(ctrl.step, [*args, h])
        np.testing.assert_allclose(xc_next, args[0] + h * dxc, rtol=1e-15, atol=1e-15)
        for a, b in ((tau, tau_k), (s, s_k), (f_hat, f_hat_k)):
            np.testing.assert_array_equal(a, b)


def test_common_signature():
    for name in names():
        c = make_controller(name)
        assert c.rate.name() == f"{name}_rate" and c.step.name() == f"{name}_step"
        assert tuple(c.rate.name_in()) == INPUT_NAMES
        assert c.rate.name_out() == ["tau", "dxc", "s", "f_hat"]
        assert tuple(c.step.name_in()) == (*INPUT_NAMES, "h")
        assert c.step.name_out() == ["tau", "xc_next", "s", "f_hat"]
        assert c.rate.size_in(0) == (c.n_state, 1)
        assert c.rate.size_in(6) == (3, 3) and c.rate.size_in(7) == (3, 3)
        assert c.rate.size_out(1) == (c.n_state, 1)
        assert not c.rate.has_free()


def test_zero_error_gives_zero_surface_and_no_switching(ctrl):
    rng = np.random.default_rng(3)
    th, dth, ddthd = rng.uniform(-1, 1, 3), rng.uniform(-1, 1, 3), rng.uniform(-1, 1, 3)
    M, C = np.diag([0.02, 0.03, 0.04]), 0.01 * rng.normal(size=(3, 3))
    xc = ctrl.initial_state()
    if ctrl.n_state:
        xc[ctrl.layout["K"]] = 5.0  # a switching gain that would show if sgn(0) were not 0
    tau, dxc, s, f_hat = evaluate(ctrl.rate, [xc, th, dth, ddthd, th, dth, M, C])
    np.testing.assert_array_equal(s, 0.0)
    np.testing.assert_allclose(tau, M @ ddthd + C @ dth + f_hat, rtol=1e-14, atol=1e-15)
    if ctrl.n_state:
        np.testing.assert_array_equal(dxc[ctrl.layout["integral"]], 0.0)
        np.testing.assert_array_equal(dxc[ctrl.layout["W"]], 0.0)
        np.testing.assert_array_equal(dxc[ctrl.layout["K"]], 0.0)


@pytest.mark.parametrize("eps", [1e-9, 1e-6, 1e-3])
def test_itsm_exact_zero_error_is_finite_and_uses_eps(eps):
    g = replace(default_gains("ansmc_itsm"), eps=eps)
    ctrl = make_controller("ansmc_itsm", g)
    rng = np.random.default_rng(11)
    tha = np.array([0.3, -0.2, 0.1])
    thd = tha + np.array([0.0, 0.5, -1.5])  # joint 0 exactly on target
    args = [ctrl.initial_state(), thd, np.array([0.75, 0.1, -0.2]), rng.uniform(-1, 1, 3),
            tha, np.array([0.25, 0.0, 0.0]), np.diag([0.02, 0.03, 0.04]), np.zeros((3, 3))]
    got = evaluate(ctrl.rate, args)
    assert all(np.all(np.isfinite(v)) for v in got)
    ref = ref_law("ansmc_itsm", g, *args)
    for key, a, b in zip(("tau", "dxc", "s", "f_hat"), got, ref):
        assert_close(a, b, key)
    # joint 0: |e|^q = 0 exactly, so s_0 = ė_0 and ż_0 = 0; B_0 = q c ε^(q−1) ė_0.
    assert got[2][0] == 0.5 and got[1][0] == 0.0
    B0 = g.q * g.c[0] * eps ** (g.q - 1) * 0.5
    tau0 = 0.02 * (args[3][0] + B0) + got[3][0] + 5.0 * 0.5  # M̂(θ̈d + B) + f̂ + H s; K̂ = 0
    assert got[0][0] == pytest.approx(tau0, rel=1e-12)


def test_itsm_exponent_regimes():
    ctrl = make_controller("ansmc_itsm")
    g = ctrl.gains
    e = np.array([1.5, 1.0, -0.5])  # p-regime, boundary (|e| = 1 is not > 1: q), q-regime
    xc = ctrl.initial_state()
    args = [xc, e, np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3), np.eye(3), np.zeros((3, 3))]
    tau, dxc, s, _ = evaluate(ctrl.rate, args)
    expected_s = 10.0 * np.array([1.5**1.6, 1.0, -(0.5**0.8)])
    np.testing.assert_allclose(s, expected_s, rtol=1e-14)
    expected_zdot = np.array([1.5**g.l, 1.0, -(0.5**g.r)])
    np.testing.assert_allclose(dxc[:3], expected_zdot, rtol=1e-14)


# ---------------------------------------------------------------------------------------------
# RBF network and adaptive gain
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("params, recurrence", [
    (RBFParams(), True),                                              # Table II: two exp calls
    (RBFParams(centers=(-1.0, -0.2, 0.0, 0.5, 1.3)), False),           # unequal spacing
    (RBFParams(width=0.05, centers=(-1.0, -0.5, 0.0, 0.5, 1.0)), False),  # nodes narrower than spacing
    (RBFParams(width=0.6, centers=tuple(np.linspace(-2.0, 2.0, 9))), True),
])
def test_rbf_activations_match_the_definition_on_every_path(params, recurrence):
    assert rbf._recurrence_applies(params, 6) is recurrence
    x = ca.SX.sym("x", 6)
    f = ca.Function("f", [x], [rbf.sigma(x, params)])
    n_exp = sum(f.instruction_id(k) == ca.OP_EXP for k in range(f.n_instructions()))
    assert n_exp == (2 if recurrence else params.n_nodes)
    rng = np.random.default_rng(11)
    for scale in (0.1, 1.0, 3.0):
        for _ in range(40):
            xv = rng.normal(0.0, scale, 6)
            np.testing.assert_allclose(np.array(f(xv)).ravel(), ref_sigma(xv, params), rtol=1e-12, atol=1e-300)
    # hostile magnitudes: finite, and zero where the definition underflows
    for xv in (np.full(6, 1e6), np.full(6, -1e6), np.array([1e300, -1e300, 0, 0, 0, 0])):
        out = np.array(f(xv)).ravel()
        assert np.all(np.isfinite(out)) and np.all(out == 0.0)


def test_rbf_shapes_and_weight_update():
    p = RBFParams()
    x, s = ca.SX.sym("x", 6), ca.SX.sym("s", 3)
    W = ca.SX.sym("W", 7, 3)
    sig = rbf.sigma(x, p)
    f = ca.Function("f", [x, s, W], [sig, rbf.output(W, sig), rbf.weight_rate(sig, s, p)])
    assert f.size_out(0) == (7, 1) and f.size_out(1) == (3, 1) and f.size_out(2) == (7, 3)
    rng = np.random.default_rng(5)
    for _ in range(50):
        xv, sv, Wv = rng.uniform(-2, 2, 6), rng.uniform(-3, 3, 3), rng.normal(size=(7, 3))
        sig_v, f_v, Wdot_v = (np.array(v) for v in f(xv, sv, Wv))
        ref_s = ref_sigma(xv, p)
        np.testing.assert_allclose(sig_v.ravel(), ref_s, rtol=RTOL)
        np.testing.assert_allclose(rbf.sigma_numpy(xv, p), ref_s, rtol=RTOL)
        np.testing.assert_allclose(f_v.ravel(), Wv.T @ ref_s, rtol=RTOL, atol=RTOL)
        np.testing.assert_allclose(
            Wdot_v, np.outer(ref_s, sv) @ np.diag(p.Phi), rtol=RTOL, atol=RTOL
        )
    # Gaussian with the minus sign: 1 at a centre, decaying away from it.
    at_centre = np.array(f(np.full(6, p.centers[2]), np.zeros(3), np.zeros((7, 3)))[0]).ravel()
    # (the recurrence over equally spaced centres is exact to a few ulp)
    assert at_centre[2] == pytest.approx(1.0, rel=1e-15) and np.all(at_centre <= 1.0 + 1e-15)
    far = np.array(f(np.full(6, 50.0), np.zeros(3), np.zeros((7, 3)))[0]).ravel()
    assert np.all(far < 1e-100)


def test_sigma_numpy_is_vectorised():
    p = RBFParams()
    X = np.random.default_rng(0).uniform(-1, 1, (4, 5, 6))
    out = rbf.sigma_numpy(X, p)
    assert out.shape == (4, 5, 7)
    np.testing.assert_allclose(out[2, 3], ref_sigma(X[2, 3], p), rtol=RTOL)


def test_adaptive_gain_dead_zone():
    a = AdaptParams(gamma=(0.1, 0.2, 0.3), lam=(2.0, 1.0, 0.5))
    s = ca.SX.sym("s", 3)
    f = ca.Function("k", [s], [adaptive.gain_rate(s, a)])
    inside = [[2.0, -1.0, 0.5], [0.0, 0.0, 0.0], [-1.999, 0.999, -0.499]]  # |s| <= lam
    for sv in inside:
        assert np.all(np.array(f(sv)).ravel() == 0.0)
    for sv in ([2.5, -1.5, 0.75], [-10.0, 3.0, -0.5000001]):
        expected = np.array(a.gamma) * np.abs(sv)
        np.testing.assert_array_equal(np.array(f(sv)).ravel(), expected)
    mixed = np.array(f([3.0, 0.5, -0.6])).ravel()
    np.testing.assert_array_equal(mixed, [0.1 * 3.0, 0.0, 0.3 * 0.6])


@pytest.mark.parametrize("name", ["ansmc_pid", "ansmc_itsm"])
def test_controller_K_rate_dead_zone(name):
    ctrl = make_controller(name)
    K = ctrl.layout["K"]
    th = np.zeros(3)
    base = [ctrl.initial_state(), th, None, th, th, th, np.eye(3), np.zeros((3, 3))]
    for de, expected in (([2.0, -2.0, 1.0], [0.0, 0.0, 0.0]), ([2.5, -3.0, 1.0], [0.25, 0.3, 0.0])):
        args = list(base)
        args[2] = np.array(de)  # e = 0, so s = ė exactly
        _, dxc, s, _ = evaluate(ctrl.rate, args)
        np.testing.assert_array_equal(s, de)
        np.testing.assert_allclose(dxc[K], expected, rtol=1e-15, atol=0.0)


# ---------------------------------------------------------------------------------------------
# State layout
# ---------------------------------------------------------------------------------------------


def test_initial_state_layout():
    smc = make_controller("smc")
    assert smc.n_state == 0 and smc.initial_state().shape == (0,) and dict(smc.layout) == {}
    for name in ("ansmc_pid", "ansmc_itsm"):
        ctrl = make_controller(name)
        assert ctrl.n_state == 27
        assert dict(ctrl.layout) == {"integral": slice(0, 3), "W": slice(3, 24), "K": slice(24, 27)}
        x0 = ctrl.initial_state()
        assert x0.shape == (27,)
        parts = ctrl.unpack(x0)
        np.testing.assert_array_equal(parts["integral"], 0.0)
        np.testing.assert_array_equal(parts["W"], 0.1 * np.eye(7, 3))
        np.testing.assert_array_equal(parts["K"], 0.0)
        # column-major vec(Ŵ): Ŵ[j, k] sits at 3 + j + 7 k
        np.testing.assert_array_equal(np.flatnonzero(x0), [3, 3 + 1 + 7, 3 + 2 + 14])


def test_initial_state_follows_gains_and_W_layout_is_column_major():
    g = PIDGains(rbf=RBFParams(W0=0.3), adapt=AdaptParams(K0=(1.0, 2.0, 3.0)))
    ctrl = make_controller("ansmc_pid", g)
    x0 = ctrl.initial_state()
    np.testing.assert_array_equal(ctrl.unpack(x0)["W"], 0.3 * np.eye(7, 3))
    np.testing.assert_array_equal(x0[24:], [1.0, 2.0, 3.0])
    # f̂ = Ŵᵀσ uses the same column-major layout as unpack()
    xc = x0.copy()
    W = np.arange(21.0).reshape((7, 3), order="F")
    xc[3:24] = W.ravel(order="F")
    z = np.zeros(3)
    e = np.array([0.1, -0.2, 0.3])
    _, _, _, f_hat = evaluate(ctrl.rate, [xc, e, z, z, z, z, np.eye(3), np.eye(3)])
    sig = ref_sigma(np.concatenate([e, z]), g.rbf)
    np.testing.assert_allclose(f_hat, ctrl.unpack(xc)["W"].T @ sig, rtol=RTOL)


def test_smaller_network_changes_state_size():
    g = ITSMGains(rbf=RBFParams(centers=(-0.5, 0.0, 0.5), W0=0.2))
    ctrl = make_controller("ansmc_itsm", g)
    assert ctrl.n_state == 3 + 9 + 3
    np.testing.assert_array_equal(ctrl.unpack(ctrl.initial_state())["W"], 0.2 * np.eye(3, 3))
    rng = np.random.default_rng(1)
    for _ in range(20):
        args = random_inputs(rng, ctrl)
        for key, a, b in zip("tau dxc s f_hat".split(), evaluate(ctrl.rate, args),
                             ref_law("ansmc_itsm", g, *args)):
            assert_close(a, b, key)


def test_c_code_generation(tmp_path):
    ctrl = make_controller("ansmc_itsm")
    cg = ca.CodeGenerator("ansmc_itsm_ctrl.c", {"with_header": True})
    cg.add(ctrl.rate)
    cg.add(ctrl.step)
    out = cg.generate(str(tmp_path) + "/")
    text = (tmp_path / "ansmc_itsm_ctrl.c").read_text()
    assert out and "ansmc_itsm_rate" in text and "ansmc_itsm_step" in text


# ---------------------------------------------------------------------------------------------
# Gains
# ---------------------------------------------------------------------------------------------


def test_default_gains_are_table_ii():
    smc = default_gains("smc")
    assert smc == SMCGains(c=(10.0,) * 3, kappa=(0.9,) * 3, H=(5.0,) * 3)
    pid, itsm = default_gains("ansmc_pid"), default_gains("ansmc_itsm")
    for g in (pid, itsm):
        assert g.c == (10.0,) * 3 and g.beta == (0.01,) * 3 and g.H == (5.0,) * 3
        assert g.rbf.width == 5.0 and g.rbf.Phi == (500.0,) * 3 and g.rbf.W0 == 0.1
        assert g.rbf.centers == (-0.75, -0.5, -0.25, 0.0, 0.25, 0.5, 0.75)
        assert g.adapt == AdaptParams(gamma=(0.1,) * 3, lam=(2.0,) * 3, K0=(0.0,) * 3)
    assert (itsm.p, itsm.q, itsm.l, itsm.r, itsm.eps) == (1.6, 0.8, 1.6, 0.8, 1e-9)


@pytest.mark.parametrize(
    "build, message",
    [
        (
            lambda: ITSMGains(c=(10.0, -1.0, 10.0)),
            "ITSMGains.c[1] must be positive and finite, got -1.0",
        ),
        (lambda: SMCGains(kappa=(0.9, 0.9, math.inf)), "SMCGains.kappa[2]"),
        (lambda: SMCGains(H=(5.0, 0.0, 5.0)), "SMCGains.H[1]"),
        (lambda: PIDGains(beta=(0.01, 0.01)), "PIDGains.beta must have 3 entries"),
        (lambda: PIDGains(c="10"), "PIDGains.c"),
        (lambda: ITSMGains(p=1.0), "ITSMGains.p must be > 1"),
        (lambda: ITSMGains(l=0.5), "ITSMGains.l must be > 1"),
        (lambda: ITSMGains(q=1.0), "ITSMGains.q must be in (0, 1)"),
        (lambda: ITSMGains(r=0.0), "ITSMGains.r must be in (0, 1)"),
        (lambda: ITSMGains(eps=0.0), "ITSMGains.eps"),
        (lambda: ITSMGains(eps=math.nan), "ITSMGains.eps"),
        (lambda: RBFParams(width=-5.0), "RBFParams.width"),
        (lambda: RBFParams(Phi=(500.0, -1.0, 500.0)), "RBFParams.Phi[1]"),
        (lambda: RBFParams(centers=()), "RBFParams.centers"),
        (lambda: AdaptParams(gamma=(0.1, 0.1, 0.0)), "AdaptParams.gamma[2]"),
        (lambda: AdaptParams(K0=(-1.0, 0.0, 0.0)), "AdaptParams.K0[0]"),
        (lambda: PIDGains(rbf={"width": 5.0}), "PIDGains.rbf must be a RBFParams"),
        (lambda: SMCGains(c=(True, 1.0, 1.0)), "SMCGains.c[0] must be a number"),
    ],
)
def test_gains_validation(build, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        build()


def test_scalar_gains_broadcast_and_lists_become_tuples():
    g = ITSMGains(c=12, H=[1, 2, 3])
    assert g.c == (12.0, 12.0, 12.0) and g.H == (1.0, 2.0, 3.0)
    assert all(isinstance(v, float) for v in g.H)


def test_from_dict_and_unknown_keys():
    g = from_dict("ansmc_itsm", {"c": [8, 9, 10], "eps": 1e-6, "rbf": {"Phi": 100}, "adapt": {}})
    assert g.c == (8.0, 9.0, 10.0) and g.eps == 1e-6 and g.rbf.Phi == (100.0,) * 3
    assert g.beta == (0.01,) * 3  # absent keys keep Table II values
    with pytest.raises(ValueError, match=r"unknown key 'kapa'.*did you mean 'kappa'"):
        from_dict("smc", {"kapa": 1.0})
    with pytest.raises(ValueError, match=r"unknown key 'widht' in \[ansmc_pid\] gains\.rbf"):
        from_dict("ansmc_pid", {"rbf": {"widht": 5.0}})
    with pytest.raises(ValueError, match=r"unknown key 'p'"):
        from_dict("ansmc_pid", {"p": 1.6})  # p belongs to the ITSM controller only
    with pytest.raises(ValueError, match=r"unknown controller 'ansmc_ism'.*'ansmc_itsm'"):
        from_dict("ansmc_ism", {})


def test_gains_from_toml(tmp_path):
    path = tmp_path / "g.toml"
    path.write_text(
        'controller = "ansmc_itsm"\nc = [10.0, 11.0, 12.0]\np = 1.5\n'
        "[rbf]\nwidth = 4.0\n[adapt]\nK0 = [0.5, 0.5, 0.5]\n"
    )
    g = gains_from_toml(path)
    assert isinstance(g, ITSMGains)
    assert g.c == (10.0, 11.0, 12.0) and g.p == 1.5 and g.rbf.width == 4.0
    assert g.adapt.K0 == (0.5,) * 3
    path.write_text('controller = "smc"\nkappa = [0.9, 0.9, 0.9]\nHH = 5.0\n')
    with pytest.raises(ValueError, match=r"unknown key 'HH'.*did you mean 'H'"):
        gains_from_toml(path)
    path.write_text("c = 10.0\n")
    with pytest.raises(ValueError, match="controller"):
        gains_from_toml(path)
    path.write_text('controller = "ansmc_itsm"\nq = 1.2\n')
    with pytest.raises(ValueError, match=re.escape("ITSMGains.q must be in (0, 1), got 1.2")):
        gains_from_toml(path)


def test_make_controller_rejects_mismatched_gains_and_names():
    with pytest.raises(ValueError, match="needs ITSMGains, got PIDGains"):
        make_controller("ansmc_itsm", PIDGains())
    with pytest.raises(ValueError, match="unknown controller 'SMC'"):
        make_controller("SMC")
