"""The closed loop as one CasADi step function, and the simulation driver.

Per integrator stage the model is evaluated once at the plant state
``(X, dtheta_a)`` (the platform pose keeps the plant on its loop closure; the
joint angles follow by closed-form IK), and plant and controller share it:
the plant uses ``M``, ``C``, the controller ``(1 - delta) M``, ``(1 - delta) C``.

State ``x = [X (3); dtheta_a (3); xc (n)]``. ``step(x, t) -> (x_next, log)``
advances one step h; ``log`` holds the signals at ``(t, x)``, see :data:`LOG`.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from typing import Callable

import casadi as ca
import numpy as np

from ansmc.controllers import Controller, make_controller
from ansmc.derive.casadi_model import model_terms
from ansmc.geometry import Geometry
from ansmc.sim.integrators import TABLEAUS, rk_step
from ansmc.sim.plant import disturbance_expr, friction_expr
from ansmc.sim.scenario import Scenario
from ansmc.sim.trajectory import reference_legs

__all__ = ["LOG", "ClosedLoop", "SimResult", "build_closed_loop", "simulate"]

#: Logged signals, each (3,): joint angles and rates, reference, torque,
#: sliding variable, the network's estimate f_hat and the true lumped
#: uncertainty f = Delta M ddtheta + Delta C dtheta + F_a + rho (eq. 2).
LOG = ("theta_a", "dtheta_a", "theta_d", "dtheta_d", "tau", "s", "f_hat", "f_true")


@dataclass(frozen=True)
class ClosedLoop:
    """CasADi functions of one scenario's closed loop.

    Attributes
    ----------
    step : casadi.Function
        ``(x, t) -> (x_next, log)``; x (6 + n_state,), log (3 len(LOG),).
    signals : casadi.Function
        ``(t, x) -> (theta_a, dtheta_a, theta_d, dtheta_d, tau, s, f_hat, f_true,
        M_hat, C_hat)``: the signals of :data:`LOG` and the controller's model
        (3, 3) at one instant, as the controller computes them at a sample.
    rhs : casadi.Function
        Continuous mode: ``(t, x) -> dx/dt``. Sampled mode: the plant alone,
        ``(t, [X; dtheta_a], tau) -> d/dt [X; dtheta_a]``.
    controller : Controller
    x0 : ndarray
        Initial state: at rest at home, controller state of SPEC §5.
    """

    scenario: Scenario
    controller: Controller
    step: ca.Function
    signals: ca.Function
    rhs: ca.Function
    x0: np.ndarray


def build_closed_loop(geom: Geometry, scenario: Scenario) -> ClosedLoop:
    """Build the step function of ``scenario`` for robot ``geom``."""
    ctrl = make_controller(scenario.controller, scenario.gains)
    opts = scenario.plant
    m = model_terms(geom)
    t = ca.SX.sym("t")
    xc = ca.SX.sym("xc", ctrl.n_state)
    tau_in = ca.SX.sym("tau", 3)
    X, v = m.X, m.dtheta_a
    legs_d, dtheta_d, ddtheta_d = reference_legs(geom, scenario.trajectory, t)
    # e = theta_d - theta_a as the angle between the active links' unit vectors:
    # one atan2 per joint instead of two, and immune to the wrap at +-pi. The
    # controllers depend on the angles only through e, so they get (e, 0).
    e = ca.vertcat(*[ca.atan2(p.ua_x * d.ua_y - p.ua_y * d.ua_x, p.ua_x * d.ua_x + p.ua_y * d.ua_y)
                     for p, d in zip(m.legs, legs_d)])
    theta_d = m.theta_a + e
    k_hat = 1.0 - opts.model_error
    control_in = (xc, e, dtheta_d, ddtheta_d, ca.SX.zeros(3), v, k_hat * m.M, k_hat * m.C)

    def plant(tau: ca.SX) -> tuple[ca.SX, ca.SX]:
        """Accelerations and the true lumped uncertainty for torque tau."""
        friction, rho = friction_expr(opts, v), disturbance_expr(opts, t)
        ddtheta = ca.solve(m.M, tau - m.C @ v - friction - rho)
        f_true = opts.model_error * (m.M @ ddtheta + m.C @ v) + friction + rho
        return ddtheta, f_true

    tableau = TABLEAUS[scenario.integrator]
    h = scenario.h
    x = ca.vertcat(X, v, xc)
    if scenario.mode == "continuous":
        tau, dxc, s, f_hat = ctrl.rate(*control_in)
        ddtheta, f_true = plant(tau)
        rhs = ca.Function("closed_loop_rhs", [t, x], [ca.vertcat(m.J_X @ v, ddtheta, dxc)], ["t", "x"], ["dx"])
        x_next = rk_step(lambda tt, xx: rhs(tt, xx), t, x, h, tableau)
    else:
        tau, xc_next, s, f_hat = ctrl.step(*control_in, h)
        ddtheta, f_true = plant(tau_in)
        xp = ca.vertcat(X, v)
        rhs = ca.Function("plant_rhs", [t, xp, tau_in], [ca.vertcat(m.J_X @ v, ddtheta)], ["t", "xp", "tau"], ["dxp"])
        xp_next = rk_step(lambda tt, xx: rhs(tt, xx, tau), t, xp, h, tableau)
        x_next = ca.vertcat(xp_next, xc_next)
        f_true = ca.substitute(f_true, tau_in, tau)
    log = ca.vertcat(m.theta_a, v, theta_d, dtheta_d, tau, s, f_hat, f_true)
    step = ca.Function("closed_loop_step", [x, t], [x_next, log], ["x", "t"], ["x_next", "log"], {"cse": True})
    signals = ca.Function("closed_loop_signals", [t, x],
                          [m.theta_a, v, theta_d, dtheta_d, tau, s, f_hat, f_true, control_in[6], control_in[7]],
                          ["t", "x"], [*LOG, "M_hat", "C_hat"], {"cse": True})
    x0 = np.concatenate([geom.home, np.zeros(3), ctrl.initial_state()])
    return ClosedLoop(scenario, ctrl, step, signals, rhs, x0)


@dataclass(frozen=True)
class SimResult:
    """Logged run, sampled at ``t = k h``.

    Attributes
    ----------
    t : ndarray, (n,)
        s.
    x : ndarray, (n, 6 + n_state)
        States ``[X; dtheta_a; xc]``.
    signals : dict[str, ndarray]
        Each of :data:`LOG` as (n, 3).
    """

    scenario: Scenario
    controller: Controller
    t: np.ndarray
    x: np.ndarray
    signals: dict[str, np.ndarray]

    @property
    def X(self) -> np.ndarray:
        """Platform poses, (n, 3)."""
        return self.x[:, :3]

    @property
    def e(self) -> np.ndarray:
        """Joint errors theta_d - theta_a, (n, 3), rad."""
        return self.signals["theta_d"] - self.signals["theta_a"]

    def controller_state(self, part: str) -> np.ndarray:
        """``"integral"`` (n, 3), ``"W"`` (n, 3L) or ``"K"`` (n, 3) of the controller state."""
        return self.x[:, 6:][:, self.controller.layout[part]]


Progress = Callable[[float], None]


def progress_bar(label: str) -> Progress:
    """A one-line progress display on stderr: call with the fraction done."""
    interactive = sys.stderr.isatty()

    def show(fraction: float) -> None:
        if not interactive and fraction < 1.0:
            return                              # one line per run in logs, a live bar on a terminal
        width = 30
        done = int(round(width * fraction))
        end = "\n" if fraction >= 1.0 else ""
        print(f"\r{label:<28} [{'#' * done}{'.' * (width - done)}] {100 * fraction:5.1f} %", end=end,
              file=sys.stderr, flush=True)
    return show


#: Where the closed loop runs: CasADi's virtual machine, or C generated from the
#: same step function and compiled on demand (:class:`ansmc.runtime.CClosedLoop`).
BACKENDS = ("casadi", "c")


def _casadi_runner(step: ca.Function, h: float) -> Callable[[np.ndarray, int, int], tuple[np.ndarray, np.ndarray]]:
    """``run(x0, k0, n) -> (states (n + 1, n_x), logs (n, n_log))`` in CasADi's VM, t = k h."""
    chunks: dict[int, ca.Function] = {}

    def run(x0: np.ndarray, k0: int, n: int) -> tuple[np.ndarray, np.ndarray]:
        chunk = chunks.setdefault(n, step.mapaccum("chunk", n))
        t = (k0 + np.arange(n)) * h
        x_all, log_all = chunk(x0, t[None, :])
        return np.vstack([x0, x_all.full().T]), log_all.full().T

    return run


