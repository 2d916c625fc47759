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
# # 3. Reproducing the paper: Table III, Figs. 5-10, and what explains the differences
#
# The paper compares three controllers on one scenario (section IV): the platform tracks a circle of
# radius 3 cm at π rad/s (eq. 30) with joint friction (eq. 31), a 10 % model error and, from t = 8 s,
# an external disturbance (eq. 32); ode5 at 1 ms for 20 s. In this notebook you will:
#
# 1. run the three controllers on that scenario (`ansmc.analysis.run_controllers`): classic SMC
#    (eq. 7), the paper's method [20] (eq. 29) and the proposed ANSMC (eq. 18), Table II gains;
# 2. put our **Table III** beside the paper's (`table3`, `table3_markdown`);
# 3. draw **Figs. 5-10** (`ansmc.analysis.figures`);
# 4. run a few **sensitivities** (`ansmc.analysis.Case`, `run_cases`) that explain why our errors
#    are larger than the paper's: viscous friction off, and a larger learning rate Φ = 2500;
# 5. make an **animation** of the robot tracking the circle (a GIF).
#
# The claim to test is the *ordering* SMC > method [20] > proposed on every joint (conventions §7); the
# absolute numbers may differ because the paper's plant was a Simscape model from CAD and ours is the
# exact rigid model. Run time: about 30 s on 2 cores (eight 20 s simulations in all).

# %%
import json
import os
import time
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from IPython.display import Image, Markdown, display
from matplotlib.animation import FuncAnimation, PillowWriter

import ansmc
from ansmc import kinematics
from ansmc.analysis import PAPER_TABLE_III, Case, run_cases, run_controllers, save_figures, table3, table3_markdown
from ansmc.controllers import get, names
from ansmc.sim import Scenario

HERE = Path(__file__).resolve().parent if "__file__" in globals() else Path.cwd()
OUT = Path(os.environ.get("ANSMC_NOTEBOOK_OUTPUT", HERE / "_output")) / "03_reproduction"
OUT.mkdir(parents=True, exist_ok=True)
geom = ansmc.Geometry.table_i()
print(f"ansmc {ansmc.__version__}; robot {geom.name!r}; outputs go to {OUT}")
# The paper's three of the registered controllers (`ansmc reproduce` runs the others beside them),
# with the label each one is registered with.
PAPER = names(paper_only=True)
LABELS = {name: get(name).title for name in PAPER}
print("registered controllers:", ", ".join(names()), "; the paper's:", ", ".join(PAPER))

# %% [markdown]
# ## Step 1: the scenario and the three runs
#
# `Scenario()` holds the paper's defaults (conventions §5); the controllers' gains default to Table II.
# `run_controllers` checks the reference against the workspace for every controller, then simulates
# each one (CasADi's virtual machine, the controller evaluated in every ode5 stage: the paper's
# `continuous` Simulink set-up).

# %%
scenario = Scenario()
print(f"duration {scenario.duration} s, step h = {scenario.h * 1e3:g} ms, integrator {scenario.integrator}, "
      f"mode {scenario.mode}")
print(f"plant: model error {scenario.plant.model_error:.0%}, friction {scenario.plant.viscous} N m s/rad + "
      f"{scenario.plant.coulomb} N m sgn(dtheta), disturbance from t = {scenario.plant.disturbance_onset} s")
c = scenario.trajectory
print(f"reference: circle of radius {c.radius} m at {c.omega:.4f} rad/s about {c.centre_for(geom)} m, phi = {c.phi} rad")
print("workspace margins along the reference:",
      {k: round(v, 3) for k, v in scenario.check_workspace(geom).items()})

t0 = time.perf_counter()
results = run_controllers(geom, scenario, PAPER, progress=False)
print(f"three 20 s runs: {time.perf_counter() - t0:.1f} s")

# %% [markdown]
# ## Step 2: Table III beside the paper's
#
# `E_i` is the RMS of the joint error `e_i` over t = 1 … 20 s (eq. 33). The table also gives the
# chattering (total variation of τ per second), the convergence time and the peak torque.
# `table3` is the JSON structure `ansmc reproduce` writes; it is saved here too.

# %%
table = table3(results)
(OUT / "table3.json").write_text(json.dumps(table, indent=2) + "\n")
display(Markdown(table3_markdown(table, title="Table III, ours (continuous mode) and the paper's")))

# %% [markdown]
# The ordering the paper claims, checked joint by joint:

# %%
E = {name: np.array(m["E"]) for name, m in table["controllers"].items()}
ordering = np.all(E["smc"] > E["ansmc_pid"]) and np.all(E["ansmc_pid"] > E["ansmc_itsm"])
print(f"SMC > method [20] > proposed on every joint: {ordering}")
for name in E:
    print(f"  {LABELS[name]:<24} ours / paper per joint: "
          + ", ".join(f"{r:.2g}" for r in E[name] / np.array(PAPER_TABLE_III[name])))

