"""Gains reach C: ``ansmc codegen --gains FILE`` and a robot's ``[gains.<controller>]`` tables.

The generated folder built with a non-default gains file differs from the default one only in
the gains (the C of that controller and of its closed loop, the defaults of its firmware
component, their headers' lists of gains and the README), and the compiled controller agrees with the CasADi functions built from the same
file.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from ansmc import cli
from ansmc.controllers import gains_from_toml, gains_tables, make_controller
from ansmc.export import generate, load
from ansmc.geometry import Geometry
from ansmc.runtime import CompilerNotFoundError, find_compiler

ROOT = Path(__file__).resolve().parents[1]
GAINS = 'controller = "smc"\nkappa = [1.3, 1.3, 1.3]\nH = 6.5\n'
NUMBER = re.compile(r"(?<![\w.])[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?f?(?![\w.])")

try:
    find_compiler()
    HAVE_CC = True
except CompilerNotFoundError:
    HAVE_CC = False


def _tree(root: Path) -> dict[str, str]:
    return {p.relative_to(root).as_posix(): p.read_text() for p in sorted(root.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def trees(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict[str, str], dict[str, str]]:
    tmp = tmp_path_factory.mktemp("gains")
    (tmp / "smc.toml").write_text(GAINS)
    for out, extra in (("default", []), ("custom", ["--gains", str(tmp / "smc.toml")])):
        assert cli.main(["codegen", "--real", "double", "--out", str(tmp / out), *extra]) == 0
    return _tree(tmp / "default" / "table_i"), _tree(tmp / "custom" / "table_i")


def test_only_the_gains_differ(trees: tuple[dict[str, str], dict[str, str]]) -> None:
    default, custom = trees
    assert set(default) == set(custom)
    changed = sorted(rel for rel in default if default[rel] != custom[rel])
    assert changed == [".ansmc-output.json", "README.md", "double/ansmc_closed_loop.c", "double/ansmc_closed_loop.h",
                       "double/ansmc_ctrl_smc.c", "double/ansmc_smc.c", "double/ansmc_smc.h"], changed
    # the firmware component: its default parameters are the gains, and nothing else changed
    a, b = default["double/ansmc_ctrl_smc.c"], custom["double/ansmc_ctrl_smc.c"]
    assert NUMBER.sub("#", a) == NUMBER.sub("#", b)
    pairs = {(x, y) for x, y in zip(NUMBER.findall(a), NUMBER.findall(b)) if x != y}
    assert {(float(x), float(y)) for x, y in pairs} == {(0.9, 1.3), (5.0, 6.5)}
    # the controller's C: the same code, the constants of the gains changed and nothing else
    a, b = default["double/ansmc_smc.c"], custom["double/ansmc_smc.c"]
    assert NUMBER.sub("#", a) == NUMBER.sub("#", b)
    pairs = {(x, y) for x, y in zip(NUMBER.findall(a), NUMBER.findall(b)) if x != y}
    assert {(float(x), float(y)) for x, y in pairs} == {(0.9, 1.3), (5.0, 6.5)}
    # the headers: the list of gains (and the closed loop's stack, as its constants fold differently)
    for rel in ("double/ansmc_smc.h", "double/ansmc_closed_loop.h"):
        diff = [(x, y) for x, y in zip(default[rel].splitlines(), custom[rel].splitlines()) if x != y]
        assert diff and all("kappa =" in x or "H =" in x or "compiled in" in x or "stack: at most" in x
                            for x, _ in diff), diff
    header = custom["double/ansmc_smc.h"]
    assert "*   kappa = (1.3, 1.3, 1.3)" in header and "*   H = (6.5, 6.5, 6.5)" in header
    assert "*   c = (10.0, 10.0, 10.0)" in header              # the file's other gains: the defaults
    assert "*   kappa = (0.9, 0.9, 0.9)" in default["double/ansmc_smc.h"]
    # the closed loop: the same operations (the README's table), the other controllers' rows equal
    rows = {which: [line for line in tree["README.md"].splitlines()
                    if line.startswith("| `") and "_closed_loop_step`" in line]
            for which, tree in (("default", default), ("custom", custom))}
    assert rows["default"] and len(rows["default"]) == len(rows["custom"])
    for x, y in zip(rows["default"], rows["custom"]):
        assert x.split("|")[-2] == y.split("|")[-2]                # operation counts
        assert x == y or "_smc_closed_loop_step`" in x


@pytest.mark.skipif(not HAVE_CC, reason="no C compiler")
def test_compiled_controller_agrees_with_casadi_from_the_same_file(tmp_path: Path) -> None:
    path = tmp_path / "smc.toml"
    path.write_text(GAINS)
    gains = gains_from_toml(path)
    geom = Geometry.table_i()
    compiled = load(geom, "smc", gains={"smc": gains})["smc_step"]
    reference = make_controller("smc", gains).step
    default = make_controller("smc").step
    rng = np.random.default_rng(5)
    differs = 0.0
    for _ in range(40):
        M = rng.normal(size=(3, 3))
        args = [np.zeros(0), *(rng.normal(size=3) for _ in range(5)), M @ M.T + 3 * np.eye(3),
                rng.normal(size=(3, 3)), np.array([1e-3])]
        ours = compiled(*args)
        for mine, ref in zip(ours, reference(*args)):
            np.testing.assert_allclose(np.ravel(mine), ref.full().ravel(), rtol=1e-13, atol=1e-13)
        differs = max(differs, float(np.max(np.abs(np.ravel(ours[0]) - default(*args)[0].full().ravel()))))
    assert differs > 0.1                                 # the file's gains, not the defaults


def test_a_robot_file_carries_gains_tables(tmp_path: Path) -> None:
    robot = (ROOT / "examples" / "geometries" / "table_i.toml").read_text()
    path = tmp_path / "robot.toml"
    path.write_text(robot + "\n[gains.smc]\nkappa = 1.3\n[gains.ansmc_itsm.rbf]\nPhi = 800\n")
    geom = Geometry.from_toml(path)
    tables = gains_tables(path)
    assert tables["smc"].kappa == (1.3, 1.3, 1.3) and tables["ansmc_itsm"].rbf.Phi == (800.0,) * 3
    assert geom.name == "table_i"
    path.write_text(robot + "\n[gains.smcc]\nkappa = 1.3\n")
    with pytest.raises(ValueError, match=r"\[gains.smcc\].*unknown controller 'smcc'.*did you mean 'smc'"):
        gains_tables(path)
    path.write_text(robot + "\n[gains.smc]\nkapa = 1.3\n")
    with pytest.raises(ValueError, match=r"robot.toml.*unknown key 'kapa'"):
        gains_tables(path)


def test_the_firmware_gets_the_robot_files_gains(tmp_path: Path) -> None:
    """``ansmc mcu --geometry FILE`` with ``[gains]``: the firmware's xc(0) from those gains, the same
    generated C as ``ansmc codegen`` with them, and the host simulation it compares with."""
    from ansmc import mcu

    robot = (ROOT / "examples" / "geometries" / "table_i.toml").read_text()
    path = tmp_path / "robot.toml"
    path.write_text(robot + "\n[gains.ansmc_itsm.adapt]\nK0 = 0.5\n")
    gains = gains_tables(path)
    default = mcu.render_firmware_sources(Geometry.table_i())["ansmc_scenario.h"]
    custom = mcu.render_firmware_sources(Geometry.table_i(), gains=gains)["ansmc_scenario.h"]
    changed = [(a, b) for a, b in zip(default.splitlines(), custom.splitlines()) if a != b]
    assert len(changed) == 1 and changed[0][0].startswith("#define ANSMC_SCN_ANSMC_ITSM_XC0")
    assert changed[0][1].endswith("ANSMC_R(0.5), ANSMC_R(0.5), ANSMC_R(0.5)}")