def simulate(geom: Geometry, scenario: Scenario, progress: Progress | None = None,
             chunk: int = 1000, backend: str = "casadi") -> SimResult:
    """Run ``scenario`` on robot ``geom``.

    The reference is checked against the workspace first. The step function
    runs in chunks of ``chunk`` steps, reporting progress after each; with
    ``backend="c"`` the chunks run in compiled C, with ``"casadi"`` in
    CasADi's virtual machine (``mapaccum``). Both evaluate the same step.

    Raises
    ------
    ansmc.kinematics.KinematicsError
        If the reference leaves the workspace or nears a singularity.
    FloatingPointError
        If the state stops being finite (the closed loop diverged).
    """
    if backend not in BACKENDS:
        raise ValueError(f"unknown backend {backend!r}; available: {', '.join(BACKENDS)}")
    scenario.check_workspace(geom)
    loop = build_closed_loop(geom, scenario)
    if backend == "c":
        from ansmc.runtime import CClosedLoop

        run = CClosedLoop(loop.step, geom, scenario.h).run
    else:
        run = _casadi_runner(loop.step, scenario.h)
    n, n_x = scenario.n_steps, loop.x0.size
    t = scenario.times
    xs = np.empty((n + 1, n_x))
    logs = np.empty((n + 1, 3 * len(LOG)))
    xs[0] = loop.x0
    k = 0
    while k < n:
        size = min(chunk, n - k)
        x_chunk, logs[k:k + size] = run(xs[k], k, size)
        xs[k + 1:k + size + 1] = x_chunk[1:]
        if not np.all(np.isfinite(xs[k + size])):
            raise FloatingPointError(f"{scenario.controller}: the closed loop diverged before t = "
                                     f"{t[k + size]:.3f} s (non-finite state)")
        k += size
        if progress is not None:
            progress(k / n)
    logs[n] = run(xs[n], n, 1)[1][0]
    signals = {name: logs[:, 3 * i:3 * i + 3] for i, name in enumerate(LOG)}
    return SimResult(scenario, loop.controller, t, xs, signals)
