"""The paper's Figs. 5-10 from simulation runs (section IV).

Every function takes a mapping ``{controller_name: SimResult}`` (any registered
controllers: the paper's ``smc``, ``ansmc_pid``, ``ansmc_itsm`` and the others, in the
registry's order, each in its registered colour with its label) and the robot geometry, and returns a
:class:`matplotlib.figure.Figure` built with the object-oriented API on the Agg
canvas: nothing touches ``pyplot``'s global state, so calls are independent and
safe in tests and batch runs. :func:`save_figures` writes all six as PNG files.

| function | file | paper caption |
|---|---|---|
| :func:`fig5_xy` | ``fig5_xy.png`` | desired and actual XY path of the platform, zoom on the reaching phase |
| :func:`fig6_phi` | ``fig6_phi.png`` | desired and actual platform angle phi(t), zoom on the first second |
| :func:`fig7_errors` | ``fig7_errors.png`` | joint errors abs(e_i(t)), log scale, zoom on the first second |
| :func:`fig8_torques` | ``fig8_torques.png`` | control torques tau_i(t), zoom after the disturbance onset |
| :func:`fig9_uncertainty` | ``fig9_uncertainty.png`` | network estimate f_hat against the true lumped uncertainty f |
| :func:`fig10_gains` | ``fig10_gains.png`` | adaptive sliding gains K_hat_i(t), and abs(s_i) against lambda_i |

Figs. 9 and 10 exist only for the neural controllers (:func:`is_neural`: a state with
network weights ``W`` and an adaptive gain ``K``, as ``ansmc_pid`` and ``ansmc_itsm``); the
other results passed to them are ignored.
"""

from __future__ import annotations

import gc
import io
from functools import partial
from pathlib import Path
from typing import Any, BinaryIO, Callable, Mapping, NamedTuple

import numpy as np
from matplotlib.axes import Axes
from matplotlib.axis import Axis
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import NullLocator

from ansmc.controllers import get, names
from ansmc.geometry import Geometry
from ansmc.interrupts import forks_in_parallel, process_pool, usable_cores
from ansmc.sim.closed_loop import SimResult

__all__ = [
    "FIGURES",
    "FigureSpec",
    "fig5_xy",
    "fig6_phi",
    "fig7_errors",
    "fig8_torques",
    "fig9_uncertainty",
    "fig10_gains",
    "is_neural",
    "FigureJob",
    "decimate_lines",
    "lighten_ticks",
    "figure_jobs",
    "render_figures",
    "save_figure",
    "envelope_indices",
    "figure_legend",
    "figure_title",
    "new_figure",
    "panel_title",
    "save_figures",
    "warm_up",
]
#: Line style of the desired trajectory.
DESIRED = {"color": "black", "linestyle": "--", "linewidth": 1.2, "label": "desired"}

DPI = 130
#: Default disturbance onset, s, when a result does not carry one (conventions §5).
ONSET = 8.0
#: Floor for abs(e) on the log axes of Fig. 7 (rad): exact zeros cannot be drawn.
ERROR_FLOOR = 1e-12
#: Short window after the disturbance onset for the chattering insets of Fig. 8, s.
CHATTER_WINDOW = 0.1
#: Reaching phase of the zoom panels, s.
REACH = 0.5

Results = Mapping[str, SimResult]


# --------------------------------------------------------------------------- helpers

#: Gap between the figure's top edge and its title, in.
TITLE_PAD = 0.04


def new_figure(width: float, height: float, margins: tuple[float, float, float, float],
               grid: tuple[int, int] = (1, 1), gaps: tuple[float, float] = (0.0, 0.0)) -> Figure:
    """An empty figure on the Agg canvas with a fixed layout, every length in inches.

    The layout is set once here, for the subplots added afterwards: no layout engine runs
    when the figure is drawn (the constrained layout spent half of the drawing time on
    these figures). The margins and gaps reproduce what the constrained layout chose for
    the paper's runs, in inches, so the figures keep their look at any size.

    Parameters
    ----------
    width, height : float
        Figure size, in.
    margins : (left, right, top, bottom)
        From the figure's edges to the subplot grid, in.
    grid : (rows, columns)
        Of the subplot grid the figure will get (``fig.subplots`` or ``fig.add_gridspec``).
    gaps : (between columns, between rows)
        In.
    """
    fig = Figure(figsize=(width, height))
    FigureCanvasAgg(fig)
    left, right, top, bottom = margins
    (rows, cols), (w_gap, h_gap) = grid, gaps
    cell_w = (width - left - right - (cols - 1) * w_gap) / cols
    cell_h = (height - top - bottom - (rows - 1) * h_gap) / rows
    fig.subplots_adjust(left=left / width, right=1.0 - right / width, top=1.0 - top / height,
                        bottom=bottom / height, wspace=w_gap / cell_w, hspace=h_gap / cell_h)
    return fig


def figure_legend(fig: Figure, handles: list, labels: list[str], ncol: int, fontsize: float = 9) -> None:
    """A legend centred under the subplots, at the figure's bottom edge."""
    fig.legend(handles, labels, loc="lower center", bbox_to_anchor=(0.5, 0.0), ncol=ncol, fontsize=fontsize,
               borderaxespad=0.3)


