"""Benchmark: wall time of ``ansmc derive`` and ``ansmc verify`` on this machine.

Run on demand (``python benchmarks/derive_verify.py [--readme]``); each
command runs as a fresh process, as a user would run it, ``--repeat`` times,
and the median is reported. ``--readme`` writes the table into docs/benchmarks.md
and the verify figures into docs/verification.md.
"""

from __future__ import annotations

import argparse
import datetime
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from ansmc.bench import machine
from ansmc.readme import replace_section

ROOT = Path(__file__).resolve().parents[1]


def timed(cmd: list[str]) -> tuple[float, str]:
    start = time.perf_counter()
    out = subprocess.run(cmd, capture_output=True, text=True, check=True)
    return time.perf_counter() - start, out.stdout


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--readme", action="store_true", help="write the results into docs/benchmarks.md and docs/verification.md")
    args = parser.parse_args()
    ansmc = [sys.executable, "-m", "ansmc"]
    with tempfile.TemporaryDirectory() as tmp:
        derive = [timed(ansmc + ["derive", "--out", tmp])[0] for _ in range(args.repeat)]
    verify_runs = [timed(ansmc + ["verify", "--json"]) for _ in range(args.repeat)]
    verify = [t for t, _ in verify_runs]
    checks = json.loads(verify_runs[-1][1])["checks"]
    t_derive, t_verify = statistics.median(derive), statistics.median(verify)
    table = "\n".join([
        f"Measured {datetime.date.today().isoformat()} on {machine()} "
        f"(`python benchmarks/derive_verify.py --readme`, median of {args.repeat} fresh processes):",
        "",
        "| command | wall time |",
        "|---|---|",
        f"| `ansmc derive` | {t_derive:.1f} s |",
        f"| `ansmc verify` | {t_verify:.1f} s |",
        f"| both | {t_derive + t_verify:.1f} s |",
    ])
    figures = "\n".join(["| check | figure | threshold | what it compares |", "|---|---|---|---|"]
                        + [f"| `{c['name']}` | {c['value']:.2e} | ≤ {c['threshold']:g} | {c['detail'].replace('|', chr(92) + '|')} |"
                           for c in checks])
    print(table + "\n\n" + figures)
    if args.readme:
        replace_section(ROOT / "docs" / "benchmarks.md", "bench-derive", table)
        replace_section(ROOT / "docs" / "verification.md", "verify-figures", figures)


if __name__ == "__main__":
    main()
