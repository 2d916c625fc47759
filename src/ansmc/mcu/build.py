"""Building and running the firmware with ``make``: one target at a time, the host alongside."""

from __future__ import annotations

import subprocess
from collections.abc import Sequence
from pathlib import Path

from ansmc.mcu.logs import parse_size
from ansmc.mcu.targets import Target
from ansmc.runtime import cache_dir

__all__ = ["make", "image_size"]


def make(folder: Path, target: Target, goals: Sequence[str], steps: int, fk_steps: int, jobs: int,
         generated: Path | None = None) -> None:
    """``make -C folder TARGET=<target> ...``: build (and with goal ``run``, run) everything.

    newlib's libm is compiled once per compiler and flags into ``<cache>/newlib``
    (:func:`ansmc.runtime.cache_dir`), and the objects of the robot's generated C and of the
    plant once per compiler, flags and source into ``<cache>/objects``, which every work folder
    shares (the Makefile's ``LIBM_CACHE`` and ``OBJ_CACHE``).

    Parameters
    ----------
    folder : Path
        The firmware (work) folder.
    target : Target
    goals : sequence of str
        Make goals (``all``, ``run``).
    steps, fk_steps : int
        Samples per harness run; Newton FK steps per sample.
    jobs : int
        Parallel make jobs.
    generated : Path, optional
        The robot's generated C (``<name>/`` with ``float/`` and ``double/``); default the
        Makefile's (``../generated/table_i``).

    Raises
    ------
    RuntimeError
        If make fails; the message holds the last 30 lines of its output.
    """
    cmd = ["make", "-C", str(folder), f"-j{jobs}", f"TARGET={target.name}", f"STEPS={steps}", f"FK_STEPS={fk_steps}",
           f"LIBM_CACHE={cache_dir() / 'newlib'}", f"OBJ_CACHE={cache_dir() / 'objects'}"]
    if generated is not None:
        cmd.append(f"GEN={Path(generated).resolve()}")
    proc = subprocess.run([*cmd, *goals], capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        tail = "\n".join((proc.stdout + proc.stderr).splitlines()[-30:])
        raise RuntimeError(f"{' '.join(cmd)} failed (exit {proc.returncode}):\n{tail}")


def image_size(target: Target, elf: Path) -> dict[str, int]:
    """``text``, ``data``, ``bss`` of an image (bytes), by the target's ``size``."""
    out = subprocess.run([target.size, str(elf)], capture_output=True, text=True, check=True).stdout
    return parse_size(out)
