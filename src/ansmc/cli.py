"""Command-line interface: ``ansmc <command> [options]`` (or ``python -m ansmc``).

``ansmc --controller-file FILE.py <command> ...`` registers the controllers a plugin file
defines (``CONTROLLERS``, a tuple of :class:`ansmc.controllers.ControllerType`) before the
command runs, so ``simulate``, ``reproduce``, ``codegen``, ``sweep``... treat them as their
own; the option may be repeated. Installed distributions can register controllers with
the entry-point group ``ansmc.controllers`` instead (:mod:`ansmc.controllers.registry`).
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
import traceback
from contextlib import ExitStack
from functools import partial
from pathlib import Path
from typing import Sequence

from ansmc.analysis.figure_server import StartFigures, draw_here, figure_server
from ansmc.controllers import (SigmaGains, controllers, default_gains, gains_from_toml, get, load_file, names,
                               with_overrides)
from ansmc.errors import (CompilationError, CompilerNotFoundError, GeometryError, MissingToolError,
                          NonFiniteOutputError)
from ansmc.export import register_cli as register_codegen_cli
from ansmc.geometry import Geometry
from ansmc.identify.cli import register_cli as register_identify_cli
from ansmc.interrupts import Interrupted, SweepInterrupted, acknowledge
from ansmc.interrupts import install as install_interrupts
from ansmc.mcu import register_cli as register_mcu_cli
from ansmc.outputs import OutputError, json_text, output_folder, write_json
from ansmc.readme import check_sections
from ansmc.runtime import find_compiler
from ansmc.sim.closed_loop import BACKENDS as SIM_BACKENDS
from ansmc.sim.closed_loop import progress_bar, simulate
from ansmc.sim.integrators import TABLEAUS
from ansmc.sim.plant import PlantOptions
from ansmc.sim.scenario import MODES, Scenario
from ansmc.sim.fourier import read_trajectory
from ansmc.sim.trajectory import Circle, trajectory_from_toml
from ansmc.sweep.params import PRESETS as SWEEP_PRESETS
from ansmc.version import __version__

__all__ = ["main"]

#: The runs of the certificate check: the paper's proposed controller, its certified variant, and
#: (not with --small) the variant with other leakage rates sigma_K = sigma_W, 1e-5 to 1e-2 /s.
CERTIFIED = (("ansmc_itsm", None), ("ansmc_sigma", None))
SIGMAS = (1e-5, 1e-3, 1e-2)

# The commands import their modules when they run (derive, verify, analysis, sweep, pipeline,
# bench, readme): start-up time only, for SymPy, matplotlib, pyarrow and Dask. Nothing imports
# this module, so none of these imports dodges a cycle (the layers contract in pyproject.toml).


def _geometry(path: str | None) -> Geometry:
    """The geometry of ``--geometry`` (default Table I); the whole file is checked, its
    ``[trajectory]`` too, though only ``generate`` follows it."""
    if path is None:
        return Geometry.table_i()
    geom = Geometry.from_toml(path)
    trajectory_from_toml(path)
    return geom


def _say(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def _options(args: argparse.Namespace) -> dict[str, object]:
    """The parsed options that shape a command's output, for its folder's mark."""
    return {k: v for k, v in sorted(vars(args).items())
            if k not in ("run", "command", "debug", "out", "readme") and not callable(v)}


def _cmd_derive(args: argparse.Namespace) -> int:
    from ansmc.record import write_memo, write_record

    geom = _geometry(args.geometry)
    start = time.perf_counter()
    if args.write_memo:
        _say("running every SymPy step of the derivation (no stored results) ...")
        path = write_memo()
        _say(f"wrote {path} in {time.perf_counter() - start:.1f} s")
    folder = Path(args.out) / geom.name
    with output_folder(folder, "derive", {"geometry": args.geometry}, foreign="carry") as stage:
        _say(f"deriving {geom.name} (SymPy derivation, skew-symmetry proof, CasADi functions) ...")
        write_record(geom, stage.parent)
    _say(f"wrote {folder}/ in {time.perf_counter() - start:.1f} s")
    return 0


def _cmd_verify(args: argparse.Namespace) -> int:
    from ansmc.verify import run_checks

    geom = _geometry(args.geometry)
    start = time.perf_counter()
    _say(f"verifying {geom.name} on {args.states} random workspace states ...")
    checks = run_checks(geom, n_states=args.states, seed=args.seed)
    if args.json:
        print(json_text({"geometry": geom.name, "checks": [c.as_dict() for c in checks]}), end="")
    else:
        width = max(len(c.name) for c in checks)
        for c in checks:
            print(f"{'PASS' if c.passed else 'FAIL'}  {c.name:<{width}}  {c.value:9.2e}  "
                  f"(≤ {c.threshold:g})  {c.detail}")
    failed = [c.name for c in checks if not c.passed]
    _say(f"{len(checks) - len(failed)}/{len(checks)} checks passed in {time.perf_counter() - start:.1f} s"
         + (f"; failed: {', '.join(failed)}" if failed else ""))
    return 1 if failed else 0


def _on_off(text: str) -> bool:
    if text not in ("on", "off"):
        raise argparse.ArgumentTypeError(f"expected on or off, got {text!r}")
    return text == "on"


def _add_scenario_options(p: argparse.ArgumentParser, full: bool) -> None:
    p.add_argument("--geometry", metavar="FILE", help="geometry TOML file (default: Table I)")
    p.add_argument("--mode", choices=MODES, default="continuous",
                   help="controller evaluated in every stage (continuous, the paper's) or held per sample")
    p.add_argument("--out", default="results", metavar="DIR", help="output folder (default: results)")
    p.add_argument("--backend", choices=("auto", *SIM_BACKENDS), default="auto",
                   help="run the closed loop in generated, compiled C or in CasADi's VM (default auto: C where a "
                        "C compiler is found, else CasADi)")
    p.add_argument("--plant", choices=("model", "mujoco"), default="model",
                   help="the rigid model integrated by ode5 (default), or MuJoCo driven by the compiled "
                        "controllers (sampled mode; needs the mujoco package)")
    if not full:
        return
    p.add_argument("--controller", choices=names(unlisted=True), default="ansmc_itsm",
                   help="a registered controller (default ansmc_itsm; plugins: ansmc --controller-file FILE.py)")
    p.add_argument("--duration", type=float, default=20.0, help="s (default 20)")
    p.add_argument("--h", type=float, default=1e-3, help="fixed step, s (default 1e-3)")
    p.add_argument("--integrator", choices=tuple(TABLEAUS), default="ode5")
    p.add_argument("--friction", type=_on_off, default=True, metavar="on|off")
    p.add_argument("--friction-scale", type=float, default=1.0)
    p.add_argument("--disturbance", type=_on_off, default=True, metavar="on|off")
    p.add_argument("--disturbance-scale", type=float, default=1.0)
    p.add_argument("--disturbance-onset", type=float, default=8.0, help="s (default 8)")
    p.add_argument("--model-error", type=float, default=0.1, help="delta: M_hat = (1 - delta) M (default 0.1)")
    p.add_argument("--radius", type=float, default=0.03, help="reference circle radius, m (default 0.03)")
    p.add_argument("--trajectory", metavar="FILE",
                   help="follow a trajectory file (ansmc identify --design) instead of the circle")
    p.add_argument("--gains", metavar="FILE", help="controller gains TOML (default: Table II)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override a gain, e.g. --set c=12 --set H=5,5,6 --set rbf.Phi=800")
    p.add_argument("--Phi", help="network learning rate Φ (shortcut for --set rbf.Phi=...)")
    p.add_argument("--K0", help="initial adaptive gain K̂(0) (shortcut for --set adapt.K0=...)")
    p.add_argument("--W0", help="initial weight scale, Ŵ(0) = W0·eye(7, 3) (shortcut for --set rbf.W0=...)")
    p.add_argument("--eps", help="ε of the ITSM regularisation (shortcut for --set eps=...)")
    p.add_argument("--lyapunov", action="store_true",
                   help="also monitor V(t) and dV/dt along the run: lyapunov.json and figures")


def _scenario(args: argparse.Namespace) -> Scenario:
    if not hasattr(args, "controller"):
        return Scenario(mode=args.mode)
    gains = gains_from_toml(args.gains) if args.gains else default_gains(args.controller)
    if args.gains and not isinstance(gains, type(default_gains(args.controller))):
        raise ValueError(f"{args.gains} holds gains of another controller than {args.controller!r}")
    overrides = dict(_key_value(item) for item in args.set)
    for flag, key in (("Phi", "rbf.Phi"), ("K0", "adapt.K0"), ("W0", "rbf.W0"), ("eps", "eps")):
        if getattr(args, flag) is not None:
            overrides[key] = getattr(args, flag)
    plant = PlantOptions(model_error=args.model_error, friction=args.friction,
                         friction_scale=args.friction_scale, disturbance=args.disturbance,
                         disturbance_scale=args.disturbance_scale, disturbance_onset=args.disturbance_onset)
    return Scenario(controller=args.controller, gains=with_overrides(gains, overrides), plant=plant,
                    trajectory=read_trajectory(args.trajectory) if args.trajectory else Circle(radius=args.radius), duration=args.duration, h=args.h,
                    mode=args.mode, integrator=args.integrator)


def _key_value(item: str) -> tuple[str, str]:
    key, sep, value = item.partition("=")
    if not sep or not key:
        raise ValueError(f"--set expects KEY=VALUE, got {item!r}")
    return key.strip(), value.strip()


def _backend(choice: str) -> str:
    """``auto``: the compiled C where a C compiler is found, else CasADi's VM with a one-line note."""
    if choice != "auto":
        return choice
    try:
        find_compiler()
        return "c"
    except CompilerNotFoundError as err:
        _say(f"note: running the closed loop in CasADi's VM (slower than compiled C): {err}")
        return "casadi"


