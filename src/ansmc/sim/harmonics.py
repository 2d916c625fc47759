"""The sines and cosines of time shared by every stage of an integrator step.

The time-varying parts of the scenario (the reference circle, the
disturbance) depend on t only through ``cos(w t)`` and ``sin(w t)`` for a few
frequencies w. A Runge-Kutta step evaluates them at ``t + dt`` for constant
stage offsets dt, and the angle-sum rule gets those from the values at t with
four multiplications and two additions, so the generated step calls
``sin``/``cos`` once per frequency rather than once per stage.
"""

from __future__ import annotations

import math

import casadi as ca

__all__ = ["Harmonics"]


class Harmonics:
    """``cos(w t)``, ``sin(w t)`` as SX symbols, one pair per frequency w.

    Expressions built with :meth:`cos_sin` depend on :attr:`symbols`; feed
    them :meth:`values` at t, or :meth:`shifted` values at ``t + dt``.
    """

    def __init__(self) -> None:
        self._frequencies: list[float] = []
        self._pairs: list[tuple[ca.SX, ca.SX]] = []

    def cos_sin(self, w: float) -> tuple[ca.SX, ca.SX]:
        """The pair for frequency ``w`` (rad/s), created on first use."""
        w = float(w)
        if w not in self._frequencies:
            k = len(self._frequencies)
            self._frequencies.append(w)
            self._pairs.append((ca.SX.sym(f"cos_w{k}t"), ca.SX.sym(f"sin_w{k}t")))
        return self._pairs[self._frequencies.index(w)]

    @property
    def symbols(self) -> ca.SX:
        """``[cos w0 t, sin w0 t, cos w1 t, …]``, (2 n_frequencies, 1)."""
        return ca.vertcat(ca.SX(0, 1), *[v for pair in self._pairs for v in pair])

    def values(self, t: ca.SX) -> ca.SX:
        """The harmonics at time ``t``, laid out as :attr:`symbols`."""
        return ca.vertcat(ca.SX(0, 1), *[f(w * t) for w in self._frequencies for f in (ca.cos, ca.sin)])

    def shifted(self, values: ca.SX, dt: float) -> ca.SX:
        """The harmonics at ``t + dt`` from their ``values`` at t (angle sums; dt a number, s)."""
        if dt == 0.0:
            return values
        out = []
        for k, w in enumerate(self._frequencies):
            c, s = values[2 * k], values[2 * k + 1]
            c_dt, s_dt = math.cos(w * dt), math.sin(w * dt)
            out += [c * c_dt - s * s_dt, s * c_dt + c * s_dt]
        return ca.vertcat(ca.SX(0, 1), *out)
