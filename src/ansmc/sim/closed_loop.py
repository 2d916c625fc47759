"""The closed loop as one CasADi step function, and the simulation driver.

Per integrator stage the model is evaluated once at the plant state
``(X, dtheta_a)`` (the platform pose keeps the plant on its loop closure; the
joint angles follow by closed-form IK), and plant and controller share it:
the plant uses ``M``, ``C``, the controller ``(1 - delta) M``, ``(1 - delta) C``,
C only in products ``C w`` (``ModelTerms.coriolis_times``). In continuous mode the
controller's and the plant's Coriolis terms merge into one such product per stage.

State ``x = [X (3); dtheta_a (3); xc (n)]``. ``step(x, t) -> (x_next, log)``
advances one step h; ``log`` holds the signals at ``(t, x)``, see :data:`LOG`.

``build_closed_loop(..., parametric=True)`` (sampled mode only) builds the same
loop with the scenario's numbers of :data:`PARAMS` as a runtime input ``p`` and
the controller fed measured signals, for :mod:`ansmc.sweep`: one compiled
library serves every run of a study.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from typing import Callable

import casadi as ca
import numpy as np

from ansmc import leanmath
from ansmc.controllers import Controller, make_controller
from ansmc.derive.casadi_model import model_terms, solve_symmetric3
from ansmc.geometry import Geometry
from ansmc.sim.harmonics import Harmonics
from ansmc.sim.integrators import TABLEAUS, rk_step_offsets
from ansmc.sim.plant import disturbance_expr, friction_expr
from ansmc.sim.scenario import Scenario
from ansmc.sim.trajectory import reference_legs

__all__ = ["Advance", "BACKENDS", "LOADERS", "LOG", "Loader", "PARAMS", "ClosedLoop", "Run", "Runner", "SimResult",
           "build_closed_loop",
           "casadi_runner", "progress_bar", "simulate"]

#: Logged signals, each (3,): joint angles and rates, reference, torque,
#: sliding variable, the network's estimate f_hat and the true lumped
#: uncertainty f = Delta M ddtheta + Delta C dtheta + F_a + rho (eq. 2).
LOG = ("theta_a", "dtheta_a", "theta_d", "dtheta_d", "tau", "s", "f_hat", "f_true")

#: Runtime parameters ``p`` of a parametric loop, in order: the controller's model
#: is ``(1 - delta_M) M``, ``(1 - delta_C) C``; ``payload`` (kg) is a point mass at
#: the platform centre, in the plant only; the last three replace the
#: :class:`~ansmc.sim.plant.PlantOptions` fields of the same names.
PARAMS = ("delta_M", "delta_C", "payload", "friction_scale", "disturbance_scale", "disturbance_onset")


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
    plant_step : casadi.Function or None
        Sampled mode: the plant over one step with tau held,
        ``([X; dtheta_a], tau, t) -> [X; dtheta_a](t + h)``; None in continuous mode.
    controller : Controller
    x0 : ndarray
        Initial state: at rest at home, controller state of conventions §5.
    control, tracking_error : casadi.Function or None
        Parametric loops only (else None). ``control(t, x, p, eps, dtheta_m) ->
        (tau, dxc)``: the law at a sample, fed ``theta_a + eps`` and the measured
        rates ``dtheta_m``. ``tracking_error(t, X) -> (e, theta_a)``: the true
        error and the joint angles. In a
        parametric loop ``step``, ``signals`` and ``plant_step`` take ``p`` last
        (``step`` and ``signals`` with exact measurements).

    Examples
    --------
    One step of h = 1 ms of `smc` from rest at home:

    >>> import ansmc
    >>> from ansmc.sim import LOG, Scenario, build_closed_loop
    >>> loop = build_closed_loop(ansmc.Geometry.table_i(), Scenario(controller="smc", duration=0.01))
    >>> loop.x0.shape, loop.plant_step is None, loop.control is None
    ((6,), True, True)
    >>> x1, log = loop.step(loop.x0, 0.0)
    >>> x1.shape, log.shape, 3 * len(LOG)
    ((6, 1), (24, 1), 24)
    """

    scenario: Scenario
    controller: Controller
    step: ca.Function
    signals: ca.Function
    rhs: ca.Function
    plant_step: ca.Function | None
    x0: np.ndarray
    control: ca.Function | None = None
    tracking_error: ca.Function | None = None


