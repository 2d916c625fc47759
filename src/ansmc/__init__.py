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

from ansmc.geometry import Geometry, GeometryError
from ansmc.robot import Robot
from ansmc.version import __version__
__all__ = ["Geometry", "GeometryError", "Robot", "__version__"]