def envelope_indices(x: np.ndarray, y: np.ndarray, x0: float, x1: float, columns: int) -> np.ndarray:
    """Indices of the points of a line that draw it the same at ``columns`` pixel columns over [x0, x1].

    Per column (M4 decimation): the first and the last point, and the ones with the smallest and
    the largest y, in their order along the line; a non-finite y (a gap) is kept as it is. A line
    drawn through these points has the exact min/max envelope of the whole line in every column
    and the same segments between columns: it inks the same pixel columns, each as high and as low
    to within the antialiased edge of a join (3 px at most in ``test_decimated_lines_draw_the_same_line``).

    Parameters
    ----------
    x : numpy.ndarray, (n,)
        Non-decreasing.
    y : numpy.ndarray, (n,)
    x0, x1 : float
        The x range that the ``columns`` span.
    columns : int

    Returns
    -------
    numpy.ndarray of int
        Increasing indices into x and y.
    """
    n = x.size
    column = np.floor((x - x0) * (columns / (x1 - x0)))
    gap = ~np.isfinite(y)
    new = np.ones(n, dtype=bool)
    new[1:] = (column[1:] != column[:-1]) | gap[1:] | gap[:-1]
    starts = np.flatnonzero(new)
    ends = np.append(starts[1:], n) - 1
    group = np.cumsum(new)
    order = np.lexsort((np.where(gap, 0.0, y), group))
    return np.unique(np.concatenate([starts, ends, order[starts], order[ends]]))


def decimate_lines(fig: Figure, dpi: float, oversample: float = 2.0) -> None:
    """Reduce every long line of ``fig`` to its per-pixel envelope (:func:`envelope_indices`) before drawing.

    Lines without markers whose x is non-decreasing and that have more than 4 points per pixel
    column of their axes (at ``dpi``, ``oversample`` columns per pixel) are replaced by the points
    of their envelope over the axes' x range: the picture is the same to the antialiased edges and a
    20,000-sample line becomes a few thousand points. The layout must be final (the axes' widths are read).
    """
    for ax in fig.axes:
        if ax.get_xscale() != "linear":
            continue
        width = ax.get_position().width * fig.get_figwidth() * dpi * oversample
        x0, x1 = ax.get_xlim()
        for line in ax.get_lines():
            if line.get_marker() not in (None, "", "None", " ", "none"):
                continue
            x, y = (np.asarray(v, dtype=float) for v in line.get_data())
            if x.ndim != 1 or x.size <= 4 * width or x.size != y.size or not np.all(np.diff(x) >= 0):
                continue
            keep = envelope_indices(x, y, x0, x1, max(int(np.ceil(width)), 1))
            line.set_data(x[keep], y[keep])


def lighten_ticks(fig: Figure) -> None:
    """Draw the same tick marks and labels of ``fig`` with fewer matplotlib objects; call it last, before drawing.

    matplotlib makes five artists per tick (two marks, two labels, a grid line) and lays out
    every axis label by measuring the tick labels of its axis again. On these figures that is
    most of the drawing time, so:

    * the minor ticks of an axis (the log axes' 2-9 subdivisions: some 150 ticks in each of
      Figs. 7 and 10) become one line of tick-mark markers, at the same places, with the same
      marker, size, width, colour and transform, when they have no label and no grid line;
    * an axis whose label is empty is not laid out (nothing of it is drawn).

    The pixels are the same (the PNGs of ``ansmc reproduce`` compared pixel by pixel). The
    limits must be final: the minor ticks' places are taken from them.
    """
    merged = []
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            if not axis.label.get_text():
                axis.set_label_coords(*axis.label.get_position())
            if isinstance(axis.get_minor_locator(), NullLocator):
                continue
            places = _minor_places(axis)
            tick = axis.get_minor_ticks(1)[0]
            labelled = tick.label1.get_visible() or tick.label2.get_visible()
            if tick.gridline.get_visible() or (labelled and any(axis.get_minor_formatter().format_ticks(places))):
                continue
            for mark in (tick.tick1line, tick.tick2line):
                if mark.get_visible():
                    # A mark's other coordinate is in axes units, 0 or 1 (its side of the axes).
                    side = np.full(places.size, (mark.get_xdata() if axis is ax.yaxis else mark.get_ydata())[0],
                                   dtype=float)
                    marks = Line2D(*((side, places) if axis is ax.yaxis else (places, side)))
                    marks.update_from(mark)
                    # Drawn right after the axes' Axis artists, as their own ticks are (grid lines of
                    # the other axis and spines composite over them in the same order).
                    marks.set(transform=mark.get_transform(), clip_on=False,
                              zorder=float(np.nextafter(axis.get_zorder(), np.inf)))
                    ax.add_artist(marks)
            merged.append(axis)
    # Shared axes share their locators: the minor ones go only once every axis has its marks.
    for axis in merged:
        axis.set_minor_locator(NullLocator())


def _minor_places(axis: Axis) -> np.ndarray:
    """The minor tick places that ``axis`` draws: those in its view, as matplotlib selects them
    (closeness 1e-10 relative in the scale's coordinates)."""
    places = np.asarray(axis.get_minorticklocs(), dtype=float)
    scale = axis.get_transform()
    lo, hi = np.sort(scale.transform(np.asarray(axis.get_view_interval(), dtype=float)))
    scaled = scale.transform(places)
    tol = 1e-10 * max(abs(lo), abs(hi), hi - lo)
    return places[(scaled >= lo - tol) & (scaled <= hi + tol)]


