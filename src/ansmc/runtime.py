"""Compile the generated C on demand and call it from Python.

``load_group(geom, name, real, group)`` renders the group it is handed in memory
(:func:`ansmc.codegen.render_group`), compiles it with the system C compiler
into a shared library cached under ``$ANSMC_CACHE`` (default
``~/.cache/ansmc``) and keyed by the hash of the sources, the compiler and its
flags, loads it with ctypes and returns one :class:`CFunction` per function.

**The cache checks itself.** Each entry is the library ``<name>-<key>.so`` and
its manifest ``<name>-<key>.json`` (the library's SHA-256 and size, and the
entry's metadata). An entry is used only when the library matches its
manifest; a damaged one (truncated, missing manifest, unreadable JSON) is
rebuilt in place. When the cache folder cannot be written the library is
built in a temporary folder of the process instead, with a
:class:`CacheWarning`: nothing is reused across processes then.

**The closed loop without CasADi.** :func:`compiled_closed_loop` keys the
compiled loop of a scenario by what determines its graph (the ansmc sources,
the robot, the scenario but its duration, CasADi's version, the compiler):
on a hit it loads the library and reads ``n_x``, ``n_log``, the symbol and
``x0`` from the manifest, with no CasADi function built.
A :class:`CFunction` is called like the CasADi function it was generated from,
on NumPy arrays. :class:`CModel` is the model backend on the C code.

Calls go through ctypes with the argument and work arrays allocated once per
:class:`CFunction`: about a microsecond of overhead per call (a CasADi
Function called from Python costs 10-50 µs). A :class:`CFunction` reuses its
buffers, so one object must not be called from two threads at once.

Every generated function returns a status (:data:`ansmc.codegen.guards.STATUSES`):
a :class:`CFunction` raises on a nonzero one, with a message naming the function,
the argument and the problem: :class:`NonFiniteInputError` (NaN or an infinity in
an input), :class:`~ansmc.kinematics.UnreachablePoseError` and
:class:`~ansmc.kinematics.SingularPoseError` (the pose X), :class:`~ansmc.kinematics.FKConvergenceError`
(fk's residual) and :class:`NonFiniteOutputError`. Each carries ``status``
(the code), ``status_name`` and ``function``. :meth:`CFunction.evaluate` returns
the status instead of raising.

Examples
--------
The compiled model agrees with the CasADi functions it was generated from (this compiles the
model on first use, a few seconds; then the cache serves it)::

    import numpy as np
    import ansmc
    from ansmc.runtime import CModel
    geom = ansmc.Geometry.table_i()
    c, casadi = CModel(geom), ansmc.Robot(geom)
    theta_a, _ = casadi.ik(geom.home)
    np.abs(c.mass_matrix(np.array(geom.home)) - casadi.mass_matrix(theta_a)).max()    # 0.0

Where the libraries are cached, and what makes an entry stale:

>>> import os
>>> from pathlib import Path
>>> from unittest import mock
>>> from ansmc.runtime import cache_dir, package_digest
>>> with mock.patch.dict(os.environ, {"ANSMC_CACHE": "/tmp/ansmc-cache"}):
...     cache_dir().as_posix()
'/tmp/ansmc-cache'
>>> with mock.patch.dict(os.environ, {"ANSMC_CACHE": ""}):
...     cache_dir() == Path.home() / ".cache" / "ansmc"
True
>>> len(package_digest())             # SHA-256 of the ansmc sources, in every key
64
"""

from __future__ import annotations

import atexit
import ctypes
import hashlib
import json
import os
import shlex
import shutil
import signal
import subprocess
import tempfile
import warnings
from collections.abc import Mapping
from contextlib import nullcontext
from functools import lru_cache
from pathlib import Path
from typing import Any, Callable

import casadi as ca
import numpy as np

from ansmc.codegen import GeneratedFunction, Group, GroupCode, model_group, render_group
from ansmc.controllers import source_digest
from ansmc.codegen.guards import FK_TOLERANCE, POSE_INPUT, POSE_MARGINS, STATUSES
from ansmc.geometry import Geometry
from ansmc.errors import (CompilationError, CompilerNotFoundError, FKConvergenceError, NonFiniteInputError,
                          NonFiniteOutputError, SingularPoseError, UnreachablePoseError)
from ansmc.kinematics import singularity_problem
from ansmc.outputs import file_digest
from ansmc.sim.closed_loop import BACKENDS, LOADERS, Advance, Run, build_closed_loop
from ansmc.sim.scenario import Scenario

__all__ = [
    "CFunction",
    "CModel",
    "CClosedLoop",
    "CSampleMap",
    "CacheWarning",
    "c_loader",
    "c_runner",
    "CompilationError",
    "CompilerNotFoundError",
    "NonFiniteInputError",
    "NonFiniteOutputError",
    "STATUS_ERRORS",
    "cache_dir",
    "compile_group",
    "compile_library",
    "closed_loop_key",
    "closed_loop_library",
    "compiled_closed_loop",
    "compiled_sample_map",
    "find_compiler",
    "is_cached",
    "load_code",
    "load_group",
    "package_digest",
    "UNCOMPILED",
    "unoptimised_c_runner",
    "sample_map_library",
]

#: Flags of the shared library; ISO C mode and no FMA contraction, so the double
#: build rounds like CasADi's own evaluation. -fno-math-errno changes no result
#: (nothing reads errno) and lets sqrt compile to one instruction.
#: -march=native is safe here: the library is built for, and cached on, this machine.
COMPILE_FLAGS: tuple[str, ...] = ("-std=c99", "-O3", "-march=native", "-ffp-contract=off", "-fno-math-errno",
                                  "-fPIC", "-shared")
#: The same without optimisation, for a library built for one short run (:func:`unoptimised_c_runner`):
#: clang takes a seventh of the time (0.2 s for a closed loop, not 1.4), the loop runs some
#: times slower, and the results are the same to the bit (ISO C, no contraction, the same libm).
UNOPTIMISED_FLAGS: tuple[str, ...] = tuple("-O0" if flag == "-O3" else flag for flag in COMPILE_FLAGS)
_DTYPES = {"double": np.float64, "float": np.float32}


class CacheWarning(UserWarning):
    """The cache folder cannot be written: libraries are built per process, nothing is reused.

    Examples
    --------
    A warning, not an error: a read-only cache only costs the reuse.

    >>> from ansmc.runtime import CacheWarning
    >>> issubclass(CacheWarning, UserWarning)
    True
    """


#: Status code -> (its name, the exception raised for it).
STATUS_ERRORS: dict[int, tuple[str, type[Exception]]] = {
    s.code: (s.name, cls) for s, cls in zip(STATUSES[1:], (
        NonFiniteInputError, UnreachablePoseError, SingularPoseError, FKConvergenceError, NonFiniteOutputError))}


def _status_error(status: int, function: str, message: str) -> Exception:
    """The exception of a nonzero status, with ``status``, ``status_name`` and ``function`` set."""
    name, cls = STATUS_ERRORS.get(status, (f"unknown status {status}", RuntimeError))
    err = cls(message)
    err.status, err.status_name, err.function = status, name, function  # type: ignore[attr-defined]
    return err