def _write_run(results: dict, table: dict, markdown: str, geom: Geometry, out: Path, lyapunov: bool,
               start_figures: StartFigures) -> list[Path]:
    """table3.json and table3.md (``table``, :func:`ansmc.analysis.table3.table3` of ``results``, and
    its ``markdown``), (with ``lyapunov``) lyapunov.json, and the figures (Figs. 5-10 and the Lyapunov
    figures, in one pool: :mod:`ansmc.analysis.figure_server`), drawn while the other files are written."""
    reports = {}
    if lyapunov:
        from ansmc.analysis.lyapunov import lyapunov_data, lyapunov_monitor, monitored

        reports = {n: lyapunov_monitor(geom, r) for n, r in results.items() if monitored(n)}
    figures_written = start_figures(results, reports, geom, out)
    written = [write_json(out / "table3.json", table), out / "table3.md"]
    written[1].write_text(markdown)
    if reports:
        written.append(write_json(out / "lyapunov.json", lyapunov_data(reports)))
    figures = figures_written()
    n_figures = len(figures) - len(reports)
    return written[:2] + figures[:n_figures] + written[2:] + figures[n_figures:]


def _compare_with_model_plant(geom: Geometry, scenario: Scenario, mujoco: dict, out: Path) -> list[Path]:
    """Run the model plant on the same scenario; write mujoco.json and mujoco_vs_model.md."""
    from ansmc.analysis.metrics import summary
    from ansmc.analysis.table3 import run_controllers

    model = run_controllers(geom, scenario, tuple(mujoco), simulate_fn=partial(simulate, backend="c"))
    rows = ["| controller | E on MuJoCo (rad) | E on the model plant (rad) | MuJoCo / model | max loop closure (m) |",
            "|---|---|---|---|---|"]
    data = {}
    for name, r in mujoco.items():
        e_mj, e_model = summary(r)["E"], summary(model[name])["E"]
        closure = float(r.mujoco.loop_closure.max())
        data[name] = {"E_mujoco": e_mj, "E_model": e_model, "loop_closure_max_m": closure}
        rows.append(f"| {get(name).title} | " + ", ".join(f"{v:.4g}" for v in e_mj) + " | "
                    + ", ".join(f"{v:.4g}" for v in e_model) + " | "
                    + ", ".join(f"{a / b:.4f}" for a, b in zip(e_mj, e_model)) + f" | {closure:.2g} |")
    write_json(out / "mujoco.json", data)
    (out / "mujoco_vs_model.md").write_text(f"### Table III on MuJoCo beside the model plant ({scenario.mode} mode)\n\n"
                                            + "\n".join(rows) + "\n")
    return [out / "mujoco.json", out / "mujoco_vs_model.md"]


