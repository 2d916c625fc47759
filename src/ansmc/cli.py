"""Command-line interface: ``ansmc <command> [options]`` (or ``python -m ansmc``)."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Sequence

from ansmc.geometry import Geometry, GeometryError

__all__ = ["main"]


def _geometry(path: str | None) -> Geometry:
    return Geometry.table_i() if path is None else Geometry.from_toml(path)


def _say(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def _cmd_derive(args: argparse.Namespace) -> int:
    from ansmc.derive.record import write_record

    geom = _geometry(args.geometry)
    start = time.perf_counter()
    _say(f"deriving {geom.name} (SymPy derivation, skew-symmetry proof, CasADi functions) ...")
    folder = write_record(geom, args.out)
    _say(f"wrote {folder}/ in {time.perf_counter() - start:.1f} s")
    return 0


def _cmd_verify(args: argparse.Namespace) -> int:
    from ansmc.verify import run_checks

    geom = _geometry(args.geometry)
    start = time.perf_counter()
    _say(f"verifying {geom.name} on {args.states} random workspace states ...")
    checks = run_checks(geom, n_states=args.states, seed=args.seed)
    if args.json:
        print(json.dumps({"geometry": geom.name, "checks": [c.as_dict() for c in checks]}, indent=2))
    else:
        width = max(len(c.name) for c in checks)
        for c in checks:
            print(f"{'PASS' if c.passed else 'FAIL'}  {c.name:<{width}}  {c.value:9.2e}  "
                  f"(≤ {c.threshold:g})  {c.detail}")
    failed = [c.name for c in checks if not c.passed]
    _say(f"{len(checks) - len(failed)}/{len(checks)} checks passed in {time.perf_counter() - start:.1f} s"
         + (f"; failed: {', '.join(failed)}" if failed else ""))
    return 1 if failed else 0


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="ansmc", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("derive", help="derive the model and write derivation/<name>/")
    p.add_argument("--geometry", metavar="FILE", help="geometry TOML file (default: the paper's Table I robot)")
    p.add_argument("--out", default="derivation", metavar="DIR", help="parent folder (default: derivation)")
    p.set_defaults(run=_cmd_derive)

    p = sub.add_parser("verify", help="check the model: skew-symmetry, SPD, two derivations, KKT, energy, FK")
    p.add_argument("--geometry", metavar="FILE", help="geometry TOML file (default: Table I)")
    p.add_argument("--states", type=_positive_int, default=1000, metavar="N", help="random states (default 1000)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--json", action="store_true", help="print the figures as JSON")
    p.set_defaults(run=_cmd_verify)
    return parser


def _positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text}")
    return value


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit status."""
    args = _parser().parse_args(argv)
    try:
        return args.run(args)
    except GeometryError as err:
        _say(f"ansmc {args.command}: error: {err}")
        return 2
