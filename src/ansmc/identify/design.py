"""Excitation design: a periodic trajectory that makes the base parameters identifiable.

The platform follows a finite Fourier series (:class:`ansmc.sim.fourier.FourierTrajectory`)
of ``N`` harmonics of a base period per coordinate. It starts at the home pose at rest
(``offset = home - sum b_k`` and ``sum_k k a_k = 0``), so a robot at rest can follow
it from t = 0. The free coefficients minimise

    log cond(W_b) + 1e3 * sum(violation^2)

with ``W_b`` the base regressor stacked over one period (:class:`DesignOptions`
samples) at the nominal model, and the violations, each relative to its limit
(:class:`DesignLimits`): the smallest |sin theta_p| below the serial margin, the
parallel measure below the parallel margin (:mod:`ansmc.kinematics`: both
singularity types, with margins above the thresholds that ``check_pose`` uses),
the largest joint speed above the speed limit, and the largest nominal torque
(rigid model plus eq. (31) friction) above the torque limit. A pose that a leg
cannot reach costs 1e6. Powell's derivative-free method runs from ``restarts``
random starts (the Coulomb columns sgn(dtheta) make the cost piecewise smooth,
which stalls gradient methods with finite differences); the best result is kept and checked with
:func:`ansmc.kinematics.check_path`.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Callable

import numpy as np
import scipy.optimize

from ansmc.derive.regressor import regressor_function, standard_parameters
from ansmc.geometry import Geometry
from ansmc.identify.base import base_regressor
from ansmc.kinematics import KinematicsError, check_path, joint_accelerations, joint_rates, parallel_measure, \
    serial_measure
from ansmc.sim.fourier import FourierTrajectory

__all__ = ["DesignLimits", "DesignOptions", "Design", "design_excitation", "excitation_metrics"]


@dataclass(frozen=True)
class DesignLimits:
    """Limits the excitation must respect.

    Attributes
    ----------
    speed : float
        Largest |dtheta_a|, rad/s.
    torque : float
        Largest |tau_a| of the nominal model with friction, N m.
    serial_margin : float
        Smallest |sin theta_p| (``check_pose`` refuses below 0.1).
    parallel_margin : float
        Smallest parallel measure (``check_pose`` refuses below 0.05).

    Examples
    --------
    >>> from ansmc.identify import DesignLimits
    >>> DesignLimits()
    DesignLimits(speed=2.0, torque=6.0, serial_margin=0.3, parallel_margin=0.15)
    """

    speed: float = 2.0
    torque: float = 6.0
    serial_margin: float = 0.3
    parallel_margin: float = 0.15


@dataclass(frozen=True)
class DesignOptions:
    """How the optimisation runs.

    Attributes
    ----------
    period : float
        Base period, s.
    harmonics : int
        N.
    samples : int
        Samples per period of the stacked regressor.
    restarts : int
        Random starts.
    evaluations : int
        Cost evaluations per start (Powell's method).
    amplitude : tuple of 3 float
        Scale of the random starting coefficients (x, y in m, phi in rad), divided by k.
    seed : int
    friction : tuple of 2 float
        Nominal (viscous, Coulomb) for the torque limit.

    Examples
    --------
    >>> from ansmc.identify import DesignOptions
    >>> options = DesignOptions(restarts=1, evaluations=40)
    >>> options.period, options.harmonics, options.samples, options.friction
    (8.0, 5, 100, (2.0, 0.01))
    """

    period: float = 8.0
    harmonics: int = 5
    samples: int = 100
    restarts: int = 2
    evaluations: int = 3000
    amplitude: tuple[float, float, float] = (0.01, 0.01, 0.1)
    seed: int = 0
    friction: tuple[float, float] = (2.0, 0.01)


@dataclass(frozen=True)
class Design:
    """The result: the trajectory and its figures (:func:`excitation_metrics`).

    Examples
    --------
    A quick, small design (the committed excitations use the defaults: minutes):

    >>> import ansmc
    >>> from ansmc.identify import DesignOptions, design_excitation
    >>> design = design_excitation(ansmc.Geometry.table_i(), options=DesignOptions(harmonics=2, restarts=1,
    ...                                                                              evaluations=40, samples=40))
    >>> design.trajectory.n_harmonics, design.metrics["speed_max"] <= design.limits.speed, sorted(design.metrics)
    (2, True, ['condition_number', 'parallel_min', 'serial_min', 'speed_max', 'torque_max'])
    """

    trajectory: FourierTrajectory
    metrics: dict[str, float]
    limits: DesignLimits
    options: DesignOptions

    def summary(self) -> dict[str, object]:
        """Everything as one flat dict (the ``[design]`` table of the trajectory file).

        Examples
        --------
        >>> import ansmc
        >>> from ansmc.identify import DesignOptions, design_excitation
        >>> design = design_excitation(ansmc.Geometry.table_i(), options=DesignOptions(harmonics=2, restarts=1,
        ...                                                                              evaluations=40, samples=40))
        >>> summary = design.summary()
        >>> summary["limit_speed"], summary["harmonics"], summary["seed"], "condition_number" in summary
        (2.0, 2, 0, True)
        """
        return {**{f"limit_{k}": v for k, v in asdict(self.limits).items()},
                "harmonics": self.options.harmonics, "seed": self.options.seed, **self.metrics}


class _Evaluator:
    """Evaluates a coefficient vector: trajectory, signals, regressor, metrics."""

    def __init__(self, geom: Geometry, limits: DesignLimits, options: DesignOptions) -> None:
        self.geom, self.limits, self.options = geom, limits, options
        self.t = np.arange(options.samples) * (options.period / options.samples)
        self.Y = regressor_function(geom).map(options.samples)
        v, c = options.friction
        self.pi = standard_parameters(geom, (v,) * 3, (c,) * 3)

    def trajectory(self, p: np.ndarray) -> FourierTrajectory:
        n = self.options.harmonics
        free = p.reshape(3, 2 * n - 1)
        a = np.zeros((3, n))
        a[:, 1:] = free[:, :n - 1]
        a[:, 0] = -(a[:, 1:] * np.arange(2, n + 1)).sum(axis=1)          # zero velocity at t = 0
        b = free[:, n - 1:]
        return FourierTrajectory.from_arrays(self.options.period, np.asarray(self.geom.home) - b.sum(axis=1), a, b)

    def metrics(self, traj: FourierTrajectory) -> dict[str, float] | None:
        X, dX, ddX = traj.states(self.t)
        try:
            serial = float(serial_measure(self.geom, X).min())
            parallel = float(parallel_measure(self.geom, X).min())
            v = joint_rates(self.geom, X, dX)[0]
            a = joint_accelerations(self.geom, X, dX, ddX)[0]
        except (KinematicsError, np.linalg.LinAlgError):
            return None
        if not (np.all(np.isfinite(v)) and np.all(np.isfinite(a))):
            return None
        n = self.t.size
        W = self.Y(X.T, v.T, a.T).full().reshape(3, n, -1).transpose(1, 0, 2)
        tau = W @ self.pi
        W_b = base_regressor(W).reshape(3 * n, -1)
        eig = np.linalg.eigvalsh(W_b.T @ W_b)                      # cond(W_b)^2 = eig_max / eig_min
        cond = math.sqrt(eig[-1] / eig[0]) if eig[0] > 0 else math.inf
        return {"condition_number": cond, "serial_min": serial, "parallel_min": parallel,
                "speed_max": float(np.abs(v).max()), "torque_max": float(np.abs(tau).max())}

    def cost(self, p: np.ndarray) -> float:
        m = self.metrics(self.trajectory(p))
        if m is None or not math.isfinite(m["condition_number"]):
            return 1e6
        L = self.limits
        violations = [max(0.0, 1.0 - m["serial_min"] / L.serial_margin),
                      max(0.0, 1.0 - m["parallel_min"] / L.parallel_margin),
                      max(0.0, m["speed_max"] / L.speed - 1.0), max(0.0, m["torque_max"] / L.torque - 1.0)]
        return math.log(m["condition_number"]) + 1e3 * sum(x * x for x in violations)


def excitation_metrics(geom: Geometry, traj: FourierTrajectory, limits: DesignLimits = DesignLimits(),
                       options: DesignOptions = DesignOptions()) -> dict[str, float] | None:
    """Condition number of the stacked base regressor over one period, and the margins and maxima.

    Returns None if a pose of the trajectory cannot be reached.

    Examples
    --------
    The committed excitation of the Table I robot:

    >>> from pathlib import Path
    >>> import ansmc
    >>> from ansmc.identify import excitation_metrics
    >>> from ansmc.sim.fourier import read_trajectory
    >>> traj = read_trajectory(Path(ansmc.__file__).parents[2] / "examples" / "trajectories" / "excitation_table_i.toml")
    >>> {name: round(value, 2) for name, value in excitation_metrics(ansmc.Geometry.table_i(), traj).items()}
    {'condition_number': 20.47, 'serial_min': 0.3, 'parallel_min': 0.15, 'speed_max': 1.07, 'torque_max': 2.26}
    """
    return _Evaluator(geom, limits, options).metrics(traj)


def design_excitation(geom: Geometry, limits: DesignLimits = DesignLimits(), options: DesignOptions = DesignOptions(),
                      progress: Callable[[str], None] | None = None) -> Design:
    """Optimise an excitation trajectory (see the module docstring).

    Raises
    ------
    KinematicsError
        If no start gives a trajectory that respects the limits.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.identify import DesignLimits, DesignOptions, design_excitation
    >>> options = DesignOptions(harmonics=2, restarts=1, evaluations=40, samples=40)
    >>> design = design_excitation(ansmc.Geometry.table_i(), options=options)
    >>> design.metrics["torque_max"] <= DesignLimits().torque, design.trajectory.period
    (True, 8.0)
    """
    ev = _Evaluator(geom, limits, options)
    rng = np.random.default_rng(options.seed)
    k = np.arange(1, options.harmonics + 1)
    scale = np.asarray(options.amplitude)[:, None] / np.concatenate([k[1:], k])[None, :]
    best: tuple[float, np.ndarray] | None = None
    for r in range(options.restarts):
        z0 = rng.normal(0.0, 1.0, scale.size)        # coefficients in units of scale: all of order 1
        for _ in range(50):                           # a reachable start
            if ev.cost(z0 * scale.ravel()) < 1e6:
                break
            z0 *= 0.5
        res = scipy.optimize.minimize(lambda z: ev.cost(z * scale.ravel()), z0, method="Powell",
                                      options={"maxfev": options.evaluations, "xtol": 1e-3, "ftol": 1e-6})
        p = res.x * scale.ravel()
        if progress is not None:
            m = ev.metrics(ev.trajectory(p))
            progress(f"start {r + 1}/{options.restarts}: cost {res.fun:.4g}"
                     + (f", condition number {m['condition_number']:.4g}" if m else ""))
        if best is None or res.fun < best[0]:
            best = (float(res.fun), p)
    assert best is not None
    traj = ev.trajectory(best[1])
    metrics = ev.metrics(traj)
    L = limits
    if (metrics is None or metrics["serial_min"] < 0.99 * L.serial_margin
            or metrics["parallel_min"] < 0.99 * L.parallel_margin or metrics["speed_max"] > 1.01 * L.speed
            or metrics["torque_max"] > 1.01 * L.torque):
        raise KinematicsError(f"no excitation within the limits {asdict(limits)} was found "
                              f"(best: {metrics}); loosen the limits or add restarts")
    t = np.linspace(0.0, options.period, 20 * options.samples + 1)
    check_path(geom, traj.poses(geom, t), t)
    return Design(traj, metrics, limits, options)

