"""Ctrl-C and SIGTERM: one exception for both, deferred around critical sections.

:func:`install` (called by :func:`ansmc.cli.main`) makes SIGINT and SIGTERM raise
:class:`Interrupted` in the main thread, so ``finally`` blocks and context
managers clean up (staging folders, worker processes) and the CLI exits with
128 + the signal number (130, 143). :func:`deferred_signals` holds a signal
back until a short critical section (the switch of an output folder) is done.
Worker processes of :func:`process_pool` call :func:`worker_signals`: they
ignore SIGINT (the terminal sends it to the whole process group; the parent
decides) and die on SIGTERM, which the parent sends when it stops them on any
exception, so no worker outlives the command.
"""

from __future__ import annotations

import gc
import multiprocessing
import os
import signal
import sys
import threading
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager
from types import FrameType
from typing import Any, Iterable, Iterator

__all__ = ["Interrupted", "SweepInterrupted", "acknowledge", "blocked", "deferred_signals",
           "forks_in_parallel", "ignored_by_children", "install", "process_pool", "terminate", "usable_cores",
           "worker_signals"]

_SIGNALS = (signal.SIGINT, signal.SIGTERM)


class Interrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM arrived; ``signum`` says which, ``exit_code`` is 128 + signum."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum

    @property
    def exit_code(self) -> int:
        return 128 + self.signum


class SweepInterrupted(Interrupted):
    """A sweep stopped by SIGINT or SIGTERM: ``rows`` are the runs finished so far (sorted by run
    id); :func:`ansmc.sweep.run_sweep` sets ``output`` once it has written them as a partial result."""

    def __init__(self, signum: int, rows: list[dict[str, Any]]) -> None:
        super().__init__(signum)
        self.rows = rows
        self.output: Any = None


#: The signal being delivered, until :func:`acknowledge`: Python ignores an exception raised in
#: a ``__del__`` method, a weakref callback or an at-fork hook, and a handler can run in any of
#: them, so the interrupt is raised again every :data:`_RETRY` s until some code catches it.
_pending: list[int] = []
_RETRY = 0.5


def _raise(signum: int, frame: FrameType | None) -> None:
    if not _pending:
        _pending.append(signum)
    signal.setitimer(signal.ITIMER_REAL, _RETRY)
    raise Interrupted(_pending[0])


def _again(signum: int, frame: FrameType | None) -> None:
    if _pending:
        _raise(_pending[0], frame)


def _unraisable(unraisable: Any, default: Any = sys.unraisablehook) -> None:
    """``sys.unraisablehook``: an :class:`Interrupted` that Python could not raise (the handler ran
    in a ``__del__`` or a callback) is dropped silently, the retry raises it again where it can
    be caught; anything else goes to the hook in place when this module was imported (Python's
    default, unless something replaced it earlier)."""
    if not isinstance(unraisable.exc_value, Interrupted):
        default(unraisable)


def install() -> None:
    """Make SIGINT and SIGTERM raise :class:`Interrupted`, again every half second until
    :func:`acknowledge` (main thread only; elsewhere a no-op). An interrupt that lands in a
    ``__del__`` method is not reported as "Exception ignored in ..." with a traceback."""
    if threading.current_thread() is threading.main_thread():
        for sig in _SIGNALS:
            signal.signal(sig, _raise)
        signal.signal(signal.SIGALRM, _again)
        sys.unraisablehook = _unraisable


def acknowledge() -> None:
    """Called where an :class:`Interrupted` is caught on purpose: stop raising it again."""
    _pending.clear()
    signal.setitimer(signal.ITIMER_REAL, 0.0)


@contextmanager
def deferred_signals() -> Iterator[None]:
    """Hold SIGINT and SIGTERM (and the retry of one already delivered) during the block, then
    raise :class:`Interrupted` for the first one."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    pending: list[int] = list(_pending[:1])
    previous = {sig: signal.signal(sig, lambda signum, frame: pending.append(signum))
                for sig in (*_SIGNALS, signal.SIGALRM)}
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    if pending:
        if signal.SIGALRM in pending:
            pending.remove(signal.SIGALRM)
        if pending:
            _raise(pending[0], None)


@contextmanager
def blocked(signals: tuple[int, ...] = _SIGNALS) -> Iterator[None]:
    """Block ``signals`` in the main thread during the block (elsewhere a no-op); one that
    arrives meanwhile is delivered at the end. Processes started inside inherit the mask, forked
    or spawned: Python leaves a blocked signal blocked, so they never see a terminal's Ctrl-C."""
    main = threading.current_thread() is threading.main_thread()
    if main:
        signal.pthread_sigmask(signal.SIG_BLOCK, signals)
    try:
        yield
    finally:
        if main:
            signal.pthread_sigmask(signal.SIG_UNBLOCK, signals)


