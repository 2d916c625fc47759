"""The notebooks in ``notebooks/``: each runs from a clean kernel without an error, and each
committed ``.ipynb`` is the Jupytext pairing of its ``.py`` (same cells, no stored outputs).

The notebooks are executed from the ``.ipynb`` with nbclient, in the ``notebooks/`` folder, with
their outputs redirected to a temporary folder (``ANSMC_NOTEBOOK_OUTPUT``) and a private ansmc
cache (``ANSMC_CACHE``), so that a run writes nothing into the repository and ``ansmc generate``
really derives and compiles (the firmware caches of 04's ``ansmc mcu``, newlib's libm and the
objects of the generated C, are the session's: keyed on the compiler, flags and source). Skipped with the reason when nbclient, nbformat, jupytext or
ipykernel is not installed (``python3 -m pip install -e ".[test]"`` installs them).
"""

from __future__ import annotations

import importlib.util
import time
from pathlib import Path

import pytest

from conftest import share_firmware_caches

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = ROOT / "notebooks"
SCRIPTS = sorted(NOTEBOOKS.glob("[0-9][0-9]_*.py"))
EXPECTED = {"01_derivation", "02_skew_and_lyapunov", "03_reproduction", "04_geometry_to_mcu"}
#: Files each notebook must have written into its output folder (beyond running without error).
WRITES = {
    "01_derivation": ["poses.png"],
    "02_skew_and_lyapunov": ["lyapunov.json", "lyapunov_ansmc_itsm.png"],
    "03_reproduction": ["table3.json", "fig5_xy.png", "fig10_gains.png", "tracking.gif"],
    "04_geometry_to_mcu": ["notebook_larger.toml", "robot/report.json",
                           "robot/generated/notebook_larger/double/ansmc_model.h"],
}
#: Wall-time budget per notebook, s: generous against a slow machine (measured on 2 cores: 8, 8, 23 and
#: 14 s). Not applied to 04 when it ran the emulated Cortex-M4F (``mcu.json`` written), which takes longer.
BUDGET = {"01_derivation": 90, "02_skew_and_lyapunov": 90, "03_reproduction": 240, "04_geometry_to_mcu": 150}

_MISSING = [name for name in ("nbclient", "nbformat", "jupytext", "ipykernel") if importlib.util.find_spec(name) is None]
needs_jupyter = pytest.mark.skipif(bool(_MISSING), reason=f"{', '.join(_MISSING)} not installed: "
                                   "python3 -m pip install jupytext nbclient nbformat ipykernel")


def _ids(path: Path) -> str:
    return path.stem


def test_the_four_notebooks_are_there_in_both_forms() -> None:
    assert {p.stem for p in SCRIPTS} == EXPECTED
    for script in SCRIPTS:
        assert script.with_suffix(".ipynb").is_file(), f"{script.name} has no paired .ipynb"
    ignore = (NOTEBOOKS / "_output" / ".gitignore").read_text().split()
    assert "*" in ignore and "!.gitignore" in ignore


@needs_jupyter
@pytest.mark.parametrize("script", SCRIPTS, ids=_ids)
def test_ipynb_is_in_sync_with_its_py(script: Path) -> None:
    """The .ipynb holds the cells of the .py (jupytext round trip) and no outputs."""
    import jupytext
    import nbformat
    from jupytext.compare import compare_notebooks

    from_py = jupytext.read(script)
    ipynb = nbformat.read(script.with_suffix(".ipynb"), as_version=4)
    hint = f"regenerate it: jupytext --to ipynb --update notebooks/{script.name}"
    try:
        compare_notebooks(ipynb, from_py, fmt="py:percent")
        # and back: the .ipynb written as a percent script gives the .py's cells again
        compare_notebooks(jupytext.reads(jupytext.writes(ipynb, fmt="py:percent"), fmt="py:percent"), from_py,
                          fmt="py:percent")
    except Exception as err:        # jupytext's NotebookDifference
        raise AssertionError(f"{script.stem}.ipynb is not in sync with {script.name} ({hint}):\n{err}") from None
    assert ipynb.metadata.get("jupytext", {}).get("formats") == "ipynb,py:percent"
    assert ipynb.metadata.get("kernelspec", {}).get("name") == "python3"
    for k, cell in enumerate(ipynb.cells):
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None, \
                f"{script.stem}.ipynb cell {k} stores outputs: {hint}"


@needs_jupyter
@pytest.mark.parametrize("script", SCRIPTS, ids=_ids)
def test_notebook_runs_from_a_clean_kernel(script: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                           record_property) -> None:
    import nbformat
    from nbclient import NotebookClient

    out = tmp_path / "output"
    monkeypatch.setenv("ANSMC_NOTEBOOK_OUTPUT", str(out))
    share_firmware_caches(tmp_path / "ansmc_cache")        # but the firmware caches: the session's
    monkeypatch.setenv("ANSMC_CACHE", str(tmp_path / "ansmc_cache"))
    monkeypatch.delenv("MPLBACKEND", raising=False)        # the kernel's own inline backend
    nb = nbformat.read(script.with_suffix(".ipynb"), as_version=4)
    client = NotebookClient(nb, timeout=900, kernel_name="python3",
                            resources={"metadata": {"path": str(NOTEBOOKS)}})
    start = time.perf_counter()
    client.execute()                                       # raises CellExecutionError on any error
    elapsed = time.perf_counter() - start
    record_property("run_time_s", round(elapsed, 1))
    print(f"{script.stem}: {elapsed:.1f} s")

    for k, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        for output in cell.outputs:
            assert output.output_type != "error", f"cell {k}: {output.get('ename')}: {output.get('evalue')}"
            if output.output_type == "stream" and output.name == "stderr":
                assert "Traceback" not in output.text, f"cell {k} printed a traceback:\n{output.text}"
    images = sum("image/png" in o.get("data", {}) for c in nb.cells if c.cell_type == "code" for o in c.outputs)
    assert images >= 1, "the notebook displayed no figure"
    for rel in WRITES[script.stem]:
        path = out / script.stem / rel
        assert path.is_file() and path.stat().st_size > 0, f"{script.stem} did not write {rel}"
    if not (out / script.stem / "mcu.json").exists():
        assert elapsed < BUDGET[script.stem], f"{script.stem} took {elapsed:.0f} s (budget {BUDGET[script.stem]} s)"
