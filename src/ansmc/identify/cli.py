"""``ansmc identify``: excitation design, a logged MuJoCo robot, and identification from a log.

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
import sys
import time
from typing import Callable

from ansmc.geometry import Geometry
from ansmc.outputs import output_folder

__all__ = ["register_cli"]


def _say(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def _options(args: argparse.Namespace) -> dict[str, object]:
    return {k: v for k, v in sorted(vars(args).items())
            if k not in ("run", "command", "debug", "out", "robot_logger") and not callable(v)}


def _given(args: argparse.Namespace, **names: str) -> dict[str, object]:
    """The options the user gave, as keyword arguments (the dataclasses' defaults hold otherwise)."""
    return {field: getattr(args, flag) for field, flag in names.items() if getattr(args, flag) is not None}


def _run(args: argparse.Namespace) -> int:
    # The identification stack (SymPy, cvxpy, SciPy's filters) loads here, not at every CLI start-up.
    from ansmc.identify.design import DesignLimits, DesignOptions, design_excitation
    from ansmc.identify.log import FilterOptions, JointLog, read_log, write_log
    from ansmc.identify.report import identify, write_report
    from ansmc.sim.fourier import read_trajectory, write_trajectory

    geom = Geometry.table_i() if args.geometry is None else Geometry.from_toml(args.geometry)
    start = time.perf_counter()
    inputs = {"geometry": args.geometry, "log": args.log, "validate": args.validate, "trajectory": args.mujoco_log}
    if sum(x is not None and x is not False for x in (args.log, args.mujoco_log, args.design or None)) != 1:
        raise ValueError("ansmc identify: give exactly one of LOG, --design or --mujoco-log TRAJ")
    with output_folder(args.out, "identify", inputs, _options(args)) as stage:
        if args.design:
            limits = DesignLimits(**_given(args, speed="speed", torque="torque"))
            options = DesignOptions(**_given(args, period="period", harmonics="harmonics", restarts="restarts",
                                             seed="seed"))
            _say(f"designing an excitation for {geom.name}: {options.harmonics} harmonics of {options.period:g} s, "
                 f"{options.restarts} starts of Powell's method ...")
            design = design_excitation(geom, limits, options,
                                       progress=lambda line: _say(f"  {line} ({time.perf_counter() - start:.0f} s)"))
            written = [write_trajectory(design.trajectory, stage / "excitation.toml", design.summary())]
            m = design.metrics
            print(f"condition number {m['condition_number']:.4g}; |sin theta_p| >= {m['serial_min']:.3g}, "
                  f"parallel measure >= {m['parallel_min']:.3g}, |dtheta| <= {m['speed_max']:.3g} rad/s, "
                  f"|tau| <= {m['torque_max']:.3g} N m")
        elif args.mujoco_log:
            traj = read_trajectory(args.mujoco_log)
            _say(f"logging the MuJoCo robot {geom.name} along {args.mujoco_log} ...")
            columns, closure = args.robot_logger(geom, traj, _given(args, duration="duration", noise="noise",
                                                                    seed="seed"),
                                                 lambda f: _say(f"  {100 * f:.0f} % ({time.perf_counter() - start:.0f} s)"))
            written = [write_log(JointLog(columns["t"], columns["theta_a"], columns["tau"]), stage / "log.csv")]
            print(f"{columns['t'].size} samples; loop closure <= {closure:.2g} m")
        else:
            log = read_log(args.log)
            held_out = read_log(args.validate) if args.validate else None
            ident = identify(geom, log, held_out, FilterOptions(**_given(args, cutoff="cutoff")),
                             progress=lambda line: _say(f"  {line} ({time.perf_counter() - start:.1f} s)"))
            written = write_report(ident, stage)
            print((stage / "identification.md").read_text())
    _say(f"wrote {', '.join(p.name for p in written)} to {args.out}/ in {time.perf_counter() - start:.1f} s")
    return 0


def register_cli(subparsers: argparse._SubParsersAction,
                 robot_logger: Callable[..., tuple[dict, float]]) -> argparse.ArgumentParser:
    """Add the ``identify`` subcommand to an ``argparse`` subparsers object.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
    robot_logger : callable
        ``(geom, trajectory, options: dict, progress) -> (log columns, max loop closure m)``: the
        logged robot of ``--mujoco-log`` (the CLI passes the MuJoCo one; identification does not
        depend on the simulator that wrote its data).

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
    p.set_defaults(run=_run, robot_logger=robot_logger)
    return p
