"""What is generated for a robot: the catalogue of named groups, one C file and header each.

A group is a name and a builder ``geom -> Group`` (:class:`ansmc.codegen.Group`); the
engine (:mod:`ansmc.codegen`) turns each into C. The catalogue sits above the
simulation and the analysis because it exports their functions (the closed loop, the
Lyapunov monitor); nothing below it imports it. :func:`catalogue` lists the groups: the
model, one per registered controller (:mod:`ansmc.controllers.registry`, plugins included),
the closed loops and the Lyapunov monitor. Adding another group is one entry there::

    "closed_loop": _closed_loop,

Every argument name of a new function needs an entry in
:data:`ansmc.codegen.docs.ARGUMENTS` (the generator says which one is missing).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from functools import partial
from typing import Any

from ansmc.analysis.certificate import certificate_function
from ansmc.analysis.lyapunov import monitor_functions
from ansmc.codegen import Group, control_function, model_group
from ansmc.controllers import Controller, gains_lines, make_controller, names
from ansmc.controllers.tunable import tunable_fields
from ansmc.geometry import Geometry
from ansmc.sim.closed_loop import LOG, build_closed_loop
from ansmc.sim.scenario import Scenario

__all__ = ["Gains", "build_group", "catalogue"]

#: Controller name -> its gains (an instance of its gains class); the others keep their defaults.
Gains = Mapping[str, Any]


def _source(ctrl: Controller) -> str:
    if ctrl.gains != ctrl.kind.gains():
        return "given: `ansmc codegen --gains FILE` or the robot file's [gains] tables"
    return "the Table II defaults" if ctrl.kind.in_paper else "its defaults"


def _gains_documentation(ctrl: Controller) -> list[str]:
    return [f"Gains of {ctrl.name} compiled in ({_source(ctrl)}):", *(f"  {line}" for line in gains_lines(ctrl.gains))]


def _controller(name: str, gains: Gains, geom: Geometry) -> Group:
    # The laws' rate and step do not depend on the geometry (their model enters as M_hat,
    # C_hat); the controller component's kernel <name>_control holds the robot's model.
    ctrl = make_controller(name, gains.get(name))
    notes = [f"Gains compiled in ({_source(ctrl)}): `{ctrl.gains!r}`."]
    if ctrl.n_state:
        layout = ", ".join(f"`{key}` = xc[{sl.start}:{sl.stop}]" for key, sl in ctrl.layout.items())
        weights = ctrl.layout.get("W")
        matrix = (f" (W is the column-major vec of the {(weights.stop - weights.start) // 3}×3 weight matrix)"
                  if weights is not None else "")
        notes.append(f"State layout: {layout}{matrix}. Initial state xc(0) = "
                     f"`{{{', '.join(f'{v:g}' for v in ctrl.initial_state())}}}`.")
    else:
        notes.append("No controller state: `xc` is empty (0×1); pass NULL.")
    notes.append(f"`{name}_control`: the controller component's kernel (`ansmc_ctrl_{name}.c` calls it): "
                 "the step at the FK pose X_fk with the model 'model_scale * (M, C)' of this robot and the "
                 f"gains as data (`gains`: {', '.join(tunable_fields(name)) or 'none'}, three values each, "
                 "in this order), and the pose margins. Exported without checks: use the component.")
    control = control_function(geom, name, ctrl.gains)
    return Group({f.name(): f for f in (ctrl.rate, ctrl.step, control)}, tuple(notes),
                 tuple(_gains_documentation(ctrl)), unchecked=frozenset({control.name()}), component=ctrl.gains)


def _closed_loop(gains: Gains, geom: Geometry) -> Group:
    loops = {name: build_closed_loop(geom, Scenario(controller=name, gains=gains.get(name))) for name in names()}
    notes = ("The paper's scenario (conventions §5) compiled in: reference circle of eq. (30) about the home "
             "pose, friction (eq. 31), controller model 0.9 M, 0.9 C, disturbance (eq. 32) from t = 8 s, "
             "ode5 with h = 1 ms, controller evaluated in every stage (continuous mode). Start from "
             "x(0) = [home; 0; xc(0)] and call with t = k h.",
             "`log` holds, 3 values each: " + ", ".join(f"`{name}`" for name in LOG) + ".")
    documentation = tuple(line for loop in loops.values() for line in _gains_documentation(loop.controller))
    return Group({f"{name}_closed_loop_step": loop.step for name, loop in loops.items()}, notes, documentation)


def _lyapunov_monitor(geom: Geometry) -> Group:
    # The measurable part of the Lyapunov function, for a firmware fault monitor.
    del geom
    check = certificate_function()
    return Group({**monitor_functions(), check.name(): check}, (
        "A fault monitor: V_s = 1/2 s' M_hat s must not grow on average while the controller "
        "works; raise a fault when it does. Pass dM_hat = C_hat + C_hat' when dM_hat/dt is not "
        "available (exact for the Christoffel-consistent C of this model).",
        "`certificate_check` tests the Lyapunov certificate of docs/certified_variant.md at a sample: "
        "`fault` = 1 when the state is outside the claimed set (margin > 0) and dV > tol. W_star and "
        "zeta_N come from a logged run (`ansmc.analysis.lyapunov.fit_network`); sigma = (sigma_K, "
        "sigma_W) of `ansmc_sigma`, or (0, 0) for the paper's claim (eq. 28). H, gamma, Phi are "
        "Table II's, compiled in.",))


def catalogue(gains: Gains | None = None) -> dict[str, Callable[[Geometry], Group]]:
    """Group name -> builder, for the controllers registered now. The generated files are
    ``ansmc_<group>.c`` and ``.h``.

    Parameters
    ----------
    gains : Mapping[str, object], optional
        Controller name -> gains compiled into its group and its closed loop (and listed in
        their headers); the controllers not named keep their defaults.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.export import catalogue
    >>> groups = catalogue()
    >>> list(groups)[0], list(groups)[-2:], "ansmc_itsm" in groups
    ('model', ['closed_loop', 'lyapunov_monitor'], True)
    >>> sorted(groups["model"](ansmc.Geometry.table_i()).functions)[:4]
    ['coriolis_matrix', 'fk', 'fk_step', 'forward_dynamics']
    """
    gains = {} if gains is None else dict(gains)
    return {
        "model": model_group,
        **{name: partial(_controller, name, gains) for name in names()},
        "closed_loop": partial(_closed_loop, gains),
        "lyapunov_monitor": _lyapunov_monitor,
    }


def build_group(geom: Geometry, group: str, gains: Gains | None = None) -> Group:
    """The functions of catalogue group ``group`` for robot ``geom`` (with ``gains``, see :func:`catalogue`).

    Raises
    ------
    ValueError
        ``group`` is not in the :func:`catalogue`.

    Examples
    --------
    The `smc` group with a gain compiled in; its controller component takes it as the default:

    >>> import ansmc
    >>> from ansmc.controllers import SMCGains
    >>> from ansmc.export import build_group
    >>> geom = ansmc.Geometry.table_i()
    >>> group = build_group(geom, "smc", gains={"smc": SMCGains(kappa=1.2)})
    >>> sorted(group.functions), group.component
    (['smc_control', 'smc_rate', 'smc_step'], SMCGains(c=(10.0, 10.0, 10.0), kappa=(1.2, 1.2, 1.2), H=(5.0, 5.0, 5.0)))
    >>> build_group(geom, "modle")
    Traceback (most recent call last):
    ...
    ValueError: unknown group 'modle'; available: model, smc, ..., closed_loop, lyapunov_monitor
    """
    groups = catalogue(gains)
    if group not in groups:
        raise ValueError(f"unknown group {group!r}; available: {', '.join(groups)}")
    return groups[group](geom)
