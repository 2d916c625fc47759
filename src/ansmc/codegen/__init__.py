"""C code export engine: CasADi function groups as embedded-grade C99.

:func:`render_group` turns one :class:`Group` it is handed into ``ansmc_<group>.c``
and ``.h``; :func:`render_files` / :func:`write_files` add the shared ``README.md``,
``Makefile``, ``CMakeLists.txt`` and ``example.c`` of ``generated/<name>/``. What is
generated for a robot (the catalogue of groups) is :mod:`ansmc.export`, which also
holds ``ansmc codegen``. Every C symbol is prefixed ``ansmc_<name>_``
(:func:`symbol_prefix`); ``float`` is true single precision. Every exported function
is a checked entry point that returns a status (:mod:`ansmc.codegen.guards`:
non-finite inputs, unreachable or singular poses, FK non-convergence, non-finite
outputs), except the controller component's kernel (:func:`control_function`), which the
component generated beside it (:mod:`ansmc.codegen.component`) checks. :mod:`ansmc.runtime`
compiles the rendered text.

>>> import ansmc
>>> from ansmc.codegen import model_group, render_group, symbol_prefix
>>> geom = ansmc.Geometry.table_i()
>>> symbol_prefix(geom)
'ansmc_table_i_'
>>> code = render_group(geom, "model", "double", model_group(geom))
>>> [f.symbol for f in code.functions][:4]
['ansmc_table_i_ik', 'ansmc_table_i_velocity_map', 'ansmc_table_i_mass_matrix', 'ansmc_table_i_coriolis_matrix']
"""

from .component import control_function
from .generate import GenerationError, render_files, render_group, symbol_prefix, write_files
from .groups import Group, model_group
from .spec import PRECISIONS, GeneratedFunction, GroupCode, WorkSizes

__all__ = [
    "PRECISIONS",
    "GenerationError",
    "GeneratedFunction",
    "Group",
    "GroupCode",
    "WorkSizes",
    "control_function",
    "model_group",
    "render_files",
    "render_group",
    "symbol_prefix",
    "write_files",
]
