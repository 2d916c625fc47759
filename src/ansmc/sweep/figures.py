"""Heat maps of a sweep: median RMS error and chattering per controller over two grid axes.

One figure per metric, one panel per controller; a cell's colour is the median
over its stable runs (log scale), a cell with any diverged run is hatched and
shows the count, a cell with none stable is grey.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Sequence

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import LogNorm
from matplotlib.figure import Figure

__all__ = ["DESIGN_METRICS", "METRICS", "design_maps", "heat_maps"]

#: Column -> colour bar label.
METRICS = {"rms": "median RMS joint error, rad", "chattering": "median chattering (TV of tau per s), N m/s"}
_LABELS = {"model_error": "model error δ (ΔM = δM, ΔC = δC)", "delta_M": "mass-matrix error δ_M (ΔM = δ_M M)",
           "disturbance_scale": "disturbance amplitude × eq. (32)",
           "sample_ratio": "controller period, ms", "delay": "control delay, samples"}


def _value(row: dict[str, Any], axis: str) -> Any:
    return row["delta_M"] if axis == "model_error" else row[axis]


def heat_maps(rows: Sequence[dict[str, Any]], controllers: Sequence[str], axes: tuple[str, str],
              levels: tuple[Sequence[Any], Sequence[Any]], out: Path, name: str) -> list[Path]:
    """``out/<name>_<metric>.png`` for each of :data:`METRICS`; x = ``axes[0]``, y = ``axes[1]``."""
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    xs, ys = list(levels[0]), list(levels[1])
    for metric, label in METRICS.items():
        grids, diverged = {}, {}
        for c in controllers:
            grid = np.full((len(ys), len(xs)), np.nan)
            bad = np.zeros((len(ys), len(xs)), dtype=int)
            for j, y in enumerate(ys):
                for i, x in enumerate(xs):
                    cell = [r for r in rows if r["controller"] == c and _value(r, axes[0]) == x
                            and _value(r, axes[1]) == y]
                    good = [r[metric] for r in cell if r["stable"]]
                    bad[j, i] = len(cell) - len(good)
                    if good:
                        grid[j, i] = np.median(good)
            grids[c], diverged[c] = grid, bad
        finite = np.concatenate([g[np.isfinite(g) & (g > 0)] for g in grids.values()])
        norm = LogNorm(vmin=finite.min(), vmax=finite.max()) if finite.size else None
        fig = Figure(figsize=(4.2 * len(controllers) + 1.0, 4.0), layout="constrained")
        FigureCanvasAgg(fig)
        axs = fig.subplots(1, len(controllers), squeeze=False)[0]
        image = None
        for ax, c in zip(axs, controllers):
            ax.set_facecolor("0.8")
            image = ax.imshow(np.ma.masked_invalid(grids[c]), origin="lower", aspect="auto", norm=norm,
                              cmap="viridis")
            for j in range(len(ys)):
                for i in range(len(xs)):
                    if diverged[c][j, i]:
                        ax.add_patch(_hatch(i, j))
                        ax.text(i, j, str(diverged[c][j, i]), ha="center", va="center", fontsize=7, color="red")
            ax.set_xticks(range(len(xs)), [f"{x:g}" for x in xs], fontsize=7)
            ax.set_yticks(range(len(ys)), [f"{y:g}" for y in ys], fontsize=7)
            ax.set_xlabel(_LABELS.get(axes[0], axes[0]), fontsize=8)
            ax.set_ylabel(_LABELS.get(axes[1], axes[1]), fontsize=8)
            ax.set_title(c, fontsize=9)
        if image is not None and norm is not None:
            fig.colorbar(image, ax=list(axs), label=label, shrink=0.9)
        fig.suptitle(f"{label}; hatched: cells with diverged runs (count in red)", fontsize=9)
        path = out / f"{name}_{metric}.png"
        fig.savefig(path, dpi=110)
        paths.append(path)
    return paths


def _hatch(i: int, j: int):
    from matplotlib.patches import Rectangle

    return Rectangle((i - 0.5, j - 0.5), 1, 1, fill=False, hatch="///", edgecolor="red", linewidth=0)


#: Metrics of :func:`design_maps`: column -> (label, log scale).
DESIGN_METRICS = {"fraction_vdot_nonpositive": ("share of samples with V̇ ≤ tol", False),
                  "rms": ("E, RMS over the joints (rad)", True),
                  "chattering": ("chattering, mean over the joints (N m/s)", True)}


def design_maps(rows: Sequence[dict[str, Any]], name: str, x: str, x_levels: Sequence[float], y: str,
                y_levels: Sequence[float], fixed: dict[str, float], modes: Sequence[str], labels: dict[str, str],
                out: Path) -> Path:
    """``out/<name>.png``: one heat map per metric of :data:`DESIGN_METRICS` (rows) and mode (columns).

    A cell is the run with ``x``, ``y`` at its levels, every design value of ``fixed`` (all the others)
    and the mode; its value is written in it; a diverged run (metric None) is grey.
    """
    out.mkdir(parents=True, exist_ok=True)
    fig = Figure(figsize=(4.0 * len(modes) + 1.2, 3.0 * len(DESIGN_METRICS)), layout="constrained")
    FigureCanvasAgg(fig)
    axs = fig.subplots(len(DESIGN_METRICS), len(modes), squeeze=False)
    for r, (metric, (label, log)) in enumerate(DESIGN_METRICS.items()):
        grids = []
        for mode in modes:
            grid = np.full((len(y_levels), len(x_levels)), np.nan)
            for row in rows:
                if row["mode"] == mode and row[x] in x_levels and row[y] in y_levels and row[metric] is not None \
                        and all(row[k] == v for k, v in fixed.items()):
                    grid[list(y_levels).index(row[y]), list(x_levels).index(row[x])] = row[metric]
            grids.append(grid)
        finite = np.concatenate([g[np.isfinite(g)] for g in grids])
        norm = (LogNorm(vmin=finite.min(), vmax=finite.max()) if log and finite.size and finite.min() > 0
                else None)
        image = None
        for c, (mode, grid) in enumerate(zip(modes, grids)):
            ax = axs[r, c]
            ax.set_facecolor("0.8")
            image = ax.imshow(np.ma.masked_invalid(grid), origin="lower", aspect="auto", cmap="viridis",
                              norm=norm, **({} if log else {"vmin": 0.0, "vmax": 1.0}))
            for j in range(len(y_levels)):
                for i in range(len(x_levels)):
                    if np.isfinite(grid[j, i]):
                        text = f"{grid[j, i]:.0%}" if not log else f"{grid[j, i]:.2g}"
                        ax.text(i, j, text, ha="center", va="center", fontsize=7, color="white")
            ax.set_xticks(range(len(x_levels)), [f"{v:g}" for v in x_levels], fontsize=7)
            ax.set_yticks(range(len(y_levels)), [f"{v:g}" for v in y_levels], fontsize=7)
            ax.set_xlabel(labels.get(x, x), fontsize=8)
            ax.set_ylabel(labels.get(y, y), fontsize=8)
            ax.set_title(f"{mode}: {label}", fontsize=8)
        if image is not None:
            fig.colorbar(image, ax=list(axs[r]), shrink=0.9)
    fig.suptitle("grey: the run diverged; other design values: "
                 + ", ".join(f"{labels.get(k, k)} = {v:g}" for k, v in fixed.items()), fontsize=8)
    path = out / f"{name}.png"
    fig.savefig(path, dpi=110)
    return path
