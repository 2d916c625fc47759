"""Running a study: in parallel on the local cores, or on Dask distributed.

Runs go out in batches (one task per batch); each worker process loads the
compiled loop of every controller once (by the library's path, rebuilding it
where the path does not exist, e.g. on a remote Dask worker). Every run is a
pure function of its :class:`~ansmc.sweep.params.RunParams` (the noise is
seeded by the run id), so the table is the same, bit for bit, whatever runs it
and in whatever order; rows come back sorted by run id.
"""

from __future__ import annotations

import logging
import os
from concurrent.futures import as_completed
from typing import Any, Callable, Sequence

from ansmc.geometry import Geometry
from ansmc.interrupts import (Interrupted, SweepInterrupted, acknowledge, deferred_signals, ignored_by_children,
                              process_pool)
from ansmc.sweep.loop import LoopLibrary, library_for, run_one
from ansmc.sweep.params import RunParams

__all__ = ["ENGINES", "execute", "run_batch"]

#: ``local``: concurrent.futures processes; ``dask``: a Dask distributed LocalCluster,
#: or the scheduler at an address.
ENGINES = ("local", "dask")

Progress = Callable[[float], None]


def run_batch(libraries: dict[str, LoopLibrary], batch: Sequence[RunParams]) -> list[dict[str, Any]]:
    """The rows of one batch of runs (a task of either engine)."""
    return [run_one(libraries[params.controller], params) for params in batch]


def _batches(runs: Sequence[RunParams], workers: int, batch_size: int | None) -> list[list[RunParams]]:
    size = batch_size or max(1, min(50, len(runs) // (8 * workers)))
    return [list(runs[i:i + size]) for i in range(0, len(runs), size)]


def execute(geom: Geometry, runs: Sequence[RunParams], engine: str = "local", workers: int | None = None,
            scheduler: str | None = None, batch_size: int | None = None,
            progress: Progress | None = None, trajectory: Any = None) -> list[dict[str, Any]]:
    """Run ``runs``; returns their rows sorted by run id.

    Parameters
    ----------
    engine : {"local", "dask"}
    workers : int, optional
        Local processes, or the LocalCluster's workers (default: all cores, ``os.cpu_count()``).
        1 with the local engine runs in this process.
    scheduler : str, optional
        Address of a running Dask scheduler (implies ``engine="dask"``).
    batch_size : int, optional
        Runs per task (default: about 8 tasks per worker, at most 50 runs each).
    trajectory : FourierTrajectory, optional
        The reference of a trajectory file (:mod:`ansmc.sim.fourier`) instead of the paper's circle.
    """
    if engine not in ENGINES:
        raise ValueError(f"unknown engine {engine!r}; available: {', '.join(ENGINES)}")
    if scheduler:
        engine = "dask"
    workers = workers or os.cpu_count() or 1
    # Compile in this process first: the workers then only load the cached libraries.
    libraries = {c: library_for(geom, c, trajectory) for c in sorted({r.controller for r in runs})}
    batches = _batches(runs, workers, batch_size)
    rows: list[dict[str, Any]] = []

    def collect(batch_rows: list[dict[str, Any]]) -> None:
        rows.extend(batch_rows)
        if progress is not None:
            progress(len(rows) / len(runs))

    try:
        if engine == "dask":
            _run_dask(libraries, batches, workers, scheduler, collect)
        elif workers == 1:
            for batch in batches:
                collect(run_batch(libraries, batch))
        else:
            with process_pool(workers) as pool:
                for future in as_completed([pool.submit(run_batch, libraries, b) for b in batches]):
                    collect(future.result())
    except Interrupted as err:
        acknowledge()  # caught: the finished runs are written as a partial result, undisturbed
        raise SweepInterrupted(err.signum, sorted(rows, key=lambda row: row["run"])) from None
    return sorted(rows, key=lambda row: row["run"])


def _run_dask(libraries: dict[str, LoopLibrary], batches: list[list[RunParams]], workers: int,
              scheduler: str | None, collect: Callable[[list[dict[str, Any]]], None]) -> None:
    try:
        from distributed import Client, LocalCluster, as_completed as dask_completed
    except ImportError as err:
        raise ValueError(f"the Dask engine needs dask[distributed] ({err}): "
                         "python3 -m pip install -e '.[sweep]'") from None
    cluster = None
    try:
        if scheduler is None:
            # The workers ignore SIGINT (a terminal's Ctrl-C goes to the whole process group: this
            # process decides, then closes the cluster); a signal meanwhile arrives once ``cluster``
            # is set. silence_logs: the workers' warnings about cancelled tasks are not the user's.
            with ignored_by_children():
                cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                       dashboard_address=None, silence_logs=logging.ERROR)
        try:
            client = Client(scheduler or cluster)
        except OSError as err:
            raise ValueError(f"cannot reach the Dask scheduler at {scheduler}: {err}") from None
        with client:
            futures = [client.submit(run_batch, libraries, b, pure=False) for b in batches]
            for future in dask_completed(futures):
                collect(future.result())
    finally:
        if cluster is not None:
            with deferred_signals():  # an interrupt's retry must not abort the close (the workers
                cluster.close()       # would then wait for distributed's exit hook, 10 s)
