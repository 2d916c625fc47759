"""The robot and its controllers as python-control input/output systems.

Three :class:`control.NonlinearIOSystem` blocks with named signals (vectors as
``name[0]``, ``name[1]``, ``name[2]``):

* :func:`plant_system` — the true plant of :mod:`ansmc.sim.plant` (the reduced rigid
  model, friction eq. 31, disturbance eq. 32 as a function of the system time t).
  States ``x, y, phi`` (the pose X) and ``dtheta_a[i]``; inputs ``tau[i]``; outputs
  ``theta_a[i]``, ``dtheta_a[i]`` and the pose ``x, y, phi``.
* :func:`controller_system` — a control law of :mod:`ansmc.controllers` in continuous
  time. States: the controller state xc (``integral[i]``, ``W[j]``, ``K[i]``; none for
  smc); inputs ``theta_d[i]``, ``dtheta_d[i]``, ``ddtheta_d[i]``, ``theta_a[i]``,
  ``dtheta_a[i]`` and the plant's pose ``x, y, phi``; outputs ``tau[i]``, ``s[i]``,
  ``f_hat[i]``. The controller's model ``M_hat``, ``C_hat`` needs the pose: it takes
  the plant's pose as an input (exact and cheap), rather than solving forward
  kinematics of theta_a inside every evaluation.
* :func:`reference_system` — the desired joint trajectory (eq. 30 through the exact
  IK and its derivatives); no inputs, outputs ``theta_d[i]``, ``dtheta_d[i]``,
  ``ddtheta_d[i]``.

:func:`closed_loop_system` connects them by signal name with
:func:`control.interconnect`; its state is ``[X; dtheta_a; xc]``, the layout of
:attr:`ansmc.sim.closed_loop.SimResult.x`. :func:`closed_loop_response` integrates it
with an adaptive SciPy integrator, an independent check of the project's fixed-step
ode5 loop. :func:`linearize_plant` linearises the plant with :func:`control.linearize`.

All three blocks evaluate the project's CasADi functions, so they are the same
equations as :func:`ansmc.sim.closed_loop.simulate` (continuous mode), integrated by a
different method.
"""

from __future__ import annotations

import casadi as ca
import control
import numpy as np

from ansmc.controllers import Controller, make_controller
from ansmc.derive.casadi_model import model_functions
from ansmc.geometry import Geometry
from ansmc.sim.closed_loop import build_closed_loop
from ansmc.sim.plant import PlantOptions
from ansmc.sim.scenario import Scenario
from ansmc.sim.trajectory import Circle, joint_reference_expr

__all__ = ["POSE", "signal_names", "plant_system", "controller_system", "reference_system",
           "closed_loop_system", "closed_loop_response", "linearize_plant"]

#: Names of the pose signals and states (x, y in m, phi in rad).
POSE: tuple[str, str, str] = ("x", "y", "phi")


def signal_names(base: str, n: int = 3) -> list[str]:
    """``[base[0], ..., base[n-1]]``: python-control's names of a vector signal."""
    return [f"{base}[{i}]" for i in range(n)]


def _column(dm: ca.DM) -> np.ndarray:
    return dm.full()[:, 0]


