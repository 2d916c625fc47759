"""The import graph runs one way: the layers contract of ``pyproject.toml`` holds.

``lint-imports`` (import-linter) reads ``[tool.importlinter]``; a module importing from a
layer above its own breaks the contract and this test, with import-linter's explanation
(the chain of imports) in the failure message.
"""

from __future__ import annotations

import ast
import os
import shutil
import subprocess
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "ansmc"


def _lint(config: Path | None = None) -> subprocess.CompletedProcess[str]:
    exe = shutil.which("lint-imports")
    if exe is None:
        pytest.fail("lint-imports not found: python3 -m pip install import-linter")
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    args = [exe, "--no-cache"] + ([] if config is None else ["--config", str(config)])
    return subprocess.run(args, cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)


def test_layers_contract_is_kept() -> None:
    result = _lint()
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Contracts: 1 kept, 0 broken." in result.stdout


def test_every_package_module_is_in_a_layer() -> None:
    """A new top-level module or package must be placed in the order, or it escapes the contract."""
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["importlinter"]
    (contract,) = config["contracts"]
    listed = {name.strip() for layer in contract["layers"] for name in layer.replace(":", "|").split("|")}
    present = {p.stem for p in SRC.glob("*.py") if p.stem not in ("__init__", "__main__")}
    present |= {p.name for p in SRC.iterdir() if (p / "__init__.py").is_file()}
    assert present - listed == set(), f"add these to the layers of pyproject.toml: {sorted(present - listed)}"


def test_a_broken_contract_fails(tmp_path: Path) -> None:
    """The check is live: the same layers with kinematics above geometry (the other way round) break."""
    text = (ROOT / "pyproject.toml").read_text()
    swapped = text.replace('    "geometry",\n    "kinematics",\n', '    "kinematics",\n    "geometry",\n')
    assert swapped != text
    config = tmp_path / "pyproject.toml"
    config.write_text(swapped)
    result = _lint(config)
    assert result.returncode != 0
    assert "ansmc.kinematics is not allowed to import ansmc.geometry" in result.stdout \
        or "ansmc.geometry is not allowed to import ansmc.kinematics" in result.stdout, result.stdout


def test_no_import_inside_a_function_reaches_into_ansmc_below_cli() -> None:
    """Imports of ansmc modules sit at the top of the module, except the few listed with their reason."""
    # start-up time only (see the comments); __main__ loads the CLI after installing the signal handlers;
    # the figure server loads matplotlib's figure modules in its own process, never in the command's
    allowed = {("cli", None), ("robot", "ansmc.derive.numeric"), ("__main__", "ansmc.cli"),
               ("analysis.figure_server", None)}
    found = []
    for path in sorted(SRC.rglob("*.py")):
        module = path.relative_to(SRC).with_suffix("").as_posix().replace("/", ".")
        for node in ast.walk(ast.parse(path.read_text())):
            if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                continue
            for inner in ast.walk(node):
                if isinstance(inner, ast.ImportFrom) and (inner.level or (inner.module or "").startswith("ansmc")):
                    target = inner.module if not inner.level else f".{inner.module}"
                    if (module, None) not in allowed and (module, target) not in allowed:
                        found.append(f"{module}: {target} (line {inner.lineno})")
    assert found == [], found
