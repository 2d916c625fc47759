"""ansmc: verified dynamics, adaptive neural sliding mode control and
microcontroller-ready C code for 3-RRR planar parallel manipulators.

>>> import ansmc
>>> robot = ansmc.Robot(ansmc.Geometry.table_i())
>>> theta_a, theta_p = robot.ik(robot.geom.home)
"""

from ansmc.geometry import Geometry, GeometryError
from ansmc.robot import Robot
from ansmc.version import __version__
__all__ = ["Geometry", "GeometryError", "Robot", "__version__"]
