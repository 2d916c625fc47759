"""The examples (``>>>``) in the docstrings of the public API run and print what they show.

Every public name (each entry of a public module's ``__all__`` that is a function or a class,
and every public method of those classes) has an ``Examples`` section with at least one
doctest; a property has its own or is used in its class's example. The examples run here,
fast and in a temporary directory, with no C compiler; the few listed in :data:`NOT_RUN` are
skipped by default because they need a compiler, a SymPy derivation of the whole robot, cvxpy
or seconds. ``ANSMC_DOCTESTS=all`` runs those too (with the system's compiler).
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

#: The examples the default run skips, grouped by the reason (``ANSMC_DOCTESTS=all`` runs them,
#: and they pass). A name covers its methods. Keep this short: an example that can be made fast
#: belongs in the run; each of these needs what a doctest must not (a compiler, QEMU, a SymPy
#: derivation of the whole robot, seconds).
NOT_RUN: dict[str, tuple[str, ...]] = {
    # 2.5-8 s each; tests/test_dynamics.py, test_skew.py, test_regressor.py check the results.
    "derives the whole robot in SymPy": (
        "ansmc.derive.derive", "ansmc.derive.derive_with", "ansmc.derive.SymbolicModel", "ansmc.derive.SymPyModel",
        "ansmc.derive.prove_skew_symmetry", "ansmc.derive.symbolic_regressor", "ansmc.derive.SymPyRegressor",
        "ansmc.verify.run_checks", "ansmc.sim.simulate_numpy"),
    # The doctests run with no compiler (CC names none); tests/test_runtime.py covers these.
    "compiles C": (
        "ansmc.export.load", "ansmc.runtime.compile_library", "ansmc.runtime.CFunction",
        "ansmc.runtime.compile_group", "ansmc.runtime.load_group", "ansmc.runtime.load_code",
        "ansmc.runtime.CModel", "ansmc.runtime.CClosedLoop", "ansmc.runtime.closed_loop_key",
        "ansmc.runtime.closed_loop_library", "ansmc.runtime.compiled_closed_loop", "ansmc.runtime.CSampleMap",
        "ansmc.runtime.sample_map_library", "ansmc.runtime.compiled_sample_map", "ansmc.runtime.c_runner",
        "ansmc.runtime.c_loader", "ansmc.runtime.unoptimised_c_runner"),
    # cvxpy's physically consistent estimate, about 1 s, inside identify (1.5 s); tests/test_identify.py.
    "solves cvxpy programs": (
        "ansmc.identify.consistent", "ansmc.identify.identify", "ansmc.identify.Identification",
        "ansmc.identify.accuracy", "ansmc.identify.write_report"),
    # 0.4-0.7 s: worker processes, SciPy's adaptive solver, a fixed 1 s run.
    "starts a process pool": ("ansmc.analysis.run_cases", "ansmc.analysis.reproduction_report"),
    "integrates with SciPy's solve_ivp through python-control's callbacks": ("ansmc.interop.closed_loop_response",),
    "integrates a fixed 1 s at 1 ms (free_motion_energy shows it shorter)": ("ansmc.verify.energy_check",),
    "renders six PNG files, about 3 s (each figure's own example draws it)": ("ansmc.analysis.save_figures",),
}
_SKIPPED = {name: reason for reason, names in NOT_RUN.items() for name in names}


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
    return any(name == skip or name.startswith(skip + ".") for skip in _SKIPPED)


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


def _examples(obj: object) -> list[doctest.Example]:
    """The doctest examples of ``obj``'s own ``Examples`` section (an inherited docstring does not count)."""
    doc = inspect.getdoc(obj) or ""
    return doctest.DocTestParser().get_examples(doc) if "Examples\n--------" in doc else []


def test_every_public_name_has_an_example() -> None:
    """Each public function, class and method has an ``Examples`` section with a doctest; a
    property has one or is used in its class's example (``.name``)."""
    objects = public_objects()
    missing = []
    for name, obj in objects.items():
        if _examples(obj):
            continue
        owner, _, attr = name.rpartition(".")
        cls = objects.get(owner)
        if (inspect.isclass(cls) and isinstance(vars(cls).get(attr), property)
                and any(f".{attr}" in example.source for example in _examples(cls))):
            continue
        missing.append(name)
    assert not missing, f"{len(missing)} public names without an Examples doctest: {', '.join(missing)}"


def test_every_public_module_has_an_example() -> None:
    """Each public module's docstring shows an example that runs by default."""
    for module in public_modules():
        assert doctest.DocTestParser().get_examples(importlib.import_module(module).__doc__ or ""), module
        assert not _not_run(module), f"{module}'s own example must run"


def test_the_skipped_examples_exist() -> None:
    """Every entry of NOT_RUN is a public name with an example (no stale entries)."""
    objects = public_objects()
    for name in _SKIPPED:
        assert name in objects, f"NOT_RUN lists {name}, not a public name"
        assert _examples(objects[name]), f"NOT_RUN lists {name}, which has no example"
