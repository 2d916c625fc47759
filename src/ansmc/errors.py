"""Every exception type of ansmc, in one module at the bottom of the import graph.

Each is re-exported where it was first defined (``ansmc.geometry.GeometryError``,
``ansmc.kinematics.FKConvergenceError``, ``ansmc.runtime.CompilerNotFoundError``...),
so both spellings name the same class. Here so that a module low in the pipeline
can raise or catch an error of a module above it without importing it.

Hierarchy::

    ValueError
    ├── InputError                   a bad input file or value (gains, study; geometry: GeometryError)
    ├── GeometryError                a malformed, degenerate or unassemblable geometry
    │   └── KinematicsError          a pose the robot cannot take / kinematics unsolved
    │       ├── UnreachablePoseError
    │       ├── SingularPoseError
    │       └── FKConvergenceError
    └── NonFiniteInputError          a generated function's input is NaN or infinite
    FloatingPointError
    └── NonFiniteOutputError         a generated function computed NaN or an infinity
    OSError
    └── OutputError                  an output folder that cannot be written safely (not ansmc's, full)
    RuntimeError
    ├── GenerationError              CasADi's output or a group is not what codegen expects
    ├── CompilerNotFoundError        no usable C compiler
    ├── CompilationError             the C compiler failed
    └── MissingToolError             a firmware target's tool is not installed

Catch the family, or the case:

>>> import ansmc
>>> from ansmc import kinematics
>>> from ansmc.errors import GeometryError, SingularPoseError
>>> try:
...     kinematics.check_pose(ansmc.Geometry.table_i(), [0.25, 0.38, 0.0])
... except GeometryError as err:
...     print(type(err).__name__, isinstance(err, ValueError))
SingularPoseError True
>>> kinematics.SingularPoseError is SingularPoseError
True
"""

from __future__ import annotations

__all__ = [
    "CompilationError",
    "CompilerNotFoundError",
    "FKConvergenceError",
    "GenerationError",
    "GeometryError",
    "InputError",
    "KinematicsError",
    "MissingToolError",
    "NonFiniteInputError",
    "NonFiniteOutputError",
    "OutputError",
    "SingularPoseError",
    "UnreachablePoseError",
]


class GeometryError(ValueError):
    """A geometry that is malformed, degenerate or cannot be assembled."""


class InputError(ValueError):
    """A bad input file or value; the message names the file and the key and says what is expected."""


class OutputError(OSError):
    """An output folder that cannot be written safely (not ansmc's, a file, read-only, full disk)."""


class KinematicsError(GeometryError):
    """A pose the robot cannot take, or kinematics that cannot be solved."""


class UnreachablePoseError(KinematicsError):
    """A leg cannot reach the platform vertex it must hold."""


class SingularPoseError(KinematicsError):
    """A pose at or near a serial or parallel singularity."""


class FKConvergenceError(KinematicsError):
    """Newton forward kinematics did not converge."""


class GenerationError(RuntimeError):
    """CasADi's output or a group's functions are not what the generator expects."""


class CompilerNotFoundError(RuntimeError):
    """No usable C compiler (``$CC``, else ``cc``, ``gcc`` or ``clang`` on PATH)."""


class CompilationError(RuntimeError):
    """The C compiler failed; the message holds its output."""


class NonFiniteInputError(ValueError):
    """An input of a generated function holds NaN or an infinity (``ANSMC_STATUS_NONFINITE_INPUT``)."""


class NonFiniteOutputError(FloatingPointError):
    """A generated function computed NaN or an infinity from finite inputs (``ANSMC_STATUS_NONFINITE_OUTPUT``)."""


class MissingToolError(RuntimeError):
    """A tool a build needs is not installed (the message names the Debian packages)."""
