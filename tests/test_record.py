"""The derivation record is fresh and reproducible; the CLI's derive and verify."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from ansmc import Geometry, cli
from ansmc.record import record_files
from ansmc.outputs import MARK
from ansmc.verify import Check
from conftest import EXAMPLES, ROOT


def test_committed_record_is_fresh(table_i: Geometry) -> None:
    committed = ROOT / "derivation" / table_i.name
    files = record_files(table_i)
    on_disk = {p.relative_to(committed).as_posix() for p in committed.rglob("*") if p.is_file()}
    assert on_disk - {MARK} == set(files), "derivation/table_i is stale: run `ansmc derive`"
    for path, data in files.items():
        assert (committed / path).read_bytes() == data, f"{path} is stale: run `ansmc derive`"


def test_record_content(table_i: Geometry) -> None:
    files = record_files(table_i)
    cert = json.loads(files["certificate.json"])
    assert all(cert["symbolic"].values())
    assert all(c["passed"] for c in cert["numeric"])
    manifest = json.loads(files["manifest.json"])
    assert manifest["geometry_hash"] == table_i.content_hash
    assert set(manifest["files"]) == set(files) - {"manifest.json"}
    text = files["README.md"].decode()
    for heading in ("## 2. Bodies", "## 4. Loop-closure constraints", "## 6. Reduction", "## 7. Skew-symmetry"):
        assert heading in text
    assert Geometry.from_dict(__import__("tomllib").loads(files["geometry.toml"].decode())) == table_i


def test_cli_derive_writes_record_for_a_geometry_file(tmp_path: Path) -> None:
    assert cli.main(["derive", "--geometry", str(EXAMPLES / "asymmetric.toml"), "--out", str(tmp_path)]) == 0
    assert (tmp_path / "asymmetric" / "functions" / "mass_matrix.casadi").is_file()


def test_cli_verify_exit_status(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture) -> None:
    assert cli.main(["verify", "--states", "100"]) == 0
    assert "PASS  skew_numeric" in capsys.readouterr().out
    monkeypatch.setattr("ansmc.verify.run_checks", lambda *a, **k: [Check("x", 1.0, 0.5, "forced failure")])
    assert cli.main(["verify"]) == 1
    assert "FAIL  x" in capsys.readouterr().out


def test_cli_reports_a_bad_geometry(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text((EXAMPLES / "table_i.toml").read_text().replace("mass = 1.1985", "mass = -1"))
    assert cli.main(["verify", "--geometry", str(bad)]) == 2
    assert "[platform].mass: must be positive" in capsys.readouterr().err


def test_python_dash_m_works() -> None:
    out = subprocess.run([sys.executable, "-m", "ansmc", "--help"], capture_output=True, text=True, check=True)
    assert "derive" in out.stdout and "verify" in out.stdout
