# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 4. Your own robot: from a geometry file to verified C code and a microcontroller
#
# Nothing in `ansmc` is tied to the paper's robot. In this notebook you will take a robot of your own
# through the whole pipeline:
#
# 1. **write a geometry file** (conventions §3): here a variation of `examples/geometries/larger.toml`, with a
#    heavier platform, and see what a file that cannot work is refused with;
# 2. run **`ansmc.pipeline.generate_robot(path, out)`**: validation, derivation, verification,
#    C generation and compilation, a closed-loop smoke run, and its **report**;
# 3. **look at the generated C**: the documented header of one function;
# 4. **call it from Python**: `ansmc.Robot(geom, backend="c")` against `backend="casadi"`, and the
#    paper's controller running on the new robot in the compiled closed loop;
# 5. run it on an **emulated Cortex-M4F** (`ansmc mcu`, QEMU) with its cost report, when the ARM
#    toolchain and QEMU are installed.
#
# Everything is written under the notebook's output folder, not into the repository. Run time: about
# 15 s (the pipeline derives and compiles from scratch the first time; an unchanged robot is then served
# from the cache in under a second).

# %%
import importlib.util
import json
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Markdown, display

import ansmc
from ansmc import kinematics
from ansmc.pipeline import generate_robot
from ansmc.sim import Scenario, simulate, trajectory_from_toml

HERE = Path(__file__).resolve().parent if "__file__" in globals() else Path.cwd()
OUT = Path(os.environ.get("ANSMC_NOTEBOOK_OUTPUT", HERE / "_output")) / "04_geometry_to_mcu"
OUT.mkdir(parents=True, exist_ok=True)
np.set_printoptions(precision=5, linewidth=110)
print(f"ansmc {ansmc.__version__}; outputs go to {OUT}")

# %% [markdown]
# ## Step 1: a geometry file
#
# All SI units. The legs and the base are those of `larger.toml` (active links 0.4 m, passive links
# 0.6 m, a 1 m equilateral base); the platform is heavier (4 kg instead of 3, as if it carried a tool).
# The optional `[trajectory]` table sets the reference the pipeline checks and simulates: the paper's
# circle, scaled to a 6 cm radius about the home pose.

# %%
GEOMETRY = """\
# A variation of examples/geometries/larger.toml, written by notebooks/04_geometry_to_mcu.py:
# the same legs on a 1 m base, a heavier platform (a 1 kg tool on it).
name = "notebook_larger"

[base]
A = [[0.0, 0.0], [1.0, 0.0], [0.5, 0.8660254037844386]]

[platform]
circumradius = 0.2
vertex_angles_deg = [210.0, 330.0, 90.0]
mass = 4.0
inertia = 0.08

[active_link]
length = 0.4
mass = 1.0
com = 0.2
inertia = 0.0133

[passive_link]
length = 0.6
mass = 1.2
com = 0.3
inertia = 0.036

[kinematics]
branch = [1, 1, 1]
home = [0.5, 0.28867513459481287, 0.0]

[trajectory]
radius = 0.06
"""
geometry_path = OUT / "notebook_larger.toml"
geometry_path.write_text(GEOMETRY)
geom = ansmc.Geometry.from_toml(geometry_path)
print(f"wrote {geometry_path}")
print(f"robot {geom.name!r}: l1 = {geom.active_link.length} m, l2 = {geom.passive_link.length} m, "
      f"l3 = {geom.platform.circumradius} m, platform {geom.platform.mass} kg")
print(f"content hash (keys every derived artefact): {geom.content_hash[:16]}…")
print(f"at home: min |sin theta_p| = {kinematics.serial_measure(geom, np.asarray(geom.home)).min():.3f} "
      f"(serial threshold {kinematics.SERIAL_THRESHOLD}), parallel measure "
      f"{float(kinematics.parallel_measure(geom, np.asarray(geom.home))):.3f} (threshold {kinematics.PARALLEL_THRESHOLD})")

# %% [markdown]
# A file that cannot work is refused before anything is written, with a message naming the problem.
# With active links of 0.1 m instead of 0.4 m a leg reaches from 0.5 to 0.7 m, and the platform's
# vertices at the home pose are 0.38 m from the base joints:

# %%
broken = OUT / "too_short.toml"
broken.write_text(GEOMETRY.replace('name = "notebook_larger"', 'name = "too_short"')
                  .replace("length = 0.4", "length = 0.1"))
shutil.rmtree(OUT / "too_short", ignore_errors=True)
try:
    generate_robot(broken, OUT / "too_short")
except ansmc.GeometryError as err:
    print("refused:", err)
print(f"anything written for it: {(OUT / 'too_short').exists()}")

