"""A run's figures drawn by a process started before the runs, so that matplotlib loads meanwhile.

Importing matplotlib and the figure modules takes about 0.3 s, as long as the runs, the Lyapunov
monitors and the JSON files of ``ansmc reproduce`` together, and the figures cannot start before
both. :func:`figure_server` forks a process that imports them while the command runs its
simulations; the runs then travel to it (pickled, some 40 MB for ``reproduce``, 0.1 s) and it
draws them in its own pool of figure workers (:func:`ansmc.analysis.figures.render_figures`),
which fork from it with matplotlib loaded. The command's process never imports matplotlib.

Where there is one core, or ``fork`` is not the start method, the figures are drawn in the
command's process as before (:func:`draw_run_figures`).
"""

from __future__ import annotations

import multiprocessing
import os
import signal
from contextlib import contextmanager
from pathlib import Path
from types import FrameType
from typing import Callable, Iterator, Mapping

from ansmc.analysis.lyapunov import LyapunovReport
from ansmc.geometry import Geometry
from ansmc.interrupts import process_pool, usable_cores
from ansmc.sim.closed_loop import SimResult

__all__ = ["DrawFigures", "draw_run_figures", "figure_server"]

#: ``(results, reports, geom, out_dir) -> files``, as :func:`draw_run_figures`.
DrawFigures = Callable[[Mapping[str, SimResult], Mapping[str, LyapunovReport], Geometry, Path], list[Path]]


def draw_run_figures(results: Mapping[str, SimResult], reports: Mapping[str, LyapunovReport], geom: Geometry,
                     out_dir: Path) -> list[Path]:
    """Figs. 5-10 of ``results`` and ``lyapunov_<controller>.png`` of each report, drawn in one pool
    into ``out_dir`` (created if needed).

    Returns
    -------
    list of Path
        The files written: Figs. 5-10 (9 and 10 only with a neural controller), then the
        Lyapunov figures in the order of ``reports``.
    """
    # matplotlib loads in the process that draws, not in the module that hands the runs over.
    from ansmc.analysis.figures import figure_jobs, render_figures
    from ansmc.analysis.lyapunov_figures import lyapunov_jobs

    Path(out_dir).mkdir(parents=True, exist_ok=True)
    return render_figures(figure_jobs(results, geom, out_dir) + lyapunov_jobs(reports, out_dir))


def _load() -> None:
    """The server's first task: load the figure modules and what every figure worker would load
    at its first figure (:func:`ansmc.analysis.figures.warm_up`), and see that its own figure
    workers go with it when it is terminated (an interrupt of the command)."""
    signal.signal(signal.SIGTERM, _terminate_with_workers)
    from ansmc.analysis.figures import warm_up
    import ansmc.analysis.lyapunov_figures  # noqa: F401 (loaded now, while the command runs)

    warm_up()


def _terminate_with_workers(signum: int, frame: FrameType | None) -> None:
    workers = multiprocessing.active_children()
    for worker in workers:
        worker.terminate()
    for worker in workers:
        worker.join(1.0)
    os._exit(128 + signum)


@contextmanager
def figure_server() -> Iterator[DrawFigures]:
    """A function that draws a run's figures (as :func:`draw_run_figures`) in a process started now.

    The process is forked on entry and starts loading matplotlib; the function hands it the runs
    and returns the files once they are written. It leaves with the block: on an exception (an
    interrupt included) it is terminated with its figure workers, so that a folder the block
    removes is not written to afterwards.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.analysis.figure_server import figure_server
    >>> from ansmc.sim import Scenario, simulate
    >>> geom = ansmc.Geometry.table_i()
    >>> with figure_server() as draw:
    ...     run = simulate(geom, Scenario(controller="smc", duration=0.3))
    ...     files = draw({"smc": run}, {}, geom, Path("figures"))
    >>> [path.name for path in files]
    ['fig5_xy.png', 'fig6_phi.png', 'fig7_errors.png', 'fig8_torques.png']
    """
    if usable_cores() < 2 or multiprocessing.get_start_method() != "fork":
        yield draw_run_figures
        return
    with process_pool(1) as server:
        loaded = server.submit(_load)

        def draw(results: Mapping[str, SimResult], reports: Mapping[str, LyapunovReport], geom: Geometry,
                 out_dir: Path) -> list[Path]:
            loaded.result()
            return server.submit(draw_run_figures, dict(results), dict(reports), geom, Path(out_dir)).result()

        yield draw