def _cmd_run(args: argparse.Namespace) -> int:
    from ansmc.analysis.table3 import compile_ahead, controller_scenarios, run_controllers, table3, table3_markdown

    from ansmc.analysis.metrics import check_window

    geom = _geometry(args.geometry)
    scenario = _scenario(args)
    chosen = (scenario.controller,) if args.command == "simulate" else names()
    check_window(scenario.duration, scenario.h)
    scenario.check_memory(runs=len(chosen) * (2 if args.plant == "mujoco" else 1))
    start = time.perf_counter()
    if args.plant == "mujoco":
        if scenario.mode != "sampled":
            raise ValueError("--plant mujoco runs the sampled mode only (the compiled controllers at 1 ms): "
                             "add --mode sampled")
        try:
            from ansmc.interop.mujoco_plant import draw_mujoco_run, simulate_mujoco
        except ImportError as err:
            raise ValueError(f"--plant mujoco needs the mujoco package ({err}): "
                             "python3 -m pip install -e '.[mujoco]'") from None

        simulate_fn = simulate_mujoco
    else:
        simulate_fn = partial(simulate, backend=_backend(args.backend))
    lyapunov = args.plant != "mujoco" and (args.command == "reproduce" or args.lyapunov)
    with ExitStack() as early:
        # The figures' process starts once the options and files are read (a refused command forks
        # nothing) and loads matplotlib while the runs go; the MuJoCo runs draw theirs here.
        start_figures = draw_here if args.plant == "mujoco" else early.enter_context(figure_server())
        if args.plant != "mujoco" and simulate_fn.keywords["backend"] == "c":
            needed = list(controller_scenarios(scenario, chosen).values())
            for sc in needed:
                sc.check_workspace(geom)     # a refused scenario before any compiler runs
            compile_ahead(geom, needed, lyapunov)
        # The figures' process leaves inside the output folder's block: terminated on an error
        # before the staged folder is removed, so that nothing writes into it afterwards.
        with output_folder(args.out, args.command, {"geometry": args.geometry, "gains": getattr(args, "gains", None)},
                           _options(args)) as stage, early.pop_all():
            results = run_controllers(geom, scenario, chosen, simulate_fn=simulate_fn)
            table = table3(results)
            markdown = table3_markdown(table)
            written = _write_run(results, table, markdown, geom, stage, lyapunov, start_figures)
            if args.plant == "mujoco":
                written.append(draw_mujoco_run(results[chosen[-1]], geom, stage / "mujoco_run.png"))
                written += _compare_with_model_plant(geom, scenario, results, stage)
    print(markdown)
    _say(f"wrote {len(written)} files to {args.out}/ in {time.perf_counter() - start:.1f} s: "
         + ", ".join(p.name for p in written))
    return 0


