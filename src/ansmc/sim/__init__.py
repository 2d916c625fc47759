"""Simulation of the closed loop: the paper's scenario, the plant, integrators, the run.

* :class:`Scenario` (:mod:`~ansmc.sim.scenario`): everything a run depends on, the paper's
  scenario by default (conventions §5): reference, plant options, model error, controller and
  gains, mode (``continuous`` or ``sampled``), integrator, step and duration;
* :class:`PlantOptions` (:mod:`~ansmc.sim.plant`): friction (eq. 31) and disturbance (eq. 32);
* :class:`Circle`, :func:`trajectory_from_toml`, :func:`joint_reference`
  (:mod:`~ansmc.sim.trajectory`): the reference of eq. (30) and its joint-space form;
* :func:`simulate` (:mod:`~ansmc.sim.closed_loop`): one run, a :class:`SimResult` with the log;
* :data:`ODE5`, :data:`RK4`, :func:`integrate` (:mod:`~ansmc.sim.integrators`): fixed-step
  Runge-Kutta;
* :func:`simulate_numpy` (:mod:`~ansmc.sim.reference`): the slow NumPy reference loop that shares
  no evaluation code with :func:`simulate`.

>>> import ansmc
>>> from ansmc.sim import Scenario, simulate
>>> result = simulate(ansmc.Geometry.table_i(), Scenario(controller="ansmc_itsm", duration=0.1))
>>> result.t.shape
(101,)
"""

from ansmc.lazy import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, {
    "Scenario": "scenario", "MODES": "scenario",
    "PlantOptions": "plant",
    "Circle": "trajectory", "joint_reference": "trajectory", "trajectory_from_toml": "trajectory",
    "ClosedLoop": "closed_loop", "SimResult": "closed_loop", "build_closed_loop": "closed_loop",
    "simulate": "closed_loop", "LOG": "closed_loop",
    "Tableau": "integrators", "ODE5": "integrators", "RK4": "integrators", "TABLEAUS": "integrators",
    "integrate": "integrators",
    "simulate_numpy": "reference",
})
