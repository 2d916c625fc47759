"""The C the firmware needs besides the robot's generated C, rendered into ``firmware/gen/``.

The reference of eq. (30) as a CasADi function of t in both precisions, the sampled plant of
the paper's scenario (one ode5 step with torque held, friction eq. 31, disturbance eq. 32, in
double: the plant is the world, not the firmware), and a header of the scenario's constants
(sample time, model scale, initial controller states).
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

from ansmc import kinematics
from ansmc.codegen import Group, docs, render_group
from ansmc.codegen.templates import banner, c_comment
from ansmc.controllers import make_controller, names
from ansmc.derive.casadi_model import model_functions
from ansmc.geometry import Geometry
from ansmc.mcu.files import firmware_dir
from ansmc.sim.closed_loop import build_closed_loop
from ansmc.sim.scenario import Scenario
from ansmc.sim.trajectory import Circle, joint_reference_expr

__all__ = ["render_firmware_sources", "write_firmware_sources"]


#: Documentation of the functions and arguments generated here that the codegen's
#: registries do not know (added for the duration of one rendering only).
_FUNCTION_DOCS = {
    "reference": "the paper's reference (eq. 30, circle about home) in the active joints, exact "
                 "derivatives: theta_d(t), dtheta_d(t), ddtheta_d(t)",
    "plant_step": "one ode5 step (h = 1 ms) of the true plant of the paper's scenario with the torque "
                  "held (zero-order hold): rigid model, friction (eq. 31), disturbance (eq. 32) from 8 s",
    "plant_output": "the plant's sensors: active joint angles (closed-form IK of the pose) and rates",
}
_ARGUMENT_DOCS = {
    "xp": ("plant state [X (3); dtheta_a (3)]", "m, m, rad; rad/s"),
    "xp_next": ("plant state one step h later", "as xp"),
}


@contextlib.contextmanager
def _documented() -> Iterator[None]:
    """Register this module's function and argument docs in :mod:`ansmc.codegen.docs`, then remove them."""

    added = [(docs.FUNCTIONS, k, v) for k, v in _FUNCTION_DOCS.items() if k not in docs.FUNCTIONS]
    added += [(docs.ARGUMENTS, k, v) for k, v in _ARGUMENT_DOCS.items() if k not in docs.ARGUMENTS]
    for table, key, value in added:
        table[key] = value
    try:
        yield
    finally:
        for table, key, _ in added:
            del table[key]


def _reference_group(geom: Geometry, scenario: Any) -> Any:
    t = ca.SX.sym("t")
    theta_d, dtheta_d, ddtheta_d = joint_reference_expr(geom, scenario.trajectory, t)
    f = ca.Function("reference", [t], [theta_d, dtheta_d, ddtheta_d], ["t"],
                    ["theta_d", "dtheta_d", "ddtheta_d"], {"cse": True})
    what = ("The reference circle of eq. (30) about the home pose." if isinstance(scenario.trajectory, Circle) else
            "The reference of a trajectory file (a Fourier series of the pose, ansmc.sim.fourier).")
    return Group({"reference": f}, (what,))


def _plant_group(geom: Geometry, scenario: Any) -> Any:
    # The sampled mode's plant: the same step ansmc.sim integrates, torque held over h.
    step = build_closed_loop(geom, scenario.replace(mode="sampled")).plant_step
    xp = ca.SX.sym("xp", 6)
    theta_a = model_functions(geom)["ik"](xp[:3])[0]
    output = ca.Function("plant_output", [xp], [theta_a, xp[3:]], ["xp"], ["theta_a", "dtheta_a"])
    return Group({"plant_step": step, "plant_output": output},
                 ("The paper's true plant, sampled: a test harness' world, not firmware.",))


#: The generated files' banner names the command that rewrites them.
_REGENERATE = ("Regenerate with `ansmc codegen [--geometry FILE]`.", "Regenerate with `ansmc mcu --write-sources`.")


def _c_list(values: Sequence[float]) -> str:
    return "{" + ", ".join(f"ANSMC_R({float(v)!r})" for v in values) + "}"