def is_neural(result: SimResult) -> bool:
    """Whether the run's controller has network weights ``W`` and an adaptive gain ``K`` (Figs. 9, 10).

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.analysis import is_neural
    >>> from ansmc.sim import Scenario, simulate
    >>> geom = ansmc.Geometry.table_i()
    >>> is_neural(simulate(geom, Scenario(duration=0.01))), is_neural(simulate(geom, Scenario(controller="smc", duration=0.01)))
    (True, False)
    """
    return {"W", "K"} <= set(result.controller.layout)


def _ordered(results: Results, neural: bool = False) -> list[tuple[str, SimResult]]:
    """The results in the registry's order (the paper's first), only the neural ones with
    ``neural``; unregistered names are an error."""
    if not isinstance(results, Mapping):
        raise TypeError(f"results must be a mapping {{controller_name: SimResult}}, got {type(results).__name__}")
    order = names()
    unknown = [name for name in results if name not in order]
    if unknown:
        raise ValueError(f"unknown controller name(s) {', '.join(map(repr, unknown))}; expected some of {', '.join(order)}")
    for name, result in results.items():
        actual = getattr(getattr(result, "scenario", None), "controller", None)
        if actual != name:
            raise ValueError(f"results[{name!r}] is a run of controller {actual!r}, not {name!r}")
    chosen = [(name, results[name]) for name in order if name in results and (not neural or is_neural(results[name]))]
    if not chosen:
        raise ValueError("no results to plot: need at least one " + ("neural controller (a state with W and K), "
                         if neural else "run, ") + f"got {', '.join(results) or 'none'}")
    return chosen


def _reference(results: list[tuple[str, SimResult]]) -> SimResult:
    """The result with the longest time axis (the desired trajectory is drawn from it)."""
    return max((r for _, r in results), key=lambda r: r.t[-1])


def disturbance_onset(result: SimResult) -> float | None:
    """Disturbance onset of a run, s, or None if it has no disturbance."""
    plant = getattr(result.scenario, "plant", None)
    if plant is None:
        return ONSET
    return float(plant.disturbance_onset) if plant.disturbance else None


def mark_onset(ax: Axes, onset: float | None, t_end: float, label: bool = False) -> None:
    if onset is not None and onset <= t_end:
        ax.axvline(onset, color="0.4", linestyle=":", linewidth=1.0,
                   label=f"disturbance onset t = {onset:g} s" if label else None)


def _window(t: np.ndarray, t0: float, t1: float) -> np.ndarray:
    return (t >= t0 - 1e-12) & (t <= t1 + 1e-12)


def _limits(values: list[np.ndarray], pad: float = 0.08, min_span: float = 0.0) -> tuple[float, float]:
    """Padded (lo, hi) over finite values."""
    data = np.concatenate([np.ravel(v) for v in values])
    data = data[np.isfinite(data)]
    if data.size == 0:
        return -1.0, 1.0
    lo, hi = float(data.min()), float(data.max())
    span = max(hi - lo, min_span, 1e-12 * max(1.0, abs(lo), abs(hi)))
    mid = 0.5 * (lo + hi)
    half = 0.5 * span * (1 + 2 * pad)
    return mid - half, mid + half


def _desired_poses(result: SimResult, geom: Geometry) -> np.ndarray:
    return result.scenario.trajectory.poses(geom, result.t)


def figure_title(fig: Figure, text: str, fontsize: float = 13) -> None:
    """The figure's title, its top :data:`TITLE_PAD` below the top edge."""
    fig.suptitle(text, fontsize=fontsize, y=1.0 - TITLE_PAD / fig.get_figheight())


def panel_title(ax: Axes, text: str, **kwargs: Any) -> None:
    """``ax.set_title(text, **kwargs)`` at the fixed height y = 1 (plus the title's pad).

    Left to itself, matplotlib places a title when the figure is drawn by measuring every tick
    label of the axes, to lift the title above top ticks or an offset text: a third of the
    drawing time of these figures. Their panels have neither, so the fixed height draws the
    same pixels. A panel with an offset text (``ticklabel_format(style="sci")``) keeps
    ``ax.set_title``.
    """
    ax.set_title(text, y=1.0, **kwargs)


def _title(fig: Figure, number: int, text: str) -> None:
    figure_title(fig, f"Fig. {number} \u2013 {text}")


# --------------------------------------------------------------------------- Fig. 5

