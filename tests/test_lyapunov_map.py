"""The Lyapunov map (ansmc.sweep.certificate) and its command: the small grid re-run end to end."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from ansmc import Geometry
from ansmc.analysis.lyapunov import lyapunov_monitor
from ansmc.cli import main
from ansmc.sim.closed_loop import simulate
from ansmc.sweep.certificate import (
    MAP_PANELS,
    SMALL_PANELS,
    DesignPoint,
    Panel,
    compile_count,
    evaluate,
    points,
)


def test_design_points_and_compile_count() -> None:
    design = points(MAP_PANELS)
    assert len(design) == len(set(design))                       # shared points run once
    # K̂(0) is the initial state only: the dead zone x K̂(0) panel needs one library per λ and mode
    dead_zone = points(MAP_PANELS[:1])
    assert compile_count(dead_zone) == 2 * len(MAP_PANELS[0].x_levels)
    assert compile_count(design) < len(design)
    point = DesignPoint(mode="sampled", lam=1e-4, K0=2.0)
    gains = point.scenario().gains
    assert gains.adapt.lam == (1e-4,) * 3 and gains.adapt.K0 == (2.0,) * 3 and gains.rbf.Phi == (500.0,) * 3


def test_bad_design_is_one_clear_error() -> None:
    with pytest.raises(ValueError, match="unknown mode 'hold'"):
        DesignPoint(mode="hold")
    with pytest.raises(ValueError, match="lam must be a finite number"):
        DesignPoint(lam=float("nan"))
    with pytest.raises(ValueError, match=r"AdaptParams.lam\[0\] must be positive"):
        DesignPoint(lam=0.0).scenario()
    with pytest.raises(ValueError, match="unknown design key 'c'"):
        Panel("p", "c", (1.0,), "lam", (1.0,))


def test_a_row_is_the_monitor_of_the_run(table_i: Geometry) -> None:
    """evaluate() reports the monitor's share of the same run (independently simulated here)."""
    point = DesignPoint(mode="sampled", lam=1e-3, duration=2.0)
    row = evaluate(table_i, point)
    report = lyapunov_monitor(table_i, simulate(table_i, point.scenario(), backend="c"))
    assert row["fraction_vdot_nonpositive"] == report.fraction_nonpositive
    assert row["zeta_N_max"] == pytest.approx(float(max(report.zeta_N)), rel=1e-12)
    assert row["paper_claim_holds"] is False and not row["diverged"]


def test_small_map_command(tmp_path: Path) -> None:
    """``ansmc lyapunov-map --small``: the two-point grid (λ = 1e-3 and 2) in both modes, the figure, the
    certificate check of both controllers, and the sections of the pages given with --readme."""
    out = tmp_path / "docs" / "lyapunov_map"
    pages = {name: tmp_path / "docs" / f"{name}.md" for name in ("lyapunov_map", "lyapunov")}
    readme = tmp_path / "README.md"
    out.parent.mkdir(parents=True)
    pages["lyapunov_map"].write_text("# map\n<!-- BEGIN lyapunov-map -->\n<!-- END lyapunov-map -->\n")
    pages["lyapunov"].write_text("# page\n<!-- BEGIN certificate -->\n<!-- END certificate -->\n")
    readme.write_text("# ansmc\n<!-- BEGIN certificate-summary -->\n<!-- END certificate-summary -->\n")
    assert main(["lyapunov-map", "--small", "--out", str(out), "--workers", "1", "--readme", str(pages["lyapunov_map"]),
                 "--readme", str(pages["lyapunov"]), "--readme", str(readme)]) == 0
    rows = json.loads((out / "map.json").read_text())["rows"]
    assert len(rows) == 4 and (out / f"{SMALL_PANELS[0].name}.png").stat().st_size > 10_000
    share = {(r["mode"], r["lam"]): r["fraction_vdot_nonpositive"] for r in rows}
    for mode in ("continuous", "sampled"):
        # a smaller dead zone lets K̂ adapt and raises the share (measured: 74-76 % against 49-50 %)
        assert share[mode, 1e-3] > share[mode, 2.0] + 0.1
        assert 0.3 < share[mode, 2.0] < 0.7
    checks = json.loads((out / "certificate.json").read_text())
    assert [c["holds"] for c in checks] == [False, False, True, True]   # ansmc_itsm, then ansmc_sigma
    assert "| 0 | 0.001 |" in pages["lyapunov_map"].read_text()
    assert "](lyapunov_map/dead_zone.png)" in pages["lyapunov_map"].read_text()
    assert pages["lyapunov"].read_text().count("| ansmc_sigma |") == 2
    # the README's glance: the paper's controller and the variant, both modes, their V̇ shares
    glance = readme.read_text()
    assert glance.count("| ANSMC-ITSM, proposed") == 2 and glance.count("| ANSMC-σ, certified variant") == 2
    assert f"| {checks[2]['fraction_vdot_nonpositive']:.1%} |" in glance
