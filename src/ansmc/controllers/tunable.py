"""The sampled control laws with their gains as an input: what firmware tunes at run time.

:func:`tunable_step` builds, for one controller, the step of :mod:`ansmc.controllers.laws`
with one more input ``gains``, the vector of :func:`tunable_fields` (each a triple, one
value per joint), so that generated C takes the gains as data instead of constants:

    <name>_tunable_step(xc, theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a, M_hat, C_hat, h,
                        gains) -> (tau, xc_next, s, f_hat)

The structure of a controller stays compiled in: the ITSM exponents p, q, l, r and the
regularisation eps, the RBF network's width and centres (its size and the recurrence that
evaluates it depend on them). Evaluated at :func:`gain_vector` of the gains it was built
with, it equals ``make_controller(name, gains).step`` (the tests check it).
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from functools import partial
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import NDArray

from .gains import Gains, ITSMGains, PIDGains, SMCGains
from .laws import INPUT_NAMES
from .registry import get

__all__ = ["TUNABLE_FIELDS", "gain_vector", "tunable_fields", "tunable_law", "tunable_step"]

_N = 3
_NEURAL = ("c", "beta", "H", "rbf.Phi", "adapt.gamma", "adapt.lam")
#: Gains class -> the tunable fields, dotted paths of triples, in the order of the vector.
TUNABLE_FIELDS: dict[type, tuple[str, ...]] = {
    SMCGains: ("c", "kappa", "H"),
    PIDGains: _NEURAL,
    ITSMGains: _NEURAL,
}


def tunable_fields(gains: Gains) -> tuple[str, ...]:
    """The dotted field paths of ``gains`` that :func:`tunable_step` takes as input (none for a
    gains class not in :data:`TUNABLE_FIELDS`: everything compiled in)."""
    return TUNABLE_FIELDS.get(type(gains), ())


def _get(obj: object, path: str) -> tuple[float, ...]:
    for part in path.split("."):
        obj = getattr(obj, part)
    return obj  # type: ignore[return-value]


def gain_vector(gains: Gains) -> NDArray[np.float64]:
    """The ``gains`` input of :func:`tunable_step` for ``gains``, shape (3 * fields,)."""
    return np.array([v for path in tunable_fields(gains) for v in _get(gains, path)], dtype=float)


def _symbolic(gains: Gains, p: ca.SX) -> Gains:
    """A copy of ``gains`` whose tunable triples are the elements of ``p``.

    The dataclasses validate numbers; the copy is filled as their own ``__post_init__``
    does (``object.__setattr__`` on a frozen instance) and used only to build SX.
    """
    out = copy.deepcopy(gains)
    for k, path in enumerate(tunable_fields(gains)):
        *parents, name = path.split(".")
        owner: object = out
        for part in parents:
            owner = getattr(owner, part)
        object.__setattr__(owner, name, tuple(p[_N * k + i] for i in range(_N)))
    return out


def tunable_law(name: str, gains: Gains | None = None) -> tuple[Callable[..., Any], ca.SX, int]:
    """The law of controller ``name`` with its tunable gains symbolic.

    Returns
    -------
    law : callable
        As ``Controller.law``: ``law(xc, theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a,
        M_hat_times, C_hat_times) -> (tau, dxc, s, f_hat)``, the gains entering through ``p``.
    p : casadi.SX, shape (3 * len(tunable_fields),)
        The gains symbol.
    n_state : int
        Length of xc.
    """
    kind = get(name)
    gains = kind.gains() if gains is None else gains
    if type(gains) is not kind.gains:
        raise ValueError(f"controller {name!r} needs {kind.gains.__name__}, got {type(gains).__name__}")
    p = ca.SX.sym("gains", _N * len(tunable_fields(gains)))
    layout = dict(kind.layout(gains))
    n_state = sum(sl.stop - sl.start for sl in layout.values())
    return partial(kind.law, _symbolic(gains, p), layout), p, n_state


def tunable_step(name: str, gains: Gains | None = None) -> ca.Function:
    """The sampled law of controller ``name`` with its tunable gains as the last input.

    Parameters
    ----------
    name : str
        A registered controller (``"smc"``, ``"ansmc_pid"``, ``"ansmc_itsm"``...).
    gains : Gains, optional
        The compiled-in structure (and the defaults of :func:`gain_vector`); its defaults when None.

    Returns
    -------
    casadi.Function
        ``<name>_tunable_step(xc, theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a, M_hat, C_hat,
        h, gains) -> (tau, xc_next, s, f_hat)``, shapes and units as ``Controller.step``;
        ``gains`` is (3 * len(tunable_fields),) in the fields' units.
    """
    law, p, n_state = tunable_law(name, gains)
    xc = ca.SX.sym("xc", n_state, 1)
    joints = [ca.SX.sym(key, _N) for key in INPUT_NAMES[1:6]]
    M_hat, C_hat = ca.SX.sym("M_hat", _N, _N), ca.SX.sym("C_hat", _N, _N)
    h = ca.SX.sym("h")
    tau, dxc, s, f_hat = law(xc, *joints, lambda a: ca.mtimes(M_hat, a), lambda b: ca.mtimes(C_hat, b))
    return ca.Function(f"{name}_tunable_step", [xc, *joints, M_hat, C_hat, h, p],
                       [tau, xc + h * dxc, s, f_hat], [*INPUT_NAMES, "h", "gains"],
                       ["tau", "xc_next", "s", "f_hat"])
