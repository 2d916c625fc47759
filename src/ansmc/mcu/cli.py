"""``ansmc mcu``: build and run the firmware on emulated targets, compare, report."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path

from ansmc.controllers import gains_tables, names
from ansmc.geometry import Geometry
from ansmc.mcu.files import firmware_dir
from ansmc.mcu.report import report_markdown
from ansmc.mcu.run import run
from ansmc.mcu.sources import write_firmware_sources
from ansmc.mcu.targets import PRECISIONS, TARGETS, MissingToolError
from ansmc.readme import replace_section
from ansmc.sim.fourier import read_trajectory

__all__ = ["register_cli", "main"]


def _robot(args: argparse.Namespace) -> tuple[Geometry | None, Path | None]:
    """The robot of ``--geometry FILE`` or ``--robot DIR`` (an ``ansmc generate`` output folder),
    and its generated C when the folder holds every precision asked for."""
    if args.geometry and args.robot:
        raise ValueError("give --geometry FILE or --robot DIR, not both")
    if args.geometry:
        return Geometry.from_toml(args.geometry), None
    if not args.robot:
        return None, None
    folder = Path(args.robot)
    tomls = sorted(folder.glob("derivation/*/geometry.toml"))
    if len(tomls) != 1:
        raise ValueError(f"{folder}: expected one derivation/<name>/geometry.toml, found {len(tomls)}; give an "
                         "`ansmc generate` output folder or --geometry FILE")
    geom = Geometry.from_toml(tomls[0])
    c = folder / "generated" / geom.name
    complete = all((c / real).is_dir() for real in args.precision or PRECISIONS)
    return geom, c if complete else None


def _run_cli(args: argparse.Namespace) -> int:
    try:
        geom, generated = _robot(args)
        trajectory = read_trajectory(args.trajectory) if args.trajectory else None
        gains = gains_tables(args.geometry) if args.geometry else None     # the robot file's [gains] tables
        if args.write_sources:
            for path in write_firmware_sources(args.work or firmware_dir(), geom, trajectory, gains):
                print(f"wrote {path}")
            return 0
        result = run(args.target, args.controller, args.precision, steps=args.steps, fk_steps=args.fk_steps,
                     jobs=args.jobs, work=args.work, geometry=geom, generated=generated, trajectory=trajectory,
                     gains=gains)
    except MissingToolError as err:
        print(f"ansmc mcu: {err}", file=sys.stderr)
        return 2
    except (ValueError, OSError) as err:
        print(f"ansmc mcu: {err}", file=sys.stderr)
        return 2
    text = report_markdown(result)
    if args.report:
        Path(args.report).parent.mkdir(parents=True, exist_ok=True)
        Path(args.report).write_text(text, encoding="utf-8")
    if args.readme:
        replace_section(args.readme, "mcu", text)
    print(json.dumps(result.as_dict(), indent=2) if args.json else text, end="\n" if args.json else "")
    if not result.passed:
        print("ansmc mcu: FAILED (see the report's acceptance section)", file=sys.stderr)
    return 0 if result.passed else 1


def register_cli(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add the ``mcu`` subcommand to an ``argparse`` subparsers object.

    ``ansmc mcu [--target NAME ...] [--controller NAME ...] [--precision P ...] [--geometry FILE |
    --robot DIR] [--json] [--steps N] [--fk-steps N] [--jobs N] [--report FILE] [--readme FILE]
    [--work DIR] [--write-sources]``: build and run the firmware on QEMU and the host, compare,
    print the cost report (Markdown, or JSON with ``--json``). Exit status 0 when every check
    passes, 1 when one fails, 2 when a tool is missing (the message names the Debian packages)
    or an argument is bad.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        From ``parser.add_subparsers()``.

    Returns
    -------
    argparse.ArgumentParser
        The ``mcu`` parser (its namespace's ``run(args)`` does the work).

    Examples
    --------
    >>> import argparse
    >>> from ansmc.mcu import register_cli
    >>> parser = argparse.ArgumentParser(prog="ansmc")
    >>> _ = register_cli(parser.add_subparsers(dest="command"))
    >>> args = parser.parse_args(["mcu", "--target", "m7", "--steps", "500", "--json"])
    >>> args.target, args.steps, args.json
    (['m7'], 500, True)
    """
    p = subparsers.add_parser(
        "mcu", help="run the control loop on emulated microcontrollers (Cortex-M0 to M55, RISC-V) and report costs",
        description="Build the firmware for QEMU targets and the host, run the paper scenario's first seconds "
                    "through the firmware control loop, compare target and host, report instructions, flash, "
                    "RAM, stack per target, controller and precision.")
    p.add_argument("--target", action="append", metavar="NAME",
                   help=f"target ({', '.join(TARGETS)}, a QEMU machine name, or 'all'); repeat or comma-separate "
                        "for several (default m4f)")
    p.add_argument("--controller", action="append", choices=names(),
                   help="controller (repeatable; default every registered one)")
    p.add_argument("--precision", action="append", choices=PRECISIONS, help="precision (repeatable; default both)")
    p.add_argument("--geometry", metavar="FILE", help="the robot: a geometry TOML file (default the paper's Table I)")
    p.add_argument("--robot", metavar="DIR", help="the robot: an `ansmc generate` output folder")
    p.add_argument("--trajectory", metavar="FILE",
                   help="the reference: a trajectory file (ansmc identify --design; default the paper's circle)")
    p.add_argument("--json", action="store_true", help="print JSON instead of Markdown")
    p.add_argument("--steps", type=int, default=2000, help="samples per run at 1 kHz (default 2000 = 2 s)")
    p.add_argument("--fk-steps", type=int, default=1, help="Newton FK steps per sample (default 1)")
    p.add_argument("--jobs", type=int, default=None, help="parallel make jobs (default: CPU count)")
    p.add_argument("--report", metavar="FILE", help="also write the Markdown report to FILE")
    p.add_argument("--readme", metavar="FILE", help="also replace the mcu section of FILE (docs/firmware.md)")
    p.add_argument("--work", metavar="DIR", default=None,
                   help="folder to build in (default: firmware/ of a checkout for the paper's robot, else "
                        "~/.cache/ansmc/mcu/<robot>)")
    p.add_argument("--write-sources", action="store_true",
                   help="only (re)write gen/ (reference, plant, scenario constants) and exit")
    p.set_defaults(run=_run_cli)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m ansmc.mcu [options]``: the ``ansmc mcu`` subcommand on its own.

    Examples
    --------
    Bad input is one line on stderr and exit status 2, before anything is built:

    >>> import contextlib
    >>> import sys
    >>> from ansmc.mcu import main
    >>> with contextlib.redirect_stderr(sys.stdout):
    ...     main(["--target", "m5"])
    ansmc mcu: unknown target 'm5': one of m0, m3, m4f, m7, m33, m55, rv32imafc (or their QEMU machines microbit, mps2-an385, mps2-an386, mps2-an500, mps2-an505, mps3-an547, virt), or 'all'
    2
    """
    parser = argparse.ArgumentParser(prog="python -m ansmc.mcu")
    register_cli(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(["mcu", *(sys.argv[1:] if argv is None else argv)])
    return int(args.run(args))