def build_closed_loop(geom: Geometry, scenario: Scenario, parametric: bool = False) -> ClosedLoop:
    """Build the step function of ``scenario`` for robot ``geom``.

    With ``parametric`` (sampled mode only) the numbers of :data:`PARAMS` are an
    input ``p`` (``scenario.plant.model_error`` and the scales and onset are then
    unused) and the functions ``control`` and ``tracking_error`` are built too.
    The plant with a payload m: ``M + m Jᵀ J`` and ``C w + m Jᵀ (dJ w)``, J the
    first two rows of ``J_X`` (the velocity of the platform centre), ``dJ w`` by
    forward AD along ``dX = J_X dtheta_a``.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.sim import Scenario, build_closed_loop
    >>> geom = ansmc.Geometry.table_i()
    >>> sampled = build_closed_loop(geom, Scenario(controller="smc", mode="sampled", duration=0.01))
    >>> sampled.plant_step.name_in(), sampled.rhs.n_in()
    (['xp', 'tau', 't'], 3)
    >>> build_closed_loop(geom, Scenario(controller="smc", duration=0.01), parametric=True)
    Traceback (most recent call last):
    ...
    ValueError: a parametric closed loop runs the sampled mode only
    """
    if parametric and scenario.mode != "sampled":
        raise ValueError("a parametric closed loop runs the sampled mode only")
    ctrl = make_controller(scenario.controller, scenario.gains)
    opts = scenario.plant
    m = model_terms(geom)
    t = ca.SX.sym("t")
    # The time-varying terms see cos/sin of t through these symbols, so the
    # integrator stages get them by angle sums rather than new math calls.
    harmonics = Harmonics()
    xc = ca.SX.sym("xc", ctrl.n_state)
    tau_in = ca.SX.sym("tau", 3)
    X, v = m.X, m.dtheta_a
    legs_d, dtheta_d, ddtheta_d = reference_legs(geom, scenario.trajectory, t, harmonics)
    # e = theta_d - theta_a as the angle between the active links' unit vectors:
    # one atan2 per joint instead of two, and immune to the wrap at +-pi. The
    # controllers depend on the angles only through e, so they get (e, 0).
    e = ca.vertcat(*[leanmath.atan2(p.ua_x * d.ua_y - p.ua_y * d.ua_x, p.ua_x * d.ua_x + p.ua_y * d.ua_y)
                     for p, d in zip(m.legs, legs_d)])
    theta_d = m.theta_a + e
    if parametric:
        p = ca.SX.sym("p", len(PARAMS))
        eps, v_meas = ca.SX.sym("eps", 3), ca.SX.sym("dtheta_m", 3)
        e_ctrl, v_ctrl = e - eps, v_meas
        k_M, k_C, payload = 1.0 - p[0], 1.0 - p[1], p[2]
        load = friction_expr(opts, v, p[3]) + disturbance_expr(opts, t, harmonics, p[4], p[5])
    else:
        e_ctrl, v_ctrl = e, v
        k_M = k_C = 1.0 - opts.model_error
        load = friction_expr(opts, v) + disturbance_expr(opts, t, harmonics)     # F_a + rho
    at_t = harmonics.values(t)                  # every harmonic is in use by now

    # The law sees its model only through M_hat a and C_hat b; with the two products
    # as symbols P, tau = P_M + P_C + tau_rest.
    products = ca.SX.sym("model_products", 6)
    factors: dict[str, ca.SX] = {}

    def product(name: str, part: slice) -> Callable[[ca.SX], ca.SX]:
        def times(w: ca.SX) -> ca.SX:
            factors[name] = w
            return products[part]
        return times

    tau_p, dxc, s, f_hat = ctrl.law(xc, e_ctrl, dtheta_d, ddtheta_d, ca.SX.zeros(3), v_ctrl,
                                    product("a", slice(0, 3)), product("b", slice(3, 6)))
    _check_unit_products(tau_p, products)
    tau_rest = ca.substitute(tau_p, products, ca.SX.zeros(6))
    a, b = factors["a"], factors["b"]
    coriolis_hat_b = ca.substitute(m.coriolis_times(b), v, v_meas) if parametric else m.coriolis_times(b)
    tau = tau_rest + k_M * (m.M @ a) + k_C * coriolis_hat_b
    if parametric:
        J = m.J_X[0:2, :]
        M_plant = m.M + payload * (J.T @ J)

        def coriolis_plant(w: ca.SX) -> ca.SX:
            return m.coriolis_times(w) + payload * (J.T @ ca.jtimes(J @ w, X, m.J_X @ v))

        # f = tau - M_hat ddtheta - C_hat dtheta at the plant's ddtheta
        f_true = tau - k_M * (m.M @ solve_symmetric3(M_plant, tau - coriolis_plant(v) - load)) \
            - k_C * m.coriolis_times(v)
    else:
        M_plant, coriolis_plant = m.M, m.coriolis_times
        # eq. (2): f = delta (M ddtheta + C dtheta) + F_a + rho, and M ddtheta + C dtheta = tau - F_a - rho
        f_true = opts.model_error * (tau - load) + load

    tableau = TABLEAUS[scenario.integrator]
    h = scenario.h
    x = ca.vertcat(X, v, xc)
    xp = ca.vertcat(X, v)
    plant_step = None
    pp = [p] if parametric else []              # the parameters, last input of a parametric loop's functions
    pn = ["p"] if parametric else []            # and its name
    if scenario.mode == "continuous":
        # M ddtheta = tau - C v - F_a - rho with tau = k (M a + C b) + tau_rest: the
        # controller's and the plant's Coriolis terms are one product per stage.
        ddtheta = k_M * a + solve_symmetric3(m.M, tau_rest + m.coriolis_times(k_C * b - v) - load)
        core = ca.Function("closed_loop_rhs_core", [t, harmonics.symbols, x], [ca.vertcat(m.J_X @ v, ddtheta, dxc)])
        rhs = ca.Function("closed_loop_rhs", [t, x], [core(t, at_t, x)], ["t", "x"], ["dx"])
        x_next = rk_step_offsets(lambda dt, xx: core(t + dt, harmonics.shifted(at_t, dt), xx), x, h, tableau)
    else:
        xc_next = xc + h * dxc                  # forward Euler, as Controller.step
        ddtheta = solve_symmetric3(M_plant, tau_in - coriolis_plant(v) - load)
        core = ca.Function("plant_rhs_core", [t, harmonics.symbols, xp, tau_in, *pp],
                           [ca.vertcat(m.J_X @ v, ddtheta)])
        rhs = ca.Function("plant_rhs", [t, xp, tau_in, *pp], [core(t, at_t, xp, tau_in, *pp)],
                          ["t", "xp", "tau", *pn], ["dxp"])
        xp_next = rk_step_offsets(lambda dt, xx: core(t + dt, harmonics.shifted(at_t, dt), xx, tau_in, *pp),
                                  xp, h, tableau)
        plant_step = ca.Function("plant_step", [xp, tau_in, t, *pp], [xp_next],
                                 ["xp", "tau", "t", *pn], ["xp_next"], {"cse": True})
        x_next = ca.vertcat(plant_step(xp, tau, t, *pp), xc_next)
    log = ca.vertcat(m.theta_a, v, theta_d, dtheta_d, tau, s, f_hat, f_true)
    signals_out = [m.theta_a, v, theta_d, dtheta_d, tau, s, f_hat, f_true, k_M * m.M, k_C * m.C]
    x0 = np.concatenate([geom.home, np.zeros(3), ctrl.initial_state()])
    if parametric:
        # step and signals measure exactly; control gets the measurements as inputs
        x_next, log, *signals_out = ca.substitute([x_next, log, *signals_out], [ca.vertcat(eps, v_meas)],
                                                  [ca.vertcat(ca.SX.zeros(3), v)])
        x_next, log, tau, dxc, e, *signals_out = ca.substitute([x_next, log, tau, dxc, e, *signals_out],
                                                               [harmonics.symbols], [at_t])
    else:
        # What the controller and the log see at t itself: the harmonics' values there.
        x_next, log, *signals_out = ca.substitute([x_next, log, *signals_out], [harmonics.symbols], [at_t])
    step = ca.Function("closed_loop_step", [x, t, *pp], [x_next, log], ["x", "t", *pn], ["x_next", "log"],
                       {"cse": True})
    signals = ca.Function("closed_loop_signals", [t, x, *pp], signals_out, ["t", "x", *pn],
                          [*LOG, "M_hat", "C_hat"], {"cse": True})
    if not parametric:
        return ClosedLoop(scenario, ctrl, step, signals, rhs, plant_step, x0)
    control = ca.Function("control", [t, x, p, eps, v_meas], [tau, dxc], ["t", "x", "p", "eps", "dtheta_m"],
                          ["tau", "dxc"], {"cse": True})
    tracking_error = ca.Function("tracking_error", [t, X], [e, m.theta_a], ["t", "X"], ["e", "theta_a"],
                                 {"cse": True})
    return ClosedLoop(scenario, ctrl, step, signals, rhs, plant_step, x0, control, tracking_error)


