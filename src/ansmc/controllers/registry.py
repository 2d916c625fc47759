"""The registry of controller types: name -> :class:`~ansmc.controllers.protocol.ControllerType`.

Filled on first use, in this order:

1. the modules of :mod:`ansmc.controllers.library`: each defines ``CONTROLLERS``, a tuple of
   controller types (the paper's three in ``paper.py``, one baseline per file);
2. the entry points of group ``ansmc.controllers`` of installed distributions: each names a
   module or a ``CONTROLLERS`` tuple (``[project.entry-points."ansmc.controllers"]``);
3. the plugin files named in ``$ANSMC_CONTROLLER_FILES`` (``os.pathsep``-separated paths of
   Python files, each defining ``CONTROLLERS``). :func:`load_file` (the CLI's
   ``--controller-file FILE.py``) loads a file and appends it there, so the processes a run
   starts (the sweep's workers) register it too.

The paper's controllers come first (the columns of its comparison), then the others in the
order above (library modules by file name). :func:`names` and :func:`controllers` list them;
:func:`get` looks one up.
"""

from __future__ import annotations

import difflib
import functools
import hashlib
import importlib
import importlib.metadata
import importlib.util
import inspect
import marshal
import os
import pkgutil
import sys
from collections.abc import Iterable
from pathlib import Path
from types import ModuleType

from . import library
from .protocol import ControllerType

__all__ = ["ENTRY_POINT_GROUP", "FILES_VARIABLE", "controllers", "get", "load_file", "names", "register",
           "source_digest", "unregister"]

#: Entry-point group of controller plugins in installed distributions.
ENTRY_POINT_GROUP = "ansmc.controllers"
#: Environment variable listing plugin files to load (``os.pathsep``-separated).
FILES_VARIABLE = "ANSMC_CONTROLLER_FILES"

_REGISTRY: dict[str, ControllerType] = {}
_loaded: list[bool] = [False]


def register(controller: ControllerType, replace: bool = False) -> ControllerType:
    """Add ``controller`` to the registry and return it.

    Raises
    ------
    ValueError
        Not a :class:`ControllerType`, or its name is taken (and ``replace`` is False).

    Examples
    --------
    A copy of `smc` under another name, registered and removed again:

    >>> import dataclasses
    >>> from ansmc.controllers import get, names, register, unregister
    >>> fast = register(dataclasses.replace(get("smc"), name="smc_fast", label="fast SMC"))
    >>> "smc_fast" in names(), fast.title
    (True, 'fast SMC (eq. 7)')
    >>> register(dataclasses.replace(get("smc"), label="another SMC"))
    Traceback (most recent call last):
    ...
    ValueError: a controller named 'smc' is registered already (SMC); choose another name
    >>> unregister("smc_fast")
    >>> "smc_fast" in names()
    False
    """
    _ensure_loaded()
    return _add(controller, replace)


def _add(controller: ControllerType, replace: bool = False) -> ControllerType:
    if not isinstance(controller, ControllerType):
        raise ValueError(f"register() takes a ControllerType, got {type(controller).__name__}")
    old = _REGISTRY.get(controller.name)
    if old is not None and old is not controller and not replace:
        raise ValueError(f"a controller named {controller.name!r} is registered already "
                         f"({old.label}); choose another name")
    _REGISTRY[controller.name] = controller
    return controller


def unregister(name: str) -> None:
    """Remove controller ``name`` (for instance one a test registered).

    Examples
    --------
    >>> import dataclasses
    >>> from ansmc.controllers import get, names, register, unregister
    >>> _ = register(dataclasses.replace(get("smc"), name="smc_copy"))
    >>> unregister("smc_copy")
    >>> "smc_copy" in names(unlisted=True)
    False
    >>> unregister("smc_copy")
    Traceback (most recent call last):
    ...
    ValueError: unknown controller 'smc_copy'; registered: smc, ... (a plugin is loaded with --controller-file FILE.py)
    """
    _ensure_loaded()
    _REGISTRY.pop(get(name).name)


