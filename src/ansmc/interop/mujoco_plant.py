"""Plant in the loop: the compiled controllers drive the robot simulated by MuJoCo.

The project's own plant (:mod:`ansmc.sim`) is the reduced rigid model integrated by
ode5. Here the same scenario (:class:`ansmc.sim.scenario.Scenario`, sampled mode) runs
on a different plant: the MJCF of :mod:`ansmc.interop.mjcf`, a tree of 9 joints whose
loops are closed by MuJoCo's (soft) ``connect`` constraints, integrated by MuJoCo.
The controller only sees what a microcontroller would:

* every sample ``t_k = k h`` it reads the active joints (MuJoCo's qpos and qvel of the
  hinges ``a1..a3``; or, with ``counts``, encoders: the angles rounded to ``counts`` per
  revolution and the velocity the backward difference of two readings over h), finds the
  platform pose by the compiled forward kinematics (warm-started from the previous sample's
  pose) and evaluates its model ``M_hat = (1 - delta) M``, ``C_hat = (1 - delta) C`` with
  the compiled model;
* the compiled controller step (C generated from the scenario's controller, called
  through :class:`ansmc.runtime.CFunction`) returns tau and the next controller state;
* tau is held for the sample (zero-order hold) while MuJoCo takes ``h / timestep``
  steps; friction (eq. 31) and the disturbance (eq. 32) of the scenario's
  :class:`~ansmc.sim.plant.PlantOptions` act as joint forces (``qfrc_applied``),
  re-evaluated at the start of every MuJoCo step.

The result is a :class:`MujocoResult`, a :class:`~ansmc.sim.closed_loop.SimResult` with
the same signals, so :func:`ansmc.analysis.metrics.summary` and
:func:`ansmc.analysis.table3.table3` apply unchanged, plus a :class:`MujocoLog` of
MuJoCo's own state and the loop-closure error.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import casadi as ca
import numpy as np

try:
    import mujoco
except ImportError as err:  # pragma: no cover - depends on the installation
    raise ImportError("the MuJoCo plant needs the `mujoco` package: pip install 'mujoco>=3.3'") from err

from ansmc.codegen import Group
from ansmc.controllers import Controller, make_controller
from ansmc.export import load
from ansmc.geometry import Geometry
from ansmc.interop.mjcf import MujocoSettings, build_model, spec_indices
from ansmc.kinematics import FKConvergenceError, wrap_angle
from ansmc.runtime import CFunction, load_group
from ansmc.sim.closed_loop import LOG, SimResult
from ansmc.sim.plant import PlantOptions, disturbance_expr, friction_expr
from ansmc.sim.scenario import Scenario
from ansmc.sim.trajectory import joint_reference

__all__ = ["FK_TOLERANCE", "MujocoLog", "MujocoResult", "MujocoRobot", "compiled_step", "simulate_mujoco",
           "draw_mujoco_run"]

#: Largest accepted residual max |wrap(theta_a - IK(X))| of the compiled FK, rad.
FK_TOLERANCE = 1e-9


@dataclass(frozen=True)
class MujocoLog:
    """MuJoCo's state along a run, sampled at ``t = k h``.

    Attributes
    ----------
    t : numpy.ndarray, shape (n,)
        s.
    qpos : numpy.ndarray, shape (n, 9)
        Full coordinates in the order of conventions §2 (theta_a1..3, theta_p1..3, x, y, phi), rad and m.
    loop_closure : numpy.ndarray, shape (n,)
        max_i |C_i(leg) - C_i(platform)|: the distance between the leg tip and the
        platform vertex that the ``connect`` constraint should hold together, m.
    settings : MujocoSettings
        The MuJoCo options of the run.
    """

    t: np.ndarray
    qpos: np.ndarray
    loop_closure: np.ndarray
    settings: MujocoSettings


@dataclass(frozen=True)
class MujocoResult(SimResult):
    """A :class:`~ansmc.sim.closed_loop.SimResult` of the MuJoCo plant.

    ``x[:, :3]`` is MuJoCo's platform pose (not the controller's FK estimate); the
    signals are those of :data:`ansmc.sim.closed_loop.LOG`, with ``f_true`` the lumped
    uncertainty the controller faces, ``tau - M_hat ddtheta_a - C_hat dtheta_a`` from
    MuJoCo's accelerations.

    Attributes
    ----------
    mujoco : MujocoLog
    """

    mujoco: MujocoLog


def _view_index(index: np.ndarray) -> slice | np.ndarray:
    """``index`` as a slice where it is an arithmetic progression (indexing with it gives a view),
    else itself."""
    steps = np.diff(index)
    if index.size > 1 and steps[0] > 0 and np.all(steps == steps[0]):
        return slice(int(index[0]), int(index[-1]) + 1, int(steps[0]))
    return index


class MujocoRobot:
    """The MJCF robot compiled by MuJoCo, with the map to the full coordinates (conventions §2).

    Parameters
    ----------
    geom : Geometry
    settings : MujocoSettings

    Attributes
    ----------
    model : mujoco.MjModel
    data : mujoco.MjData
        Reset to the keyframe ``home`` (assembled at the home pose, at rest).
    idx_q, idx_v : numpy.ndarray of int, shape (9,)
        qpos and qvel addresses of the full coordinates (conventions §2).
    active_q, active_v : slice or numpy.ndarray of int
        ``idx_q[:3]`` and ``idx_v[:3]`` (the active joints), as slices where the addresses allow:
        ``data.qpos[active_q]`` is then a view.
    """

    def __init__(self, geom: Geometry, settings: MujocoSettings = MujocoSettings()) -> None:
        self.model = build_model(geom, settings)
        self.data = mujoco.MjData(self.model)
        self.idx_q, self.idx_v = spec_indices(self.model)
        # The active joints' addresses, as slices where they allow (indexing gives views, not copies).
        self.active_q, self.active_v = _view_index(self.idx_q[:3]), _view_index(self.idx_v[:3])
        self._tips = self._ids(mujoco.mjtObj.mjOBJ_SITE, "tip")
        self._vertices = self._ids(mujoco.mjtObj.mjOBJ_SITE, "vertex")
        self._active = self._ids(mujoco.mjtObj.mjOBJ_BODY, "active")
        self._passive = self._ids(mujoco.mjtObj.mjOBJ_BODY, "passive")
        mujoco.mj_resetDataKeyframe(self.model, self.data, 0)
        mujoco.mj_forward(self.model, self.data)

    def _ids(self, kind: mujoco.mjtObj, stem: str) -> list[int]:
        """Ids of the objects ``<stem>1..3`` of one kind."""
        return [mujoco.mj_name2id(self.model, kind, f"{stem}{i + 1}") for i in range(3)]

    def closure_gaps(self) -> np.ndarray:
        """C_i(leg) - C_i(platform) at the last computed kinematics, one row per leg, (3, 3), m."""
        x = self.data.site_xpos
        return x[self._tips] - x[self._vertices]

    @staticmethod
    def closure_distance(gaps: np.ndarray) -> np.ndarray:
        """max_i |C_i(leg) - C_i(platform)| of ``gaps`` (..., 3, 3) (:meth:`closure_gaps`), m."""
        return np.max(np.linalg.norm(gaps, axis=-1), axis=-1)

    def loop_closure(self) -> float:
        """max_i |C_i(leg) - C_i(platform)| at the last computed kinematics, m."""
        return float(self.closure_distance(self.closure_gaps()))

    def points(self, qpos: np.ndarray) -> dict[str, np.ndarray]:
        """World positions of the robot's points for a qpos in the order of conventions §2, by MuJoCo's kinematics.

        Parameters
        ----------
        qpos : numpy.ndarray, shape (9,)

        Returns
        -------
        dict
            ``A``, ``B``, ``C_leg`` (leg tips), ``C_platform`` (platform vertices), each
            (3, 2), and ``P`` (2,), m. Leaves ``data`` at this configuration.
        """
        d = self.data
        d.qpos[self.idx_q] = qpos
        mujoco.mj_kinematics(self.model, d)
        return {"A": d.xpos[self._active, :2].copy(), "B": d.xpos[self._passive, :2].copy(),
                "C_leg": d.site_xpos[self._tips, :2].copy(), "C_platform": d.site_xpos[self._vertices, :2].copy(),
                "P": d.qpos[self.idx_q[6:8]].copy()}


def compiled_step(geom: Geometry, controller: Controller) -> CFunction:
    """The controller's sampled step, generated to C and compiled (cached).

    With the Table II gains the C source is the one of ``ansmc.export.load(geom, name)``, so
    the same cached library serves both; other gains get their own library.

    Parameters
    ----------
    geom : Geometry
        Names the C symbols.
    controller : Controller
        From :func:`ansmc.controllers.make_controller` with the scenario's gains.

    Returns
    -------
    CFunction
        ``(xc, theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a, M_hat, C_hat, h)
        -> (tau, xc_next, s, f_hat)``, as :attr:`Controller.step`.
    """
    built = Group({f.name(): f for f in (controller.rate, controller.step)})
    return load_group(geom, controller.name, "double", built)[controller.step.name()]


class _ExternalTorque:
    """``(t, dtheta_a) -> F_a + rho``: friction (eq. 31) plus disturbance (eq. 32), N m, shape (3,).

    The CasADi function evaluated through its buffer interface: the same evaluation, 0.5 us a
    call instead of 25 us through ``Function.__call__`` (it runs at every MuJoCo timestep, 80,000
    times in the 20 s scenario). The returned array is overwritten by the next call.
    """

    def __init__(self, options: PlantOptions) -> None:
        t, v = ca.SX.sym("t"), ca.SX.sym("dtheta_a", 3)
        function = ca.Function("external_torque", [t, v], [friction_expr(options, v) + disturbance_expr(options, t)])
        self._buffer, self._evaluate = function.buffer()      # the buffer owns what _evaluate points to
        self._t, self._v, self._out = np.zeros(1), np.zeros(3), np.zeros(3)
        self._buffer.set_arg(0, memoryview(self._t))
        self._buffer.set_arg(1, memoryview(self._v))
        self._buffer.set_res(0, memoryview(self._out))

    def __call__(self, t: float, dtheta_a: np.ndarray) -> np.ndarray:
        self._t[0], self._v[:] = t, dtheta_a
        self._evaluate()
        return self._out


def _kinematics(geom: Geometry) -> tuple:
    """What FK and IK depend on: the base, the platform's vertices, the link lengths, the branch."""
    return (geom.base, geom.vertex_offsets(), geom.active_link.length, geom.passive_link.length, geom.branch)


