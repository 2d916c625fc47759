"""Build, run and compare: every target, controller and precision, the target against the host."""

from __future__ import annotations

import dataclasses
import hashlib
import math
import os
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ansmc.controllers import names
from ansmc.export import generate
from ansmc.geometry import Geometry
from ansmc.mcu.build import image_size, make
from ansmc.mcu.files import firmware_dir, work_folder
from ansmc.mcu.logs import parse_log, parse_map, parse_stack
from ansmc.mcu.sources import write_firmware_sources
from ansmc.mcu.targets import (FLOAT_TOLERANCE, OTHER_LIBM_TOLERANCE, PRECISIONS, TARGETS, Target,
                               require_tools, resolve_targets, tool_version)
from ansmc.sim.closed_loop import simulate
from ansmc.sim.scenario import Scenario

__all__ = ["LIMITS", "PAPER_LIMITS", "Build", "McuResult", "run"]

#: Acceptance limits of any robot: (target, controller, precision) -> figure -> limit. The
#: float ansmc_itsm loop must fit an M4F's 1 kHz loop; the double one must run on an M7 in a
#: share of the loop comparable to float on the M4F.
LIMITS: dict[tuple[str, str, str], dict[str, int]] = {
    ("m4f", "ansmc_itsm", "float"): {"instructions_per_step": 10_000, "flash_bytes": 32 * 1024,
                                     "ram_bytes": 4 * 1024},
    ("m7", "ansmc_itsm", "double"): {"instructions_per_step": 7_000},
}

#: The paper's robot (``table_i``) is held to the tighter figures of issue 16: the float
#: ansmc_itsm component step, all input checks included, within 5,000 instructions and 24 KiB
#: of flash on an M4F. Another robot's model costs what its geometry does (larger.toml: 5,040).
PAPER_LIMITS: dict[tuple[str, str, str], dict[str, int]] = {
    **LIMITS,
    ("m4f", "ansmc_itsm", "float"): {"instructions_per_step": 5_000, "flash_bytes": 24 * 1024,
                                     "ram_bytes": 4 * 1024},
}


