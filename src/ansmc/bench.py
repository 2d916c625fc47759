"""Benchmarks of the paper scenario per backend, measured side by side in one run.

``ansmc bench --json`` runs them. The 20 s paper scenario (``ansmc_itsm``,
continuous mode, ode5 at 1 ms) is timed on

* ``numpy``: the NumPy reference loop (:mod:`ansmc.sim.reference`), Python per stage;
* ``casadi``: :func:`ansmc.sim.closed_loop.simulate` in CasADi's virtual machine;
* ``c``: the same, the chunks running in compiled C (Python collects the log);
* ``c_loop``: the compiled loop alone, all 20,000 steps in one C call;
* ``mujoco_rk4``, ``mujoco_euler``: the peer a user would otherwise pick, MuJoCo's native
  ``mujoco.rollout`` of the project's MJCF of the same robot (:mod:`ansmc.interop.mjcf`), the plant
  alone (no controller, zero torque) at 1 ms, RK4 and Euler, 20,000 steps in one call.

``c_loop`` and the MuJoCo rollouts are timed in turns, best of five each, so that a loaded
machine slows them alike; ``vs_mujoco_rk4`` is the compiled loop's speed over MuJoCo RK4's.

Compilation is done (and cached) before timing. ``ns_per_call`` times the
generated C functions in a C loop (no Python per call). Speed is only ever
measured here, never in the tests.
"""

from __future__ import annotations

import ctypes
import datetime
import os
import platform
import time
from pathlib import Path
from typing import Any

import numpy as np

from ansmc.codegen import Group, render_group
from ansmc.codegen.opcount import count_operations
from ansmc.controllers import make_controller, names
from ansmc.derive.casadi_model import fk_functions, model_functions
from ansmc.geometry import Geometry
from ansmc.runtime import COMPILE_FLAGS, CClosedLoop, compile_group
from ansmc.sim.closed_loop import build_closed_loop, simulate
from ansmc.sim.reference import simulate_numpy
from ansmc.sim.scenario import Scenario

__all__ = ["run_benchmarks", "machine"]

_TIMER = """#define _POSIX_C_SOURCE 199309L
#include <time.h>
#include "{header}"

/* Mean ns per call of {symbol} over n calls with fixed inputs. */
double {symbol}_bench(const double** arg, double** res, int n);

double {symbol}_bench(const double** arg, double** res, int n) {{
  struct timespec a, b;
  int k;
  clock_gettime(CLOCK_MONOTONIC, &a);
  for (k = 0; k < n; ++k) {symbol}(arg, res, 0, 0, 0);
  clock_gettime(CLOCK_MONOTONIC, &b);
  return ((double)(b.tv_sec - a.tv_sec) * 1e9 + (double)(b.tv_nsec - a.tv_nsec)) / n;
}}
"""


def machine() -> str:
    """CPU model, cores and Python version of this machine."""
    cpu = platform.processor() or "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}"


def _ns_per_call(geom: Geometry, name: str, function: Any, inputs: list[np.ndarray], n: int) -> float:
    """Time one CasADi function's generated C in a C loop."""
    code = render_group(geom, f"bench_{name}", "double", Group({name: function}))
    (fn,) = code.functions
    timer = _TIMER.format(header=f"{code.stem}.h", symbol=fn.symbol)
    bench = getattr(compile_group(code, {"timer.c": timer}, "bench"), f"{fn.symbol}_bench")
    bench.restype = ctypes.c_double
    bench.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_int]
    args = [np.asfortranarray(a, dtype=np.float64).ravel(order="F") for a in inputs]
    outs = [np.zeros(function.nnz_out(i)) for i in range(function.n_out())]
    arg = (ctypes.c_void_p * max(len(args), 1))(*[a.ctypes.data if a.size else None for a in args])
    res = (ctypes.c_void_p * max(len(outs), 1))(*[o.ctypes.data if o.size else None for o in outs])
    bench(arg, res, 1000)                                   # warm up
    return float(min(bench(arg, res, n) for _ in range(5)))


def _timed(fn: Any) -> tuple[float, Any]:
    start = time.perf_counter()
    out = fn()
    return time.perf_counter() - start, out


