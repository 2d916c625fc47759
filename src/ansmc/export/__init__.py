"""What is generated for a robot, above the simulation and the analysis it exports.

:func:`catalogue` lists what is generated (``model``, one group per registered controller,
``closed_loop``, ``lyapunov_monitor``): group name -> builder ``geom -> Group``. :func:`generate` writes
``generated/<name>/`` through the engine (:mod:`ansmc.codegen`), :func:`render` gives
the same files in memory, :func:`load` compiles one group with :mod:`ansmc.runtime`.
:func:`register_cli` adds ``ansmc codegen``.

>>> import ansmc
>>> from ansmc.export import catalogue, render
>>> geom = ansmc.Geometry.table_i()
>>> list(catalogue())[:4]
['model', 'smc', 'ansmc_pid', 'ansmc_itsm']
>>> files = render(geom, groups=["model"])
>>> sorted(name for name in files if name.startswith("double/"))
['double/ansmc_model.c', 'double/ansmc_model.h']
"""

from .catalogue import build_group, catalogue
from .cli import register_cli
from .files import generate, group_code, load, render

__all__ = ["build_group", "catalogue", "generate", "group_code", "load", "register_cli", "render"]
