"""Benchmark: ``ansmc sweep --preset robustness --runs 1000`` on this machine, and Dask equality.

Run on demand (``python benchmarks/sweep.py [--runs 1000] [--repeat 3] [--readme]``).
Each repeat is a fresh ``ansmc sweep`` process (presets ``robustness``, whose
diverged runs stop early, and ``paper``, every run the nominal 20 s), timed end to end (start-up, the
compiled libraries loaded from the cache, the runs on all cores, table, summary
and heat maps written); the runs alone are the summary's ``wall_time``. Then the
same sweep runs once more through Dask distributed (a LocalCluster) and its table
is compared with the local one, every column but ``wall_time``, bit for bit.
The last local run's outputs go to ``--out`` (default ``docs/robustness``);
``--readme`` writes the robustness section of docs/robustness.md from them.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import subprocess
import sys
import tempfile
import time
from datetime import datetime, timezone
from pathlib import Path

from ansmc.bench import machine
from ansmc.readme import link_prefix, replace_section
from ansmc.sweep import markdown
from ansmc.sweep.figures import METRICS
from ansmc.sweep.table import read_table

ROOT = Path(__file__).resolve().parents[1]


def sweep(out: Path, runs: int, *extra: str, preset: str = "robustness") -> float:
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "ansmc", "sweep", "--preset", preset, "--runs", str(runs),
                    "--out", str(out), *extra], check=True, capture_output=True, text=True)
    return time.perf_counter() - start


def same_tables(a: Path, b: Path) -> bool:
    def key(rows: list[dict]) -> list[list]:
        return [[("nan" if isinstance(v, float) and math.isnan(v) else v) for k, v in row.items() if k != "wall_time"]
                for row in rows]
    return key(read_table(a)) == key(read_table(b))


def table_path(out: Path) -> Path:
    return out / "runs.parquet" if (out / "runs.parquet").exists() else out / "runs.csv"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--runs", type=int, default=1000)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--out", default=str(ROOT / "docs" / "robustness"))
    parser.add_argument("--readme", action="store_true", help="write the robustness section of docs/robustness.md")
    args = parser.parse_args()
    out = Path(args.out)
    totals, runs_only = [], []
    for i in range(args.repeat):
        totals.append(sweep(out, args.runs))
        runs_only.append(json.loads((out / "summary.json").read_text())["wall_time"])
        print(f"local {i + 1}/{args.repeat}: {totals[-1]:.1f} s end to end, {runs_only[-1]:.1f} s runs",
              file=sys.stderr)
    with tempfile.TemporaryDirectory() as tmp:
        dask_total = sweep(Path(tmp), args.runs, "--dask")
        identical = same_tables(table_path(out), table_path(Path(tmp)))
        # Every run the paper's nominal point: all 1000 go the full 20 s (no early stops).
        paper = [sweep(Path(tmp), args.runs, preset="paper") for _ in range(args.repeat)]
        print(f"paper preset: {', '.join(f'{t:.1f}' for t in paper)} s", file=sys.stderr)
    result = {
        "runs": args.runs, "repeat": args.repeat, "end_to_end_s": totals, "runs_s": runs_only,
        "median_end_to_end_s": statistics.median(totals), "runs_per_second": args.runs / statistics.median(totals),
        "paper_end_to_end_s": paper, "median_paper_end_to_end_s": statistics.median(paper),
        "dask_end_to_end_s": dask_total, "dask_identical": identical, "machine": machine(),
        "date": datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
    }
    (out / "benchmark.json").write_text(json.dumps(result, indent=2) + "\n")
    print(json.dumps(result, indent=2))
    # The digital loop's own study (sample period x control delay), for the robustness page's last paragraph.
    sweep(out / "digital", args.runs, preset="digital")
    if args.readme:
        summary = json.loads((out / "summary.json").read_text())
        figures = [f"heatmap_{metric}.png" for metric in METRICS]
        page = ROOT / "docs" / "robustness.md"
        prefix = link_prefix(out, page)
        digital = json.loads((out / "digital" / "summary.json").read_text())
        text = markdown(summary, figures, prefix, benchmark=result)
        text += "\n" + digital_paragraph(digital, prefix + "digital/")
        replace_section(page, "robustness", text)


def digital_paragraph(summary: dict, where: str) -> str:
    """One paragraph on the ``digital`` study: tolerated sample period and delay per controller."""
    parts = []
    for c, entry in summary["controllers"].items():
        period, delay = entry["axes"]["sample_ratio"], entry["axes"]["delay"]
        ends = ["≥ " if t["max"] == t["levels"][-1] else "" for t in (period, delay)]
        parts.append(f"`{c}` up to {ends[0]}{period['max']} ms (no delay) and {ends[1]}{delay['max']} samples of "
                     "delay (at 1 ms)")
    return (f"**Sample period and delay** (`ansmc sweep --preset digital`, {summary['runs']} runs; encoder counts "
            f"and rate noise drawn per run; every run in a bin stable): " + "; ".join(parts)
            + f". Table, summary and heat maps: [{where}]({where}summary.md).\n")


if __name__ == "__main__":
    main()