def _scenario_header(geom: Geometry, scenario: Any, gains: Mapping[str, Any]) -> str:
    h = scenario.h
    period = 2.0 * math.pi / scenario.trajectory.omega if scenario.trajectory.omega else 0.0
    period_ticks = round(period / h) if period else 0
    if period_ticks and abs(period_ticks * h - period) > 1e-9 * period:
        period_ticks = 0                       # not a whole number of samples: no wrap
    theta_home = kinematics.ik(geom, np.asarray(geom.home, dtype=float))[0]
    lines = [
        c_comment(banner(geom, "ansmc_scenario.h") + [
            "", "Constants of the paper's scenario (conventions §5) for the firmware, from ansmc.sim.Scenario.",
            "Written by `ansmc mcu` (ansmc.mcu.write_firmware_sources). ANSMC_R(x) is the caller's",
            "literal macro: x or x##f, so the values are literals of the build's precision."]),
        "#ifndef ANSMC_SCENARIO_H\n#define ANSMC_SCENARIO_H\n",
        f"/* Sample time, s. */\n#define ANSMC_SCN_H ANSMC_R({h!r})",
        f"/* The controller's model is (1 - delta) M, (1 - delta) C. */\n"
        f"#define ANSMC_SCN_MODEL_SCALE ANSMC_R({1.0 - scenario.plant.model_error!r})",
        f"/* Period of the reference in samples (t is taken modulo it; 0: no wrap). */\n"
        f"#define ANSMC_SCN_PERIOD_TICKS {period_ticks}u",
        f"/* Home pose (m, m, rad), the FK's cold start, and its active joint angles (rad). */\n"
        f"#define ANSMC_SCN_HOME {_c_list(geom.home)}\n#define ANSMC_SCN_THETA_HOME {_c_list(theta_home)}",
    ]
    for name in names():
        ctrl = make_controller(name, gains.get(name))
        key = name.upper()
        xc0 = ctrl.initial_state()
        lines.append(f"/* {name}: controller state length and xc(0) ({ctrl.n_state} values). */\n"
                     f"#define ANSMC_SCN_{key}_NXC {ctrl.n_state}\n"
                     f"#define ANSMC_SCN_{key}_XC0 {_c_list(xc0) if xc0.size else '{ANSMC_R(0.0)}'}")
    lines.append("\n#endif /* ANSMC_SCENARIO_H */\n")
    return "\n".join(lines)


def _robot_header(geom: Geometry) -> str:
    key = geom.name.upper()
    return "\n".join([
        c_comment(banner(geom, "ansmc_robot.h") + [
            "", "The robot the firmware is built for: the names of its generated C, so that the firmware's",
            "sources serve any robot. Include it after a generated header (ansmc_model.h, ansmc_plant.h):",
            "ANSMC_ROBOT_FLOAT follows the precision macro that header defines.",
            "Written by `ansmc mcu` (ansmc.mcu.write_firmware_sources)."]),
        "#ifndef ANSMC_ROBOT_H\n#define ANSMC_ROBOT_H\n",
        f"/* The robot's name. */\n#define ANSMC_ROBOT_NAME \"{geom.name}\"",
        f"/* ANSMC_FN(fk_step) is ansmc_{geom.name}_fk_step; also the _SZ_ARG and _SZ_RES macros. */\n"
        f"#define ANSMC_FN(name) ansmc_{geom.name}_##name",
        f"/* The build's real type, and ANSMC_ROBOT_FLOAT defined in a single-precision build. */\n"
        f"#define ANSMC_ROBOT_REAL ANSMC_{key}_REAL\n#if defined(ANSMC_{key}_FLOAT)\n#define ANSMC_ROBOT_FLOAT 1\n#endif",
        "\n#endif /* ANSMC_ROBOT_H */\n",
    ])


def _controllers_header(geom: Geometry) -> str:
    """The controller component ``ansmc_ctrl.c`` calls, chosen by ``-DANSMC_CTRL_<NAME>``: one branch
    per registered controller (:mod:`ansmc.controllers.registry`): its header, ``CTRL(_step)`` for
    ``ansmc_<robot>_<name>_ctrl_step`` and so on, ``CTRL_NAME``."""
    lines = [c_comment(banner(geom, "ansmc_controllers.h") + [
                 "", "The controller component of the loop, one per registered controller: the build defines",
                 "ANSMC_CTRL_<NAME> (firmware/Makefile, from gen/controllers.mk). Include it after",
                 "ansmc_robot.h (ANSMC_FN) and ansmc_scenario.h. Written by `ansmc mcu`."]),
             "#ifndef ANSMC_CONTROLLERS_H\n#define ANSMC_CONTROLLERS_H\n"]
    for k, name in enumerate(names()):
        key = name.upper()
        lines.append(f"#{'if' if k == 0 else 'elif'} defined(ANSMC_CTRL_{key})\n"
                     f'#include "ansmc_ctrl_{name}.h"\n'
                     f"#define CTRL(name) ANSMC_FN({name}_ctrl##name)\n"
                     f'#define CTRL_NAME "{name}"')
    lines.append(f'#else\n#error "define ANSMC_CTRL_<NAME> for one of: {" ".join(names())}"\n#endif\n'
                 "\n#endif /* ANSMC_CONTROLLERS_H */\n")
    return "\n".join(lines)


