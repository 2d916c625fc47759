"""Super-twisting control (`super_twisting`, not in the paper): the law, its gains rule, the
continuity of its torque (what it is for), a run, and its C.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from ansmc.controllers import SMCGains, get, make_controller, names
from ansmc.controllers.library.super_twisting import SuperTwistingGains
from ansmc.export import load
from ansmc.geometry import Geometry
from ansmc.runtime import CompilerNotFoundError, find_compiler
from ansmc.sim.closed_loop import simulate
from ansmc.sim.scenario import Scenario

try:
    find_compiler()
    HAVE_CC = True
except CompilerNotFoundError:
    HAVE_CC = False


def _inputs(rng: np.random.Generator) -> list[np.ndarray]:
    A = rng.normal(size=(3, 3))
    return [rng.normal(size=3), *(rng.normal(size=3) for _ in range(5)), A @ A.T + 3 * np.eye(3),
            rng.normal(size=(3, 3))]


def test_registered_as_a_baseline() -> None:
    kind = get("super_twisting")
    assert "super_twisting" in names() and "super_twisting" not in names(paper_only=True)
    assert kind.title == "STA (not in the paper)" and kind.lyapunov is None


def test_gains_rule_levant_with_the_smc_bound() -> None:
    """c and H are the SMC's; k1 = 1.5 sqrt(L), k2 = 1.1 L with L = kappa c of the SMC."""
    g, smc = SuperTwistingGains(), SMCGains()
    assert g.c == smc.c and g.H == smc.H
    L = smc.kappa[0] * smc.c[0]
    assert L == pytest.approx(9.0)
    assert g.k1 == pytest.approx((1.5 * math.sqrt(L),) * 3) and g.k2 == pytest.approx((1.1 * L,) * 3)
    with pytest.raises(ValueError, match=r"SuperTwistingGains.k2\[0\] must be positive"):
        SuperTwistingGains(k2=0.0)


def test_law_is_the_super_twisting_algorithm() -> None:
    g = SuperTwistingGains(c=(8.0, 10.0, 12.0), H=(4.0, 5.0, 6.0), k1=(4.0, 4.5, 5.0), k2=(9.0, 9.9, 11.0))
    ctrl = make_controller("super_twisting", g)
    c, H, k1, k2 = (np.array(getattr(g, k)) for k in ("c", "H", "k1", "k2"))
    rng = np.random.default_rng(12)
    for _ in range(50):
        v, thd, dthd, ddthd, tha, dtha, M, C = _inputs(rng)
        tau, dxc, s, f_hat = (o.full().ravel() for o in ctrl.rate(v, thd, dthd, ddthd, tha, dtha, M, C))
        e, de = thd - tha, dthd - dtha
        s_ref = de + c * e
        tau_ref = (M @ (ddthd + c * de) + C @ (dthd + c * e) + H * s_ref
                   + k1 * np.sqrt(np.abs(s_ref)) * np.sign(s_ref) + v)
        np.testing.assert_allclose(s, s_ref, rtol=1e-14, atol=1e-15)
        np.testing.assert_allclose(tau, tau_ref, rtol=1e-13, atol=1e-12)
        np.testing.assert_allclose(dxc, k2 * np.sign(s_ref), rtol=0)
        assert np.all(f_hat == 0)


def test_torque_is_continuous_where_the_smc_jumps() -> None:
    """Across s = 0 the SMC's torque jumps by 2 kappa; the super-twisting torque by O(sqrt|s|)."""
    sta, smc = make_controller("super_twisting"), make_controller("smc")
    zero, I3 = np.zeros(3), np.eye(3)
    jumps = {}
    for name, ctrl in (("sta", sta), ("smc", smc)):
        xc = np.zeros(ctrl.n_state)
        taus = [ctrl.rate(xc, zero, np.full(3, eps), zero, zero, zero, I3, 0 * I3)[0].full().ravel()
                for eps in (-1e-10, 1e-10)]
        jumps[name] = float(np.max(np.abs(taus[1] - taus[0])))
    assert jumps["smc"] == pytest.approx(2 * 0.9, rel=1e-6)
    assert jumps["sta"] < 2 * 4.5 * math.sqrt(1e-10) + 1e-8


def test_it_tracks_the_paper_scenario(table_i: Geometry) -> None:
    run = simulate(table_i, Scenario(controller="super_twisting", duration=10.0), backend="c")
    late = run.t >= 1.0
    assert np.max(np.abs(run.e[late])) < 0.01           # rad; measured: see docs/controllers.md
    assert np.all(np.isfinite(run.controller_state("v")))


@pytest.mark.skipif(not HAVE_CC, reason="no C compiler")
def test_compiled_c_agrees_with_casadi(table_i: Geometry) -> None:
    ctrl = make_controller("super_twisting")
    step = load(table_i, "super_twisting")["super_twisting_step"]
    rng = np.random.default_rng(6)
    for _ in range(50):
        args = [*_inputs(rng), np.array([1e-3])]
        for mine, ref in zip(step(*args), ctrl.step(*args)):
            np.testing.assert_allclose(np.ravel(mine), ref.full().ravel(), rtol=1e-13, atol=1e-13)
