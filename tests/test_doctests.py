"""The examples (``>>>``) in the docstrings of the public API run and print what they show.

Every public name (each entry of a public module's ``__all__`` that is a function or a class,
and every public method and property of those classes) has an ``Examples`` section with at
least one doctest. The examples run here, fast (each well under 0.2 s) and in a temporary
directory; the few listed in :data:`NOT_RUN` are skipped by default because they need a C
compiler, QEMU or a SymPy derivation of the whole robot. ``ANSMC_DOCTESTS=all`` runs those too.
"""

from __future__ import annotations

import dataclasses
import doctest
import importlib
import inspect
import os
import sys
import typing
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "docs" / "_ext"))

from ansmc_api import public_modules  # noqa: E402  (docs/_ext: the list the API reference documents)

FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE
RUN_ALL = os.environ.get("ANSMC_DOCTESTS") == "all"

#: Examples the default run skips, with the reason (``ANSMC_DOCTESTS=all`` runs them). A name
#: covers its methods. Keep this short: an example that can be made fast belongs in the run.
NOT_RUN = {
    # SymPy derivation of the whole robot (conventions §2); tests/test_dynamics.py, test_skew.py
    # and test_regressor.py check the results.
    "ansmc.derive.derive": "derives the full model symbolically, about 2.5 s",
    "ansmc.derive.SymbolicModel": "shows derive()'s result, about 2.5 s",
    "ansmc.derive.SymPyModel": "derive() and a lambdify of M_q, C_q, Phi_q, about 3.5 s",
    "ansmc.derive.prove_skew_symmetry": "derive() and the symbolic proof, about 3.5 s",
    "ansmc.derive.symbolic_regressor": "the SymPy regressor, about 4 s",
    "ansmc.derive.SymPyRegressor": "symbolic_regressor() and a SymPyModel, about 5 s",
    "ansmc.verify.run_checks": "every check of `ansmc verify`, both SymPy routes, about 8 s",
    "ansmc.sim.simulate_numpy": "evaluates the SymPyModel at every stage, about 5 s for 10 steps",
    "ansmc.interop.closed_loop_response": "SciPy's solve_ivp through python-control's callbacks, 0.6 s",
    "ansmc.analysis.run_cases": "starts a process pool and simulates in it, 0.4 s",
    "ansmc.analysis.reproduction_report": "starts a process pool and simulates five cases in it, 0.7 s",
    # cvxpy's consistent estimate (about 1 s) inside identify (1.5 s); tests/test_identify.py covers them.
    "ansmc.identify.consistent": "solves the two cvxpy programs, about 1 s",
    "ansmc.identify.identify": "runs the whole identification, about 1.5 s",
    "ansmc.identify.Identification": "runs identify(), about 1.5 s",
    "ansmc.identify.accuracy": "runs identify(), about 1.5 s",
    "ansmc.identify.write_report": "runs identify(), about 1.5 s, and draws a figure",
    # A C compiler (the doctests run with none; tests/test_runtime.py covers these).
    "ansmc.export.load": "compiles the group's C",
    "ansmc.runtime.CModel": "compiles the model's C",
    "ansmc.verify.energy_check": "a fixed 1 s ode5 run at 1 ms, 0.6 s (free_motion_energy shows it shorter)",
}


def _is_alias(obj: object) -> bool:
    """A typing alias (``Product = Callable[...]``): data, not a function to show."""
    return typing.get_origin(obj) is not None


def public_objects() -> dict[str, object]:
    """Every public function and class by qualified name (first spelling of each object), and
    every public method and property of those classes."""
    found: dict[str, object] = {}
    seen: set[int] = set()
    for module in public_modules():
        mod = importlib.import_module(module)
        for name in mod.__all__:
            obj = getattr(mod, name)
            if not callable(obj) or _is_alias(obj) or id(obj) in seen:
                continue
            seen.add(id(obj))
            found[f"{module}.{name}"] = obj
            if not inspect.isclass(obj):
                continue
            fields = {f.name for f in dataclasses.fields(obj)} if dataclasses.is_dataclass(obj) else set()
            for attr, member in vars(obj).items():
                if attr.startswith("_") or attr in fields:
                    continue
                if isinstance(member, (staticmethod, classmethod)):
                    member = member.__func__
                if isinstance(member, property):
                    member = member.fget
                if inspect.isfunction(member):
                    found[f"{module}.{name}.{attr}"] = member
    return found


def _tests(module: str) -> list[doctest.DocTest]:
    """The doctests of ``module``'s docstring and of every object in its ``__all__`` (methods included)."""
    mod = importlib.import_module(module)
    finder = doctest.DocTestFinder(exclude_empty=True)
    tests = [doctest.DocTestParser().get_doctest(mod.__doc__ or "", {}, module, mod.__file__, 0)]
    for name in mod.__all__:
        obj = getattr(mod, name)
        if callable(obj) and not _is_alias(obj):
            tests += finder.find(obj, f"{module}.{name}", module=False, globs={})
    return [t for t in tests if t.examples]


def _not_run(name: str) -> bool:
    return any(name == skip or name.startswith(skip + ".") for skip in NOT_RUN)


def _run(test: doctest.DocTest) -> doctest.TestResults:
    runner = doctest.DocTestRunner(optionflags=FLAGS)
    with np.printoptions(precision=8, suppress=True):
        return runner.run(test, out=sys.stdout.write)


@pytest.mark.parametrize("module", public_modules())
def test_docstring_examples_run(module: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)  # examples that write files write them here
    monkeypatch.setenv("ANSMC_CACHE", str(tmp_path / "cache"))  # and compiled libraries, with ANSMC_DOCTESTS=all
    if not RUN_ALL:
        # No example compiles C (a cache miss costs seconds, and CI starts with an empty cache):
        # with no compiler the compiled paths fall back to CasADi or raise; those that need one
        # are in NOT_RUN.
        monkeypatch.setenv("CC", "ansmc-doctests-have-no-c-compiler")
    failures = []
    for test in _tests(module):
        if _not_run(test.name) and not RUN_ALL:
            continue
        result = _run(test)
        if result.failed:
            failures.append(test.name)
    assert not failures, f"docstring examples failed (output above): {', '.join(failures)}"


def test_the_entry_points_have_examples() -> None:
    """The functions and classes a user starts from each show an example."""
    names = {t.name for m in public_modules() for t in _tests(m)}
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


def test_every_public_module_has_an_example() -> None:
    names = {t.name for m in public_modules() for t in _tests(m)}
    for module in public_modules():
        assert any(n == module or n.startswith(module + ".") for n in names), f"{module} has no docstring example"


def test_the_skipped_examples_exist() -> None:
    """Every entry of NOT_RUN is a public name with an example (no stale entries)."""
    objects = public_objects()
    for name in NOT_RUN:
        assert name in objects, f"NOT_RUN lists {name}, not a public name"
        assert doctest.DocTestParser().get_examples(inspect.getdoc(objects[name]) or ""), name
