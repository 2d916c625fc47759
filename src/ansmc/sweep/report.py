"""A sweep's outputs end to end: run, table, summary, heat maps, markdown (and the README section)."""

from __future__ import annotations

import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

from ansmc.geometry import Geometry
from ansmc.interrupts import SweepInterrupted
from ansmc.sweep.execute import execute
from ansmc.sweep.figures import heat_maps
from ansmc.sweep.loop import CRITERION
from ansmc.sweep.params import Study
from ansmc.sweep.table import summarize, write_summary, write_table

__all__ = ["SweepOutput", "run_sweep", "markdown"]


@dataclass(frozen=True)
class SweepOutput:
    """What :func:`run_sweep` returns: the table's rows, the summary and the files it wrote.

    Examples
    --------
    >>> from pathlib import Path
    >>> from ansmc.sweep import SweepOutput
    >>> out = SweepOutput(rows=[{"run": 0, "stable": True}], summary={"runs": 1}, files=[Path("out/summary.json")])
    >>> out.summary["runs"], [f.name for f in out.files]
    (1, ['summary.json'])
    """

    rows: list[dict[str, Any]]
    summary: dict[str, Any]
    files: list[Path]


def run_sweep(geom: Geometry, study: Study, n_runs: int, out: Path, engine: str = "local",
              workers: int | None = None, scheduler: str | None = None,
              progress: Callable[[float], None] | None = None, trajectory: Any = None) -> SweepOutput:
    """Run ``n_runs`` of ``study`` and write ``out/runs.parquet`` (or .csv), ``summary.json``,
    ``summary.md`` and the heat maps (when the study has two grid axes). ``trajectory``: the
    reference of a trajectory file instead of the paper's circle (:mod:`ansmc.sim.fourier`).

    Raises
    ------
    SweepInterrupted
        On SIGINT or SIGTERM; the runs finished so far are written first, with ``partial`` in the
        summary, and the exception's ``output`` is their :class:`SweepOutput` (None when no run
        had finished).

    Examples
    --------
    It compiles the parametric loop of each controller (``ansmc sweep --preset quick --runs 40
    --out sweep`` on the command line)::

        output = run_sweep(ansmc.Geometry.table_i(), preset("quick"), 40, Path("sweep"))
        sorted(f.name for f in output.files)   # [... 'runs.parquet', 'summary.json', 'summary.md']

    A study is refused before anything is compiled:

    >>> from pathlib import Path
    >>> import ansmc
    >>> from ansmc.sweep import preset, run_sweep
    >>> run_sweep(ansmc.Geometry.table_i(), preset("quick"), 2, Path("sweep"))
    Traceback (most recent call last):
    ...
    ValueError: --runs must be at least ... (one nominal run per controller)
    """
    runs = study.runs(n_runs)
    start = time.perf_counter()
    try:
        rows = execute(geom, runs, engine=engine, workers=workers, scheduler=scheduler, progress=progress,
                       trajectory=trajectory)
    except SweepInterrupted as err:
        if err.rows:
            err.output = _write(err.rows, study, time.perf_counter() - start, engine, workers, scheduler,
                                Path(out), {"finished": len(err.rows), "requested": len(runs)})
        raise
    return _write(rows, study, time.perf_counter() - start, engine, workers, scheduler, Path(out), None)


def _write(rows: list[dict[str, Any]], study: Study, wall: float, engine: str, workers: int | None,
           scheduler: str | None, out: Path, partial: dict[str, int] | None) -> SweepOutput:
    summary = summarize(rows, study, wall, "dask" if scheduler else engine, workers or os.cpu_count() or 1)
    if partial:
        summary["partial"] = partial
    files = [write_table(rows, out), write_summary(summary, out)]
    if len(study.axes) >= 2 and not partial:  # an interrupted sweep stops now: no figures
        axes = (study.axes[0], study.axes[1])
        files += heat_maps(rows, study.controllers, axes, (study.grid[axes[0]], study.grid[axes[1]]), out,
                           "heatmap")
    (out / "summary.md").write_text(markdown(summary, [p.name for p in files if p.suffix == ".png"]))
    files.append(out / "summary.md")
    return SweepOutput(rows, summary, files)


