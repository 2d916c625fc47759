"""The parametric digital loop compiled to C, and one run of it.

One library per controller and geometry holds three generated functions of
:func:`ansmc.sim.closed_loop.build_closed_loop` with ``parametric=True``
(``control``, ``plant_step``, ``tracking_error``; the scenario's numbers are
their input ``p``) and a driver, :data:`DRIVER`, that runs a whole 20 s run
per call. Per controller sample (every ``sample_ratio`` plant steps) the
driver measures ``theta_a`` (encoder count, then noise) and the rates (noise),
evaluates the law, saturates tau, pushes it through a delay line of ``delay``
samples (zeros until the first command arrives) and holds it over the period;
the controller state advances by forward Euler over the period. The plant runs
ode5 at h = 1 ms. The controller's model is evaluated at the true pose with
the measured rates: measurement errors reach it through e and the rates.

Stability criterion (:data:`CRITERION`): a run is diverged, and stopped at once,
when the state or the error stops being finite, when any ``|e_i|`` exceeds
:data:`E_ABORT`, or when a generated function rejects its input (the checked
entry points of :mod:`ansmc.codegen.guards`: ``tracking_error`` gets the pose
every step, so a pose outside the workspace or within the serial or parallel
singularity thresholds of :func:`ansmc.kinematics.check_pose` stops the run);
and also (not stopped) when ``max |e|`` over the last :data:`FINAL_WINDOW` s
exceeds :data:`E_FINAL`.
"""

from __future__ import annotations

import ctypes
import hashlib
import math
import os
import time
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

from ansmc.analysis.metrics import WINDOW, rms_errors, total_variation_rate
from ansmc.codegen import Group, render_group
from ansmc.geometry import Geometry
from ansmc.codegen.guards import STATUSES
from ansmc.kinematics import PARALLEL_THRESHOLD, SERIAL_THRESHOLD
from ansmc.runtime import compile_group
from ansmc.sim.closed_loop import build_closed_loop
from ansmc.sim.scenario import Scenario
from ansmc.sweep.params import RunParams

__all__ = ["CRITERION", "E_ABORT", "E_FINAL", "FINAL_WINDOW", "SweepLoop", "LoopLibrary", "run_one",
           "library_for", "paper_scenario"]

#: rad: any |e_i| above this stops the run as diverged (the paper's errors are < 1e-3).
E_ABORT = 0.5
STATUS_BASE = 16
#: rad and s: a run is also diverged if max |e| over the last FINAL_WINDOW s exceeds E_FINAL.
E_FINAL = 0.05
FINAL_WINDOW = 5.0
#: The stability criterion in words, as the reports state it.
CRITERION = (f"diverged if at any 1 ms step the state or e becomes non-finite, any |e_i| > {E_ABORT} rad, or "
             f"the pose leaves the workspace or comes near a singularity (|sin theta_p| < {SERIAL_THRESHOLD} "
             f"or parallel measure < {PARALLEL_THRESHOLD}, as ansmc.kinematics.check_pose; the generated "
             f"code's status) - the run stops there - or if max |e_i| over the last {FINAL_WINDOW:g} s > "
             f"{E_FINAL} rad; else stable")
#: The driver's stop reasons; ``STATUS_BASE + s``: a generated function returned status s.
REASONS = {0: "", 1: "non-finite", 2: f"|e| above {E_ABORT} rad", 4: f"final |e| above {E_FINAL} rad",
           **{STATUS_BASE + st.code: st.name.lower().replace("_", " ") for st in STATUSES if st.code}}

