"""Controllers of the 3-RRR robot: `smc` (eq. 7), `ansmc_pid` (method [20], eq. 29) and the
proposed `ansmc_itsm` (eqs. 9, 18-20), as CasADi functions with one common signature.

See :func:`make_controller` and conventions §6.

>>> from ansmc.controllers import default_gains, make_controller, with_overrides
>>> gains = with_overrides(default_gains("smc"), {"kappa": "1.2"})
>>> gains
SMCGains(c=(10.0, 10.0, 10.0), kappa=(1.2, 1.2, 1.2), H=(5.0, 5.0, 5.0))
>>> make_controller("smc", gains).name
'smc'
"""

from .gains import (
    CONTROLLER_NAMES,
    AdaptParams,
    ITSMGains,
    PIDGains,
    RBFParams,
    SMCGains,
    default_gains,
    from_dict,
    gains_class,
    gains_from_toml,
    with_overrides,
)
from .gains import GAINS_CLASSES
from .laws import INPUT_NAMES, OUTPUT_NAMES, Controller, make_controller
from .rbf import sigma_numpy, weight_rate
from .sigma import NAME as _SIGMA, SigmaGains

GAINS_CLASSES[_SIGMA] = SigmaGains      # the certified variant, outside the paper's CONTROLLER_NAMES

__all__ = [
    "CONTROLLER_NAMES",
    "INPUT_NAMES",
    "OUTPUT_NAMES",
    "AdaptParams",
    "Controller",
    "ITSMGains",
    "PIDGains",
    "RBFParams",
    "SMCGains",
    "SigmaGains",
    "default_gains",
    "from_dict",
    "gains_class",
    "gains_from_toml",
    "make_controller",
    "sigma_numpy",
    "weight_rate",
    "with_overrides",
]
