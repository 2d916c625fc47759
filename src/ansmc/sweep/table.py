"""The tidy table of a sweep (one row per run) and its summary.

``runs.parquet`` (pyarrow) or, without pyarrow, ``runs.csv``; columns
:data:`COLUMNS`. ``summary.json``: the study, the stability criterion, counts,
timings, the machine, and per controller the tolerated model error and
disturbance (:func:`tolerance`).
"""

from __future__ import annotations

import csv
import math
from datetime import datetime, timezone
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from ansmc.bench import machine
from ansmc.outputs import write_json
from ansmc.sweep.loop import CRITERION
from ansmc.sweep.params import RunParams, Study

__all__ = ["COLUMNS", "write_table", "read_table", "summarize", "write_summary", "tolerance"]

_PARAMS = list(RunParams().to_dict())
#: Columns of the table, in order.
COLUMNS = [*_PARAMS, "rms_1", "rms_2", "rms_3", "rms", "chattering_1", "chattering_2", "chattering_3",
           "chattering", "e_max", "e_final", "stable", "t_diverged", "reason", "wall_time"]
#: Units and meaning of the metric columns (for the markdown summary).
METRICS_DOC = {
    "rms_i, rms": "eq. (33) RMS joint error over t = 1..20 s, rad; rms = RMS over the joints",
    "chattering_i, chattering": "total variation of tau_i per second over t = 1..20 s, N m/s; mean over joints",
    "e_max, e_final": "max |e_i| over t = 1..20 s and over the last 5 s, rad",
    "stable, t_diverged, reason": "the criterion's verdict, when the run was stopped (s), and why",
    "wall_time": "s, one run including its metrics",
}


def write_table(rows: Sequence[dict[str, Any]], out: Path) -> Path:
    """``out/runs.parquet``, or ``out/runs.csv`` without pyarrow."""
    out.mkdir(parents=True, exist_ok=True)
    columns = {c: [row[c] for row in rows] for c in COLUMNS}
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        path = out / "runs.csv"
        with path.open("w", newline="") as f:
            writer = csv.writer(f)
            writer.writerow(COLUMNS)
            writer.writerows([row[c] for c in COLUMNS] for row in rows)
        return path
    path = out / "runs.parquet"
    pq.write_table(pa.table(columns), path)
    return path


def read_table(path: Path) -> list[dict[str, Any]]:
    """Rows of a table written by :func:`write_table`."""
    if path.suffix == ".parquet":
        import pyarrow.parquet as pq

        return pq.read_table(path).to_pylist()
    with path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    types = {c: type(v) for c, v in {**RunParams().to_dict(), "reason": ""}.items()}
    for row in rows:
        for c, v in row.items():
            if c == "stable":
                row[c] = v == "True"
            elif types.get(c) in (str,):
                continue
            elif types.get(c) is int:
                row[c] = int(v)
            else:
                row[c] = float(v)
    return rows


def _level(row: dict[str, Any], axis: str) -> Any:
    return row["delta_M"] if axis == "model_error" else row[axis]


def tolerance(rows: Sequence[dict[str, Any]], axis: str, within: dict[str, tuple[float, float]],
              reference: float) -> dict[str, Any]:
    """How far ``axis`` goes from ``reference`` with every run stable.

    Bins are the axis' levels among the runs whose other grid values lie in
    ``within`` (closed intervals). A level is tolerated when all runs in its bin
    are stable; ``max`` (``min``) is the largest (smallest) level reached from
    ``reference`` through tolerated levels only, None if ``reference``'s own
    bin fails. ``failed`` lists the levels with a diverged run.
    """
    selected = [r for r in rows if all(lo <= _level(r, k) <= hi for k, (lo, hi) in within.items())]
    levels = sorted({_level(r, axis) for r in selected})
    ok = {lv: all(r["stable"] for r in selected if _level(r, axis) == lv) for lv in levels}
    counts = {lv: sum(1 for r in selected if _level(r, axis) == lv) for lv in levels}
    up = [lv for lv in levels if lv >= reference]
    down = [lv for lv in reversed(levels) if lv <= reference]

    def reach(path: list[float]) -> float | None:
        last = None
        for lv in path:
            if not ok[lv]:
                break
            last = lv
        return last

    return {"max": reach(up), "min": reach(down), "levels": levels, "failed": [lv for lv in levels if not ok[lv]],
            "runs_per_level": {str(lv): counts[lv] for lv in levels}}


def summarize(rows: Sequence[dict[str, Any]], study: Study, wall_time: float, engine: str,
              workers: int) -> dict[str, Any]:
    """The content of ``summary.json``.

    Tolerated model error: over the bins of the grid's ``model_error``
    (``delta_M = delta_C``) or ``delta_M`` axis, with the disturbance at most the
    paper's (scale <= 1); tolerated disturbance: over the disturbance-scale bins
    with that axis in ``[0, 0.25]`` (around the paper's 10 %). Only grid runs
    count (not the nominal ones). ``axes``: for every grid axis, the same reach
    from its nominal level (the :class:`RunParams` default) with the other grid
    axes at theirs.
    """
    grid = [r for r in rows if r["run"] >= len(study.controllers)]
    per: dict[str, Any] = {}
    for c in study.controllers:
        mine = [r for r in rows if r["controller"] == c]
        mine_grid = [r for r in grid if r["controller"] == c]
        stable = [r for r in mine if r["stable"]]
        # None in a partial sweep interrupted before this controller's nominal run finished
        nominal = next((r for r in mine if r["run"] < len(study.controllers)), None)
        entry: dict[str, Any] = {
            "runs": len(mine), "stable": len(stable), "diverged": len(mine) - len(stable),
            "nominal": None if nominal is None else
            {k: nominal[k] for k in ("rms_1", "rms_2", "rms_3", "rms", "chattering", "stable")},
            "median_rms_stable": float(np.median([r["rms"] for r in stable])) if stable else None,
            "reasons": {why: sum(1 for r in mine if r["reason"] == why)
                        for why in sorted({r["reason"] for r in mine if not r["stable"]})},
        }
        model = next((a for a in ("model_error", "delta_M") if a in study.grid), None)
        if model and mine_grid:
            within = {"disturbance_scale": (0.0, 1.0)} if "disturbance_scale" in study.grid else {}
            entry["model_error"] = {"axis": model, **tolerance(mine_grid, model, within, 0.1)}
        if "disturbance_scale" in study.grid and mine_grid:
            within = {model: (0.0, 0.25)} if model else {}
            entry["disturbance_scale"] = tolerance(mine_grid, "disturbance_scale", within, 1.0)
        nominal_level = {a: 0.1 if a == "model_error" else getattr(RunParams(), a) for a in study.grid}
        entry["axes"] = {a: tolerance(mine_grid, a, {b: (nominal_level[b],) * 2 for b in study.grid if b != a},
                                      nominal_level[a]) for a in study.grid} if mine_grid else {}
        per[c] = entry
    times = [r["wall_time"] for r in rows]
    return {
        "study": study.to_dict(), "criterion": CRITERION, "runs": len(rows),
        "stable": sum(1 for r in rows if r["stable"]),
        "wall_time": wall_time, "runs_per_second": len(rows) / wall_time if wall_time > 0 else math.nan,
        "mean_run_time": float(np.mean(times)), "engine": engine, "workers": workers,
        "machine": machine(), "date": datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "controllers": per,
    }


def write_summary(summary: dict[str, Any], out: Path) -> Path:
    return write_json(out / "summary.json", summary)


