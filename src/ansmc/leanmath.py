"""Elementary functions spelt for lean generated code.

Each returns the same number as the plain spelling (to rounding) but costs
less once CasADi and the C compiler are done with it. The functions work on
NumPy arrays, Python floats and CasADi SX alike.
"""

from __future__ import annotations

import math
from typing import Any

__all__ = ["reciprocal", "atan2"]


def reciprocal(x: Any) -> Any:
    """``1 / x`` spelt so that CasADi keeps it one shared division.

    CasADi rewrites ``a * (1 / x)`` into ``a / x``, so a reciprocal written
    ``1 / x`` turns into a division at every use in the generated code.
    ``2 / (x + x)`` is the same number (doubling is exact) and is not rewritten.
    """
    return 2.0 / (x + x)


def atan2(y: Any, x: Any) -> Any:
    """``atan2(y, x)`` for SX as ``atan(y / x)`` plus the quadrant's +-pi.

    glibc's atan costs about half its atan2, and the closed loop takes one per
    joint and integrator stage. Agrees with atan2 to about 1 ulp, signed zeros
    included, except at x = -0 (-pi/2 for y > 0, where atan2 gives +pi/2) and at
    (0, 0) (NaN; atan2 gives 0). Unit-vector arguments never meet either.
    """
    import casadi as ca

    return ca.atan(y / x) + (x < 0) * ca.copysign(math.pi, y)
