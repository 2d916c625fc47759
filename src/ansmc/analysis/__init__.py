"""Analysis of simulation runs: the paper's metrics, Table III, Figs. 5-10, the reproduction
study and the Lyapunov monitor.

* :mod:`~ansmc.analysis.metrics`: RMS error (eq. 33), chattering, convergence time, and the
  paper's :data:`PAPER_TABLE_III` (conventions §7);
* :mod:`~ansmc.analysis.table3`: :func:`run_controllers` on a scenario, :func:`table3` beside the
  paper's, :func:`table3_markdown`;
* :mod:`~ansmc.analysis.figures`: :func:`fig5_xy` … :func:`fig10_gains`, :func:`save_figures`;
* :mod:`~ansmc.analysis.figure_server`: a run's figures drawn by a process started before the
  runs, matplotlib loading there while they go (``ansmc simulate`` and ``reproduce``);
* :mod:`~ansmc.analysis.study`: :class:`Case`, :func:`run_cases` and
  :func:`reproduction_report` (both modes, friction on and off, the sensitivities);
* :mod:`~ansmc.analysis.lyapunov`: :func:`lyapunov_monitor` (V and V̇ along a run, eqs. 23-28,
  conventions §8), :func:`lyapunov_markdown`, ``lyapunov_data`` and :func:`write_lyapunov` (``lyapunov.json``);
* :mod:`~ansmc.analysis.certificate`: :func:`check_certificate`, a controller's Lyapunov claim
  (:class:`Claim`, :func:`claim_of`) checked along a run with the run's own bounds,
  :func:`certificate_markdown`, and :func:`certificate_function` for firmware.

The names load their module on first use (matplotlib only when a figure is drawn).

>>> from ansmc.analysis import PAPER_TABLE_III
>>> PAPER_TABLE_III["ansmc_itsm"]
(1.181e-06, 9.27e-07, 5e-07)
"""

from ansmc.lazy import lazy_exports

# Bound now: the function has its module's name, and importing the module would otherwise leave
# the module where the function is expected.
from .table3 import table3

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "PAPER_TABLE_III": "metrics", "rms_errors": "metrics", "total_variation_rate": "metrics",
    "convergence_time": "metrics", "summary": "metrics",
    "run_controllers": "table3", "table3": "table3", "table3_markdown": "table3",
    "FIGURES": "figures", "fig5_xy": "figures", "fig6_phi": "figures", "fig7_errors": "figures",
    "fig8_torques": "figures", "fig9_uncertainty": "figures", "fig10_gains": "figures", "save_figures": "figures",
    "is_neural": "figures",
    "Case": "study", "SETTINGS": "study", "SENSITIVITIES": "study", "run_cases": "study",
    "reproduction_report": "study",
    "LyapunovReport": "lyapunov", "Violation": "lyapunov", "fit_network": "lyapunov",
    "lyapunov_markdown": "lyapunov", "lyapunov_monitor": "lyapunov", "write_lyapunov": "lyapunov_figures",
    "lyapunov_figure": "lyapunov_figures",
    "Claim": "certificate", "CertificateReport": "certificate", "check_certificate": "certificate",
    "claim_of": "certificate", "certificate_markdown": "certificate",
    "certificate_summary_markdown": "certificate", "certificate_function": "certificate",
})
