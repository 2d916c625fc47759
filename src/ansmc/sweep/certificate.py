"""The certificate map: when does the proof hold? V̇ ≤ tol, E and chattering over the design.

A map is a list of :class:`Panel` s, each a two-axis grid of the design parameters the
stability argument depends on (:data:`DESIGN_KEYS`: the dead zone λ, the adaptation rate γ,
K̂(0), the learning rate Φ, the disturbance amplitude), the others at the paper's values, run
in both modes on the paper's 20 s scenario (friction and disturbance on). A run
(:func:`evaluate`) is :func:`ansmc.sim.closed_loop.simulate` in compiled C and the Lyapunov
monitor of :mod:`ansmc.analysis.lyapunov` on it; its row holds the share of samples with
V̇ ≤ tol, E of eq. (33) and the chattering per joint, and the paper's claim checked by
:func:`ansmc.analysis.certificate.check_certificate`.

Compilation: λ, γ, Φ and the disturbance amplitude are compiled into the closed loop, so every
distinct set of them is one library (cached under ``$ANSMC_CACHE`` by the hash of its source:
a second map compiles nothing); K̂(0) is only the initial state and costs no library. The sweep's
parametric loop (:mod:`ansmc.sweep.loop`) is not used: it has no continuous mode and does not log
the state the monitor differentiates. :func:`compile_count` gives the number of libraries a map
needs.
"""

from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from ansmc.analysis.certificate import check_certificate
from ansmc.analysis.lyapunov import lyapunov_monitor
from ansmc.analysis.metrics import rms_errors, total_variation_rate
from ansmc.bench import machine
from ansmc.controllers import default_gains
from ansmc.geometry import Geometry
from ansmc.interrupts import process_pool
from ansmc.outputs import write_json
from ansmc.sim.closed_loop import simulate
from ansmc.sim.plant import PlantOptions
from ansmc.sim.scenario import MODES, Scenario
from ansmc.sweep.figures import design_maps

__all__ = ["DESIGN_KEYS", "LABELS", "MAP_PANELS", "SMALL_PANELS", "DesignPoint", "Panel", "compile_count",
           "evaluate", "map_findings", "map_markdown", "points", "run_map"]

#: The design parameters a map can sweep (one value for all three joints).
DESIGN_KEYS = ("lam", "gamma", "K0", "Phi", "disturbance_scale")
#: Axis labels of the figures and tables.
LABELS = {"lam": "dead zone λ (rad/s)", "gamma": "adaptation rate γ (N m/rad)", "K0": "K̂(0) (N m)",
          "Phi": "learning rate Φ (N m/rad)", "disturbance_scale": "disturbance × eq. (32)"}


