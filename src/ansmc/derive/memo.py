"""SymPy's simplifications of the model, looked up instead of run again.

The model of :func:`ansmc.derive.derive` is symbolic in every geometry parameter, so
``sp.simplify`` of its mass and Coriolis entries has the same results for every robot; it
takes about 1.6 of the 2.2 seconds of a derivation. The package ships those results (``memo.json``, written by
``ansmc derive --write-memo``) and :class:`Memo` looks each one up by the SHA-256 of its
input's ``srepr``: a changed derivation has other inputs, misses, and SymPy runs again, so a
lookup can never stand in for a different expression. ``derive(stored=False)`` runs every step;
the tests check that it gives the stored results (``tests/test_dynamics.py``).

Examples
--------
A miss runs SymPy and records the result; a memo made of the records answers without it:

>>> import sympy as sp
>>> from ansmc.derive.memo import Memo
>>> x = sp.Symbol("x", real=True)
>>> recording = Memo({})
>>> recording.simplify(sp.sin(x) ** 2 + sp.cos(x) ** 2), len(recording.made)
(1, 1)
>>> Memo(recording.made).simplify(sp.sin(x) ** 2 + sp.cos(x) ** 2)
1
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from functools import lru_cache
from pathlib import Path

import sympy as sp
from sympy.core.function import AppliedUndef

__all__ = ["MEMO_FILE", "Memo", "shipped"]

#: The results shipped with the package.
MEMO_FILE = Path(__file__).with_name("memo.json")


def _key(expr: sp.Basic) -> str:
    return hashlib.sha256(sp.srepr(expr).encode()).hexdigest()


class Memo:
    """``simplify`` that looks its result up by input, else runs SymPy.

    Parameters
    ----------
    results : mapping
        ``key -> srepr of the simplified expression`` (:attr:`made` of an earlier memo, or
        ``memo.json``).

    Attributes
    ----------
    made : dict
        Every result this memo gave, looked up or computed, by key: what ``memo.json`` holds.
    """

    def __init__(self, results: Mapping[str, str]) -> None:
        self.results = dict(results)
        self.made: dict[str, str] = {}

    def simplify(self, expr: sp.Expr) -> sp.Expr:
        """``sp.simplify(expr)``.

        A stored ``srepr`` is read back with the undefined functions of ``expr`` itself, so
        the coordinates keep their assumptions (``srepr`` drops those of a function).
        """
        key = _key(expr)
        if key in self.results:
            functions = {f.func.__name__: f.func for f in expr.atoms(AppliedUndef)}
            text = self.results[key]
            out = sp.sympify(text, locals={"Function": lambda name: functions.get(name) or sp.Function(name)})
        else:
            out = sp.simplify(expr)
            text = sp.srepr(out)
        self.made[key] = text
        return out

    def write(self, path: str | Path = MEMO_FILE) -> Path:
        """Write :attr:`made` as JSON (sorted keys: the same results give the same bytes)."""
        path = Path(path)
        path.write_text(json.dumps({"sympy": sp.__version__, "results": self.made}, indent=1, sort_keys=True) + "\n")
        return path


@lru_cache(maxsize=1)
def shipped() -> Memo:
    """The memo of ``memo.json`` (an empty one when the file is missing or unreadable)."""
    try:
        data = json.loads(MEMO_FILE.read_text(encoding="utf-8"))
        return Memo(data["results"])
    except (OSError, ValueError, KeyError, TypeError):
        return Memo({})
