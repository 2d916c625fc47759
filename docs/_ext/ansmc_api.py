"""Sphinx extension: the API reference must list every public name.

The public API is the list of modules in the autosummary of ``docs/api.md``; each exports its
``__all__``. After reading all sources, every ``module.name`` must be an object of the Python
domain, else the build warns (an error under ``-W``). The tests read the same list
(:func:`public_modules`).
"""

from __future__ import annotations

import importlib
import re
from pathlib import Path

from sphinx.util import logging

API_PAGE = Path(__file__).resolve().parents[1] / "api.md"
_LIST = re.compile(r"\.\. autosummary::\n(?:   :.*\n)*\n((?:   \S+\n)+)")
logger = logging.getLogger(__name__)


def public_modules(page: Path = API_PAGE) -> list[str]:
    """The modules listed in the autosummary of ``page`` (docs/api.md): the public API."""
    found = _LIST.search(page.read_text(encoding="utf-8"))
    if not found:
        raise ValueError(f"{page} has no autosummary list of modules")
    return found.group(1).split()


def public_names(modules: list[str]) -> list[str]:
    """Every public name, qualified: each module and each entry of its ``__all__``."""
    names = []
    for module in modules:
        names.append(module)
        names += [f"{module}.{name}" for name in importlib.import_module(module).__all__]
    return names


def _check(app, env) -> None:
    documented = set(env.get_domain("py").objects)
    for name in public_names(public_modules()):
        if name not in documented:
            logger.warning(f"the API reference does not list the public name {name} (see docs/api.md)")


def setup(app) -> dict:
    app.connect("env-check-consistency", _check)
    return {"parallel_read_safe": True}
