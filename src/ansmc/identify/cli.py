"""``ansmc identify``'s options: excitation design, a logged MuJoCo robot, and identification from a log.

Three uses, one output folder each (``--out``, default ``identification``):

* ``ansmc identify --design [--geometry G]`` writes ``excitation.toml``, a trajectory
  file (:mod:`ansmc.sim.fourier`) that ``ansmc simulate --trajectory`` follows;
* ``ansmc identify --mujoco-log TRAJ [--geometry G]`` runs the MuJoCo robot along it
  and writes ``log.csv`` (:mod:`ansmc.interop.mujoco_log`);
* ``ansmc identify LOG [--geometry G] [--validate LOG2]`` identifies and writes the
  robot file ``identified.toml``, ``identification.md`` / ``.json``, ``validation.png``.
"""

from __future__ import annotations

import argparse
from typing import Callable

__all__ = ["register_cli"]


def register_cli(subparsers: argparse._SubParsersAction, run: Callable[[argparse.Namespace], int]) -> argparse.ArgumentParser:
    """Add the ``identify`` subcommand to an ``argparse`` subparsers object.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
    run : callable
        The handler (:mod:`ansmc.cli`'s, which loads the identification stack, and the MuJoCo
        robot for ``--mujoco-log``, only when the command runs).

    Returns
    -------
    argparse.ArgumentParser
        The ``identify`` parser (its namespace's ``run(args)`` returns the exit status).
    """
    p = subparsers.add_parser("identify", help="identify the robot's dynamic parameters from a log "
                                                "(or design the excitation, or log the MuJoCo robot)",
                              description=__doc__.split("\n\n", 1)[1] if __doc__ else None,
                              formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("log", nargs="?", metavar="LOG", help="log file (.csv or .parquet; columns in docs/identification.md)")
    p.add_argument("--geometry", metavar="FILE", help="nominal geometry TOML (default: Table I)")
    p.add_argument("--out", default="identification", metavar="DIR", help="output folder (default: identification)")
    p.add_argument("--design", action="store_true", help="design an excitation trajectory instead")
    p.add_argument("--mujoco-log", metavar="TRAJ", help="log the MuJoCo robot along a trajectory file instead")
    p.add_argument("--validate", metavar="LOG2", help="held-out log (default: the last quarter of LOG)")
    p.add_argument("--cutoff", type=float, help="filter cutoff, Hz (default 10)")
    p.add_argument("--period", type=float, help="design: base period, s (default 8)")
    p.add_argument("--harmonics", type=int, help="design: harmonics (default 5)")
    p.add_argument("--restarts", type=int, help="design: random starts (default 2)")
    p.add_argument("--speed", type=float, help="design: joint speed limit, rad/s (default 2)")
    p.add_argument("--torque", type=float, help="design: nominal torque limit, N m (default 6)")
    p.add_argument("--duration", type=float, help="MuJoCo log: duration, s (default 24)")
    p.add_argument("--noise", type=float, help="MuJoCo log: torque noise, fraction of the RMS torque (default 0.01)")
    p.add_argument("--seed", type=int, help="design and MuJoCo log: random seed (default 0)")
    p.set_defaults(run=run)
    return p
