"""Tests of the paper's Figs. 5-10 (ansmc.analysis.figures) on short closed-loop runs."""

from __future__ import annotations

import struct
from pathlib import Path

import matplotlib
import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ansmc import Geometry
from ansmc.analysis import figures
from ansmc.analysis.figures import (
    fig5_xy,
    fig6_phi,
    fig7_errors,
    fig8_torques,
    fig9_uncertainty,
    fig10_gains,
    save_figures,
)
from ansmc.controllers import get
from ansmc.sim.closed_loop import SimResult, simulate
from ansmc.sim.plant import PlantOptions
from ansmc.sim.scenario import Scenario

ALL = ("smc", "ansmc_pid", "ansmc_itsm")
NEURAL = ("ansmc_pid", "ansmc_itsm")
#: What the figures call and colour each controller: its registered title and colour.
LABELS = {name: get(name).title for name in ALL}
COLORS = {name: get(name).color for name in ALL}
DURATION = 2.0
ONSET = 1.0           # the disturbance starts inside the short run, so its marker is drawn
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
FILES = ("fig5_xy.png", "fig6_phi.png", "fig7_errors.png", "fig8_torques.png",
         "fig9_uncertainty.png", "fig10_gains.png")


@pytest.fixture(scope="module")
def runs(table_i: Geometry) -> dict[str, SimResult]:
    """The three controllers for 2 s on the paper's robot, disturbance from t = 1 s."""
    base = Scenario(duration=DURATION, plant=PlantOptions(disturbance_onset=ONSET))
    return {name: simulate(table_i, base.replace(controller=name)) for name in ALL}


def png_size(path: Path) -> tuple[int, int]:
    """(width, height) from the IHDR chunk, after checking the signature."""
    data = path.read_bytes()
    assert data[:8] == PNG_SIGNATURE, f"{path.name} is not a PNG"
    assert data[12:16] == b"IHDR"
    assert data[-8:-4] == b"IEND", f"{path.name} is truncated"
    return struct.unpack(">II", data[16:24])


def controller_lines(ax) -> dict[str, object]:
    """The lines of ``ax`` labelled with a controller's name, by controller."""
    by_label = {label: name for name, label in LABELS.items()}
    return {by_label[line.get_label()]: line for line in ax.get_lines() if line.get_label() in by_label}


def legend_texts(fig: Figure) -> set[str]:
    texts = set()
    for legend in list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]:
        texts |= {t.get_text() for t in legend.get_texts()}
    return texts


def line_colours(fig: Figure) -> dict[str, set[str]]:
    """For each controller, the colours of lines labelled with it anywhere in fig."""
    out: dict[str, set[str]] = {}
    for ax in fig.axes:
        for name, line in controller_lines(ax).items():
            out.setdefault(name, set()).add(matplotlib.colors.to_hex(line.get_color()))
    return out


# --------------------------------------------------------------------------- common properties

@pytest.mark.parametrize("make", [fig5_xy, fig6_phi, fig7_errors, fig8_torques, fig9_uncertainty, fig10_gains])
def test_figure_object(make, runs, table_i) -> None:
    fig = make(runs, table_i)
    assert isinstance(fig, Figure)
    assert isinstance(fig.canvas, FigureCanvasAgg)
    number = make.__name__.split("_")[0][3:]
    assert fig._suptitle is not None and fig._suptitle.get_text().startswith(f"Fig. {number} \u2013")
    fig.canvas.draw()                 # lays out and renders without error


def test_no_pyplot_state(runs, table_i) -> None:
    import matplotlib.pyplot as plt
    before = plt.get_fignums()
    for make in (fig5_xy, fig6_phi, fig7_errors, fig8_torques, fig9_uncertainty, fig10_gains):
        make(runs, table_i)
    assert plt.get_fignums() == before


