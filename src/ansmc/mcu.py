"""The microcontroller target: the firmware control loop on an emulated Cortex-M4F.

``firmware/`` holds a fixed-rate control loop written as firmware is written
(static buffers, no heap, ``ansmc_ctrl_step()`` called from the user's timer
interrupt) and a bare-metal test harness that runs the paper's plant in C.
This module

- writes the C the firmware needs besides ``generated/<name>/``
  (:func:`write_firmware_sources`): the reference of eq. (30) as a CasADi
  function of t in both precisions, the sampled plant of the paper's scenario
  (one ode5 step with torque held, friction eq. 31, disturbance eq. 32, in
  double: the plant is the world, not the firmware), and a header of the
  scenario's constants (sample time, model scale, initial controller states);
- builds and runs everything with ``make`` in ``firmware/`` (host gcc and
  ``arm-none-eabi-gcc``; QEMU ``mps2-an386`` with ``-icount shift=0``), parses
  the harness' logs and compares target and host (:func:`run`);
- reports the costs: flash, RAM, stack, instructions per control step, the
  share of a 1 kHz loop on a 168 MHz M4F (:func:`report_markdown`), and adds
  the ``ansmc mcu`` subcommand (:func:`register_cli`).

The host build links newlib's own libm, compiled from Debian's
``newlib-source`` (the prebuilt target libm is newlib 3.3.0's fdlibm): with
glibc's libm every transcendental function differs from newlib's in the last
bits, and the double build could not agree bit for bit.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import json
import math
import os
import re
import shutil
import struct
import subprocess
import sys
import time
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

from ansmc.geometry import Geometry

__all__ = [
    "CONTROLLERS", "PRECISIONS", "TOOLS", "CLOCK_HZ", "CYCLES_PER_INSTRUCTION", "LOOP_HZ",
    "MissingToolError", "Build", "Run", "McuResult", "firmware_dir", "render_firmware_sources",
    "write_firmware_sources", "missing_tools", "parse_log", "parse_size", "parse_stack",
    "run", "report_markdown", "register_cli", "main",
]

#: Controllers and precisions the firmware is built for.
CONTROLLERS: tuple[str, ...] = ("smc", "ansmc_pid", "ansmc_itsm")
PRECISIONS: tuple[str, ...] = ("float", "double")
#: Executables the target build and run need (the host build needs ``cc`` and ``make``).
TOOLS: tuple[str, ...] = ("arm-none-eabi-gcc", "arm-none-eabi-size", "qemu-system-arm", "make", "cc")
#: The newlib sources the host build compiles its libm from (Debian package ``newlib-source``).
NEWLIB_SOURCE = Path("/usr/src/newlib/newlib-3.3.0.tar.xz")
#: Cost model of the report: a 168 MHz Cortex-M4F (STM32F4 class) running the loop at 1 kHz,
#: ~1.25 cycles per instruction (flash wait states, FPU and load latencies; an assumption,
#: QEMU has no cycle model).
CLOCK_HZ = 168e6
CYCLES_PER_INSTRUCTION = 1.25
LOOP_HZ = 1000.0
#: QEMU -icount shift=0 runs one instruction per virtual ns; the MPS2 SysTick counts at
#: 25 MHz, so one tick is 40 instructions.
INSTRUCTIONS_PER_TICK = 40
#: Acceptance limits of the float ansmc_itsm build.
LIMITS = {"instructions_per_step": 10_000, "flash_bytes": 32 * 1024, "ram_bytes": 4 * 1024}
#: Agreement required between target and host.
FLOAT_TOLERANCE = 1e-5


class MissingToolError(RuntimeError):
    """A tool the target build needs is not installed (the message names the apt packages)."""


def firmware_dir() -> Path:
    """The ``firmware/`` folder of the source tree (``src/ansmc/mcu.py`` -> ``../../firmware``)."""
    return Path(__file__).resolve().parents[2] / "firmware"


# --------------------------------------------------------------------------------------
# Sources generated into firmware/gen/
# --------------------------------------------------------------------------------------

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
    from ansmc.codegen import docs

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
    from ansmc.codegen import Group
    from ansmc.sim.trajectory import joint_reference_expr

    t = ca.SX.sym("t")
    theta_d, dtheta_d, ddtheta_d = joint_reference_expr(geom, scenario.trajectory, t)
    f = ca.Function("reference", [t], [theta_d, dtheta_d, ddtheta_d], ["t"],
                    ["theta_d", "dtheta_d", "ddtheta_d"], {"cse": True})
    return Group({"reference": f}, ("The reference circle of eq. (30) about the home pose.",))


def _plant_group(geom: Geometry, scenario: Any) -> Any:
    from ansmc.codegen import Group
    from ansmc.derive.casadi_model import model_functions
    from ansmc.sim.closed_loop import build_closed_loop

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


def _scenario_header(geom: Geometry, scenario: Any) -> str:
    from ansmc import kinematics
    from ansmc.codegen.templates import banner, c_comment
    from ansmc.controllers import make_controller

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
    for name in CONTROLLERS:
        ctrl = make_controller(name)
        key = name.upper()
        xc0 = ctrl.initial_state()
        lines.append(f"/* {name}: controller state length and xc(0) ({ctrl.n_state} values). */\n"
                     f"#define ANSMC_SCN_{key}_NXC {ctrl.n_state}\n"
                     f"#define ANSMC_SCN_{key}_XC0 {_c_list(xc0) if xc0.size else '{ANSMC_R(0.0)}'}")
    lines.append("\n#endif /* ANSMC_SCENARIO_H */\n")
    return "\n".join(lines)


def render_firmware_sources(geom: Geometry | None = None) -> dict[str, str]:
    """The files of ``firmware/gen/``, in memory.

    Parameters
    ----------
    geom : Geometry, optional
        Default the paper's Table I robot (the firmware links ``generated/table_i``).

    Returns
    -------
    dict
        Path relative to ``firmware/gen/`` (``"float/ansmc_reference.c"``, ``"plant/ansmc_plant.h"``,
        ``"ansmc_scenario.h"``) -> text.
    """
    from ansmc.codegen import render_group
    from ansmc.sim.scenario import Scenario

    geom = Geometry.table_i() if geom is None else geom
    scenario = Scenario()
    files: dict[str, str] = {}
    with _documented():
        reference = _reference_group(geom, scenario)
        for real in ("double", "float"):
            code = render_group(geom, "reference", real, reference)
            files[f"{real}/{code.stem}.c"], files[f"{real}/{code.stem}.h"] = code.source, code.header
        code = render_group(geom, "plant", "double", _plant_group(geom, scenario))
        files[f"plant/{code.stem}.c"], files[f"plant/{code.stem}.h"] = code.source, code.header
    files["ansmc_scenario.h"] = _scenario_header(geom, scenario)
    return {rel: text.replace(*_REGENERATE, 1) for rel, text in files.items()}


def write_firmware_sources(folder: str | Path | None = None, geom: Geometry | None = None) -> list[Path]:
    """Write :func:`render_firmware_sources` into ``<folder>/gen/``; unchanged files are not touched.

    Returns
    -------
    list of Path
        The files that were (re)written.
    """
    root = (firmware_dir() if folder is None else Path(folder)) / "gen"
    written = []
    for rel, text in render_firmware_sources(geom).items():
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        data = text.encode("utf-8")
        if not path.exists() or path.read_bytes() != data:
            path.write_bytes(data)
            written.append(path)
    return written


# --------------------------------------------------------------------------------------
# Tools
# --------------------------------------------------------------------------------------

#: Debian packages that provide the tools (the line for ``apt-get install``).
APT_PACKAGES = ("gcc-arm-none-eabi", "libnewlib-arm-none-eabi", "binutils-arm-none-eabi", "qemu-system-arm",
                "newlib-source")


def missing_tools() -> list[str]:
    """What the target build lacks: executables of :data:`TOOLS` and the newlib sources.

    Returns
    -------
    list of str
        Empty when everything is installed.
    """
    missing = [tool for tool in TOOLS if shutil.which(tool) is None]
    if not NEWLIB_SOURCE.exists():
        missing.append(str(NEWLIB_SOURCE))
    return missing


def _require_tools() -> None:
    missing = missing_tools()
    if missing:
        raise MissingToolError(f"missing {', '.join(missing)}: apt-get install -y {' '.join(APT_PACKAGES)}")


def _version(cmd: str) -> str:
    out = subprocess.run([cmd, "--version"], capture_output=True, text=True, check=False).stdout
    return out.splitlines()[0].strip() if out else "?"


# --------------------------------------------------------------------------------------
# Parsing the build's outputs
# --------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Run:
    """One harness run, parsed from its log (see ``firmware/src/harness.c``).

    Attributes
    ----------
    platform, controller, precision : str
    steps, fk_steps, instructions_per_tick : int
    raw : tuple of str
        The records that must agree between platforms, as printed (the hex of the bits):
        every ``S`` record without its tick count, the ``R rms``, ``R fk``, ``I`` records and
        the ``F`` check of the double subtraction libgcc 12.2 misrounds.
    tau : ndarray, (n, 3)
        Torques, N m.
    e : ndarray, (n, 3)
        theta_d - theta_a at each sample, rad.
    fk_error : ndarray, (n,)
        max |X_fk - X| of the controller's pose estimate, m.
    ticks : ndarray, (n,)
        Counter ticks of each ``ansmc_ctrl_step()`` (0 on the host).
    rms : ndarray, (3,)
        RMS of e over the run as the harness computed it, rad.
    fk_max_error, fk_max_residual : float
        m; rad (max |wrap(theta_a - IK(X_fk))|).
    init_status : int
    init_correction : float
        The cold-start FK's last Newton correction, m.
    stack_bytes : int
        Deepest stack of a step, painted (0 on the host).
    blocks : dict
        Building block -> (ticks, calls).
    status : int
        The harness' exit status (the controller's fault code).
    """

    platform: str
    controller: str
    precision: str
    steps: int
    fk_steps: int
    instructions_per_tick: int
    raw: tuple[str, ...]
    tau: np.ndarray
    e: np.ndarray
    fk_error: np.ndarray
    ticks: np.ndarray
    rms: np.ndarray
    fk_max_error: float
    fk_max_residual: float
    init_status: int
    init_correction: float
    stack_bytes: int
    blocks: dict[str, tuple[int, int]]
    status: int

    def instructions(self) -> np.ndarray:
        """Instructions of each step (ticks times instructions per tick)."""
        return self.ticks * self.instructions_per_tick

    def block_instructions(self) -> dict[str, float]:
        """Instructions of one call of each building block."""
        return {name: ticks * self.instructions_per_tick / calls for name, (ticks, calls) in self.blocks.items()}


def _real(text: str) -> float:
    fmt = ">f" if len(text) == 8 else ">d"
    return struct.unpack(fmt, bytes.fromhex(text))[0]


def parse_log(text: str) -> Run:
    """Parse a harness log.

    Raises
    ------
    ValueError
        If the log is truncated (no ``E`` record) or a record is malformed.
    """
    header: list[str] | None = None
    raw, rows, blocks = [], [], {}
    rms = np.full(3, np.nan)
    fk = (math.nan, math.nan)
    init = (-1, math.nan)
    stack, status = 0, None
    for line in text.splitlines():
        parts = line.split()
        if not parts:
            continue
        kind = parts[0]
        if kind == "H":
            header = parts[1:]
        elif kind == "I":
            init = (int(parts[1]), _real(parts[2]))
            raw.append(line)
        elif kind == "F":
            raw.append(line)
        elif kind == "S":
            rows.append(parts[1:])
            raw.append(" ".join(parts[:-1]))
        elif kind == "R" and parts[1] == "rms":
            rms = np.array([_real(p) for p in parts[2:5]])
            raw.append(line)
        elif kind == "R" and parts[1] == "fk":
            fk = (_real(parts[2]), _real(parts[3]))
            raw.append(line)
        elif kind == "R" and parts[1] == "stack":
            stack = int(parts[2])
        elif kind == "B":
            blocks[parts[1]] = (int(parts[2]), int(parts[3]))
        elif kind == "E":
            status = int(parts[1])
    if header is None or status is None:
        raise ValueError("truncated harness log: no H or no E record")
    if any(len(r) != 9 for r in rows):
        raise ValueError("malformed S record")
    table = [[_real(p) for p in r[1:8]] for r in rows]
    values = np.array(table).reshape(-1, 7)
    return Run(platform=header[0], controller=header[1], precision=header[2], steps=int(header[3]),
               fk_steps=int(header[4]), instructions_per_tick=int(header[5]), raw=tuple(raw),
               tau=values[:, 0:3], e=values[:, 3:6], fk_error=values[:, 6],
               ticks=np.array([int(r[8]) for r in rows], dtype=np.int64), rms=rms, fk_max_error=fk[0],
               fk_max_residual=fk[1], init_status=init[0], init_correction=init[1], stack_bytes=stack,
               blocks=blocks, status=status)


def parse_size(text: str) -> dict[str, int]:
    """``arm-none-eabi-size`` (Berkeley format) of one file -> ``{"text", "data", "bss"}``, bytes."""
    lines = [line.split() for line in text.strip().splitlines()]
    if len(lines) < 2 or lines[0][:3] != ["text", "data", "bss"]:
        raise ValueError(f"unexpected arm-none-eabi-size output: {text!r}")
    text_b, data_b, bss_b = (int(v) for v in lines[1][:3])
    return {"text": text_b, "data": data_b, "bss": bss_b}


#: Flash by origin: the link map's input file -> a category of the report.
_ORIGINS = (
    ("control loop (ansmc_ctrl.c)", re.compile(r"/ansmc_ctrl\.o$")),
    ("generated C (FK step, M, C, reference, law)", re.compile(r"/ansmc_(model|reference|smc|ansmc_pid|ansmc_itsm)\.o$")),
    ("libm (newlib 3.3.0, from source)", re.compile(r"newlib/libm\.a\(")),
    ("libgcc (soft-float double, division)", re.compile(r"libgcc\.a\(")),
    ("libc (memcpy, memset)", re.compile(r"libc(_nano)?\.a\(")),
    ("startup, board stub, dadd fix", re.compile(r"/(startup|firmware_main|dadd_fix)\.o$")),
)


def parse_map(text: str) -> dict[str, int]:
    """Bytes in flash by origin (:data:`_ORIGINS`), from a GNU ld map file.

    Counts the input sections ``.isr_vector``, ``.text*``, ``.rodata*`` and ``.data*``
    (the latter's load image) of the memory map; anything else is ``"other"``.
    """
    body = text.split("Linker script and memory map", 1)[-1]
    sizes: dict[str, int] = {}
    pattern = re.compile(r"^ (\.(?:isr_vector|text|rodata|data)[^\s]*)\s+0x([0-9a-f]+)\s+0x([0-9a-f]+) (\S+)$", re.M)
    for m in pattern.finditer(body):
        size, origin = int(m.group(3), 16), m.group(4)
        if size == 0:
            continue
        name = next((label for label, rx in _ORIGINS if rx.search(origin)), "other")
        sizes[name] = sizes.get(name, 0) + size
    return sizes


def parse_stack(ci_texts: Sequence[str], root: str = "ansmc_ctrl_step",
                aliases: Mapping[str, str] | None = None) -> tuple[int, list[str], list[str]]:
    """Worst-case stack of ``root`` from GCC's ``-fcallgraph-info=su`` files.

    Parameters
    ----------
    ci_texts : sequence of str
        The ``.ci`` files of every object that may be on the call path.
    root : str
        The function whose deepest call chain is wanted.
    aliases : mapping, optional
        Calls redirected at link time (``--wrap``): called name -> the function that runs.

    Returns
    -------
    bytes : int
        Frame of ``root`` plus the deepest chain of callee frames (``-fstack-usage``).
    path : list of str
        That chain.
    uncounted : list of str
        Functions on some path with no stack information (assembly of libgcc, builtins),
        counted as 0.

    Raises
    ------
    ValueError
        If the call graph has a cycle below ``root`` (recursion: no static bound).
    """
    frame: dict[str, int] = {}
    edges: dict[str, list[str]] = {}
    node = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
    edge = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
    for text in ci_texts:
        for m in node.finditer(text):
            size = re.search(r"\\n(\d+) bytes \((static|dynamic[^)]*)\)", m.group(2))
            if size:
                frame[m.group(1)] = int(size.group(1))
        for m in edge.finditer(text):
            edges.setdefault(m.group(1), [])
            if m.group(2) not in edges[m.group(1)]:
                edges[m.group(1)].append(m.group(2))
    for called, runs in (aliases or {}).items():
        edges.setdefault(called, []).append(runs)
    uncounted: set[str] = set()
    memo: dict[str, tuple[int, list[str]]] = {}

    def deepest(fn: str, active: frozenset[str]) -> tuple[int, list[str]]:
        if fn in active:
            raise ValueError(f"recursion through {fn}: no static stack bound")
        if fn in memo:
            return memo[fn]
        if fn not in frame and fn not in (aliases or {}):
            uncounted.add(fn.split(":")[-1])
        best: tuple[int, list[str]] = (0, [])
        for callee in edges.get(fn, []):
            below = deepest(callee, active | {fn})
            if below[0] > best[0]:
                best = below
        memo[fn] = (frame.get(fn, 0) + best[0], [fn.split(":")[-1], *best[1]])
        return memo[fn]

    total, path = deepest(root, frozenset())
    return total, path, sorted(uncounted)


# --------------------------------------------------------------------------------------
# Build, run, compare
# --------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Build:
    """The measured figures of one controller in one precision.

    Attributes
    ----------
    controller, precision : str
    instructions_per_step : float
        Mean over the run of one ``ansmc_ctrl_step()`` on the M4 (FK, reference, M, C,
        law), SysTick under QEMU -icount shift=0 (resolution 40 instructions).
    instructions_per_step_max : int
    loop_share : float
        Share of a 1 kHz loop on a 168 MHz M4F at the mean, with
        :data:`CYCLES_PER_INSTRUCTION`.
    flash_bytes : int
        text + data of the stand-alone firmware image (``firmware_main.c``).
    static_ram_bytes : int
        data + bss of that image.
    stack_bytes : int
        Worst case of ``ansmc_ctrl_step()`` from ``-fstack-usage`` over its call graph.
    stack_bytes_measured : int
        Deepest stack of a step seen on the target (painted), libgcc included.
    ram_bytes : int
        static_ram_bytes + the larger of the two stack figures.
    max_rel_err_vs_host : float
        max over joints and samples of ``|tau_target - tau_host|`` over the joint's
        ``max |tau_host|`` (0.0 when bit-identical).
    bit_identical : bool
        Every logged torque, error, FK error, the RMS and the FK summary agree to the bit.
    rms_rel_err_vs_host : float
    rms_error : tuple of float
        RMS of theta_d - theta_a on the target, rad per joint.
    max_rel_err_vs_sim : float
        The target's torques against ``ansmc.sim.simulate(mode="sampled")`` (Python, double,
        the exact pose), relative as above.
    fk_max_error, fk_max_residual, fk_init_correction : float
        The pose estimate against the plant (m), its residual (rad), the cold start's last
        Newton correction (m).
    blocks : dict
        Instructions of one call of each building block and math function.
    flash_by_origin : dict
        Bytes of the firmware image by origin.
    stack_path : list of str
    stack_uncounted : list of str
    firmware_status : int
        Exit status of the stand-alone image under QEMU (0: ran, no fault).
    host_status, target_status : int
    """

    controller: str
    precision: str
    instructions_per_step: float
    instructions_per_step_max: int
    loop_share: float
    flash_bytes: int
    static_ram_bytes: int
    stack_bytes: int
    stack_bytes_measured: int
    ram_bytes: int
    max_rel_err_vs_host: float
    bit_identical: bool
    rms_rel_err_vs_host: float
    rms_error: tuple[float, float, float]
    max_rel_err_vs_sim: float
    fk_max_error: float
    fk_max_residual: float
    fk_init_correction: float
    blocks: dict[str, float]
    flash_by_origin: dict[str, int]
    stack_path: list[str]
    stack_uncounted: list[str]
    firmware_status: int
    host_status: int
    target_status: int

    @property
    def agrees(self) -> bool:
        """Target and host agree as required: bit for bit in double, 1e-5 relative in float."""
        if self.precision == "double":
            return self.bit_identical
        return self.max_rel_err_vs_host <= FLOAT_TOLERANCE and self.rms_rel_err_vs_host <= FLOAT_TOLERANCE

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready."""
        d = dataclasses.asdict(self)
        d["rms_error"] = list(self.rms_error)
        d["agrees"] = self.agrees
        return d


