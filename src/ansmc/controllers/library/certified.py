"""`ansmc_sigma`: the proposed law with σ-modification and no dead zone, the certified variant
(:mod:`ansmc.controllers.sigma`, docs/certified_variant.md).

Surface, equivalent control and network of `ansmc_itsm`; the update laws of
:func:`ansmc.controllers.sigma.update_rates`. Registered for use by name (``listed=False``): the
Lyapunov map and the certificate study it beside `ansmc_itsm`; the commands that run every
controller side by side leave it out.
"""

from __future__ import annotations

from functools import partial

from .. import surfaces
from ..protocol import ControllerType
from ..sigma import NAME, SigmaGains, update_rates
from .paper import NEURAL_LYAPUNOV, neural_initial_state, neural_layout, sliding_law

__all__ = ["ANSMC_SIGMA", "CONTROLLERS"]

ANSMC_SIGMA = ControllerType(
    name=NAME, label="ANSMC-σ, certified variant", reference=None, color="#17becf", gains=SigmaGains,
    law=partial(sliding_law, surfaces.itsm, update_rates), layout=neural_layout,
    initial_state=neural_initial_state, lyapunov=NEURAL_LYAPUNOV, listed=False,
    description="the proposed controller with sigma-modification and no dead zone (certified variant)")

CONTROLLERS = (ANSMC_SIGMA,)