def _cmd_report(args: argparse.Namespace) -> int:
    from ansmc.analysis.study import reproduction_report

    geom = Geometry.table_i()
    start = time.perf_counter()
    if args.readme:
        check_sections(args.readme, ("reproduction-report", "lyapunov"))
    out = Path(args.out)
    with output_folder(out, "report", {}, _options(args)) as stage:
        _say("reproduction report: Table III in four settings and the sensitivities ...")
        markdown, data = reproduction_report(
            geom, processes=args.processes,
            progress=lambda done, total: _say(f"  run {done}/{total} ({time.perf_counter() - start:.0f} s)"))
        (stage / "report.md").write_text(markdown)
        write_json(stage / "report.json", data)
        from ansmc.analysis.lyapunov import lyapunov_markdown, lyapunov_monitor

        adaptive = [c.name for c in controllers() if c.lyapunov is not None and c.lyapunov.adaptive]
        _say(f"Lyapunov monitor on the paper's scenario ({', '.join(adaptive)}: the adaptive laws, both modes) ...")
        lyapunov = lyapunov_markdown([lyapunov_monitor(geom, Scenario(controller=name, mode=mode))
                                      for name in adaptive for mode in MODES])
        (stage / "lyapunov.md").write_text(lyapunov)
    if args.readme:
        from ansmc.readme import replace_sections

        replace_sections(args.readme, {"reproduction-report": markdown, "lyapunov": lyapunov})
    print(markdown + "\n" + lyapunov)
    _say(f"wrote {out}/report.md and report.json" + (f", updated {', '.join(args.readme)}" if args.readme else "")
         + f" in {time.perf_counter() - start:.0f} s")
    return 0


def _cmd_bench(args: argparse.Namespace) -> int:
    from ansmc.bench import markdown, run_benchmarks

    if args.readme:
        check_sections(args.readme, ("bench-backends",))
    from ansmc.interop.mjcf import mujoco_rollout

    table_i = Geometry.table_i()
    peers = {name: mujoco_rollout(table_i, integrator, Scenario().n_steps)
             for name, integrator in (("mujoco_rk4", "RK4"), ("mujoco_euler", "Euler"))}
    result = run_benchmarks(table_i, numpy_duration=args.numpy_duration, say=_say,
                            peers={name: run for name, run in peers.items() if run is not None})
    if args.readme:
        from ansmc.readme import replace_section

        replace_section(args.readme, "bench-backends", markdown(result))
    print(json_text(result) if args.json else markdown(result), end="\n" if not args.json else "")
    return 0