def plant_system(geom: Geometry, options: PlantOptions = PlantOptions(),
                 name: str = "plant") -> control.NonlinearIOSystem:
    """The true plant ``M ddtheta + C dtheta + F_a + rho(t) = tau`` as an I/O system.

    Parameters
    ----------
    geom : Geometry
    options : PlantOptions
        Friction and disturbance (the model error concerns the controller only).
    name : str

    Returns
    -------
    control.NonlinearIOSystem
        States ``x, y, phi, dtheta_a[0..2]`` (m, m, rad, rad/s); inputs ``tau[0..2]``
        (N m); outputs ``theta_a[0..2]`` (rad, closed-form IK of the pose),
        ``dtheta_a[0..2]`` (rad/s) and ``x, y, phi``. The right-hand side is the one of
        :func:`ansmc.sim.closed_loop.build_closed_loop` (sampled mode's plant),
        ``d/dt [X; dtheta_a] = [J_X dtheta_a; M^-1 (tau - C dtheta_a - F_a - rho(t))]``.

    Examples
    --------
    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.interop import plant_system
    >>> geom = ansmc.Geometry.table_i()
    >>> plant = plant_system(geom)
    >>> plant.nstates, plant.ninputs, plant.noutputs, plant.input_labels
    (6, 3, 9, ['tau[0]', 'tau[1]', 'tau[2]'])
    >>> x0 = np.concatenate([geom.home, np.zeros(3)])
    >>> plant.output(0.0, x0, np.zeros(3))[:3].round(4)     # theta_a at home, rad
    array([-0.4748,  1.6196, -2.5691])
    """
    rhs = build_closed_loop(geom, Scenario(controller="smc", plant=options, mode="sampled")).rhs
    ik = model_functions(geom)["ik"]

    def update(t: float, x: np.ndarray, u: np.ndarray, params: dict) -> np.ndarray:
        return _column(rhs(t, x, u))

    def output(t: float, x: np.ndarray, u: np.ndarray, params: dict) -> np.ndarray:
        return np.concatenate([_column(ik(x[:3])[0]), x[3:6], x[:3]])

    return control.nlsys(update, output, name=name, states=[*POSE, *signal_names("dtheta_a")],
                         inputs=signal_names("tau"),
                         outputs=[*signal_names("theta_a"), *signal_names("dtheta_a"), *POSE])


def _state_names(ctrl: Controller) -> list[str]:
    """``integral[i]``, ``W[j]``, ``K[i]`` in the order of the controller state."""
    names = [""] * ctrl.n_state
    for part, sl in ctrl.layout.items():
        names[sl] = signal_names(part, sl.stop - sl.start)
    return names


_CONTROLLER_INPUTS = ("theta_d", "dtheta_d", "ddtheta_d", "theta_a", "dtheta_a")


def controller_system(geom: Geometry, controller: str | Controller, model_error: float = 0.1,
                      name: str = "controller") -> control.NonlinearIOSystem:
    """A control law in continuous time as an I/O system.

    Parameters
    ----------
    geom : Geometry
        The controller's model is ``(1 - model_error)`` times this robot's M and C.
    controller : str or Controller
        A controller name (Table II gains) or a built :class:`Controller`.
    model_error : float
        delta of :class:`ansmc.sim.plant.PlantOptions`.
    name : str

    Returns
    -------
    control.NonlinearIOSystem
        States: the controller state (n_state, possibly 0); inputs ``theta_d``,
        ``dtheta_d``, ``ddtheta_d``, ``theta_a``, ``dtheta_a`` (3 each; rad, rad/s,
        rad/s^2) and ``x, y, phi``; outputs ``tau``, ``s``, ``f_hat`` (3 each; N m,
        rad/s, N m). The error is taken as wrap(theta_d - theta_a), immune to the wrap
        at +-pi, as in the project's closed loop.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.interop import controller_system
    >>> law = controller_system(ansmc.Geometry.table_i(), "ansmc_itsm")
    >>> law.nstates, law.ninputs, law.output_labels[:3]
    (27, 18, ['tau[0]', 'tau[1]', 'tau[2]'])
    """
    ctrl = make_controller(controller) if isinstance(controller, str) else controller
    model = model_functions(geom)
    xc = ca.SX.sym("xc", ctrl.n_state)
    theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a = (ca.SX.sym(key, 3) for key in _CONTROLLER_INPUTS)
    X = ca.SX.sym("X", 3)
    k_hat = 1.0 - model_error
    diff = theta_d - theta_a
    M_hat, C_hat = k_hat * model["mass_matrix"](X), k_hat * model["coriolis_matrix"](X, dtheta_a)
    tau, dxc, s, f_hat = ctrl.rate(xc, ca.atan2(ca.sin(diff), ca.cos(diff)), dtheta_d, ddtheta_d, ca.SX.zeros(3),
                                   dtheta_a, M_hat, C_hat)
    law = ca.Function("controller_io", [xc, ca.vertcat(theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a, X)],
                      [ca.vertcat(tau, s, f_hat), dxc])

    def update(t: float, x: np.ndarray, u: np.ndarray, params: dict) -> np.ndarray:
        return _column(law(x, u)[1])

    def output(t: float, x: np.ndarray, u: np.ndarray, params: dict) -> np.ndarray:
        # control.interconnect's first pass evaluates every block at all-zero inputs; the
        # model at the pose (0, 0, 0) is NaN for most robots, and one NaN poisons every
        # signal through the connection matrix (0 * NaN = NaN). No real input is all zero.
        if not np.any(u):
            return np.zeros(9)
        return _column(law(x, u)[0])

    return control.nlsys(update, output, name=name, states=_state_names(ctrl),
                         inputs=[*(n for key in _CONTROLLER_INPUTS for n in signal_names(key)), *POSE],
                         outputs=[*signal_names("tau"), *signal_names("s"), *signal_names("f_hat")])


