"""``ansmc codegen``: write the C code of a geometry (wired into :mod:`ansmc.cli`)."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from ansmc.codegen import PRECISIONS
from ansmc.controllers import controller_of, gains_from_toml, gains_tables
from ansmc.geometry import Geometry
from ansmc.outputs import output_folder

from .files import generate

__all__ = ["register_cli"]


def _gains(args: argparse.Namespace) -> dict[str, object]:
    """The geometry file's ``[gains.<controller>]`` tables, then each ``--gains`` file (its controller's)."""
    gains: dict[str, object] = {} if args.geometry is None else gains_tables(args.geometry)
    for path in args.gains:
        g = gains_from_toml(path)
        gains[controller_of(g)] = g
    return gains


def _run(args: argparse.Namespace) -> int:
    geom = Geometry.table_i() if args.geometry is None else Geometry.from_toml(args.geometry)
    gains = _gains(args)
    reals = PRECISIONS if args.real == "both" else (args.real,)
    start = time.perf_counter()
    root = Path(args.out) / geom.name
    # keep: a --real double run leaves the float sources of an earlier run in place
    inputs = {"geometry": args.geometry, **{f"gains {i + 1}": path for i, path in enumerate(args.gains)}}
    with output_folder(root, "codegen", inputs, keep=True, foreign="carry") as stage:
        for real in reals:
            folder = generate(geom, stage.parent, real, gains=gains)
            print(f"wrote {root / real}/: {' '.join(sorted(p.name for p in folder.iterdir()))}")
    shared = sorted(p.name for p in root.iterdir() if p.is_file())
    print(f"wrote {root}/: {' '.join(shared)}")
    print(f"generated {geom.name} ({', '.join(reals)}) in {time.perf_counter() - start:.2f} s", file=sys.stderr)
    return 0


def register_cli(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add the ``codegen`` subcommand to an ``argparse`` subparsers object.

    ``ansmc codegen [--geometry FILE] [--real double|float|both] [--out DIR] [--gains FILE ...]``;
    the parsed namespace's ``run(args)`` generates and returns the exit status 0.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        From ``parser.add_subparsers()``.

    Returns
    -------
    argparse.ArgumentParser
        The ``codegen`` parser.

    Examples
    --------
    >>> import argparse
    >>> from ansmc.export import register_cli
    >>> parser = argparse.ArgumentParser(prog="ansmc")
    >>> codegen = register_cli(parser.add_subparsers())
    >>> args = parser.parse_args(["codegen", "--real", "float", "--out", "build"])
    >>> args.real, args.out, args.geometry, callable(args.run)
    ('float', 'build', None, True)
    """
    p = subparsers.add_parser("codegen", help="generate the C code of the model and controllers",
                              description="Write generated/<name>/{double,float}/ C sources, headers, "
                                          "README.md, Makefile and CMakeLists.txt.")
    p.add_argument("--geometry", metavar="FILE", help="geometry TOML file (default: the paper's Table I robot)")
    p.add_argument("--real", choices=[*PRECISIONS, "both"], default="both",
                   help="precision of casadi_real (default: both)")
    p.add_argument("--out", default="generated", metavar="DIR", help="parent folder (default: generated)")
    p.add_argument("--gains", action="append", default=[], metavar="FILE",
                   help="a controller's gains TOML (controller = NAME and its fields; repeatable), compiled "
                        "into its C and its closed loop and listed in their headers; over the geometry "
                        "file's [gains.<controller>] tables; the other controllers keep their defaults")
    p.set_defaults(run=_run)
    return p
