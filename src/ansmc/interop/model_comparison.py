"""Which model a model-based controller needs: the same MuJoCo robot, the controller's model varied.

The plant is always the geometry's MuJoCo robot (:func:`ansmc.interop.mujoco_plant.simulate_mujoco`);
the controller's ``M_hat``, ``C_hat`` come from another robot file of the same kinematics: the
true one, an identified one (:mod:`ansmc.identify`), or a nominal one whose masses and inertias
are off by a factor (:func:`scaled_masses`), and the controller's gains may carry the rest of its
model (the friction of ``computed_torque``). The figure of merit is the RMS tracking error
(eq. 33) per joint.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from ansmc.analysis.metrics import summary
from ansmc.controllers.library.computed_torque import ComputedTorqueGains
from ansmc.geometry import Geometry
from ansmc.interop.mujoco_plant import simulate_mujoco
from ansmc.sim.plant import PlantOptions
from ansmc.sim.scenario import Scenario

__all__ = ["NOMINAL_ERROR", "scaled_masses", "compare_models", "computed_torque_models"]

#: The relative error of the masses and inertias of the nominal models of :func:`computed_torque_models`.
NOMINAL_ERROR = 0.2


def scaled_masses(geom: Geometry, factor: float) -> Geometry:
    """The geometry with every mass and inertia (shared tables, ``[legs]``, platform) times ``factor``."""
    a, p, P = geom.active_link, geom.passive_link, geom.platform
    legs = tuple((key, tuple(factor * v for v in values) if not key.endswith("_com") else values)
                 for key, values in geom.legs)
    tag = f"{factor:g}".replace(".", "p").replace("-", "m")
    return replace(geom, name=f"{geom.name}_masses_x{tag}",
                   active_link=replace(a, mass=factor * a.mass, inertia=factor * a.inertia),
                   passive_link=replace(p, mass=factor * p.mass, inertia=factor * p.inertia),
                   platform=replace(P, mass=factor * P.mass, inertia=factor * P.inertia), legs=legs)


def compare_models(geom: Geometry, models: Mapping[str, tuple[Geometry, Any]], scenario: Scenario,
                   progress: Callable[[str], None] | None = None, counts: int | None = None) -> dict[str, np.ndarray]:
    """RMS tracking error per joint (3,), rad, of ``scenario`` on the MuJoCo robot ``geom`` per controller model.

    Parameters
    ----------
    geom : Geometry
        The plant.
    models : mapping of str to (Geometry, gains or None)
        Per label the robot the controller believes in (its ``M_hat``, ``C_hat``) and the
        controller's gains (None: those of ``scenario``), e.g. a ``computed_torque`` friction model.
    scenario : Scenario
        Should have ``plant.model_error = 0`` so that each model is used as it is.
    progress : callable, optional
        Called with a line per run.
    counts : int, optional
        Encoder counts per revolution the controller reads (:func:`simulate_mujoco`); default
        MuJoCo's exact joint angles and velocities.
    """
    out = {}
    for label, (model, gains) in models.items():
        if progress is not None:
            progress(f"{scenario.controller} with the {label} model ...")
        run = scenario if gains is None else scenario.replace(gains=gains)
        out[label] = np.asarray(summary(simulate_mujoco(geom, run, model_geom=model, counts=counts))["E"])
    return out


def computed_torque_models(geom: Geometry, identified: Geometry, friction: Mapping[str, Sequence[float]],
                           plant: PlantOptions, hold: float) -> dict[str, tuple[Geometry, ComputedTorqueGains]]:
    """The models of ``computed_torque`` compared on the MuJoCo robot ``geom``, for :func:`compare_models`.

    Each is an inertial model (a robot file) with a friction model (:class:`ComputedTorqueGains`
    ``viscous``, ``coulomb``, evaluated over the hold ``hold``):

    * ``true``: the geometry and the plant's friction (``plant.viscous``, ``plant.coulomb`` times
      ``plant.friction_scale``, or none without friction);
    * ``identified``: the identified robot file and the identified ``friction`` (``viscous``,
      ``coulomb``, 3 each: :attr:`ansmc.identify.report.Identification.friction`, the
      ``friction`` of ``identification.json``);
    * ``+20 %``, ``-20 %``: the geometry with every mass and inertia off by :data:`NOMINAL_ERROR`
      (:func:`scaled_masses`) and the plant's friction, so that only the inertial model differs
      from ``true``.

    Parameters
    ----------
    geom, identified : Geometry
    friction : mapping
        ``viscous`` (N m s/rad) and ``coulomb`` (N m), 3 values each.
    plant : PlantOptions
        The plant the models are compared on.
    hold : float
        The controller's zero-order hold, s (the scenario's ``h`` in the sampled mode).
    """
    k = plant.friction_scale if plant.friction else 0.0
    true = ComputedTorqueGains(viscous=tuple(k * v for v in plant.viscous),
                               coulomb=tuple(k * c for c in plant.coulomb), hold=hold)
    ident = ComputedTorqueGains(viscous=tuple(friction["viscous"]), coulomb=tuple(friction["coulomb"]), hold=hold)
    return {"true": (geom, true), "identified": (identified, ident),
            f"+{100 * NOMINAL_ERROR:g} %": (scaled_masses(geom, 1.0 + NOMINAL_ERROR), true),
            f"-{100 * NOMINAL_ERROR:g} %": (scaled_masses(geom, 1.0 - NOMINAL_ERROR), true)}