@dataclass(frozen=True)
class DesignPoint:
    """One run of a map: the paper's scenario with these design values.

    Attributes
    ----------
    mode : {"continuous", "sampled"}
    lam, gamma, K0, Phi : float
        Dead zone half width (rad/s), adaptation rate (N m/rad), initial gain (N m) and
        learning rate (N m/rad) of eqs. (19)-(20), all joints.
    disturbance_scale : float
        Multiplies eq. (32)'s amplitudes.
    controller : str
    duration : float
        s (the paper's 20 s; shorter in the tests).

    Examples
    --------
    >>> from ansmc.sweep import DesignPoint
    >>> point = DesignPoint(lam=1e-3, K0=1.0, duration=2.0)
    >>> point.controller, point.Phi, point.disturbance_scale
    ('ansmc_itsm', 500.0, 1.0)
    >>> DesignPoint(mode="hybrid")
    Traceback (most recent call last):
    ...
    ValueError: design point: unknown mode 'hybrid'; available: continuous, sampled
    """

    mode: str = "continuous"
    lam: float = 2.0
    gamma: float = 0.1
    K0: float = 0.0
    Phi: float = 500.0
    disturbance_scale: float = 1.0
    controller: str = "ansmc_itsm"
    duration: float = 20.0

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise ValueError(f"design point: unknown mode {self.mode!r}; available: {', '.join(MODES)}")
        for key in DESIGN_KEYS:
            value = getattr(self, key)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"design point: {key} must be a finite number, got {value!r}")
            object.__setattr__(self, key, float(value))

    def scenario(self) -> Scenario:
        """The scenario of this point; invalid gains raise ValueError naming the field.

        Examples
        --------
        >>> from ansmc.sweep import DesignPoint
        >>> scenario = DesignPoint(mode="sampled", lam=1e-3, K0=1.0, duration=2.0).scenario()
        >>> scenario.mode, scenario.gains.adapt.lam, scenario.gains.adapt.K0, scenario.duration
        ('sampled', (0.001, 0.001, 0.001), (1.0, 1.0, 1.0), 2.0)
        >>> DesignPoint(gamma=-1.0).scenario()
        Traceback (most recent call last):
        ...
        ValueError: AdaptParams.gamma[0] must be positive and finite, got -1.0
        """
        gains = default_gains(self.controller)
        gains = dataclasses.replace(
            gains, rbf=dataclasses.replace(gains.rbf, Phi=self.Phi),
            adapt=dataclasses.replace(gains.adapt, lam=self.lam, gamma=self.gamma, K0=self.K0))
        return Scenario(controller=self.controller, gains=gains, mode=self.mode, duration=self.duration,
                        plant=PlantOptions(disturbance_scale=self.disturbance_scale))

    @property
    def library_key(self) -> tuple[Any, ...]:
        """What the compiled closed loop depends on (all but K̂(0)).

        Examples
        --------
        Points that differ only in K̂(0) share one compiled loop:

        >>> from ansmc.sweep import DesignPoint
        >>> DesignPoint(K0=0.0).library_key == DesignPoint(K0=4.0).library_key
        True
        >>> DesignPoint(lam=1e-3).library_key == DesignPoint().library_key
        False
        """
        return (self.controller, self.mode, self.lam, self.gamma, self.Phi, self.disturbance_scale, self.duration)