def test_consistent_colours(runs, table_i) -> None:
    """Every line labelled with a controller has that controller's colour, in every figure."""
    for make in (fig5_xy, fig6_phi, fig7_errors):
        for name, colours in line_colours(make(runs, table_i)).items():
            assert colours == {matplotlib.colors.to_hex(COLORS[name])}
    # Fig. 8 has no line labels: the column of controller j is drawn in its colour.
    grid = np.array(fig8_torques(runs, table_i).axes).reshape(3, 3)
    for j, name in enumerate(ALL):
        for ax in grid[:, j]:
            assert matplotlib.colors.to_hex(ax.get_lines()[0].get_color()) == matplotlib.colors.to_hex(COLORS[name])


def test_input_errors(runs, table_i) -> None:
    with pytest.raises(ValueError, match="unknown controller"):
        fig7_errors({"pid": runs["ansmc_pid"]}, table_i)
    with pytest.raises(ValueError, match="not 'smc'"):
        fig7_errors({"smc": runs["ansmc_pid"]}, table_i)
    with pytest.raises(ValueError, match="no results"):
        fig6_phi({}, table_i)
    with pytest.raises(ValueError, match=r"neural controller \(a state with W and K\), got smc"):
        fig9_uncertainty({"smc": runs["smc"]}, table_i)
    with pytest.raises(ValueError, match=r"neural controller \(a state with W and K\), got smc"):
        fig10_gains({"smc": runs["smc"]}, table_i)
    with pytest.raises(TypeError, match="mapping"):
        fig5_xy([runs["smc"]], table_i)


# --------------------------------------------------------------------------- each figure