def _values(a: np.ndarray) -> list[float]:
    return [float(v) for v in np.ravel(a)]


def cache_dir() -> Path:
    """Folder of compiled libraries: ``$ANSMC_CACHE``, else ``~/.cache/ansmc``.

    Examples
    --------
    >>> import os
    >>> from unittest import mock
    >>> from ansmc.runtime import cache_dir
    >>> with mock.patch.dict(os.environ, {"ANSMC_CACHE": "/tmp/ansmc-cache"}):
    ...     cache_dir().as_posix()
    '/tmp/ansmc-cache'
    """
    return Path(os.environ.get("ANSMC_CACHE") or Path.home() / ".cache" / "ansmc")


def find_compiler() -> list[str]:
    """The C compiler command: ``$CC`` (which may carry options), else clang, cc or gcc.

    clang comes first where it is installed: it compiles the long straight-line functions
    CasADi generates in 60-80 % of gcc's time, and the closed loop it builds runs as fast
    (2026-12-16, the paper's closed loop at -O3: 2.2 s against 3.6 s to compile, 40 ms against
    42 ms for the 20 s run; both give bit-identical results: ISO C, no contraction, one libm).

    Returns
    -------
    list of str
        The compiler's absolute path followed by the options given in ``$CC``.

    Raises
    ------
    CompilerNotFoundError
        Saying how to install a compiler or set ``CC``.

    Examples
    --------
    ``$CC`` may carry options; a name that is not on PATH is refused:

    >>> import os
    >>> import shutil
    >>> from unittest import mock
    >>> from ansmc.runtime import find_compiler
    >>> with mock.patch.dict(os.environ, {"CC": "sh -O2"}):
    ...     find_compiler() == [shutil.which("sh"), "-O2"]
    True
    >>> with mock.patch.dict(os.environ, {"CC": "no-such-cc"}):
    ...     find_compiler()
    Traceback (most recent call last):
    ...
    ansmc.errors.CompilerNotFoundError: no C compiler found (CC='no-such-cc' is not an executable). Install one (Debian/Ubuntu: `apt-get install gcc`; Fedora: `dnf install gcc`; macOS: `xcode-select --install`) or set CC to a C compiler, e.g. `export CC=gcc`.
    """
    cc = os.environ.get("CC")
    for candidate in [cc] if cc else ["clang", "cc", "gcc"]:
        argv = shlex.split(candidate)
        path = shutil.which(argv[0]) if argv else None
        if path:
            return [path, *argv[1:]]
    where = f"CC={cc!r} is not an executable" if cc else "no clang, cc or gcc on PATH"
    raise CompilerNotFoundError(
        f"no C compiler found ({where}). Install one (Debian/Ubuntu: `apt-get install gcc`; "
        "Fedora: `dnf install gcc`; macOS: `xcode-select --install`) or set CC to a C compiler, "
        "e.g. `export CC=gcc`.")


#: The ansmc modules no compiled library is made from: they draw figures, or read the command
#: line and write pages (none imports CasADi; ``tests/test_runtime.py`` checks it). Left out of
#: :func:`package_digest`, so that editing them does not rebuild every library.
UNCOMPILED: tuple[str, ...] = ("__main__.py", "cli.py", "readme.py", "analysis/figures.py",
                               "analysis/lyapunov_figures.py", "sweep/figures.py")


@lru_cache(maxsize=None)
def package_digest() -> str:
    """SHA-256 of the ansmc sources (but :data:`UNCOMPILED`): whatever was built from them is
    stale once they change.

    Examples
    --------
    >>> from ansmc.runtime import package_digest
    >>> digest = package_digest()
    >>> len(digest), all(c in "0123456789abcdef" for c in digest), package_digest() is digest   # cached
    (64, True, True)
    """
    digest = hashlib.sha256()
    root = Path(__file__).parent                      # the ansmc package
    for source in sorted(root.rglob("*.py")):
        name = source.relative_to(root).as_posix()
        if name not in UNCOMPILED:
            digest.update(f"\0{name}\0".encode())
            digest.update(source.read_bytes())
    return digest.hexdigest()


def _verified(library: Path) -> dict[str, Any] | None:
    """The metadata of a cache entry whose library matches its manifest, else None (absent or damaged)."""
    try:
        manifest = json.loads(library.with_suffix(".json").read_text(encoding="utf-8"))
        expected = manifest["files"][library.name]
        if library.stat().st_size != expected["size"] or file_digest(library) != expected["sha256"]:
            return None
        return dict(manifest["meta"])
    except (OSError, ValueError, KeyError, TypeError):
        return None


_TEMPORARY: list[Path] = []


def _writable_cache() -> Path:
    """The cache folder, or a temporary folder of this process (with a warning) when it cannot be written."""
    folder = cache_dir()
    try:
        folder.mkdir(parents=True, exist_ok=True)
        tempfile.TemporaryFile(dir=folder).close()
        return folder
    except OSError as err:
        if not _TEMPORARY:
            _TEMPORARY.append(Path(tempfile.mkdtemp(prefix="ansmc-cache-")))
            atexit.register(shutil.rmtree, _TEMPORARY[0], True)
            warnings.warn(f"the cache folder {folder} cannot be written ({err.strerror or err}): compiled "
                          f"libraries go to {_TEMPORARY[0]} for this process only and are rebuilt next time; "
                          "set ANSMC_CACHE to a writable folder to reuse them", CacheWarning, stacklevel=3)
        return _TEMPORARY[0]


def _command(flags: tuple[str, ...] = COMPILE_FLAGS) -> list[str]:
    return [*find_compiler(), *flags]


