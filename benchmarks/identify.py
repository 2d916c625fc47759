"""Identification on data MuJoCo wrote: accuracy against the true parameters, and its run time.

For the paper's robot and one that is not (``asymmetric``: irregular base, uneven
vertices, a mixed branch): the MuJoCo robot (:mod:`ansmc.interop.mujoco_log`: PD at 1 kHz,
2^16 counts per revolution, 1 % torque noise, eq. (31) friction) follows the committed
excitation ``examples/trajectories/excitation_<name>.toml`` for 48 s and, as the
held-out trajectory, the paper's circle (eq. 30) for 10 s. ``ansmc identify`` on the
two logs is timed (wall clock, the whole command: reading the CSV, filtering, FK,
regressor, least squares, both convex programs, report and figure); the simulation
is not. The true base parameters come from the geometry through the standard -> base map.

    python3 benchmarks/identify.py [--readme docs/identification.md]

With ``--readme`` the ``identification`` section of that page is replaced and the
validation figures are copied to ``docs/identification/``.
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from ansmc import cli
from ansmc.derive.regressor import standard_parameters
from ansmc.geometry import Geometry
from ansmc.identify.base import base_map
from ansmc.identify.log import JointLog, read_log, write_log
from ansmc.identify.report import accuracy, identify
from ansmc.interop.mujoco_log import RobotLogOptions, log_robot
from ansmc.readme import replace_section
from ansmc.sim.fourier import read_trajectory
from ansmc.sim.trajectory import Circle

ROOT = Path(__file__).resolve().parents[1]
ROBOTS = ("table_i", "asymmetric")


def _log(geom: Geometry, trajectory, duration: float, seed: int, path: Path) -> Path:
    columns, _ = log_robot(geom, trajectory, RobotLogOptions(duration=duration, seed=seed))
    return write_log(JointLog(columns["t"], columns["theta_a"], columns["tau"]), path)


def run(folder: Path) -> tuple[list[str], dict[str, Path]]:
    rows = ["| robot | well-excited base parameters | largest error of those (inertial) | largest friction error "
            "| held-out RMS torque error (per joint) | `ansmc identify` wall time |",
            "|---|---|---|---|---|---|"]
    figures = {}
    for name in ROBOTS:
        path = ROOT / "examples" / "geometries" / f"{name}.toml"
        geom = Geometry.from_toml(path)
        print(f"{name}: logging the MuJoCo robot (48 s excitation, 10 s circle) ...", file=sys.stderr, flush=True)
        fit = _log(geom, read_trajectory(ROOT / "examples" / "trajectories" / f"excitation_{name}.toml"), 48.0, 0,
                   folder / f"{name}_log.csv")
        held = _log(geom, Circle(), 10.0, 1, folder / f"{name}_circle.csv")
        out = folder / f"{name}_identification"
        start = time.perf_counter()
        status = cli.main(["identify", str(fit), "--geometry", str(path), "--validate", str(held), "--out", str(out)])
        wall = time.perf_counter() - start
        if status != 0:
            raise SystemExit(f"ansmc identify failed on {name} (exit {status})")
        ident = identify(geom, read_log(fit), read_log(held))
        acc = accuracy(ident, base_map(geom) @ standard_parameters(geom))
        rows.append(f"| `{name}` | {len(acc['well_excited'])} of 19 | {100 * acc['inertial_max']:.2f} % | "
                    f"{100 * acc['friction_max']:.2f} % | "
                    + ", ".join(f"{100 * v:.2f} %" for v in ident.validation["WLS"]) + f" | {wall:.1f} s |")
        figures[name] = out / "validation.png"
    return rows, figures


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--readme", metavar="FILE", help="replace the identification section of FILE")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        rows, figures = run(Path(tmp))
        cores = len(os.sched_getaffinity(0))
        body = "\n".join(rows) + (f"\n\nMeasured by `benchmarks/identify.py` on {cores} cores (shared machine); "
                                  "errors of the WLS estimate against the true base parameters. A base parameter is "
                                  "well excited when its WLS relative standard deviation is at most 1.5 %.\n")
        print(body)
        if args.readme:
            page = Path(args.readme)
            replace_section(page, "identification", body)
            target = page.parent / "identification"
            target.mkdir(exist_ok=True)
            for name, figure in figures.items():
                shutil.copyfile(figure, target / f"validation_{name}.png")
    return 0


if __name__ == "__main__":
    np.set_printoptions(precision=4)
    raise SystemExit(main())