def test_fig5_xy(runs, table_i) -> None:
    fig = fig5_xy(runs, table_i)
    main, zoom = fig.axes[:2]
    for ax in (main, zoom):
        assert set(controller_lines(ax)) == set(ALL)
        assert ax.get_xlabel() == "x (m)" and ax.get_ylabel() == "y (m)"
        desired = [line for line in ax.get_lines() if line.get_label() == "desired"]
        assert len(desired) == 1 and desired[0].get_linestyle() == "--" and desired[0].get_color() == "black"
        # equal aspect: square box and equal data spans
        assert ax.get_box_aspect() == pytest.approx(1.0)
        (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
        assert x1 - x0 == pytest.approx(y1 - y0, rel=1e-9)
    # The main panel shows the whole path; the zoom holds the home start and the circle's start.
    x = runs["ansmc_itsm"].X
    (x0, x1), (y0, y1) = main.get_xlim(), main.get_ylim()
    assert x0 <= x[:, 0].min() and x[:, 0].max() <= x1 and y0 <= x[:, 1].min() and x[:, 1].max() <= y1
    (x0, x1), (y0, y1) = zoom.get_xlim(), zoom.get_ylim()
    home = table_i.home
    start = runs["smc"].scenario.trajectory.poses(table_i, np.array([0.0]))[0]
    for px, py in ((home[0], home[1]), (start[0], start[1])):
        assert x0 < px < x1 and y0 < py < y1
    assert (x1 - x0) < 0.8 * (main.get_xlim()[1] - main.get_xlim()[0])
    assert {LABELS[n] for n in ALL} | {"desired", "home (start)"} <= legend_texts(fig)


def test_fig6_phi(runs, table_i) -> None:
    fig = fig6_phi(runs, table_i)
    main, zoom = fig.axes
    for ax in (main, zoom):
        lines = controller_lines(ax)
        assert set(lines) == set(ALL)
        assert ax.get_ylabel() == "\u03c6 (mrad)" and ax.get_xlabel() == "t (s)"
    assert zoom.get_xlim() == (0.0, 1.0)
    # the plotted data is phi in mrad
    r = runs["ansmc_pid"]
    np.testing.assert_allclose(controller_lines(main)["ansmc_pid"].get_ydata(), 1e3 * r.X[:, 2])


def test_fig7_errors(runs, table_i) -> None:
    fig = fig7_errors(runs, table_i)
    assert len(fig.axes) == 6
    main = fig.axes[0::2]
    zoom = fig.axes[1::2]
    for i, ax in enumerate(main):
        assert ax.get_yscale() == "log"
        lines = controller_lines(ax)
        assert list(lines) == list(ALL)              # one line per controller, in the paper's order
        assert ax.get_ylabel() == f"|e$_{i + 1}$| (rad)"
        # the disturbance onset: a vertical line at t = ONSET
        vlines = [line for line in ax.get_lines() if np.all(np.asarray(line.get_xdata()) == ONSET)]
        assert len(vlines) == 1
        for name, line in lines.items():
            y = np.asarray(line.get_ydata())
            assert np.all(y > 0)                     # zeros clipped for the log scale
            np.testing.assert_allclose(y, np.maximum(np.abs(runs[name].e[:, i]), figures.ERROR_FLOOR))
    for ax in zoom:
        assert ax.get_yscale() == "log" and ax.get_xlim() == (0.0, 1.0)
        assert len(ax.get_lines()) == 3
    # the x axis is shared down each column
    assert main[0].get_shared_x_axes().joined(main[0], main[2])
    assert "disturbance onset t = 1 s" in legend_texts(fig)


def test_fig7_clips_exact_zeros(runs, table_i) -> None:
    r = runs["smc"]
    zeroed = SimResult(r.scenario, r.controller, r.t, r.x,
                       {**r.signals, "theta_a": r.signals["theta_d"].copy()})   # e == 0 exactly
    fig = fig7_errors({"smc": zeroed}, table_i)
    y = np.asarray(controller_lines(fig.axes[0])["smc"].get_ydata())
    assert np.all(y == figures.ERROR_FLOOR)
    fig.canvas.draw()


def test_fig8_torques(runs, table_i) -> None:
    fig = fig8_torques(runs, table_i)
    grid = np.array(fig.axes).reshape(3, 3)          # rows joints, columns controllers
    for i in range(3):
        assert grid[i, 0].get_ylabel() == f"\u03c4$_{i + 1}$ (N m)"
        for j, name in enumerate(ALL):
            ax = grid[i, j]
            np.testing.assert_allclose(ax.get_lines()[0].get_ydata(), runs[name].signals["tau"][:, i])
            assert len(ax.child_axes) == 1               # the chattering inset
            inset = ax.child_axes[0]
            assert inset.get_xlim() == pytest.approx((ONSET, ONSET + figures.CHATTER_WINDOW))
        # the rows share a y range, so the controllers compare directly
        assert len({grid[i, j].get_ylim() for j in range(3)}) == 1
    assert [grid[0, j].get_title() for j in range(3)] == [LABELS[n] for n in ALL]


def test_fig8_subset(runs, table_i) -> None:
    fig = fig8_torques({"ansmc_itsm": runs["ansmc_itsm"]}, table_i)
    assert len(fig.axes) == 3


def test_fig9_uncertainty(runs, table_i) -> None:
    fig = fig9_uncertainty(runs, table_i)              # smc is ignored
    grid = np.array(fig.axes).reshape(3, 2)
    for i in range(3):
        assert grid[i, 0].get_ylabel() == f"f$_{i + 1}$ (N m)"
        for j, name in enumerate(NEURAL):
            lines = {line.get_label(): line for line in grid[i, j].get_lines()}
            np.testing.assert_allclose(lines["estimate $\\hat{f}$"].get_ydata(), runs[name].signals["f_hat"][:, i])
            np.testing.assert_allclose(lines["true f"].get_ydata(), runs[name].signals["f_true"][:, i])
    assert [grid[0, j].get_title() for j in range(2)] == [LABELS[n] for n in NEURAL]


def test_fig10_gains(runs, table_i) -> None:
    fig = fig10_gains(runs, table_i)
    assert len(fig.axes) == 6
    gains, surfaces = fig.axes[0::2], fig.axes[1::2]
    for i, ax in enumerate(gains):
        lines = [line for line in ax.get_lines() if line.get_label().split(":")[0] in LABELS.values()]
        assert [line.get_label().split(":")[0] for line in lines] == [LABELS[n] for n in NEURAL]
        for line, name in zip(lines, NEURAL):
            np.testing.assert_allclose(line.get_ydata(), runs[name].controller_state("K")[:, i])
        assert ax.get_ylabel() == f"$\\hat{{K}}_{i + 1}$ (N m)"
    for i, ax in enumerate(surfaces):
        assert ax.get_yscale() == "log"
        lam = runs["ansmc_pid"].scenario.gains.adapt.lam[i]
        assert any(np.all(np.asarray(line.get_ydata()) == lam) for line in ax.get_lines())


@pytest.mark.parametrize("make", [fig9_uncertainty, fig10_gains])
@pytest.mark.parametrize("only", [("ansmc_pid",), ("ansmc_itsm",), NEURAL])
def test_neural_figures_without_smc(make, only, runs, table_i) -> None:
    fig = make({name: runs[name] for name in only}, table_i)
    assert LABELS["smc"] not in legend_texts(fig)
    assert all(ax.get_title() != LABELS["smc"] for ax in fig.axes)
    fig.canvas.draw()


# --------------------------------------------------------------------------- files

def test_save_figures(runs, table_i, tmp_path: Path) -> None:
    paths = save_figures(runs, table_i, tmp_path / "figs")
    assert [p.name for p in paths] == list(FILES)
    for path, make in zip(paths, (fig5_xy, fig6_phi, fig7_errors, fig8_torques, fig9_uncertainty, fig10_gains)):
        assert path.parent == tmp_path / "figs" and path.is_file()
        width, height = png_size(path)
        w_in, h_in = make(runs, table_i).get_size_inches()
        assert (width, height) == (round(w_in * figures.DPI), round(h_in * figures.DPI)), path.name
        assert 800 <= width <= 3000 and 500 <= height <= 2000, (path.name, width, height)
        assert 20_000 < path.stat().st_size < 5_000_000, path.name


def test_save_figures_smc_only(runs, table_i, tmp_path: Path) -> None:
    """Without a neural controller Figs. 9 and 10 are skipped, the others written (at the dpi asked)."""
    only = {"smc": runs["smc"]}
    paths = save_figures(only, table_i, tmp_path, dpi=40)
    assert [p.name for p in paths] == list(FILES[:4])
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(FILES[:4])
    w_in, h_in = fig5_xy(only, table_i).get_size_inches()
    assert png_size(paths[0]) == (round(w_in * 40), round(h_in * 40))


# --------------------------------------------------------------------------- drawing with fewer objects

def _pixels(fig: Figure, dpi: int = 60) -> np.ndarray:
    """The figure drawn on its Agg canvas at ``dpi``, RGBA."""
    fig.set_dpi(dpi)
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba()).copy()