def _check_unit_products(tau: ca.SX, products: ca.SX) -> None:
    """The closed loop relies on a law adding ``M_hat a`` and ``C_hat b`` to tau as they are."""
    jac = ca.jacobian(tau, products)
    if not (jac.is_constant() and np.array_equal(np.array(ca.DM(jac)), np.hstack([np.eye(3)] * 2))):
        raise RuntimeError("control law: tau must be M_hat_times(a) + C_hat_times(b) + terms free of the model")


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

    Examples
    --------
    50 ms of `ansmc_itsm` on the paper's scenario:

    >>> import ansmc
    >>> from ansmc.sim import Scenario, simulate
    >>> result = simulate(ansmc.Geometry.table_i(), Scenario(duration=0.05))
    >>> result.t.shape, result.x.shape, sorted(result.signals)[:4], result.signals["tau"].shape
    ((51,), (51, 33), ['dtheta_a', 'dtheta_d', 'f_hat', 'f_true'], (51, 3))
    """

    scenario: Scenario
    controller: Controller
    t: np.ndarray
    x: np.ndarray
    signals: dict[str, np.ndarray]

    @property
    def X(self) -> np.ndarray:
        """Platform poses, (n, 3).

        Examples
        --------
        >>> import ansmc
        >>> from ansmc.sim import Scenario, simulate
        >>> geom = ansmc.Geometry.table_i()
        >>> result = simulate(geom, Scenario(controller="smc", duration=0.02))
        >>> result.X.shape, bool((abs(result.X[0] - geom.home) < 1e-12).all())     # starts at rest at home
        ((21, 3), True)
        """
        return self.x[:, :3]

    @property
    def e(self) -> np.ndarray:
        """Joint errors theta_d - theta_a, (n, 3), rad.

        Examples
        --------
        The reference starts off the home pose, so the error starts where the circle does:

        >>> import ansmc
        >>> from ansmc.sim import Scenario, simulate
        >>> result = simulate(ansmc.Geometry.table_i(), Scenario(controller="smc", duration=0.02))
        >>> result.e.shape, result.e[0].round(4)
        ((21, 3), array([ 0.0191, -0.1523,  0.1437]))
        """
        return self.signals["theta_d"] - self.signals["theta_a"]

    def controller_state(self, part: str) -> np.ndarray:
        """``"integral"`` (n, 3), ``"W"`` (n, 3L) or ``"K"`` (n, 3) of the controller state.

        Examples
        --------
        The adaptive gain K̂ starts at 0 and only grows (N m):

        >>> import numpy as np
        >>> import ansmc
        >>> from ansmc.sim import Scenario, simulate
        >>> result = simulate(ansmc.Geometry.table_i(), Scenario(duration=0.05))
        >>> K = result.controller_state("K")
        >>> K.shape, result.controller_state("W").shape, bool(np.all(np.diff(K, axis=0) >= 0)), K[-1].round(4)
        ((51, 3), (51, 21), True, array([0.    , 0.0004, 0.    ]))
        """
        return self.x[:, 6:][:, self.controller.layout[part]]


Progress = Callable[[float], None]


def progress_bar(label: str, log_lines: int = 1) -> Progress:
    """A progress display on stderr: call with the fraction done (0 to 1).

    On a terminal, one live line. In a log (stderr not a terminal) ``log_lines`` lines, one at
    each ``1 / log_lines`` of the work, the last at its end: one for a run of seconds, ten for a
    sweep of minutes (so a log shows that it moves and how far it got).
    """
    interactive = sys.stderr.isatty()
    logged = 0  # the log lines written so far

    def show(fraction: float) -> None:
        nonlocal logged
        if not interactive:
            reached = min(log_lines, int(fraction * log_lines))
            if reached <= logged:
                return
            logged = reached
        width = 30
        done = int(round(width * fraction))
        start, end = ("\r", "\n" if fraction >= 1.0 else "") if interactive else ("", "\n")
        print(f"{start}{label:<28} [{'#' * done}{'.' * (width - done)}] {100 * fraction:5.1f} %", end=end,
              file=sys.stderr, flush=True)
    return show


#: ``run(x0, k0, n) -> (states (n + 1, n_x), logs (n, n_log))``: n steps from x0 at t = k0 h.
Run = Callable[[np.ndarray, int, int], tuple[np.ndarray, np.ndarray]]
#: ``runner(step, geom, h) -> run``: where a closed loop's steps run.
Runner = Callable[[ca.Function, Geometry, float], Run]


def casadi_runner(step: ca.Function, geom: Geometry, h: float) -> Run:
    """The :data:`Runner` of CasADi's virtual machine (``mapaccum`` chunks); ``geom`` is unused."""
    del geom
    chunks: dict[int, ca.Function] = {}

    def run(x0: np.ndarray, k0: int, n: int) -> tuple[np.ndarray, np.ndarray]:
        chunk = chunks.setdefault(n, step.mapaccum("chunk", n))
        x_all, log_all = chunk(x0, ((k0 + np.arange(n)) * h)[None, :])
        return np.vstack([x0, x_all.full().T]), log_all.full().T

    return run