def fig5_xy(results: Results, geom: Geometry, reach: float = REACH) -> Figure:
    """Fig. 5: desired and actual XY path of the platform point P.

    Left: the whole run, equal aspect. Right: zoom on the reaching phase
    ``0 <= t <= reach`` from the home start to the circle.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.sim import Scenario, simulate
    >>> geom = ansmc.Geometry.table_i()
    >>> results = {"ansmc_itsm": simulate(geom, Scenario(duration=0.3))}      # 0.3 s of the paper's run
    >>> from ansmc.analysis import fig5_xy
    >>> fig = fig5_xy(results, geom)
    >>> fig.get_size_inches().tolist(), fig.axes[0].get_xlabel()       # inches
    ([12.0, 6.6], 'x (m)')
    """
    runs = _ordered(results)
    ref = _reference(runs)
    fig = new_figure(12.0, 6.6, margins=(0.69, 0.23, 0.52, 0.04), grid=(2, 2), gaps=(1.04, 0.52))
    grid = fig.add_gridspec(2, 2, height_ratios=[1.0, 0.1])
    ax, zoom = fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1])
    key = fig.add_subplot(grid[1, :])     # holds the legend: an "outside" figure legend overlaps square axes
    key.axis("off")
    desired = _desired_poses(ref, geom)
    ticks = np.arange(1, 6) * reach / 5          # equal-time markers in the zoom
    for name, r in runs:
        ax.plot(r.X[:, 0], r.X[:, 1], color=get(name).color, linewidth=1.1, label=get(name).title)
        w = _window(r.t, 0, 2 * reach)
        zoom.plot(r.X[w, 0], r.X[w, 1], color=get(name).color, linewidth=1.3, label=get(name).title)
        k = np.searchsorted(r.t, ticks - 1e-12)
        k = k[k < r.t.size]
        zoom.plot(r.X[k, 0], r.X[k, 1], marker="o", markersize=4, linestyle="none", color=get(name).color)
    # The desired path on top, so it shows where the lines converge onto it.
    ax.plot(desired[:, 0], desired[:, 1], zorder=5, **DESIRED)
    w = _window(ref.t, 0, 2 * reach)
    zoom.plot(desired[w, 0], desired[w, 1], zorder=5, **DESIRED)
    k = np.searchsorted(ref.t, ticks - 1e-12)
    k = k[k < ref.t.size]
    zoom.plot(desired[k, 0], desired[k, 1], marker="o", markersize=4, linestyle="none", color="black", zorder=6,
              label=f"positions at t = {ticks[0]:g}, {ticks[1]:g}, \u2026, {ticks[-1]:g} s")
    home = np.asarray(geom.home, dtype=float)
    for a in (ax, zoom):
        a.plot(home[0], home[1], marker="s", color="black", markersize=6, linestyle="none", label="home (start)",
               zorder=6)
    d0 = desired[0]
    zoom.plot(d0[0], d0[1], marker="x", color="black", markersize=9, linestyle="none", label="desired at t = 0",
              zorder=6)
    # Zoom window: the actual paths and the desired arc over the reaching phase.
    pts_x, pts_y = [home[0:1], desired[_window(ref.t, 0, reach), 0]], [home[1:2], desired[_window(ref.t, 0, reach), 1]]
    for _, r in runs:
        w = _window(r.t, 0, reach)
        pts_x.append(r.X[w, 0])
        pts_y.append(r.X[w, 1])
    (x0, x1), (y0, y1) = _limits(pts_x, pad=0.06), _limits(pts_y, pad=0.06)
    span = max(x1 - x0, y1 - y0)
    xc, yc = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
    zoom.set_xlim(xc - span / 2, xc + span / 2)
    zoom.set_ylim(yc - span / 2, yc + span / 2)
    # Main panel: the whole circle and every path.
    (X0, X1), (Y0, Y1) = (_limits([desired[:, 0]] + [r.X[:, 0] for _, r in runs], pad=0.08),
                          _limits([desired[:, 1]] + [r.X[:, 1] for _, r in runs], pad=0.08))
    span = max(X1 - X0, Y1 - Y0)
    ax.set_xlim(0.5 * (X0 + X1) - span / 2, 0.5 * (X0 + X1) + span / 2)
    ax.set_ylim(0.5 * (Y0 + Y1) - span / 2, 0.5 * (Y0 + Y1) + span / 2)
    ax.indicate_inset_zoom(zoom, edgecolor="0.3")
    for a in (ax, zoom):
        a.set_box_aspect(1.0)       # square box and equal x/y spans: equal aspect
        a.set_xlabel("x (m)")
        a.set_ylabel("y (m)")
        a.grid(True, alpha=0.3)
    panel_title(ax, f"whole run, 0\u2013{ref.t[-1]:g} s")
    panel_title(zoom, f"zoom: reaching phase, 0\u2013{reach:g} s")
    # One legend for both panels, outside them: the home start sits in the middle of the circle.
    handles, labels = zoom.get_legend_handles_labels()
    key.legend(handles, labels, loc="center", ncol=min(len(labels), 4), fontsize=9)
    _title(fig, 5, "desired and actual XY path of the platform")
    return fig


# --------------------------------------------------------------------------- Fig. 6

def fig6_phi(results: Results, geom: Geometry, zoom_end: float = 1.0) -> Figure:
    """Fig. 6: desired and actual platform angle phi(t), in mrad; bottom: zoom on ``0 <= t <= zoom_end``.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.sim import Scenario, simulate
    >>> geom = ansmc.Geometry.table_i()
    >>> results = {"ansmc_itsm": simulate(geom, Scenario(duration=0.3))}      # 0.3 s of the paper's run
    >>> from ansmc.analysis import fig6_phi
    >>> fig = fig6_phi(results, geom, zoom_end=0.2)
    >>> len(fig.axes), [float(v) for v in fig.axes[1].get_xlim()]      # the zoom, s
    (2, [0.0, 0.2])
    """
    runs = _ordered(results)
    ref = _reference(runs)
    fig = new_figure(11.0, 7.6, margins=(0.75, 0.19, 0.52, 0.78), grid=(2, 1), gaps=(0.0, 0.73))
    ax, zoom = fig.subplots(2, 1)
    desired = _desired_poses(ref, geom)[:, 2]
    scale = 1e3     # rad -> mrad: phi stays within a few mrad
    for a, (t0, t1) in ((ax, (0.0, ref.t[-1])), (zoom, (0.0, zoom_end))):
        for name, r in runs:
            w = _window(r.t, t0, t1)
            a.plot(r.t[w], scale * r.X[w, 2], color=get(name).color, linewidth=1.0, label=get(name).title)
        w = _window(ref.t, t0, t1)
        a.plot(ref.t[w], scale * desired[w], zorder=5, **DESIRED)
        a.set_xlim(t0, t1)
        a.set_xlabel("t (s)")
        a.set_ylabel("\u03c6 (mrad)")
        a.grid(True, alpha=0.3)
    mark_onset(ax, disturbance_onset(ref), ref.t[-1], label=True)
    panel_title(ax, "whole run")
    panel_title(zoom, f"zoom: first {zoom_end:g} s (reaching phase)")
    handles, labels = ax.get_legend_handles_labels()
    figure_legend(fig, handles, labels, ncol=len(labels))
    _title(fig, 6, "desired and actual rotation angle \u03c6 of the platform")
    return fig


