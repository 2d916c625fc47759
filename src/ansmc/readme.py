"""Keep generated sections of the README in step with the code that produces them.

A section is delimited by ``<!-- BEGIN name -->`` and ``<!-- END name -->``;
everything between is replaced, so numbers in the README are never typed in.
"""

from __future__ import annotations

import re
from pathlib import Path

__all__ = ["replace_section"]


def replace_section(path: str | Path, name: str, body: str) -> None:
    """Replace the body of section ``name`` in the Markdown file at ``path``.

    Raises
    ------
    ValueError
        If the file has no such section.
    """
    path = Path(path)
    text = path.read_text(encoding="utf-8")
    pattern = re.compile(rf"(<!-- BEGIN {re.escape(name)} -->\n).*?(<!-- END {re.escape(name)} -->)", re.S)
    if not pattern.search(text):
        raise ValueError(f"{path} has no section <!-- BEGIN {name} --> ... <!-- END {name} -->")
    path.write_text(pattern.sub(lambda m: m.group(1) + body.rstrip("\n") + "\n" + m.group(2), text), encoding="utf-8")
