"""Keep generated sections of the documentation in step with the code that produces them.

A section is delimited by ``<!-- BEGIN name -->`` and ``<!-- END name -->``;
everything between is replaced, so numbers in README.md and the pages under
``docs/`` are never typed in. Find which page holds a section with
``grep -rn "BEGIN name" README.md docs/``.
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterable, Mapping
from pathlib import Path

__all__ = ["check_sections", "has_section", "link_prefix", "replace_section", "replace_sections"]


def _pattern(name: str) -> re.Pattern[str]:
    return re.compile(rf"(<!-- BEGIN {re.escape(name)} -->\n).*?(<!-- END {re.escape(name)} -->)", re.S)


def has_section(paths: Iterable[str | Path], name: str) -> bool:
    """Whether one of the Markdown files ``paths`` holds section ``name`` (for an optional section).

    Examples
    --------
    >>> from pathlib import Path
    >>> from ansmc.readme import has_section
    >>> _ = Path("page.md").write_text("<!-- BEGIN table -->\n<!-- END table -->\n")
    >>> has_section(["page.md"], "table"), has_section(["page.md"], "other")
    (True, False)
    """
    return any(_pattern(name).search(Path(p).read_text(encoding="utf-8")) for p in paths)


def check_sections(paths: str | Path | Iterable[str | Path], names: Iterable[str]) -> None:
    """Check, before the work, that ``paths`` are writable UTF-8 files and hold every section of ``names``.

    Raises
    ------
    ValueError
        One line naming the file and what is wrong or missing.
    """
    paths = [Path(paths)] if isinstance(paths, (str, Path)) else [Path(p) for p in paths]
    texts = []
    for path in paths:
        try:
            texts.append(path.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise ValueError(f"--readme {path}: no such file") from None
        except IsADirectoryError:
            raise ValueError(f"--readme {path} is a folder, not a Markdown file") from None
        except UnicodeDecodeError:
            raise ValueError(f"--readme {path} is not UTF-8 text") from None
        except OSError as err:
            raise ValueError(f"--readme {path}: cannot read it ({err.strerror})") from None
        if not os.access(path, os.W_OK):
            raise ValueError(f"--readme {path} is not writable")
    for name in names:
        if not any(_pattern(name).search(text) for text in texts):
            raise ValueError(f"--readme {', '.join(map(str, paths))}: no section <!-- BEGIN {name} --> ... "
                             f"<!-- END {name} --> (grep -rn 'BEGIN {name}' README.md docs/)")


def replace_section(path: str | Path, name: str, body: str) -> None:
    """Replace the body of section ``name`` in the Markdown file at ``path``.

    Raises
    ------
    ValueError
        If the file has no such section.
    """
    path = Path(path)
    text = path.read_text(encoding="utf-8")
    pattern = _pattern(name)
    if not pattern.search(text):
        raise ValueError(f"{path} has no section <!-- BEGIN {name} --> ... <!-- END {name} -->")
    path.write_text(pattern.sub(lambda m: m.group(1) + body.rstrip("\n") + "\n" + m.group(2), text), encoding="utf-8")


def replace_sections(paths: Iterable[str | Path], sections: Mapping[str, str]) -> list[Path]:
    """Replace each named section in whichever of the Markdown files ``paths`` holds it.

    Parameters
    ----------
    paths
        The pages to update (for instance ``docs/reproduction.md`` and ``docs/lyapunov.md``).
    sections
        Section name → new body.

    Returns
    -------
    list of Path
        The files that were changed.

    Raises
    ------
    ValueError
        If a section is in none of the files; then no file is changed.
    """
    paths = [Path(p) for p in paths]
    texts = {p: p.read_text(encoding="utf-8") for p in paths}
    owners = {name: [p for p in paths if _pattern(name).search(texts[p])] for name in sections}
    missing = [name for name, found in owners.items() if not found]
    if missing:
        raise ValueError(f"no section <!-- BEGIN {missing[0]} --> ... <!-- END {missing[0]} --> in "
                         f"{', '.join(map(str, paths))}: give the page that holds it "
                         f"(grep -rn 'BEGIN {missing[0]}' README.md docs/)")
    changed = []
    for name, found in owners.items():
        for p in found:
            replace_section(p, name, sections[name])
            if p not in changed:
                changed.append(p)
    return changed


def link_prefix(directory: str | Path, page: str | Path) -> str:
    """The prefix that makes links from the Markdown file ``page`` reach files in ``directory``.

    >>> link_prefix("docs/robustness", "docs/robustness.md")
    'robustness/'
    >>> link_prefix("docs/robustness", "README.md")
    'docs/robustness/'
    """
    rel = os.path.relpath(Path(directory).resolve(), Path(page).resolve().parent)
    return Path(rel).as_posix().rstrip("/") + "/"
