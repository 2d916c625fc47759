"""Output folders that never lose data: ownership marks, staging, atomic switch, locks.

Every command that writes a folder (``derive``, ``codegen``, ``generate``,
``reproduce``, ``simulate``, ``report``, ``sweep``) goes through
:func:`output_folder`:

* it writes only into a folder that does not exist yet, an empty one, or one that
  holds the mark :data:`MARK` of earlier ansmc runs and nothing the mark does not
  list; any other folder is refused with :class:`OutputError`, never emptied.
  The files the mark lists are ansmc's: those of the same command are replaced,
  those of other commands (``report`` beside ``reproduce``) and nested output
  folders are kept;
* the new output is written into a staging folder next to the destination
  (``.<name>.ansmc-stage-<pid>-*``) and switched in with one atomic exchange of
  the two directories (Linux ``renameat2(RENAME_EXCHANGE)``; elsewhere two
  renames), so a run that fails or is interrupted leaves the previous complete
  output, never a mix;
* the switch holds an exclusive ``flock`` on the parent directory, so
  concurrent runs into one folder serialise (the last one to finish wins, each
  output complete);
* the mark names the command, the ansmc version, the inputs with their SHA-256,
  the options, and for every file its hash and the run that wrote it. It holds
  no time stamp, so the committed ``derivation/`` and ``generated/`` folders stay
  byte-reproducible;
* writability and free space of the destination are checked before the work.

Nothing outside the destination is written or removed except the staging
folder beside it, which is removed on every exit path (and, when a killed
process left one, by the next run into the same folder).
"""

from __future__ import annotations

import ctypes
import errno
import fcntl
import hashlib
import json
import math
import os
import shutil
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Iterator, Mapping

from ansmc.errors import OutputError
from ansmc.interrupts import deferred_signals
from ansmc.version import __version__

__all__ = ["MARK", "OutputError", "check_destination", "file_digest", "finite_json", "json_text",
           "output_folder", "read_mark", "write_json"]

#: Name of the ownership mark written into every output folder.
MARK = ".ansmc-output.json"

#: Commands whose outputs may replace each other (same files, same layout).
_FAMILIES = ({"reproduce", "simulate"},)

_STAGE = ".ansmc-stage-"
_RENAME_EXCHANGE = 2
_AT_FDCWD = -100