# %% [markdown]
# ## Step 2: the pipeline and its report
#
# `generate_robot` checks that the reference stays reachable and clear of both singularity types, derives
# the model (SymPy, then CasADi) and writes the derivation record, verifies it (skew-symmetry, SPD mass
# matrix, the two derivations against each other, a Lagrange-multiplier solve, energy conservation,
# FK/IK), generates the C, compiles it and compares it with CasADi, and runs 1 s of the proposed
# controller on the compiled closed loop. `say=print` shows the steps as they run.

# %%
robot_dir = OUT / "robot"
t0 = time.perf_counter()
result = generate_robot(geometry_path, robot_dir, say=print)
print(f"generate_robot: {time.perf_counter() - t0:.1f} s, cached: {result.cached}, all checks passed: {result.passed}")
assert result.passed

# %% [markdown]
# The report it wrote (`report.md`; `report.json` holds the same as data):

# %%
display(Markdown((robot_dir / "report.md").read_text()))

# %% [markdown]
# ## Step 3: the generated C
#
# `generated/<name>/double/` holds one `.c` and one header per group: the model, each controller, the
# closed-loop ode5 step and the Lyapunov monitor. Plain C99, no heap, no mutable static state,
# caller-owned work arrays, only `<math.h>`.

# %%
c_dir = robot_dir / "generated" / geom.name / "double"
for path in sorted(c_dir.iterdir()):
    print(f"  {path.name:<28} {path.stat().st_size / 1e3:7.1f} kB")

# %% [markdown]
# Each function is documented in its header: arguments with shapes and units, storage order, work
# sizes, stack use and operation count. The entry for the mass matrix, and the calling convention
# from the header's banner:

# %%
header = (c_dir / "ansmc_model.h").read_text()
fn = f"ansmc_{geom.name}_mass_matrix"
entry = re.search(rf"/\*\n \* {fn}:.*?\n{re.escape('int ' + fn)}\(.*?\);", header, re.S).group(0)
print(entry)
print()
print(re.search(r" \* Calling convention.*?\*/", header, re.S).group(0))

# %% [markdown]
# ## Step 4: calling the compiled C from Python
#
# `ansmc.Robot(geom, backend="c")` compiles the generated C on demand (cached, keyed by the source hash)
# and calls it through ctypes. The double build agrees with the CasADi functions it was generated from
# to the last bit on random workspace states:

# %%
robot_c = ansmc.Robot(geom, backend="c")
robot_ca = ansmc.Robot(geom, backend="casadi")
rng = np.random.default_rng(4)
poses = kinematics.sample_workspace(geom, 100, rng)
diff_M = diff_C = 0.0
for X in poses:
    theta_a = robot_ca.ik(X)[0]
    v = rng.normal(0.0, 1.0, 3)
    diff_M = max(diff_M, np.max(np.abs(robot_c.mass_matrix(theta_a, X=X) - robot_ca.mass_matrix(theta_a, X=X))))
    diff_C = max(diff_C, np.max(np.abs(robot_c.coriolis_matrix(theta_a, v, X=X)
                                       - robot_ca.coriolis_matrix(theta_a, v, X=X))))
theta_home = robot_c.ik(np.asarray(geom.home))[0]
print("M at home, compiled C (kg m^2):\n", robot_c.mass_matrix(theta_home))
print(f"{len(poses)} random states, largest |C build - CasADi|: M {diff_M:.1e} kg m^2, C {diff_C:.1e} kg m^2/s")

# %% [markdown]
# The paper's proposed controller (Table II gains, untuned for this robot) on the new robot, with the
# paper's friction, model error and disturbance, 10 s of the compiled closed loop (`backend="c"`: the
# whole ode5 step runs in C, Python only collects the log). The platform starts at rest at home, 6 cm
# from the first point of the reference.

# %%
trajectory = trajectory_from_toml(geometry_path)
t0 = time.perf_counter()
run = simulate(geom, Scenario(controller="ansmc_itsm", trajectory=trajectory, duration=10.0), backend="c")
print(f"10 s simulated in {time.perf_counter() - t0:.2f} s")
late = run.t >= 1.0
print("RMS joint error over t = 1 … 10 s (rad):", np.sqrt(np.mean(run.e[late] ** 2, axis=0)))
print("peak |tau| (N m):", np.max(np.abs(run.signals["tau"]), axis=0))