def simulate_mujoco(geom: Geometry, scenario: Scenario, progress: Callable[[float], None] | None = None,
                    settings: MujocoSettings = MujocoSettings(), model_geom: Geometry | None = None,
                    counts: int | None = None) -> MujocoResult:
    """Run ``scenario`` with MuJoCo as the plant (a drop-in for :func:`ansmc.sim.closed_loop.simulate`).

    Parameters
    ----------
    geom : Geometry
    scenario : Scenario
        Must be in ``sampled`` mode; ``scenario.h`` is the controller's sample time and
        must be a whole number of MuJoCo timesteps. ``scenario.integrator`` is not used
        (MuJoCo integrates).
    progress : callable, optional
        Called with the fraction done, every 1000 samples and at the end.
    settings : MujocoSettings
        MuJoCo's options; the defaults are RK4 at 0.25 ms with the stiffest constraints
        MuJoCo accepts at that step.
    model_geom : Geometry, optional
        The robot the controller believes in: its compiled model gives ``M_hat`` and ``C_hat``
        (still scaled by ``1 - model_error``), for instance a robot file of ``ansmc identify``.
        It must have the plant's kinematics. Default ``geom``.
    counts : int, optional
        Encoder counts per revolution: the controller reads the active angles rounded to
        ``2 pi / counts`` and the velocity ``(reading_k - reading_k-1) / h`` (0 at the first
        sample: the robot starts at rest), like :mod:`ansmc.interop.mujoco_log`'s robot. Default
        None: MuJoCo's exact angles and velocities. The logged ``theta_a``, ``dtheta_a`` and
        the error are MuJoCo's (the robot's), not the readings.

    Returns
    -------
    MujocoResult
        Sampled at ``scenario.times``; ``signals`` as :data:`ansmc.sim.closed_loop.LOG`.

    Raises
    ------
    ValueError
        Continuous mode, h not a multiple of the MuJoCo timestep, a model robot of other kinematics,
        or ``counts`` not a positive integer.
    ansmc.kinematics.KinematicsError
        The reference leaves the workspace, or FK of the measured joints fails
        (:data:`FK_TOLERANCE`).
    FloatingPointError
        MuJoCo's state stopped being finite.
    """
    if scenario.mode != "sampled":
        raise ValueError(f"the MuJoCo plant runs the sampled mode only (the controller at every h, tau held "
                         f"in between); got mode {scenario.mode!r}")
    h, dt = scenario.h, settings.timestep
    substeps = int(round(h / dt))
    if substeps < 1 or abs(substeps * dt - h) > 1e-9 * h:
        raise ValueError(f"the sample time h = {h} s is not a whole number of MuJoCo timesteps {dt} s")
    if counts is not None and (isinstance(counts, bool) or not isinstance(counts, int) or counts < 1):
        raise ValueError(f"encoder counts per revolution must be a positive integer, got {counts!r}")
    scenario.check_workspace(geom)

    robot = MujocoRobot(geom, settings)
    m, d = robot.model, robot.data
    qa, va = robot.active_q, robot.active_v
    ctrl = make_controller(scenario.controller, scenario.gains)
    step = compiled_step(geom, ctrl)
    model_geom = geom if model_geom is None else model_geom
    if _kinematics(model_geom) != _kinematics(geom):
        raise ValueError(f"the model robot {model_geom.name!r} has other kinematics than the plant {geom.name!r}")
    model = load(model_geom, "model")
    fk, mass_matrix, coriolis_matrix = model["fk"], model["mass_matrix"], model["coriolis_matrix"]
    external = _ExternalTorque(scenario.plant)
    k_hat = 1.0 - scenario.plant.model_error

    t = scenario.times
    n = t.size
    theta_d, dtheta_d, ddtheta_d = joint_reference(geom, scenario.trajectory, t)
    xs = np.empty((n, 6 + ctrl.n_state))
    signals = {name: np.empty((n, 3)) for name in LOG}
    theta_a_log, v_log, tau_log, s_log, f_hat_log, f_true_log = (
        signals[name] for name in ("theta_a", "dtheta_a", "tau", "s", "f_hat", "f_true"))
    qpos = np.empty((n, 9))
    gaps = np.empty((n, 3, 3))
    X, xc, zero = np.array(geom.home, dtype=float), ctrl.initial_state(), np.zeros(3)
    platform = _view_index(robot.idx_q[6:])

    quantum, reading = (None if counts is None else 2.0 * np.pi / counts), None
    for k in range(n):
        theta_a, v = wrap_angle(d.qpos[qa]), d.qvel[va].copy()
        if quantum is None:
            theta_m, v_m = theta_a, v
        else:
            theta_m = wrap_angle(np.round(theta_a / quantum) * quantum)
            v_m = zero if reading is None else wrap_angle(theta_m - reading) / h
            reading = theta_m
        X_fk, residual = fk(theta_m, X)
        if not float(residual[0, 0]) < FK_TOLERANCE:       # also catches NaN
            raise FKConvergenceError(f"{scenario.controller}: FK of the measured joints failed at t = {t[k]:.3f} s "
                                     f"(residual {float(residual[0, 0]):.3g} rad from X = {X.tolist()})")
        X = X_fk[:, 0]
        M_hat, C_hat = k_hat * mass_matrix(X), k_hat * coriolis_matrix(X, v_m)
        # Like the closed loop, the controller gets (e, 0) for (theta_d, theta_a): immune to the wrap at +-pi.
        tau, xc_next, s, f_hat = step(xc, wrap_angle(theta_d[k] - theta_m), dtheta_d[k], ddtheta_d[k], zero, v_m,
                                      M_hat, C_hat, h)
        tau = tau[:, 0]
        d.ctrl[:] = tau
        d.qfrc_applied[va] = -external(t[k], v)
        mujoco.mj_forward(m, d)                             # accelerations and sites at t_k
        ddtheta = d.qacc[va]
        xs[k, :3], xs[k, 3:6], xs[k, 6:] = d.qpos[platform], v, xc
        theta_a_log[k], v_log[k], tau_log[k], s_log[k], f_hat_log[k] = theta_a, v, tau, s[:, 0], f_hat[:, 0]
        f_true_log[k] = tau - M_hat @ ddtheta - C_hat @ v
        qpos[k] = d.qpos[robot.idx_q]
        gaps[k] = robot.closure_gaps()
        if k + 1 == n:
            break
        for j in range(substeps):
            if j:
                d.qfrc_applied[va] = -external(t[k] + j * dt, d.qvel[va])
            mujoco.mj_step(m, d)
        if not np.all(np.isfinite(d.qpos)):
            raise FloatingPointError(f"{scenario.controller}: the MuJoCo plant diverged before t = {t[k + 1]:.3f} s")
        xc = xc_next[:, 0]
        if progress is not None and (k + 1) % 1000 == 0:
            progress((k + 1) / (n - 1))
    # What needs no step of the loop is computed for the whole run after it (20,000 steps).
    e = wrap_angle(theta_d - theta_a_log)
    signals["theta_d"][:] = theta_a_log + e
    signals["dtheta_d"][:] = dtheta_d
    closure = robot.closure_distance(gaps)
    if progress is not None:
        progress(1.0)
    return MujocoResult(scenario, ctrl, t, xs, signals, MujocoLog(t, qpos, closure, settings))


