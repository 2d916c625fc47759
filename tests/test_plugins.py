"""A controller defined outside ``src/`` gets what the paper's controllers get.

``tests/plugins/toy_controller.py`` (a PID with feed-forward, see its docstring) is registered
from its file, as ``ansmc --controller-file`` does, and then: ``ansmc simulate`` runs it and
writes its Table III row (marked "not in the paper"), its group is generated to C, compiled, and
agrees with its CasADi functions, and ``ansmc sweep`` runs it in compiled C. Nothing in ``src/``
names it.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

from ansmc import cli
from ansmc.controllers import (ControllerType, from_dict, gains_from_toml, get, load_file, make_controller, names,
                               register, source_digest, unregister)
from ansmc.controllers.registry import FILES_VARIABLE
from ansmc.export import load
from ansmc.geometry import Geometry
from ansmc.runtime import CompilerNotFoundError, closed_loop_key, find_compiler
from ansmc.sim import Scenario

ROOT = Path(__file__).resolve().parents[1]
TOY = ROOT / "tests" / "plugins" / "toy_controller.py"

try:
    find_compiler()
    HAVE_CC = True
except CompilerNotFoundError:
    HAVE_CC = False
needs_cc = pytest.mark.skipif(not HAVE_CC, reason="no C compiler")


@pytest.fixture
def toy(monkeypatch: pytest.MonkeyPatch):
    """The toy controller registered for one test (and the plugin list of the environment restored)."""
    monkeypatch.delenv(FILES_VARIABLE, raising=False)
    (kind,) = load_file(TOY)
    yield kind
    unregister("toy")


def test_src_does_not_name_the_toy() -> None:
    hits = [p for p in (ROOT / "src").rglob("*.py") if re.search(r"\btoy\b", p.read_text(encoding="utf-8"), re.I)]
    assert hits == []
    assert "toy" not in names()


def test_load_file_registers_and_exports_to_children(toy: ControllerType) -> None:
    assert toy.name == "toy" and not toy.in_paper and names()[-1] == "toy"
    assert names(paper_only=True) == ("smc", "ansmc_pid", "ansmc_itsm")
    assert get("toy") is toy and toy.title == "toy PID (not in the paper)"
    assert os.environ[FILES_VARIABLE] == str(TOY.resolve())
    assert load_file(TOY) == (toy,) and os.environ[FILES_VARIABLE] == str(TOY.resolve())  # once
    code = "from ansmc.controllers import get; print(get('toy').label)"
    out = subprocess.run(["python3", "-c", code], capture_output=True, text=True, check=True,
                         env={**os.environ, "PYTHONPATH": str(ROOT / "src")})
    assert out.stdout.strip() == "toy PID"


def test_gains_table_and_validation(toy: ControllerType, tmp_path: Path) -> None:
    g = from_dict("toy", {"kp": 50})
    assert (g.kp, g.ki, g.kd) == (50.0, 10.0, 8.0)
    path = tmp_path / "toy.toml"
    path.write_text('controller = "toy"\nkd = 4.0\n')
    assert gains_from_toml(path).kd == 4.0
    with pytest.raises(ValueError, match="unknown key 'kpp'.*did you mean 'kp'"):
        from_dict("toy", {"kpp": 1})
    with pytest.raises(ValueError, match=r"ToyGains.ki must be positive"):
        from_dict("toy", {"ki": -1})
    ctrl = make_controller("toy", g)
    assert ctrl.n_state == 3 and list(ctrl.initial_state()) == [0.0, 0.0, 0.0]


def test_registry_rejects_bad_plugins(tmp_path: Path, toy: ControllerType) -> None:
    with pytest.raises(ValueError, match="a controller named 'toy' is registered already"):
        register(ControllerType(**{**toy.__dict__, "label": "another"}))
    bad = tmp_path / "bad.py"
    bad.write_text("CONTROLLERS = ['toy']\n")
    with pytest.raises(ValueError, match=r"bad.py: define CONTROLLERS, a tuple of ansmc.controllers.ControllerType"):
        load_file(bad)
    broken = tmp_path / "broken.py"
    broken.write_text("import not_a_module_anywhere\n")
    with pytest.raises(ValueError, match=r"broken.py: ModuleNotFoundError"):
        load_file(broken)
    with pytest.raises(ValueError, match="no such file"):
        load_file(tmp_path / "missing.py")
    with pytest.raises(ValueError, match="controller name 'Toy-2'"):
        ControllerType(**{**toy.__dict__, "name": "Toy-2"})


def test_cli_reports_a_bad_plugin_in_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                              monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv(FILES_VARIABLE, raising=False)
    assert cli.main(["--controller-file", str(tmp_path / "nope.py"), "simulate"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"ansmc: error: controller file {tmp_path / 'nope.py'}: no such file"]


def test_simulate_and_table_iii_row(toy: ControllerType, tmp_path: Path) -> None:
    out = tmp_path / "run"
    assert cli.main(["--controller-file", str(TOY), "simulate", "--controller", "toy", "--duration", "2",
                     "--out", str(out)]) == 0
    table = json.loads((out / "table3.json").read_text())
    row = table["controllers"]["toy"]
    assert row["in_paper"] is False and row["gains"] == {"kp": 40.0, "ki": 10.0, "kd": 8.0}
    assert all(0 < e < 0.05 for e in row["E"])            # it tracks (RMS error over 1..2 s, rad)
    assert "| toy PID (not in the paper) |" in (out / "table3.md").read_text()
    assert "| – | – | – | not in the paper |" in (out / "table3.md").read_text()
    assert (out / "fig5_xy.png").stat().st_size > 0 and not (out / "fig9_uncertainty.png").exists()


@needs_cc
def test_compiled_c_agrees_with_casadi(toy: ControllerType) -> None:
    geom = Geometry.table_i()
    ctrl = make_controller("toy")
    compiled = load(geom, "toy")
    rng = np.random.default_rng(3)
    for _ in range(50):
        M = rng.normal(size=(3, 3))
        args = [rng.normal(size=3), *(rng.normal(size=3) for _ in range(5)), M @ M.T + 3 * np.eye(3),
                rng.normal(size=(3, 3)), np.array([1e-3])]
        ours = compiled["toy_step"](*args)
        ref = [o.full().ravel() for o in ctrl.step(*args)]
        for mine, theirs in zip(ours, ref):
            np.testing.assert_allclose(np.ravel(mine), theirs, rtol=1e-13, atol=1e-13)


@needs_cc
def test_sweep_runs_the_toy(toy: ControllerType, tmp_path: Path) -> None:
    out = tmp_path / "sweep"
    assert cli.main(["--controller-file", str(TOY), "sweep", "--preset", "quick", "--controllers", "toy", "smc",
                     "--runs", "4", "--workers", "2", "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["runs"] == 4
    assert set(summary["controllers"]) == {"toy", "smc"}
    toy = summary["controllers"]["toy"]
    assert toy["runs"] >= 2 and toy["runs"] + summary["controllers"]["smc"]["runs"] == 4
    assert toy["nominal"]["stable"] and 0 < toy["nominal"]["rms"] < 0.05


def test_an_edited_plugin_gets_a_new_cache_key(toy: ControllerType, tmp_path: Path) -> None:
    """The compiled loop of a plugin controller is keyed on the plugin's file: editing its law
    compiles it again instead of running the old library; the paper's controllers are not
    affected by which plugins are loaded."""
    geom = Geometry.table_i()
    scenario = Scenario(controller="toy", duration=0.1)
    before, smc_before = closed_loop_key(geom, scenario), closed_loop_key(geom, Scenario(controller="smc"))
    edited = tmp_path / "toy_controller.py"
    edited.write_text(TOY.read_text() + "\n# an edit\n")
    unregister("toy")
    load_file(edited)
    assert closed_loop_key(geom, scenario) != before
    assert closed_loop_key(geom, Scenario(controller="smc")) == smc_before
    assert source_digest("toy") != source_digest("smc")
