"""The catalogue's groups as C: in memory, on disk, or compiled and loaded.

:func:`render` and :func:`generate` hand the groups of :func:`ansmc.export.catalogue`
to the engine (:func:`ansmc.codegen.render_files`, :func:`ansmc.codegen.write_files`);
:func:`load` compiles one with :func:`ansmc.runtime.load_group`.
"""

from __future__ import annotations

from collections.abc import Iterable
from functools import lru_cache
from pathlib import Path

from ansmc.codegen import Group, GroupCode, render_files, render_group, write_files
from ansmc.geometry import Geometry
from ansmc.runtime import CFunction, load_code

from .catalogue import Gains, build_group, catalogue

__all__ = ["generate", "group_code", "load", "render"]


def _built(geom: Geometry, groups: Iterable[str] | None, gains: Gains | None) -> dict[str, Group]:
    names = list(catalogue()) if groups is None else list(dict.fromkeys(groups))
    return {name: build_group(geom, name, gains) for name in names}


def render(geom: Geometry, real: str = "double", groups: Iterable[str] | None = None,
           gains: Gains | None = None) -> dict[str, str]:
    """All files of one precision and the shared files, in memory.

    Parameters
    ----------
    geom : Geometry
    real : {"double", "float"}
    groups : iterable of str, optional
        Group names; default the whole :func:`~ansmc.export.catalogue`.
    gains : Mapping[str, object], optional
        Controller name -> the gains to compile in (the others keep their defaults).

    Returns
    -------
    dict
        Path relative to ``generated/<name>/`` (``"double/ansmc_model.c"``, ``"README.md"``…)
        -> file text.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.export import render
    >>> files = render(ansmc.Geometry.table_i(), groups=["model"])
    >>> sorted(files)
    ['.gitignore', 'CMakeLists.txt', 'Makefile', 'README.md', 'double/ansmc_model.c', 'double/ansmc_model.h', 'example.c']
    """
    return render_files(geom, real, _built(geom, groups, gains))


def generate(geom: Geometry, out_root: str | Path = "generated", real: str = "double",
             groups: Iterable[str] | None = None, gains: Gains | None = None) -> Path:
    """Write ``<out_root>/<name>/<real>/`` and the shared files of ``<out_root>/<name>/``.

    The folder then holds exactly what this call generates (:func:`ansmc.codegen.write_files`).

    Parameters
    ----------
    geom : Geometry
    out_root : str or Path
        Parent folder, default ``generated``.
    real : {"double", "float"}
    groups : iterable of str, optional
        Default the whole :func:`~ansmc.export.catalogue`.
    gains : Mapping[str, object], optional
        As for :func:`render`.

    Returns
    -------
    Path
        The precision folder ``<out_root>/<name>/<real>``.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.export import generate
    >>> folder = generate(ansmc.Geometry.table_i(), "generated", groups=["model"])
    >>> folder.as_posix(), sorted(p.name for p in folder.iterdir())
    ('generated/table_i/double', ['ansmc_model.c', 'ansmc_model.h'])
    >>> sorted(p.name for p in folder.parent.iterdir() if p.is_file())
    ['.gitignore', 'CMakeLists.txt', 'Makefile', 'README.md', 'example.c']
    """
    return write_files(geom, out_root, real, _built(geom, groups, gains))


def group_code(geom: Geometry, group: str, real: str = "double", gains: Gains | None = None) -> GroupCode:
    """The rendered C of catalogue group ``group`` (once per process and gains: ~0.1 s for the model).

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.export import group_code
    >>> code = group_code(ansmc.Geometry.table_i(), "model")
    >>> code.stem, sorted(f.name for f in code.functions)[:3], code.source.startswith("/*")
    ('ansmc_model', ['coriolis_matrix', 'fk', 'fk_step'], True)
    """
    return _group_code(geom, group, real, tuple(sorted((gains or {}).items())))


@lru_cache(maxsize=None)
def _group_code(geom: Geometry, group: str, real: str, gains: tuple[tuple[str, object], ...]) -> GroupCode:
    return render_group(geom, group, real, build_group(geom, group, dict(gains)))


def load(geom: Geometry, group: str, real: str = "double", gains: Gains | None = None) -> dict[str, CFunction]:
    """Compile (or reuse from the cache) and load catalogue group ``group`` (with ``gains``, see
    :func:`render`).

    Returns
    -------
    dict
        CasADi function name -> :class:`~ansmc.runtime.CFunction`
        (:func:`ansmc.runtime.load_group`).

    Examples
    --------
    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.export import load
    >>> geom = ansmc.Geometry.table_i()
    >>> model = load(geom, "model")
    >>> model["mass_matrix"](np.array(geom.home)).shape
    (3, 3)
    """
    return load_code(group_code(geom, group, real, gains))