fig, (ax_xy, ax_e) = plt.subplots(1, 2, figsize=(11, 4), gridspec_kw={"width_ratios": [1, 1.6]})
desired = trajectory.poses(geom, run.t)
ax_xy.plot(desired[:, 0], desired[:, 1], "k--", lw=1, label="desired")
ax_xy.plot(run.X[:, 0], run.X[:, 1], color="#2ca02c", lw=1.2, label="actual")
ax_xy.set_aspect("equal")
ax_xy.set_xlabel("x (m)")
ax_xy.set_ylabel("y (m)")
ax_xy.legend(fontsize=8)
ax_xy.set_title("platform point P")
for i in range(3):
    ax_e.semilogy(run.t, np.maximum(np.abs(run.e[:, i]), 1e-12), lw=0.8, label=f"|e_{i + 1}|")
ax_e.axvline(8.0, color="grey", ls=":", label="disturbance on")
ax_e.set_xlabel("t (s)")
ax_e.set_ylabel("|e_i| (rad)")
ax_e.legend(fontsize=8, ncol=4)
ax_e.set_title("joint errors, compiled closed loop")
fig.suptitle(f"{geom.name}: proposed ANSMC with Table II gains")
fig.tight_layout()
fig.savefig(OUT / "closed_loop.png", dpi=110)
plt.show()

# %% [markdown]
# ## Step 5: on an emulated Cortex-M4F
#
# `ansmc mcu` cross-compiles the generated single-precision C of the proposed controller for a
# Cortex-M4F (`arm-none-eabi-gcc -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard`), runs it under
# QEMU (`mps2-an386`) and reports what each function costs there. (Without `--controller` and
# `--precision` it builds every controller in both precisions; `docs/firmware.md` has that matrix for
# every target.) It needs the ARM toolchain, QEMU and the `ansmc mcu` command itself; the cell runs it
# when all three are present and otherwise says what is missing and how to install it.

# %%
tools = {name: shutil.which(name) for name in ("arm-none-eabi-gcc", "qemu-system-arm")}
missing = [name for name, path in tools.items() if path is None]
mcu_help = None
if importlib.util.find_spec("ansmc.mcu") is not None:
    probe = subprocess.run([sys.executable, "-m", "ansmc", "mcu", "--help"], capture_output=True, text=True)
    mcu_help = probe.stdout if probe.returncode == 0 else None
if mcu_help is None:
    missing.append("the `ansmc mcu` command (module ansmc.mcu, registered in the CLI)")
elif not missing:
    import ansmc.mcu                                           # it may know of more it needs (make, newlib…)
    try:
        missing += [str(m) for m in getattr(ansmc.mcu, "missing_tools", list)()]
    except TypeError:                                          # a signature this notebook does not know
        pass

if not missing:
    command = [sys.executable, "-m", "ansmc", "mcu", "--json", "--controller", "ansmc_itsm", "--precision", "float"]
    if "--geometry" in mcu_help:                               # the new robot, if the command takes one
        command += ["--geometry", str(geometry_path)]
    if "--out" in mcu_help:                                    # keep its build out of the repository
        command += ["--out", str(OUT / "mcu")]
    print("running:", " ".join(command[1:]))
    t0 = time.perf_counter()
    mcu = subprocess.run(command, capture_output=True, text=True, timeout=800, cwd=OUT)
    if mcu.returncode != 0:
        raise RuntimeError(f"ansmc mcu failed (exit {mcu.returncode}):\n{mcu.stderr[-3000:]}")
    cost = json.loads(mcu.stdout)
    (OUT / "mcu.json").write_text(json.dumps(cost, indent=2) + "\n")
    print(f"ansmc mcu: {time.perf_counter() - t0:.1f} s; its cost report (as the command writes it, "
          f"also saved to {OUT / 'mcu.json'}):")
    text = json.dumps(cost, indent=2)
    print(text if len(text) < 6000 else text[:6000] + "\n… (truncated; the whole report is in mcu.json)")
else:
    print("Skipping the emulated Cortex-M4F run: missing " + ", ".join(missing) + ". "
          "On Debian or Ubuntu install the toolchain and the emulator with "
          "`sudo apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm` "
          "(after `apt-get update`); the `ansmc mcu` command comes with a version of ansmc that has "
          "the ansmc.mcu module. Found: " + (", ".join(f"{k} at {v}" for k, v in tools.items() if v) or "neither tool") + ".")

# %% [markdown]
# ## What to take away
#
# * A robot is a short TOML file; `generate_robot` (or `ansmc generate --geometry FILE`) turns it into a
#   verified model, documented C and a report, and refuses a file that cannot work before writing anything.
# * The C is the same model the Python side simulates: the compiled build agrees with CasADi to the bit,
#   and the compiled closed loop runs the paper's controller on the new robot.
# * The Table II gains were tuned for the paper's much lighter robot; on this one they still track the
#   circle, and `ansmc simulate --geometry FILE` lets you change any of them.