@pytest.mark.parametrize("make", [fig7_errors, fig10_gains])
def test_lightened_ticks_draw_the_same_pixels(make, runs, table_i) -> None:
    """The log axes' minor ticks as one line of markers, and unlabelled axes not laid out: the
    figure drawn by matplotlib's own tick objects is the reference, pixel for pixel."""
    reference, light = make(runs, table_i), make(runs, table_i)
    figures.lighten_ticks(light)
    minor = [axis for ax in reference.axes for axis in (ax.xaxis, ax.yaxis) if axis.get_scale() == "log"]
    assert any(len(axis.get_minorticklocs()) > 0 for axis in minor)
    assert all(len(axis.get_minorticklocs()) == 0 for ax in light.axes for axis in (ax.xaxis, ax.yaxis))
    assert np.array_equal(_pixels(reference), _pixels(light))


def test_lighten_ticks_keeps_minor_ticks_with_grid_lines_or_labels() -> None:
    """Minor ticks that draw a grid line or a label stay matplotlib's; the pixels are the same."""
    def make() -> Figure:
        fig = Figure(figsize=(4, 3))
        FigureCanvasAgg(fig)
        gridded, labelled = fig.subplots(1, 2)
        for ax in (gridded, labelled):
            ax.semilogy([1, 2, 3], [2.0, 3.0, 5.0])
        gridded.grid(True, which="minor")
        labelled.set_ylim(2.0, 5.0)     # less than a decade: the log formatter labels the minor ticks
        return fig

    reference, light = make(), make()
    figures.lighten_ticks(light)
    assert all(len(ax.yaxis.get_minorticklocs()) > 0 for ax in light.axes)
    assert any(t.get_text() for t in light.axes[1].yaxis.get_minorticklabels())
    assert np.array_equal(_pixels(reference), _pixels(light))