def _build(sources: Mapping[str, str], target: Path, command: list[str], meta: Mapping[str, Any]) -> None:
    """Compile ``sources`` into ``target`` and write its manifest, each file replaced atomically."""
    with tempfile.TemporaryDirectory(dir=target.parent, prefix=".build-") as tmp:
        for file, text in sources.items():
            Path(tmp, file).write_text(text, encoding="utf-8")
        c_files = sorted(f for f in sources if f.endswith(".c"))
        built = Path(tmp, target.name)
        # The compiler takes Ctrl-C even when started by a worker that ignores it.
        run = subprocess.run([*command, *c_files, "-o", str(built), "-lm"], cwd=tmp, capture_output=True,
                             text=True, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
        if run.returncode != 0:
            raise CompilationError(f"{shlex.join(command)} failed for {', '.join(c_files)}:\n{run.stderr}")
        manifest = Path(tmp, "manifest.json")
        manifest.write_text(json.dumps({"files": {target.name: {"sha256": file_digest(built),
                                                                  "size": built.stat().st_size}},
                                        "meta": dict(meta)}, indent=1) + "\n", encoding="utf-8")
        # The library first, then its manifest: a reader in between sees a mismatch and rebuilds.
        os.replace(built, target)
        os.replace(manifest, target.with_suffix(".json"))


def compile_library(sources: Mapping[str, str], name: str, meta: Mapping[str, Any] | None = None,
                    key: str | None = None, flags: tuple[str, ...] = COMPILE_FLAGS) -> Path:
    """Compile C sources into a cached shared library.

    Parameters
    ----------
    sources : Mapping[str, str]
        File name -> text; every ``.c`` is compiled, the others (headers) are
        only written next to them.
    name : str
        Stem of the library file (the key is appended).
    meta : Mapping[str, Any], optional
        JSON-ready metadata stored in the entry's manifest.
    key : str, optional
        The entry's key; default the hash of the sources, the compiler and its flags.
    flags : tuple of str
        The compiler's options, default :data:`COMPILE_FLAGS`.

    Returns
    -------
    Path
        ``<cache_dir>/<name>-<key>.so``, beside its manifest ``<name>-<key>.json``.
        Reused when it matches its manifest, rebuilt when damaged. Written
        atomically, so parallel processes may compile the same library.

    Raises
    ------
    CompilerNotFoundError, CompilationError

    Examples
    --------
    A C file with one function, compiled once and then served from the cache:

    >>> import ctypes
    >>> from ansmc.runtime import compile_library
    >>> path = compile_library({"twice.c": "double twice(double x) { return 2.0 * x; }\\n"}, "doctest_twice")
    >>> twice = ctypes.CDLL(str(path)).twice
    >>> twice.restype, twice.argtypes = ctypes.c_double, [ctypes.c_double]
    >>> twice(21.0), compile_library({"twice.c": "double twice(double x) { return 2.0 * x; }\\n"}, "doctest_twice") == path
    (42.0, True)
    """
    command = _command(flags)
    if key is None:
        digest = hashlib.sha256("\0".join(command).encode())
        for file in sorted(sources):
            digest.update(f"\0{file}\0{sources[file]}".encode())
        key = digest.hexdigest()[:20]
    target = _writable_cache() / f"{name}-{key}.so"
    if _verified(target) is None:
        _build(sources, target, command, meta or {})
    return target


class CFunction:
    """A compiled function, called like the CasADi function it was generated from.

    Parameters
    ----------
    library : ctypes.CDLL
        The loaded shared library.
    generated : GeneratedFunction
        Its metadata: C symbol and the CasADi function (names, shapes).
    real : {"double", "float"}

    Attributes
    ----------
    name : str
        The CasADi name (``"mass_matrix"``); ``symbol`` is the C name.
    n_in, n_out : int
    name_in, name_out : tuple of str
    shape_in, shape_out : tuple of (int, int)
        Shapes of the dense arguments; matrices are passed column-major to C.
    dtype : numpy.dtype
        float64 or float32: inputs are converted to it, outputs returned in it.
    library : ctypes.CDLL
        The loaded library (also the C functions' companions: ``<symbol>_work``...).

    Examples
    --------
    >>> import casadi as ca
    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.codegen import Group, render_group
    >>> s, M_hat = ca.SX.sym("s", 3), ca.SX.sym("M_hat", 3, 3)
    >>> V_s = 0.5 * ca.dot(s, ca.mtimes(M_hat, s))
    >>> energy = Group({"sliding_energy": ca.Function("sliding_energy", [s, M_hat], [V_s], ["s", "M_hat"], ["V_s"])})
    >>> code = render_group(ansmc.Geometry.table_i(), "energy", "double", energy)
    >>> from ansmc.runtime import load_code
    >>> f = load_code(code)["sliding_energy"]
    >>> f.name, f.n_in, f.name_in, f(np.ones(3), np.eye(3)).item()       # V_s = 1/2 s' M s, J
    ('sliding_energy', 2, ('s', 'M_hat'), 1.5)
    >>> f(np.array([np.nan, 0.0, 0.0]), np.eye(3))
    Traceback (most recent call last):
    ...
    ansmc.errors.NonFiniteInputError: sliding_energy: argument s[0] is nan; every input must be finite (s = [nan, 0.0, 0.0])
    """

    def __init__(self, library: ctypes.CDLL, generated: GeneratedFunction, real: str) -> None:
        f = generated.function
        self.name, self.symbol, self.real = generated.name, generated.symbol, real
        self.dtype = np.dtype(_DTYPES[real])
        self.n_in, self.n_out = f.n_in(), f.n_out()
        self.name_in, self.name_out = tuple(f.name_in()), tuple(f.name_out())
        self.shape_in = tuple(f.sparsity_in(i).shape for i in range(self.n_in))
        self.shape_out = tuple(f.sparsity_out(i).shape for i in range(self.n_out))
        self.library = library
        self._fn = getattr(library, self.symbol)
        self._fn.argtypes = [ctypes.c_void_p] * 4 + [ctypes.c_int]
        self._fn.restype = ctypes.c_int
        # Buffers allocated once: a call copies inputs in and outputs out, nothing else.
        self._in = [np.zeros(r * c, self.dtype) for r, c in self.shape_in]
        self._out = [np.zeros(r * c, self.dtype) for r, c in self.shape_out]
        self._out_views = [buf.reshape(shape, order="F") for buf, shape in zip(self._out, self.shape_out)]
        # The shapes of an argument found by a look-up: its own, and for a vector of n, (n,), (n, 1),
        # (1, n) and for n = 1 a scalar (:meth:`_column_major` accepts any array of n entries with at
        # most two dimensions).
        self._shapes = [{(r, c)} | ({(r * c,), (r * c, 1), (1, r * c)} | ({()} if r * c == 1 else set())
                                    if r == 1 or c == 1 else set())
                        for r, c in self.shape_in]
        work = generated.work
        self._arg = _pointers(self._in, work.sz_arg)
        self._res = _pointers(self._out, work.sz_res)
        self._iw = np.zeros(max(work.sz_iw, 1), np.intc)
        self._w = np.zeros(max(work.sz_w, 1), self.dtype)
        self._call = (ctypes.addressof(self._arg), ctypes.addressof(self._res),
                      self._iw.ctypes.data, self._w.ctypes.data, 0)
        #: The group's pose_margins, for the messages of rejected poses (set by load_group).
        self.margins: CFunction | None = None

    def __repr__(self) -> str:
        ins = ", ".join(f"{n}[{r}x{c}]" for n, (r, c) in zip(self.name_in, self.shape_in))
        outs = ", ".join(f"{n}[{r}x{c}]" for n, (r, c) in zip(self.name_out, self.shape_out))
        return f"CFunction({self.symbol}: ({ins}) -> ({outs}), {self.real})"

    def __call__(self, *args: np.ndarray) -> np.ndarray | tuple[np.ndarray, ...]:
        """Evaluate on dense arrays.

        Parameters
        ----------
        *args : array_like
            One per input, in order: of the input's shape, or for a vector any
            array of its length, or a scalar for a 1x1 input.

        Returns
        -------
        numpy.ndarray or tuple of numpy.ndarray
            Outputs of shape ``shape_out`` (vectors (n, 1), like CasADi's ``.full()``);
            one array if the function has one output.

        Raises
        ------
        ValueError
            Wrong number or shape of arguments.
        NonFiniteInputError, UnreachablePoseError, SingularPoseError, FKConvergenceError, NonFiniteOutputError
            The function's nonzero status (see the module's doc), naming the argument and the problem.
        """
        status, out = self.evaluate(*args)
        if status != 0:
            raise self._error(status, args)
        return out

    def evaluate(self, *args: np.ndarray) -> tuple[int, np.ndarray | tuple[np.ndarray, ...]]:
        """Evaluate without raising on the status: ``(status, outputs)``, outputs as ``__call__``'s.

        On a nonzero status the outputs are what the C wrote: NaN when it rejected the inputs.

        Examples
        --------
        >>> import casadi as ca
        >>> import numpy as np
        >>> import ansmc
        >>> from ansmc.codegen import Group, render_group
        >>> s, M_hat = ca.SX.sym("s", 3), ca.SX.sym("M_hat", 3, 3)
        >>> V_s = 0.5 * ca.dot(s, ca.mtimes(M_hat, s))
        >>> energy = Group({"sliding_energy": ca.Function("sliding_energy", [s, M_hat], [V_s], ["s", "M_hat"], ["V_s"])})
        >>> code = render_group(ansmc.Geometry.table_i(), "energy", "double", energy)
        >>> from ansmc.runtime import load_code
        >>> f = load_code(code)["sliding_energy"]
        >>> f.evaluate(np.ones(3), 2 * np.eye(3))
        (0, array([[3.]]))
        >>> status, V = f.evaluate(np.array([np.inf, 0.0, 0.0]), np.eye(3))
        >>> status, bool(np.isnan(V))
        (1, True)
        """
        if len(args) != self.n_in:
            raise ValueError(f"{self.name} takes {self.n_in} arguments ({', '.join(self.name_in)}), got {len(args)}")
        # A double beyond float's range becomes inf (the C rejects it); a double copy cannot overflow,
        # so it skips numpy's error state (a microsecond of every call).
        with np.errstate(over="ignore") if self.dtype != np.float64 else nullcontext():
            for i, value in enumerate(args):
                np.copyto(self._in[i], self._column_major(i, value), casting="same_kind")
        status = self._fn(*self._call)
        out = tuple(view.copy() for view in self._out_views)
        return status, out[0] if self.n_out == 1 else out

    def _error(self, status: int, args: tuple[np.ndarray, ...]) -> Exception:
        """The exception of a nonzero status after a call, its message read from the buffers."""
        name = self.name
        if status == 1:
            i = next((k for k, buf in enumerate(self._in) if not np.all(np.isfinite(buf))), 0)
            j = int(np.flatnonzero(~np.isfinite(self._in[i]))[0]) if self._in[i].size else 0
            given = float(np.ravel(np.asarray(args[i], dtype=float), order="F")[j])
            why = f"{given!r} overflows {self.real}" if np.isfinite(given) else f"is {float(self._in[i][j])!r}"
            message = (f"{name}: argument {self.name_in[i]}[{j}] {why}; every input must be finite "
                       f"({self.name_in[i]} = {_values(self._in[i])})")
        elif status in (2, 3):
            message = f"{name}: argument {POSE_INPUT} = {_values(self._in[self.name_in.index(POSE_INPUT)])} " \
                      + self._pose_problem(status)
        elif status == 4:
            residual = self._out[self.name_out.index("residual")]
            message = (f"{name}: forward kinematics did not converge for {self.name_in[0]} = {_values(self._in[0])} "
                       f"from {self.name_in[1]} = {_values(self._in[1])}: residual {float(residual[0]):.3g} rad > "
                       f"tolerance {FK_TOLERANCE[self.real]:g} (the joints may be outside the workspace, near a "
                       "singularity, or in another assembly mode than the guess)")
        elif status == 5:
            k = next((k for k, buf in enumerate(self._out) if not np.all(np.isfinite(buf))), 0)
            message = (f"{name}: output {self.name_out[k]} is not finite for finite inputs "
                       f"{dict(zip(self.name_in, map(_values, self._in)))}: overflow, or a state outside the "
                       "model's domain")
        else:
            message = f"{self.symbol} returned the unknown status {status}"
        return _status_error(status, name, message)

    def _pose_problem(self, status: int) -> str:
        """Which leg or singularity rejected the pose in the input buffer, from pose_margins."""
        if self.margins is None:
            return "is unreachable" if status == 2 else "is near a singularity"
        X = self._in[self.name_in.index(POSE_INPUT)]
        _, (cos_p, parallel) = self.margins.evaluate(X)
        cos_p, parallel = np.ravel(cos_p).astype(float), float(np.ravel(parallel)[0])
        if status == 2:
            i = int(np.argmax(np.abs(cos_p)))
            return (f"is unreachable: leg {i + 1} has cos theta_p = {cos_p[i]:.4g}, outside [-1, 1] "
                    f"(the distance A{i + 1}-C{i + 1} is outside [|l1 - l2|, l1 + l2])")
        serial = np.sqrt(np.maximum(1.0 - cos_p * cos_p, 0.0))
        return f"is {singularity_problem(serial, parallel) or 'near a singularity'}"

    def _column_major(self, i: int, value: np.ndarray) -> np.ndarray:
        a = np.asarray(value)
        if a.shape not in self._shapes[i]:      # the common shapes, looked up; the rule itself here
            rows, cols = self.shape_in[i]
            vector = rows == 1 or cols == 1
            if vector and a.size == rows * cols and a.ndim <= 2:
                return a.ravel(order="F")
            raise ValueError(f"{self.name}: argument {self.name_in[i]} must have shape ({rows}, {cols})"
                             f"{f' or ({rows * cols},)' if vector else ''}, got {a.shape}")
        return a.ravel(order="F")


def _pointers(buffers: list[np.ndarray], size: int) -> ctypes.Array:
    """A ``casadi_real*`` array of ``size`` entries pointing at ``buffers`` (NULL for empty ones)."""
    array = (ctypes.c_void_p * max(size, 1))()
    for i, buf in enumerate(buffers):
        array[i] = buf.ctypes.data if buf.size else None
    return array


@lru_cache(maxsize=None)
def _model_code(geom: Geometry, real: str) -> GroupCode:
    # Rendering is pure and takes ~0.1 s for the model: once per process.
    return render_group(geom, "model", real, model_group(geom))


def compile_group(code: GroupCode, extra_sources: Mapping[str, str] | None = None,
                  tag: str | None = None, meta: Mapping[str, Any] | None = None,
                  key: str | None = None) -> ctypes.CDLL:
    """Compile (or reuse from the cache) one rendered group, plus extra C files, and load it.

    Parameters
    ----------
    code : GroupCode
        From :func:`ansmc.codegen.render_group`.
    extra_sources : Mapping[str, str], optional
        More files compiled into the same library (a driver including the group's header).
    tag : str, optional
        Suffix of the library's file name; default the precision.
    meta, key : optional
        As :func:`compile_library`'s.

    Raises
    ------
    CompilerNotFoundError, CompilationError
        No compiler, it failed, or the library's real and int sizes are not the expected ones.

    Examples
    --------
    >>> import casadi as ca
    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.codegen import Group, render_group
    >>> s, M_hat = ca.SX.sym("s", 3), ca.SX.sym("M_hat", 3, 3)
    >>> V_s = 0.5 * ca.dot(s, ca.mtimes(M_hat, s))
    >>> energy = Group({"sliding_energy": ca.Function("sliding_energy", [s, M_hat], [V_s], ["s", "M_hat"], ["V_s"])})
    >>> code = render_group(ansmc.Geometry.table_i(), "energy", "double", energy)
    >>> from ansmc.runtime import compile_group
    >>> library = compile_group(code)
    >>> hasattr(library, "ansmc_table_i_sliding_energy")
    True
    """
    sources = {f"{code.stem}.c": code.source, f"{code.stem}.h": code.header, **(extra_sources or {})}
    path = compile_library(sources, f"{code.info_prefix}{tag or code.real}", meta, key)
    return _load(path, code.info_prefix, code.real)


def _load(path: Path, info_prefix: str, real: str) -> ctypes.CDLL:
    """Load a compiled group and check its real and int sizes."""
    library = ctypes.CDLL(str(path))
    real_size = getattr(library, f"{info_prefix}casadi_real_size")()
    int_size = getattr(library, f"{info_prefix}casadi_int_size")()
    if (real_size, int_size) != (np.dtype(_DTYPES[real]).itemsize, ctypes.sizeof(ctypes.c_int)):
        raise CompilationError(f"{path}: built with sizeof(casadi_real) = {real_size}, "
                               f"sizeof(casadi_int) = {int_size}; expected {real} and int")
    return library


def load_group(geom: Geometry, group: str, real: str, built: Group) -> dict[str, CFunction]:
    """Generate, compile (or reuse from the cache) and load the group it is handed.

    Parameters
    ----------
    geom : Geometry
    group : str
        The group's name (file ``ansmc_<group>.c``; :func:`ansmc.export.catalogue` names the
        catalogue's, :func:`ansmc.export.load` loads one of them).
    real : {"double", "float"}
    built : Group
        The functions to generate.

    Returns
    -------
    dict
        CasADi function name -> :class:`CFunction`.

    Raises
    ------
    CompilerNotFoundError, CompilationError
        No compiler, or it failed.

    Each function's errors name the problem; those of a function with a pose
    input name the leg or the singularity, from the group's ``pose_margins``.

    Examples
    --------
    >>> import casadi as ca
    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.codegen import Group
    >>> from ansmc.runtime import load_group
    >>> s, M_hat = ca.SX.sym("s", 3), ca.SX.sym("M_hat", 3, 3)
    >>> f = ca.Function("sliding_energy", [s, M_hat], [0.5 * ca.dot(s, ca.mtimes(M_hat, s))], ["s", "M_hat"], ["V_s"])
    >>> functions = load_group(ansmc.Geometry.table_i(), "energy", "float", Group({"sliding_energy": f}))
    >>> V = functions["sliding_energy"](np.ones(3), np.eye(3))
    >>> V.item(), V.dtype
    (1.5, dtype('float32'))
    """
    return load_code(render_group(geom, group, real, built))


def load_code(code: GroupCode) -> dict[str, CFunction]:
    """Compile (or reuse from the cache) and load one rendered group: :func:`load_group`'s second half.

    Examples
    --------
    >>> import casadi as ca
    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.codegen import Group, render_group
    >>> s, M_hat = ca.SX.sym("s", 3), ca.SX.sym("M_hat", 3, 3)
    >>> V_s = 0.5 * ca.dot(s, ca.mtimes(M_hat, s))
    >>> energy = Group({"sliding_energy": ca.Function("sliding_energy", [s, M_hat], [V_s], ["s", "M_hat"], ["V_s"])})
    >>> code = render_group(ansmc.Geometry.table_i(), "energy", "double", energy)
    >>> from ansmc.runtime import load_code
    >>> functions = load_code(code)
    >>> list(functions), functions["sliding_energy"](np.ones(3), np.eye(3)).item()
    (['sliding_energy'], 1.5)
    """
    library = compile_group(code)
    functions = {fn.name: CFunction(library, fn, code.real) for fn in code.functions}
    margins = functions.get(POSE_MARGINS) or next(
        (CFunction(library, fn, code.real) for fn in code.support if fn.name == POSE_MARGINS), None)
    for f in functions.values():
        f.margins = margins
    return functions


class CModel:
    """The robot model evaluated by the generated C: the backend protocol of :class:`ansmc.Robot`.

    Parameters
    ----------
    geom : Geometry
    real : {"double", "float"}
        Precision of the build; outputs are float64 or float32 arrays.

    Attributes
    ----------
    functions : dict[str, CFunction]
        All functions of the ``model`` group (ik, mass_matrix, fk...).

    Examples
    --------
    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.runtime import CModel
    >>> geom = ansmc.Geometry.table_i()
    >>> CModel(geom).mass_matrix(np.array(geom.home)).round(4)
    array([[ 0.0553, -0.0045, -0.0045],
           [-0.0045,  0.0553, -0.0045],
           [-0.0045, -0.0045,  0.0553]])
    """

    def __init__(self, geom: Geometry, real: str = "double") -> None:
        self.geom, self.real = geom, real
        self.functions = load_code(_model_code(geom, real))

    def __repr__(self) -> str:
        return f"CModel({self.geom.name!r}, real={self.real!r})"

    def mass_matrix(self, X: np.ndarray) -> np.ndarray:
        """M(X), (3, 3), kg m^2, for the pose X = (x, y, phi), (3,), m, m, rad.

        Examples
        --------
        >>> import numpy as np
        >>> import ansmc
        >>> from ansmc.runtime import CModel
        >>> geom = ansmc.Geometry.table_i()
        >>> M = CModel(geom).mass_matrix(np.array(geom.home))
        >>> bool(np.allclose(M, ansmc.Robot(geom).mass_matrix(ansmc.Robot(geom).ik(geom.home)[0]), rtol=1e-14))
        True
        >>> CModel(geom).mass_matrix(np.array([0.25, 0.38, 0.0]))
        Traceback (most recent call last):
        ...
        ansmc.errors.SingularPoseError: mass_matrix: argument X = [0.25, 0.38, 0.0] is near a serial singularity: leg 3 has |sin theta_p| = 0.0948 < threshold 0.1 (the leg is almost straight or folded)
        """
        return self.functions["mass_matrix"](X)

    def coriolis_matrix(self, X: np.ndarray, dtheta_a: np.ndarray) -> np.ndarray:
        """C(X, dtheta_a), (3, 3), kg m^2/s; dtheta_a (3,), rad/s.

        Examples
        --------
        >>> import numpy as np
        >>> import ansmc
        >>> from ansmc.runtime import CModel
        >>> geom = ansmc.Geometry.table_i()
        >>> CModel(geom, "float").coriolis_matrix(np.array(geom.home), np.ones(3)).round(4)
        array([[-0.0217, -0.0476,  0.0041],
               [ 0.0041, -0.0217, -0.0476],
               [-0.0476,  0.0041, -0.0217]], dtype=float32)
        """
        return self.functions["coriolis_matrix"](X, dtheta_a)


# The thin driver that runs many steps in C: Python hands over the start and
# collects the log, no Python between the steps.
_DRIVER = """#include "{header}"

/* Run n steps of {step} from x0 at t = (k0 + k) h: xs gets n + 1 states, logs n logs.
   Returns 0, or the first nonzero status, with the step k that returned it in *failed. */
int {step}_run(const double* x0, int k0, double h, int n, double* xs, double* logs, int* failed);

int {step}_run(const double* x0, int k0, double h, int n, double* xs, double* logs, int* failed) {{
  const double* arg[{step}_SZ_ARG];
  double* res[{step}_SZ_RES];
  double t;
  int k, i, status;
  for (i = 0; i < {nx}; ++i) xs[i] = x0[i];
  for (k = 0; k < n; ++k) {{
    t = (double)(k0 + k) * h;
    arg[0] = xs + k * {nx};
    arg[1] = &t;
    res[0] = xs + (k + 1) * {nx};
    res[1] = logs + k * {nlog};
    status = {step}(arg, res, 0, 0, 0);
    if (status) {{
      *failed = k;
      return status;
    }}
  }}
  return 0;
}}
"""


class CClosedLoop:
    """A scenario's closed loop compiled to C, run many steps per call.

    Parameters
    ----------
    step : casadi.Function
        ``(x, t) -> (x_next, log)`` (:func:`ansmc.sim.closed_loop.build_closed_loop`).
    geom : Geometry
        Names the generated symbols.
    h : float
        The step, s.
    flags : tuple of str
        The compiler's options (:data:`COMPILE_FLAGS`; :data:`UNOPTIMISED_FLAGS` for one short run).

    :func:`compiled_closed_loop` makes one from the cache without the step function.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.sim import Scenario
    >>> geom, scenario = ansmc.Geometry.table_i(), Scenario(controller="smc", duration=0.01)
    >>> import numpy as np
    >>> from ansmc.runtime import CClosedLoop
    >>> from ansmc.sim import build_closed_loop, simulate
    >>> loop = build_closed_loop(geom, scenario)
    >>> compiled = CClosedLoop(loop.step, geom, scenario.h)
    >>> xs, logs = compiled.run(loop.x0, 0, 10)
    >>> xs.shape, logs.shape, bool(np.allclose(xs, simulate(geom, scenario).x, rtol=0, atol=1e-13))
    ((11, 6), (10, 24), True)
    """

    def __init__(self, step: ca.Function, geom: Geometry, h: float, flags: tuple[str, ...] = COMPILE_FLAGS) -> None:
        sources, meta = _closed_loop_sources(step, geom)
        code_prefix, symbol = meta["info_prefix"], meta["symbol"]
        path = compile_library(sources, f"{code_prefix}closed_loop", flags=flags)
        self._bind(_load(path, code_prefix, "double"), symbol, meta["n_x"], meta["n_log"], h)

    def _bind(self, library: ctypes.CDLL, symbol: str, n_x: int, n_log: int, h: float) -> None:
        self.n_x, self.n_log, self.h = n_x, n_log, h
        self._run = getattr(library, f"{symbol}_run")
        self._run.restype = ctypes.c_int
        self._run.argtypes = [ctypes.c_void_p, ctypes.c_int, ctypes.c_double, ctypes.c_int,
                              ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p]
        self._failed = ctypes.c_int(-1)

    def run(self, x0: np.ndarray, k0: int, n: int) -> tuple[np.ndarray, np.ndarray]:
        """``n`` steps from ``x0`` at ``t = k0 h``: states (n + 1, n_x) and logs (n, n_log).

        Raises
        ------
        ValueError
            ``x0`` of the wrong length.
        NonFiniteInputError
            ``x0`` (or the time) is not finite.
        NonFiniteOutputError
            A step computed NaN or an infinity: the run diverged. The exception's
            ``step`` is the index k of that step (t = (k0 + k) h), ``states`` the
            k + 1 states before it and ``logs`` the k logs.

        Examples
        --------
        >>> import ansmc
        >>> from ansmc.sim import Scenario
        >>> geom, scenario = ansmc.Geometry.table_i(), Scenario(controller="smc", duration=0.01)
        >>> from ansmc.runtime import compiled_closed_loop
        >>> compiled, x0 = compiled_closed_loop(geom, scenario)
        >>> xs, logs = compiled.run(x0, 0, 5)
        >>> xs.shape, logs.shape
        ((6, 6), (5, 24))
        >>> compiled.run(x0[:3], 0, 5)
        Traceback (most recent call last):
        ...
        ValueError: x0 must have shape (6,), got (3,)
        """
        x0 = np.ascontiguousarray(x0, dtype=np.float64)
        if x0.shape != (self.n_x,):
            raise ValueError(f"x0 must have shape ({self.n_x},), got {x0.shape}")
        xs = np.empty((n + 1, self.n_x))
        logs = np.empty((n, self.n_log))
        xs[0] = x0
        self.advance(xs, logs, 0, n, k0)
        return xs, logs

    def advance(self, xs: np.ndarray, logs: np.ndarray, k: int, n: int, k0: int | None = None) -> None:
        """``n`` steps in place: from ``xs[k]`` the C writes ``xs[k + 1 : k + n + 1]`` and ``logs[k : k + n]``.

        Parameters
        ----------
        xs, logs : numpy.ndarray
            C-contiguous float64 arrays (rows, n_x) and (rows, n_log).
        k : int
            Row of the start state; ``t = k0 h`` there (``k0`` default ``k``).
        n : int
            Steps; rows up to ``k + n`` of xs and ``k + n - 1`` of logs must exist.

        Raises
        ------
        ValueError, NonFiniteInputError, NonFiniteOutputError
            As :meth:`run`'s (``states`` and ``logs`` of the error count from row k).

        Examples
        --------
        Two chunks of 5 steps give the same states as one of 10:

        >>> import ansmc
        >>> from ansmc.sim import Scenario
        >>> geom, scenario = ansmc.Geometry.table_i(), Scenario(controller="smc", duration=0.01)
        >>> import numpy as np
        >>> from ansmc.runtime import compiled_closed_loop
        >>> compiled, x0 = compiled_closed_loop(geom, scenario)
        >>> xs, logs = np.empty((11, compiled.n_x)), np.empty((10, compiled.n_log))
        >>> xs[0] = x0
        >>> compiled.advance(xs, logs, 0, 5); compiled.advance(xs, logs, 5, 5)
        >>> bool(np.array_equal(xs, compiled.run(x0, 0, 10)[0]))
        True
        """
        for a, width, rows, what in ((xs, self.n_x, k + n + 1, "xs"), (logs, self.n_log, k + n, "logs")):
            if not (a.dtype == np.float64 and a.flags.c_contiguous and a.ndim == 2 and a.shape[1] == width
                    and a.shape[0] >= rows):
                raise ValueError(f"{what} must be a C-contiguous float64 array of at least {rows} rows of "
                                 f"{width}, got {a.dtype} {a.shape}")
        k0 = k if k0 is None else k0
        start = xs[k].ctypes.data
        status = self._run(start, k0, self.h, n, start, logs[k:].ctypes.data if n else None,
                           ctypes.addressof(self._failed))
        if status:
            j = self._failed.value
            t = (k0 + j) * self.h
            what = {1: f"the state is not finite ({_values(xs[k + j])})",
                    5: "the next state or the log is not finite: the run diverged"}.get(status, "")
            err = _status_error(status, "closed_loop_step",
                                f"closed-loop step {j} (t = {t:.6g} s) returned status {status} "
                                f"({STATUS_ERRORS.get(status, ('?',))[0]}): {what}")
            err.step = j  # type: ignore[attr-defined]
            err.states, err.logs = xs[k:k + j + 1].copy(), logs[k:k + j].copy()  # type: ignore[attr-defined]
            raise err


def _closed_loop_sources(step: ca.Function, geom: Geometry) -> tuple[dict[str, str], dict[str, Any]]:
    """The C files of a closed loop (its step and the driver) and the manifest metadata that loads it."""
    code = render_group(geom, "simulation", "double", Group({"closed_loop_step": step}))
    (fn,) = code.functions
    n_x, n_log = fn.function.size1_in(0), fn.function.size1_out(1)
    driver = _DRIVER.format(header=f"{code.stem}.h", step=fn.symbol, nx=n_x, nlog=n_log)
    sources = {f"{code.stem}.c": code.source, f"{code.stem}.h": code.header, "driver.c": driver}
    return sources, {"info_prefix": code.info_prefix, "symbol": fn.symbol, "n_x": n_x, "n_log": n_log}


def closed_loop_key(geom: Geometry, scenario: Scenario) -> str:
    """Cache key of a scenario's compiled closed loop: hash of everything its graph and its build depend on.

    The ansmc sources, the controller's law where it is defined outside them (a plugin file:
    :func:`ansmc.controllers.source_digest`), the robot (its content hash and name, which names
    the C symbols), the scenario without its duration (controller, gains, plant options,
    reference, step, mode, integrator), CasADi's version, and the compiler with its flags.

    Examples
    --------
    The duration is not in the key; the controller is:

    >>> import ansmc
    >>> from ansmc.runtime import closed_loop_key
    >>> from ansmc.sim import Scenario
    >>> geom = ansmc.Geometry.table_i()
    >>> key = closed_loop_key(geom, Scenario(duration=2.0))
    >>> len(key), key == closed_loop_key(geom, Scenario(duration=20.0)), key == closed_loop_key(geom, Scenario(controller="smc"))
    (20, True, False)
    """
    text = json.dumps({"ansmc": package_digest(), "controller": source_digest(scenario.controller),
                       "casadi": ca.__version__, "compiler": _command(),
                       "geometry": geom.content_hash, "name": geom.name,
                       "scenario": {**scenario.to_dict(), "duration": None}}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def closed_loop_library(geom: Geometry, scenario: Scenario) -> Path:
    """Where the compiled closed loop of ``scenario`` is cached (see :func:`is_cached`).

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.runtime import cache_dir, closed_loop_key, closed_loop_library
    >>> from ansmc.sim import Scenario
    >>> geom, scenario = ansmc.Geometry.table_i(), Scenario(controller="smc")
    >>> library = closed_loop_library(geom, scenario)
    >>> library.name == f"closed_loop_table_i-{closed_loop_key(geom, scenario)}.so"
    True
    """
    return _writable_cache() / f"closed_loop_{geom.name}-{closed_loop_key(geom, scenario)}.so"


def is_cached(library: Path) -> bool:
    """Whether a cache entry is there and matches its manifest.

    Examples
    --------
    >>> from pathlib import Path
    >>> from ansmc.runtime import is_cached
    >>> is_cached(Path("nowhere/closed_loop_table_i-0123.so"))
    False
    """
    return _verified(library) is not None


def compiled_closed_loop(geom: Geometry, scenario: Scenario) -> tuple[CClosedLoop, np.ndarray]:
    """The compiled closed loop of ``scenario`` and its initial state, from the cache when it is there.

    A verified cache entry (see the module's doc) is loaded with its manifest's metadata:
    no CasADi function is built. Otherwise the loop is built
    (:func:`ansmc.sim.closed_loop.build_closed_loop`), compiled and cached under
    :func:`closed_loop_key`.

    Returns
    -------
    loop : CClosedLoop
    x0 : numpy.ndarray, (n_x,)
        The initial state (at rest at home, the controller's initial state).

    Raises
    ------
    CompilerNotFoundError, CompilationError

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.sim import Scenario
    >>> geom, scenario = ansmc.Geometry.table_i(), Scenario(controller="smc", duration=0.01)
    >>> from ansmc.runtime import closed_loop_library, compiled_closed_loop, is_cached
    >>> compiled, x0 = compiled_closed_loop(geom, scenario)
    >>> is_cached(closed_loop_library(geom, scenario)), x0.shape, compiled.n_x, compiled.h
    (True, (6,), 6, 0.001)
    """
    target = closed_loop_library(geom, scenario)
    meta = _verified(target)
    if meta is None:
        loop = build_closed_loop(geom, scenario)
        sources, meta = _closed_loop_sources(loop.step, geom)
        meta["x0"] = loop.x0.tolist()
        _build(sources, target, _command(), meta)
    compiled = CClosedLoop.__new__(CClosedLoop)
    compiled._bind(_load(target, meta["info_prefix"], "double"), meta["symbol"], meta["n_x"], meta["n_log"],
                   scenario.h)
    return compiled, np.asarray(meta["x0"], dtype=np.float64)


# The driver of a function evaluated at every sample of a run: inputs (t, x, p), p shared.
_MAP_DRIVER = """#include "{header}"

/* {fn} at n samples: row k of out gets its outputs at (t[k], x[k], p), one after the other.
   Returns how many samples gave a nonzero status (their outputs are what the function wrote). */
int {fn}_map(const double* t, const double* x, const double* p, int n, double* out);

int {fn}_map(const double* t, const double* x, const double* p, int n, double* out) {{
  const double* arg[{fn}_SZ_ARG];
  double* res[{fn}_SZ_RES];
  int k, bad = 0;
  for (k = 0; k < n; ++k) {{
    arg[0] = t + k;
    arg[1] = x + k * {nx};
    arg[2] = p;
{outputs}
    if ({fn}(arg, res, 0, 0, 0)) ++bad;
  }}
  return bad;
}}
"""


class CSampleMap:
    """A function ``(t, x, p) -> outputs`` compiled to C and evaluated at every sample of a run.

    Made by :func:`compiled_sample_map`. ``t`` is a scalar, ``x`` a vector, ``p`` a vector
    shared by the samples; every output is dense.

    Examples
    --------
    ``x p t`` at every sample:

    >>> import casadi as ca
    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.runtime import compiled_sample_map
    >>> t, x, p = ca.SX.sym("t"), ca.SX.sym("x", 2), ca.SX.sym("p")
    >>> scaled = compiled_sample_map(ansmc.Geometry.table_i(), "lyapunov_monitor", "doctest",
    ...                              lambda: ca.Function("scaled", [t, x, p], [x * p * t], ["t", "x", "p"], ["V"]))
    >>> scaled(np.array([0.0, 1.0, 2.0]), np.ones((3, 2)), np.array([10.0]))
    (array([[ 0.,  0.],
           [10., 10.],
           [20., 20.]]),)
    """

    def _bind(self, library: ctypes.CDLL, meta: Mapping[str, Any]) -> None:
        self.n_x, self.n_p = int(meta["n_x"]), int(meta["n_p"])
        self.sizes = tuple(int(v) for v in meta["sizes"])
        self._map = getattr(library, f"{meta['symbol']}_map")
        self._map.restype = ctypes.c_int
        self._map.argtypes = [ctypes.c_void_p] * 3 + [ctypes.c_int, ctypes.c_void_p]

    def __call__(self, t: np.ndarray, x: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, ...]:
        """Outputs at every sample: one (n, size) array per output.

        Parameters
        ----------
        t : numpy.ndarray, (n,)
        x : numpy.ndarray, (n, n_x)
        p : numpy.ndarray, (n_p,)
        """
        t = np.ascontiguousarray(t, dtype=np.float64)
        x = np.ascontiguousarray(x, dtype=np.float64)
        p = np.ascontiguousarray(np.ravel(p), dtype=np.float64)
        n = t.size
        if x.shape != (n, self.n_x) or p.size != self.n_p:
            raise ValueError(f"expected t (n,), x (n, {self.n_x}) and p ({self.n_p},); got {t.shape}, {x.shape}, "
                             f"{p.shape}")
        out = np.empty((n, sum(self.sizes)))
        self._map(t.ctypes.data, x.ctypes.data, p.ctypes.data if p.size else None, n, out.ctypes.data)
        edges = np.cumsum((0, *self.sizes))
        return tuple(out[:, a:b] for a, b in zip(edges[:-1], edges[1:]))


def sample_map_library(geom: Geometry, name: str, key: str) -> Path:
    """Where :func:`compiled_sample_map` caches ``name`` under ``key`` (see :func:`is_cached`).

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.runtime import sample_map_library
    >>> path = sample_map_library(ansmc.Geometry.table_i(), "lyapunov_monitor", "v1")
    >>> path.name.startswith("lyapunov_monitor_table_i-"), path.suffix
    (True, '.so')
    """
    digest = hashlib.sha256("\0".join([package_digest(), ca.__version__, *_command(), geom.content_hash,
                                       geom.name, key]).encode()).hexdigest()[:20]
    return _writable_cache() / f"{name}_{geom.name}-{digest}.so"


def compiled_sample_map(geom: Geometry, name: str, key: str, build: Callable[[], ca.Function]) -> CSampleMap:
    """``build()``'s function compiled to C with a per-sample driver, cached under ``name`` and ``key``.

    Parameters
    ----------
    geom : Geometry
        Names the generated symbols.
    name : str
        Name of the function and of the cache entry.
    key : str
        What the function depends on, hashed (with the ansmc sources, CasADi and the compiler)
        into the entry's key. On a hit ``build`` is not called.
    build : callable
        Returns the CasADi function ``(t, x, p) -> outputs``.

    Raises
    ------
    CompilerNotFoundError, CompilationError

    Examples
    --------
    >>> import casadi as ca
    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.runtime import compiled_sample_map, is_cached, sample_map_library
    >>> geom = ansmc.Geometry.table_i()
    >>> t, x, p = ca.SX.sym("t"), ca.SX.sym("x", 2), ca.SX.sym("p")
    >>> build = lambda: ca.Function("scaled", [t, x, p], [x * p * t, ca.sum1(x)], ["t", "x", "p"], ["V", "dV"])
    >>> scaled = compiled_sample_map(geom, "lyapunov_monitor", "doctest-two-outputs", build)
    >>> is_cached(sample_map_library(geom, "lyapunov_monitor", "doctest-two-outputs"))
    True
    >>> [output.shape for output in scaled(np.zeros(4), np.ones((4, 2)), [2.0])]
    [(4, 2), (4, 1)]
    """
    target = sample_map_library(geom, name, key)
    meta = _verified(target)
    if meta is None:
        f = build()
        code = render_group(geom, name, "double", Group({name: f}))
        (fn,) = code.functions
        sizes = [f.nnz_out(i) for i in range(f.n_out())]
        offsets = np.cumsum([0, *sizes])
        outputs = "\n".join(f"    res[{i}] = out + k * {offsets[-1]} + {offsets[i]};" for i in range(f.n_out()))
        driver = _MAP_DRIVER.format(header=f"{code.stem}.h", fn=fn.symbol, nx=f.nnz_in(1), outputs=outputs)
        meta = {"info_prefix": code.info_prefix, "symbol": fn.symbol, "n_x": f.nnz_in(1), "n_p": f.nnz_in(2),
                "sizes": sizes}
        _build({f"{code.stem}.c": code.source, f"{code.stem}.h": code.header, "driver.c": driver}, target,
               _command(), meta)
    compiled = CSampleMap.__new__(CSampleMap)
    compiled._bind(_load(target, meta["info_prefix"], "double"), meta)
    return compiled


def c_runner(step: ca.Function, geom: Geometry, h: float) -> Run:
    """A :data:`~ansmc.sim.closed_loop.Runner` on compiled C: ``CClosedLoop(step, geom, h).run``.

    Examples
    --------
    ``simulate`` with the step run in C, built from the step function:

    >>> import ansmc
    >>> from ansmc.sim import Scenario
    >>> geom, scenario = ansmc.Geometry.table_i(), Scenario(controller="smc", duration=0.01)
    >>> import numpy as np
    >>> from ansmc.runtime import c_runner
    >>> from ansmc.sim import simulate
    >>> bool(np.allclose(simulate(geom, scenario, backend=c_runner).x, simulate(geom, scenario).x, atol=1e-13))
    True
    """
    return CClosedLoop(step, geom, h).run


def unoptimised_c_runner(step: ca.Function, geom: Geometry, h: float) -> Run:
    """:func:`c_runner` with the C built at :data:`UNOPTIMISED_FLAGS`: for a run too short to pay back
    the optimiser (``ansmc generate``'s 1 s smoke run of a scenario no other command loads).

    Examples
    --------
    The same states as the optimised build, to the bit:

    >>> import ansmc
    >>> import numpy as np
    >>> from ansmc.runtime import c_runner, unoptimised_c_runner
    >>> from ansmc.sim import Scenario, simulate
    >>> geom, scenario = ansmc.Geometry.table_i(), Scenario(controller="smc", duration=0.01)
    >>> bool(np.array_equal(simulate(geom, scenario, backend=unoptimised_c_runner).x,
    ...                     simulate(geom, scenario, backend=c_runner).x))
    True
    """
    return CClosedLoop(step, geom, h, UNOPTIMISED_FLAGS).run


def c_loader(geom: Geometry, scenario: Scenario) -> tuple[Advance, np.ndarray]:
    """A :data:`~ansmc.sim.closed_loop.Loader` on compiled C, from the cache without the CasADi graph
    (:func:`compiled_closed_loop`).

    Examples
    --------
    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.runtime import c_loader
    >>> from ansmc.sim import Scenario
    >>> advance, x0 = c_loader(ansmc.Geometry.table_i(), Scenario(controller="smc", duration=0.01))
    >>> xs, logs = np.zeros((3, x0.size)), np.zeros((2, 24))
    >>> xs[0] = x0
    >>> advance(xs, logs, 0, 2)
    >>> bool(np.all(np.isfinite(xs))), bool((xs[2] != xs[0]).any())
    (True, True)
    """
    compiled, x0 = compiled_closed_loop(geom, scenario)
    return compiled.advance, x0


# The simulation names its backends; the compiled one lives here, above it.
BACKENDS["c"] = c_runner
LOADERS["c"] = c_loader
