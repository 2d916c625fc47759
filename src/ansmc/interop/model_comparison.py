"""Which model a model-based controller needs: the same MuJoCo robot, the controller's model varied.

The plant is always the geometry's MuJoCo robot (:func:`ansmc.interop.mujoco_plant.simulate_mujoco`);
the controller's ``M_hat``, ``C_hat`` come from another robot file of the same kinematics: the
true one, an identified one (:mod:`ansmc.identify`), or a nominal one whose masses and inertias
are off by a factor (:func:`scaled_masses`). The figure of merit is the RMS tracking error
(eq. 33) per joint.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Callable, Mapping

import numpy as np

from ansmc.analysis.metrics import summary
from ansmc.geometry import Geometry
from ansmc.interop.mujoco_plant import simulate_mujoco
from ansmc.sim.scenario import Scenario

__all__ = ["scaled_masses", "compare_models"]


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


def compare_models(geom: Geometry, models: Mapping[str, Geometry], scenario: Scenario,
                   progress: Callable[[str], None] | None = None) -> dict[str, np.ndarray]:
    """RMS tracking error per joint (3,), rad, of ``scenario`` on the MuJoCo robot ``geom`` per controller model.

    ``scenario`` should have ``plant.model_error = 0`` so that each model is used as it is.
    """
    out = {}
    for label, model in models.items():
        if progress is not None:
            progress(f"{scenario.controller} with the {label} model ...")
        out[label] = np.asarray(summary(simulate_mujoco(geom, scenario, model_geom=model))["E"])
    return out
