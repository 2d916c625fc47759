"""Identification of the robot's dynamic parameters from logged data.

Pipeline order: :mod:`.base` (identifiable combinations of the standard
parameters of :mod:`ansmc.derive.regressor`), then the excitation design, the
log reader and filters, the estimators, and the report and robot file.

The names below load their module on first use (cvxpy only for :func:`consistent`). The
user guide: docs/identification.md.

>>> from ansmc.identify import BASE_NAMES
>>> len(BASE_NAMES), BASE_NAMES[:3]
(19, ('ZZR_a1', 'ZZR_a2', 'ZZR_a3'))
"""

from ansmc.lazy import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "BASE_NAMES": "base",
    "RankReport": "base",
    "base_map": "base",
    "base_regressor": "base",
    "numeric_rank": "base",
    "DesignLimits": "design",
    "DesignOptions": "design",
    "Design": "design",
    "design_excitation": "design",
    "excitation_metrics": "design",
    "JointLog": "log",
    "FilterOptions": "log",
    "Samples": "log",
    "LogError": "log",
    "read_log": "log",
    "write_log": "log",
    "prepare": "log",
    "Estimate": "estimate",
    "ols": "estimate",
    "wls": "estimate",
    "consistent": "estimate",
    "predict": "estimate",
    "Identification": "report",
    "identify": "report",
    "robot_geometry": "report",
    "write_report": "report",
    "accuracy": "report",
    "validation_errors": "report",
})
