"""Table III: the registered controllers on one scenario, beside the paper's numbers.

``run_controllers`` simulates each controller (validating every scenario
before the first run), ``table3`` collects the metrics in the JSON layout of
``table3.json``, and ``table3_markdown`` renders it with the ratios to the paper. A
controller the paper does not have gets its own row, marked "not in the paper" (``"in_paper":
false`` in the JSON, no paper columns).
"""

from __future__ import annotations

from typing import Any, Callable, Mapping, Sequence

from ansmc.analysis.lyapunov import compiled_monitor, monitor_library, monitored
from ansmc.analysis.metrics import PAPER_TABLE_III, summary
from ansmc.controllers import get, names
from ansmc.geometry import Geometry
from ansmc.interrupts import process_pool, usable_cores
from ansmc.runtime import closed_loop_library, compiled_closed_loop, is_cached
from ansmc.sim.closed_loop import SimResult, progress_bar, simulate
from ansmc.sim.scenario import Scenario

__all__ = ["compile_ahead", "controller_scenarios", "run_controllers", "table3", "table3_markdown"]


def controller_scenarios(scenario: Scenario, controllers: Sequence[str] | None = None) -> dict[str, Scenario]:
    """``scenario`` for each controller (default every registered one; its default gains unless it is the
    scenario's controller)."""
    return {name: scenario if name == scenario.controller else scenario.replace(controller=name)
            for name in (names() if controllers is None else controllers)}


def _build_library(build: Callable[[Geometry, Scenario], Any], geom: Geometry, scenario: Scenario) -> None:
    build(geom, scenario)


def compile_ahead(geom: Geometry, scenarios: Sequence[Scenario], lyapunov: bool = False) -> int:
    """Compile the C libraries that runs of ``scenarios`` need and the cache lacks, one compiler per core.

    The closed loops (:func:`ansmc.runtime.compiled_closed_loop`) and, with ``lyapunov``, the
    monitors (:func:`ansmc.analysis.lyapunov.compiled_monitor`) are independent: with two or
    more missing they are built in parallel worker processes, each building its CasADi graph,
    its C and running the compiler, and the runs then load them from the cache. Returns how
    many were missing.

    Raises
    ------
    CompilerNotFoundError, CompilationError
    """
    tasks = [(compiled_closed_loop, sc) for sc in scenarios if not is_cached(closed_loop_library(geom, sc))]
    if lyapunov:
        tasks += [(compiled_monitor, sc) for sc in scenarios
                  if monitored(sc.controller) and not is_cached(monitor_library(geom, sc))]
    cores = usable_cores()
    if len(tasks) > 1 and cores > 1:
        with process_pool(min(cores, len(tasks))) as pool:
            list(pool.map(_build_library, *zip(*[(build, geom, sc) for build, sc in tasks])))
    return len(tasks)


def run_controllers(geom: Geometry, scenario: Scenario, controllers: Sequence[str] | None = None,
                    progress: bool = True,
                    simulate_fn: Callable[[Geometry, Scenario, Any], SimResult] = simulate) -> dict[str, SimResult]:
    """Simulate ``scenario`` with each controller (default every registered one; its default
    gains unless it is the scenario's controller).

    Examples
    --------
    The ordering the paper claims, on the first two seconds of its scenario:

    >>> import ansmc
    >>> from ansmc.analysis import run_controllers, table3
    >>> from ansmc.sim import Scenario
    >>> results = run_controllers(ansmc.Geometry.table_i(), Scenario(duration=2.0),
    ...                           controllers=["smc", "ansmc_itsm"], progress=False)
    >>> E = {name: row["E"] for name, row in table3(results)["controllers"].items()}
    >>> all(smc > itsm for smc, itsm in zip(E["smc"], E["ansmc_itsm"]))
    True
    """
    scenarios = controller_scenarios(scenario, controllers)
    for sc in scenarios.values():
        sc.check_workspace(geom)         # every refusal before the first simulation
    return {name: simulate_fn(geom, sc, progress_bar(f"{name} ({sc.mode})") if progress else None)
            for name, sc in scenarios.items()}