def _cmd_sweep(args: argparse.Namespace) -> int:
    from ansmc.sweep import load_study, markdown, preset, run_sweep

    study = load_study(args.study) if args.study else preset(args.preset)
    if args.controllers:
        study = dataclasses.replace(study, controllers=tuple(args.controllers))
    geom = _geometry(args.geometry)
    trajectory = read_trajectory(args.trajectory) if args.trajectory else None
    if args.readme:
        check_sections(args.readme, ("robustness",))
    engine = "dask" if (args.dask or args.scheduler) else "local"
    interrupted = None
    with output_folder(args.out, "sweep", {"geometry": args.geometry, "study": args.study,
                                           "trajectory": args.trajectory}, _options(args)) as stage:
        _say(f"sweep {study.name}: {args.runs} runs on the {engine} engine ...")
        try:
            output = run_sweep(geom, study, args.runs, stage, engine=engine, workers=args.workers,
                               scheduler=args.scheduler, progress=progress_bar(f"sweep {study.name}", log_lines=10),
                               trajectory=trajectory)
        except SweepInterrupted as err:
            if err.output is None:
                raise
            output, interrupted = err.output, err
    if interrupted is not None:
        s = interrupted.output.summary
        _say(f"ansmc sweep: interrupted ({interrupted}): kept the {s['runs']} runs finished so far "
             f"(of {args.runs}) in {args.out}/, marked partial")
        return interrupted.exit_code
    if args.readme:
        from ansmc.readme import link_prefix, replace_section

        figures = [p.name for p in output.files if p.suffix == ".png"]
        prefix = link_prefix(args.out, args.readme)
        replace_section(args.readme, "robustness", markdown(output.summary, figures, prefix))
    print((Path(args.out) / "summary.md").read_text(encoding="utf-8"))
    s = output.summary
    _say(f"wrote {', '.join(p.name for p in output.files)} to {args.out}/: {s['stable']}/{s['runs']} stable, "
         f"{s['wall_time']:.1f} s ({s['runs_per_second']:.1f} runs/s)"
         + (f", updated {args.readme}" if args.readme else ""))
    return 0


def _cmd_lyapunov_map(args: argparse.Namespace) -> int:
    from ansmc.analysis.certificate import certificate_markdown, certificate_summary_markdown, check_certificate
    from ansmc.analysis.lyapunov import lyapunov_monitor
    from ansmc.readme import has_section, link_prefix, replace_sections
    from ansmc.sweep.certificate import MAP_PANELS, SMALL_PANELS, compile_count, map_markdown, points, run_map

    geom = _geometry(args.geometry)
    if args.readme:
        check_sections(args.readme, ("lyapunov-map", "certificate"))
    panels, duration = (SMALL_PANELS, 3.0) if args.small else (MAP_PANELS, 20.0)
    design = points(panels, MODES, duration)
    start = time.perf_counter()
    with output_folder(args.out, "lyapunov-map", {"geometry": args.geometry}, _options(args)) as stage:
        _say(f"lyapunov map: {len(design)} runs of {duration:g} s, {compile_count(design)} closed-loop libraries "
             "(cached after the first time) ...")
        rows, files = run_map(geom, panels, stage, MODES, duration, args.workers)
        _say("certificate check: the proposed controller and its sigma-modification, both modes ...")
        runs = [*CERTIFIED, *([] if args.small else [("ansmc_sigma", SigmaGains(sigma_K=v, sigma_W=v)) for v in SIGMAS])]
        checks = [check_certificate(lyapunov_monitor(geom, simulate(geom, Scenario(
            controller=name, gains=gains, mode=mode, duration=duration), backend="c"))) for name, gains in runs
            for mode in MODES]
        write_json(stage / "certificate.json", [c.summary() for c in checks])
    map_page = next((p for p in args.readme or [] if "<!-- BEGIN lyapunov-map -->" in Path(p).read_text(encoding="utf-8")),
                    None)
    body = map_markdown(rows, panels, MODES, duration, link_prefix(args.out, map_page) if map_page else "")
    certificate = certificate_markdown(checks)
    sections = {"lyapunov-map": body, "certificate": certificate}
    if has_section(args.readme or [], "certificate-summary"):
        # the README's glance: the paper's controller and the variant at its default sigma, both modes
        sections["certificate-summary"] = certificate_summary_markdown(checks[:len(CERTIFIED) * len(MODES)])
    updated = replace_sections(args.readme, sections) if args.readme else []
    print(body + "\n" + certificate)
    _say(f"wrote {len(files) + 1} files to {args.out}/ in {time.perf_counter() - start:.0f} s"
         + (f", updated {', '.join(map(str, updated))}" if updated else ""))
    return 0