# --------------------------------------------------------------------------- Fig. 7

def fig7_errors(results: Results, geom: Geometry, floor: float = ERROR_FLOOR,
                zoom_end: float = 1.0) -> Figure:
    """Fig. 7: abs(e_i(t)) per joint on a log scale, one line per controller.

    Left column: three stacked panels (joints) over the whole run, shared t
    axis, the disturbance onset a dotted vertical line. Right column: the
    same on the reaching phase ``0 <= t <= zoom_end``, same y axis per row.
    Zeros are clipped to ``floor`` (rad) so that the log scale can draw them.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.sim import Scenario, simulate
    >>> geom = ansmc.Geometry.table_i()
    >>> results = {"ansmc_itsm": simulate(geom, Scenario(duration=0.3))}      # 0.3 s of the paper's run
    >>> from ansmc.analysis import fig7_errors
    >>> fig = fig7_errors(results, geom, zoom_end=0.2)
    >>> len(fig.axes), fig.axes[0].get_yscale()
    (6, 'log')
    """
    runs = _ordered(results)
    ref = _reference(runs)
    fig = new_figure(12.0, 9.0, margins=(0.67, 0.15, 0.50, 0.78), grid=(3, 2), gaps=(0.378, 0.323))
    axes = fig.subplots(3, 2, sharex="col", sharey="row", gridspec_kw={"width_ratios": [3, 1]})
    onset = disturbance_onset(ref)
    for i in range(3):
        ax, zoom = axes[i]
        for name, r in runs:
            err = np.maximum(np.abs(r.e[:, i]), floor)
            ax.plot(r.t, err, color=get(name).color, linewidth=0.8, label=get(name).title)
            w = _window(r.t, 0, zoom_end)
            zoom.plot(r.t[w], err[w], color=get(name).color, linewidth=1.0)
        ax.set_yscale("log")
        mark_onset(ax, onset, ref.t[-1], label=(i == 0))
        ax.set_xlim(0, ref.t[-1])
        zoom.set_xlim(0, zoom_end)
        ax.set_ylabel(f"|e$_{i + 1}$| (rad)")
        for a in (ax, zoom):
            a.grid(True, which="major", alpha=0.3)
        panel_title(ax, f"joint {i + 1}", fontsize=10, loc="left")
        panel_title(zoom, f"joint {i + 1}, zoom 0\u2013{zoom_end:g} s", fontsize=10, loc="left")
    axes[-1, 0].set_xlabel("t (s)")
    axes[-1, 1].set_xlabel("t (s)")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    figure_legend(fig, handles, labels, ncol=len(labels))
    _title(fig, 7, "joint errors |e$_i$| (log scale)")
    return fig


# --------------------------------------------------------------------------- Fig. 8

def fig8_torques(results: Results, geom: Geometry, window: float = CHATTER_WINDOW) -> Figure:
    """Fig. 8: control torques tau_i(t), N m; rows joints, columns controllers.

    Each panel has an inset on ``[onset, onset + window]`` that shows the
    chattering of the switching term. The rows share their y axis, so the
    controllers compare directly; the y range follows ``t >= 0.5 s`` (the
    reaching transient is cut and its peak written in the panel).

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.sim import Scenario, simulate
    >>> geom = ansmc.Geometry.table_i()
    >>> results = {"ansmc_itsm": simulate(geom, Scenario(duration=0.3))}      # 0.3 s of the paper's run
    >>> from ansmc.analysis import fig8_torques
    >>> fig = fig8_torques(results, geom)
    >>> fig.get_size_inches().round(1).tolist(), fig.axes[0].get_ylabel()     # one column per controller
    ([5.6, 9.0], 'τ$_1$ (N m)')
    """
    runs = _ordered(results)
    ref = _reference(runs)
    n = len(runs)
    fig = new_figure(4.6 * n + 1.0, 9.0, margins=(0.536, 0.192, 0.507, 0.474), grid=(3, n), gaps=(0.546, 0.1575))
    axes = np.atleast_2d(fig.subplots(3, n, sharex=True, squeeze=False))
    onset = disturbance_onset(ref)
    t_zoom = onset if onset is not None and onset + window <= ref.t[-1] else 0.5 * ref.t[-1]
    for i in range(3):
        steady = [r.signals["tau"][r.t >= min(REACH, 0.5 * r.t[-1]), i] for _, r in runs]
        lo, hi = _limits(steady, pad=0.1)
        hi += 0.7 * (hi - lo)           # headroom for the inset
        for j, (name, r) in enumerate(runs):
            ax = axes[i, j]
            tau = r.signals["tau"][:, i]
            ax.plot(r.t, tau, color=get(name).color, linewidth=0.6)
            ax.set_ylim(lo, hi)
            ax.set_xlim(0, ref.t[-1])
            ax.grid(True, alpha=0.3)
            mark_onset(ax, onset, ref.t[-1])
            k = int(np.argmax(np.abs(tau)))
            if tau[k] < lo or tau[k] > hi:
                ax.text(0.015, 0.97, f"reaching peak {tau[k]:.1f} N m\nat t = {r.t[k]:.3f} s (cut)",
                        transform=ax.transAxes, fontsize=7, color="0.3", va="top")
            inset = ax.inset_axes([0.5, 0.62, 0.48, 0.35])
            w = _window(r.t, t_zoom, t_zoom + window)
            inset.plot(r.t[w], tau[w], color=get(name).color, linewidth=0.8, marker=".", markersize=1.5)
            inset.set_xlim(t_zoom, t_zoom + window)
            inset.tick_params(labelsize=6)
            panel_title(inset, f"{t_zoom:g}\u2013{t_zoom + window:g} s", fontsize=7, pad=2)
            inset.grid(True, alpha=0.3)
            if i == 0:
                panel_title(ax, get(name).title, color=get(name).color, fontsize=11)
            if j == 0:
                ax.set_ylabel(f"\u03c4$_{i + 1}$ (N m)")
            if i == 2:
                ax.set_xlabel("t (s)")
    _title(fig, 8, "control torques \u03c4$_i$ (rows: joints; insets: chattering after the disturbance onset)")
    return fig