DRIVER = """#include <math.h>
#include "{header}"

int {prefix}sweep_run(const double* x0, const double* p, int n, int ratio, int delay, double h,
                      double tau_max, double q, double sig_th, double sig_om, const double* noise,
                      double e_abort, double* e_out, double* tau_out, double* x_end,
                      int* reason);

/* One run of n plant steps; returns the steps done (n unless diverged, see *reason). */
int {prefix}sweep_run(const double* x0, const double* p, int n, int ratio, int delay, double h,
                      double tau_max, double q, double sig_th, double sig_om, const double* noise,
                      double e_abort, double* e_out, double* tau_out, double* x_end,
                      int* reason) {{
  const double* arg[{sz_arg}];
  double* res[{sz_res}];
  double x[{nx}], xp_next[6], th[3], eps[3], vm[3], tau[3], dxc[{nxc1}], applied[3], t, period;
  double line[3 * 64];
  int k, i, j = 0, slot, status;
  for (i = 0; i < {nx}; ++i) x[i] = x0[i];
  for (i = 0; i < 3; ++i) applied[i] = 0.0;
  for (i = 0; i < 3 * 64; ++i) line[i] = 0.0;
  period = (double)ratio * h;
  *reason = 0;
  for (k = 0; k <= n; ++k) {{
    t = (double)k * h;
    arg[0] = &t; arg[1] = x;
    res[0] = e_out + 3 * k; res[1] = th;
    if ((status = {err}(arg, res, 0, 0, 0))) {{ *reason = {base} + status; break; }}
    for (i = 0; i < 3; ++i) {{
      double ei = e_out[3 * k + i];
      if (!isfinite(ei) || !isfinite(x[i]) || !isfinite(x[3 + i])) {{ *reason = 1; break; }}
      if (fabs(ei) > e_abort) {{ *reason = 2; break; }}
    }}
    if (*reason) break;
    if (k % ratio == 0) {{
      for (i = 0; i < 3; ++i) {{
        double m = th[i];
        if (q > 0.0) m = q * floor(m / q);
        if (noise) m += sig_th * noise[6 * j + i];
        eps[i] = m - th[i];
        vm[i] = x[3 + i] + (noise ? sig_om * noise[6 * j + 3 + i] : 0.0);
      }}
      arg[0] = &t; arg[1] = x; arg[2] = p; arg[3] = eps; arg[4] = vm;
      res[0] = tau; res[1] = dxc;
      if ((status = {ctrl}(arg, res, 0, 0, 0))) {{ *reason = {base} + status; break; }}
      for (i = 0; i < 3; ++i) {{
        if (tau[i] > tau_max) tau[i] = tau_max;
        if (tau[i] < -tau_max) tau[i] = -tau_max;
      }}
      slot = j % (delay + 1);
      for (i = 0; i < 3; ++i) line[3 * slot + i] = tau[i];
      if (j >= delay) {{
        slot = (j - delay) % (delay + 1);
        for (i = 0; i < 3; ++i) applied[i] = line[3 * slot + i];
      }}
      ++j;
    }}
    for (i = 0; i < 3; ++i) tau_out[3 * k + i] = applied[i];
    if (k == n) break;
    if (k % ratio == 0)
      for (i = 0; i < {nxc}; ++i) x[6 + i] = x[6 + i] + period * dxc[i];
    arg[0] = x; arg[1] = applied; arg[2] = &t; arg[3] = p;
    res[0] = xp_next;
    if ((status = {plant}(arg, res, 0, 0, 0))) {{ *reason = {base} + status; break; }}
    for (i = 0; i < 6; ++i) x[i] = xp_next[i];
  }}
  for (i = 0; i < {nx}; ++i) x_end[i] = x[i];
  return k;
}}
"""


def paper_scenario(controller: str, trajectory: Any = None) -> Scenario:
    """The scenario a sweep varies: the paper's, in the sampled mode (with ``trajectory``, a
    trajectory file's reference instead of the circle: :mod:`ansmc.sim.fourier`)."""
    extra = {} if trajectory is None else {"trajectory": trajectory}
    return Scenario(controller=controller, mode="sampled", **extra)


@dataclass(frozen=True)
class LoopLibrary:
    """Where a compiled sweep loop is (picklable: a worker loads it by path, or rebuilds it)."""

    geom: Geometry
    controller: str
    path: str
    symbol: str
    x0: tuple[float, ...]
    h: float
    n_steps: int
    trajectory: Any = None


def _build(geom: Geometry, controller: str, trajectory: Any = None) -> tuple[LoopLibrary, ctypes.CDLL]:
    scenario = paper_scenario(controller, trajectory)
    loop = build_closed_loop(geom, scenario, parametric=True)
    # tracking_error takes the pose X: render_group adds the pose_margins its check calls.
    fns = {"sweep_control": loop.control, "sweep_plant_step": loop.plant_step,
           "sweep_tracking_error": loop.tracking_error}
    name = f"sweep_{controller}" if trajectory is None else \
        f"sweep_{controller}_{hashlib.sha256(repr(trajectory).encode()).hexdigest()[:8]}"
    code = render_group(geom, name, "double", Group(fns))
    sym = {fn.name: fn.symbol for fn in code.functions}
    prefix = sym["sweep_control"][:-len("sweep_control")]
    n_xc = loop.controller.n_state
    driver = DRIVER.format(header=f"{code.stem}.h", prefix=prefix, nx=6 + n_xc, nxc=n_xc, nxc1=max(n_xc, 1),
                           err=sym["sweep_tracking_error"], ctrl=sym["sweep_control"], plant=sym["sweep_plant_step"],
                           base=STATUS_BASE,
                           # one pair of pointer arrays serves the three functions: the largest sizes
                           sz_arg=max(fn.work.sz_arg for fn in code.functions),
                           sz_res=max(fn.work.sz_res for fn in code.functions))
    lib = compile_group(code, {"driver.c": driver}, "sweep")
    info = LoopLibrary(geom, controller, lib._name, f"{prefix}sweep_run", tuple(loop.x0.tolist()),
                       scenario.h, scenario.n_steps, trajectory)
    return info, lib


