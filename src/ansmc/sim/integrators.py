"""Fixed-step explicit Runge-Kutta integrators.

``ode5`` is Simulink's fixed-step ode5: the Dormand-Prince tableau, 6 stages,
5th-order weights (the 7th, error-estimating stage is not used at fixed step).
The step is written with plain arithmetic, so ``f`` may work on NumPy arrays
or on CasADi SX expressions (code generation builds its step from this one).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction as F
from typing import Any, Callable

import numpy as np

__all__ = ["Tableau", "ODE5", "RK4", "TABLEAUS", "rk_step", "rk_step_offsets", "integrate"]


@dataclass(frozen=True)
class Tableau:
    """Butcher tableau of an explicit method: nodes ``c``, matrix ``a`` (lower), weights ``b``.

    Examples
    --------
    >>> from ansmc.sim import ODE5, RK4
    >>> ODE5.name, ODE5.c[:4], round(sum(ODE5.b), 12), [round(b, 4) for b in RK4.b]
    ('ode5', (0.0, 0.2, 0.3, 0.8), 1.0, [0.1667, 0.3333, 0.3333, 0.1667])
    """

    name: str
    c: tuple[float, ...]
    a: tuple[tuple[float, ...], ...]
    b: tuple[float, ...]

    @property
    def stages(self) -> int:
        """Number of stages (right-hand side evaluations per step).

        Examples
        --------
        >>> from ansmc.sim import ODE5, RK4
        >>> ODE5.stages, RK4.stages
        (6, 4)
        """
        return len(self.b)


def _tableau(name: str, c: list, a: list, b: list) -> Tableau:
    return Tableau(name, tuple(float(x) for x in c), tuple(tuple(float(x) for x in row) for row in a),
                   tuple(float(x) for x in b))


#: Dormand-Prince 5th order with a fixed step, Simulink's ode5 (6 stages, 5th-order weights).
ODE5 = _tableau(
    "ode5",
    c=[0, F(1, 5), F(3, 10), F(4, 5), F(8, 9), 1],
    a=[[], [F(1, 5)], [F(3, 40), F(9, 40)], [F(44, 45), F(-56, 15), F(32, 9)],
       [F(19372, 6561), F(-25360, 2187), F(64448, 6561), F(-212, 729)],
       [F(9017, 3168), F(-355, 33), F(46732, 5247), F(49, 176), F(-5103, 18656)]],
    b=[F(35, 384), 0, F(500, 1113), F(125, 192), F(-2187, 6784), F(11, 84)],
)
#: The classic 4-stage Runge-Kutta method.
RK4 = _tableau("rk4", c=[0, F(1, 2), F(1, 2), 1], a=[[], [F(1, 2)], [0, F(1, 2)], [0, 0, 1]],
               b=[F(1, 6), F(1, 3), F(1, 3), F(1, 6)])
#: The integrators by name, as ``Scenario.integrator`` and ``--integrator`` name them.
TABLEAUS = {"ode5": ODE5, "rk4": RK4}


def rk_step(f: Callable[[Any, Any], Any], t: Any, x: Any, h: Any, tableau: Tableau = ODE5) -> Any:
    """One step ``x(t) -> x(t + h)`` of ``dx/dt = f(t, x)``."""
    return rk_step_offsets(lambda dt, x_i: f(t + dt, x_i), x, h, tableau)


def rk_step_offsets(f: Callable[[Any, Any], Any], x: Any, h: Any, tableau: Tableau = ODE5) -> Any:
    """:func:`rk_step` with ``f(dt, x)`` called at the stage offsets ``dt = c_i h`` from t.

    For right-hand sides that treat the offsets, constants when h is a number,
    in their own way (:class:`ansmc.sim.harmonics.Harmonics`).
    """
    k: list[Any] = []
    for c_i, a_i in zip(tableau.c, tableau.a):
        x_i = x
        for a_ij, k_j in zip(a_i, k):
            if a_ij != 0.0:
                x_i = x_i + (h * a_ij) * k_j
        k.append(f(c_i * h, x_i))
    increment = 0.0
    for b_i, k_i in zip(tableau.b, k):
        if b_i != 0.0:
            increment = increment + b_i * k_i
    return x + h * increment


def integrate(f: Callable[[float, np.ndarray], np.ndarray], x0: np.ndarray, h: float, n_steps: int,
              t0: float = 0.0, tableau: Tableau = ODE5) -> np.ndarray:
    """Fixed-step integration; returns the states at ``t0 + k h``, (n_steps + 1, n).

    Examples
    --------
    ``dx/dt = -x`` over 1 s: RK4 at h = 0.1 s is accurate to 3e-7, ODE5 better:

    >>> import numpy as np
    >>> from ansmc.sim import ODE5, RK4, integrate
    >>> for tableau in (RK4, ODE5):
    ...     xs = integrate(lambda t, x: -x, np.array([1.0]), 0.1, 10, tableau=tableau)
    ...     print(tableau.name, xs.shape, f"{abs(xs[-1, 0] - np.exp(-1.0)):.1e}")
    rk4 (11, 1) 3.3e-07
    ode5 (11, 1) 1.2e-09
    >>> integrate(lambda t, x: -x, np.array([1.0]), 0.0, 10)
    Traceback (most recent call last):
    ...
    ValueError: step h must be positive, got 0.0
    """
    if not h > 0:
        raise ValueError(f"step h must be positive, got {h}")
    xs = np.empty((n_steps + 1, np.size(x0)))
    xs[0] = x0
    for k in range(n_steps):
        xs[k + 1] = rk_step(f, t0 + k * h, xs[k], h, tableau)
    return xs
