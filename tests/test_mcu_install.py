"""``ansmc mcu`` from an installed package: a wheel built from the checkout, installed into a
temporary folder, run from outside the repository (the firmware sources are package data)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from ansmc import mcu
from conftest import share_firmware_caches

ROOT = Path(__file__).resolve().parents[1]


def _python(prefix: Path, cwd: Path, *args: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(prefix), "ANSMC_CACHE": str(cwd / "cache")}
    return subprocess.run([sys.executable, *args], cwd=cwd, env=env, capture_output=True, text=True, check=False)


def test_mcu_runs_from_an_installed_wheel(tmp_path: Path) -> None:
    missing = mcu.missing_packages(mcu.resolve_targets(["m4f"]))
    if missing:
        pytest.skip(f"apt-get install -y {' '.join(missing)}")
    wheels, prefix = tmp_path / "wheels", tmp_path / "site"
    built = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(wheels), str(ROOT)],
                           capture_output=True, text=True, check=False)
    assert built.returncode == 0, built.stderr[-2000:]
    (wheel,) = wheels.glob("ansmc-*.whl")
    installed = subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(prefix),
                                str(wheel)], capture_output=True, text=True, check=False)
    assert installed.returncode == 0, installed.stderr[-2000:]
    where = _python(prefix, tmp_path, "-c", "import ansmc.mcu as m; print(m.firmware_dir())")
    assert where.stdout.strip() == str(prefix / "ansmc" / "_firmware"), where.stderr
    assert (prefix / "ansmc" / "_firmware" / "port" / "rv32imafc" / "target.mk").is_file()
    helped = _python(prefix, tmp_path, "-m", "ansmc", "mcu", "--help")
    assert helped.returncode == 0 and "--target" in helped.stdout, helped.stderr
    # One build from outside the repository: the C generated and the sources copied into the
    # cache's work folder, not into the installed package (the firmware's caches: the session's).
    share_firmware_caches(tmp_path / "cache")
    ran = _python(prefix, tmp_path, "-m", "ansmc", "mcu", "--json", "--target", "m4f", "--controller", "ansmc_itsm",
                  "--precision", "float", "--steps", "50")
    assert ran.returncode == 0, ran.stderr[-3000:]
    assert '"bit_identical": true' in ran.stdout
    (work,) = (tmp_path / "cache" / "mcu").glob("table_i-*")
    assert (work / "build" / "m4f" / "ansmc_itsm_float.log").is_file()
    assert not (prefix / "ansmc" / "_firmware" / "build").exists()
