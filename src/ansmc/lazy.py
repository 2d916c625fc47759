"""Public names of a subpackage, loaded from their modules on first use.

A subpackage states its public API as ``name -> submodule`` and gets ``__all__``, a module
``__getattr__`` (PEP 562) and ``__dir__`` from :func:`lazy_exports`. Importing the subpackage
then costs nothing: ``ansmc.analysis`` does not load matplotlib, nor ``ansmc.derive`` SymPy,
until a name that needs it is used, so that the command line starts fast.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any

__all__ = ["lazy_exports"]


def lazy_exports(package: str, homes: Mapping[str, str]) -> tuple[list[str], Callable[[str], Any],
                                                                   Callable[[], list[str]]]:
    """``__all__``, ``__getattr__`` and ``__dir__`` for ``package`` exporting ``homes``.

    Parameters
    ----------
    package : str
        The subpackage's name, ``__name__`` in its ``__init__.py``.
    homes : mapping of str to str
        Public name -> the submodule of ``package`` that defines it.

    Returns
    -------
    tuple
        ``(__all__, __getattr__, __dir__)``, to assign in the package's ``__init__.py``.

    Examples
    --------
    >>> from ansmc.lazy import lazy_exports
    >>> names, getattr_, dir_ = lazy_exports("ansmc.sim", {"Scenario": "scenario"})
    >>> names, getattr_("Scenario").__name__
    (['Scenario'], 'Scenario')
    >>> getattr_("simulat")
    Traceback (most recent call last):
    ...
    AttributeError: module 'ansmc.sim' has no attribute 'simulat'
    """
    homes = dict(homes)

    def __getattr__(name: str) -> Any:
        if name not in homes:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        return getattr(importlib.import_module(f"{package}.{homes[name]}"), name)

    def __dir__() -> list[str]:
        return sorted(homes)

    return sorted(homes), __getattr__, __dir__
