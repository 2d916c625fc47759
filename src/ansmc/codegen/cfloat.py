"""True single precision for CasADi's C: float math functions and ``f`` literals.

CasADi's ``casadi_real="float"`` changes the typedef only: the body still calls
``sin``/``exp``/``pow``… and writes double literals, so every operation is
promoted to double (slow on a single-precision FPU, and flagged by
``-Wdouble-promotion -Wfloat-conversion``). :func:`to_single_precision` rewrites
the code (never comments or strings) into ``sinf``/``expf``/``powf``… and
``1.5f`` literals; :func:`double_constructs` finds what would remain.
"""

from __future__ import annotations

import re

import numpy as np

from .ctext import map_code, mask_non_code

__all__ = ["MATH_FUNCTIONS", "double_constructs", "float_literal", "to_single_precision"]

#: The double functions of C99's <math.h> that have an ``f``-suffixed float version.
MATH_FUNCTIONS: tuple[str, ...] = tuple("""
    acos asin atan atan2 cos sin tan acosh asinh atanh cosh sinh tanh exp exp2 expm1 log log10
    log1p log2 logb cbrt fabs hypot pow sqrt erf erfc lgamma tgamma ceil floor nearbyint rint
    round trunc fmod remainder copysign nextafter fdim fmax fmin fma frexp ldexp modf scalbn
""".split())

# A call: the name is not part of a longer identifier (casadi_fabs) or member access.
_MATH_CALL = re.compile(r"(?<![\w.])(" + "|".join(MATH_FUNCTIONS) + r")(?=\s*\()")
# An unsuffixed decimal floating constant: digits with a point and/or an exponent,
# not inside an identifier (a00) and not already followed by a suffix (1.5f).
_FLOAT_LITERAL = re.compile(r"(?<![\w.])(?:(?:\d+\.\d*|\.\d+)(?:[eE][+-]?\d+)?|\d+[eE][+-]?\d+)(?![\w.])")
_DOUBLE_TYPE = re.compile(r"\bdouble\b")

_F32 = np.finfo(np.float32)


def float_literal(value: float) -> str:
    """The shortest C float literal that denotes ``value`` rounded to single precision.

    Parameters
    ----------
    value : float
        The double constant CasADi wrote.

    Returns
    -------
    str
        E.g. ``"0.2f"``, ``"10.0f"``, ``"1.0e-09f"``: positional between 1e-4 and 1e7,
        scientific outside, always with a point so it reads as a floating constant.

    Raises
    ------
    ValueError
        If ``value`` overflows single precision or falls below its normal range
        (a silent change to inf, zero or a denormal would change the model).
    """
    with np.errstate(over="ignore"):
        single = np.float32(value)
    if not np.isfinite(single) or (value != 0.0 and abs(single) < _F32.tiny):
        raise ValueError(f"constant {value!r} is not representable in single precision")
    if single == 0.0 or 1e-4 <= abs(single) < 1e7:
        text = np.format_float_positional(single, unique=True, trim="0")
    else:
        text = np.format_float_scientific(single, unique=True, trim="0", exp_digits=2)
    return text + "f"


def _single(code: str) -> str:
    code = _FLOAT_LITERAL.sub(lambda m: float_literal(float(m.group())), code)
    return _MATH_CALL.sub(r"\1f", code)


def to_single_precision(text: str) -> str:
    """Rewrite CasADi C generated with ``casadi_real="float"`` into true single precision.

    Parameters
    ----------
    text : str
        C source.

    Returns
    -------
    str
        The source with float math functions and ``f``-suffixed literals.

    Raises
    ------
    ValueError
        If a constant does not fit single precision, or if anything double remains.
    """
    single = map_code(text, _single)
    left = double_constructs(single)
    if left:
        raise ValueError("double precision left after conversion: " + "; ".join(left[:5]))
    return single


def double_constructs(text: str) -> list[str]:
    """Double-precision math calls, unsuffixed floating literals and ``double`` in C code.

    Comments and strings are ignored.

    Parameters
    ----------
    text : str
        C source.

    Returns
    -------
    list of str
        One ``"line N: <construct>"`` per finding; empty for true single precision.
    """
    code = mask_non_code(text)
    found = []
    for pattern in (_MATH_CALL, _FLOAT_LITERAL, _DOUBLE_TYPE):
        for m in pattern.finditer(code):
            found.append((m.start(), f"line {code.count(chr(10), 0, m.start()) + 1}: {m.group()}"))
    return [text for _, text in sorted(found)]