def file_digest(path: str | Path) -> str:
    """SHA-256 (hex) of a file's bytes."""
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def finite_json(value: Any) -> Any:
    """``value`` with NumPy scalars and arrays as Python ones and NaN and infinities as None
    (JSON has neither; a reader sees ``null`` where a figure is undefined)."""
    if isinstance(value, dict):
        return {k: finite_json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite_json(v) for v in value]
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):
        return finite_json(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def json_text(data: Any) -> str:
    """``data`` as indented JSON through :func:`finite_json` (never NaN or infinity), newline-ended."""
    return json.dumps(finite_json(data), indent=2, allow_nan=False) + "\n"


def write_json(path: str | Path, data: Any) -> Path:
    """Write ``data`` as :func:`json_text` to ``path``; returns the path."""
    path = Path(path)
    path.write_text(json_text(data), encoding="utf-8")
    return path


def read_mark(folder: str | Path) -> dict[str, Any] | None:
    """The ownership mark of ``folder`` as a dict, or None when it has none (or a damaged one)."""
    try:
        mark = json.loads((Path(folder) / MARK).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not (isinstance(mark, dict) and isinstance(mark.get("files"), dict) and isinstance(mark.get("command"), str)):
        return None
    return mark


def _compatible(a: str, b: str) -> bool:
    return a == b or any(a in family and b in family for family in _FAMILIES)


def _listing(folder: Path) -> tuple[list[str], list[str]]:
    """Files (and symbolic links) under ``folder`` and the nested output folders (those with
    their own mark, not descended into), relative POSIX paths, the top mark excluded."""
    found, nested = [], []
    for root, dirs, files in os.walk(folder):
        for d in list(dirs):
            path = os.path.join(root, d)
            if _STAGE in d:  # a nested output's staging folder, in use or abandoned
                pass
            elif os.path.islink(path):
                found.append(Path(path).relative_to(folder).as_posix())
            elif read_mark(path) is not None:
                nested.append(Path(path).relative_to(folder).as_posix())
            else:
                continue
            dirs.remove(d)
        found += [Path(root, name).relative_to(folder).as_posix() for name in files]
    return sorted(f for f in found if f != MARK), sorted(nested)


def _own(mark: dict[str, Any], command: str) -> set[str]:
    """The files of ``mark`` written by ``command`` (or a command of its family)."""
    runs = mark.get("runs", {})
    return {rel for rel, entry in mark["files"].items()
            if isinstance(entry, dict) and _compatible(runs.get(entry.get("run"), {}).get("command", ""), command)}


def check_destination(target: str | Path, command: str, foreign: str = "refuse") -> None:
    """Refuse a destination that is not ours to replace (see the module docstring); with
    ``foreign="carry"`` files of a marked folder that ansmc did not write are allowed (they are
    carried over into the new output).

    Raises
    ------
    OutputError
        One line naming the folder and what to do.
    """
    target = Path(target)
    where = os.path.abspath(target)
    cwd = os.getcwd()
    if where == os.path.dirname(where) or cwd == where or cwd.startswith(where.rstrip(os.sep) + os.sep):
        raise OutputError(f"--out {target}: the folder contains the current directory; choose a new folder "
                          "such as results/<name>")
    if target.is_symlink():
        raise OutputError(f"--out {target} is a symbolic link; give the folder it points to, or a new one")
    if not target.exists():
        return
    if not target.is_dir():
        raise OutputError(f"--out {target} is a file, not a folder; choose another --out")
    try:
        entries = os.listdir(target)
    except OSError as err:
        raise OutputError(f"--out {target}: cannot read the folder ({err.strerror}); choose another --out") from None
    if not entries:
        return
    mark = read_mark(target)
    if mark is None:
        raise OutputError(f"--out {target} is not empty and was not written by ansmc (no {MARK}); "
                          "nothing was changed: choose a new or empty folder")
    files, _ = _listing(target)
    unknown = [rel for rel in files if rel not in mark["files"]]
    if unknown and foreign != "carry":
        raise OutputError(f"--out {target} holds files ansmc did not write ({_few(unknown)}); nothing was "
                          "changed: move them out or choose another --out")


def _few(names: list[str]) -> str:
    return ", ".join(names[:3]) + (f" and {len(names) - 3} more" if len(names) > 3 else "")


def _check_space(parent: Path, target: Path, required_bytes: int) -> None:
    if not os.access(parent, os.W_OK | os.X_OK):
        raise OutputError(f"--out {target}: the folder {parent} is not writable; choose another --out")
    free = shutil.disk_usage(parent).free
    if free < required_bytes:
        raise OutputError(f"--out {target}: {free / 2**20:.0f} MiB free on its disk, this command needs about "
                          f"{required_bytes / 2**20:.0f} MiB; free some space or choose another --out")


def _make_parents(parent: Path, target: Path) -> None:
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise OutputError(f"--out {target}: {parent} is a file, not a folder; choose another --out") from None
    except OSError as err:
        raise OutputError(f"--out {target}: cannot create {parent} ({err.strerror}); choose another --out") from None


def _remove_abandoned_stages(parent: Path, name: str) -> None:
    """Staging folders of this destination left by processes that no longer exist (killed -9)."""
    prefix = f".{name}{_STAGE}"
    for entry in parent.glob(f"{prefix}*"):
        pid_text = entry.name[len(prefix):].split("-", 1)[0]
        if not pid_text.isdigit():
            continue
        try:
            os.kill(int(pid_text), 0)
        except ProcessLookupError:
            shutil.rmtree(entry, ignore_errors=True)
        except PermissionError:
            pass


def _exchange(a: Path, b: Path) -> bool:
    """Atomically swap two directories (Linux renameat2); False when the system cannot."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    renameat2.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    if renameat2(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE) == 0:
        return True
    code = ctypes.get_errno()
    if code in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP):
        return False
    raise OSError(code, os.strerror(code), str(b))


def _run_id(command: str, inputs: dict[str, Any], options: dict[str, Any]) -> str:
    text = json.dumps({"command": command, "ansmc": __version__, "inputs": inputs, "options": options},
                      sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _inputs(inputs: Mapping[str, str | Path | None]) -> dict[str, Any]:
    described: dict[str, Any] = {}
    for key, path in sorted(inputs.items()):
        if path is None:
            continue
        entry: dict[str, Any] = {"path": str(path)}
        if Path(path).is_file():
            entry["sha256"] = file_digest(path)
        described[key] = entry
    return described


def _write_mark(stage: Path, command: str, inputs: dict[str, Any], options: dict[str, Any],
                previous: dict[str, Any] | None, unlisted: dict[str, str]) -> None:
    """The mark of ``stage``; files carried over unlisted and unchanged stay unlisted (not ours)."""
    run = _run_id(command, inputs, options)
    old = previous["files"] if previous else {}
    files = {}
    for rel in _listing(stage)[0]:
        digest = file_digest(stage / rel)
        if unlisted.get(rel) == digest:
            continue
        kept = old.get(rel)
        same = isinstance(kept, dict) and kept.get("sha256") == digest and "run" in kept
        files[rel] = {"sha256": digest, "run": kept["run"] if same else run}
    runs = {run: {"command": command, "inputs": inputs, "options": options}}
    if previous:
        for rid, info in previous.get("runs", {}).items():
            if rid != run and any(f["run"] == rid for f in files.values()):
                runs[rid] = info
    mark = {"written_by": f"ansmc {__version__}", "command": command,
            "runs": {rid: info for rid, info in runs.items() if any(f["run"] == rid for f in files.values())},
            "files": files}
    (stage / MARK).write_text(json.dumps(mark, indent=2, sort_keys=True) + "\n", encoding="utf-8")


def _carry_over(target: Path, stage: Path, mark: dict[str, Any], command: str, keep: bool) -> dict[str, str]:
    """Copy into ``stage`` what this run does not replace: the files other commands wrote into the
    folder, nested output folders, files the mark does not list (``foreign="carry"``), and with
    ``keep`` this command's own earlier files. Returns the unlisted files with their hashes."""
    files, nested = _listing(target)
    own = set() if keep else _own(mark, command)
    unlisted = {}
    for rel in [f for f in files if f not in own]:
        (stage / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(target / rel, stage / rel, follow_symlinks=False)
        if rel not in mark["files"]:
            unlisted[rel] = file_digest(stage / rel)
    for rel in nested:
        shutil.copytree(target / rel, stage / rel, symlinks=True)
    return unlisted


@contextmanager
def _locked(parent: Path) -> Iterator[None]:
    fd = os.open(parent, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)


@contextmanager
def output_folder(target: str | Path, command: str, inputs: Mapping[str, str | Path | None] | None = None,
                  options: Mapping[str, Any] | None = None, keep: bool = False, foreign: str = "refuse",
                  required_bytes: int = 64 * 2**20) -> Iterator[Path]:
    """Stage a command's output and switch it in when the block finishes without an exception.

    Parameters
    ----------
    target : str or Path
        The destination folder.
    command : str
        The command writing it (``"generate"``, ``"sweep"``, ...), recorded in the mark.
    inputs : mapping of str to path, optional
        Input files (their path and SHA-256 go into the mark); None values are skipped.
    options : mapping, optional
        The options that shaped the output (JSON-serialisable), recorded in the mark.
    keep : bool
        Start from a copy of this command's previous files too (time stamps kept), for commands
        that update part of their folder (``codegen --real double``). By default the files this
        command wrote earlier are replaced; files of other commands and nested output folders
        (with their own mark) are always carried over.
    foreign : {"refuse", "carry"}
        What to do with files in a marked folder that its mark does not list: refuse the folder
        (default), or carry them over. ``derive`` and ``codegen`` carry them: their folders are
        committed, and a file another branch generated before marks existed is kept, not lost.
    required_bytes : int
        Free space needed on the destination's disk, checked before the work.

    Yields
    ------
    Path
        The staging folder to write into (``<stage>/<name>``; its parent is private to this run).

    Raises
    ------
    OutputError
        Before any work, when the destination is not ours, is a file, or is not writable,
        or its disk is too full; at the switch, when another process made it not ours meanwhile.
    """
    target = Path(target)
    check_destination(target, command, foreign)
    parent = target.absolute().parent
    _make_parents(parent, target)
    _check_space(parent, target, required_bytes)
    _remove_abandoned_stages(parent, target.name)
    described = _inputs(inputs or {})
    settings = dict(options or {})
    try:
        container = Path(tempfile.mkdtemp(prefix=f".{target.name}{_STAGE}{os.getpid()}-", dir=parent))
    except OSError as err:
        raise OutputError(f"--out {target}: cannot write in {parent} ({err.strerror}); choose another --out") from None
    stage = container / target.name
    try:
        previous = read_mark(target) if target.is_dir() else None
        stage.mkdir()
        unlisted = _carry_over(target, stage, previous, command, keep) if previous is not None else {}
        yield stage
        _write_mark(stage, command, described, settings, previous, unlisted)
        with deferred_signals(), _locked(parent):
            check_destination(target, command, foreign)
            if target.exists():
                if not _exchange(stage, target):
                    os.rename(target, container / ".previous")
                    os.rename(stage, target)
            else:
                os.rename(stage, target)
            shutil.rmtree(container, ignore_errors=True)
    finally:
        with deferred_signals():
            shutil.rmtree(container, ignore_errors=True)