def reference_system(geom: Geometry, trajectory: Circle = Circle(),
                     name: str = "reference") -> control.NonlinearIOSystem:
    """The desired joint trajectory as a static system of time.

    Returns
    -------
    control.NonlinearIOSystem
        No states, no inputs; outputs ``theta_d``, ``dtheta_d``, ``ddtheta_d`` (3 each,
        rad, rad/s, rad/s^2): the closed-form IK of the pose of ``trajectory`` and its
        exact first two derivatives (:func:`ansmc.sim.trajectory.joint_reference_expr`).

    Examples
    --------
    The same reference as :func:`ansmc.sim.joint_reference`:

    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.interop import reference_system
    >>> from ansmc.sim import Circle, joint_reference
    >>> geom = ansmc.Geometry.table_i()
    >>> ref = reference_system(geom)
    >>> y = ref.output(0.5, [], [])
    >>> theta_d, dtheta_d, _ = joint_reference(geom, Circle(), np.array([0.5]))
    >>> ref.nstates, bool(np.allclose(y[:3], theta_d[0])), bool(np.allclose(y[3:6], dtheta_d[0]))
    (0, True, True)
    """
    t = ca.SX.sym("t")
    ref = ca.Function("reference", [t], [ca.vertcat(*joint_reference_expr(geom, trajectory, t))])

    def output(t: float, x: np.ndarray, u: np.ndarray, params: dict) -> np.ndarray:
        return _column(ref(t))

    return control.nlsys(None, output, name=name, inputs=0,
                         outputs=[*signal_names("theta_d"), *signal_names("dtheta_d"), *signal_names("ddtheta_d")])


def closed_loop_system(geom: Geometry, scenario: Scenario) -> tuple[control.InterconnectedSystem, np.ndarray]:
    """The scenario's closed loop: reference, controller and plant connected by signal name.

    Parameters
    ----------
    geom : Geometry
    scenario : Scenario
        Controller and gains, plant options and trajectory are used (the mode is
        continuous by construction; h and the integrator are not used).

    Returns
    -------
    system : control.InterconnectedSystem
        No inputs; state ``[X; dtheta_a; xc]`` (plant first, then controller);
        outputs ``theta_a``, ``dtheta_a``, ``theta_d``, ``dtheta_d``, ``tau``, ``s``,
        ``f_hat`` (3 each).
    x0 : numpy.ndarray, shape (6 + n_state,)
        At rest at the home pose, controller state of conventions §5.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.interop import closed_loop_system
    >>> from ansmc.sim import Scenario
    >>> system, x0 = closed_loop_system(ansmc.Geometry.table_i(), Scenario(controller="smc"))
    >>> system.ninputs, system.nstates, x0.shape, system.output_labels[:3]
    (0, 6, (6,), ['theta_a[0]', 'theta_a[1]', 'theta_a[2]'])
    """
    ctrl = make_controller(scenario.controller, scenario.gains)
    blocks = [plant_system(geom, scenario.plant), controller_system(geom, ctrl, scenario.plant.model_error),
              reference_system(geom, scenario.trajectory)]
    outputs = [n for key in ("theta_a", "dtheta_a", "theta_d", "dtheta_d", "tau", "s", "f_hat")
               for n in signal_names(key)]
    system = control.interconnect(blocks, inplist=[], outlist=outputs, outputs=outputs, name="closed_loop")
    return system, np.concatenate([geom.home, np.zeros(3), ctrl.initial_state()])


