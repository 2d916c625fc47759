"""A logged "real" robot: MuJoCo follows a reference under a PD loop, with sensor defects.

Identification must be tested on data that no model of ours wrote. Here the
robot is the project's MJCF (:mod:`ansmc.interop.mjcf`), integrated by MuJoCo
(RK4, its own soft loop-closure constraints), with the joint friction of eq.
(31) as joint forces re-evaluated every MuJoCo step. The controller sees what a
drive sees and logs what a drive logs:

* encoders: the active angles rounded to ``counts`` per revolution
  (default 2^16);
* a joint-space PD loop at the sample time h on the reference's joint angles,
  ``tau = kp (theta_d - theta_m) + kd (dtheta_d - omega_m)`` with ``omega_m``
  the backward difference of the quantised angles through a first-order
  low-pass of time constant ``velocity_tau``; tau held for the sample;
* measured torque: the applied torque plus white Gaussian noise of standard
  deviation ``noise`` times the RMS of the applied torque of each joint (1 %
  by default), drawn from a seeded generator.

The result is a :class:`~ansmc.identify.log.JointLog` (time, quantised angles,
measured torques) and the true signals for checks.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

import numpy as np
import mujoco

from ansmc.geometry import Geometry
from ansmc.interop.mjcf import MujocoSettings
from ansmc.interop.mujoco_plant import MujocoRobot
from ansmc.kinematics import wrap_angle
from ansmc.sim.plant import PlantOptions
from ansmc.sim.trajectory import joint_reference

__all__ = ["RobotLogOptions", "TrueSignals", "log_robot"]


@dataclass(frozen=True)
class RobotLogOptions:
    """How the MuJoCo robot is run and logged.

    Attributes
    ----------
    duration : float
        s.
    h : float
        Sample time of the PD loop and the log, s (a whole number of MuJoCo steps).
    kp, kd : float
        PD gains, N m/rad and N m s/rad.
    velocity_tau : float
        Time constant of the PD's velocity filter, s.
    counts : int
        Encoder counts per revolution.
    noise : float
        Torque noise standard deviation as a fraction of each joint's RMS torque.
    seed : int
        Of the torque noise.
    friction : PlantOptions
        Its ``viscous`` and ``coulomb`` (eq. 31 by default) act when ``friction`` is on;
        the disturbance is not used.
    settings : MujocoSettings
    """

    duration: float = 24.0
    h: float = 1e-3
    kp: float = 100.0
    kd: float = 1.0
    velocity_tau: float = 1e-2
    counts: int = 2 ** 16
    noise: float = 0.01
    seed: int = 0
    friction: PlantOptions = PlantOptions()
    settings: MujocoSettings = MujocoSettings()


@dataclass(frozen=True)
class TrueSignals:
    """What MuJoCo did (for checks, not for identification): each (n, 3)."""

    theta_a: np.ndarray
    dtheta_a: np.ndarray
    ddtheta_a: np.ndarray
    tau: np.ndarray
    theta_d: np.ndarray
    loop_closure_max: float


def log_robot(geom: Geometry, trajectory: Any, options: RobotLogOptions = RobotLogOptions(),
              progress: Callable[[float], None] | None = None) -> tuple[dict[str, np.ndarray], TrueSignals]:
    """Run the MuJoCo robot along ``trajectory`` and log it.

    Parameters
    ----------
    geom : Geometry
        The robot MuJoCo simulates (its MJCF); it starts at rest at the home pose.
    trajectory : FourierTrajectory or Circle
        Platform reference.
    options : RobotLogOptions
    progress : callable, optional
        Called with the fraction done.

    Returns
    -------
    columns : dict
        ``t`` (n,), ``theta_a`` (n, 3) quantised, ``tau`` (n, 3) measured: the log.
    truth : TrueSignals
    """
    h, dt = options.h, options.settings.timestep
    substeps = int(round(h / dt))
    if substeps < 1 or abs(substeps * dt - h) > 1e-9 * h:
        raise ValueError(f"the sample time h = {h} s is not a whole number of MuJoCo timesteps {dt} s")
    robot = MujocoRobot(geom, options.settings)
    m, d = robot.model, robot.data
    qa, va = robot.active_q, robot.active_v
    fric = options.friction
    fv = np.array(fric.viscous) * fric.friction_scale if fric.friction else np.zeros(3)
    fc = np.array(fric.coulomb) * fric.friction_scale if fric.friction else np.zeros(3)
    n = int(round(options.duration / h)) + 1
    t = np.arange(n) * h
    theta_d, dtheta_d, _ = joint_reference(geom, trajectory, t)
    quantum = 2.0 * np.pi / options.counts
    alpha = h / (options.velocity_tau + h)
    theta_m_log, tau_log = np.empty((n, 3)), np.empty((n, 3))
    true = {k: np.empty((n, 3)) for k in ("theta_a", "dtheta_a", "ddtheta_a")}
    theta_log, v_log, a_log = true["theta_a"], true["dtheta_a"], true["ddtheta_a"]
    gaps = np.empty((n, 3, 3))
    omega, previous = np.zeros(3), None
    for k in range(n):
        theta = wrap_angle(d.qpos[qa])
        theta_m = np.round(theta / quantum) * quantum
        if previous is not None:
            omega += alpha * (wrap_angle(theta_m - previous) / h - omega)
        previous = theta_m
        tau = options.kp * wrap_angle(theta_d[k] - theta_m) + options.kd * (dtheta_d[k] - omega)
        d.ctrl[:] = tau
        d.qfrc_applied[va] = -(fv * d.qvel[va] + fc * np.sign(d.qvel[va]))
        mujoco.mj_forward(m, d)
        theta_m_log[k], tau_log[k] = theta_m, tau
        theta_log[k], v_log[k], a_log[k] = theta, d.qvel[va], d.qacc[va]
        gaps[k] = robot.closure_gaps()
        if k + 1 == n:
            break
        for j in range(substeps):
            if j:
                d.qfrc_applied[va] = -(fv * d.qvel[va] + fc * np.sign(d.qvel[va]))
            mujoco.mj_step(m, d)
        if not np.all(np.isfinite(d.qpos)):
            raise FloatingPointError(f"the MuJoCo robot diverged before t = {t[k + 1]:.3f} s")
        if progress is not None and (k + 1) % 2000 == 0:
            progress((k + 1) / n)
    closure = float(np.max(robot.closure_distance(gaps)))
    rng = np.random.default_rng(options.seed)
    rms = np.sqrt(np.mean(tau_log ** 2, axis=0))
    measured = tau_log + rng.normal(0.0, 1.0, tau_log.shape) * (options.noise * rms)
    if progress is not None:
        progress(1.0)
    truth = TrueSignals(true["theta_a"], true["dtheta_a"], true["ddtheta_a"], tau_log, theta_d, closure)
    return {"t": t, "theta_a": theta_m_log, "tau": measured}, truth

