"""Robustness studies: Monte Carlo and grid sweeps of the digital closed loop in compiled C.

* :mod:`ansmc.sweep.params`: a run's parameters (:class:`RunParams`), studies and presets;
* :mod:`ansmc.sweep.loop`: the parametric loop compiled once per controller, its C driver
  (sampling, quantisation, noise, saturation, delay) and the stability criterion;
* :mod:`ansmc.sweep.execute`: local processes or Dask distributed;
* :mod:`ansmc.sweep.table`: the tidy table and ``summary.json``;
* :mod:`ansmc.sweep.figures`: heat maps; :mod:`ansmc.sweep.report`: all of it in one call;
* :mod:`ansmc.sweep.certificate`: the Lyapunov map, V̇ ≤ tol, E and chattering over the design
  parameters (:data:`MAP_PANELS`, :func:`run_map`, :func:`map_markdown`).

A study's runs are drawn before anything is compiled or run:

>>> from ansmc.sweep import preset
>>> runs = preset("quick").runs(8)
>>> [(r.run, r.controller, r.delta_M) for r in runs[:3]]      # the nominal run of each controller first
[(0, 'smc', 0.1), (1, 'ansmc_pid', 0.1), (2, 'ansmc_itsm', 0.1)]
"""

from __future__ import annotations

from ansmc.lazy import lazy_exports

# Loaded on first use: the CLI reads the presets at start-up, and the engine, the
# table and the figures (matplotlib, pyarrow) cost most of a second to import.
__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "CRITERION": "loop", "PRESETS": "params", "RunParams": "params", "Study": "params",
    "load_study": "params", "preset": "params", "SweepOutput": "report", "markdown": "report",
    "run_sweep": "report", "DesignPoint": "certificate", "Panel": "certificate", "MAP_PANELS": "certificate",
    "run_map": "certificate", "map_markdown": "certificate"})