def _cmd_generate(args: argparse.Namespace) -> int:
    from ansmc.pipeline import generate_robot

    result = generate_robot(args.geometry, args.out, args.real, say=_say, use_cache=not args.no_cache)
    width = max(len(c.name) for c in result.checks)
    for c in result.checks:
        print(f"{'PASS' if c.passed else 'FAIL'}  {c.name:<{width}}  {c.value:9.2e}  (≤ {c.threshold:g})  {c.detail}")
    failed = [c.name for c in result.checks if not c.passed]
    _say(f"{result.out}/: report.md, report.json, derivation/, generated/"
         + (" (cached)" if result.cached else "") + (f"; FAILED: {', '.join(failed)}" if failed else ""))
    return 1 if failed else 0


def _given(args: argparse.Namespace, **names: str) -> dict[str, object]:
    """The options the user gave, as keyword arguments (the dataclasses' defaults hold otherwise)."""
    return {field: getattr(args, flag) for field, flag in names.items() if getattr(args, flag) is not None}


def _cmd_identify(args: argparse.Namespace) -> int:
    # The identification stack (SymPy, cvxpy, SciPy's filters) loads here, not at every CLI start-up.
    from ansmc.identify.design import DesignLimits, DesignOptions, design_excitation
    from ansmc.identify.log import FilterOptions, JointLog, read_log, write_log
    from ansmc.identify.report import identify, write_report
    from ansmc.sim.fourier import read_trajectory, write_trajectory

    geom = _geometry(args.geometry)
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
            try:
                from ansmc.interop.mujoco_log import RobotLogOptions, log_robot
            except ImportError as err:
                raise ValueError(f"--mujoco-log needs the mujoco package ({err}): "
                                 "python3 -m pip install -e '.[mujoco]'") from None
            options = RobotLogOptions(**_given(args, duration="duration", noise="noise", seed="seed"))
            _say(f"logging the MuJoCo robot {geom.name} along {args.mujoco_log} for {options.duration:g} s ...")
            columns, truth = log_robot(geom, read_trajectory(args.mujoco_log), options,
                                       progress=lambda f: _say(f"  {100 * f:.0f} % ({time.perf_counter() - start:.0f} s)"))
            written = [write_log(JointLog(columns["t"], columns["theta_a"], columns["tau"]), stage / "log.csv")]
            print(f"{columns['t'].size} samples; loop closure <= {truth.loop_closure_max:.2g} m")
        else:
            log = read_log(args.log)
            held_out = read_log(args.validate) if args.validate else None
            ident = identify(geom, log, held_out, FilterOptions(**_given(args, cutoff="cutoff")),
                             progress=lambda line: _say(f"  {line} ({time.perf_counter() - start:.1f} s)"))
            written = write_report(ident, stage)
            print((stage / "identification.md").read_text())
    _say(f"wrote {', '.join(p.name for p in written)} to {args.out}/ in {time.perf_counter() - start:.1f} s")
    return 0


def _plugin_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--controller-file", action="append", default=[], metavar="FILE.py",
                        help="register the controllers of a plugin file (it defines CONTROLLERS, a tuple of "
                             "ansmc.controllers.ControllerType); before the command, repeatable")