def _range(tol: dict[str, Any] | None, unit: str = "") -> str:
    if not tol:
        return "– (not a grid axis)"
    if not tol["levels"]:
        return "– (no finished run)"
    if tol["max"] is None and tol["min"] is None:
        return "none (fails at the reference level)"
    whole = " (the whole grid)" if [tol["min"], tol["max"]] == [tol["levels"][0], tol["levels"][-1]] else ""
    # one side is None in a partial sweep that has no finished run on that side of the reference
    low, high = ("–" if v is None else f"{v:g}" for v in (tol["min"], tol["max"]))
    return f"{low} … {high}{unit}{whole}"


def markdown(summary: dict[str, Any], figures: list[str], figure_dir: str = "",
             benchmark: dict[str, Any] | None = None) -> str:
    """The summary as Markdown: tolerances per controller, counts, the criterion, the figures,
    and the result of ``benchmarks/sweep.py`` when given.

    Examples
    --------
    The committed summary of docs/robustness.md, as Markdown:

    >>> import json
    >>> from pathlib import Path
    >>> import ansmc
    >>> from ansmc.sweep import markdown
    >>> summary = json.loads((Path(ansmc.__file__).parents[2] / "docs" / "robustness" / "summary.json").read_text())
    >>> markdown(summary, []).startswith("`ansmc sweep` runs Monte Carlo and grid studies")
    True
    """
    study = summary["study"]
    grid = ", ".join(f"`{k}` ∈ {{{', '.join(f'{v:g}' for v in lv)}}}" for k, lv in study["grid"].items())
    drawn = ", ".join(f"`{k}` uniform in [{spec[1]:g}, {spec[2]:g}]" if spec[0] == "uniform" else
                      f"`{k}` one of {{{', '.join(f'{v:g}' for v in spec[1])}}}"
                      for k, spec in study["random"].items()) or "none"
    model = next((e["model_error"]["axis"] for e in summary["controllers"].values() if "model_error" in e),
                 "model error")
    symbol = {"delta_M": "δ_M", "model_error": "δ"}.get(model, model)
    model = {"delta_M": "δ_M (ΔM = δ_M M)", "model_error": "δ (ΔM = δ M, ΔC = δ C)"}.get(model, model)
    lines = [
        "`ansmc sweep` runs Monte Carlo and grid studies of the digital loop (the controller at its sample "
        "rate with zero-order hold, the plant by ode5 at 1 ms) compiled to C once per controller, the run's "
        "numbers being runtime inputs: ΔM and ΔC (δ_M, δ_C from −0.5 to 1; 1 = no model), a payload at the "
        "platform centre, friction and disturbance amplitude and onset, noise on the measured angles and "
        "rates, encoder counts per revolution, torque saturation, sample period and control delay. "
        "`ansmc sweep --preset robustness --runs N --out DIR` writes `DIR/runs.parquet` (one row per run: "
        "parameters, RMS error and chattering per joint, max |e|, stable flag, divergence time, wall time), "
        "`summary.json`, `summary.md` and the heat maps; `--dask` or `--scheduler ADDRESS` runs the same "
        "study on Dask distributed, `--study FILE.toml` any grid. The paper's nominal point is the first run "
        "of each controller; "
        "it equals `ansmc simulate --mode sampled` (same torques, errors to 1e-16 rad).",
        "",
        f"Study `{study['name']}`: {summary['runs']} runs of the 20 s paper scenario in the digital loop "
        f"(controller at its sample rate, zero-order hold, plant ode5 at 1 ms); grid {grid}; per run drawn: "
        f"{drawn}. The first run of each controller is the paper's nominal point.",
        "",
        f"| controller | {model} tolerated (disturbance ≤ 1×) | disturbance × eq. (32) "
        f"tolerated (0 ≤ {symbol} ≤ 0.25) | stable / runs | nominal RMS error, rad | "
        "median RMS (stable runs), rad |",
        "|---|---|---|---|---|---|",
    ]
    for c, entry in summary["controllers"].items():
        nominal = "–" if entry["nominal"] is None else f"{entry['nominal']['rms']:.3g}"
        median = "–" if entry["median_rms_stable"] is None else f"{entry['median_rms_stable']:.3g}"
        lines.append(f"| `{c}` | {_range(entry.get('model_error'))} | "
                     f"{_range(entry.get('disturbance_scale'), '×')} | {entry['stable']} / {entry['runs']} | "
                     f"{nominal} | {median} |")
    m = summary["machine"]
    words = []
    for c, entry in summary["controllers"].items():
        tol_m, tol_d = entry.get("model_error"), entry.get("disturbance_scale")
        if tol_m and tol_d and tol_m["max"] is not None and tol_d["max"] is not None:
            why = ", ".join(f"{n} × {r}" for r, n in entry["reasons"].items())
            words.append(f"`{c}` stays stable for {symbol} from {tol_m['min']:g} to {tol_m['max']:g} and up to "
                         f"{tol_d['max']:g}× the paper's disturbance" + (f" (diverged runs: {why})" if why else ""))
    other = [f"`{c}`: " + ", ".join(f"{a} {_range(t)}" for a, t in entry["axes"].items())
             for c, entry in summary["controllers"].items()
             if entry.get("axes") and not ({"model_error", "delta_M", "disturbance_scale"} & set(entry["axes"]))]
    if other:
        lines += ["", "Tolerated range of each grid axis, the other axes at their nominal levels: "
                  + "; ".join(other) + "."]
    if words:
        lines += ["", "In words: " + "; ".join(words) + ". Beyond that, see the hatched cells of the heat maps."]
    lines += [
        "",
        "A level is *tolerated* when every run in its bin is stable; the range is the levels reached from the "
        "paper's point (δ = 0.1, disturbance 1×) through tolerated levels only. Stability criterion: "
        f"{CRITERION}.",
        "",
        *([f"**Partial**: interrupted after {summary['partial']['finished']} of "
           f"{summary['partial']['requested']} runs; the table and figures cover the finished runs only "
           "(no heat maps were drawn).", ""]
          if summary.get("partial") else []),
        f"{summary['runs']} runs in {summary['wall_time']:.1f} s ({summary['runs_per_second']:.1f} runs/s, "
        f"{summary['engine']} engine, {summary['workers']} workers) on {m}, {summary['date']}.",
    ]
    if benchmark:
        times = ", ".join(f"{t:.1f}" for t in benchmark["end_to_end_s"])
        lines += ["", f"**Benchmark** (`python benchmarks/sweep.py`, {benchmark['date']}, {benchmark['machine']}): "
                  f"`ansmc sweep --preset robustness --runs {benchmark['runs']}` as a fresh process, end to end "
                  f"(start-up, cached libraries, runs on all cores, table and figures): {times} s in "
                  f"{benchmark['repeat']} repeats, median {benchmark['median_end_to_end_s']:.1f} s "
                  f"({benchmark['runs_per_second']:.0f} runs/s; the target is ≤ 60 s); "
                  f"`--preset paper`, every run the nominal 20 s to the end: median "
                  f"{benchmark['median_paper_end_to_end_s']:.1f} s. The machine was "
                  "shared with other jobs while measuring. The same sweep through Dask distributed "
                  f"(LocalCluster, `--dask`): {benchmark['dask_end_to_end_s']:.1f} s, table "
                  + ("identical to the local one in every column but wall time." if benchmark["dask_identical"]
                     else "**different** from the local one.")]
    if figures:
        lines += [""] + [f"![{name}]({figure_dir}{name})" for name in figures]
    return "\n".join(lines) + "\n"
