"""The reproduction report: Table III in four settings and the sensitivities
that explain every factor of more than 2 against the paper (conventions §7).

Each case is the paper's scenario with a few options changed; all cases run
in parallel on the local cores. The text of the explanation is generated
from the measured numbers, not written by hand.
"""

from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping, Sequence

from ansmc.analysis.metrics import PAPER_TABLE_III, summary
from ansmc.controllers import get, names, with_overrides
from ansmc.geometry import Geometry
from ansmc.interrupts import process_pool
from ansmc.sim.closed_loop import simulate
from ansmc.sim.scenario import Scenario

__all__ = ["Case", "SETTINGS", "SENSITIVITIES", "run_cases", "reproduction_report"]


@dataclass(frozen=True)
class Case:
    """The paper's scenario with changes.

    Attributes
    ----------
    label : str
        Short name used in tables.
    scenario : dict
        Scenario fields to replace (``mode``, ``h``, ``integrator``).
    plant : dict
        :class:`~ansmc.sim.plant.PlantOptions` fields to replace.
    gains : dict
        Gain overrides as for :func:`~ansmc.controllers.with_overrides`.
    controllers : tuple of str, optional
        Which controllers the case concerns; default every registered one.

    Examples
    --------
    >>> from ansmc.analysis import SENSITIVITIES, Case
    >>> case = Case("h = 2 ms", scenario={"h": 2e-3})
    >>> case.build("smc").h, case.build("smc").controller
    (0.002, 'smc')
    >>> [c.label for c in SENSITIVITIES][:3]
    ['paper scenario', 'viscous friction off', 'viscous friction × 0.1']
    """

    label: str
    scenario: Mapping[str, Any] = field(default_factory=dict)
    plant: Mapping[str, Any] = field(default_factory=dict)
    gains: Mapping[str, str] = field(default_factory=dict)
    controllers: tuple[str, ...] | None = None

    def concerns(self) -> tuple[str, ...]:
        """The controllers of this case: ``controllers``, or every one registered now.

        Examples
        --------
        >>> from ansmc.analysis import Case
        >>> Case("ε = 1e-3", gains={"eps": "1e-3"}, controllers=("ansmc_itsm",)).concerns()
        ('ansmc_itsm',)
        >>> Case("paper scenario").concerns()[:3]
        ('smc', 'ansmc_pid', 'ansmc_itsm')
        """
        return names() if self.controllers is None else self.controllers

    def build(self, controller: str) -> Scenario:
        """The paper's scenario for ``controller`` with this case's changes applied.

        Examples
        --------
        >>> from ansmc.analysis import Case
        >>> case = Case("Φ = 100, no friction", plant={"friction": False}, gains={"rbf.Phi": "100"})
        >>> scenario = case.build("ansmc_itsm")
        >>> scenario.plant.friction, scenario.gains.rbf.Phi, scenario.duration
        (False, (100.0, 100.0, 100.0), 20.0)
        >>> case.build("smc")
        Traceback (most recent call last):
        ...
        ValueError: unknown gain table 'rbf' in 'rbf.Phi' for smc
        """
        base = Scenario(controller=controller)
        plant = dataclasses.replace(base.plant, **self.plant)
        return base.replace(plant=plant, gains=with_overrides(base.gains, self.gains), **self.scenario)


#: Table III in both modes, with friction on and off.
SETTINGS = (
    Case("continuous, friction on"),
    Case("continuous, friction off", plant={"friction": False}),
    Case("sampled, friction on", scenario={"mode": "sampled"}),
    Case("sampled, friction off", scenario={"mode": "sampled"}, plant={"friction": False}),
)