def _load_plugins(argv: Sequence[str] | None) -> None:
    """Register the ``--controller-file`` plugins first: the parser's choices list their controllers."""
    pre = argparse.ArgumentParser(add_help=False, allow_abbrev=False)   # --controller is not --controller-file
    _plugin_option(pre)
    for path in pre.parse_known_args(argv)[0].controller_file:
        load_file(path)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="ansmc", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="exit status:\n" + "\n".join(f"  {code:>3}  {what}" for code, what in EXIT_CODES.items()))
    parser.add_argument("--debug", action="store_true", help="print the traceback of an error")
    parser.add_argument("--version", action="version", version=f"ansmc {__version__}")
    _plugin_option(parser)
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("derive", help="derive the model and write derivation/<name>/")
    p.add_argument("--geometry", metavar="FILE", help="geometry TOML file (default: the paper's Table I robot)")
    p.add_argument("--out", default="derivation", metavar="DIR", help="parent folder (default: derivation)")
    p.add_argument("--write-memo", action="store_true",
                   help="first rewrite the package's stored SymPy results (src/ansmc/derive/memo.json) "
                        "by running every step; for developers, after changing the derivation")
    p.set_defaults(run=_cmd_derive)

    p = sub.add_parser("verify", help="check the model: skew-symmetry, SPD, two derivations, KKT, energy, FK")
    p.add_argument("--geometry", metavar="FILE", help="geometry TOML file (default: Table I)")
    p.add_argument("--states", type=_positive_int, default=1000, metavar="N", help="random states (default 1000)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--json", action="store_true", help="print the figures as JSON")
    p.set_defaults(run=_cmd_verify)

    p = sub.add_parser("reproduce", help="the paper's scenario with the three controllers: Table III and Figs. 5-10")
    _add_scenario_options(p, full=False)
    p.set_defaults(run=_cmd_run)

    p = sub.add_parser("simulate", help="one controller on the paper's scenario with any option changed")
    _add_scenario_options(p, full=True)
    p.set_defaults(run=_cmd_run)

    register_codegen_cli(sub)
    register_mcu_cli(sub)
    register_identify_cli(sub, _cmd_identify)

    p = sub.add_parser("generate", help="from a geometry file to a verified model and compiled C, with a report")
    p.add_argument("--geometry", metavar="FILE", required=True, help="geometry TOML file (conventions §3)")
    p.add_argument("--out", metavar="DIR", help="output folder (default: robots/<name>)")
    p.add_argument("--real", choices=("double", "float"), default="double", help="precision of the C")
    p.add_argument("--no-cache", action="store_true", help="rebuild even when the robot is unchanged")
    p.set_defaults(run=_cmd_generate)

    p = sub.add_parser("bench", help="time the paper scenario per backend and the generated C functions")
    p.add_argument("--json", action="store_true", help="print the results as JSON")
    p.add_argument("--numpy-duration", type=float, default=20.0, metavar="S",
                   help="simulated seconds of the slow NumPy loop, scaled to 20 s (default 20)")
    p.add_argument("--readme", metavar="FILE",
                   help="also replace the bench-backends section of FILE (docs/benchmarks.md)")
    p.set_defaults(run=_cmd_bench)

    p = sub.add_parser("sweep", help="Monte Carlo and grid robustness studies of the digital loop, in compiled C")
    p.add_argument("--preset", default="robustness", choices=SWEEP_PRESETS,
                   help="study preset (default robustness; see ansmc.sweep.params.PRESETS)")
    p.add_argument("--study", metavar="FILE", help="study TOML file (name, controllers, seed, [grid], [random], "
                   "[fixed]) instead of a preset")
    p.add_argument("--runs", type=_positive_int, default=1000, metavar="N", help="number of runs (default 1000)")
    p.add_argument("--out", default="results/sweep", metavar="DIR",
                   help="output folder: runs.parquet (or .csv), summary.json, summary.md, heat maps")
    p.add_argument("--controllers", nargs="+", choices=names(unlisted=True), help="restrict the study's controllers")
    p.add_argument("--geometry", metavar="FILE", help="geometry TOML file (default: Table I)")
    p.add_argument("--trajectory", metavar="FILE",
                   help="the reference: a trajectory file (ansmc identify --design; default the paper's circle)")
    p.add_argument("--workers", type=_positive_int, default=None, help="processes (default: all cores)")
    p.add_argument("--dask", action="store_true", help="run on Dask distributed (a LocalCluster)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="run on the Dask scheduler at ADDRESS (implies --dask)")
    p.add_argument("--readme", metavar="FILE",
                   help="also replace the robustness section of FILE (docs/robustness.md); figures linked from it")
    p.set_defaults(run=_cmd_sweep)

    p = sub.add_parser("lyapunov-map", help="when does the proof hold: V_dot <= tol, E and chattering over "
                       "lambda, gamma, K0, Phi and the disturbance, and the certified variant's check")
    p.add_argument("--out", default="results/lyapunov_map", metavar="DIR",
                   help="output folder: map.json, one PNG per panel, certificate.json")
    p.add_argument("--small", action="store_true", help="the small grid of the tests, 3 s runs")
    p.add_argument("--geometry", metavar="FILE", help="geometry TOML file (default: Table I)")
    p.add_argument("--trajectory", metavar="FILE",
                   help="the reference: a trajectory file (ansmc identify --design; default the paper's circle)")
    p.add_argument("--workers", type=_positive_int, default=None, help="processes (default: all cores)")
    p.add_argument("--readme", metavar="FILE", action="append",
                   help="also replace the lyapunov-map and certificate sections in these pages (repeat it: "
                        "--readme docs/lyapunov_map.md --readme docs/lyapunov.md)")
    p.set_defaults(run=_cmd_lyapunov_map)

    p = sub.add_parser("report", help="Table III in four settings and the sensitivities behind every difference")
    p.add_argument("--out", default="results", metavar="DIR", help="output folder (default: results)")
    p.add_argument("--readme", metavar="FILE", action="append",
                   help="also replace the reproduction-report and lyapunov sections in the FILEs that hold them "
                        "(repeat it: --readme docs/reproduction.md --readme docs/lyapunov.md)")
    p.add_argument("--processes", type=_positive_int, default=None, help="parallel runs (default: all cores)")
    p.set_defaults(run=_cmd_report)
    return parser


def _positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text}")
    return value


