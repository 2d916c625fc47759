"""Benchmark: where the seconds of ``ansmc simulate`` and ``ansmc reproduce`` go, as a timeline.

Each command runs ``--runs`` times (default 5) as a fresh process with a warm cache. A small
bootstrap wraps the functions that mark the phases (the CLI's import, the runs, the hand-over to
the figures' process of :mod:`ansmc.analysis.figure_server`, its loading, the figure pool) so that
each prints the time since the process was started (wall clock, s); nothing else changes. The
table gives the median of each mark, and which process it is in.

``--readme`` writes the tables into the ``bench-timeline`` section of docs/benchmarks.md.
"""

from __future__ import annotations

import argparse
import compileall
import datetime
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import ansmc
from ansmc.bench import machine
from ansmc.readme import replace_section

ROOT = Path(__file__).resolve().parents[1]

#: Run in the timed process: wraps the marking functions, then runs the CLI. argv[1] is the
#: start time (time.time() of the parent just before it started this process).
BOOTSTRAP = r'''
import os, sys, time
START = float(sys.argv[1])
def mark(name):
    sys.stderr.write(f"TIMELINE {name}|{time.time() - START:.4f}\n")
    sys.stderr.flush()
from ansmc.__main__ import load_cli, run
load_cli()                      # as run() loads it; run() then finds it loaded
import ansmc.cli as cli
import ansmc.analysis.figure_server as server
mark("main: the CLI imported")
def wrap(module, name, before, after):
    inner = getattr(module, name)
    def wrapped(*args, **kwargs):
        mark(before)
        try:
            return inner(*args, **kwargs)
        finally:
            mark(after)
    # Pickled by reference like the function it replaces (the server's tasks are).
    wrapped.__module__, wrapped.__qualname__ = module.__name__, name
    setattr(module, name, wrapped)
wrap(cli, "_write_run", "main: runs done", "main: figures written")
wrap(server, "_load", "server: forked, loading matplotlib", "server: loaded")
wrap(server, "draw_run_figures", "figures: the runs handed over", "figures: all drawn")
sys.argv = ["ansmc", *sys.argv[2:]]
status = run()
mark("main: done")
sys.exit(status)
'''

COMMANDS = {"`ansmc simulate`": ["simulate"], "`ansmc reproduce`": ["reproduce"]}


def timeline(args: list[str], runs: int, work: Path, env: dict[str, str]) -> dict[str, float]:
    """Median time of each mark over ``runs`` fresh processes, s since the process was started."""
    marks: dict[str, list[float]] = {}
    for k in range(runs + 1):                   # the first run fills the cache
        start = time.time()
        proc = subprocess.run([sys.executable, "-c", BOOTSTRAP, repr(start), *args, "--out", str(work / f"out{k}")],
                              capture_output=True, text=True, env=env, cwd=work)
        if proc.returncode != 0:
            raise RuntimeError(f"ansmc {' '.join(args)} failed ({proc.returncode}):\n{proc.stderr}")
        ended = time.time() - start
        if k == 0:
            continue
        marks.setdefault("the process ended", []).append(ended)
        for line in proc.stderr.splitlines():
            if line.startswith("TIMELINE "):
                name, at = line[len("TIMELINE "):].rsplit("|", 1)
                marks.setdefault(name, []).append(float(at))
    return {name: statistics.median(times) for name, times in sorted(marks.items(), key=lambda kv: min(kv[1]))}


def markdown(results: dict[str, dict[str, float]], runs: int) -> str:
    lines = [f"Measured {datetime.date.today().isoformat()} on {machine()} with `python3 benchmarks/timeline.py` "
             f"(fresh processes, warm cache, the package's bytecode compiled; median of {runs} of each mark, s "
             "since the process was started).", ""]
    for label, marks in results.items():
        lines += [f"{label}:", "", "| mark | at |", "|---|---|"]
        lines += [f"| {name} | {at:.2f} s |" for name, at in marks.items()]
        lines.append("")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, default=5, help="timed runs per command (default 5)")
    parser.add_argument("--readme", action="store_true", help="write the tables into docs/benchmarks.md")
    args = parser.parse_args()
    compileall.compile_dir(str(Path(ansmc.__file__).parent), quiet=1)
    with tempfile.TemporaryDirectory(prefix="ansmc-bench-timeline-") as tmp:
        work = Path(tmp)
        env = dict(os.environ) | {"ANSMC_CACHE": str(work / "cache")}
        results = {label: timeline(command, args.runs, work, env) for label, command in COMMANDS.items()}
    table = markdown(results, args.runs)
    print(table)
    if args.readme:
        replace_section(ROOT / "docs" / "benchmarks.md", "bench-timeline", table)


if __name__ == "__main__":
    main()