@lru_cache(maxsize=None)
def library_for(geom: Geometry, controller: str, trajectory: Any = None) -> LoopLibrary:
    """Compile (or reuse from the cache) the sweep loop of ``controller``; once per process.
    ``trajectory``: the reference of a trajectory file instead of the paper's circle."""
    info, lib = _build(geom, controller, trajectory)
    _LOADED[info] = SweepLoop(info, lib)
    return info


_LOADED: dict[LoopLibrary, "SweepLoop"] = {}


class SweepLoop:
    """A loaded sweep loop: ``run(params)`` runs one run in C."""

    def __init__(self, info: LoopLibrary, lib: ctypes.CDLL | None = None) -> None:
        if lib is None:
            lib = ctypes.CDLL(info.path) if os.path.exists(info.path) else _build(info.geom, info.controller, info.trajectory)[1]
        self.info = info
        self._run = getattr(lib, info.symbol)
        self._run.restype = ctypes.c_int
        d, i, p = ctypes.c_double, ctypes.c_int, ctypes.c_void_p
        self._run.argtypes = [p, p, i, i, i, d, d, d, d, d, p, d, p, p, p, p]

    @staticmethod
    def get(info: LoopLibrary) -> "SweepLoop":
        """The process's loaded instance of ``info``."""
        if info not in _LOADED:
            _LOADED[info] = SweepLoop(info)
        return _LOADED[info]

    def simulate(self, params: RunParams) -> dict[str, Any]:
        """Raw arrays of one run: ``t``, ``e`` and ``tau`` (steps done + 1, 3), ``x_end``, ``steps``, ``reason``."""
        if params.controller != self.info.controller:
            raise ValueError(f"run {params.run} is for {params.controller}, this loop is {self.info.controller}")
        n, h = self.info.n_steps, self.info.h
        x0 = np.array(self.info.x0)
        p = np.array(params.model_params, dtype=np.float64)
        noisy = params.noise_theta > 0 or params.noise_omega > 0
        noise = (np.random.default_rng(params.run).standard_normal((n // params.sample_ratio + 1, 6))
                 if noisy else None)
        q = 2.0 * math.pi / params.encoder_cpr if params.encoder_cpr else 0.0
        e = np.full((n + 1, 3), np.nan)
        tau = np.full((n + 1, 3), np.nan)
        x_end = np.empty(x0.size)
        reason = ctypes.c_int(0)
        done = self._run(x0.ctypes.data, p.ctypes.data, n, params.sample_ratio, params.delay, h,
                         params.tau_max, q, params.noise_theta, params.noise_omega,
                         None if noise is None else noise.ctypes.data, E_ABORT,
                         e.ctypes.data, tau.ctypes.data, x_end.ctypes.data, ctypes.byref(reason))
        steps = min(done, n)
        return {"t": np.arange(n + 1) * h, "e": e, "tau": tau, "x_end": x_end, "steps": steps,
                "reason": int(reason.value)}


def run_one(info: LoopLibrary, params: RunParams) -> dict[str, Any]:
    """One run and its row of the table (see :func:`ansmc.sweep.table.COLUMNS`)."""
    start = time.perf_counter()
    raw = SweepLoop.get(info).simulate(params)
    t, e, tau, reason = raw["t"], raw["e"], raw["tau"], raw["reason"]
    row: dict[str, Any] = params.to_dict()
    h = info.h
    if reason == 0:
        final = t >= t[-1] - FINAL_WINDOW - 1e-9
        e_final = float(np.max(np.abs(e[final])))
        if e_final > E_FINAL:
            reason = 4
        rms = rms_errors(t, e)
        chat = total_variation_rate(t, tau)
        in_window = (t >= WINDOW[0] - 1e-9)
        e_max = float(np.max(np.abs(e[in_window])))
    else:
        e_final = e_max = math.nan
        rms = chat = [math.nan] * 3
    row.update({f"rms_{i + 1}": rms[i] for i in range(3)})
    row["rms"] = float(np.sqrt(np.mean(np.square(rms))))
    row.update({f"chattering_{i + 1}": chat[i] for i in range(3)})
    row["chattering"] = float(np.mean(chat))
    row.update({"e_max": e_max, "e_final": e_final, "stable": reason == 0,
                "t_diverged": math.nan if reason in (0, 4) else raw["steps"] * h,
                "reason": REASONS[reason]})
    row["wall_time"] = time.perf_counter() - start
    return row
