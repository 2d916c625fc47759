"""Words for the generated documentation: what each function and argument means.

Arguments are documented by name (the CasADi ``name_in``/``name_out``), the same
meaning wherever the name appears; functions by their CasADi name. The functions of a
registered controller (``<name>_rate``, ``<name>_step``, ``<name>_closed_loop_step``) are
described with the controller's ``description`` (:class:`ansmc.controllers.ControllerType`).
"""

from __future__ import annotations

from ansmc.controllers import get, names

__all__ = ["ARGUMENTS", "FUNCTIONS", "argument", "function"]

#: Argument name -> (meaning, units).
ARGUMENTS: dict[str, tuple[str, str]] = {
    "X": ("platform pose (x, y, phi)", "m, m, rad"),
    "X_guess": ("starting pose of the Newton iteration, e.g. the previous sample's X", "m, m, rad"),
    "X_next": ("pose after one Newton step", "m, m, rad"),
    "theta_a": ("active joint angles (absolute)", "rad"),
    "theta_p": ("passive joint angles (relative to the active link)", "rad"),
    "dtheta_a": ("active joint rates", "rad/s"),
    "ddtheta_a": ("active joint accelerations", "rad/s^2"),
    "tau": ("active joint torques", "N m"),
    "dX": ("platform velocity (dx, dy, dphi)", "m/s, m/s, rad/s"),
    "M": ("mass matrix, symmetric positive definite", "kg m^2"),
    "C": ("Coriolis matrix; dM/dt - 2C is skew-symmetric", "kg m^2/s"),
    "T": ("kinetic energy 1/2 dtheta_a' M dtheta_a", "J"),
    "residual": ("max |wrap(theta_a - IK(X))| at the returned X: reject X if not small", "rad"),
    "xc": ("controller state (layout: see its group in README.md)", "integral: rad s or rad^n s; W, K: N m"),
    "theta_d": ("desired joint angles", "rad"),
    "dtheta_d": ("desired joint rates", "rad/s"),
    "ddtheta_d": ("desired joint accelerations", "rad/s^2"),
    "M_hat": ("the controller's mass matrix", "kg m^2"),
    "C_hat": ("the controller's Coriolis matrix", "kg m^2/s"),
    "h": ("sample time", "s"),
    "X_fk": ("platform pose estimate from forward kinematics (x, y, phi)", "m, m, rad"),
    "model_scale": ("scale of the controller's model: it uses model_scale * M, model_scale * C", "1"),
    "gains": ("the controller's tunable gains, three per field, fields in the order of its README notes",
              "each field's"),
    "dxc": ("rate of the controller state", "units of xc per s"),
    "xc_next": ("controller state at the next sample, xc + h dxc", "as xc"),
    "s": ("sliding variable", "rad/s"),
    "f_hat": ("neural network estimate of the lumped uncertainty (zeros for smc)", "N m"),
    "ds": ("estimate of ds/dt", "rad/s^2"),
    "dM_hat": ("time derivative of the controller's mass matrix; C_hat + C_hat' is exact", "kg m^2/s"),
    "V_s": ("sliding energy 1/2 s' M_hat s", "J"),
    "dV_s": ("its rate s' M_hat ds + 1/2 s' dM_hat s", "W"),
    "W_star": ("certificate bound: ideal weights W* fitted on a logged run, column-major vec of L x 3", "N m"),
    "zeta_N": ("certificate bound: max |f - W*' sigma| per joint on that run", "N m"),
    "sigma": ("leakage rates (sigma_K, sigma_W) of the claim; (0, 0) is the paper's eq. (28)", "1/s"),
    "tol": ("a rate counts as non-positive up to tol", "W"),
    "V": ("Lyapunov function of eq. (23)", "J"),
    "dV": ("its rate s' M_hat ds + 1/2 s' dM_hat s - tr(W~ Phi^-1 dW') - K~' gamma^-1 dK", "W"),
    "margin": ("Q - rho of the claim dV <= -Q + rho: positive outside the set where dV may be positive", "W"),
    "fault": ("1 when margin > 0 and dV > tol (the certificate is violated), else 0", "1"),
    "cos_p": ("cos theta_p of each leg: reachable iff all lie in [-1, 1]; |sin theta_p| = sqrt(1 - cos_p^2) "
              "is the serial singularity measure", "1"),
    "parallel": ("inverse condition number of the dimensionless platform Jacobian B diag(1, 1, 1/l3): "
                 "0 at a parallel singularity, 1 at best", "1"),
    "x": ("closed-loop state [X (3); dtheta_a (3); xc]", "m, m, rad; rad/s; as xc"),
    "t": ("time of the sample", "s"),
    "x_next": ("closed-loop state one step h later", "as x"),
    "log": ("signals at (t, x), 3 each: theta_a, dtheta_a, theta_d, dtheta_d, tau, s, f_hat, f_true",
            "rad, rad/s, rad, rad/s, N m, rad/s, N m, N m"),
    # the parametric digital loop of ansmc.sweep
    "p": ("run parameters delta_M, delta_C, payload, friction_scale, disturbance_scale, disturbance_onset",
          "1, 1, kg, 1, 1, s"),
    "eps": ("measured minus true joint angles", "rad"),
    "constants": ("the Lyapunov proof's constants [vec(W*) (column-major, L x 3); zeta_N (3)]; zeta_N alone "
                  "for smc", "N m"),
    "V_terms": ("the terms of V (eq. 23): 1/2 s' M_hat s, 1/2 tr(W~ Phi^-1 W~'), 1/2 K~' gamma^-1 K~", "J"),
    "V_dot_terms": ("their rates along the closed loop's right-hand side", "W"),
    "rate_terms": ("the terms of eq. (27): skew, residual, switching, damping, weights, gain", "W"),
    "dtheta_m": ("measured joint rates", "rad/s"),
    "xp": ("plant state [X (3); dtheta_a (3)]", "m, m, rad; rad/s"),
    "xp_next": ("plant state one step h later", "as xp"),
    "e": ("tracking error theta_d - theta_a", "rad"),
}

