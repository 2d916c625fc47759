"""Robustness studies: Monte Carlo and grid sweeps of the digital closed loop in compiled C.

* :mod:`ansmc.sweep.params`: a run's parameters (:class:`RunParams`), studies and presets;
* :mod:`ansmc.sweep.loop`: the parametric loop compiled once per controller, its C driver
  (sampling, quantisation, noise, saturation, delay) and the stability criterion;
* :mod:`ansmc.sweep.execute`: local processes or Dask distributed;
* :mod:`ansmc.sweep.table`: the tidy table and ``summary.json``;
* :mod:`ansmc.sweep.figures`: heat maps; :mod:`ansmc.sweep.report`: all of it in one call.
"""

from ansmc.sweep.loop import CRITERION
from ansmc.sweep.params import PRESETS, RunParams, Study, load_study, preset
from ansmc.sweep.report import SweepOutput, markdown, run_sweep

__all__ = ["CRITERION", "PRESETS", "RunParams", "Study", "SweepOutput", "load_study", "markdown", "preset",
           "run_sweep"]
