"""Controllers of the 3-RRR robot: a protocol (:class:`ControllerType`), a registry, and the
control laws as CasADi functions with one common signature.

The paper's `smc` (eq. 7), `ansmc_pid` (method [20], eq. 29) and the proposed `ansmc_itsm`
(eqs. 9, 18-20) are in :mod:`ansmc.controllers.library.paper`; every module of
:mod:`ansmc.controllers.library` and every plugin (``--controller-file FILE.py``, entry-point
group ``ansmc.controllers``) is registered the same way (:mod:`ansmc.controllers.registry`).
:func:`make_controller` builds any of them. See conventions §6.

>>> from ansmc.controllers import default_gains, make_controller, with_overrides
>>> gains = with_overrides(default_gains("smc"), {"kappa": "1.2"})
>>> gains
SMCGains(c=(10.0, 10.0, 10.0), kappa=(1.2, 1.2, 1.2), H=(5.0, 5.0, 5.0))
>>> make_controller("smc", gains).name
'smc'
"""

from .gains import (
    AdaptParams,
    ITSMGains,
    PIDGains,
    RBFParams,
    SMCGains,
    controller_of,
    default_gains,
    from_dict,
    gains_class,
    gains_from_toml,
    gains_lines,
    gains_tables,
    non_negative,
    non_negative_per_joint,
    positive_per_joint,
    with_overrides,
)
from .laws import INPUT_NAMES, OUTPUT_NAMES, Controller, make_controller
from .protocol import ControllerType, LyapunovTerms, Product, no_state, zero_state
from .rbf import sigma_numpy, weight_rate
from .registry import controllers, get, load_file, names, register, source_digest, unregister
from .library.certified import SigmaGains

__all__ = [
    "INPUT_NAMES",
    "OUTPUT_NAMES",
    "AdaptParams",
    "Controller",
    "ControllerType",
    "ITSMGains",
    "LyapunovTerms",
    "PIDGains",
    "Product",
    "RBFParams",
    "SMCGains",
    "SigmaGains",
    "controller_of",
    "controllers",
    "default_gains",
    "from_dict",
    "gains_class",
    "gains_from_toml",
    "gains_lines",
    "gains_tables",
    "get",
    "load_file",
    "make_controller",
    "names",
    "no_state",
    "non_negative",
    "non_negative_per_joint",
    "positive_per_joint",
    "register",
    "sigma_numpy",
    "source_digest",
    "unregister",
    "weight_rate",
    "with_overrides",
    "zero_state",
]