# %% [markdown]
# ## Step 3: Figs. 5-10
#
# `save_figures` draws the six figures of the paper from the three runs (object-oriented matplotlib on
# the Agg canvas) and writes them as PNG files; each is shown below with what it compares.

# %%
paths = {p.stem: p for p in save_figures(results, geom, OUT)}
print("written:", ", ".join(p.name for p in paths.values()))

# %% [markdown]
# **Fig. 5**: the desired and actual path of the platform in the xy plane, with a zoom on the reaching
# phase (the robot starts at rest at home, 3 cm from the first desired point).

# %%
display(Image(filename=str(paths["fig5_xy"]), width=850))

# %% [markdown]
# **Fig. 6**: the platform angle φ(t) against its desired value 0, zoom on the first second.

# %%
display(Image(filename=str(paths["fig6_phi"]), width=850))

# %% [markdown]
# **Fig. 7**: the joint errors |e_i(t)| on a log scale. The disturbance starts at 8 s (marked).

# %%
display(Image(filename=str(paths["fig7_errors"]), width=850))

# %% [markdown]
# **Fig. 8**: the control torques τ_i(t), with a zoom just after the disturbance onset where SMC's
# switching term chatters.

# %%
display(Image(filename=str(paths["fig8_torques"]), width=850))

# %% [markdown]
# **Fig. 9**: the network's estimate f̂ against the true lumped uncertainty f (known in simulation),
# for the two neural controllers.

# %%
display(Image(filename=str(paths["fig9_uncertainty"]), width=850))

# %% [markdown]
# **Fig. 10**: the adaptive switching gains K̂_i(t), and |s_i| against the dead zone λ_i = 2 rad/s of
# eq. (19): |s| stays far inside it after the first milliseconds, so K̂ hardly adapts (notebook 02 shows
# what that does to the Lyapunov proof).

# %%
display(Image(filename=str(paths["fig10_gains"]), width=850))

# %% [markdown]
# ## Step 4: the sensitivities that explain the differences
#
# Our errors are several times the paper's. Conventions §7 asks that every factor of more than 2 be explained
# by a measured sensitivity, not a guess. `ansmc report` runs sixteen one-change-at-a-time cases; here
# are the two that matter most, each a `Case` (the paper's scenario with a few options changed):
#
# * **viscous friction off**: the viscous term `2 θ̇a` of eq. (31) is larger than what SMC's switching
#   gain κ = 0.9 N m can dominate; the paper's Simscape plant may have applied it differently;
# * **Φ = 2500**: a five times larger learning rate of the network (neural controllers only).
#
# `run_cases` runs the (case, controller) pairs in parallel on the local cores.

# %%
cases = [
    Case("viscous friction off", plant={"viscous": (0.0, 0.0, 0.0)}, controllers=PAPER),
    Case("Φ = 2500", gains={"rbf.Phi": "2500"}, controllers=("ansmc_pid", "ansmc_itsm")),
]
t0 = time.perf_counter()
sensitivity = run_cases(geom, cases)
print(f"{sum(len(c.concerns()) for c in cases)} runs of 20 s: {time.perf_counter() - t0:.1f} s")

rows = {"paper scenario": {name: m for name, m in table["controllers"].items()}} | sensitivity
lines = ["| case | controller | E1, E2, E3 (rad) | ours / paper (per joint) |", "|---|---|---|---|"]
for label, runs in rows.items():
    for name, m in runs.items():
        ratio = np.array(m["E"]) / np.array(PAPER_TABLE_III[name])
        lines.append(f"| {label} | {LABELS[name]} | " + ", ".join(f"{e:.2e}" for e in m["E"])
                     + " | " + ", ".join(f"{r:.2g}" for r in ratio) + " |")
display(Markdown("\n".join(lines)))


def gmean_ratio(name, m):
    """Geometric mean over the joints of ours / paper."""
    return float(np.exp(np.mean(np.log(np.array(m["E"]) / np.array(PAPER_TABLE_III[name])))))


for name in LABELS:
    factors = {label: gmean_ratio(name, runs[name]) for label, runs in rows.items() if name in runs}
    closest = min(factors, key=lambda label: abs(np.log(factors[label])))
    print(f"{LABELS[name]:<24} ours / paper (geometric mean over the joints): "
          + ", ".join(f"{label} {f:.2g}x" for label, f in factors.items()) + f"  -> closest: {closest}")