#: The functions every registered controller has (:mod:`ansmc.controllers`), described with
#: its ``description``: suffix of the name -> text.
_CONTROLLER_FUNCTIONS = {
    "_closed_loop_step": "one ode5 step (h = 1 ms) of the paper's scenario closed by {law}: true plant "
                         "(friction, 10 % model error, disturbance from 8 s) and controller evaluated in every stage",
    "_rate": "{law}, continuous time: torque and controller state rate",
    "_step": "{law}, sampled: torque and the controller state at the next sample (forward Euler)",
    "_control": "the controller component's kernel, {law}: sampled law at the FK pose with this robot's "
                "model scaled by model_scale, gains as data, and the pose margins (no checks: the "
                "component does them)",
}

#: Function name -> one-line description.
FUNCTIONS: dict[str, str] = {
    "ik": "closed-form inverse kinematics on the geometry's branch",
    "velocity_map": "platform velocity dX = J_X(X) dtheta_a",
    "mass_matrix": "mass matrix M(X) of the active-joint dynamics M ddtheta_a + C dtheta_a = tau",
    "coriolis_matrix": "Coriolis matrix C(X, dtheta_a)",
    "mass_and_coriolis": "M(X) and C(X, dtheta_a) in one call, what a control loop needs: the kinematics and "
                         "the pose check are shared",
    "forward_dynamics": "accelerations of the ideal robot M^-1 (tau - C dtheta_a) (3x3 adjugate inverse)",
    "inverse_dynamics": "torques of the ideal robot M ddtheta_a + C dtheta_a",
    "kinetic_energy": "kinetic energy 1/2 dtheta_a' M dtheta_a",
    "fk_step": "one Newton step of forward kinematics X + J_X(X) wrap(theta_a - IK(X))",
    "fk": "forward kinematics: 6 Newton steps from X_guess, and the final residual",
    "pose_margins": "what decides whether a pose X is usable: cos theta_p of each leg and the parallel "
                    "singularity measure (the checks of the functions of X)",
    "sliding_energy": "the measurable Lyapunov term V_s = 1/2 s' M_hat s (eq. 23)",
    "sliding_energy_rate": "its rate dV_s/dt = s' M_hat ds + 1/2 s' dM_hat s",
    "certificate_check": "the Lyapunov certificate at one sample: V, dV/dt, the claim's margin Q - rho and a "
                         "fault flag (docs/certified_variant.md)",
    "closed_loop_step": "one integrator step of a simulation scenario's closed loop",
    "lyapunov_monitor": "V, its rate and the terms of eq. (27) at one sample of a run (analysis only)",
    "sweep_control": "the control law at a sample of the parametric digital loop, fed measured signals",
    "sweep_plant_step": "one ode5 step (h = 1 ms) of the parametric plant with tau held",
    "sweep_tracking_error": "the true tracking error and the joint angles",
}


def argument(name: str) -> tuple[str, str]:
    """Meaning and units of argument ``name``.

    Raises
    ------
    KeyError
        Naming the entry to add to :data:`ARGUMENTS`.
    """
    if name not in ARGUMENTS:
        raise KeyError(f"argument {name!r} is undocumented: add it to ansmc.codegen.docs.ARGUMENTS")
    return ARGUMENTS[name]


def function(name: str) -> str:
    """One-line description of function ``name`` (:data:`FUNCTIONS`, else a registered controller's).

    Raises
    ------
    KeyError
        Naming the entry to add to :data:`FUNCTIONS`.
    """
    if name in FUNCTIONS:
        return FUNCTIONS[name]
    for suffix, text in _CONTROLLER_FUNCTIONS.items():
        controller = name[:-len(suffix)]
        if name.endswith(suffix) and controller in names():
            return text.format(law=get(controller).description)
    raise KeyError(f"function {name!r} is undocumented: add it to ansmc.codegen.docs.FUNCTIONS")
