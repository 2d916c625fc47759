"""ansmc: verified dynamics, adaptive neural sliding mode control and
microcontroller-ready C code for 3-RRR planar parallel manipulators."""

from ansmc.geometry import Geometry, GeometryError

__version__ = "0.1.0"
__all__ = ["Geometry", "GeometryError", "__version__"]