def _controllers_make() -> str:
    """``gen/controllers.mk``: the registered controllers the Makefile builds."""
    return ("# GENERATED FILE, DO NOT EDIT. Regenerate with `ansmc mcu --write-sources`.\n"
            "# The registered controllers (ansmc.controllers.names()).\n"
            f"CTRLS ?= {' '.join(names())}\n")


def render_firmware_sources(geom: Geometry | None = None, trajectory: Any = None,
                            gains: Mapping[str, Any] | None = None) -> dict[str, str]:
    """The files of ``firmware/gen/``, in memory.

    Parameters
    ----------
    geom : Geometry, optional
        Default the paper's Table I robot (the firmware links ``generated/table_i``).
    trajectory : Circle or FourierTrajectory, optional
        The reference the firmware follows (a trajectory file, :mod:`ansmc.sim.fourier`);
        default the paper's circle.
    gains : Mapping[str, object], optional
        Controller name -> gains (their xc(0) goes into ``ansmc_scenario.h``; the generated C
        of ``ansmc codegen --gains`` holds the rest); the others keep their defaults.

    Returns
    -------
    dict
        Path relative to ``firmware/gen/`` (``"float/ansmc_reference.c"``, ``"plant/ansmc_plant.h"``,
        ``"ansmc_scenario.h"``, ``"ansmc_robot.h"``, ``"ansmc_controllers.h"``, ``"controllers.mk"``) -> text.

    Examples
    --------
    About 0.4 s (the reference and the plant are generated):

    >>> from ansmc.mcu import render_firmware_sources
    >>> files = render_firmware_sources()
    >>> sorted(files)[:5]
    ['ansmc_controllers.h', 'ansmc_robot.h', 'ansmc_scenario.h', 'controllers.mk', 'double/ansmc_reference.c']
    >>> "#define ANSMC_SCN_PERIOD_TICKS 2000u" in files["ansmc_scenario.h"]     # the circle's 2 s at 1 kHz
    True
    """

    geom = Geometry.table_i() if geom is None else geom
    scenario = Scenario() if trajectory is None else Scenario(trajectory=trajectory)
    files: dict[str, str] = {}
    with _documented():
        reference = _reference_group(geom, scenario)
        for real in ("double", "float"):
            code = render_group(geom, "reference", real, reference)
            files[f"{real}/{code.stem}.c"], files[f"{real}/{code.stem}.h"] = code.source, code.header
        code = render_group(geom, "plant", "double", _plant_group(geom, scenario))
        files[f"plant/{code.stem}.c"], files[f"plant/{code.stem}.h"] = code.source, code.header
    files["ansmc_scenario.h"] = _scenario_header(geom, scenario, gains or {})
    files["ansmc_robot.h"] = _robot_header(geom)
    files["ansmc_controllers.h"] = _controllers_header(geom)
    files["controllers.mk"] = _controllers_make()
    return {rel: text.replace(*_REGENERATE, 1) for rel, text in files.items()}


def write_firmware_sources(folder: str | Path | None = None, geom: Geometry | None = None,
                           trajectory: Any = None, gains: Mapping[str, Any] | None = None) -> list[Path]:
    """Write :func:`render_firmware_sources` into ``<folder>/gen/``; unchanged files are not touched.

    Returns
    -------
    list of Path
        The files that were (re)written.

    Examples
    --------
    >>> from ansmc.mcu import write_firmware_sources
    >>> written = write_firmware_sources("firmware")         # about 0.4 s, as render_firmware_sources
    >>> len(written), all(path.is_relative_to("firmware/gen") for path in written)
    (10, True)
    """
    root = (firmware_dir() if folder is None else Path(folder)) / "gen"
    written = []
    for rel, text in render_firmware_sources(geom, trajectory, gains).items():
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        data = text.encode("utf-8")
        if not path.exists() or path.read_bytes() != data:
            path.write_bytes(data)
            written.append(path)
    return written
