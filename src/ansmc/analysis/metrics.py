"""Metrics of a run (conventions §7): Table III's RMS errors, chattering, convergence, peaks.

All metrics take arrays (sampled every step h) and return plain floats or
lists, ready for JSON.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ansmc.sim.closed_loop import SimResult

__all__ = ["PAPER_TABLE_III", "check_window", "rms_errors", "total_variation_rate", "convergence_time", "summary"]

#: The paper's Table III, RMS joint errors over t = 1..20 s, rad.
PAPER_TABLE_III = {
    "smc": (3.043e-4, 3.634e-4, 3.269e-4),
    "ansmc_pid": (1.624e-5, 1.274e-5, 0.769e-5),
    "ansmc_itsm": (1.181e-6, 0.927e-6, 0.500e-6),
}

#: The evaluation window of eq. (33), s.
WINDOW = (1.0, 20.0)
#: The error band of the convergence time, rad, and the time it must hold until, s.
CONVERGENCE_BAND = 1e-3
CONVERGENCE_UNTIL = 8.0


def check_window(duration: float, h: float) -> None:
    """Refuse a run too short for the metrics: the window of eq. (33) must hold two samples.

    Raises
    ------
    ValueError
        Naming the duration and the shortest one the metrics can handle.
    """
    if duration < WINDOW[0] + h * (1.0 - 1e-9):
        raise ValueError(f"--duration {duration:g} s: the metrics (RMS and chattering over t = {WINDOW[0]:g}.."
                         f"{WINDOW[1]:g} s, eq. 33) need a run of at least {WINDOW[0] + h:g} s")


def _window(t: np.ndarray, start: float, stop: float) -> np.ndarray:
    """The samples of ``t`` in [start, stop] (to rounding); at least two, or a ValueError naming the window."""
    tol = 1e-9 * max(1.0, stop)
    mask = (t >= start - tol) & (t <= stop + tol)
    if np.count_nonzero(mask) < 2:
        raise ValueError(f"the window t = {start:g}..{stop:g} s holds {np.count_nonzero(mask)} of the run's "
                         f"samples (t = {t[0]:g}..{t[-1]:g} s); the metrics need at least two")
    return mask


def rms_errors(t: np.ndarray, e: np.ndarray, window: tuple[float, float] = WINDOW) -> list[float]:
    """E_i of eq. (33): RMS of e_i over the samples in ``window``, rad, per joint.

    Examples
    --------
    >>> import numpy as np
    >>> from ansmc.analysis import rms_errors
    >>> t = np.linspace(0.0, 20.0, 20001)
    >>> e = np.stack([1e-3 * np.sin(t)] * 3, axis=-1)
    >>> [round(E, 7) for E in rms_errors(t, e)]
    [0.0007086, 0.0007086, 0.0007086]
    """
    mask = _window(t, *window)
    return np.sqrt(np.mean(e[mask] ** 2, axis=0)).tolist()


def total_variation_rate(t: np.ndarray, tau: np.ndarray, window: tuple[float, float] = WINDOW) -> list[float]:
    """Chattering: total variation of tau_i per second over ``window``, N m/s, per joint.

    Examples
    --------
    A torque switching between ±0.5 N m every 10 ms varies by 1 N m a hundred times a second:

    >>> import numpy as np
    >>> from ansmc.analysis import total_variation_rate
    >>> t = np.linspace(0.0, 20.0, 20001)
    >>> tau = np.stack([0.5 * np.sign(np.sin(np.pi * t / 0.01 + 0.1)), np.zeros_like(t), 0.1 * t], axis=-1)
    >>> [round(v, 3) for v in total_variation_rate(t, tau)]          # N m/s
    [100.0, 0.0, 0.1]
    >>> total_variation_rate(t[:500], tau[:500])                     # 0.5 s: nothing in t = 1..20 s
    Traceback (most recent call last):
    ...
    ValueError: the window t = 1..20 s holds 0 of the run's samples (t = 0..0.499 s); the metrics need at least two
    """
    mask = _window(t, *window)
    duration = t[mask][-1] - t[mask][0]
    return (np.sum(np.abs(np.diff(tau[mask], axis=0)), axis=0) / duration).tolist()


def convergence_time(t: np.ndarray, e: np.ndarray, band: float = CONVERGENCE_BAND,
                     until: float = CONVERGENCE_UNTIL) -> float | None:
    """First t after which every |e_i| < band up to ``until``, s; None if never.

    Examples
    --------
    >>> import numpy as np
    >>> from ansmc.analysis import convergence_time
    >>> t = np.linspace(0.0, 20.0, 20001)
    >>> convergence_time(t, np.exp(-t)[:, None] * np.ones(3))   # |e| < 1e-3 from t = ln 1000
    6.908
    """
    mask = t <= until + 1e-9
    outside = np.flatnonzero(np.max(np.abs(e[mask]), axis=1) >= band)
    if outside.size == 0:
        return float(t[0])
    last = outside[-1]
    return None if last + 1 >= mask.sum() else float(t[last + 1])


def summary(result: SimResult) -> dict[str, Any]:
    """The metrics of one run: ``E``, ``tv``, ``t_conv``, ``tau_peak`` and the estimate error.

    ``tau_peak`` is max |tau_i| over the run (N m); ``f_rms``/``f_err_rms`` the RMS
    of the true lumped uncertainty and of ``f - f_hat`` over the window (N m).

    Examples
    --------
    Two seconds of `smc` (the window is then t = 1…2 s):

    >>> import ansmc
    >>> from ansmc.analysis import summary
    >>> from ansmc.sim import Scenario, simulate
    >>> row = summary(simulate(ansmc.Geometry.table_i(), Scenario(controller="smc", duration=2.0)))
    >>> sorted(row), [f"{E:.2e}" for E in row["E"]], row["t_conv"]      # rad, s
    (['E', 'f_err_rms', 'f_rms', 't_conv', 'tau_peak', 'tv'], ['1.76e-03', '1.65e-03', '1.10e-03'], None)
    """
    t, e = result.t, result.e
    tau = result.signals["tau"]
    f, f_hat = result.signals["f_true"], result.signals["f_hat"]
    mask = _window(t, *WINDOW)
    return {
        "E": rms_errors(t, e),
        "tv": total_variation_rate(t, tau),
        "t_conv": convergence_time(t, e),
        "tau_peak": np.max(np.abs(tau), axis=0).tolist(),
        "f_rms": np.sqrt(np.mean(f[mask] ** 2, axis=0)).tolist(),
        "f_err_rms": np.sqrt(np.mean((f - f_hat)[mask] ** 2, axis=0)).tolist(),
    }