# --------------------------------------------------------------------------- Fig. 9

def fig9_uncertainty(results: Results, geom: Geometry) -> Figure:
    """Fig. 9: the network's estimate f_hat against the true lumped uncertainty f, N m.

    Rows joints, columns the neural controllers. The y range follows the true
    f with margin; where f_hat's reaching transient leaves it, its peak is
    written in the panel and an inset shows the first 0.5 s in full.

    Examples
    --------
    Only the neural controllers are drawn:

    >>> import ansmc
    >>> from ansmc.sim import Scenario, simulate
    >>> geom = ansmc.Geometry.table_i()
    >>> results = {"ansmc_itsm": simulate(geom, Scenario(duration=0.3))}      # 0.3 s of the paper's run
    >>> from ansmc.analysis import fig9_uncertainty
    >>> fig = fig9_uncertainty(results, geom)
    >>> fig.axes[0].get_title()
    'ANSMC-ITSM, proposed (eqs. 9, 18-20)'
    """
    runs = _ordered(results, neural=True)
    ref = _reference(runs)
    n = len(runs)
    fig = new_figure(5.6 * n + 0.6, 9.0, margins=(0.536, 0.19, 0.575, 0.474), grid=(3, n), gaps=(0.565, 0.1575))
    axes = np.atleast_2d(fig.subplots(3, n, sharex=True, squeeze=False))
    onset = disturbance_onset(ref)
    for i in range(3):
        lo, hi = _limits([r.signals["f_true"][:, i] for _, r in runs]
                         + [r.signals["f_hat"][r.t >= REACH, i] for _, r in runs], pad=0.1)
        hi += 0.6 * (hi - lo)           # headroom for the legend and the inset
        for j, (name, r) in enumerate(runs):
            ax = axes[i, j]
            f_hat, f_true = r.signals["f_hat"][:, i], r.signals["f_true"][:, i]
            # Estimate wide and coloured, truth dashed on top: both show where they coincide.
            ax.plot(r.t, f_hat, color=get(name).color, linewidth=2.2, alpha=0.8, label="estimate $\\hat{f}$")
            ax.plot(r.t, f_true, color="black", linewidth=0.9, linestyle="--", label="true f")
            late = r.t >= min(1.0, 0.5 * r.t[-1])
            rms = float(np.sqrt(np.mean((f_true[late] - f_hat[late]) ** 2)))
            note = f"RMS(f \u2212 $\\hat{{f}}$), t \u2265 {r.t[late][0]:g} s: {rms:.2g} N m"
            ax.set_ylim(lo, hi)
            ax.set_xlim(0, ref.t[-1])
            ax.grid(True, alpha=0.3)
            mark_onset(ax, onset, ref.t[-1])
            cut = bool(np.any((f_hat < lo) | (f_hat > hi)))
            if cut:
                k = int(np.argmax(np.abs(f_hat)))
                note += f"\n$\\hat{{f}}$ peak {f_hat[k]:.1f} N m at t = {r.t[k]:.3f} s (cut; see inset)"
            ax.text(0.015, 0.83, note, transform=ax.transAxes, fontsize=7, color="0.3", va="top")
            if cut:
                inset = ax.inset_axes([0.62, 0.6, 0.36, 0.37])
                w = _window(r.t, 0, REACH)
                inset.plot(r.t[w], f_hat[w], color=get(name).color, linewidth=1.6, alpha=0.8)
                inset.plot(r.t[w], f_true[w], color="black", linewidth=0.8, linestyle="--")
                inset.set_xlim(0, REACH)
                inset.tick_params(labelsize=6)
                panel_title(inset, f"0\u2013{REACH:g} s", fontsize=7, pad=2)
                inset.grid(True, alpha=0.3)
            if i == 0:
                panel_title(ax, get(name).title, color=get(name).color, fontsize=11)
                ax.legend(loc="upper left", fontsize=8, ncol=2, framealpha=0.9)
            if j == 0:
                ax.set_ylabel(f"f$_{i + 1}$ (N m)")
            if i == 2:
                ax.set_xlabel("t (s)")
    _title(fig, 9, "estimated $\\hat{f}$ and true lumped uncertainty f per joint")
    return fig


