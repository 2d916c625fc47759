"""Figure of a Lyapunov report (:mod:`ansmc.analysis.lyapunov`).

:func:`write_lyapunov` writes ``lyapunov.json`` and these figures. :func:`lyapunov_figure` draws, for one run, V and its three terms (log scale), V̇ with the
intervals where V̇ > tol shaded, and the terms of eq. (27) that V̇ is made of. Like
:mod:`ansmc.analysis.figures` it uses the object-oriented API on the Agg canvas only.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import partial
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import PolyCollection
from matplotlib.figure import Figure

from ansmc.analysis.figures import (DPI, FigureJob, disturbance_onset, figure_title, mark_onset, new_figure, panel_title,
                                    render_figures)
from ansmc.analysis.lyapunov import LyapunovReport, lyapunov_data
from ansmc.controllers import get
from ansmc.outputs import write_json

__all__ = ["DPI", "lyapunov_figure", "lyapunov_jobs", "write_lyapunov"]

#: Colours of V's terms and of the eq. (27) terms.
TERM_COLORS = {"sliding": "#1f77b4", "weights": "#9467bd", "gain": "#8c564b", "residual": "#d62728",
               "damping": "#2ca02c", "switching": "#ff7f0e"}
#: Names of the terms in the legends, for the neural controllers and for ``smc`` (no network: ζ = f,
#: switching gain κ).
TERM_LABELS = {"sliding": "½ sᵀM̂s", "weights": "½ tr(W̃Φ⁻¹W̃ᵀ)", "gain": "½ K̃ᵀγ⁻¹K̃",
               "residual": "sᵀζ (network residual)", "damping": "−sᵀHs", "switching": "−K̂ᵀ|s|",
               "gain_rate": "−K̃ᵀγ⁻¹ dK̂/dt (dead zone)"}
SMC_LABELS = {**TERM_LABELS, "residual": "sᵀf (lumped uncertainty)", "switching": "−κᵀ|s|"}
#: The rate equation in the title of the third panel.
RATE_EQUATION = {True: "V̇ = ½sᵀ(dM̂/dt − 2Ĉ)s + sᵀζ − K̂ᵀ|s| − sᵀHs + W̃ term − K̃ᵀγ⁻¹dK̂/dt",
                 False: "V̇ = ½sᵀ(dM̂/dt − 2Ĉ)s + sᵀf − κᵀ|s| − sᵀHs"}
#: Minimum drawn width of a violation interval, as a fraction of the time axis.
MIN_SPAN = 0.002
#: The eq. (27) terms that vanish in theory: their size is written, not drawn.
ROUNDING_TERMS = ("skew", "weights", "regularisation")


def _linthresh(*series: np.ndarray) -> float:
    """Linear range of a symlog axis: a tenth of the smallest median magnitude of the series."""
    medians = [np.median(np.abs(v[v != 0])) for v in series if np.any(v != 0)]
    return float(0.1 * min(medians)) if medians else 1.0


def _symlog(ax: Axes, linthresh: float, values: list[np.ndarray]) -> None:
    """Symmetric log y axis with ticks at 0 and at most 5 decades on each side of it."""
    ax.set_yscale("symlog", linthresh=linthresh)
    top = max(float(np.max(np.abs(v))) for v in values)
    low, high = np.ceil(np.log10(linthresh)) + 1, np.ceil(np.log10(top))
    decades = 10.0 ** np.arange(high, low - 1, -np.ceil((high - low + 1) / 5))[::-1]
    ax.set_yticks(np.concatenate([-decades[::-1], [0.0], decades]))


def _shade(ax: Axes, report: LyapunovReport, label: bool) -> None:
    """Shade the violation intervals, each at least MIN_SPAN of the time axis wide (to stay visible).

    One collection of rectangles (x in data, y over the whole axes), not a patch per interval:
    a run of the paper's SMC has about 400 intervals, and 400 patches took half the figure's time.
    """
    h = report.result.scenario.h
    width = max(h, MIN_SPAN * (report.t[-1] - report.t[0]))
    spans = [(v.start, max(v.end + h, v.start + width)) for v in report.violations]
    if spans:
        ax.add_collection(PolyCollection([[(a, 0.0), (a, 1.0), (b, 1.0), (b, 0.0)] for a, b in spans],
                                         transform=ax.get_xaxis_transform(), facecolor="#d62728", alpha=0.15,
                                         linewidth=0, label="V̇ > tol (shaded)" if label else None),
                          autolim=False)


def lyapunov_figure(report: LyapunovReport) -> Figure:
    """V, V̇ and the terms of eq. (27) along one run.

    Parameters
    ----------
    report : LyapunovReport

    Returns
    -------
    matplotlib.figure.Figure
        Three panels sharing the time axis: V and its terms (J, log scale); V̇ (W, symmetric
        log scale) with the violation intervals shaded; the non-vanishing terms of eq. (27)
        (W, symmetric log scale), with the size of the vanishing ones in the legend.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.analysis import lyapunov_figure, lyapunov_monitor
    >>> from ansmc.sim import Scenario
    >>> fig = lyapunov_figure(lyapunov_monitor(ansmc.Geometry.table_i(), Scenario(controller="smc", duration=0.2)))
    >>> len(fig.axes), [ax.get_yscale() for ax in fig.axes]
    (3, ['log', 'symlog', 'symlog'])
    """
    sc = report.result.scenario
    t = report.t
    neural = report.W_star is not None
    labels = TERM_LABELS if neural else SMC_LABELS
    onset = disturbance_onset(report.result)
    fig = new_figure(13.0, 9.5, margins=(0.80, 2.015, 0.486, 0.474), grid=(3, 1), gaps=(0.0, 0.365))
    ax_v, ax_dv, ax_terms = fig.subplots(3, 1, sharex=True)

    ax_v.semilogy(t, report.V, color="black", linewidth=1.6, label="V")
    for name, values in report.V_terms.items():
        if np.any(values > 0):
            ax_v.semilogy(t, np.where(values > 0, values, np.nan), color=TERM_COLORS[name], linewidth=1.0,
                          label=labels[name])
    ax_v.set_ylabel("V and its terms (J)")
    panel_title(ax_v, "Lyapunov function of eq. (23)", loc="left", fontsize=10)

    thresh = _linthresh(report.V_dot)
    ax_dv.plot(t, report.V_dot, color=get(sc.controller).color, linewidth=0.8, label="V̇ (AD)")
    ax_dv.axhline(0.0, color="0.3", linewidth=0.6)
    _symlog(ax_dv, thresh, [report.V_dot])
    _shade(ax_dv, report, label=True)
    ax_dv.set_ylabel("V̇ (W)")
    panel_title(ax_dv, f"V̇ ≤ {report.tol:g} W on {report.fraction_nonpositive:.1%} of the samples; "
                    f"{len(report.violations)} intervals with V̇ > tol (shaded); linear within ±{thresh:.1g} W",
                    loc="left", fontsize=10)

    drawn = [name for name in ("residual", "damping", "switching", "gain") if np.any(report.rate_terms[name] != 0)]
    for name in drawn:
        ax_terms.plot(t, report.rate_terms[name], color=TERM_COLORS[name], linewidth=0.8,
                      label=labels["gain_rate" if name == "gain" else name])
    small = "\n".join(f"  {name}: {np.max(np.abs(report.rate_terms[name])):.0e}" for name in ROUNDING_TERMS
                      if neural or name != "weights")
    ax_terms.plot([], [], " ", label=f"not drawn, max |term| (W):\n{small}")
    ax_terms.axhline(0.0, color="0.3", linewidth=0.6)
    terms_thresh = _linthresh(*(report.rate_terms[name] for name in drawn))
    _symlog(ax_terms, terms_thresh, [report.rate_terms[name] for name in drawn])
    _shade(ax_terms, report, label=False)
    ax_terms.set_ylabel("terms of eq. (27) (W)")
    ax_terms.set_xlabel("t (s)")
    panel_title(ax_terms, f"{RATE_EQUATION[neural]}; linear within ±{terms_thresh:.1g} W", loc="left", fontsize=10)

    for i, ax in enumerate((ax_v, ax_dv, ax_terms)):
        mark_onset(ax, onset, t[-1], label=i == 1)
        ax.grid(True, which="major", alpha=0.3)
        ax.legend(loc="upper left", bbox_to_anchor=(1.005, 1.0), fontsize=8, framealpha=0.9)
    ax_terms.set_xlim(t[0], t[-1])
    figure_title(fig, f"Lyapunov monitor: {get(sc.controller).title}, {sc.mode} mode, "
                      f"ζ_N = [{', '.join(f'{z:.2f}' for z in report.zeta_N)}] N m", fontsize=12)
    return fig


#: CPU seconds of one monitor figure (0.36-0.48 s for the paper's three, 130 dpi, 2026-12-16), for
#: the order in which :func:`ansmc.analysis.figures.render_figures` starts its jobs.
LYAPUNOV_FIGURE_SECONDS = 0.41


def lyapunov_jobs(reports: Mapping[str, LyapunovReport], out_dir: str | Path) -> list[FigureJob]:
    """``lyapunov_<controller>.png`` of each report, as jobs for :func:`ansmc.analysis.figures.render_figures`."""
    return [FigureJob(partial(lyapunov_figure, report), Path(out_dir) / f"lyapunov_{name}.png", LYAPUNOV_FIGURE_SECONDS)
            for name, report in reports.items()]


def write_lyapunov(reports: Mapping[str, LyapunovReport], out_dir: str | Path, figures: bool = True) -> list[Path]:
    """Write ``lyapunov.json`` and one figure per controller into ``out_dir`` (created if needed).

    Parameters
    ----------
    reports : Mapping[str, LyapunovReport]
        ``{controller_name: report}``, all of one mode.
    out_dir : str or Path
    figures : bool
        False: only ``lyapunov.json`` (the figures' jobs are :func:`lyapunov_jobs`, for one pool
        with other figures).

    Returns
    -------
    list of Path
        ``lyapunov.json``, then ``lyapunov_<controller>.png`` in the order of ``reports``.

    Raises
    ------
    ValueError
        As :func:`ansmc.analysis.lyapunov.lyapunov_data` (one mode, each key its report's controller).

    Examples
    --------
    >>> import json
    >>> import ansmc
    >>> from ansmc.analysis import lyapunov_monitor, write_lyapunov
    >>> from ansmc.sim import Scenario
    >>> report = lyapunov_monitor(ansmc.Geometry.table_i(), Scenario(controller="smc", duration=1.0))
    >>> [path.as_posix() for path in write_lyapunov({"smc": report}, "lyapunov", figures=False)]
    ['lyapunov/lyapunov.json']
    >>> from pathlib import Path
    >>> list(json.loads(Path("lyapunov/lyapunov.json").read_text()))[:3]
    ['mode', 'definition', 'controllers']
    """
    data = lyapunov_data(reports)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    path = write_json(out / "lyapunov.json", data)
    return [path, *(render_figures(lyapunov_jobs(reports, out)) if figures else [])]