def test_decimated_lines_draw_the_same_line() -> None:
    """A 20,000-sample line reduced to its per-pixel envelope: the reference is the same line drawn
    from every sample. The same pixel columns are inked, and in each the ink reaches as high and as
    low to within 3 px (the antialiased edges of the joins differ), for a smooth line and for one
    that chatters many times per pixel."""
    t = np.linspace(0.0, 20.0, 20001)
    lines = {"smooth": np.sin(2 * t) + 0.3 * np.sin(11 * t),
             "chattering": np.sin(t) + 0.2 * np.sign(np.sin(3000 * t)) + 0.01 * np.sin(900 * t)}
    for name, y in lines.items():
        def make() -> Figure:
            fig = Figure(figsize=(4, 2))
            FigureCanvasAgg(fig)
            ax = fig.add_subplot()
            ax.plot(t, y, color="black", linewidth=0.8)
            ax.set_xlim(0, 20)
            ax.axis("off")
            return fig

        reference, light = make(), make()
        figures.decimate_lines(light, dpi=130)
        x_kept, y_kept = light.axes[0].get_lines()[0].get_data()
        assert x_kept.size < t.size / 4, name
        assert y_kept.max() == y.max() and y_kept.min() == y.min(), name
        extents = []
        for fig in (reference, light):
            ink = _pixels(fig, dpi=130)[..., 0] < 250
            rows = np.arange(ink.shape[0])[:, None]
            extents.append((ink.any(axis=0), np.where(ink, rows, ink.shape[0]).min(axis=0),
                            np.where(ink, rows, -1).max(axis=0)))
        (inked, top, bottom), (inked_light, top_light, bottom_light) = extents
        assert np.array_equal(inked, inked_light), name
        assert np.abs(top - top_light)[inked].max() <= 3 and np.abs(bottom - bottom_light)[inked].max() <= 3, name


# --------------------------------------------------------------------------- the figures' process

def test_the_figure_server_draws_what_this_process_draws(runs, table_i, tmp_path: Path) -> None:
    """The runs pickled to the figures' process and drawn there: the same files, byte for byte, as
    drawn here; the process and its figure workers are gone after the block."""
    import multiprocessing

    from ansmc.analysis.figure_server import draw_run_figures, figure_server

    with figure_server() as start:
        served = start(runs, {}, table_i, tmp_path / "served")()
    here = draw_run_figures(runs, {}, table_i, tmp_path / "here")
    assert [p.name for p in served] == [p.name for p in here] == list(FILES)
    assert all(a.read_bytes() == b.read_bytes() for a, b in zip(served, here))
    assert multiprocessing.active_children() == []


def test_the_figure_server_leaves_with_an_error(runs, table_i, tmp_path: Path) -> None:
    """An error in the block (an interrupt, a failed run) terminates the figures' process."""
    import multiprocessing

    from ansmc.analysis.figure_server import figure_server

    with pytest.raises(RuntimeError, match="a run failed"):
        with figure_server():
            raise RuntimeError("a run failed")
    assert multiprocessing.active_children() == []