# --------------------------------------------------------------------------- Fig. 10

def _lambda(result: SimResult) -> np.ndarray | None:
    """Dead-zone thresholds lambda_i of eq. (19), or None if the gains carry none."""
    adapt = getattr(result.scenario.gains, "adapt", None)
    return None if adapt is None else np.asarray(adapt.lam, dtype=float)


def fig10_gains(results: Results, geom: Geometry, zoom_end: float = 1.0, floor: float = ERROR_FLOOR) -> Figure:
    """Fig. 10: the adaptive sliding gains K_hat_i(t) of the neural controllers.

    Left column: K_hat_i(t) over the whole run, three stacked panels (joints),
    one line per controller, its final value in the legend. Right column: why
    it moves or not: eq. (19) raises K_hat_i only while abs(s_i) > lambda_i,
    so abs(s_i) is drawn on a log scale over ``0 <= t <= zoom_end`` against the
    threshold lambda_i (dotted).

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.sim import Scenario, simulate
    >>> geom = ansmc.Geometry.table_i()
    >>> results = {"ansmc_itsm": simulate(geom, Scenario(duration=0.3))}      # 0.3 s of the paper's run
    >>> from ansmc.analysis import fig10_gains
    >>> fig = fig10_gains(results, geom, zoom_end=0.2)
    >>> len(fig.axes), fig.axes[1].get_yscale()
    (6, 'log')
    """
    runs = _ordered(results, neural=True)
    ref = _reference(runs)
    fig = new_figure(12.0, 8.6, margins=(0.81, 0.15, 0.56, 0.475), grid=(3, 2), gaps=(0.90, 0.409))
    axes = fig.subplots(3, 2, sharex="col", gridspec_kw={"width_ratios": [2, 1]})
    onset = disturbance_onset(ref)
    for i in range(3):
        ax, sax = axes[i]
        lams = set()
        for k, (name, r) in enumerate(runs):
            K = r.controller_state("K")[:, i]
            # The lines may coincide (both at K_hat(0)): the later one dashed so both show.
            ax.plot(r.t, K, color=get(name).color, linewidth=1.4, linestyle="-" if k == 0 else "--",
                    label=f"{get(name).title}: final {K[-1]:.3g} N m")
            w = _window(r.t, 0, zoom_end)
            sax.plot(r.t[w], np.maximum(np.abs(r.signals["s"][w, i]), floor), color=get(name).color, linewidth=1.0)
            lam = _lambda(r)
            if lam is not None:
                lams.add(float(lam[i]))
        sax.set_yscale("log")
        for lam_i in sorted(lams):
            sax.axhline(lam_i, color="black", linestyle=":", linewidth=1.2)
            sax.text(0.98 * zoom_end, lam_i * 1.3, f"\u03bb$_{i + 1}$ = {lam_i:g}", ha="right", va="bottom",
                     fontsize=8)
        if lams:
            lo, hi = sax.get_ylim()
            sax.set_ylim(lo, max(hi, 20 * max(lams)))
        sax.set_xlim(0, zoom_end)
        sax.grid(True, alpha=0.3)
        sax.set_ylabel(f"|s$_{i + 1}$| (rad/s)")
        panel_title(sax, f"joint {i + 1}: |s$_{i + 1}$| against \u03bb$_{i + 1}$, 0\u2013{zoom_end:g} s",
                      fontsize=10, loc="left")
        ax.set_ylabel(f"$\\hat{{K}}_{i + 1}$ (N m)")
        ax.set_xlim(0, ref.t[-1])
        ax.grid(True, alpha=0.3)
        ax.set_title(f"joint {i + 1}", fontsize=10, loc="left")   # placed above the offset text (x10^k)
        mark_onset(ax, onset, ref.t[-1])
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 3), useMathText=True)
        lo, hi = ax.get_ylim()
        ax.set_ylim(lo, hi + 0.35 * (hi - lo))
        ax.legend(loc="upper right", fontsize=8, framealpha=0.9)
    axes[-1, 0].set_xlabel("t (s)")
    axes[-1, 1].set_xlabel("t (s)")
    _title(fig, 10, "adaptive sliding gains $\\hat{K}_i$ (eq. 19: adapt only while |s$_i$| > \u03bb$_i$)")
    return fig


# --------------------------------------------------------------------------- all

class FigureSpec(NamedTuple):
    """One of Figs. 5-10: the function that draws it, whether it needs a neural controller, and its
    cost, measured (CPU s, 130 dpi, 2026-12-16, with :func:`lighten_ticks`; fitted to the runs of
    ``simulate`` and ``reproduce``) as a constant plus a share per run it draws: the pool starts the
    costliest figure first, so that no core is left with a long one at the end."""

    make: Callable[[Results, Geometry], Figure]
    neural_only: bool
    seconds: float
    seconds_per_run: float


#: File name -> figure.
FIGURES: dict[str, FigureSpec] = {
    "fig5_xy.png": FigureSpec(fig5_xy, False, 0.165, 0.007),
    "fig6_phi.png": FigureSpec(fig6_phi, False, 0.125, 0.01),
    "fig7_errors.png": FigureSpec(fig7_errors, False, 0.365, 0.015),
    "fig8_torques.png": FigureSpec(fig8_torques, False, 0.0, 0.23),      # a column of panels per run
    "fig9_uncertainty.png": FigureSpec(fig9_uncertainty, True, 0.055, 0.22),
    "fig10_gains.png": FigureSpec(fig10_gains, True, 0.415, 0.04),
}