def run_benchmarks(geom: Geometry | None = None, numpy_duration: float = 20.0,
                   say: Any = None, peers: dict[str, Any] | None = None) -> dict[str, Any]:
    """Run every benchmark; return the ``ansmc bench --json`` structure.

    Parameters
    ----------
    numpy_duration : float
        Simulated seconds of the NumPy loop (slow: about 8 s of wall time per
        simulated second); its wall time is scaled to 20 s when shorter.
    peers : dict, optional
        Name -> a function running 20,000 steps of another simulator, timed in turns with
        the compiled loop (``ansmc bench`` passes ``mujoco_rk4`` and ``mujoco_euler``,
        :func:`ansmc.interop.mjcf.mujoco_rollout`).
    """
    geom = Geometry.table_i() if geom is None else geom
    say = say or (lambda message: None)
    scenario = Scenario(controller="ansmc_itsm")
    loop = build_closed_loop(geom, scenario)
    compiled = CClosedLoop(loop.step, geom, scenario.h)      # compile before timing
    simulate(geom, scenario.replace(duration=0.01), backend="c")

    wall: dict[str, float] = {}
    say("casadi: 20 s paper scenario in CasADi's VM ...")
    wall["casadi"], _ = _timed(lambda: simulate(geom, scenario))
    say("c: the same with the compiled closed loop ...")
    wall["c"], _ = _timed(lambda: simulate(geom, scenario, backend="c"))
    peers = peers or {}
    say(f"c_loop beside {', '.join(peers) or 'no peer'}, in turns ...")
    turns: dict[str, list[float]] = {"c_loop": [], **{name: [] for name in peers}}
    for _ in range(5):
        turns["c_loop"].append(_timed(lambda: compiled.run(loop.x0, 0, scenario.n_steps))[0])
        for name, run in peers.items():
            turns[name].append(_timed(run)[0])
    wall.update({name: min(times) for name, times in turns.items()})
    say(f"numpy: {numpy_duration:g} s of the NumPy reference loop ...")
    t_numpy, _ = _timed(lambda: simulate_numpy(geom, scenario.replace(duration=numpy_duration)))
    wall["numpy"] = t_numpy * scenario.duration / numpy_duration

    say("ns per call of the generated C ...")
    rng = np.random.default_rng(0)
    X = np.asarray(geom.home) + [0.01, -0.01, 0.05]
    v = rng.normal(0.0, 0.5, 3)
    model = model_functions(geom) | fk_functions(geom)
    M, C = model["mass_matrix"](X).full(), model["coriolis_matrix"](X, v).full()
    theta_a = model["ik"](X)[0].full().ravel()
    ns: dict[str, float] = {
        "mass_matrix": _ns_per_call(geom, "mass_matrix", model["mass_matrix"], [X], 200_000),
        "coriolis_matrix": _ns_per_call(geom, "coriolis_matrix", model["coriolis_matrix"], [X, v], 200_000),
        "forward_dynamics": _ns_per_call(geom, "forward_dynamics", model["forward_dynamics"],
                                         [X, v, np.zeros(3)], 200_000),
        "fk": _ns_per_call(geom, "fk", model["fk"], [theta_a, np.asarray(geom.home)], 100_000),
    }
    for name in names():
        ctrl = make_controller(name)
        inputs = [ctrl.initial_state(), theta_a + 1e-3, v, v, theta_a, v, 0.9 * M, 0.9 * C, np.array([1e-3])]
        ns[f"{name}_step"] = _ns_per_call(geom, f"{name}_step", ctrl.step, inputs, 200_000)
    ns["closed_loop_step"] = wall["c_loop"] / scenario.n_steps * 1e9
    ops = count_operations(loop.step)
    return {
        "date": datetime.date.today().isoformat(),
        "machine": machine(),
        "compile_flags": " ".join(COMPILE_FLAGS),
        "scenario": "ansmc_itsm, continuous mode, ode5 at h = 1 ms, 20 s",
        "scenario_wall_s": wall,
        "realtime_factor": {k: scenario.duration / t for k, t in wall.items()},
        "speedup_vs_numpy": {k: wall["numpy"] / t for k, t in wall.items()},
        "vs_mujoco_rk4": wall["mujoco_rk4"] / wall["c_loop"] if "mujoco_rk4" in wall else None,
        "vs_mujoco_euler": wall["mujoco_euler"] / wall["c_loop"] if "mujoco_euler" in wall else None,
        "ns_per_call": ns,
        "operations_per_step": {"total": ops.total, "arithmetic": ops.arithmetic,
                                "math_calls": ops.math_calls, "other": ops.other},
        "numpy_simulated_s": numpy_duration,
    }


def markdown(result: dict[str, Any]) -> str:
    """The README table of a benchmark result."""
    wall, rtf, speed = result["scenario_wall_s"], result["realtime_factor"], result["speedup_vs_numpy"]
    what = {"numpy": "NumPy reference loop (SymPy model, Python per stage)",
            "casadi": "CasADi VM (`simulate`, backend casadi)",
            "c": "compiled C, Python collects the log (`simulate`, backend c)",
            "c_loop": "compiled C loop alone (one call for 20,000 steps)",
            "mujoco_rk4": "MuJoCo `rollout`, plant alone, RK4 at 1 ms (no controller)",
            "mujoco_euler": "MuJoCo `rollout`, plant alone, Euler at 1 ms (no controller)"}
    ops = result["operations_per_step"]
    lines = [f"Measured {result['date']} on {result['machine']} with `ansmc bench` "
             f"(C built with `{result['compile_flags']}`); {result['scenario']}"
             + ("" if result["numpy_simulated_s"] >= 20 else
                f", NumPy loop timed over {result['numpy_simulated_s']:g} s and scaled") + ".",
             "", "| backend | wall time of the 20 s scenario | real-time factor | vs NumPy |", "|---|---|---|---|"]
    for key in ("numpy", "casadi", "c", "c_loop", "mujoco_rk4", "mujoco_euler"):
        if key in wall:
            lines.append(f"| {what[key]} | {wall[key]:.3g} s | {rtf[key]:.3g}× | {speed[key]:.3g}× |")
    if result.get("vs_mujoco_rk4"):
        lines += ["", f"The compiled closed loop (plant, model and controller, ode5) runs "
                  f"{result['vs_mujoco_rk4']:.2g}× as fast as MuJoCo's RK4 and {result['vs_mujoco_euler']:.2g}× as "
                  "fast as its Euler on the plant alone at the same step, timed in turns in the same run."]
    lines += ["", f"One closed-loop ode5 step (6 stages of plant, model and controller): {ops['total']} operations "
              f"({ops['arithmetic']} arithmetic, {ops['math_calls']} math calls, {ops['other']} other), "
              f"{result['ns_per_call']['closed_loop_step']:.0f} ns.", "",
              "| generated C function | ns per call |", "|---|---|"]
    lines += [f"| `{name}` | {ns:.0f} |" for name, ns in result["ns_per_call"].items() if name != "closed_loop_step"]
    return "\n".join(lines) + "\n"
