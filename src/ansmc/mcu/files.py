"""Where the firmware sources are, and the folder a build runs in.

In a source checkout the firmware is ``firmware/`` next to ``src/``; in an installed package
it is package data, ``ansmc/_firmware`` (a link to ``firmware/`` in the checkout, whose files
the wheel copies). A build of the paper's robot in a writable checkout runs in place, as
``make -C firmware`` does; any other build (another robot, an installed package) runs in a
work folder that holds a copy of the sources (the Makefile, ``src/``, ``include/``,
``port/``), the robot's generated C, its rendered ``gen/`` and its ``build/``.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

from ansmc.runtime import cache_dir

__all__ = ["firmware_dir", "SOURCE_PARTS", "work_folder"]

#: What a build needs of the firmware folder (``gen/`` is rendered per robot, ``build/`` made).
SOURCE_PARTS: tuple[str, ...] = ("Makefile", "src", "include", "port")
#: Marks a work folder as written by ``ansmc mcu`` (its copies may be replaced).
_MARKER = ".ansmc-mcu-work"


def firmware_dir() -> Path:
    """The firmware sources: ``ansmc/_firmware`` (the checkout's ``firmware/`` through a link).

    Examples
    --------
    >>> from ansmc.mcu import firmware_dir
    >>> folder = firmware_dir()
    >>> (folder / "Makefile").is_file(), {"gen", "include", "port", "src"} <= {p.name for p in folder.iterdir()}
    (True, True)
    """
    return (Path(__file__).resolve().parents[1] / "_firmware").resolve()


def _writable(folder: Path) -> bool:
    return os.access(folder, os.W_OK) and os.access(folder / "gen", os.W_OK)


def work_folder(work: str | Path | None, in_place: bool, robot: str = "table_i") -> Path:
    """The folder the build runs in.

    Parameters
    ----------
    work : str or Path, optional
        A work folder (created; the sources are copied into it). Default: the firmware
        folder itself when ``in_place`` and it is writable, else
        ``<cache>/mcu/<robot>``, the project's cache (:func:`ansmc.runtime.cache_dir`:
        ``$ANSMC_CACHE``, else ``~/.cache/ansmc``).
    in_place : bool
        The build is the one the firmware folder's ``gen/`` holds (the paper's robot).
    robot : str
        A name for the robot unique to its geometry (one work folder per robot, so that no
        build reuses another robot's objects).

    Raises
    ------
    FileExistsError
        If ``work`` is a non-empty folder that ``ansmc mcu`` did not create.

    Examples
    --------
    >>> from pathlib import Path
    >>> from ansmc.mcu import work_folder
    >>> work_folder("build", in_place=False).as_posix()
    'build'
    >>> _ = Path("mine").mkdir(), Path("mine/notes.txt").write_text("keep")
    >>> work_folder("mine", in_place=False)
    Traceback (most recent call last):
    ...
    FileExistsError: mine: not empty and not an ansmc mcu work folder; give an empty or new folder (--work DIR)
    """
    source = firmware_dir()
    if work is None and in_place and _writable(source):
        return source
    if work is None:
        work = cache_dir() / "mcu" / robot
    folder = Path(work)
    if folder.resolve() == source:
        return source
    if folder.exists() and any(folder.iterdir()) and not (folder / _MARKER).exists():
        raise FileExistsError(f"{folder}: not empty and not an ansmc mcu work folder; give an empty or new "
                              "folder (--work DIR)")
    folder.mkdir(parents=True, exist_ok=True)
    (folder / _MARKER).write_text("written by ansmc mcu: firmware sources, gen/, build/\n", encoding="utf-8")
    for part in SOURCE_PARTS:
        src, dst = source / part, folder / part
        if src.is_dir():
            shutil.copytree(src, dst, dirs_exist_ok=True)
        else:
            shutil.copy2(src, dst)
    return folder
