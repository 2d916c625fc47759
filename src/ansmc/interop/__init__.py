"""Interoperability: the robot and its controllers in python-control and in MuJoCo.

* :mod:`ansmc.interop.control` — plant, controllers and reference as
  ``control.NonlinearIOSystem`` blocks, their interconnection, an adaptive-integrator
  response of the closed loop and the plant's linearisation.
* :mod:`ansmc.interop.mjcf` — the MJCF (MuJoCo XML) of the closed chain for any
  geometry, and the MuJoCo options (:class:`MujocoSettings`).
* :mod:`ansmc.interop.mujoco_plant` — plant in the loop: the compiled controllers
  drive MuJoCo (:func:`~ansmc.interop.mujoco_plant.simulate_mujoco`, a drop-in for
  :func:`ansmc.sim.closed_loop.simulate`), and a drawing of the run. It needs the
  ``mujoco`` package, so it is not imported here; nor are the two built on it:
* :mod:`ansmc.interop.mujoco_log` — the logged "real" robot for identification (PD loop,
  encoder quantisation, torque noise, eq. (31) friction);
* :mod:`ansmc.interop.model_comparison` — one MuJoCo robot, the controller's model taken
  from other robot files (true, identified, mass-scaled).

>>> import ansmc
>>> from ansmc.interop import mjcf_xml
>>> xml = mjcf_xml(ansmc.Geometry.table_i())
>>> xml.splitlines()[0], xml.count("<joint"), xml.count("<connect")
('<mujoco model="table_i">', 9, 3)
"""

from ansmc.interop.control import (
    closed_loop_response,
    closed_loop_system,
    controller_system,
    linearize_plant,
    plant_system,
    reference_system,
)
from ansmc.interop.mjcf import MujocoSettings, build_model, mjcf_xml

__all__ = [
    "MujocoSettings",
    "build_model",
    "closed_loop_response",
    "closed_loop_system",
    "controller_system",
    "linearize_plant",
    "mjcf_xml",
    "plant_system",
    "reference_system",
]