@dataclass(frozen=True)
class McuResult:
    """All builds of one ``ansmc mcu`` run.

    Attributes
    ----------
    steps : int
        Samples of each harness run (h = 1 ms).
    fk_steps : int
        Newton FK steps per sample.
    builds : list of Build
    toolchain : dict
        Versions of the compilers and QEMU.
    elapsed_s : float
        Wall time of the build, runs and comparison.
    """

    steps: int
    fk_steps: int
    builds: list[Build]
    toolchain: dict[str, str]
    elapsed_s: float

    def build(self, controller: str, precision: str) -> Build:
        return next(b for b in self.builds if b.controller == controller and b.precision == precision)

    def acceptance(self) -> dict[str, tuple[float, float, bool]]:
        """The limits of the float ``ansmc_itsm`` build: name -> (value, limit, passed)."""
        b = self.build("ansmc_itsm", "float")
        values = {"instructions_per_step": b.instructions_per_step_max, "flash_bytes": b.flash_bytes,
                  "ram_bytes": b.ram_bytes}
        return {k: (values[k], lim, values[k] <= lim) for k, lim in LIMITS.items()}

    @property
    def passed(self) -> bool:
        """Every comparison agrees, every image ran, the float ansmc_itsm limits hold."""
        ok = all(b.agrees and b.firmware_status == 0 and b.host_status == 0 and b.target_status == 0
                 for b in self.builds)
        return ok and all(p for _, _, p in self.acceptance().values())

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready: ``builds`` nested by controller, then precision."""
        return {
            "steps": self.steps, "duration_s": self.steps * 1e-3, "fk_steps": self.fk_steps,
            "assumptions": {"clock_hz": CLOCK_HZ, "cycles_per_instruction": CYCLES_PER_INSTRUCTION,
                            "loop_hz": LOOP_HZ, "instructions_per_tick": INSTRUCTIONS_PER_TICK},
            "toolchain": self.toolchain,
            "builds": {c: {p: self.build(c, p).as_dict() for p in PRECISIONS} for c in CONTROLLERS},
            "acceptance": {k: {"value": v, "limit": lim, "passed": ok}
                           for k, (v, lim, ok) in self.acceptance().items()},
            "passed": self.passed, "elapsed_s": round(self.elapsed_s, 1),
        }


#: The M4 links wrap libgcc's double add and subtract (``firmware/port/m4/dadd_fix.c``).
_WRAPPED = {f"__aeabi_{op}": f"__wrap___aeabi_{op}" for op in ("dadd", "dsub", "drsub")}


def _rel_err(a: np.ndarray, ref: np.ndarray) -> float:
    if a.shape != ref.shape:
        return math.inf
    scale = np.maximum(np.abs(ref).max(axis=0), np.finfo(float).tiny)
    return float((np.abs(a - ref).max(axis=0) / scale).max()) if a.size else 0.0


def _make(folder: Path, targets: Sequence[str], steps: int, fk_steps: int, jobs: int) -> None:
    cmd = ["make", "-C", str(folder), f"-j{jobs}", f"STEPS={steps}", f"FK_STEPS={fk_steps}", *targets]
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        tail = "\n".join((proc.stdout + proc.stderr).splitlines()[-30:])
        raise RuntimeError(f"{' '.join(cmd)} failed (exit {proc.returncode}):\n{tail}")


def _simulated_torques(steps: int) -> dict[str, np.ndarray]:
    from ansmc.sim.closed_loop import simulate
    from ansmc.sim.scenario import Scenario

    geom = Geometry.table_i()
    return {c: simulate(geom, Scenario(controller=c, mode="sampled", duration=steps * 1e-3)).signals["tau"][:steps]
            for c in CONTROLLERS}


def run(folder: str | Path | None = None, steps: int = 2000, fk_steps: int = 1, jobs: int | None = None,
        write_sources: bool = True) -> McuResult:
    """Build, run and compare every controller and precision on the M4 and on the host.

    Parameters
    ----------
    folder : str or Path, optional
        The firmware folder (default :func:`firmware_dir`).
    steps : int
        Samples per harness run, h = 1 ms (default 2000: 2 s of the scenario).
    fk_steps : int
        Newton FK steps per sample.
    jobs : int, optional
        Parallel make jobs (default: the CPU count).
    write_sources : bool
        Regenerate ``firmware/gen/`` first (unchanged files are not touched).

    Returns
    -------
    McuResult

    Raises
    ------
    MissingToolError
        If the cross compiler, QEMU or the newlib sources are not installed.
    RuntimeError
        If the build or a run fails.
    """
    if steps < 1 or fk_steps < 1:
        raise ValueError(f"steps and fk_steps must be positive, got {steps}, {fk_steps}")
    _require_tools()
    start = time.perf_counter()
    root = firmware_dir() if folder is None else Path(folder)
    if write_sources:
        write_firmware_sources(root)
    _make(root, ["all", "run"], steps, fk_steps, jobs or os.cpu_count() or 1)
    build = root / "build"
    simulated = _simulated_torques(steps)
    ci_common = [p.read_text() for p in [*sorted((build / "m4" / "newlib").glob("*.ci")), build / "m4" / "dadd_fix.ci"]]
    builds = []
    for ctrl in CONTROLLERS:
        for real in PRECISIONS:
            stem = f"{ctrl}_{real}"
            host = parse_log((build / "host" / f"{stem}.log").read_text())
            target = parse_log((build / "m4" / f"{stem}.log").read_text())
            elf = build / "m4" / f"{stem}_fw.elf"
            size = parse_size(subprocess.run(["arm-none-eabi-size", str(elf)], capture_output=True, text=True,
                                             check=True).stdout)
            ci = [p.read_text() for p in (build / "m4" / real / ctrl / "ansmc_ctrl.ci",
                                          build / "m4" / real / "ansmc_model.ci",
                                          build / "m4" / real / "ansmc_reference.ci",
                                          build / "m4" / real / f"ansmc_{ctrl}.ci")]
            stack, path, uncounted = parse_stack(ci + ci_common, aliases=_WRAPPED)
            instr = target.instructions()
            mean = float(instr.mean()) if instr.size else math.nan
            static_ram = size["data"] + size["bss"]
            builds.append(Build(
                controller=ctrl, precision=real, instructions_per_step=mean,
                instructions_per_step_max=int(instr.max()) if instr.size else 0,
                loop_share=mean * CYCLES_PER_INSTRUCTION * LOOP_HZ / CLOCK_HZ,
                flash_bytes=size["text"] + size["data"], static_ram_bytes=static_ram, stack_bytes=stack,
                stack_bytes_measured=target.stack_bytes,
                ram_bytes=static_ram + max(stack, target.stack_bytes),
                max_rel_err_vs_host=_rel_err(target.tau, host.tau), bit_identical=target.raw == host.raw,
                rms_rel_err_vs_host=float(np.abs(target.rms / host.rms - 1.0).max()),
                rms_error=tuple(float(v) for v in target.rms),  # type: ignore[arg-type]
                max_rel_err_vs_sim=_rel_err(target.tau, simulated[ctrl][:len(target.tau)]),
                fk_max_error=target.fk_max_error, fk_max_residual=target.fk_max_residual,
                fk_init_correction=target.init_correction, blocks=target.block_instructions(),
                flash_by_origin=parse_map(elf.with_suffix(".map").read_text()), stack_path=path,
                stack_uncounted=uncounted,
                firmware_status=int((build / "m4" / f"{stem}_fw.status").read_text().strip() or -1),
                host_status=host.status, target_status=target.status))
    toolchain = {tool: _version(tool) for tool in ("arm-none-eabi-gcc", "cc", "qemu-system-arm")}
    return McuResult(steps, fk_steps, builds, toolchain, time.perf_counter() - start)


# --------------------------------------------------------------------------------------
# Report
# --------------------------------------------------------------------------------------

_BLOCKS = (("fk_step", "one Newton FK step"), ("reference", "reference θd, θ̇d, θ̈d (eq. 30)"),
           ("mass_matrix", "M(X)"), ("coriolis_matrix", "C(X, θ̇a)"), ("smc_step", "law: smc"),
           ("ansmc_pid_step", "law: ansmc_pid"), ("ansmc_itsm_step", "law: ansmc_itsm"),
           ("fk_6_newton", "generated `fk` (6 Newton steps; cold start alternative)"),
           ("math_sin", "sin / sinf"), ("math_cos", "cos / cosf"), ("math_atan", "atan / atanf"),
           ("math_exp", "exp / expf"), ("math_log", "log / logf"),
           ("math_sqrt", "sqrt / sqrtf, library call (float code inlines the FPU's vsqrt)"))


def _kib(n: float) -> str:
    return f"{n / 1024:.1f} KiB"


def report_markdown(result: McuResult) -> str:
    """The cost report: per controller and precision, building blocks, flash by origin, checks."""
    r = result
    lines = [
        "# The control loop on a Cortex-M4F (`ansmc mcu`)",
        "",
        f"Paper scenario, first {r.steps * 1e-3:g} s ({r.steps} samples at 1 kHz, sampled: torque held over "
        f"h), closed through the firmware's `ansmc_ctrl_step()` ({r.fk_steps} warm-started Newton FK "
        "step per sample, reference, 0.9 M and 0.9 C, the law) and the true plant (ode5, friction, "
        "disturbance; double) in C: on QEMU `mps2-an386` (`-icount shift=0`) and on the host, same C, "
        "same newlib libm compiled from source.",
        "",
        f"Cost model: a {CLOCK_HZ / 1e6:g} MHz Cortex-M4F at ~{CYCLES_PER_INSTRUCTION:g} cycles per "
        "instruction (flash wait states, FPU and load latencies; QEMU has no cycle model). "
        "Instructions from SysTick (25 MHz) under -icount shift=0: one tick is 40 instructions.",
        "",
        "| controller | precision | instructions / step (mean, max) | share of 1 kHz at 168 MHz | flash | "
        "RAM: static + stack | stack: -fstack-usage / painted | target vs host | RMS e (rad) | vs ansmc.sim |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for b in r.builds:
        agree = "bit-identical" if b.bit_identical else f"{b.max_rel_err_vs_host:.1e} rel"
        rms = ", ".join(f"{v:.2e}" for v in b.rms_error)
        lines.append(
            f"| {b.controller} | {b.precision} | {b.instructions_per_step:,.0f}, {b.instructions_per_step_max:,} "
            f"| {100 * b.loop_share:.1f} % | {b.flash_bytes:,} B ({_kib(b.flash_bytes)}) "
            f"| {b.static_ram_bytes:,} + {max(b.stack_bytes, b.stack_bytes_measured):,} = {b.ram_bytes:,} B "
            f"| {b.stack_bytes:,} / {b.stack_bytes_measured:,} B | {agree} | {rms} | {b.max_rel_err_vs_sim:.1e} |")
    lines += ["", "## Acceptance (float `ansmc_itsm`)", ""]
    names = {"instructions_per_step": "instructions per step (max, FK included)", "flash_bytes": "flash",
             "ram_bytes": "RAM (static + stack)"}
    for key, (value, limit, ok) in r.acceptance().items():
        lines.append(f"- {names[key]}: {value:,.0f} ≤ {limit:,} — {'PASS' if ok else 'FAIL'}")
    lines.append(f"- target and host agree (double bit for bit, float ≤ {FLOAT_TOLERANCE:g}): "
                 f"{'PASS' if all(b.agrees for b in r.builds) else 'FAIL'}; stand-alone images ran: "
                 f"{'PASS' if all(b.firmware_status == 0 for b in r.builds) else 'FAIL'}")
    lines += ["", "## Building blocks (instructions per call, on the M4)", "",
              "| block | float | double |", "|---|---|---|"]
    f_blocks, d_blocks = r.build("ansmc_itsm", "float").blocks, r.build("ansmc_itsm", "double").blocks
    for key, label in _BLOCKS:
        if key in f_blocks:
            lines.append(f"| {label} | {f_blocks[key]:,.0f} | {d_blocks.get(key, math.nan):,.0f} |")
    lines += ["", "## Flash of the stand-alone `ansmc_itsm` image by origin (bytes)", "",
              "| origin | float | double |", "|---|---|---|"]
    f_map, d_map = r.build("ansmc_itsm", "float").flash_by_origin, r.build("ansmc_itsm", "double").flash_by_origin
    for origin in dict.fromkeys([*f_map, *d_map]):
        lines.append(f"| {origin} | {f_map.get(origin, 0):,} | {d_map.get(origin, 0):,} |")
    b = r.build("ansmc_itsm", "float")
    lines += [
        "", "## Notes", "",
        f"- FK: warm start from the previous sample, {r.fk_steps} Newton step(s). Pose error against the "
        f"plant: max {b.fk_max_error:.1e} m (in the first tens of ms, when the robot accelerates hardest), "
        f"residual max {b.fk_max_residual:.1e} rad; the cold start converges to a correction of "
        f"{b.fk_init_correction:.1e} m. The stack's deepest chain: {' → '.join(b.stack_path)}; not counted "
        f"(no -fstack-usage data): {', '.join(b.stack_uncounted) or 'none'}.",
        "- RAM: `.data` + `.bss` of the stand-alone image plus the step's stack; an interrupt adds its "
        "exception frame (104 B with the FPU context).",
        "- \"vs ansmc.sim\": the target's torques against `ansmc.sim.simulate(mode='sampled')` (Python, "
        "double, the plant's exact pose instead of the FK estimate), relative to each joint's range.",
        f"- Toolchain: {r.toolchain.get('arm-none-eabi-gcc', '?')}; host {r.toolchain.get('cc', '?')}; "
        f"{r.toolchain.get('qemu-system-arm', '?')}. Build, runs and comparison took {r.elapsed_s:.0f} s.",
    ]
    return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------------------
# Command line
# --------------------------------------------------------------------------------------

def _run_cli(args: argparse.Namespace) -> int:
    if args.write_sources:
        for path in write_firmware_sources(args.firmware):
            print(f"wrote {path}")
        return 0
    try:
        result = run(args.firmware, steps=args.steps, fk_steps=args.fk_steps, jobs=args.jobs)
    except MissingToolError as err:
        print(f"ansmc mcu: {err}", file=sys.stderr)
        return 2
    text = report_markdown(result)
    if args.report:
        Path(args.report).parent.mkdir(parents=True, exist_ok=True)
        Path(args.report).write_text(text, encoding="utf-8")
    if args.readme:
        from ansmc.readme import replace_section

        replace_section(args.readme, "mcu", text)
    print(json.dumps(result.as_dict(), indent=2) if args.json else text, end="" if not args.json else "\n")
    if not result.passed:
        print("ansmc mcu: FAILED (see the report's acceptance section)", file=sys.stderr)
    return 0 if result.passed else 1


def register_cli(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add the ``mcu`` subcommand to an ``argparse`` subparsers object.

    ``ansmc mcu [--json] [--steps N] [--fk-steps N] [--jobs N] [--report FILE]
    [--firmware DIR] [--write-sources]``: build and run the firmware on QEMU and the host,
    compare, print the cost report (Markdown, or JSON with ``--json``). Exit status 0 when
    every check passes, 1 when one fails, 2 when a tool is missing.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        From ``parser.add_subparsers()``.

    Returns
    -------
    argparse.ArgumentParser
        The ``mcu`` parser (its namespace's ``run(args)`` does the work).
    """
    p = subparsers.add_parser("mcu", help="run the control loop on an emulated Cortex-M4F and report its costs",
                              description="Build firmware/ for QEMU mps2-an386 and the host, run the paper "
                                          "scenario's first seconds through the firmware control loop, "
                                          "compare target and host, report instructions, flash, RAM, stack.")
    p.add_argument("--json", action="store_true", help="print JSON instead of Markdown")
    p.add_argument("--steps", type=int, default=2000, help="samples per run at 1 kHz (default 2000 = 2 s)")
    p.add_argument("--fk-steps", type=int, default=1, help="Newton FK steps per sample (default 1)")
    p.add_argument("--jobs", type=int, default=None, help="parallel make jobs (default: CPU count)")
    p.add_argument("--report", metavar="FILE", help="also write the Markdown report to FILE")
    p.add_argument("--readme", metavar="FILE", help="also replace the mcu section of FILE (docs/firmware.md)")
    p.add_argument("--firmware", metavar="DIR", default=None, help="the firmware folder (default: firmware/)")
    p.add_argument("--write-sources", action="store_true",
                   help="only (re)write firmware/gen/ (reference, plant, scenario constants) and exit")
    p.set_defaults(run=_run_cli)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m ansmc.mcu [options]``: the ``ansmc mcu`` subcommand on its own."""
    parser = argparse.ArgumentParser(prog="python -m ansmc.mcu")
    register_cli(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(["mcu", *(sys.argv[1:] if argv is None else argv)])
    return int(args.run(args))


if __name__ == "__main__":
    sys.exit(main())