# %% [markdown]
# Without the viscous friction SMC lands on the paper's Table III (ratios near 1) and method [20] close to
# it; for the proposed controller the larger learning rate Φ brings it closer still than removing the
# friction. (The complete study, one change at a time with the step size, the integrator, ε, K̂(0),
# the sampled mode and more, is in the README, written by `ansmc report`.)
#
# ## Step 5: an animation of the robot tracking the circle
#
# The proposed controller's run, first 2 s (one lap of the circle): the robot drawn from the closed-form
# IK of the simulated platform pose, the path it has traced so far, and the desired circle. The frames
# are denser in the first half second, where the platform converges from home onto the circle. Saved as
# a GIF with matplotlib's Pillow writer (into the output folder, not the repository).

# %%
run = results["ansmc_itsm"]
frame_times = np.concatenate([np.linspace(0.0, 0.5, 21), np.linspace(0.55, 2.0, 20)])
frames = np.searchsorted(run.t, frame_times - 1e-9)
desired = scenario.trajectory.poses(geom, np.linspace(0.0, 2.0, 400))
base = np.asarray(geom.base)
l1, l2 = geom.active_link.length, geom.passive_link.length


def robot_lines(X):
    """Leg polylines A_i -> B_i -> C_i, (3, 3, 2), and the platform vertices, (3, 2), m."""
    theta_a, theta_p = kinematics.ik(geom, X)
    B = base + l1 * np.c_[np.cos(theta_a), np.sin(theta_a)]
    C = B + l2 * np.c_[np.cos(theta_a + theta_p), np.sin(theta_a + theta_p)]
    return np.stack([base, B, C], axis=1), C


fig, (ax, ax_zoom) = plt.subplots(1, 2, figsize=(10, 4.8), gridspec_kw={"width_ratios": [1.2, 1]})
for a in (ax, ax_zoom):
    a.plot(desired[:, 0], desired[:, 1], "k--", lw=1, label="desired circle (eq. 30)")
    a.set_aspect("equal")
    a.set_xlabel("x (m)")
ax.fill(*base.T, fill=False, ls=":", color="grey")
ax.set_ylabel("y (m)")
ax.set_xlim(-0.05, 0.55)
ax.set_ylim(-0.15, 0.47)
centre = np.asarray(scenario.trajectory.centre_for(geom))
ax_zoom.set_xlim(centre[0] - 0.045, centre[0] + 0.045)
ax_zoom.set_ylim(centre[1] - 0.045, centre[1] + 0.045)
ax_zoom.set_title("platform point P (zoom)")
legs = [ax.plot([], [], "-o", color="#2ca02c", lw=2, ms=3)[0] for _ in range(3)]
platform = ax.fill([0, 0, 0], [0, 0, 0], color="#2ca02c", alpha=0.4)[0]
trail, = ax_zoom.plot([], [], color="#2ca02c", lw=1.5, label="actual path (proposed)")
point, = ax_zoom.plot([], [], "o", color="#2ca02c")
target, = ax_zoom.plot([], [], "kx", label="desired point")
title = ax.set_title("")
ax_zoom.legend(loc="lower left", fontsize=8)


def draw(k):
    X = run.X[k]
    polylines, vertices = robot_lines(X)
    for leg, line in zip(legs, polylines):
        leg.set_data(line[:, 0], line[:, 1])
    platform.set_xy(vertices)
    trail.set_data(run.X[:k + 1, 0], run.X[:k + 1, 1])
    point.set_data([X[0]], [X[1]])
    Xd = scenario.trajectory.poses(geom, run.t[k:k + 1])[0]
    target.set_data([Xd[0]], [Xd[1]])
    title.set_text(f"proposed ANSMC, t = {run.t[k]:.2f} s, |P - P_d| = {1e6 * np.hypot(*(X[:2] - Xd[:2])):.1f} µm")
    return [*legs, platform, trail, point, target, title]


animation = FuncAnimation(fig, draw, frames=frames, interval=120, blit=False)
gif = OUT / "tracking.gif"
t0 = time.perf_counter()
animation.save(gif, writer=PillowWriter(fps=8), dpi=80)
plt.close(fig)
print(f"{len(frames)} frames written to {gif} ({gif.stat().st_size / 1e3:.0f} kB) in {time.perf_counter() - t0:.1f} s")
display(Image(filename=str(gif)))

# %% [markdown]
# ## What to take away
#
# * The ordering SMC > method [20] > proposed holds on every joint, as the paper claims.
# * Our errors are larger than the paper's on its scenario; the viscous friction term accounts for most
#   of the difference for SMC and method [20], and the learning rate Φ for the proposed controller.
# * The proposed controller converges onto the circle within about 0.2 s and then tracks it to a few
#   micro-radians at the joints.
