"""The closed loop in plain NumPy: the reference loop of the benchmarks.

Every stage evaluates the SymPy-derived model (:class:`ansmc.derive.numeric.SymPyModel`),
the closed-form reference (:func:`ansmc.sim.trajectory.joint_reference`), the
NumPy control law (:mod:`ansmc.controllers.reference`) and the plant effects,
in Python. It shares no evaluation code with the CasADi step, so agreeing with
it checks the compiled loop too. Continuous mode only.
"""

from __future__ import annotations

import numpy as np

from ansmc.controllers import make_controller
from ansmc.controllers.reference import ref_law
from ansmc.derive.numeric import SymPyModel
from ansmc.geometry import Geometry
from ansmc.kinematics import ik, velocity_map
from ansmc.sim.integrators import TABLEAUS, integrate
from ansmc.sim.scenario import Scenario
from ansmc.sim.trajectory import joint_reference

__all__ = ["numpy_closed_loop_rhs", "simulate_numpy"]


def numpy_closed_loop_rhs(geom: Geometry, scenario: Scenario):
    """``f(t, x) -> dx/dt`` of the closed loop, x = [X; dtheta_a; xc] (NumPy)."""
    if scenario.mode != "continuous":
        raise ValueError("the NumPy reference loop runs the continuous mode only")
    model = SymPyModel(geom)
    opts, gains = scenario.plant, scenario.gains
    k_hat = 1.0 - opts.model_error
    viscous, coulomb = np.array(opts.viscous), np.array(opts.coulomb)

    def rhs(t: float, x: np.ndarray) -> np.ndarray:
        X, v, xc = x[:3], x[3:6], x[6:]
        M, C = model.mass_matrix(X), model.coriolis_matrix(X, v)
        theta_d, dtheta_d, ddtheta_d = (a[0] for a in joint_reference(geom, scenario.trajectory, np.array([t])))
        tau, dxc, _, _ = ref_law(scenario.controller, gains, xc, theta_d, dtheta_d, ddtheta_d,
                                 ik(geom, X)[0], v, k_hat * M, k_hat * C)
        friction = opts.friction_scale * (viscous * v + coulomb * np.sign(v)) if opts.friction else 0.0
        rho = (opts.disturbance_scale * np.array([0.4 * np.sin(2 * t), 0.5 * np.sin(1.5 * t), -0.4 * np.sin(t)])
               if opts.disturbance and t >= opts.disturbance_onset else 0.0)
        ddtheta = np.linalg.solve(M, tau - C @ v - friction - rho)
        return np.concatenate([velocity_map(geom, X, v), ddtheta, dxc])

    return rhs


def simulate_numpy(geom: Geometry, scenario: Scenario) -> np.ndarray:
    """States at ``t = k h`` of the NumPy reference loop, (n_steps + 1, 6 + n_state).

    It evaluates the SymPy-derived model at every stage: seconds for a few steps.

    Examples
    --------
    The same 10 ms of `smc` as :func:`simulate`, by code that shares none of its evaluation:

    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.sim import Scenario, simulate, simulate_numpy
    >>> geom, scenario = ansmc.Geometry.table_i(), Scenario(controller="smc", duration=0.01)
    >>> x = simulate_numpy(geom, scenario)
    >>> x.shape, float(np.abs(x - simulate(geom, scenario).x).max()) < 1e-12
    ((11, 6), True)
    """
    x0 = np.concatenate([geom.home, np.zeros(3), make_controller(scenario.controller, scenario.gains).initial_state()])
    return integrate(numpy_closed_loop_rhs(geom, scenario), x0, scenario.h, scenario.n_steps,
                     tableau=TABLEAUS[scenario.integrator])
