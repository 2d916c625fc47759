"""A run's figures drawn by a process started before the runs, so that matplotlib loads meanwhile.

Importing matplotlib and the figure modules takes about 0.3 s, as long as the runs, the Lyapunov
monitors and the JSON files of ``ansmc reproduce`` together, and the figures cannot start before
both. :func:`figure_server` forks a process that imports them while the command runs its
simulations; the runs then travel to it and it draws them in its own pool of figure workers
(:func:`ansmc.analysis.figures.render_figures`), which fork from it with matplotlib loaded. The
command's process never imports matplotlib.

The runs travel through memory the two processes share (an anonymous mapping made before the
fork, :data:`CHANNEL_BYTES`): pickled with protocol 5, the contiguous arrays out of band, so the
server reads them in place. Some 40 MB for ``reproduce``: 0.09 s instead of 0.19 s through the
pool's pipe (measured side by side, loaded machine). Larger runs go through the pipe.

Where there is one core, or ``fork`` is not the start method, the figures are drawn in the
command's process as before (:func:`draw_run_figures`).
"""

from __future__ import annotations

import mmap
import multiprocessing
import os
import pickle
import signal
from contextlib import contextmanager
from multiprocessing.synchronize import Event
from pathlib import Path
from types import FrameType
from typing import Any, Callable, Iterator, Mapping, NamedTuple

from ansmc.analysis.lyapunov import LyapunovReport
from ansmc.geometry import Geometry
from ansmc.interrupts import forks_in_parallel, process_pool, terminate, usable_cores
from ansmc.sim.closed_loop import SimResult

__all__ = ["CHANNEL_BYTES", "StartFigures", "draw_here", "draw_run_figures", "figure_server"]

#: ``(results, reports, geom, out_dir) -> wait``: starts drawing what :func:`draw_run_figures`
#: draws; ``wait()`` returns its files once they are written.
StartFigures = Callable[[Mapping[str, SimResult], Mapping[str, LyapunovReport], Geometry, Path],
                        Callable[[], list[Path]]]

#: Size of the memory shared with the server for the runs, bytes: reserved, not used, until
#: written (``reproduce`` writes some 42 MB; a run of 10 times the paper's length would not fit).
CHANNEL_BYTES = 256 * 2**20


class _Shared(NamedTuple):
    """What the command's process and the server being started share (inherited at the fork)."""

    channel: mmap.mmap | None
    #: Set when the runs are being handed over: the server then skips its warm-up.
    handing_over: Event


_SHARED: list[_Shared] = []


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


def draw_here(results: Mapping[str, SimResult], reports: Mapping[str, LyapunovReport], geom: Geometry,
              out_dir: Path) -> Callable[[], list[Path]]:
    """:data:`StartFigures` in this process: draws at once (:func:`draw_run_figures`)."""
    files = draw_run_figures(results, reports, geom, out_dir)
    return lambda: files


def _hand_over(channel: mmap.mmap, data: Any) -> list[tuple[int, int]] | None:
    """Write ``data`` into ``channel``: its protocol-5 pickle, then the out-of-band buffers; the
    (start, length) of each, or None if they do not fit."""
    buffers: list[pickle.PickleBuffer] = []
    head = pickle.dumps(data, protocol=5, buffer_callback=buffers.append)
    parts = [memoryview(head), *(buffer.raw() for buffer in buffers)]
    if sum(part.nbytes for part in parts) > len(channel):
        return None
    spans, start = [], 0
    for part in parts:
        channel[start:start + part.nbytes] = part
        spans.append((start, part.nbytes))
        start += part.nbytes
    return spans


def _draw_handed_over(spans: list[tuple[int, int]]) -> list[Path]:
    """In the server: the runs that :func:`_hand_over` wrote (their arrays read in place), drawn."""
    channel = _SHARED[0].channel
    assert channel is not None          # spans are only handed over through a channel
    view = memoryview(channel)
    (start, length), *arrays = spans
    data = pickle.loads(view[start:start + length], buffers=[view[a:a + n] for a, n in arrays])
    return draw_run_figures(*data)


def _load() -> None:
    """The server's first task: load the figure modules, see that its own figure workers go with it
    when it is terminated (an interrupt of the command), and, if the runs are not on their way yet,
    load what every figure worker would load at its first figure (:func:`ansmc.analysis.figures.warm_up`:
    done once here, not in each worker; skipped when it would make the runs wait, as after the one
    run of ``ansmc simulate``)."""
    signal.signal(signal.SIGTERM, _terminate_with_workers)
    from ansmc.analysis.figures import warm_up
    import ansmc.analysis.lyapunov_figures  # noqa: F401 (loaded now, while the command runs)

    if not _SHARED[0].handing_over.is_set():
        warm_up()


def _terminate_with_workers(signum: int, frame: FrameType | None) -> None:
    terminate(multiprocessing.active_children())
    os._exit(128 + signum)


@contextmanager
def figure_server() -> Iterator[StartFigures]:
    """A function that has a run's figures drawn (as :func:`draw_run_figures`) by a process started now.

    The process is forked on entry and starts loading matplotlib; the function hands it the runs
    and returns at once a ``wait()`` that returns the files once they are written (the caller
    writes its other files meanwhile). It leaves with the block: on an exception (an interrupt
    included) it is terminated with its figure workers, so that a folder the block removes is
    not written to afterwards.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.analysis.figure_server import figure_server
    >>> from ansmc.sim import Scenario, simulate
    >>> geom = ansmc.Geometry.table_i()
    >>> with figure_server() as start:
    ...     run = simulate(geom, Scenario(controller="smc", duration=0.3))
    ...     wait = start({"smc": run}, {}, geom, Path("figures"))
    ...     files = wait()
    >>> [path.name for path in files]
    ['fig5_xy.png', 'fig6_phi.png', 'fig7_errors.png', 'fig8_torques.png']
    """
    if not forks_in_parallel(usable_cores()):
        yield draw_here
        return
    try:
        channel = mmap.mmap(-1, CHANNEL_BYTES)
    except OSError:                     # no memory to set aside: the runs go through the pool's pipe
        channel = None
    shared = _Shared(channel, multiprocessing.Event())
    _SHARED[:] = [shared]               # inherited by the server, which forks now
    try:
        with process_pool(1) as server:
            loaded = server.submit(_load)

            def start(results: Mapping[str, SimResult], reports: Mapping[str, LyapunovReport], geom: Geometry,
                      out_dir: Path) -> Callable[[], list[Path]]:
                shared.handing_over.set()
                data = (dict(results), dict(reports), geom, Path(out_dir))
                loaded.result()
                spans = _hand_over(shared.channel, data) if shared.channel is not None else None
                handed = (server.submit(_draw_handed_over, spans) if spans is not None
                          else server.submit(draw_run_figures, *data))
                return handed.result

            yield start
    finally:
        _SHARED.clear()
        if shared.channel is not None:
            shared.channel.close()
