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
    """A geometry that is malformed, degenerate or cannot be assembled.

    Examples
    --------
    >>> import ansmc
    >>> ansmc.Geometry.from_dict({})
    Traceback (most recent call last):
    ...
    ansmc.errors.GeometryError: geometry: missing table [base]
    """


class InputError(ValueError):
    """A bad input file or value; the message names the file and the key and says what is expected.

    Examples
    --------
    >>> from pathlib import Path
    >>> from ansmc.controllers import gains_from_toml
    >>> _ = Path("gains.toml").write_text("kappa = 1.5\\n")
    >>> gains_from_toml("gains.toml")
    Traceback (most recent call last):
    ...
    ansmc.errors.InputError: gains.toml: missing string key 'controller' (one of smc, ...)
    """


class OutputError(OSError):
    """An output folder that cannot be written safely (not ansmc's, a file, read-only, full disk).

    Examples
    --------
    >>> from pathlib import Path
    >>> import ansmc
    >>> from ansmc.pipeline import generate_robot
    >>> _ = Path("robot.toml").write_text(ansmc.Geometry.table_i().to_toml())
    >>> _ = Path("notes.txt").write_text("mine")
    >>> generate_robot("robot.toml", "notes.txt")
    Traceback (most recent call last):
    ...
    ansmc.errors.OutputError: --out notes.txt is a file, not a folder; choose another --out
    """


class KinematicsError(GeometryError):
    """A pose the robot cannot take, or kinematics that cannot be solved.

    Examples
    --------
    The family of :class:`UnreachablePoseError`, :class:`SingularPoseError` and
    :class:`FKConvergenceError`; a kind of :class:`GeometryError`:

    >>> from ansmc.errors import FKConvergenceError, GeometryError, KinematicsError, SingularPoseError
    >>> issubclass(SingularPoseError, KinematicsError), issubclass(KinematicsError, GeometryError)
    (True, True)
    """


class UnreachablePoseError(KinematicsError):
    """A leg cannot reach the platform vertex it must hold.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc import kinematics
    >>> kinematics.ik(ansmc.Geometry.table_i(), [0.9, 0.1, 0.0])
    Traceback (most recent call last):
    ...
    ansmc.errors.UnreachablePoseError: leg 1 cannot reach pose [0.9, 0.1, 0.0]: the distance A1-C1 is outside ...
    """


class SingularPoseError(KinematicsError):
    """A pose at or near a serial or parallel singularity.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc import kinematics
    >>> kinematics.check_pose(ansmc.Geometry.table_i(), [0.25, 0.38, 0.0])
    Traceback (most recent call last):
    ...
    ansmc.errors.SingularPoseError: ...
    """


class FKConvergenceError(KinematicsError):
    """Newton forward kinematics did not converge.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc import kinematics
    >>> kinematics.fk(ansmc.Geometry.table_i(), [3.0, 3.0, 3.0])
    Traceback (most recent call last):
    ...
    ansmc.errors.FKConvergenceError: FK did not converge for theta_a = [3.0, 3.0, 3.0] ...: residual 1.33 rad after 30 iterations ...
    """


class GenerationError(RuntimeError):
    """CasADi's output or a group's functions are not what the generator expects.

    Examples
    --------
    >>> import casadi as ca
    >>> import ansmc
    >>> from ansmc.codegen import Group, render_group
    >>> x = ca.MX.sym("x", 3)
    >>> render_group(ansmc.Geometry.table_i(), "demo", "double", Group({"f": ca.Function("f", [x], [2 * x])}))
    Traceback (most recent call last):
    ...
    ansmc.errors.GenerationError: function 'f' must be an SX function (try f.expand())
    """


class CompilerNotFoundError(RuntimeError):
    """No usable C compiler (``$CC``, else ``cc``, ``gcc`` or ``clang`` on PATH).

    Examples
    --------
    >>> import os
    >>> from unittest import mock
    >>> from ansmc.runtime import find_compiler
    >>> with mock.patch.dict(os.environ, {"CC": "no-such-cc"}):
    ...     find_compiler()
    Traceback (most recent call last):
    ...
    ansmc.errors.CompilerNotFoundError: no C compiler found (CC='no-such-cc' is not an executable). Install one ...
    """


class CompilationError(RuntimeError):
    """The C compiler failed; the message holds its output.

    Examples
    --------
    Raised by :func:`ansmc.runtime.compile_library` (it needs a compiler, so not run here);
    catch it with the other build failures:

    >>> from ansmc.errors import CompilationError, CompilerNotFoundError
    >>> [cls.__name__ for cls in CompilationError.__mro__[1:3]], issubclass(CompilerNotFoundError, RuntimeError)
    (['RuntimeError', 'Exception'], True)
    """


class NonFiniteInputError(ValueError):
    """An input of a generated function holds NaN or an infinity (``ANSMC_STATUS_NONFINITE_INPUT``).

    Examples
    --------
    >>> import ansmc
    >>> ansmc.Robot().mass_matrix([float("nan"), 0.0, 0.0])
    Traceback (most recent call last):
    ...
    ansmc.errors.NonFiniteInputError: theta_a must be finite, got [nan, 0.0, 0.0]
    """


class NonFiniteOutputError(FloatingPointError):
    """A generated function computed NaN or an infinity from finite inputs (``ANSMC_STATUS_NONFINITE_OUTPUT``).

    Examples
    --------
    >>> import ansmc
    >>> robot = ansmc.Robot()
    >>> theta_a, _ = robot.ik(robot.geom.home)
    >>> robot.forward_dynamics(theta_a, [1e200, 1e200, 1e200], [0.0, 0.0, 0.0])   # C(q, dq) dq overflows
    Traceback (most recent call last):
    ...
    ansmc.errors.NonFiniteOutputError: forward_dynamics: the result is not finite (NaN or infinity): ...
    """


class MissingToolError(RuntimeError):
    """A tool a build needs is not installed (the message names the Debian packages).

    Examples
    --------
    Raised by :func:`ansmc.mcu.require_tools` before a firmware build; a ``RuntimeError``:

    >>> from ansmc.errors import MissingToolError
    >>> str(MissingToolError("missing qemu-system-arm (for cortex-m4): apt-get install -y qemu-system-arm"))
    'missing qemu-system-arm (for cortex-m4): apt-get install -y qemu-system-arm'
    """