def get(name: str) -> ControllerType:
    """The controller type registered as ``name``.

    Raises
    ------
    ValueError
        No such controller (the message lists the registered ones and a close match).

    Examples
    --------
    >>> from ansmc.controllers import get
    >>> itsm = get("ansmc_itsm")
    >>> itsm.label, itsm.reference, itsm.gains.__name__
    ('ANSMC-ITSM, proposed', 'eqs. 9, 18-20', 'ITSMGains')
    >>> get("ansmc-itsm")
    Traceback (most recent call last):
    ...
    ValueError: unknown controller 'ansmc-itsm'; registered: smc, ...; did you mean 'ansmc_itsm'? (a plugin is loaded with --controller-file FILE.py)
    """
    _ensure_loaded()
    if name not in _REGISTRY:
        close = difflib.get_close_matches(str(name), list(_REGISTRY), n=1)
        raise ValueError(f"unknown controller {name!r}; registered: {', '.join(_ordered())}"
                         + (f"; did you mean {close[0]!r}?" if close else "")
                         + " (a plugin is loaded with --controller-file FILE.py)")
    return _REGISTRY[name]


def _ordered() -> tuple[str, ...]:
    paper = [n for n, c in _REGISTRY.items() if c.in_paper]
    return (*paper, *(n for n in _REGISTRY if n not in paper))


def names(paper_only: bool = False, unlisted: bool = False) -> tuple[str, ...]:
    """The listed controllers (``ControllerType.listed``): the paper's first, then the others.

    ``paper_only``: the paper's only; ``unlisted``: also those registered for use by name only.

    Examples
    --------
    >>> from ansmc.controllers import names
    >>> names(paper_only=True)
    ('smc', 'ansmc_pid', 'ansmc_itsm')
    >>> names()[:3] == names(paper_only=True), set(names()) <= set(names(unlisted=True))
    (True, True)
    """
    _ensure_loaded()
    return tuple(n for n in _ordered() if (not paper_only or _REGISTRY[n].in_paper)
                 and (unlisted or _REGISTRY[n].listed))


def controllers(paper_only: bool = False, unlisted: bool = False) -> tuple[ControllerType, ...]:
    """The registered controller types, in the order of :func:`names`.

    Examples
    --------
    >>> from ansmc.controllers import controllers
    >>> [(c.name, c.label, c.reference) for c in controllers(paper_only=True)]
    [('smc', 'SMC', 'eq. 7'), ('ansmc_pid', 'ANSMC-PID, method [20]', 'eq. 29'), ('ansmc_itsm', 'ANSMC-ITSM, proposed', 'eqs. 9, 18-20')]
    """
    return tuple(_REGISTRY[n] for n in names(paper_only, unlisted))


_PACKAGE = Path(__file__).resolve().parents[1]


def _law_source(controller: ControllerType) -> bytes:
    """What ``controller``'s law is made of outside the ansmc sources: its defining file, or for a
    law defined where no file holds it, its code; nothing for a law of the package."""
    law = controller.law
    while isinstance(law, functools.partial):
        law = law.func
    try:
        path = inspect.getsourcefile(law)
    except TypeError:
        path = None
    if path is not None and Path(path).is_file():
        if Path(path).resolve().is_relative_to(_PACKAGE):
            return b""
        return Path(path).read_bytes()
    code = getattr(law, "__code__", None)
    return marshal.dumps(code) if code is not None else repr(law).encode()


def source_digest(name: str | None = None) -> str:
    """SHA-256 of what generated code for the registered controllers is made of beyond the ansmc
    sources: the registered names in order, and the file of each law defined outside the
    package (a plugin file, an entry point's module). ``name``: that controller only.

    A cache of compiled code keys on it, so that an edited plugin is compiled again.

    Examples
    --------
    >>> from ansmc.controllers import source_digest
    >>> len(source_digest()), source_digest("smc") == source_digest("ansmc_itsm")   # both in the package
    (64, False)
    """
    digest = hashlib.sha256()
    for controller in (controllers(unlisted=True) if name is None else (get(name),)):
        digest.update(f"\0{controller.name}\0".encode())
        digest.update(_law_source(controller))
    return digest.hexdigest()


def _controllers_of(value: object, where: str) -> tuple[ControllerType, ...]:
    """``value.CONTROLLERS`` for a module, else ``value`` itself, checked to be a tuple of types."""
    found = getattr(value, "CONTROLLERS", None) if isinstance(value, ModuleType) else value
    if not isinstance(found, tuple) or not all(isinstance(c, ControllerType) for c in found):
        raise ValueError(f"{where}: define CONTROLLERS, a tuple of ansmc.controllers.ControllerType")
    return found


