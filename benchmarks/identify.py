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

Then computed-torque control (``computed_torque``) on the MuJoCo robot of the paper with the
eq. (31) friction, its model (inertia and friction) taken from the true geometry and eq. (31),
from the identified robot file and friction, and from a nominal geometry whose masses and
inertias are 20 % off either way with the eq. (31) friction
(:func:`ansmc.interop.model_comparison.computed_torque_models`), the friction model evaluated
over the 1 ms hold, the controller reading the robot's 2^16-count encoders; then, for the
reasons, the friction model evaluated at the sample, the true geometry corrected for MuJoCo's
friction lag, MuJoCo's exact angles and velocities instead of the encoders, and no friction
model. The paper's circle (a trajectory the identification never saw), 10 s, no disturbance,
no scaling of the model (``model_error = 0``).

With ``--readme`` the ``identification`` and ``identification-control`` sections of that page
are replaced and the validation figures are copied to ``docs/identification/``.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from ansmc import cli
from ansmc.derive.regressor import standard_parameters
from ansmc.geometry import Geometry
from ansmc.identify.base import base_map
from ansmc.identify.log import JointLog, read_log, write_log
from ansmc.identify.report import accuracy, identify
from ansmc.interop.mjcf import MujocoSettings
from ansmc.interop.model_comparison import compare_models, computed_torque_models
from ansmc.interop.mujoco_log import RobotLogOptions, log_robot
from ansmc.readme import replace_section
from ansmc.sim.fourier import read_trajectory
from ansmc.sim.plant import PlantOptions
from ansmc.sim.scenario import Scenario
from ansmc.sim.trajectory import Circle

ROOT = Path(__file__).resolve().parents[1]
ROBOTS = ("table_i", "asymmetric")


def _log(geom: Geometry, trajectory, duration: float, seed: int, path: Path) -> Path:
    columns, _ = log_robot(geom, trajectory, RobotLogOptions(duration=duration, seed=seed))
    return write_log(JointLog(columns["t"], columns["theta_a"], columns["tau"]), path)


#: The model-based controller of the comparison.
CONTROLLER = "computed_torque"


def control(robot: Geometry, friction: dict[str, list[float]]) -> list[str]:
    """The comparison of models under :data:`CONTROLLER` on the paper's MuJoCo robot, as table rows.

    ``robot`` and ``friction`` are the identified robot file and friction of ``table_i``
    (``identified.toml`` and the ``friction`` of ``identification.json``). First with the robot's
    encoders (those of the log), then with MuJoCo's exact angles and velocities.
    """
    geom = Geometry.table_i()
    plant = PlantOptions(model_error=0.0, friction=True, disturbance=False)
    scenario = Scenario(controller=CONTROLLER, mode="sampled", duration=10.0, plant=plant)
    mid = computed_torque_models(geom, robot, friction, plant, hold=scenario.h)
    at_sample = computed_torque_models(geom, robot, friction, plant, hold=0.0)
    # MuJoCo holds the joint forces (the friction) over each of its steps: the robot's friction lags by
    # half a step, as if each active link had F_v dt / 2 less inertia about A_i
    lag = plant.viscous[0] * MujocoSettings().timestep / 2.0
    lagged = replace(geom, active_link=replace(geom.active_link, inertia=geom.active_link.inertia - lag))
    fv = ", ".join(f"{v:.5f}" for v in friction["viscous"])
    fc = ", ".join(f"{v:.5f}" for v in friction["coulomb"])
    common = [("true", "eq. (31), mid-hold", mid["true"]),
              ("identified", f"identified (F_v {fv}; F_c {fc}), mid-hold", mid["identified"]),
              ("masses and inertias +20 %", "eq. (31), mid-hold", mid["+20 %"]),
              ("masses and inertias −20 %", "eq. (31), mid-hold", mid["-20 %"])]
    corrected = (f"true, active links' ZZ − F_v dt/2 = −{lag:.3g} kg m²", "eq. (31), mid-hold",
                 (lagged, mid["true"][1]))
    counts = RobotLogOptions().counts
    sensors = [(f"encoders, {counts} counts/rev", counts,
                common + [("true", "eq. (31), at the sample (T = 0)", at_sample["true"]),
                          ("identified", "identified, at the sample (T = 0)", at_sample["identified"]), corrected]),
               ("MuJoCo's exact angles and velocities", None,
                common + [corrected, ("true", "none (the default law)", (geom, None))])]
    rows = ["| controller reads | inertial model | friction model | RMS error per joint (rad) "
            "| against the true model (same readings) |", "|---|---|---|---|---|"]
    for reads, n_counts, runs in sensors:
        models = {f"{inertia}; {fric}": model for inertia, fric, model in runs}
        errors = compare_models(geom, models, scenario, counts=n_counts,
                                progress=lambda line: print(line, file=sys.stderr, flush=True))
        reference = errors[f"{runs[0][0]}; {runs[0][1]}"]
        for (inertia, fric, _), e in zip(runs, errors.values()):
            rows.append(f"| {reads} | {inertia} | {fric} | " + ", ".join(f"{v:.3g}" for v in e)
                        + f" | {float(np.mean(e / reference)):.3f}× |")
    return rows


def run(folder: Path) -> tuple[list[str], dict[str, Path], Geometry, dict[str, list[float]]]:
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
        if name == "table_i":           # the controllers' model: what `ansmc identify` wrote
            robot = Geometry.from_toml(out / "identified.toml")
            friction = json.loads((out / "identification.json").read_text())["friction"]
    return rows, figures, robot, friction


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--readme", metavar="FILE", help="replace the identification section of FILE")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        rows, figures, robot, friction = run(Path(tmp))
        control_rows = control(robot, friction)
        cores = len(os.sched_getaffinity(0))
        body = "\n".join(rows) + (f"\n\nMeasured by `benchmarks/identify.py` on {cores} cores (shared machine); "
                                  "errors of the WLS estimate against the true base parameters. A base parameter is "
                                  "well excited when its WLS relative standard deviation is at most 1.5 %.\n")
        control_body = "\n".join(control_rows) + (
            f"\n\n`{CONTROLLER}` on the MuJoCo robot of `table_i` with the eq. (31) friction, the paper's circle for "
            "10 s sampled at h = 1 ms (encoders: the angles rounded to the counts, the velocity their backward "
            "difference; mid-hold: the friction model at θ̇a + (h/2) v, `hold = h`), measured by "
            "`benchmarks/identify.py`.\n")
        print(body + "\n" + control_body)
        if args.readme:
            page = Path(args.readme)
            replace_section(page, "identification", body)
            replace_section(page, "identification-control", control_body)
            target = page.parent / "identification"
            target.mkdir(exist_ok=True)
            for name, figure in figures.items():
                shutil.copyfile(figure, target / f"validation_{name}.png")
    return 0


if __name__ == "__main__":
    np.set_printoptions(precision=4)
    raise SystemExit(main())