@dataclass(frozen=True)
class Panel:
    """A two-axis grid of design values, the others fixed (default: the paper's).

    Attributes
    ----------
    name : str
        File stem of its figure.
    x, y : str
        Keys of :data:`DESIGN_KEYS`.
    x_levels, y_levels : tuple of float
    fixed : dict
        Other design values of every run of the panel.

    Examples
    --------
    >>> from ansmc.sweep import MAP_PANELS, Panel
    >>> [panel.name for panel in MAP_PANELS]
    ['dead_zone_K0', 'rates', 'disturbance']
    >>> Panel("bad", "lam", (1.0,), "speed", (1.0,))
    Traceback (most recent call last):
    ...
    ValueError: panel bad: unknown design key 'speed'; known: lam, gamma, K0, Phi, disturbance_scale
    """

    name: str
    x: str
    x_levels: tuple[float, ...]
    y: str
    y_levels: tuple[float, ...]
    fixed: dict[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for key in (self.x, self.y, *self.fixed):
            if key not in DESIGN_KEYS:
                raise ValueError(f"panel {self.name}: unknown design key {key!r}; known: {', '.join(DESIGN_KEYS)}")
        if self.x == self.y or {self.x, self.y} & set(self.fixed):
            raise ValueError(f"panel {self.name}: the axes must differ and not be fixed")
        object.__setattr__(self, "x_levels", tuple(float(v) for v in self.x_levels))
        object.__setattr__(self, "y_levels", tuple(float(v) for v in self.y_levels))

    @property
    def others(self) -> dict[str, float]:
        """The design values off the axes: ``fixed``, else the paper's.

        Examples
        --------
        >>> from ansmc.sweep import Panel
        >>> Panel("rates", "gamma", (0.1, 1.0), "Phi", (50.0, 500.0), {"lam": 1e-4}).others
        {'lam': 0.0001, 'K0': 0.0, 'disturbance_scale': 1.0}
        """
        return {k: self.fixed.get(k, getattr(DesignPoint(), k)) for k in DESIGN_KEYS if k not in (self.x, self.y)}

    def point(self, mode: str, x: float, y: float, duration: float = 20.0) -> DesignPoint:
        """The run of this panel at ``x``, ``y`` in ``mode``.

        Examples
        --------
        >>> from ansmc.sweep import Panel
        >>> panel = Panel("dead_zone", "lam", (1e-3, 2.0), "K0", (0.0, 1.0))
        >>> point = panel.point("sampled", 1e-3, 1.0, duration=2.0)
        >>> point.mode, point.lam, point.K0, point.duration
        ('sampled', 0.001, 1.0, 2.0)
        """
        return DesignPoint(mode=mode, duration=duration, **{**self.fixed, self.x: x, self.y: y})

    def points(self, mode: str, duration: float = 20.0) -> list[DesignPoint]:
        """Every run of this panel in ``mode``, y-major.

        Examples
        --------
        >>> from ansmc.sweep import Panel
        >>> panel = Panel("dead_zone", "lam", (1e-3, 2.0), "K0", (0.0, 1.0))
        >>> [(p.lam, p.K0) for p in panel.points("continuous")]
        [(0.001, 0.0), (2.0, 0.0), (0.001, 1.0), (2.0, 1.0)]
        """
        return [self.point(mode, x, y, duration) for y in self.y_levels for x in self.x_levels]


#: The map of docs/lyapunov_map.md: the dead zone against K̂(0) (the two ways eq. 28 can hold),
#: the two adaptation rates with a small dead zone, and the disturbance against the dead zone.
MAP_PANELS = (
    Panel("dead_zone_K0", "lam", (1e-6, 1e-4, 1e-3, 1e-2, 2.0), "K0", (0.0, 0.5, 1.0, 2.0, 4.0)),
    Panel("rates", "gamma", (0.1, 1.0, 10.0), "Phi", (50.0, 500.0, 5000.0), {"lam": 1e-4}),
    Panel("disturbance", "disturbance_scale", (0.0, 1.0, 10.0), "lam", (1e-4, 2.0)),
)
#: What the test re-runs (short runs): the dead zone at K̂(0) = 0.
SMALL_PANELS = (Panel("dead_zone", "lam", (1e-3, 2.0), "K0", (0.0,)),)


def points(panels: Sequence[Panel], modes: Sequence[str] = MODES, duration: float = 20.0) -> list[DesignPoint]:
    """The distinct runs of ``panels`` in ``modes``, in panel order."""
    return list(dict.fromkeys(p for mode in modes for panel in panels for p in panel.points(mode, duration)))


def compile_count(design: Sequence[DesignPoint]) -> int:
    """Number of closed-loop libraries ``design`` needs (K̂(0) is free)."""
    return len({p.library_key for p in design})


def evaluate(geom: Geometry, point: DesignPoint) -> dict[str, Any]:
    """One run of the map and its row: the point, the V̇ share, E and chattering per joint,
    the paper's claim, ζ_N and K̂; a run that diverges has ``diverged`` True and None metrics."""
    row: dict[str, Any] = dataclasses.asdict(point)
    try:
        result = simulate(geom, point.scenario(), backend="c")
    except FloatingPointError:
        return {**row, "diverged": True, "fraction_vdot_nonpositive": None,
                **{f"{k}_{i + 1}": None for k in ("rms", "chattering") for i in range(3)},
                "rms": None, "chattering": None}
    report = lyapunov_monitor(geom, result)
    cert = check_certificate(report)
    rms = rms_errors(result.t, result.e)
    chat = total_variation_rate(result.t, result.signals["tau"])
    K = result.controller_state("K")
    outside = np.any(np.abs(result.signals["s"]) > point.lam, axis=1)
    row.update({"diverged": False, "fraction_vdot_nonpositive": report.fraction_nonpositive,
                "paper_claim_holds": cert.holds, "n_violations": int(np.sum(cert.violations)),
                **{f"rms_{i + 1}": rms[i] for i in range(3)}, "rms": float(np.sqrt(np.mean(np.square(rms)))),
                **{f"chattering_{i + 1}": chat[i] for i in range(3)}, "chattering": float(np.mean(chat)),
                "zeta_N_max": float(np.max(report.zeta_N)), "K_hat_max": float(np.max(K)),
                "K_hat_end_min": float(np.min(K[-1])), "fraction_adapting": float(np.mean(outside))})
    return row


def run_map(geom: Geometry, panels: Sequence[Panel], out: Path, modes: Sequence[str] = MODES,
            duration: float = 20.0, workers: int | None = None) -> tuple[list[dict[str, Any]], list[Path]]:
    """Run every point of ``panels`` and write ``out/map.json`` and one figure per panel.

    Parameters
    ----------
    workers : int, optional
        Processes (default: all cores); 1 runs in this process.

    Returns
    -------
    rows : list of dict
        One per distinct point, in :func:`points` order.
    files : list of Path

    Examples
    --------
    It compiles the closed loop of each distinct point (the test re-runs ``SMALL_PANELS``)::

        rows, files = run_map(ansmc.Geometry.table_i(), SMALL_PANELS, Path("map"), duration=2.0)

    >>> from ansmc.sweep import run_map
    >>> from ansmc.sweep.certificate import SMALL_PANELS, compile_count, points
    >>> design = points(SMALL_PANELS, duration=2.0)
    >>> len(design), compile_count(design)          # runs, compiled loops
    (4, 4)
    """
    design = points(panels, modes, duration)
    workers = workers or os.cpu_count() or 1
    run = partial(evaluate, geom)
    if workers == 1:
        rows = [run(p) for p in design]
    else:
        with process_pool(workers) as pool:
            rows = list(pool.map(run, design))
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "map.json"
    data = {"panels": [dataclasses.asdict(p) for p in panels], "modes": list(modes), "duration": duration,
            "compiled_libraries": compile_count(design), "machine": machine(), "rows": rows}
    write_json(path, data)
    files = [path]
    for panel in panels:
        files.append(design_maps(rows, panel.name, panel.x, panel.x_levels, panel.y, panel.y_levels,
                                 panel.others, modes, LABELS, out))
    return rows, files


def _cell(rows: Sequence[dict[str, Any]], point: DesignPoint) -> dict[str, Any]:
    key = dataclasses.asdict(point)
    return next(r for r in rows if all(r[k] == v for k, v in key.items()))


#: A share of samples with V̇ ≤ tol at least this counts as "the certificate holds" in the findings.
HOLDS = 0.99


def _find(rows: Sequence[dict[str, Any]], **values: Any) -> list[dict[str, Any]]:
    """Rows with these design values and the paper's (DesignPoint defaults) for the others."""
    want = {**{k: getattr(DesignPoint(), k) for k in DESIGN_KEYS}, **values}
    return [r for r in rows if all(r[k] == v for k, v in want.items())]


def _ratio(row: dict[str, Any], ref: dict[str, Any], key: str) -> float:
    return max(row[f"{key}_{i}"] / ref[f"{key}_{i}"] for i in (1, 2, 3))


def map_findings(rows: Sequence[dict[str, Any]], modes: Sequence[str] = MODES) -> str:
    """What a map shows, in sentences computed from its rows (each only when the map has its runs)."""
    text = []
    paper = {m: _find(rows, mode=m) for m in modes}
    if not all(paper.values()):
        return ""
    ref = {m: paper[m][0] for m in modes}
    text.append("At the paper's point (λ = 2, K̂(0) = 0) V̇ ≤ tol on " + ", ".join(
        f"{ref[m]['fraction_vdot_nonpositive']:.1%} ({m})" for m in modes) + " of the samples.")
    lams = sorted({r["lam"] for r in rows if _find([r], mode=r["mode"], lam=r["lam"])})
    holding = [lam for lam in lams if all(r["fraction_vdot_nonpositive"] is not None
                                         and r["fraction_vdot_nonpositive"] >= HOLDS
                                         for m in modes for r in _find(rows, mode=m, lam=lam))]
    if holding and holding[0] == lams[0]:
        upto = max(lam for lam in holding if all(x in holding for x in lams if x <= lam))
        cost = [_find(rows, mode=m, lam=lam)[0] for m in modes for lam in lams if lam <= upto]
        shares = {lam: ", ".join(f"{_find(rows, mode=m, lam=lam)[0]['fraction_vdot_nonpositive']:.0%}" for m in modes)
                  for lam in lams if upto < lam < 2.0}
        partial = [f"{lam:g} ({share})" for lam, share in shares.items()]
        adapting = min(r["fraction_adapting"] for r in cost)
        text.append(f"Shrinking the dead zone to λ ≤ {upto:g} rad/s (|s| > λ on {adapting:.0%} of the samples, so K̂ "
                    f"adapts and eq. (27) becomes eq. (28)) makes V̇ ≤ tol on at least {HOLDS:.0%} of the "
                    f"samples in both modes, at no cost: E within {max(_ratio(r, ref[r['mode']], 'rms') for r in cost):.2f}× "
                    f"and chattering within {max(_ratio(r, ref[r['mode']], 'chattering') for r in cost):.2f}× of the "
                    "paper's point" + (f"; larger dead zones fall back: λ = {', '.join(partial)}." if partial else "."))
    k0s = sorted({r["K0"] for r in rows if _find([r], mode=r["mode"], K0=r["K0"])})
    strong = [k for k in k0s if all(r["fraction_vdot_nonpositive"] is not None and r["fraction_vdot_nonpositive"] >= HOLDS
                                    for m in modes for r in _find(rows, mode=m, K0=k))]
    if strong and strong[0] > 0:
        k = strong[0]
        cost = {m: _find(rows, mode=m, K0=k)[0] for m in modes}
        zeta = max(r["zeta_N_max"] for r in paper.values() for r in r)
        text.append(f"With the paper's dead zone, a switching gain that dominates the residual from the start, "
                    f"K̂(0) ≥ {k:g} N m (ζ_N ≤ {zeta:.2f} N m at the paper's point), makes it hold too, at "
                    + ", ".join(f"{_ratio(cost[m], ref[m], 'chattering'):.0f}× the chattering and "
                                f"{_ratio(cost[m], ref[m], 'rms'):.1f}× the error ({m})" for m in modes) + ".")
    diverged = [r for r in rows if r["diverged"]]
    if diverged:
        text.append("Diverged: " + "; ".join(
            f"{r['mode']} with " + ", ".join(f"{k} = {r[k]:g}" for k in DESIGN_KEYS
                                              if r[k] != getattr(DesignPoint(), k)) for r in diverged) + ".")
    return " ".join(text)


def map_markdown(rows: Sequence[dict[str, Any]], panels: Sequence[Panel], modes: Sequence[str] = MODES,
                 duration: float = 20.0, figure_dir: str = "") -> str:
    """Markdown of a map: what it shows (:func:`map_findings`), then per panel a table (one row per
    point: V̇ share in each mode, E and chattering) and its figure.

    Examples
    --------
    The committed map of docs/lyapunov_map.md, read back:

    >>> import json
    >>> from pathlib import Path
    >>> import ansmc
    >>> from ansmc.sweep import MAP_PANELS, map_markdown
    >>> data = json.loads((Path(ansmc.__file__).parents[2] / "docs" / "lyapunov_map" / "map.json").read_text())
    >>> text = map_markdown(data["rows"], MAP_PANELS[:1], duration=data["duration"])
    >>> [line for line in text.splitlines() if line.startswith("| 0 | 1e-06 |")][0][:40]
    '| 0 | 1e-06 | 100.0% | 7.89e-06, 8.11e-0'
    """
    findings = map_findings(rows, modes)
    lines = [findings, ""] if findings else []
    for panel in panels:
        fixed = ", ".join(f"{LABELS[k]} = {v:g}" for k, v in panel.fixed.items()) or "the paper's other values"
        lines += [f"**{LABELS[panel.y]} × {LABELS[panel.x]}** ({fixed}):", "",
                  f"| {panel.y} | {panel.x} | " + " | ".join(
                      f"V̇ ≤ tol, {m} | E (rad), {m} | chattering (N m/s), {m}" for m in modes) + " |",
                  "|---|---|" + "---|---|---|" * len(modes)]
        for y in panel.y_levels:
            for x in panel.x_levels:
                cells = []
                for mode in modes:
                    r = _cell(rows, panel.point(mode, x, y, duration))
                    if r["diverged"]:
                        cells += ["diverged", "–", "–"]
                    else:
                        cells += [f"{r['fraction_vdot_nonpositive']:.1%}",
                                  ", ".join(f"{r[f'rms_{i}']:.2e}" for i in (1, 2, 3)), f"{r['chattering']:.3g}"]
                lines.append(f"| {y:g} | {x:g} | " + " | ".join(cells) + " |")
        lines += ["", f"![{panel.name}]({figure_dir}{panel.name}.png)", ""]
    return "\n".join(lines)
