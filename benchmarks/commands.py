"""Benchmark: the commands a person types, as fresh processes, beside the compiled loop's own time.

Each command runs ``--runs`` times (default 3) as a fresh process into a new output folder,
with a cold cache (an empty ``ANSMC_CACHE`` per run: every library is compiled) and with a
warm one (a cache filled by one untimed run first); the table gives the median wall time of
each. The last column divides the warm time by the compiled closed loop's own time on the
paper's 20 s scenario (all 20,000 steps in one C call, best of 5, measured in this process),
so the ratio shows how far a command is from the simulation it exists for.

The package's bytecode is compiled first (``compileall``), as ``pip install`` does and as Python
does at a module's first import: a user's commands find it. Where ``PYTHONDONTWRITEBYTECODE`` is
set (this project's development containers set it) and nothing compiled it, every process
compiles ansmc's modules from source again; the table's last row times the start-up that way
(a copy of the package without bytecode), so the difference shows.

``--readme`` writes the table into the ``bench-commands`` section of docs/benchmarks.md.
"""

from __future__ import annotations

import argparse
import compileall
import datetime
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import ansmc
from ansmc.bench import machine
from ansmc.geometry import Geometry
from ansmc.readme import replace_section
from ansmc.runtime import compiled_closed_loop
from ansmc.sim.scenario import Scenario

ROOT = Path(__file__).resolve().parents[1]
LARGER = ROOT / "examples" / "geometries" / "larger.toml"

#: Label -> the command's arguments after ``python3``; ``{out}`` is a new output folder.
COMMANDS: dict[str, list[str]] = {
    "process start and `import ansmc.cli`": ["-c", "import ansmc.cli"],
    "`ansmc simulate`": ["-m", "ansmc", "simulate", "--out", "{out}"],
    "`ansmc simulate --backend c`": ["-m", "ansmc", "simulate", "--backend", "c", "--out", "{out}"],
    "`ansmc simulate --backend casadi`": ["-m", "ansmc", "simulate", "--backend", "casadi", "--out", "{out}"],
    "`ansmc reproduce`": ["-m", "ansmc", "reproduce", "--out", "{out}"],
    "`ansmc generate --geometry examples/geometries/larger.toml`":
        ["-m", "ansmc", "generate", "--geometry", str(LARGER), "--out", "{out}"],
}
#: The start-up again, ansmc's modules compiled from source in every process (no bytecode).
NO_BYTECODE = "process start and `import ansmc.cli`, without ansmc's bytecode"


def _run(args: list[str], cache: Path, work: Path, env: dict[str, str]) -> float:
    """Wall time of one fresh process, s; raises if it fails."""
    out = Path(tempfile.mkdtemp(dir=work)) / "out"
    argv = [sys.executable, *(a.replace("{out}", str(out)) for a in args)]
    start = time.perf_counter()
    run = subprocess.run(argv, env=env | {"ANSMC_CACHE": str(cache)}, capture_output=True, text=True, cwd=work)
    wall = time.perf_counter() - start
    if run.returncode != 0:
        raise RuntimeError(f"{' '.join(argv)} failed ({run.returncode}):\n{run.stderr}")
    return wall


def time_commands(runs: int, commands: dict[str, list[str]], source: Path | None = None,
                  no_bytecode: bool = True) -> dict[str, tuple[float, float]]:
    """Median cold-cache and warm-cache wall time of each command, s (``source``: another ansmc ``src/``),
    the package's bytecode compiled; then, with ``no_bytecode``, :data:`NO_BYTECODE`'s start-up."""
    package = (source / "ansmc") if source is not None else Path(ansmc.__file__).parent
    compileall.compile_dir(str(package), quiet=1)
    env = dict(os.environ) if source is None else os.environ | {"PYTHONPATH": str(source)}
    times = {}
    with tempfile.TemporaryDirectory(prefix="ansmc-bench-commands-") as tmp:
        work = Path(tmp)
        warm = work / "warm-cache"

        def measure(label: str, args: list[str], env: dict[str, str]) -> None:
            cold = statistics.median(_run(args, Path(tempfile.mkdtemp(dir=work)) / "cache", work, env)
                                     for _ in range(runs))
            _run(args, warm, work, env)                 # fills the warm cache
            hot = statistics.median(_run(args, warm, work, env) for _ in range(runs))
            times[label] = (cold, hot)
            print(f"{label}: cold {cold:.2f} s, warm {hot:.2f} s", file=sys.stderr, flush=True)

        for label, args in commands.items():
            measure(label, args, env)
        if no_bytecode:
            bare = work / "no-bytecode"
            shutil.copytree(package, bare / "ansmc", ignore=shutil.ignore_patterns("__pycache__"))
            measure(NO_BYTECODE, ["-c", "import ansmc.cli"],
                    env | {"PYTHONPATH": str(bare), "PYTHONDONTWRITEBYTECODE": "1"})
    return times


def compiled_loop_time() -> float:
    """Best of 5 wall times of the compiled closed loop alone on the paper's 20 s scenario, s."""
    scenario = Scenario()
    loop, x0 = compiled_closed_loop(Geometry.table_i(), scenario)
    best = float("inf")
    for _ in range(5):
        start = time.perf_counter()
        loop.run(x0, 0, scenario.n_steps)
        best = min(best, time.perf_counter() - start)
    return best


def markdown(times: dict[str, tuple[float, float]], loop: float, runs: int, note: str) -> str:
    """The table, with the machine and the date."""
    lines = [f"Measured {datetime.date.today().isoformat()} on {machine()} with `python3 benchmarks/commands.py` "
             f"(fresh processes, median of {runs}, the package's bytecode compiled first; cold: an empty cache, so "
             f"every C library is compiled; warm: a cache filled by one run first){note}. The compiled closed loop alone runs the 20 s scenario in "
             f"{loop * 1e3:.0f} ms; the last column is the warm time over that.", "",
             "| command | cold cache | warm cache | warm / compiled loop |", "|---|---|---|---|"]
    for label, (cold, warm) in times.items():
        lines.append(f"| {label} | {cold:.2f} s | {warm:.2f} s | {warm / loop:.0f}× |")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, default=3, help="runs per command and cache state (default 3)")
    parser.add_argument("--readme", action="store_true", help="write the table into docs/benchmarks.md")
    parser.add_argument("--note", default="", help="text added after the method, e.g. ', under load'")
    parser.add_argument("--source", type=Path, metavar="DIR", help="time the ansmc package in DIR (a src/ "
                        "folder, e.g. of an older checkout) instead of this one; the table is printed only")
    parser.add_argument("--only", nargs="+", metavar="LABEL_PART", help="time only the commands whose label "
                        "contains one of these")
    args = parser.parse_args()
    commands = {k: v for k, v in COMMANDS.items() if not args.only or any(part in k for part in args.only)}
    no_bytecode = not args.only or any(part in NO_BYTECODE for part in args.only)
    times = time_commands(args.runs, commands, args.source, no_bytecode)
    table = markdown(times, compiled_loop_time(), args.runs, args.note)
    print(table)
    if args.readme and args.source is None:
        replace_section(ROOT / "docs" / "benchmarks.md", "bench-commands", table)


if __name__ == "__main__":
    main()
