"""The examples (``>>>``) in the docstrings of the public API run and print what they show."""

from __future__ import annotations

import doctest
import importlib
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "docs" / "_ext"))

from ansmc_api import public_modules  # noqa: E402  (docs/_ext: the list the API reference documents)

FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE


def _tests(module: str) -> list[doctest.DocTest]:
    """The doctests of ``module``'s docstring and of every object in its ``__all__`` (methods included)."""
    mod = importlib.import_module(module)
    finder = doctest.DocTestFinder(exclude_empty=True)
    tests = [doctest.DocTestParser().get_doctest(mod.__doc__ or "", {}, module, mod.__file__, 0)]
    for name in mod.__all__:
        obj = getattr(mod, name)
        if callable(obj) or isinstance(obj, type):
            tests += finder.find(obj, f"{module}.{name}", module=False, globs={})
    return [t for t in tests if t.examples]


def _run(test: doctest.DocTest) -> doctest.TestResults:
    runner = doctest.DocTestRunner(optionflags=FLAGS)
    with np.printoptions(precision=8, suppress=True):
        return runner.run(test, out=sys.stdout.write)


@pytest.mark.parametrize("module", public_modules())
def test_docstring_examples_run(module: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)  # examples that write files write them here
    failures = []
    for test in _tests(module):
        result = _run(test)
        if result.failed:
            failures.append(test.name)
    assert not failures, f"docstring examples failed (output above): {', '.join(failures)}"


def test_the_api_has_examples() -> None:
    """Every public module shows at least one example, and the entry points each have their own."""
    names = {t.name for m in public_modules() for t in _tests(m)}
    for module in public_modules():
        assert any(n == module or n.startswith(module + ".") for n in names), f"{module} has no docstring example"
    for entry in ENTRY_POINTS:
        assert any(n == entry or n.startswith(entry + ".") for n in names), f"{entry} has no docstring example"


#: The functions and classes a user starts from: each must show an example.
ENTRY_POINTS = [
    "ansmc.Geometry", "ansmc.Geometry.from_toml", "ansmc.Robot", "ansmc.Robot.mass_matrix",
    "ansmc.Robot.forward_dynamics", "ansmc.kinematics.ik", "ansmc.kinematics.fk", "ansmc.kinematics.check_pose",
    "ansmc.derive.model_functions", "ansmc.derive.SymPyModel", "ansmc.controllers.make_controller",
    "ansmc.controllers.default_gains", "ansmc.controllers.gains_from_toml", "ansmc.sim.Scenario",
    "ansmc.sim.simulate", "ansmc.analysis.rms_errors", "ansmc.verify.skew_check", "ansmc.export.render",
    "ansmc.export.load", "ansmc.runtime.CModel", "ansmc.interop.linearize_plant", "ansmc.interop.mjcf_xml",
]
