"""C code export: the CasADi model and controllers as embedded-grade C99.

``generate(geom, real=...)`` writes ``generated/<name>/<real>/ansmc_<group>.c``
and ``.h`` for every group of :data:`GROUPS` (``model``, ``smc``, ``ansmc_pid``,
``ansmc_itsm``), plus the shared ``README.md``, ``Makefile``, ``CMakeLists.txt``
and ``example.c`` in ``generated/<name>/``. Every C symbol is prefixed
``ansmc_<name>_`` (:func:`symbol_prefix`); ``float`` is true single precision.
Every exported function is a checked entry point that returns a status
(:mod:`ansmc.codegen.guards`: non-finite inputs, unreachable or singular poses,
FK non-convergence, non-finite outputs).
:func:`render` / :func:`render_group` give the same text in memory
(:mod:`ansmc.runtime` compiles it). :func:`register_cli` adds ``ansmc codegen``.
"""

from .cli import register_cli
from .generate import GenerationError, generate, render, render_group, symbol_prefix
from .groups import GROUPS, Group
from .spec import PRECISIONS, GeneratedFunction, GroupCode, WorkSizes

__all__ = [
    "GROUPS",
    "PRECISIONS",
    "GenerationError",
    "GeneratedFunction",
    "Group",
    "GroupCode",
    "WorkSizes",
    "generate",
    "register_cli",
    "render",
    "render_group",
    "symbol_prefix",
]