@contextmanager
def ignored_by_children() -> Iterator[None]:
    """Processes started during the block ignore SIGINT (the terminal's Ctrl-C goes to the whole
    process group: the parent decides and stops them); SIGINT and SIGTERM are held back meanwhile
    and delivered to this process at the end (main thread only; elsewhere a no-op).

    The ignored disposition survives ``exec``, so this holds for spawned processes too (a held
    signal stays pending on Linux although ignored: a blocked signal is never discarded).
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    with blocked():
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
        try:
            yield
        finally:
            signal.signal(signal.SIGINT, previous)


def worker_signals() -> None:
    """Initializer of worker processes: ignore SIGINT, terminate on SIGTERM (then unblock both,
    which :func:`process_pool` blocked around the fork)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, _SIGNALS)


def usable_cores() -> int:
    """The cores this process may run on (its CPU affinity where the system has one), for sizing
    a :func:`process_pool`.

    Examples
    --------
    >>> from ansmc.interrupts import usable_cores
    >>> usable_cores() >= 1
    True
    """
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


def forks_in_parallel(processes: int) -> bool:
    """Whether ``processes`` processes can share work here by forking: two or more, and ``fork``
    the start method (the workers then inherit what they work on instead of receiving it).

    Examples
    --------
    >>> from ansmc.interrupts import forks_in_parallel
    >>> forks_in_parallel(1)
    False
    """
    return processes >= 2 and multiprocessing.get_start_method() == "fork"


def terminate(processes: Iterable[multiprocessing.process.BaseProcess]) -> None:
    """Stop ``processes`` now: SIGTERM to each, then up to 2 s for each to end, then SIGKILL to any
    that has not; all are reaped. Those that have ended already are only reaped.

    Examples
    --------
    >>> import multiprocessing, time
    >>> from ansmc.interrupts import terminate
    >>> sleeper = multiprocessing.get_context("fork").Process(target=time.sleep, args=(60,))
    >>> sleeper.start()
    >>> terminate([sleeper])
    >>> sleeper.is_alive(), sleeper.exitcode
    (False, -15)
    """
    processes = list(processes)
    for process in processes:
        process.terminate()
    for process in processes:
        process.join(timeout=2.0)
        if process.is_alive():
            process.kill()
            process.join()


@contextmanager
def process_pool(max_workers: int | None = None) -> Iterator[ProcessPoolExecutor]:
    """A process pool whose workers leave with the block: on any exception (an interrupt
    included) the tasks not started are cancelled and the workers terminated at once, instead
    of waiting for the running tasks as ``with ProcessPoolExecutor()`` does."""
    pool = ProcessPoolExecutor(max_workers=max_workers, initializer=worker_signals)
    # The workers are forked at the first submission. A signal handled during the fork would
    # run in an at-fork hook, where Python ignores the exception (the interrupt would be lost,
    # in the parent or in a child before its initializer): hold both signals until the fork is done.
    # A signal held meanwhile is raised at the unblocking, inside the try: the workers then stop too.
    try:
        with blocked():
            # Frozen, the parent's objects are left out of the workers' garbage collections, which
            # would otherwise write to (and so copy) every page of them: 18 % fewer page faults
            # and about 0.05 CPU s less in the two workers of `ansmc simulate`'s figures.
            gc.freeze()
            try:
                pool.submit(int)
            finally:
                gc.unfreeze()
        yield pool
    except BaseException:
        with deferred_signals():  # no second interrupt between the terminations
            processes = list((pool._processes or {}).values())
            pool.shutdown(wait=False, cancel_futures=True)
            terminate(processes)
        raise
    pool.shutdown()