#: ``advance(xs, logs, k, n)``: n steps in place, from ``xs[k]`` at t = k h into
#: ``xs[k + 1 : k + n + 1]`` and ``logs[k : k + n]``.
Advance = Callable[[np.ndarray, np.ndarray, int, int], None]
#: ``loader(geom, scenario) -> (advance, x0)``: a backend that makes a scenario's loop itself,
#: without its CasADi step function (a compiled library from a cache, say).
Loader = Callable[[Geometry, Scenario], tuple[Advance, np.ndarray]]


def _advance(run: Run) -> Advance:
    """The :data:`Advance` of a :data:`Run`: its states and log copied into place."""
    def advance(xs: np.ndarray, logs: np.ndarray, k: int, n: int) -> None:
        x_chunk, logs[k:k + n] = run(xs[k], k, n)
        xs[k + 1:k + n + 1] = x_chunk[1:]

    return advance


#: Where the closed loop runs, by name -> :data:`Runner`: ``casadi`` (CasADi's virtual
#: machine, here) and ``c`` (C generated from the same step function and compiled on demand,
#: :func:`ansmc.runtime.c_runner`, which :mod:`ansmc.runtime` adds when it is imported: the
#: runtime sits above the simulation; ``import ansmc`` imports it).
BACKENDS: dict[str, Runner] = {"casadi": casadi_runner}
#: Backends by name that load a scenario's loop without its step function, used before
#: :data:`BACKENDS`: ``c`` (:func:`ansmc.runtime.c_loader`, the compiled library from the cache).
LOADERS: dict[str, Loader] = {}


