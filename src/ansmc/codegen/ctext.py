"""Small, style-anchored edits of CasADi's C output.

CasADi writes one statement per line, top-level definitions starting in column 0
and bodies ending with a ``}`` that closes the definition's ``{``. The edits here
rely on that style and on the C lexical rules for comments and literals only, and
every edit is checked afterwards by compiling with ``-Werror`` (see the tests).
"""

from __future__ import annotations

import re
from typing import Callable

__all__ = ["explicit_conditions", "map_code", "mask_non_code", "silence_unused_parameters", "strip_trailing_space"]

# Comments and string/character literals: never edited, never searched.
_NON_CODE = re.compile(r"/\*.*?\*/|//[^\n]*|\"(?:\\.|[^\"\\\n])*\"|'(?:\\.|[^'\\\n])*'", re.S)

# A top-level function definition: ``<specifiers and type> name(<params>) {`` in column 0.
_DEFINITION = re.compile(r"^(?:[A-Za-z_]\w*[ \t*]+)+(?P<name>[A-Za-z_]\w*)\((?P<params>[^()]*)\)\s*\{", re.M)
_IDENTIFIER = re.compile(r"[A-Za-z_]\w*")
_BRACE = re.compile(r"[{}]")
# The declarations opening a body (``casadi_real a00, a01;``): statements go after them.
_DECLARATIONS = re.compile(r"(?:\n[ \t]+(?!return\b)(?:const[ \t]+)?[A-Za-z_]\w*[ \t*]+[\w \t,*\[\]]*;)*")


def map_code(text: str, transform: Callable[[str], str]) -> str:
    """Apply ``transform`` to the C code between comments and string literals.

    Parameters
    ----------
    text : str
        C source.
    transform : callable
        Maps a piece of code (containing no comment and no literal string) to its edit.

    Returns
    -------
    str
        ``text`` with every code piece transformed, comments and strings untouched.
    """
    pieces, pos = [], 0
    for m in _NON_CODE.finditer(text):
        pieces += [transform(text[pos:m.start()]), m.group()]
        pos = m.end()
    pieces.append(transform(text[pos:]))
    return "".join(pieces)


def mask_non_code(text: str) -> str:
    """``text`` with comments and string literals blanked out, offsets and newlines kept.

    Searches on the mask see only code, and its match offsets index ``text``.
    """
    return _NON_CODE.sub(lambda m: re.sub(r"[^\n]", " ", m.group()), text)


def _matching_brace(masked: str, open_at: int) -> int:
    depth = 0
    for brace in _BRACE.finditer(masked, open_at):
        if brace.group() == "{":
            depth += 1
        else:
            depth -= 1
            if depth == 0:
                return brace.start()
    raise ValueError(f"unbalanced braces after offset {open_at}")


def _parameter_names(params: str) -> list[str]:
    names = []
    for param in params.split(","):
        words = _IDENTIFIER.findall(param)
        if words and words != ["void"]:
            names.append(words[-1])
    return names


def silence_unused_parameters(text: str) -> str:
    """Add ``(void)p;`` for each parameter a function body never uses.

    CasADi's functions share one signature (``arg, res, iw, w, mem``), so most of
    them ignore some parameters, which ``-Wextra`` reports as ``-Wunused-parameter``.

    Parameters
    ----------
    text : str
        C source in CasADi's style.

    Returns
    -------
    str
        The source with a ``(void)`` statement opening each body that needs one.
    """
    masked = mask_non_code(text)
    edits: list[tuple[int, str]] = []
    for m in _DEFINITION.finditer(masked):
        open_at = m.end() - 1
        body = masked[open_at + 1:_matching_brace(masked, open_at)]
        params = _parameter_names(m.group("params"))
        # One scan of the body for all of them (a body can be 100 kB of straight-line code).
        used = set(re.findall(rf"\b(?:{'|'.join(map(re.escape, params))})\b", body)) if params else set()
        unused = [p for p in params if p not in used]
        if unused:
            # Keep CasADi's layout (one statement per line in multi-line bodies) and
            # C89's order (declarations first), which some embedded compilers want.
            at = open_at + 1 + _DECLARATIONS.match(body).end()
            sep = "\n  " if body.startswith("\n") else " "
            edits.append((at, "".join(f"{sep}(void){p};" for p in unused)))
    for at, insert in reversed(edits):
        text = text[:at] + insert + text[at:]
    return text


def strip_trailing_space(text: str) -> str:
    """Remove spaces at line ends (CasADi's banner has some), keep one final newline."""
    return "\n".join(line.rstrip() for line in text.rstrip("\n").split("\n")) + "\n"


# CasADi's if_else and logical not on reals: ``a16=(a16?a17:0);`` and ``a09=(!a06);``.
_REAL_SELECT = re.compile(r"\((a\d+)\?")
_REAL_NOT = re.compile(r"\(!(a\d+)\)")
_REAL_LOGIC = re.compile(r"\((a\d+)(&&|\|\|)(a\d+)\)")


def explicit_conditions(text: str) -> str:
    """Compare a real used as a condition with zero: ``(a16?`` -> ``(a16!=0?``, ``(!a6)`` -> ``(a6==0)``,
    ``(a1&&a2)`` -> ``(a1!=0&&a2!=0)`` (and ``||``).

    CasADi writes its selections and logical negations with a ``casadi_real`` as the
    condition; clang's ``-Wfloat-conversion`` (in ``-Wconversion``) rejects the implicit
    real-to-bool conversion. The comparison is what C does implicitly, so the values do
    not change.

    Parameters
    ----------
    text : str
        C source in CasADi's style.

    Returns
    -------
    str
        The source with explicit comparisons.
    """
    def edit(code: str) -> str:
        code = _REAL_LOGIC.sub(r"(\1!=0\2\3!=0)", code)
        return _REAL_NOT.sub(r"(\1==0)", _REAL_SELECT.sub(r"(\1!=0?", code))

    return map_code(text, edit)