def closed_loop_response(geom: Geometry, scenario: Scenario, method: str = "DOP853", rtol: float = 1e-10,
                         atol: float = 1e-12) -> control.TimeResponseData:
    """Integrate :func:`closed_loop_system` with SciPy's adaptive ``solve_ivp``.

    Parameters
    ----------
    geom : Geometry
    scenario : Scenario
        Continuous mode; the response is reported at ``scenario.times``.
    method : str
        A ``scipy.integrate.solve_ivp`` method (``"DOP853"``, ``"LSODA"``, ``"Radau"``…).
    rtol, atol : float
        Its tolerances.

    Returns
    -------
    control.TimeResponseData
        ``.states`` (6 + n_state, n) comparable with ``SimResult.x.T``; ``.outputs``
        as :func:`closed_loop_system`.

    Raises
    ------
    ValueError
        A sampled scenario (its zero-order hold is not a continuous system).

    Examples
    --------
    10 ms of `smc` by SciPy's adaptive DOP853 agree with the project's fixed-step ode5 (to the
    accuracy the discontinuous sgn(s) leaves ode5: 1e-7 m in the pose, 2e-5 rad/s in the rates):

    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.interop import closed_loop_response
    >>> from ansmc.sim import Scenario, simulate
    >>> geom, scenario = ansmc.Geometry.table_i(), Scenario(controller="smc", duration=0.01)
    >>> response = closed_loop_response(geom, scenario, rtol=1e-8, atol=1e-10)
    >>> difference = np.abs(response.states - simulate(geom, scenario).x.T).max(axis=1)
    >>> response.states.shape, bool(difference[:3].max() < 1e-6), bool(difference[3:].max() < 1e-4)
    ((6, 11), True, True)
    >>> closed_loop_response(geom, scenario.replace(mode="sampled"))
    Traceback (most recent call last):
    ...
    ValueError: python-control integrates the continuous mode only, got 'sampled'
    """
    if scenario.mode != "continuous":
        raise ValueError(f"python-control integrates the continuous mode only, got {scenario.mode!r}")
    system, x0 = closed_loop_system(geom, scenario)
    return control.input_output_response(system, scenario.times, 0.0, x0, solve_ivp_method=method,
                                         solve_ivp_kwargs={"rtol": rtol, "atol": atol})


def linearize_plant(geom: Geometry, X: np.ndarray, dtheta_a: np.ndarray, tau: np.ndarray, t: float = 0.0,
                    options: PlantOptions = PlantOptions()) -> control.StateSpace:
    """Linearise :func:`plant_system` about ``(X, dtheta_a, tau)`` at time t.

    :func:`control.linearize` differentiates numerically (forward differences, step
    1e-6 in every state and input), so its matrices carry a truncation error of order
    1e-6 times the second derivatives of the right-hand side.

    Parameters
    ----------
    geom : Geometry
    X : array_like, shape (3,)
        Pose, m, m, rad (a point of the trajectory, say).
    dtheta_a : array_like, shape (3,)
        Joint rates, rad/s. Keep them away from 0 when Coulomb friction is on (sgn).
    tau : array_like, shape (3,)
        Torques, N m.
    t : float
        Time, s (the disturbance depends on it).
    options : PlantOptions

    Returns
    -------
    control.StateSpace
        A (6, 6), B (6, 3), C (9, 6), D (9, 3) with the plant's signal names.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.interop import linearize_plant
    >>> geom = ansmc.Geometry.table_i()
    >>> lin = linearize_plant(geom, geom.home, [0.1, -0.1, 0.0], [0.0, 0.0, 0.0])
    >>> lin.A.shape, lin.B.shape
    ((6, 6), (6, 3))
    """
    plant = plant_system(geom, options)
    x0 = np.concatenate([np.asarray(X, dtype=float), np.asarray(dtheta_a, dtype=float)])
    return control.linearize(plant, x0, np.asarray(tau, dtype=float), t=t, copy_names=True, name="plant_linearized")