def simulate(geom: Geometry, scenario: Scenario, progress: Progress | None = None,
             chunk: int = 1000, backend: str | Runner = "casadi") -> SimResult:
    """Run ``scenario`` on robot ``geom``.

    The reference is checked against the workspace first. The step function
    runs in chunks of ``chunk`` steps, reporting progress after each; with
    ``backend="c"`` the chunks run in compiled C, loaded from the cache without building
    the CasADi graph (:data:`LOADERS`, :func:`ansmc.runtime.c_loader`) and writing states and
    log into the result's arrays; with ``"casadi"`` in CasADi's virtual machine
    (``mapaccum``); a :data:`Runner` may be given instead of a name. All evaluate the same step.

    Raises
    ------
    ValueError
        Unknown ``backend`` (naming the registered ones).
    ansmc.kinematics.KinematicsError
        If the reference leaves the workspace or nears a singularity.
    FloatingPointError
        If the state stops being finite (the closed loop diverged).

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.analysis import rms_errors
    >>> from ansmc.sim import Scenario, simulate
    >>> geom = ansmc.Geometry.table_i()
    >>> result = simulate(geom, Scenario(controller="ansmc_itsm", duration=2.0))
    >>> float(result.t[-1]), result.e.shape
    (2.0, (2001, 3))
    >>> [f"{E:.2e}" for E in rms_errors(result.t, result.e, window=(1.0, 2.0))]
    ['8.28e-06', '6.68e-06', '6.89e-06']
    """
    if isinstance(backend, str) and backend not in BACKENDS:
        raise ValueError(f"unknown backend {backend!r}; available: {', '.join(BACKENDS)}")
    runner = BACKENDS[backend] if isinstance(backend, str) else backend
    scenario.check_workspace(geom)
    if isinstance(backend, str) and backend in LOADERS:
        advance, x0 = LOADERS[backend](geom, scenario)
        controller = make_controller(scenario.controller, scenario.gains)
    else:
        loop = build_closed_loop(geom, scenario)
        controller, x0 = loop.controller, loop.x0
        advance = _advance(runner(loop.step, geom, scenario.h))
    n, n_x = scenario.n_steps, x0.size
    t = scenario.times
    xs = np.empty((n + 2, n_x))                 # the last row takes the state after t_n, unused
    logs = np.empty((n + 1, 3 * len(LOG)))
    xs[0] = x0
    k = 0
    while k <= n:
        size = min(chunk, n + 1 - k)            # the last step also logs the signals at t_n
        advance(xs, logs, k, size)
        end = min(k + size, n)
        if not np.all(np.isfinite(xs[end])):
            raise FloatingPointError(f"{scenario.controller}: the closed loop diverged before t = "
                                     f"{t[end]:.3f} s (non-finite state)")
        if progress is not None and end > k:
            progress(end / n)
        k += size
    signals = {name: logs[:, 3 * i:3 * i + 3] for i, name in enumerate(LOG)}
    return SimResult(scenario, controller, t, xs[:n + 1], signals)
