"""Benchmark: ``ansmc generate`` end to end for a robot it has never seen.

Each run is a fresh process with an empty compiler cache (so derivation,
verification, code generation, compilation and the smoke simulation all
run), on every example geometry; ``--readme`` writes the table into docs/benchmarks.md.
"""

from __future__ import annotations

import argparse
import datetime
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from ansmc.bench import machine
from ansmc.readme import replace_section

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--readme", action="store_true", help="write the results into docs/benchmarks.md")
    args = parser.parse_args()
    rows = []
    for path in sorted((ROOT / "examples" / "geometries").glob("*.toml")):
        with tempfile.TemporaryDirectory() as tmp:
            env = os.environ | {"ANSMC_CACHE": str(Path(tmp) / "cache")}
            start = time.perf_counter()
            run = subprocess.run([sys.executable, "-m", "ansmc", "generate", "--geometry", str(path),
                                  "--out", str(Path(tmp) / "out")], env=env, capture_output=True, text=True)
            wall = time.perf_counter() - start
        rows.append(f"| `{path.name}` | {wall:.1f} s | {'all checks passed' if run.returncode == 0 else 'FAILED'} |")
        print(rows[-1], flush=True)
    table = "\n".join([f"`ansmc generate` from scratch (fresh process, empty cache), measured "
                       f"{datetime.date.today().isoformat()} on {machine()} (`python benchmarks/generate.py --readme`):",
                       "", "| geometry | wall time | result |", "|---|---|---|", *rows])
    if args.readme:
        replace_section(ROOT / "docs" / "benchmarks.md", "bench-generate", table)


if __name__ == "__main__":
    main()
