"""The generator's input: a :class:`Group` of CasADi functions, one C file and header each.

What is generated for a robot (the catalogue of groups) is :mod:`ansmc.export`; the
engine here turns any group it is handed into C. :func:`model_group` is the model's
group (IK, FK, M, C, dynamics and the pose margins every pose check calls), needed by the
runtime's :class:`~ansmc.runtime.CModel` as well as the catalogue.

Every argument name of a function in a group needs an entry in
:data:`ansmc.codegen.docs.ARGUMENTS` (the generator says which one is missing).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import casadi as ca

from ansmc.controllers.gains import Gains
from ansmc.derive.casadi_model import fk_functions, model_functions, model_terms
from ansmc.geometry import Geometry

from .guards import POSE_MARGINS, pose_margins

__all__ = ["Group", "model_group"]


@dataclass(frozen=True)
class Group:
    """The functions of one generated C file.

    Attributes
    ----------
    functions : Mapping[str, casadi.Function]
        SX functions by name; the C names are the name with the geometry prefix.
    notes : tuple of str
        Markdown paragraphs for the README (constants compiled into the code…).
    documentation : tuple of str
        Lines for the header's comment: what is compiled in (a controller's gains…).
    unchecked : frozenset of str
        Names of functions exported without the input and output checks (a kernel whose
        caller, the controller component, does them).
    component : Gains, optional
        For a controller group (named after the controller): the gains its controller
        component (``ansmc_ctrl_<group>.[ch]``, :mod:`ansmc.codegen.component`) takes as
        defaults; the component is generated when the model group is too.

    Examples
    --------
    A one-function group (argument names from :data:`ansmc.codegen.docs.ARGUMENTS`):

    >>> import casadi as ca
    >>> import ansmc
    >>> from ansmc.codegen import Group
    >>> s, M_hat = ca.SX.sym("s", 3), ca.SX.sym("M_hat", 3, 3)
    >>> V_s = 0.5 * ca.dot(s, ca.mtimes(M_hat, s))
    >>> energy = Group({"sliding_energy": ca.Function("sliding_energy", [s, M_hat], [V_s], ["s", "M_hat"], ["V_s"])})
    >>> list(energy.functions), energy.notes, energy.component
    (['sliding_energy'], (), None)
    """

    functions: Mapping[str, ca.Function]
    notes: tuple[str, ...] = field(default=())
    documentation: tuple[str, ...] = field(default=())
    unchecked: frozenset[str] = field(default=frozenset())
    component: Gains | None = None


def model_group(geom: Geometry) -> Group:
    """The ``model`` group of ``geom``: every model and FK function and ``pose_margins``.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.codegen import model_group
    >>> sorted(model_group(ansmc.Geometry.table_i()).functions)
    ['coriolis_matrix', 'fk', 'fk_step', 'forward_dynamics', 'ik', 'inverse_dynamics', 'kinetic_energy', 'mass_and_coriolis', 'mass_matrix', 'pose_margins', 'velocity_map']
    """
    terms = model_terms(geom)
    return Group({**model_functions(geom, terms), **fk_functions(geom, terms=terms),
                  POSE_MARGINS: pose_margins(geom, terms)})