_NEURAL = ("ansmc_pid", "ansmc_itsm")
#: One change at a time from the paper's scenario (continuous mode).
SENSITIVITIES = (
    Case("paper scenario"),
    Case("viscous friction off", plant={"viscous": (0.0, 0.0, 0.0)}),
    Case("viscous friction × 0.1", plant={"viscous": (0.2, 0.2, 0.2)}),
    Case("Coulomb friction off", plant={"coulomb": (0.0, 0.0, 0.0)}),
    Case("disturbance off", plant={"disturbance": False}),
    Case("model error 0", plant={"model_error": 0.0}),
    Case("ideal plant (no friction, disturbance, model error)",
         plant={"friction": False, "disturbance": False, "model_error": 0.0}),
    Case("Φ = 100", gains={"rbf.Phi": "100"}, controllers=_NEURAL),
    Case("Φ = 2500", gains={"rbf.Phi": "2500"}, controllers=_NEURAL),
    Case("K̂(0) = 1", gains={"adapt.K0": "1"}, controllers=_NEURAL),
    Case("ε = 1e-6", gains={"eps": "1e-6"}, controllers=("ansmc_itsm",)),
    Case("ε = 1e-3", gains={"eps": "1e-3"}, controllers=("ansmc_itsm",)),
    Case("h = 0.5 ms", scenario={"h": 5e-4}),
    Case("h = 2 ms", scenario={"h": 2e-3}),
    Case("rk4 instead of ode5", scenario={"integrator": "rk4"}),
    Case("sampled mode", scenario={"mode": "sampled"}),
)


def _run_one(task: tuple[Geometry, Case, str]) -> dict[str, Any]:
    geom, case, controller = task
    return summary(simulate(geom, case.build(controller)))


def run_cases(geom: Geometry, cases: Sequence[Case], processes: int | None = None,
              progress: Callable[[int, int], None] | None = None) -> dict[str, dict[str, dict[str, Any]]]:
    """Run every (case, controller) pair: ``{case label: {controller: summary}}``.

    Every scenario is built (and so validated) and checked against the
    workspace before the first run.

    Examples
    --------
    Two short cases of `smc`, in two worker processes:

    >>> import ansmc
    >>> from ansmc.analysis import Case, run_cases
    >>> cases = [Case("2 s", scenario={"duration": 2.0}, controllers=("smc",)),
    ...          Case("2 s, no friction", scenario={"duration": 2.0}, plant={"friction": False},
    ...               controllers=("smc",))]
    >>> out = run_cases(ansmc.Geometry.table_i(), cases, processes=2)
    >>> list(out), list(out["2 s"]), sorted(out["2 s"]["smc"])[:3]
    (['2 s', '2 s, no friction'], ['smc'], ['E', 'f_err_rms', 'f_rms'])
    """
    tasks = [(geom, case, name) for case in cases for name in case.concerns()]
    for _, case, name in tasks:
        case.build(name).check_workspace(geom)
    out: dict[str, dict[str, dict[str, Any]]] = {case.label: {} for case in cases}
    with process_pool(processes or os.cpu_count()) as pool:
        for k, ((_, case, name), result) in enumerate(zip(tasks, pool.map(_run_one, tasks))):
            out[case.label][name] = result
            if progress is not None:
                progress(k + 1, len(tasks))
    return out


def _ratios(E: Sequence[float], name: str) -> list[float]:
    return [e / p for e, p in zip(E, PAPER_TABLE_III[name])]


def _columns(data: Mapping[str, Mapping[str, Any]]) -> list[str]:
    """The controllers in ``data``, in the registry's order (the paper's first)."""
    present = {name for runs in data.values() for name in runs}
    return [name for name in names() if name in present]


def _gmean(values: Sequence[float]) -> float:
    return math.exp(sum(math.log(v) for v in values) / len(values))


def _settings_table(data: Mapping[str, Mapping[str, Any]]) -> list[str]:
    lines = ["| setting | controller | E1 (rad) | E2 (rad) | E3 (rad) | ours / paper | TV(τ) (N m/s) | t_conv (s) | peak \\|τ\\| (N m) |",
             "|---|---|---|---|---|---|---|---|---|"]
    for label, runs in data.items():
        for name, m in runs.items():
            ratios = (", ".join(f"{r:.2g}" for r in _ratios(m["E"], name)) if name in PAPER_TABLE_III
                      else "not in the paper")
            t_conv = "never" if m["t_conv"] is None else f"{m['t_conv']:.3f}"
            lines.append(f"| {label} | {get(name).title} | " + " | ".join(f"{e:.3e}" for e in m["E"])
                         + f" | {ratios} | {sum(m['tv']) / 3:.3g} | {t_conv} | {max(m['tau_peak']):.3g} |")
    paper = " | ".join(f"{get(n).title}: " + ", ".join(f"{e:.3e}" for e in PAPER_TABLE_III[n])
                       for n in _columns(data) if n in PAPER_TABLE_III)
    return lines + ["", f"Paper (Table III): {paper}. TV(τ) is the mean over the joints, peak |τ| the largest."]