#: Exit status per kind of failure (``ansmc --help`` lists them).
EXIT_CODES = {
    0: "success",
    1: "a check failed (verify, generate): the report says which",
    2: "bad input: a command-line option or an input file (geometry, gains, study, README)",
    3: "an output or cache folder that cannot be written safely, or another file-system error",
    4: "a tool is missing or failed: C compiler, QEMU, cross toolchain",
    5: "a numerical failure the inputs did not predict (non-finite output, no convergence)",
    70: "an internal error (a bug): rerun with --debug and report the traceback",
    130: "interrupted by Ctrl-C (SIGINT)",
    143: "stopped by SIGTERM",
}


def _exit_code(err: BaseException) -> int:
    if isinstance(err, Interrupted):
        return err.exit_code
    if isinstance(err, KeyboardInterrupt):
        return 130
    if isinstance(err, (GeometryError, ValueError, UnicodeError, OverflowError, RecursionError, MemoryError)):
        return 2
    if isinstance(err, (CompilerNotFoundError, CompilationError, MissingToolError)):
        return 4
    if isinstance(err, OSError):
        return 3
    if isinstance(err, (ArithmeticError, NonFiniteOutputError)):
        return 5
    return 70


def _message(err: BaseException) -> str:
    """One line: what failed, naming the file, key or path, and what to do."""
    if isinstance(err, KeyboardInterrupt):
        name = err.args[0] if isinstance(err, Interrupted) else "SIGINT"
        return f"interrupted ({name}); earlier outputs are unchanged, nothing partial was left"
    if isinstance(err, OSError) and not isinstance(err, OutputError) and err.filename is not None:
        text = f"{err.filename}: {err.strerror or err}"
    elif isinstance(err, OverflowError):
        text = f"a number is too large to represent ({err}); use values within the documented ranges"
    elif isinstance(err, RecursionError):
        text = "an input is nested too deeply; simplify the file"
    else:
        text = str(err) or type(err).__name__
    if _exit_code(err) == 70:
        text = f"internal error, {type(err).__name__}: {text} (rerun with --debug and report the traceback)"
    return " ".join(text.split())


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit status (see :data:`EXIT_CODES`).

    Every failure becomes one line on stderr, ``ansmc <command>: error: ...``; the traceback
    is printed only with ``--debug``.
    """
    install_interrupts()
    try:
        try:
            _load_plugins(argv)
        except ValueError as err:               # a bad plugin file: before any command
            _say(f"ansmc: error: {err}")
            return 2
        args = _parser().parse_args(argv)
    except SystemExit as done:
        return int(done.code or 0) if not isinstance(done.code, str) else 2
    except KeyboardInterrupt as err:            # while the plugins load or the options are read
        acknowledge()
        _say(f"ansmc: {_message(err)}")
        return _exit_code(err)
    try:
        return args.run(args)
    except (Exception, KeyboardInterrupt) as err:  # the one error boundary of the CLI
        acknowledge()
        if getattr(args, "debug", False):
            traceback.print_exc()
        kind = "" if isinstance(err, KeyboardInterrupt) else "error: "
        _say(f"ansmc {args.command}: {kind}{_message(err)}")
        return _exit_code(err)