def load_file(path: str | os.PathLike[str]) -> tuple[ControllerType, ...]:
    """Load the plugin file ``path`` (Python defining ``CONTROLLERS``) and register its controllers.

    The file is appended to ``$ANSMC_CONTROLLER_FILES`` so that processes started from here
    load it too. Loading the same file twice registers nothing new.

    Raises
    ------
    ValueError
        The file does not exist, fails to import (the message names the file and the error),
        does not define ``CONTROLLERS``, or a name is taken.

    Examples
    --------
    A plugin file defining one controller (the PD law of :class:`ControllerType`'s example):

    >>> import os
    >>> from pathlib import Path
    >>> from unittest import mock
    >>> from ansmc.controllers import load_file, make_controller, unregister
    >>> _ = Path("pd_plugin.py").write_text('''
    ... import casadi as ca
    ... from dataclasses import dataclass
    ... from ansmc.controllers import ControllerType
    ... @dataclass(frozen=True)
    ... class PDGains:
    ...     kp: float = 40.0
    ...     kd: float = 8.0
    ... def law(g, layout, xc, thd, dthd, ddthd, tha, dtha, M_times, C_times):
    ...     e, de = thd - tha, dthd - dtha
    ...     return M_times(ddthd) + C_times(dthd) + g.kp * e + g.kd * de, ca.SX.zeros(0, 1), de + e, ca.SX.zeros(3, 1)
    ... CONTROLLERS = (ControllerType(name="pd_plugin", label="PD", reference=None, color="k",
    ...                               gains=PDGains, law=law),)
    ... ''')
    >>> with mock.patch.dict(os.environ):           # load_file records the file in $ANSMC_CONTROLLER_FILES
    ...     [c.name for c in load_file("pd_plugin.py")]
    ['pd_plugin']
    >>> make_controller("pd_plugin").rate.name()
    'pd_plugin_rate'
    >>> unregister("pd_plugin")
    >>> load_file("missing.py")
    Traceback (most recent call last):
    ...
    ValueError: controller file .../missing.py: no such file
    """
    _ensure_loaded()
    resolved = str(Path(path).resolve())
    found = _load_file(resolved)
    listed = [p for p in os.environ.get(FILES_VARIABLE, "").split(os.pathsep) if p]
    if resolved not in listed:
        os.environ[FILES_VARIABLE] = os.pathsep.join([*listed, resolved])
    return found


_FILES: dict[str, tuple[ControllerType, ...]] = {}


def _load_file(path: str) -> tuple[ControllerType, ...]:
    if path in _FILES:                          # loaded before (perhaps unregistered since)
        for controller in _FILES[path]:
            _add(controller)
        return _FILES[path]
    if not Path(path).is_file():
        raise ValueError(f"controller file {path}: no such file")
    spec = importlib.util.spec_from_file_location(f"ansmc_plugin_{Path(path).stem}", path)
    if spec is None or spec.loader is None:
        raise ValueError(f"controller file {path}: not a Python file")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module             # dataclasses (the gains) look their module up there
    try:
        spec.loader.exec_module(module)
    except Exception as err:        # the plugin's own error, reported with the file's name
        del sys.modules[spec.name]
        raise ValueError(f"controller file {path}: {type(err).__name__}: {err}") from err
    found = _controllers_of(module, f"controller file {path}")
    for controller in found:
        _add(controller)
    _FILES[path] = found
    return found


def _entry_points() -> Iterable[importlib.metadata.EntryPoint]:
    return importlib.metadata.entry_points(group=ENTRY_POINT_GROUP)


def _ensure_loaded() -> None:
    if _loaded[0]:
        return
    _loaded[0] = True
    for info in sorted(pkgutil.iter_modules(library.__path__), key=lambda m: m.name):
        module = importlib.import_module(f"{library.__name__}.{info.name}")
        for controller in _controllers_of(module, module.__name__):
            _add(controller)
    for point in _entry_points():
        for controller in _controllers_of(point.load(), f"entry point {point.name} ({point.value})"):
            _add(controller)
    for path in os.environ.get(FILES_VARIABLE, "").split(os.pathsep):
        if path:
            _load_file(path)
