"""Joint logs: the file format, and the signals identification needs from them.

Log file: CSV (a header line, comma-separated) or Parquet (by the file
extension ``.csv`` / ``.parquet``), one row per sample at a constant sample time:

| column | unit | required |
|---|---|---|
| ``t`` | s | yes |
| ``theta_a1``, ``theta_a2``, ``theta_a3`` | rad (active joint angles) | yes |
| ``tau_a1``, ``tau_a2``, ``tau_a3`` | N m (measured joint torques) | yes |
| ``dtheta_a1..3`` | rad/s | no |
| ``ddtheta_a1..3`` | rad/s^2 | no |

Missing rates and accelerations are estimated by a zero-phase filter
(:class:`FilterOptions`): the unwrapped angles go through a Butterworth
low-pass run forwards and backwards (``scipy.signal.filtfilt``), then central
differences (``numpy.gradient``) give the rates and, once more, the
accelerations. The torques go through the same filter (so both sides of
``tau = Y pi`` see the same filter), and the samples within ``trim`` seconds of
either end, where filtfilt's edge transients live, are dropped.

The logged torque of row k is the one applied from ``t_k`` to ``t_k+1`` (a drive's
zero-order hold, as the PD loop of :mod:`ansmc.interop.mujoco_log` applies it); the
central second difference at ``t_k`` sees the mean of rows k-1 and k, so with
``FilterOptions.hold`` (default) that mean is what is fitted.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np
import scipy.signal

from ansmc.derive.casadi_model import model_functions
from ansmc.geometry import Geometry, GeometryError
from ansmc.kinematics import fk_batch, ik, joint_accelerations, joint_rates, wrap_angle
from ansmc.sim.plant import PlantOptions, friction_expr

__all__ = ["MIN_SAMPLES", "JointLog", "FilterOptions", "Samples", "read_log", "write_log", "prepare", "LogError"]


#: Fewest samples (3 joint equations each) left for the fit after trimming and decimation.
MIN_SAMPLES = 20


class LogError(GeometryError):
    """A log file that cannot be read or used.

    Examples
    --------
    >>> from pathlib import Path
    >>> from ansmc.identify import read_log
    >>> _ = Path("short.csv").write_text("t,theta_a1,theta_a2,theta_a3,tau_a1,tau_a2,tau_a3\\n0,0,0,0,0,0,0\\n")
    >>> read_log("short.csv")
    Traceback (most recent call last):
    ...
    ansmc.identify.log.LogError: short.csv: 1 rows; identification needs at least 100 samples
    """


@dataclass(frozen=True)
class JointLog:
    """A log in memory: ``t`` (n,), the others (n, 3); rates and accelerations may be None.

    Examples
    --------
    >>> import numpy as np
    >>> from ansmc.identify import JointLog
    >>> t = np.arange(0.0, 1.0, 0.001)
    >>> log = JointLog(t, np.zeros((t.size, 3)), np.zeros((t.size, 3)))
    >>> log.theta_a.shape, log.dtheta_a is None
    ((1000, 3), True)
    """

    t: np.ndarray
    theta_a: np.ndarray
    tau: np.ndarray
    dtheta_a: np.ndarray | None = None
    ddtheta_a: np.ndarray | None = None

    @classmethod
    def of_motion(cls, geom: Geometry, t: np.ndarray, X: np.ndarray, dX: np.ndarray, ddX: np.ndarray,
                  plant: PlantOptions = PlantOptions()) -> JointLog:
        """The noise-free log of the rigid model moving along a pose path: what an ideal robot records.

        The joint angles by inverse kinematics, their rates and accelerations from the pose's
        (:func:`ansmc.kinematics.joint_rates`, :func:`~ansmc.kinematics.joint_accelerations`),
        and the torques by inverse dynamics plus the plant's joint friction (eq. 31, ``plant``'s;
        no model error or disturbance enters a log of the robot itself).

        Parameters
        ----------
        geom : Geometry
        t : ndarray, (n,)
            Times, s.
        X, dX, ddX : ndarray, (n, 3)
            Poses (m, m, rad) and their first and second time derivatives.
        plant : PlantOptions
            The friction (default eq. 31's: 2 N m s/rad viscous, 0.01 N m Coulomb).

        Examples
        --------
        8 s at 500 Hz of a small motion about home, the log the identification examples use:

        >>> import numpy as np
        >>> import ansmc
        >>> from ansmc.identify import JointLog
        >>> geom = ansmc.Geometry.table_i()
        >>> t = np.arange(0.0, 8.0, 0.002)
        >>> w, a = 2 * np.pi * np.array([0.25, 0.375, 0.5]), np.array([0.02, 0.02, 0.3])
        >>> X = geom.home + a * np.sin(w * t[:, None])
        >>> dX, ddX = a * w * np.cos(w * t[:, None]), -a * w**2 * np.sin(w * t[:, None])
        >>> log = JointLog.of_motion(geom, t, X, dX, ddX)
        >>> from ansmc.sim.plant import PlantOptions
        >>> rigid = JointLog.of_motion(geom, t, X, dX, ddX, PlantOptions(friction=False))
        >>> d = log.dtheta_a
        >>> log.tau.shape, bool(np.allclose(log.tau - rigid.tau, 2.0 * d + 0.01 * np.sign(d), rtol=0, atol=1e-12))
        ((4000, 3), True)
        """
        theta = ik(geom, X)[0]
        dtheta, ddtheta = joint_rates(geom, X, dX)[0], joint_accelerations(geom, X, dX, ddX)[0]
        rate = ca.SX.sym("dtheta_a", 3)
        friction = ca.Function("friction", [rate], [friction_expr(plant, rate)]).map(t.size)
        tau = (model_functions(geom)["inverse_dynamics"].map(t.size)(X.T, dtheta.T, ddtheta.T).full().T
               + friction(dtheta.T).full().T)
        return cls(t, theta, tau, dtheta, ddtheta)


@dataclass(frozen=True)
class FilterOptions:
    """Zero-phase Butterworth low-pass applied before differentiation.

    Attributes
    ----------
    cutoff : float
        Hz (default 10 Hz: 16 times the highest harmonic of the default excitation).
    order : int
        Of the Butterworth filter (run twice by filtfilt: the amplitude response is squared).
    trim : float
        s dropped at each end of the log.
    hold : bool
        The torques are held from one sample to the next (see the module docstring).
    decimate : bool
        Keep every k-th filtered sample, ``k = floor(rate / (4 cutoff))`` (25 at 1 kHz and
        10 Hz): what the filter passes is kept, and the residuals of the fit are close
        to uncorrelated, so the least-squares standard deviations are honest.

    Examples
    --------
    >>> from ansmc.identify import FilterOptions
    >>> FilterOptions()
    FilterOptions(cutoff=10.0, order=4, trim=0.5, hold=True, decimate=True)
    """

    cutoff: float = 10.0
    order: int = 4
    trim: float = 0.5
    hold: bool = True
    decimate: bool = True


@dataclass(frozen=True)
class Samples:
    """The signals of a log ready for the regressor: each (n, 3), ``t`` (n,).

    Examples
    --------
    :func:`prepare` of a log with its rates and accelerations (no filter; the ends trimmed):

    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.identify import JointLog
    >>> geom = ansmc.Geometry.table_i()
    >>> t = np.arange(0.0, 8.0, 0.002)                  # a noise-free log: 8 s at 500 Hz
    >>> w, a = 2 * np.pi * np.array([0.25, 0.375, 0.5]), np.array([0.02, 0.02, 0.3])
    >>> X = geom.home + a * np.sin(w * t[:, None])
    >>> dX, ddX = a * w * np.cos(w * t[:, None]), -a * w**2 * np.sin(w * t[:, None])
    >>> log = JointLog.of_motion(geom, t, X, dX, ddX)          # noise-free, eq. (31) friction
    >>> from ansmc.identify import prepare
    >>> samples = prepare(geom, log)
    >>> samples.t.size < t.size, samples.X.shape[1], float(samples.t[0])       # decimated, 0.5 s trimmed
    (True, 3, 0.504)
    >>> X_true = geom.home + a * np.sin(w * samples.t[:, None])               # FK finds the poses
    >>> float(np.abs(samples.X - X_true).max()) < 1e-9
    True
    """

    t: np.ndarray
    X: np.ndarray
    theta_a: np.ndarray
    dtheta_a: np.ndarray
    ddtheta_a: np.ndarray
    tau: np.ndarray

    def select(self, mask: np.ndarray) -> "Samples":
        """The samples where mask is true.

        Examples
        --------
        >>> import numpy as np
        >>> import ansmc
        >>> from ansmc.identify import JointLog
        >>> geom = ansmc.Geometry.table_i()
        >>> t = np.arange(0.0, 8.0, 0.002)                  # a noise-free log: 8 s at 500 Hz
        >>> w, a = 2 * np.pi * np.array([0.25, 0.375, 0.5]), np.array([0.02, 0.02, 0.3])
        >>> X = geom.home + a * np.sin(w * t[:, None])
        >>> dX, ddX = a * w * np.cos(w * t[:, None]), -a * w**2 * np.sin(w * t[:, None])
        >>> log = JointLog.of_motion(geom, t, X, dX, ddX)          # noise-free, eq. (31) friction
        >>> from ansmc.identify import prepare
        >>> samples = prepare(geom, log)
        >>> moving = np.all(np.abs(samples.dtheta_a) > 0.05, axis=1)
        >>> samples.select(moving).t.size < samples.t.size, samples.select(moving).tau.shape[1]
        (True, 3)
        """
        return Samples(*(getattr(self, k)[mask] for k in ("t", "X", "theta_a", "dtheta_a", "ddtheta_a", "tau")))


_REQUIRED = ("t", *(f"theta_a{i}" for i in (1, 2, 3)), *(f"tau_a{i}" for i in (1, 2, 3)))
_OPTIONAL = (*(f"dtheta_a{i}" for i in (1, 2, 3)), *(f"ddtheta_a{i}" for i in (1, 2, 3)))


def write_log(log: JointLog, path: str | Path) -> Path:
    """Write a log as CSV or Parquet (by extension); rates and accelerations only when present.

    Examples
    --------
    >>> import numpy as np
    >>> from ansmc.identify import JointLog, read_log, write_log
    >>> t = np.arange(0.0, 0.2, 0.001)
    >>> log = JointLog(t, np.tile([0.1, 0.2, 0.3], (t.size, 1)), np.zeros((t.size, 3)))
    >>> path = write_log(log, "logs/run.csv")
    >>> path.as_posix(), path.read_text().splitlines()[0]
    ('logs/run.csv', 't,theta_a1,theta_a2,theta_a3,tau_a1,tau_a2,tau_a3')
    >>> write_log(log, "run.txt")
    Traceback (most recent call last):
    ...
    ansmc.identify.log.LogError: run.txt: a log file must end in .csv or .parquet
    """
    path = Path(path)
    columns = {"t": log.t}
    for name, value in (("theta_a", log.theta_a), ("tau_a", log.tau), ("dtheta_a", log.dtheta_a),
                        ("ddtheta_a", log.ddtheta_a)):
        if value is not None:
            columns |= {f"{name}{i + 1}": value[:, i] for i in range(3)}
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix == ".parquet":
        import pyarrow as pa
        import pyarrow.parquet as pq

        pq.write_table(pa.table(columns), path)
    elif path.suffix == ".csv":
        data = np.column_stack(list(columns.values()))
        np.savetxt(path, data, delimiter=",", header=",".join(columns), comments="", fmt="%.17g")
    else:
        raise LogError(f"{path}: a log file must end in .csv or .parquet")
    return path


def read_log(path: str | Path) -> JointLog:
    """Read a log file (format in the module docstring).

    Raises
    ------
    LogError
        Naming the file and the column, for an unreadable file, a missing column,
        non-finite values, fewer than 100 rows or a non-constant sample time.

    Examples
    --------
    >>> import numpy as np
    >>> from ansmc.identify import JointLog, read_log, write_log
    >>> t = np.arange(0.0, 0.2, 0.001)
    >>> log = JointLog(t, np.tile([0.1, 0.2, 0.3], (t.size, 1)), np.ones((t.size, 3)))
    >>> back = read_log(write_log(log, "run.csv"))          # or .parquet
    >>> back.t.shape, bool(np.array_equal(back.theta_a, log.theta_a)), back.dtheta_a
    ((200,), True, None)
    >>> read_log("missing.csv")
    Traceback (most recent call last):
    ...
    ansmc.identify.log.LogError: missing.csv: cannot read log file: No such file or directory
    """
    path = Path(path)
    try:
        if path.suffix == ".parquet":
            import pyarrow.parquet as pq

            table = pq.read_table(path)
            columns = {name: table.column(name).to_numpy().astype(float) for name in table.column_names}
        elif path.suffix == ".csv":
            with path.open(encoding="utf-8") as f:
                header = [h.strip() for h in f.readline().split(",")]
            data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
            if data.shape[1] != len(header):
                raise LogError(f"{path}: {len(header)} column names but {data.shape[1]} values per row")
            columns = {name: data[:, j] for j, name in enumerate(header)}
        else:
            raise LogError(f"{path}: a log file must end in .csv or .parquet")
    except OSError as err:
        raise LogError(f"{path}: cannot read log file: {err.strerror or err}") from None
    except ValueError as err:
        raise LogError(f"{path}: not a numeric log: {err}") from None
    for name in _REQUIRED:
        if name not in columns:
            raise LogError(f"{path}: missing column {name!r} (required: {', '.join(_REQUIRED)})")
    for name, values in columns.items():
        if name in _REQUIRED + _OPTIONAL and not np.all(np.isfinite(values)):
            raise LogError(f"{path}: column {name!r} has a non-finite value at row {int(np.argmin(np.isfinite(values)))}")
    t = columns["t"]
    if t.size < 100:
        raise LogError(f"{path}: {t.size} rows; identification needs at least 100 samples")
    dt = np.diff(t)
    if not (dt.min() > 0 and dt.max() - dt.min() <= 1e-6 * dt.mean()):
        raise LogError(f"{path}: column 't' must increase at a constant sample time "
                       f"(steps from {dt.min():.6g} to {dt.max():.6g} s)")

    def triple(stem: str) -> np.ndarray | None:
        names = [f"{stem}{i}" for i in (1, 2, 3)]
        present = [n in columns for n in names]
        if any(present) and not all(present):
            raise LogError(f"{path}: columns {', '.join(names)} must come together")
        return np.column_stack([columns[n] for n in names]) if all(present) else None

    return JointLog(t, triple("theta_a"), triple("tau_a"), triple("dtheta_a"), triple("ddtheta_a"))  # type: ignore[arg-type]


def prepare(geom: Geometry, log: JointLog, options: FilterOptions = FilterOptions()) -> Samples:
    """Filter and differentiate a log, find the platform poses by FK, trim the ends.

    Rates and accelerations of the log are used when present (the torques are then
    not filtered either); otherwise they are estimated as the module docstring says.

    Examples
    --------
    Without logged rates they are estimated by the zero-phase filter and central differences:

    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.identify import JointLog
    >>> geom = ansmc.Geometry.table_i()
    >>> t = np.arange(0.0, 8.0, 0.002)                  # a noise-free log: 8 s at 500 Hz
    >>> w, a = 2 * np.pi * np.array([0.25, 0.375, 0.5]), np.array([0.02, 0.02, 0.3])
    >>> X = geom.home + a * np.sin(w * t[:, None])
    >>> dX, ddX = a * w * np.cos(w * t[:, None]), -a * w**2 * np.sin(w * t[:, None])
    >>> log = JointLog.of_motion(geom, t, X, dX, ddX)          # noise-free, eq. (31) friction
    >>> from ansmc.identify import FilterOptions, prepare
    >>> samples = prepare(geom, JointLog(t, log.theta_a, log.tau))          # angles and torques only
    >>> exact = np.stack([np.interp(samples.t, t, log.dtheta_a[:, j]) for j in range(3)], axis=-1)
    >>> samples.t.size, float(np.abs(samples.dtheta_a - exact).max()) < 1e-4                  # rad/s
    (292, True)
    >>> prepare(geom, log, FilterOptions(cutoff=400.0))
    Traceback (most recent call last):
    ...
    ansmc.identify.log.LogError: filter cutoff 400.0 Hz must be in (0, 250) Hz (Nyquist of the log)
    """
    h = float(log.t[1] - log.t[0])
    nyquist = 0.5 / h
    if not 0.0 < options.cutoff < nyquist:
        raise LogError(f"filter cutoff {options.cutoff} Hz must be in (0, {nyquist:g}) Hz (Nyquist of the log)")
    theta = np.unwrap(log.theta_a, axis=0)
    if log.dtheta_a is not None and log.ddtheta_a is not None:
        dtheta, ddtheta, tau = log.dtheta_a, log.ddtheta_a, log.tau
    else:
        tau = log.tau.copy()
        if options.hold:
            tau[1:] = 0.5 * (log.tau[1:] + log.tau[:-1])
        b, a = scipy.signal.butter(options.order, options.cutoff / nyquist)
        theta = scipy.signal.filtfilt(b, a, theta, axis=0)
        tau = scipy.signal.filtfilt(b, a, tau, axis=0)
        dtheta = np.gradient(theta, h, axis=0) if log.dtheta_a is None else log.dtheta_a
        ddtheta = np.gradient(dtheta, h, axis=0)
    keep = (log.t >= log.t[0] + options.trim) & (log.t <= log.t[-1] - options.trim)
    if options.decimate:
        keep &= np.arange(log.t.size) % max(1, int(0.25 * (1.0 / h) / options.cutoff)) == 0
    if keep.sum() < MIN_SAMPLES:
        raise LogError(f"the log ({log.t[-1] - log.t[0]:.3g} s) leaves {int(keep.sum())} samples after a trim of "
                       f"{options.trim} s at each end and the decimation; identification needs at least {MIN_SAMPLES}")
    wrapped = wrap_angle(theta)
    X = fk_batch(geom, wrapped[keep])
    return Samples(log.t[keep], X, wrapped[keep], dtheta[keep], ddtheta[keep], tau[keep])