def draw_mujoco_run(result_or_log: MujocoResult | MujocoLog, geom: Geometry, path: str | Path,
                    times: tuple[float, ...] = (0.0, 0.5, 1.0, 1.5, 2.0)) -> Path:
    """Draw the robot from MuJoCo's state log at a few instants, and the loop-closure error.

    Three panels: (a) the whole robot (legs A_i - B_i - C_i, the platform triangle) at
    each instant; (b) a zoom on the platform with the path of P and the desired circle;
    (c) max_i |C_i(leg) - C_i(platform)| over the run. Positions come from MuJoCo's
    kinematics at the logged qpos. The desired circle is drawn when a result (which
    knows its scenario) is given.

    Parameters
    ----------
    result_or_log : MujocoResult or MujocoLog
    geom : Geometry
        The robot the log was recorded with.
    path : str or Path
        PNG file to write.
    times : tuple of float
        Instants to draw, s (the nearest logged samples are used).

    Returns
    -------
    Path
        The file written.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    result = result_or_log if isinstance(result_or_log, MujocoResult) else None
    log = result.mujoco if result is not None else result_or_log
    robot = MujocoRobot(geom, log.settings)
    rows = [int(np.argmin(np.abs(log.t - ti))) for ti in times]
    snapshots = [(log.t[k], robot.points(log.qpos[k])) for k in rows]
    colors = [f"C{i}" for i in range(len(rows))]

    fig = Figure(figsize=(13.5, 4.6), layout="constrained")
    FigureCanvasAgg(fig)
    ax_robot, ax_zoom, ax_err = fig.subplots(1, 3, gridspec_kw={"width_ratios": [1.15, 1.0, 1.15]})
    base = np.array(geom.base)
    for ax in (ax_robot, ax_zoom):
        ax.fill(base[:, 0], base[:, 1], color="0.93", zorder=0)
        ax.plot(*base.T, "ks", markersize=7, zorder=4)
    end = int(np.searchsorted(log.t, max(times) + 1e-9))
    for (ti, pts), color in zip(snapshots, colors):
        for ax in (ax_robot, ax_zoom):
            for i in range(3):
                leg = np.array([pts["A"][i], pts["B"][i], pts["C_leg"][i]])
                ax.plot(leg[:, 0], leg[:, 1], "-o", color=color, linewidth=1.8, markersize=3.5)
            tri = np.vstack([pts["C_platform"], pts["C_platform"][:1]])
            ax.fill(tri[:, 0], tri[:, 1], color=color, alpha=0.25)
            ax.plot(tri[:, 0], tri[:, 1], "-", color=color, linewidth=1.8)
            ax.plot(*pts["P"], "+", color=color, markersize=9, markeredgewidth=1.8)
        ax_robot.plot([], [], "-", color=color, linewidth=1.8, label=f"t = {ti:.2f} s")
    path_P = log.qpos[:end, 6:8]
    ax_zoom.plot(path_P[:, 0], path_P[:, 1], color="0.25", linewidth=1.0, label=f"path of P, 0-{max(times):g} s")
    if result is not None:
        circle = result.scenario.trajectory
        cx, cy = circle.centre_for(geom)
        a = np.linspace(0.0, 2.0 * np.pi, 200)
        ax_zoom.plot(cx + circle.radius * np.cos(a), cy + circle.radius * np.sin(a), "k--", linewidth=1.0,
                     label="desired circle (eq. 30)")
    ax_robot.set_title("(a) MuJoCo plant: legs A–B–C and the platform")
    ax_robot.legend(loc="upper right", fontsize=8)
    centre = np.array(geom.home[:2])
    margin = 1.05 * (geom.platform.circumradius + float(np.max(np.linalg.norm(log.qpos[:, 6:8] - centre, axis=1))))
    ax_zoom.set_xlim(centre[0] - margin, centre[0] + margin)
    ax_zoom.set_ylim(centre[1] - margin, centre[1] + margin)
    ax_zoom.set_title("(b) zoom on the platform")
    ax_zoom.legend(loc="upper right", fontsize=8)
    for ax in (ax_robot, ax_zoom):
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.grid(True, linewidth=0.3)
    # From the first step on: at t = 0 the keyframe is assembled to rounding (~1e-17 m).
    ax_err.semilogy(log.t[1:], log.loop_closure[1:], color="C3", linewidth=0.8)
    worst = int(np.argmax(log.loop_closure))
    ax_err.annotate(f"max {log.loop_closure[worst]:.2g} m at t = {log.t[worst]:.3f} s",
                    (log.t[worst], log.loop_closure[worst]), xytext=(0.35, 0.92), textcoords="axes fraction",
                    fontsize=9, arrowprops={"arrowstyle": "->", "color": "0.3"})
    ax_err.set_xlabel("t (s)")
    ax_err.set_ylabel("max$_i$ |C$_i$(leg) − C$_i$(platform)| (m)")
    s = log.settings
    ax_err.set_title(f"(c) loop-closure error: {s.integrator}, step {s.timestep * 1e3:g} ms,\n"
                     f"solref ({s.solref[0]:g}, {s.solref[1]:g}), solimp d = {s.solimp[0]:g}", fontsize=10)
    ax_err.grid(True, which="both", linewidth=0.3)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=130)
    return path
