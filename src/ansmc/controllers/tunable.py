"""The sampled control laws with their gains as an input: what firmware tunes at run time.

Which gains are tunable, and what they mean, each controller declares itself
(``ControllerType.tunable``, :mod:`ansmc.controllers.protocol`; plugins too).
:func:`tunable_step` builds, for one controller, the step of :mod:`ansmc.controllers.laws`
with one more input ``gains``, the vector of :func:`tunable_fields` (each a triple, one
value per joint), so that generated C takes the gains as data instead of constants:

    <name>_tunable_step(xc, theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a, M_hat, C_hat, h,
                        gains) -> (tau, xc_next, s, f_hat)

What a controller does not declare stays compiled in: for the paper's, the structure (the
ITSM exponents p, q, l, r and the regularisation eps, the RBF network's width and centres:
its size and the recurrence that evaluates it depend on them); for `computed_torque`, the
hold T. A controller declaring nothing has an empty ``gains`` input. Evaluated at
:func:`gain_vector` of the gains it was built with, it equals ``make_controller(name,
gains).step`` (the tests check it).
"""

from __future__ import annotations

import copy
import dataclasses
from collections.abc import Callable
from functools import partial
from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import NDArray

from .gains import Gains
from .laws import INPUT_NAMES
from .protocol import field_at
from .registry import get

__all__ = ["SIGNS", "gain_signs", "gain_vector", "tunable_fields", "tunable_law", "tunable_step"]

_N = 3
#: What a tunable triple may hold, strictest first: the rule :func:`gain_signs` finds.
SIGNS = ("positive", "non-negative", "finite")


def tunable_fields(name: str) -> tuple[str, ...]:
    """The dotted field paths of the gains of controller ``name`` that :func:`tunable_step` takes
    as input, in order: its ``ControllerType.tunable`` (none: everything compiled in).

    Examples
    --------
    >>> from ansmc.controllers.tunable import tunable_fields
    >>> tunable_fields("smc"), tunable_fields("computed_torque")
    (('c', 'kappa', 'H'), ('kp', 'kd', 'viscous', 'coulomb'))
    """
    return tuple(get(name).tunable)


def gain_vector(name: str, gains: Gains | None = None) -> NDArray[np.float64]:
    """The ``gains`` input of :func:`tunable_step` of controller ``name`` at ``gains`` (its defaults
    when None), shape (3 * len(tunable_fields(name)),), each triple in its field's units.

    Examples
    --------
    >>> from ansmc.controllers import SMCGains
    >>> from ansmc.controllers.tunable import gain_vector
    >>> gain_vector("smc", SMCGains(kappa=1.2))
    array([10. , 10. , 10. ,  1.2,  1.2,  1.2,  5. ,  5. ,  5. ])
    """
    gains = get(name).gains() if gains is None else gains
    return np.array([v for path in tunable_fields(name) for v in field_at(gains, path)], dtype=float)


def _replaced(gains: Any, path: str, value: tuple[float, ...]) -> Any:
    """``gains`` with the triple at ``path`` set to ``value``, through the dataclasses' validation."""
    head, _, rest = path.partition(".")
    inner = _replaced(getattr(gains, head), rest, value) if rest else value
    return dataclasses.replace(gains, **{head: inner})


def _accepts(gains: Any, path: str, value: float) -> bool:
    try:
        _replaced(gains, path, (value,) * _N)
    except ValueError:
        return False
    return True


def gain_signs(name: str) -> dict[str, str]:
    """What each tunable triple of controller ``name`` may hold, one of :data:`SIGNS`, as its gains
    class decides: ``"positive"`` when it refuses 0 there, else ``"non-negative"`` when it refuses
    −1, else ``"finite"`` (asked at the defaults). The component's ``init`` checks each value so
    (and that it is finite): the gains class states the rule once, for Python and for C.

    Examples
    --------
    >>> from ansmc.controllers.tunable import gain_signs
    >>> gain_signs("computed_torque")
    {'kp': 'positive', 'kd': 'positive', 'viscous': 'non-negative', 'coulomb': 'non-negative'}
    """
    gains = get(name).gains()
    return {path: ("positive" if not _accepts(gains, path, 0.0) else
                   "non-negative" if not _accepts(gains, path, -1.0) else "finite")
            for path in tunable_fields(name)}


def _symbolic(name: str, gains: Gains, p: ca.SX) -> Gains:
    """A copy of ``gains`` whose tunable triples are the elements of ``p``.

    The dataclasses validate numbers; the copy is filled as their own ``__post_init__``
    does (``object.__setattr__`` on a frozen instance) and used only to build SX.
    """
    out = copy.deepcopy(gains)
    for k, path in enumerate(tunable_fields(name)):
        parent, _, leaf = path.rpartition(".")
        object.__setattr__(field_at(out, parent) if parent else out, leaf, tuple(p[_N * k + i] for i in range(_N)))
    return out


def tunable_law(name: str, gains: Gains | None = None) -> tuple[Callable[..., Any], ca.SX, int]:
    """The law of controller ``name`` with its tunable gains symbolic.

    Returns
    -------
    law : callable
        As ``Controller.law``: ``law(xc, theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a,
        M_hat_times, C_hat_times) -> (tau, dxc, s, f_hat)``, the gains entering through ``p``.
    p : casadi.SX, shape (3 * len(tunable_fields(name)),)
        The gains symbol.
    n_state : int
        Length of xc.
    """
    kind = get(name)
    gains = kind.gains() if gains is None else gains
    if type(gains) is not kind.gains:
        raise ValueError(f"controller {name!r} needs {kind.gains.__name__}, got {type(gains).__name__}")
    p = ca.SX.sym("gains", _N * len(tunable_fields(name)))
    layout = dict(kind.layout(gains))
    n_state = sum(sl.stop - sl.start for sl in layout.values())
    return partial(kind.law, _symbolic(name, gains, p), layout), p, n_state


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
        ``gains`` is (3 * len(tunable_fields(name)),) in the fields' units.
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
