"""`ansmc generate`: every example robot end to end, against Pinocchio; refusals; caching."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from ansmc import Geometry, GeometryError, cli, pipeline
from ansmc.derive.casadi_model import model_functions
from ansmc.errors import NonFiniteOutputError
from ansmc.kinematics import sample_workspace
from ansmc.pipeline import generate_robot
from conftest import EXAMPLES
from engines import consistent_state

EXAMPLE_FILES = sorted(EXAMPLES.glob("*.toml"))


@pytest.fixture(autouse=True)
def _private_cache(tmp_path_factory: pytest.TempPathFactory, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ANSMC_CACHE", str(tmp_path_factory.getbasetemp() / "ansmc_cache"))


def test_there_are_the_five_kinds_of_example() -> None:
    names = {p.stem for p in EXAMPLE_FILES}
    assert {"table_i", "larger", "asymmetric_base", "nonuniform_masses", "mixed_branch"} <= names
    larger = Geometry.from_toml(EXAMPLES / "larger.toml")
    assert (larger.active_link.length, larger.passive_link.length, larger.platform.circumradius) == (0.4, 0.6, 0.2)


@pytest.mark.parametrize("path", EXAMPLE_FILES, ids=lambda p: p.stem)
def test_every_example_regenerates_and_agrees_with_pinocchio(path: Path, tmp_path: Path) -> None:
    result = generate_robot(path, tmp_path / "out", use_cache=False)
    assert result.passed, [c for c in result.checks if not c.passed]
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    assert report["passed"] and {c["name"] for c in report["checks"]} >= {
        "workspace", "skew_symbolic", "skew_numeric", "spd", "energy", "compiled_c_double", "smoke_closed_loop"}
    geom = Geometry.from_toml(path)
    assert (tmp_path / "out" / "derivation" / geom.name / "manifest.json").is_file()
    assert (tmp_path / "out" / "generated" / geom.name / "double" / "ansmc_model.h").is_file()
    # The regenerated model against a third-party engine built from the same file.
    pinocchio = pytest.importorskip("engines.pinocchio_3rrr", reason="pin (Pinocchio) not installed")
    fns = model_functions(geom)
    rng = np.random.default_rng(7)
    for X in sample_workspace(geom, 100, rng):
        v = rng.normal(0.0, 1.0, 3)
        q, dq = consistent_state(geom.to_dict(), X, v)
        M_ref, bias_ref = pinocchio.active_joint_dynamics(geom.to_dict(), q, dq)
        M = fns["mass_matrix"](X).full()
        bias = (fns["coriolis_matrix"](X, v).full() @ v)
        assert np.max(np.abs(M - M_ref)) <= 1e-9 * np.max(np.abs(M_ref))
        assert np.max(np.abs(bias - bias_ref)) <= 1e-9 * np.max(np.abs(bias_ref))


def test_unchanged_robot_is_cached_and_a_changed_one_is_rederived(tmp_path: Path) -> None:
    path = tmp_path / "robot.toml"
    # A name of its own: the other tests have cached the example robots already.
    path.write_text((EXAMPLES / "table_i.toml").read_text().replace('name = "table_i"', 'name = "cache_probe"'))
    first = generate_robot(path, tmp_path / "a")
    again = generate_robot(path, tmp_path / "b")
    assert not first.cached and again.cached and again.passed
    assert (tmp_path / "b" / "report.json").read_bytes() == (tmp_path / "a" / "report.json").read_bytes()
    path.write_text(path.read_text().replace("mass = 1.1985", "mass = 1.2"))
    assert not generate_robot(path, tmp_path / "c").cached


def _refused(tmp_path: Path, text: str, message: str, capsys: pytest.CaptureFixture) -> None:
    path = tmp_path / "robot.toml"
    path.write_text(text)
    out = tmp_path / "out"
    assert cli.main(["generate", "--geometry", str(path), "--out", str(out)]) == 2
    assert message in capsys.readouterr().err or pytest.fail(message)
    assert not out.exists(), "nothing may be written when the input is refused"
    with pytest.raises(GeometryError):
        generate_robot(path, out)
    assert not out.exists()


TABLE_I = (EXAMPLES / "table_i.toml").read_text()


@pytest.mark.parametrize(("old", "new", "message"), [
    ("home = [0.25,", "home = [0.6,", "cannot reach"),                                     # unreachable home
    ("branch = [1, 1, 1]", "branch = [1, 1]", "[kinematics].branch: must have 3 entries, got 2"),
    ("[0.5, 0.0]", "[0.0, 0.0]", "joints A1 and A2 coincide"),                          # degenerate base
    ("length = 0.2\nmass = 0.5028", "length = 0.0\nmass = 0.5028", "[active_link].length: must be positive"),
    ("mass = 1.1985", "mass = nan", "[platform].mass: must be finite, got nan"),
    ("inertia = 0.0019971", "inertia = inf", "[active_link].inertia: must be finite, got inf"),
    ("home = [0.25, 0.14433756729740643, 0.0]", "home = [0.25, 0.14433756729740643, 0.73]",
     "near a parallel singularity: inverse condition number"),                           # singular home
])
def test_refusals_name_the_problem_and_write_nothing(tmp_path: Path, old: str, new: str, message: str,
                                                     capsys: pytest.CaptureFixture) -> None:
    assert old in TABLE_I
    _refused(tmp_path, TABLE_I.replace(old, new, 1), message, capsys)


def test_refusal_of_a_reference_leaving_the_workspace(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    _refused(tmp_path, TABLE_I + "\n[trajectory]\nradius = 0.2\n", "cannot reach the path at t = ", capsys)


def test_refusal_of_a_reference_near_a_singularity(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    # The paper's circle turned to phi = 0.7 rad passes the parallel singularity at phi ~ 0.727.
    _refused(tmp_path, TABLE_I + "\n[trajectory]\nphi = 0.7\n",
             "the path comes near a parallel singularity at t = ", capsys)


def test_refusal_of_a_malformed_trajectory_table(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    _refused(tmp_path, TABLE_I + "\n[trajectory]\nradius = \"big\"\n", "[trajectory].radius: must be a number, got str",
             capsys)


def test_float_build_of_a_mixed_branch_robot(tmp_path: Path) -> None:
    result = generate_robot(EXAMPLES / "mixed_branch.toml", tmp_path / "out", real="float", use_cache=False)
    assert result.passed
    assert (tmp_path / "out" / "generated" / "mixed_branch" / "float" / "ansmc_model.c").is_file()


def test_a_late_failure_is_a_fail_row_not_a_traceback(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                     capsys: pytest.CaptureFixture) -> None:
    """A robot that passes every input check and the verification but whose closed loop diverges
    (what masses of 1e300 or a home pose at the edge of the workspace once did: NonFiniteOutputError
    and no report) gets its report with a FAIL row naming the error, exit status 1, and no cache entry."""
    def diverging(geom: Geometry, traj: object) -> None:
        raise NonFiniteOutputError("the closed-loop state is not finite at t = 0.42 s")

    monkeypatch.setattr(pipeline, "_smoke", diverging)
    out = tmp_path / "out"
    assert cli.main(["generate", "--geometry", str(EXAMPLES / "table_i.toml"), "--no-cache", "--out", str(out)]) == 1
    printed = capsys.readouterr()
    assert "FAIL  smoke_closed_loop" in printed.out and "Traceback" not in printed.err
    report = json.loads((out / "report.json").read_text())
    row = {c["name"]: c for c in report["checks"]}["smoke_closed_loop"]
    assert not report["passed"] and not row["passed"] and row["value"] is None
    assert "NonFiniteOutputError: the closed-loop state is not finite at t = 0.42 s" in row["detail"]
    assert "| `smoke_closed_loop` | inf | 0.001 | **no** |" in (out / "report.md").read_text()
    assert all(c["passed"] for c in report["checks"] if c["name"] != "smoke_closed_loop")