def table3(results: Mapping[str, SimResult]) -> dict[str, Any]:
    """The ``table3.json`` structure: mode, the common scenario, per-controller metrics.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.analysis import run_controllers, table3
    >>> from ansmc.sim import Scenario
    >>> results = run_controllers(ansmc.Geometry.table_i(), Scenario(duration=2.0), controllers=["smc"],
    ...                           progress=False)
    >>> table = table3(results)
    >>> table["mode"], table["scenario"]["duration"], sorted(table["controllers"]["smc"])
    ('continuous', 2.0, ['E', 'f_err_rms', 'f_rms', 'gains', 'in_paper', 't_conv', 'tau_peak', 'tv'])
    """
    first = next(iter(results.values())).scenario.to_dict()
    common = {k: v for k, v in first.items() if k not in ("controller", "gains")}
    return {
        "mode": first["mode"],
        "scenario": common,
        "controllers": {name: summary(r) | {"gains": r.scenario.to_dict()["gains"], "in_paper": get(name).in_paper}
                        for name, r in results.items()},
    }


def _ratio(ours: float, paper: float) -> str:
    return f"{ours / paper:.2g}×"


def table3_markdown(table: Mapping[str, Any], title: str | None = None) -> str:
    """Markdown: E1-E3 ours beside the paper's, ratios, chattering, convergence, peak torque.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.analysis import run_controllers, table3, table3_markdown
    >>> from ansmc.sim import Scenario
    >>> results = run_controllers(ansmc.Geometry.table_i(), Scenario(duration=2.0), controllers=["smc"],
    ...                           progress=False)
    >>> lines = table3_markdown(table3(results)).splitlines()
    >>> print(lines[0]); print(lines[2])
    ### Table III, continuous mode
    | controller | E1 (rad) | E2 (rad) | E3 (rad) | paper E1 | paper E2 | paper E3 | ours / paper |
    """
    lines = [f"### {title or 'Table III, ' + table['mode'] + ' mode'}", "",
             "| controller | E1 (rad) | E2 (rad) | E3 (rad) | paper E1 | paper E2 | paper E3 | ours / paper |",
             "|---|---|---|---|---|---|---|---|"]
    for name, m in table["controllers"].items():
        ours = " | ".join(f"{v:.3e}" for v in m["E"])
        if name not in PAPER_TABLE_III:
            lines.append(f"| {get(name).title} | {ours} | – | – | – | not in the paper |")
            continue
        paper = PAPER_TABLE_III[name]
        ratios = ", ".join(_ratio(o, p) for o, p in zip(m["E"], paper))
        lines.append(f"| {get(name).title} | {ours} | " + " | ".join(f"{v:.3e}" for v in paper) + f" | {ratios} |")
    lines += ["", "| controller | chattering TV(τ) (N m/s) | t_conv (s) | peak \\|τ\\| (N m) | RMS f (N m) | RMS f − f̂ (N m) |",
              "|---|---|---|---|---|---|"]
    for name, m in table["controllers"].items():
        t_conv = "never" if m["t_conv"] is None else f"{m['t_conv']:.3f}"
        lines.append(f"| {get(name).title} | " + ", ".join(f"{v:.3g}" for v in m["tv"]) + f" | {t_conv} | "
                     + ", ".join(f"{v:.3g}" for v in m["tau_peak"]) + " | "
                     + ", ".join(f"{v:.3g}" for v in m["f_rms"]) + " | "
                     + ", ".join(f"{v:.3g}" for v in m["f_err_rms"]) + " |")
    lines += ["", "E_i: RMS of e_i over t = 1…20 s (eq. 33). Chattering: total variation of τ_i per second "
              "over the same window. t_conv: first time after which every |e_i| < 1e-3 rad until t = 8 s."]
    return "\n".join(lines) + "\n"