def _sensitivity_table(data: Mapping[str, Mapping[str, Any]]) -> list[str]:
    columns = _columns(data)
    header = "| case | " + " | ".join(f"{get(n).title}: E (rad)" + (", ours / paper" if n in PAPER_TABLE_III else "")
                                     for n in columns) + " |"
    lines = [header, "|---|" + "---|" * len(columns)]
    for label, runs in data.items():
        cells = []
        for name in columns:
            m = runs.get(name)
            cells.append("–" if m is None else ", ".join(f"{e:.2e}" for e in m["E"])
                         + (f" ({_gmean(_ratios(m['E'], name)):.2g}×)" if name in PAPER_TABLE_III else ""))
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    return lines + ["", "The factor in brackets is the geometric mean over the joints of ours / paper "
                    "(none for a controller not in the paper)."]


def _explanations(sens: Mapping[str, Mapping[str, Any]]) -> list[str]:
    base = sens["paper scenario"]
    lines = []
    for name in (n for n in _columns(sens) if n in PAPER_TABLE_III):
        ratios = _ratios(base[name]["E"], name)
        worst = max(ratios, key=lambda r: abs(math.log(r)))
        if abs(math.log(worst)) <= math.log(2.0):
            lines.append(f"- **{get(name).title}**: within a factor of 2 of the paper on every joint "
                         f"(ours / paper = {', '.join(f'{r:.2g}' for r in ratios)}).")
            continue
        moves = []
        for label, runs in sens.items():
            if label == "paper scenario" or name not in runs:
                continue
            g = _gmean(_ratios(runs[name]["E"], name))
            moves.append((abs(math.log(g)), label, g, runs[name]["E"]))
        moves.sort()
        (_, best, g_best, E_best), (_, second, g_second, _) = moves[0], moves[1]
        flat = [m for m in moves if abs(math.log(m[2] / _gmean(ratios))) < math.log(1.1)]
        lines.append(
            f"- **{get(name).title}**: ours / paper = {', '.join(f'{r:.2g}' for r in ratios)} on the paper's "
            f"scenario (geometric mean {_gmean(ratios):.2g}×). The single change that brings it closest to "
            f"the paper is *{best}*: E = {', '.join(f'{e:.2e}' for e in E_best)} rad, {g_best:.2g}× the paper; "
            f"next is *{second}* ({g_second:.2g}×). "
            f"Changes that move it by less than 10 %: {', '.join(m[1] for m in flat) or 'none'}.")
    return lines


def reproduction_report(geom: Geometry, processes: int | None = None,
                        progress: Callable[[int, int], None] | None = None) -> tuple[str, dict[str, Any]]:
    """Run the settings and the sensitivities; return the Markdown report and its data.

    Examples
    --------
    The paper's cases take minutes (``ansmc report``); with one setting and three
    sensitivities of `smc`, 2 s each, the report's form:

    >>> from unittest import mock
    >>> import ansmc
    >>> from ansmc.analysis import Case, reproduction_report
    >>> short = {"duration": 2.0}
    >>> settings = (Case("continuous, friction on", short, controllers=("smc",)),)
    >>> sensitivities = tuple(Case(label, short, plant, controllers=("smc",)) for label, plant in
    ...                       [("paper scenario", {}), ("disturbance off", {"disturbance": False}),
    ...                        ("model error 0", {"model_error": 0.0})])
    >>> with mock.patch("ansmc.analysis.study.SETTINGS", settings):
    ...     with mock.patch("ansmc.analysis.study.SENSITIVITIES", sensitivities):
    ...         markdown, data = reproduction_report(ansmc.Geometry.table_i(), processes=1)
    >>> sorted(data), list(data["sensitivities"]), markdown.splitlines()[0]
    (['sensitivities', 'settings'], ['paper scenario', 'disturbance off', 'model error 0'], '#### Table III in both modes, friction on and off')
    """
    settings = run_cases(geom, SETTINGS, processes, progress)
    sens = run_cases(geom, SENSITIVITIES, processes, progress)
    md = ["#### Table III in both modes, friction on and off", "", *_settings_table(settings), "",
          "#### Sensitivities (continuous mode, one change at a time)", "", *_sensitivity_table(sens), "",
          "#### What explains the differences to the paper", "", *_explanations(sens)]
    return "\n".join(md) + "\n", {"settings": settings, "sensitivities": sens}
