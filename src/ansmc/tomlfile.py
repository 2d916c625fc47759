"""The TOML input files (geometry, gains, study): every way a file can be unreadable, and
numbers checked against the range the model can represent, in one place.

Each reader names the file and the key in a one-line :class:`InputError` (a
``ValueError``; :func:`read_toml` raises the caller's error class when given, so a
geometry file's problems stay :class:`ansmc.GeometryError`).
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path
from typing import Any

from ansmc.errors import InputError

__all__ = ["LIMIT", "InputError", "bounded", "integer", "read_toml", "table"]

#: Largest magnitude of a number in an input file: beyond it products of a few terms
#: (m l^2 w^2, gains times errors) overflow double precision.
LIMIT = 1e100


def read_toml(path: str | Path, what: str, error: type[ValueError] = InputError) -> dict[str, Any]:
    """The parsed TOML file ``path`` (a ``what`` file: "geometry", "gains", "study").

    Raises
    ------
    InputError (or ``error``)
        One line naming the file: missing, a folder, unreadable, not UTF-8 (UTF-16, binary),
        or not valid TOML.
    """
    path = Path(path)
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise error(f"{path}: no such {what} file") from None
    except IsADirectoryError:
        raise error(f"{path} is a folder, not a {what} file") from None
    except OSError as err:
        raise error(f"{path}: cannot read the {what} file ({err.strerror})") from None
    if data.startswith((b"\xff\xfe", b"\xfe\xff")) or b"\x00" in data:
        raise error(f"{path}: not a text file (UTF-16 or binary); save the {what} file as UTF-8 text")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as err:
        raise error(f"{path}: not UTF-8 text (byte {err.start}); save the {what} file as UTF-8") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise error(f"{path}: not valid TOML: {err}") from None
    except RecursionError:
        raise error(f"{path}: nested too deeply to be a {what} file") from None


def bounded(value: Any, where: str, low: float = -LIMIT, high: float = LIMIT,
            error: type[ValueError] = InputError) -> float:
    """``value`` as a float, when it is a number (not a bool) in ``[low, high]``.

    Raises
    ------
    InputError (or ``error``)
        Naming ``where`` ("file: [table].key"), for a non-number, NaN, an infinity, an integer
        too large for a float, or a value out of the range.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise error(f"{where}: must be a number, got {type(value).__name__} {_short(value)}")
    try:
        x = float(value)
    except OverflowError:
        raise error(f"{where}: {_short(value)} is too large; must be in [{low:g}, {high:g}]") from None
    if not math.isfinite(x):
        raise error(f"{where}: must be finite, got {value!r}")
    if not low <= x <= high:
        raise error(f"{where}: must be in [{low:g}, {high:g}], got {_short(value)}")
    return x


def integer(value: Any, where: str, low: int, high: int, error: type[ValueError] = InputError) -> int:
    """``value`` when it is an integer (not a bool) in ``[low, high]``; else ``error`` naming ``where``."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise error(f"{where}: must be an integer, got {type(value).__name__} {_short(value)}")
    if not low <= value <= high:
        raise error(f"{where}: must be in [{low}, {high}], got {_short(value)}")
    return value


def table(value: Any, where: str, error: type[ValueError] = InputError) -> dict[str, Any]:
    """``value`` when it is a TOML table; else ``error`` naming ``where`` (``[grid] = 5``)."""
    if not isinstance(value, dict):
        raise error(f"{where}: must be a table of keys, got {type(value).__name__} {_short(value)}")
    return value


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 40 else f"{text[:20]}...({len(text)} characters)"
