"""Robustness studies: Monte Carlo and grid sweeps of the digital closed loop in compiled C.

* :mod:`ansmc.sweep.params`: a run's parameters (:class:`RunParams`), studies and presets;
* :mod:`ansmc.sweep.loop`: the parametric loop compiled once per controller, its C driver
  (sampling, quantisation, noise, saturation, delay) and the stability criterion;
* :mod:`ansmc.sweep.execute`: local processes or Dask distributed;
* :mod:`ansmc.sweep.table`: the tidy table and ``summary.json``;
* :mod:`ansmc.sweep.figures`: heat maps; :mod:`ansmc.sweep.report`: all of it in one call;
* :mod:`ansmc.sweep.certificate`: the Lyapunov map, V̇ ≤ tol, E and chattering over the design
  parameters (:data:`MAP_PANELS`, :func:`run_map`, :func:`map_markdown`).
"""

from __future__ import annotations

import importlib
from typing import Any

# Loaded on first use: the CLI reads the presets at start-up, and the engine, the
# table and the figures (matplotlib, pyarrow) cost most of a second to import.
_HOME = {"CRITERION": "loop", "PRESETS": "params", "RunParams": "params", "Study": "params",
         "load_study": "params", "preset": "params", "SweepOutput": "report", "markdown": "report",
         "run_sweep": "report", "DesignPoint": "certificate", "Panel": "certificate", "MAP_PANELS": "certificate",
         "run_map": "certificate", "map_markdown": "certificate"}

__all__ = sorted(_HOME)


def __getattr__(name: str) -> Any:
    if name not in _HOME:
        raise AttributeError(f"module 'ansmc.sweep' has no attribute {name!r}")
    return getattr(importlib.import_module(f"ansmc.sweep.{_HOME[name]}"), name)
