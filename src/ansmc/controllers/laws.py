"""A registered controller as CasADi functions with one common signature (conventions §6).

:func:`make_controller` builds, for any registered controller type
(:mod:`ansmc.controllers.registry`; the paper's `smc`, `ansmc_pid`, `ansmc_itsm` in
:mod:`ansmc.controllers.library.paper`), the continuous-time function

    rate(xc, theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a, M_hat, C_hat) -> (tau, dxc, s, f_hat)

and the sampled update

    step(xc, theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a, M_hat, C_hat, h)
        -> (tau, xc_next, s, f_hat),   xc_next = xc + h·dxc (forward Euler).

Only SX operations are used, so the same functions can be code-generated to C.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import partial
from types import MappingProxyType

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike, NDArray

from .gains import Gains
from .protocol import ControllerType
from .registry import get

_N = 3
#: Inputs of every controller function, in order.
INPUT_NAMES: tuple[str, ...] = (
    "xc", "theta_d", "dtheta_d", "ddtheta_d", "theta_a", "dtheta_a", "M_hat", "C_hat",
)
#: Outputs of every controller function, in order.
OUTPUT_NAMES: tuple[str, ...] = ("tau", "dxc", "s", "f_hat")


@dataclass(frozen=True, eq=False)
class Controller:
    """A control law compiled to CasADi functions.

    Attributes
    ----------
    name : str
        Controller name, a registered one.
    gains : object
        The gains the functions were built with (an instance of ``kind.gains``).
    n_state : int
        Length of the controller state xc (0 for `smc`, 3 + 3L + 3 = 27 for the neural ones).
    layout : Mapping[str, slice]
        Slices of xc, from ``kind.layout``. The paper's: ``"integral"`` (3; ∫e dt for
        `ansmc_pid`, ∫|e|^n sgn(e) dt for `ansmc_itsm`), ``"W"`` (3L; vec(Ŵ), column-major
        of the L×3 Ŵ, N m), ``"K"`` (3; K̂, N m). Empty for `smc`.
    rate : casadi.Function
        ``(xc, theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a, M_hat, C_hat)`` ->
        ``(tau, dxc, s, f_hat)``. Joint vectors are (3, 1) in rad, rad/s, rad/s²; M_hat,
        C_hat are the controller's 3×3 model (kg m², kg m²/s); tau and f_hat in N m,
        s in rad/s, dxc the state rate (n_state, 1).
    step : casadi.Function
        Same inputs plus the sample time ``h`` (s) -> ``(tau, xc_next, s, f_hat)`` with
        xc_next = xc + h·dxc.
    law : callable
        The SX expressions behind ``rate``, with the model entering as products:
        ``law(xc, theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a, M_hat_times, C_hat_times)
        -> (tau, dxc, s, f_hat)`` with ``M_hat_times(a) = M_hat a`` (:data:`~ansmc.controllers.protocol.Product`). A closed
        loop that forms ``C_hat b`` more cheaply than ``C_hat`` itself builds on this.
    kind : ControllerType
        The registered type the controller was built from (label, colour, Lyapunov terms...).

    Examples
    --------
    One sample of `smc` at rest with a 1 mrad error on joint 1, Table I robot's model at home:

    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.controllers import make_controller
    >>> robot = ansmc.Robot()
    >>> theta_a, _ = robot.ik(robot.geom.home)
    >>> M, C = robot.mass_matrix(theta_a), robot.coriolis_matrix(theta_a, np.zeros(3))
    >>> smc = make_controller("smc")
    >>> e = np.array([1e-3, 0.0, 0.0])
    >>> tau, dxc, s, f_hat = smc.rate([], theta_a + e, np.zeros(3), np.zeros(3), theta_a, np.zeros(3), M, C)
    >>> smc.n_state, s.full().ravel().round(4), tau.full().ravel().round(4)     # s = c e; tau = kappa sgn(s) + H s
    (0, array([0.01, 0.  , 0.  ]), array([0.95, 0.  , 0.  ]))
    """

    name: str
    gains: Gains
    n_state: int
    layout: Mapping[str, slice]
    rate: ca.Function
    step: ca.Function
    law: Callable[..., tuple[ca.SX, ca.SX, ca.SX, ca.SX]]
    kind: ControllerType

    def __reduce__(self) -> tuple[Callable[..., Controller], tuple[str, Gains]]:
        # Pickled as its name and gains: the CasADi functions and the SX law are rebuilt from them
        # (a few ms), the same controller, so a run can be sent to another process.
        return make_controller, (self.name, self.gains)

    def initial_state(self) -> NDArray[np.float64]:
        """Controller state at t = 0 (``kind.initial_state``; the paper's: integrals 0,
        Ŵ(0) = W0·eye(L, 3), K̂(0) = K0).

        Returns
        -------
        numpy.ndarray, shape (n_state,)

        Examples
        --------
        >>> from ansmc.controllers import make_controller
        >>> xc0 = make_controller("ansmc_itsm").initial_state()
        >>> xc0.shape, xc0[:3], xc0[3:6]          # integrals 0; first column of W(0) = 0.1 eye(7, 3)
        ((27,), array([0., 0., 0.]), array([0.1, 0. , 0. ]))
        >>> make_controller("smc").initial_state().shape
        (0,)
        """
        xc = np.asarray(self.kind.initial_state(self.gains, self.layout), dtype=float).reshape(-1)
        if xc.shape != (self.n_state,):
            raise ValueError(f"controller {self.name!r}: initial_state has {xc.size} values, "
                             f"the layout {self.n_state}")
        return xc

    def unpack(self, xc: ArrayLike) -> dict[str, NDArray[np.float64]]:
        """Split a controller state into its parts.

        Parameters
        ----------
        xc : array_like, shape (n_state,)

        Returns
        -------
        dict
            One array per part of the layout; ``"W"`` (the weights, by convention the
            column-major vec of an L×3 matrix) reshaped to (L, 3). Paper's: ``"integral"``
            (3,), ``"W"`` (L, 3) and ``"K"`` (3,); empty for `smc`.

        Examples
        --------
        >>> from ansmc.controllers import make_controller
        >>> itsm = make_controller("ansmc_itsm")
        >>> parts = itsm.unpack(itsm.initial_state())
        >>> {key: value.shape for key, value in parts.items()}
        {'integral': (3,), 'W': (7, 3), 'K': (3,)}
        >>> parts["W"][:3]                       # W(0) = W0 eye(L, 3), N m
        array([[0.1, 0. , 0. ],
               [0. , 0.1, 0. ],
               [0. , 0. , 0.1]])
        """
        xc = np.asarray(xc, dtype=float).reshape(self.n_state)
        parts = {key: xc[sl] for key, sl in self.layout.items()}
        if "W" in parts:
            parts["W"] = parts["W"].reshape((-1, _N), order="F")
        return parts


def make_controller(name: str, gains: Gains | None = None) -> Controller:
    """Build registered controller ``name`` with ``gains`` (its defaults when None).

    Parameters
    ----------
    name : str
        A registered controller (``"smc"``, ``"ansmc_pid"``, ``"ansmc_itsm"``...).
    gains : object, optional
        Gains of the controller's gains class.

    Returns
    -------
    Controller

    Raises
    ------
    ValueError
        Unknown ``name``, ``gains`` of the wrong class for ``name``, or a layout whose
        slices do not tile 0..n_state.

    Examples
    --------
    >>> from ansmc.controllers import make_controller
    >>> controller = make_controller("ansmc_itsm")
    >>> controller.n_state, dict(controller.layout)
    (27, {'integral': slice(0, 3, None), 'W': slice(3, 24, None), 'K': slice(24, 27, None)})
    """
    kind = get(name)
    cls = kind.gains
    if gains is None:
        gains = cls()
    elif type(gains) is not cls:
        raise ValueError(f"controller {name!r} needs {cls.__name__}, got {type(gains).__name__}")
    layout = dict(kind.layout(gains))
    n_state = _check_layout(name, layout)

    law = partial(kind.law, gains, layout)
    xc = ca.SX.sym("xc", n_state, 1)
    theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a = (
        ca.SX.sym(key, _N) for key in INPUT_NAMES[1:6]
    )
    M_hat, C_hat = ca.SX.sym("M_hat", _N, _N), ca.SX.sym("C_hat", _N, _N)
    inputs = [xc, theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a, M_hat, C_hat]
    tau, dxc, s, f_hat = law(*inputs[:6], lambda a: ca.mtimes(M_hat, a), lambda b: ca.mtimes(C_hat, b))
    rate = ca.Function(
        f"{name}_rate", inputs, [tau, dxc, s, f_hat], list(INPUT_NAMES), list(OUTPUT_NAMES)
    )
    h = ca.SX.sym("h")
    step = ca.Function(
        f"{name}_step",
        [*inputs, h],
        [tau, xc + h * dxc, s, f_hat],
        [*INPUT_NAMES, "h"],
        ["tau", "xc_next", "s", "f_hat"],
    )
    return Controller(name, gains, n_state, MappingProxyType(layout), rate, step, law, kind)


def _check_layout(name: str, layout: Mapping[str, slice]) -> int:
    """The state length of ``layout``, whose slices must tile 0..n with unit step, in order."""
    stop = 0
    for part, sl in layout.items():
        if not (isinstance(sl, slice) and sl.start == stop and sl.stop is not None and sl.stop > stop
                and sl.step in (None, 1)):
            raise ValueError(f"controller {name!r}: layout part {part!r} = {sl!r} must be the slice "
                             f"{stop}:n that follows the previous part")
        stop = sl.stop
    return stop
