"""Operation counts of CasADi SX functions, as documented in the generated headers.

The generated C is a straight-line transcription of the SX algorithm: one C
statement per SX instruction. So the count is exact for the C before the C
compiler optimises it: one per instruction, reading inputs, writing outputs and
loading constants excluded.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass

import casadi as ca

__all__ = ["OpCount", "count_operations"]

_OP_NAMES: dict[int, str] = {getattr(ca, n): n[3:].lower() for n in dir(ca) if n.startswith("OP_")}
_NOT_COUNTED = frozenset({"input", "output", "const", "parameter"})
#: FPU arithmetic; ``sq`` is x*x, ``twice`` is 2*x, ``inv`` is 1/x.
ARITHMETIC = frozenset({"add", "sub", "mul", "div", "neg", "sq", "twice", "inv"})
#: Calls into <math.h> that are library routines on a microcontroller.
MATH_CALLS = frozenset({
    "sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "asinh",
    "acosh", "atanh", "exp", "expm1", "log", "log1p", "sqrt", "pow", "constpow", "erf",
    "erfinv", "hypot", "fmod", "remainder", "floor", "ceil",
})


@dataclass(frozen=True)
class OpCount:
    """Operations of one SX function.

    Attributes
    ----------
    by_op : tuple of (str, int)
        Count per CasADi operation (``"mul"``, ``"sin"``, ``"if_else_zero"``…), by name.
    arithmetic : int
        ``+ - * /``, negation, squares, doubling, inverses.
    math_calls : int
        Transcendental and other <math.h> routines (sin, cos, atan2, exp, sqrt, pow…).
    other : int
        Comparisons, selections and sign-like operations (fabs, fmax, sign, <, !, ?:),
        single instructions or branches on an FPU.
    """

    by_op: tuple[tuple[str, int], ...]
    arithmetic: int
    math_calls: int
    other: int

    @property
    def total(self) -> int:
        """All counted operations."""
        return self.arithmetic + self.math_calls + self.other

    def summary(self) -> str:
        """One line, e.g. ``"412 = 392 arithmetic (…) + 8 math (1 cos, 3 sqrt…) + 0 other"``."""
        def listing(kind: str) -> str:
            parts = [f"{n} {op}" for op, n in self.by_op if _kind(op) == kind]
            return f" ({', '.join(parts)})" if parts else ""
        return (f"{self.total} = {self.arithmetic} arithmetic{listing('arithmetic')}"
                f" + {self.math_calls} math{listing('math')} + {self.other} other{listing('other')}")


def _kind(op: str) -> str:
    return "arithmetic" if op in ARITHMETIC else "math" if op in MATH_CALLS else "other"


def count_operations(function: ca.Function) -> OpCount:
    """Count the instructions of an SX function's algorithm by kind.

    Parameters
    ----------
    function : casadi.Function
        An SX function (``function.is_a("SXFunction")``).

    Returns
    -------
    OpCount
    """
    ops = Counter(_OP_NAMES[function.instruction_id(k)] for k in range(function.n_instructions()))
    counted = {op: n for op, n in ops.items() if op not in _NOT_COUNTED}
    by_kind = Counter({"arithmetic": 0, "math": 0, "other": 0})
    for op, n in counted.items():
        by_kind[_kind(op)] += n
    return OpCount(tuple(sorted(counted.items())), by_kind["arithmetic"], by_kind["math"], by_kind["other"])