class FigureJob(NamedTuple):
    """A figure to draw: a function that builds it, the PNG file it goes to and its estimated CPU
    seconds (only their order matters: :func:`render_figures` starts the costliest first)."""

    make: Callable[[], Figure]
    path: Path
    cost: float = 0.5


_JOBS: list[tuple[Callable[[], Figure], Path, int]] = []


#: zlib level of the PNG files: 3 writes them in three quarters of the time of the default 6,
#: 3-6 % larger (measured on the nine figures of ``ansmc reproduce``).
PNG_COMPRESSION = 3


def save_figure(fig: Figure, path: Path, dpi: int = DPI) -> Path:
    """Write ``fig`` as PNG at ``dpi``, its long lines reduced to what the pixels show and its ticks
    drawn with fewer objects first (:func:`decimate_lines`, :func:`lighten_ticks`)."""
    _write_png(fig, path, dpi)
    return path


def _write_png(fig: Figure, target: Path | BinaryIO, dpi: int) -> None:
    decimate_lines(fig, dpi)
    lighten_ticks(fig)
    fig.savefig(target, format="png", dpi=dpi, pil_kwargs={"compress_level": PNG_COMPRESSION})


def warm_up(dpi: int = DPI) -> None:
    """Draw a small figure with a log axis and math text, and write it as PNG to memory.

    What a process loads at its first figure (the math-text parser, the fonts, the PNG writer)
    then is loaded already in the workers that :func:`render_figures` forks from it: about
    0.05-0.1 CPU s less in each (measured on forked children drawing Figs. 7 and 10).
    """
    fig = new_figure(2.0, 1.5, margins=(0.5, 0.1, 0.3, 0.3))
    ax = fig.add_subplot()
    ax.semilogy([0.0, 1.0], [1e-3, 1.0], linewidth=1.0)
    ax.set_ylabel("|e$_1$| $\\hat{K}_1$")
    panel_title(ax, "joint 1", fontsize=10, loc="left")
    _write_png(fig, io.BytesIO(), dpi)


def _render(index: int) -> str:
    # A figure worker lives for a few figures: it collects no garbage (their cycles, about 5 MB a
    # figure, go with the process). Side by side: reproduce 5.51 -> 5.38 CPU s, simulate 2.54 -> 2.46.
    gc.disable()
    make, path, dpi = _JOBS[index]
    return str(save_figure(make(), path, dpi))


def render_figures(jobs: list[FigureJob], dpi: int = DPI, processes: int | None = None) -> list[Path]:
    """Build and write each figure of ``jobs``, in parallel processes where there are cores for it.

    The workers are forked (:func:`ansmc.interrupts.process_pool`, where ``fork`` is the start
    method), so they inherit the runs the figures are drawn from and only file names travel
    back; an interrupt stops them with the command.

    Parameters
    ----------
    jobs : list of FigureJob
    dpi : int
    processes : int, optional
        Default: the cores this process may run on, at most one per figure.

    Returns
    -------
    list of Path
        The files written, in the order of ``jobs``.
    """
    cores = usable_cores()
    processes = min(processes or cores, len(jobs))
    if not forks_in_parallel(processes):
        return [save_figure(job.make(), job.path, dpi) for job in jobs]
    _JOBS[:] = [(job.make, job.path, dpi) for job in jobs]
    costliest_first = sorted(range(len(jobs)), key=lambda k: -jobs[k].cost)
    try:
        with process_pool(processes) as pool:
            written = dict(zip(costliest_first, pool.map(_render, costliest_first, chunksize=1)))
    finally:
        _JOBS.clear()
    return [Path(written[k]) for k in range(len(jobs))]


def figure_jobs(results: Results, geom: Geometry, out_dir: str | Path) -> list[FigureJob]:
    """The jobs of Figs. 5-10 for :func:`render_figures` (Figs. 9 and 10 only with a neural controller)."""
    runs = dict(_ordered(results))
    out = Path(out_dir)
    neural = sum(is_neural(r) for r in runs.values())
    return [FigureJob(partial(spec.make, runs, geom), out / filename,
                      spec.seconds + spec.seconds_per_run * (neural if spec.neural_only else len(runs)))
            for filename, spec in FIGURES.items() if neural or not spec.neural_only]


def save_figures(results: Results, geom: Geometry, out_dir: str | Path, dpi: int = DPI,
                 processes: int | None = None) -> list[Path]:
    """Write Figs. 5-10 as PNG files into ``out_dir`` (created if needed), in parallel where cores allow.

    Figs. 9 and 10 are skipped when ``results`` holds no neural controller.
    Returns the paths written, in figure order.

    Examples
    --------
    About 3 s (six PNG files rendered):

    >>> import ansmc
    >>> from ansmc.sim import Scenario, simulate
    >>> geom = ansmc.Geometry.table_i()
    >>> results = {"ansmc_itsm": simulate(geom, Scenario(duration=0.3))}      # 0.3 s of the paper's run
    >>> from ansmc.analysis import save_figures
    >>> [path.name for path in save_figures(results, geom, "figures", dpi=20, processes=1)]
    ['fig5_xy.png', 'fig6_phi.png', 'fig7_errors.png', 'fig8_torques.png', 'fig9_uncertainty.png', 'fig10_gains.png']
    """
    Path(out_dir).mkdir(parents=True, exist_ok=True)
    return render_figures(figure_jobs(results, geom, out_dir), dpi, processes)