@dataclass(frozen=True)
class Build:
    """The measured figures of one controller in one precision on one target.

    Attributes
    ----------
    target, controller, precision : str
    libm : str
        The target's libm (:attr:`Target.libm`).
    instructions_per_step : float
        Mean over the run of one step of the controller component (input checks, FK, the
        kernel: model, law, pose margins; output checks, saturation; the reference is not
        counted): SysTick
        under QEMU -icount shift=0 on a Cortex-M (resolution 31 to 63 instructions by
        machine), ``minstret`` on RISC-V (exact).
    instructions_per_step_max : int
    loop_share : float
        Share of a 1 kHz loop on the target's typical part at the mean
        (:meth:`Target.loop_share`).
    flash_bytes : int
        text + data of the stand-alone firmware image (``firmware_main.c``).
    static_ram_bytes : int
        data + bss of that image.
    stack_bytes : int
        Worst case of ``ansmc_ctrl_step()`` from ``-fstack-usage`` over its call graph.
    stack_bytes_measured : int
        Deepest stack of a step seen on the target (painted), library code included.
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

    Examples
    --------
    A float build on the M4F that differs from the host by 3e-7 (built here by hand; :func:`run`
    measures them):

    >>> import dataclasses
    >>> from ansmc.mcu import Build
    >>> zero = {f.name: 0 for f in dataclasses.fields(Build)}
    >>> build = Build(**{**zero, "target": "m4f", "controller": "ansmc_itsm", "precision": "float", "libm": "newlib",
    ...                  "max_rel_err_vs_host": 3e-7, "rms_rel_err_vs_host": 1e-8, "bit_identical": False,
    ...                  "instructions_per_step_max": 4800, "flash_bytes": 20000, "ram_bytes": 3000,
    ...                  "rms_error": (1e-6, 2e-6, 3e-6), "blocks": {}, "flash_by_origin": {}})
    >>> build.tolerance, build.agrees, build.ok
    (1e-05, True, True)
    """

    target: str
    controller: str
    precision: str
    libm: str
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
    def tolerance(self) -> float:
        """The agreement required (relative): 0 (bit for bit) in double and :data:`FLOAT_TOLERANCE`
        in float with the host's libm, :data:`OTHER_LIBM_TOLERANCE` with another.

        Examples
        --------
        >>> import dataclasses
        >>> from ansmc.mcu import Build
        >>> zero = {f.name: 0 for f in dataclasses.fields(Build)}
        >>> build = Build(**{**zero, "target": "m4f", "controller": "ansmc_itsm", "precision": "float", "libm": "newlib",
        ...                  "max_rel_err_vs_host": 3e-7, "rms_rel_err_vs_host": 1e-8, "bit_identical": False,
        ...                  "instructions_per_step_max": 4800, "flash_bytes": 20000, "ram_bytes": 3000,
        ...                  "rms_error": (1e-6, 2e-6, 3e-6), "blocks": {}, "flash_by_origin": {}})
        >>> build.tolerance, dataclasses.replace(build, precision="double").tolerance
        (1e-05, 0.0)
        >>> dataclasses.replace(build, libm="picolibc").tolerance
        0.001
        """
        if self.libm != "newlib":
            return OTHER_LIBM_TOLERANCE[self.precision]
        return 0.0 if self.precision == "double" else FLOAT_TOLERANCE

    @property
    def agrees(self) -> bool:
        """Target and host agree as required (:attr:`tolerance`).

        Examples
        --------
        >>> import dataclasses
        >>> from ansmc.mcu import Build
        >>> zero = {f.name: 0 for f in dataclasses.fields(Build)}
        >>> build = Build(**{**zero, "target": "m4f", "controller": "ansmc_itsm", "precision": "float", "libm": "newlib",
        ...                  "max_rel_err_vs_host": 3e-7, "rms_rel_err_vs_host": 1e-8, "bit_identical": False,
        ...                  "instructions_per_step_max": 4800, "flash_bytes": 20000, "ram_bytes": 3000,
        ...                  "rms_error": (1e-6, 2e-6, 3e-6), "blocks": {}, "flash_by_origin": {}})
        >>> build.agrees, dataclasses.replace(build, max_rel_err_vs_host=1e-3).agrees
        (True, False)
        >>> dataclasses.replace(build, precision="double").agrees        # double must agree bit for bit
        False
        """
        if self.tolerance == 0.0:
            return self.bit_identical
        return self.max_rel_err_vs_host <= self.tolerance and self.rms_rel_err_vs_host <= self.tolerance

    @property
    def ok(self) -> bool:
        """Agrees with the host, and the harness, the host and the stand-alone image ran without a fault.

        Examples
        --------
        >>> import dataclasses
        >>> from ansmc.mcu import Build
        >>> zero = {f.name: 0 for f in dataclasses.fields(Build)}
        >>> build = Build(**{**zero, "target": "m4f", "controller": "ansmc_itsm", "precision": "float", "libm": "newlib",
        ...                  "max_rel_err_vs_host": 3e-7, "rms_rel_err_vs_host": 1e-8, "bit_identical": False,
        ...                  "instructions_per_step_max": 4800, "flash_bytes": 20000, "ram_bytes": 3000,
        ...                  "rms_error": (1e-6, 2e-6, 3e-6), "blocks": {}, "flash_by_origin": {}})
        >>> build.ok, dataclasses.replace(build, firmware_status=1).ok
        (True, False)
        """
        return self.agrees and self.firmware_status == 0 and self.host_status == 0 and self.target_status == 0

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready.

        Examples
        --------
        >>> import dataclasses
        >>> from ansmc.mcu import Build
        >>> zero = {f.name: 0 for f in dataclasses.fields(Build)}
        >>> build = Build(**{**zero, "target": "m4f", "controller": "ansmc_itsm", "precision": "float", "libm": "newlib",
        ...                  "max_rel_err_vs_host": 3e-7, "rms_rel_err_vs_host": 1e-8, "bit_identical": False,
        ...                  "instructions_per_step_max": 4800, "flash_bytes": 20000, "ram_bytes": 3000,
        ...                  "rms_error": (1e-6, 2e-6, 3e-6), "blocks": {}, "flash_by_origin": {}})
        >>> d = build.as_dict()
        >>> d["target"], d["agrees"], d["tolerance"], d["rms_error"]
        ('m4f', True, 1e-05, [1e-06, 2e-06, 3e-06])
        """
        d = dataclasses.asdict(self)
        d["rms_error"] = list(self.rms_error)
        d["agrees"], d["tolerance"] = self.agrees, self.tolerance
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
    robot : str
        The geometry's name.
    builds : list of Build
    toolchain : dict
        Versions of the compilers and QEMU.
    elapsed_s : float
        Wall time of the builds, runs and comparison.

    Examples
    --------
    >>> import dataclasses
    >>> from ansmc.mcu import Build
    >>> zero = {f.name: 0 for f in dataclasses.fields(Build)}
    >>> build = Build(**{**zero, "target": "m4f", "controller": "ansmc_itsm", "precision": "float", "libm": "newlib",
    ...                  "max_rel_err_vs_host": 3e-7, "rms_rel_err_vs_host": 1e-8, "bit_identical": False,
    ...                  "instructions_per_step_max": 4800, "flash_bytes": 20000, "ram_bytes": 3000,
    ...                  "rms_error": (1e-6, 2e-6, 3e-6), "blocks": {}, "flash_by_origin": {}})
    >>> from ansmc.mcu import McuResult
    >>> result = McuResult(steps=2000, fk_steps=1, robot="table_i", builds=[build], toolchain={}, elapsed_s=12.0)
    >>> [t.name for t in result.targets], result.passed
    (['m4f'], True)
    """

    steps: int
    fk_steps: int
    robot: str
    builds: list[Build]
    toolchain: dict[str, str]
    elapsed_s: float

    @property
    def targets(self) -> list[Target]:
        """The targets measured, in order.

        Examples
        --------
        >>> import dataclasses
        >>> from ansmc.mcu import Build
        >>> zero = {f.name: 0 for f in dataclasses.fields(Build)}
        >>> build = Build(**{**zero, "target": "m4f", "controller": "ansmc_itsm", "precision": "float", "libm": "newlib",
        ...                  "max_rel_err_vs_host": 3e-7, "rms_rel_err_vs_host": 1e-8, "bit_identical": False,
        ...                  "instructions_per_step_max": 4800, "flash_bytes": 20000, "ram_bytes": 3000,
        ...                  "rms_error": (1e-6, 2e-6, 3e-6), "blocks": {}, "flash_by_origin": {}})
        >>> from ansmc.mcu import McuResult
        >>> result = McuResult(steps=2000, fk_steps=1, robot="table_i", builds=[build], toolchain={}, elapsed_s=12.0)
        >>> result.targets[0].core
        'Cortex-M4F'
        """
        return [TARGETS[name] for name in dict.fromkeys(b.target for b in self.builds)]

    def build(self, controller: str, precision: str, target: str = "m4f") -> Build:
        """One build; KeyError if it was not measured.

        Examples
        --------
        >>> import dataclasses
        >>> from ansmc.mcu import Build
        >>> zero = {f.name: 0 for f in dataclasses.fields(Build)}
        >>> build = Build(**{**zero, "target": "m4f", "controller": "ansmc_itsm", "precision": "float", "libm": "newlib",
        ...                  "max_rel_err_vs_host": 3e-7, "rms_rel_err_vs_host": 1e-8, "bit_identical": False,
        ...                  "instructions_per_step_max": 4800, "flash_bytes": 20000, "ram_bytes": 3000,
        ...                  "rms_error": (1e-6, 2e-6, 3e-6), "blocks": {}, "flash_by_origin": {}})
        >>> from ansmc.mcu import McuResult
        >>> result = McuResult(steps=2000, fk_steps=1, robot="table_i", builds=[build], toolchain={}, elapsed_s=12.0)
        >>> result.build("ansmc_itsm", "float").flash_bytes
        20000
        >>> result.build("smc", "float")
        Traceback (most recent call last):
        ...
        KeyError: 'no build of smc float on m4f'
        """
        for b in self.builds:
            if (b.target, b.controller, b.precision) == (target, controller, precision):
                return b
        raise KeyError(f"no build of {controller} {precision} on {target}")

    def acceptance(self) -> dict[str, tuple[float, float, bool]]:
        """The limits of the builds measured (:data:`PAPER_LIMITS` for the paper's robot, else
        :data:`LIMITS`): ``"<target> <ctrl> <real>: <figure>"`` -> (value, limit, passed).

        Examples
        --------
        >>> import dataclasses
        >>> from ansmc.mcu import Build
        >>> zero = {f.name: 0 for f in dataclasses.fields(Build)}
        >>> build = Build(**{**zero, "target": "m4f", "controller": "ansmc_itsm", "precision": "float", "libm": "newlib",
        ...                  "max_rel_err_vs_host": 3e-7, "rms_rel_err_vs_host": 1e-8, "bit_identical": False,
        ...                  "instructions_per_step_max": 4800, "flash_bytes": 20000, "ram_bytes": 3000,
        ...                  "rms_error": (1e-6, 2e-6, 3e-6), "blocks": {}, "flash_by_origin": {}})
        >>> from ansmc.mcu import McuResult
        >>> result = McuResult(steps=2000, fk_steps=1, robot="table_i", builds=[build], toolchain={}, elapsed_s=12.0)
        >>> result.acceptance()
        {'m4f ansmc_itsm float: instructions_per_step': (4800, 5000, True), 'm4f ansmc_itsm float: flash_bytes': (20000, 24576, True), 'm4f ansmc_itsm float: ram_bytes': (3000, 4096, True)}
        """
        out = {}
        for (target, ctrl, real), limits in (PAPER_LIMITS if self.robot == "table_i" else LIMITS).items():
            try:
                b = self.build(ctrl, real, target)
            except KeyError:
                continue
            values = {"instructions_per_step": b.instructions_per_step_max, "flash_bytes": b.flash_bytes,
                      "ram_bytes": b.ram_bytes}
            for key, lim in limits.items():
                out[f"{target} {ctrl} {real}: {key}"] = (values[key], lim, values[key] <= lim)
        return out

    @property
    def passed(self) -> bool:
        """Every comparison agrees, every image ran, the limits hold.

        Examples
        --------
        >>> import dataclasses
        >>> from ansmc.mcu import Build
        >>> zero = {f.name: 0 for f in dataclasses.fields(Build)}
        >>> build = Build(**{**zero, "target": "m4f", "controller": "ansmc_itsm", "precision": "float", "libm": "newlib",
        ...                  "max_rel_err_vs_host": 3e-7, "rms_rel_err_vs_host": 1e-8, "bit_identical": False,
        ...                  "instructions_per_step_max": 4800, "flash_bytes": 20000, "ram_bytes": 3000,
        ...                  "rms_error": (1e-6, 2e-6, 3e-6), "blocks": {}, "flash_by_origin": {}})
        >>> from ansmc.mcu import McuResult
        >>> result = McuResult(steps=2000, fk_steps=1, robot="table_i", builds=[build], toolchain={}, elapsed_s=12.0)
        >>> result.passed, dataclasses.replace(result, builds=[dataclasses.replace(build, flash_bytes=30000)]).passed
        (True, False)
        """
        return all(b.ok for b in self.builds) and all(p for _, _, p in self.acceptance().values())

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready: ``builds`` nested by target, controller, then precision.

        Examples
        --------
        >>> import dataclasses
        >>> from ansmc.mcu import Build
        >>> zero = {f.name: 0 for f in dataclasses.fields(Build)}
        >>> build = Build(**{**zero, "target": "m4f", "controller": "ansmc_itsm", "precision": "float", "libm": "newlib",
        ...                  "max_rel_err_vs_host": 3e-7, "rms_rel_err_vs_host": 1e-8, "bit_identical": False,
        ...                  "instructions_per_step_max": 4800, "flash_bytes": 20000, "ram_bytes": 3000,
        ...                  "rms_error": (1e-6, 2e-6, 3e-6), "blocks": {}, "flash_by_origin": {}})
        >>> from ansmc.mcu import McuResult
        >>> result = McuResult(steps=2000, fk_steps=1, robot="table_i", builds=[build], toolchain={}, elapsed_s=12.0)
        >>> d = result.as_dict()
        >>> sorted(d), list(d["builds"]["m4f"]["ansmc_itsm"]), d["duration_s"]
        (['acceptance', 'builds', 'duration_s', 'elapsed_s', 'fk_steps', 'passed', 'robot', 'steps', 'targets', 'toolchain'], ['float'], 2.0)
        """
        nested: dict[str, dict[str, dict[str, Any]]] = {}
        for b in self.builds:
            nested.setdefault(b.target, {}).setdefault(b.controller, {})[b.precision] = b.as_dict()
        return {
            "steps": self.steps, "duration_s": self.steps * 1e-3, "fk_steps": self.fk_steps, "robot": self.robot,
            "targets": {t.name: dataclasses.asdict(t) for t in self.targets},
            "toolchain": self.toolchain, "builds": nested,
            "acceptance": {k: {"value": v, "limit": lim, "passed": ok}
                           for k, (v, lim, ok) in self.acceptance().items()},
            "passed": self.passed, "elapsed_s": round(self.elapsed_s, 1),
        }


#: The Cortex-M links wrap libgcc's double add and subtract (``firmware/port/cortex-m/dadd_fix.c``).
_WRAPPED = {f"__aeabi_{op}": f"__wrap___aeabi_{op}" for op in ("dadd", "dsub", "drsub")}


def _rel_err(a: np.ndarray, ref: np.ndarray) -> float:
    if a.shape != ref.shape:
        return math.inf
    scale = np.maximum(np.abs(ref).max(axis=0), np.finfo(float).tiny)
    return float((np.abs(a - ref).max(axis=0) / scale).max()) if a.size else 0.0


def _simulated_torques(geom: Geometry, controllers: Sequence[str], steps: int,
                       trajectory: Any = None, gains: Mapping[str, Any] | None = None) -> dict[str, np.ndarray]:
    extra = {} if trajectory is None else {"trajectory": trajectory}
    return {c: simulate(geom, Scenario(controller=c, mode="sampled", duration=steps * 1e-3, gains=(gains or {}).get(c),
                                       **extra)).signals["tau"][:steps]
            for c in controllers}


def _measure(build: Path, target: Target, ctrl: str, real: str, simulated: np.ndarray) -> Build:
    t = target.name
    stem = f"{ctrl}_{real}"
    host = parse_log((build / "host" / f"{stem}.log").read_text())
    log = parse_log((build / t / f"{stem}.log").read_text())
    elf = build / t / f"{stem}_fw.elf"
    size = image_size(target, elf)
    ci_files = [build / t / real / ctrl / "ansmc_ctrl.ci", build / t / real / "ansmc_model.ci",
                build / t / real / "ansmc_reference.ci", build / t / real / f"ansmc_{ctrl}.ci",
                build / t / real / f"ansmc_ctrl_{ctrl}.ci",
                *sorted((build / t / "newlib").glob("*.ci")), *sorted((build / t).glob("dadd_fix.ci"))]
    stack, path, uncounted = parse_stack([p.read_text() for p in ci_files], aliases=_WRAPPED if target.is_arm else None)
    instr = log.instructions()
    mean = float(instr.mean()) if instr.size else math.nan
    static_ram = size["data"] + size["bss"]
    return Build(
        target=t, controller=ctrl, precision=real, libm=target.libm, instructions_per_step=mean,
        instructions_per_step_max=int(instr.max()) if instr.size else 0, loop_share=target.loop_share(mean),
        flash_bytes=size["text"] + size["data"], static_ram_bytes=static_ram, stack_bytes=stack,
        stack_bytes_measured=log.stack_bytes, ram_bytes=static_ram + max(stack, log.stack_bytes),
        max_rel_err_vs_host=_rel_err(log.tau, host.tau), bit_identical=log.raw == host.raw,
        rms_rel_err_vs_host=float(np.abs(log.rms / host.rms - 1.0).max()),
        rms_error=tuple(float(v) for v in log.rms),  # type: ignore[arg-type]
        max_rel_err_vs_sim=_rel_err(log.tau, simulated[:len(log.tau)]),
        fk_max_error=log.fk_max_error, fk_max_residual=log.fk_max_residual, fk_init_correction=log.init_correction,
        blocks=log.block_instructions(), flash_by_origin=parse_map(elf.with_suffix(".map").read_text()),
        stack_path=path, stack_uncounted=uncounted,
        firmware_status=int((build / t / f"{stem}_fw.status").read_text().strip() or -1),
        host_status=host.status, target_status=log.status)


def run(targets: Sequence[str | Target] | None = None, controllers: Sequence[str] | None = None,
        precisions: Sequence[str] | None = None, steps: int = 2000, fk_steps: int = 1, jobs: int | None = None,
        write_sources: bool = True, work: str | Path | None = None, geometry: Geometry | None = None,
        generated: str | Path | None = None, trajectory: Any = None,
        gains: Mapping[str, Any] | None = None) -> McuResult:
    """Build, run and compare controllers and precisions on targets and on the host.

    Parameters
    ----------
    targets : sequence of str, optional
        Target names or QEMU machines (:data:`~ansmc.mcu.targets.TARGETS`), ``"all"``;
        default the M4F.
    controllers, precisions : sequence of str, optional
        Default all (every registered controller, :data:`PRECISIONS`).
    steps : int
        Samples per harness run, h = 1 ms (default 2000: 2 s of the scenario).
    fk_steps : int
        Newton FK steps per sample.
    jobs : int, optional
        Parallel make jobs (default: the CPU count).
    write_sources : bool
        Render ``gen/`` first (unchanged files are not touched).
    work : str or Path, optional
        The folder to build in (:func:`~ansmc.mcu.files.work_folder`); default the firmware
        folder for the paper's robot in a writable checkout, else ``~/.cache/ansmc/mcu/<robot>``.
    geometry : Geometry, optional
        The robot (default the paper's Table I). Its C is generated into the work folder
        unless ``generated`` holds it.
    generated : str or Path, optional
        The robot's generated C: a folder with ``float/`` and ``double/`` (``ansmc codegen``'s
        ``generated/<name>``).
    trajectory : Circle or FourierTrajectory, optional
        The reference (a trajectory file of ``ansmc identify --design``); default the paper's circle.
    gains : Mapping[str, object], optional
        Controller name -> gains compiled into the generated C and the firmware's xc(0) (the
        robot file's ``[gains.<controller>]`` tables); the host simulation uses the same.

    Returns
    -------
    McuResult

    Raises
    ------
    ValueError
        An unknown target, controller or precision, or a bad step count.
    MissingToolError
        If a cross compiler, QEMU or the newlib sources are not installed.
    RuntimeError
        If a build or a run fails.

    Examples
    --------
    It cross-compiles and runs under QEMU (minutes; ``ansmc mcu`` on the command line)::

        result = run(["m4f"], ["ansmc_itsm"], ["float"])
        result.passed, result.build("ansmc_itsm", "float").instructions_per_step

    Its arguments are checked before anything is built:

    >>> from ansmc.mcu import run
    >>> run(["m4f"], controllers=["itsm"])
    Traceback (most recent call last):
    ...
    ValueError: unknown controller itsm: one of smc, ...
    >>> run(["m4f"], precisions=["half"])
    Traceback (most recent call last):
    ...
    ValueError: unknown precision half: one of float, double
    """
    if steps < 1 or fk_steps < 1:
        raise ValueError(f"steps and fk_steps must be positive, got {steps}, {fk_steps}")
    chosen = resolve_targets(targets)
    ctrls = list(names() if controllers is None else controllers)
    reals = list(PRECISIONS if precisions is None else precisions)
    for name, values, known in (("controller", ctrls, names()), ("precision", reals, PRECISIONS)):
        bad = [v for v in values if v not in known]
        if bad or not values:
            raise ValueError(f"unknown {name} {', '.join(bad) or '(none)'}: one of {', '.join(known)}")
    require_tools(chosen)
    start = time.perf_counter()
    geom = Geometry.table_i() if geometry is None else geometry
    paper = geometry is None and generated is None and trajectory is None and not gains
    robot = f"{geom.name}-{geom.content_hash[:12]}" + "".join(
        f"-{hashlib.sha256(repr(x).encode()).hexdigest()[:8]}" for x in (trajectory, sorted((gains or {}).items()))
        if x)
    folder = work_folder(work, in_place=paper, robot=robot)
    gen_c: Path | None = None if generated is None else Path(generated)
    if gen_c is None and (not paper or folder != firmware_dir()):
        for real in reals:
            generate(geom, folder / "generated", real, gains=gains)
        gen_c = folder / "generated" / geom.name
    if write_sources or folder != firmware_dir():
        write_firmware_sources(folder, geom, trajectory, gains)
    n_jobs = jobs or os.cpu_count() or 1
    variables = [f"CTRLS={' '.join(ctrls)}", f"REALS={' '.join(reals)}"]
    for target in chosen:
        make(folder, target, ["all", "run", *variables], steps, fk_steps, n_jobs, gen_c)
    simulated = _simulated_torques(geom, ctrls, steps, trajectory, gains)
    builds = [_measure(folder / "build", target, c, r, simulated[c]) for target in chosen for c in ctrls for r in reals]
    tools = ["cc", *dict.fromkeys(x for t in chosen for x in (t.compiler, t.qemu))]
    return McuResult(steps, fk_steps, geom.name, builds, {tool: tool_version(tool) for tool in tools},
                     time.perf_counter() - start)
