"""ansmc: verified dynamics, adaptive neural sliding mode control and
microcontroller-ready C code for 3-RRR planar parallel manipulators.

The public API is this package's ``__all__`` and the subpackages listed in the API reference
(docs/api.md): kinematics, derive, controllers, sim, analysis, verify, codegen, export,
runtime, interop, sweep, identify, pipeline, mcu, errors, each with its ``__all__``; other
modules are internal. Units are SI (m, kg, rad, s, N m). "conventions §N" in the docstrings
cites section N of docs/conventions.md: frames, angles, the paper's scenario, its typos and
how ansmc reads what it leaves open.

>>> import ansmc
>>> robot = ansmc.Robot(ansmc.Geometry.table_i())
>>> theta_a, theta_p = robot.ik(robot.geom.home)
"""

import importlib
from typing import Any

from ansmc.version import __version__

__all__ = ["Geometry", "GeometryError", "Robot", "__version__"]

# Loaded on first use: ``python -m ansmc`` then reaches its signal handlers (ansmc.__main__)
# before CasADi and NumPy load, so a Ctrl-C at start-up is one line too, not a traceback.
_HOME = {"Geometry": "ansmc.geometry", "GeometryError": "ansmc.errors", "Robot": "ansmc.robot"}


def __getattr__(name: str) -> Any:
    if name not in _HOME:
        raise AttributeError(f"module 'ansmc' has no attribute {name!r}")
    return getattr(importlib.import_module(_HOME[name]), name)
