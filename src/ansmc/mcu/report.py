"""The cost report of an ``ansmc mcu`` run, in Markdown: the target matrix and its details."""

from __future__ import annotations

import math

from ansmc.mcu.run import Build, McuResult
from ansmc.mcu.targets import FLOAT_TOLERANCE, LOOP_HZ, OTHER_LIBM_TOLERANCE

__all__ = ["report_markdown"]

_BLOCKS = (("fk_step", "one Newton FK step"), ("reference", "reference θd, θ̇d, θ̈d (eq. 30)"),
           ("mass_matrix", "M(X)"), ("coriolis_matrix", "C(X, θ̇a)"),
           ("mass_and_coriolis", "M(X) and C(X, θ̇a), one checked call"), ("smc_step", "law: smc"),
           ("ansmc_pid_step", "law: ansmc_pid"), ("ansmc_itsm_step", "law: ansmc_itsm"),
           ("fk_6_newton", "generated `fk` (6 Newton steps; cold start alternative)"),
           ("math_sin", "sin / sinf"), ("math_cos", "cos / cosf"), ("math_atan", "atan / atanf"),
           ("math_exp", "exp / expf"), ("math_log", "log / logf"),
           ("math_sqrt", "sqrt / sqrtf, library call (float code inlines the FPU's square root)"))


def _kib(n: float) -> str:
    return f"{n / 1024:.1f} KiB"


def _agreement(b: Build) -> str:
    return "bit-identical" if b.bit_identical else f"{b.max_rel_err_vs_host:.1e} rel"


def _blocks_table(r: McuResult, ctrl: str, real: str) -> list[str]:
    builds = []
    for t in r.targets:
        try:
            builds.append(r.build(ctrl, real, t.name))
        except KeyError:
            continue
    if not builds:
        return []
    lines = [f"| block ({real}) | " + " | ".join(b.target for b in builds) + " |",
             "|---|" + "---|" * len(builds)]
    for key, label in _BLOCKS:
        if any(key in b.blocks for b in builds):
            lines.append(f"| {label} | " + " | ".join(f"{b.blocks.get(key, math.nan):,.0f}" for b in builds) + " |")
    return lines + [""]


def report_markdown(result: McuResult) -> str:
    """The cost report: the matrix (target × controller × precision), the targets, acceptance,
    building blocks, flash by origin, notes with the toolchain and QEMU versions.

    Examples
    --------
    A result built by hand (:func:`~ansmc.mcu.run` measures one):

    >>> import dataclasses
    >>> from ansmc.mcu import Build
    >>> zero = {f.name: 0 for f in dataclasses.fields(Build)}
    >>> build = Build(**{**zero, "target": "m4f", "controller": "ansmc_itsm", "precision": "float", "libm": "newlib",
    ...                  "max_rel_err_vs_host": 3e-7, "rms_rel_err_vs_host": 1e-8, "bit_identical": False,
    ...                  "instructions_per_step_max": 4800, "flash_bytes": 20000, "ram_bytes": 3000,
    ...                  "rms_error": (1e-6, 2e-6, 3e-6), "blocks": {}, "flash_by_origin": {},
    ...                  "stack_path": [], "stack_uncounted": []})
    >>> from ansmc.mcu import McuResult
    >>> result = McuResult(steps=2000, fk_steps=1, robot="table_i", builds=[build], toolchain={}, elapsed_s=12.0)
    >>> from ansmc.mcu import report_markdown
    >>> report_markdown(result).splitlines()[0]
    '# The control loop on emulated microcontrollers (`ansmc mcu`)'
    """
    r = result
    lines = [
        "# The control loop on emulated microcontrollers (`ansmc mcu`)",
        "",
        f"Robot `{r.robot}`, the paper's scenario, first {r.steps * 1e-3:g} s ({r.steps} samples at "
        f"{LOOP_HZ:g} Hz, sampled: torque held over h), closed through the firmware's reference and the "
        f"generated controller component (input checks, {r.fk_steps} warm-started Newton FK step per sample, "
        "the kernel: 0.9 M and 0.9 C, the law, the pose margins; output checks, saturation) and "
        "the true plant (ode5, friction, disturbance; double) in C, on each target under QEMU "
        "(`-icount shift=0`) and on the host, from the same C. Instructions per step: the component's "
        "step (the reference is the caller's: a building block below), counted by SysTick on a "
        "Cortex-M (converted by the machine's SysTick clock: 40 instructions a tick at 25 MHz, 50 at 20, "
        "31.25 at 32, 62.5 at 16), `minstret` on RISC-V (exact). The share of the 1 kHz loop is "
        "instructions × CPI / clock at the typical part's clock and an assumed CPI (QEMU has no cycle "
        "model; table of targets below): an estimate, the instructions are the measurement.",
        "",
        "| target | controller | precision | instructions / step (mean, max) | share of 1 kHz | flash | "
        "RAM: static + stack | stack: -fstack-usage / painted | target vs host | RMS e (rad) | vs ansmc.sim |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for b in r.builds:
        rms = ", ".join(f"{v:.2e}" for v in b.rms_error)
        lines.append(
            f"| {b.target} | {b.controller} | {b.precision} | {b.instructions_per_step:,.0f}, "
            f"{b.instructions_per_step_max:,} | {100 * b.loop_share:.1f} % | {b.flash_bytes:,} B "
            f"({_kib(b.flash_bytes)}) | {b.static_ram_bytes:,} + {max(b.stack_bytes, b.stack_bytes_measured):,} = "
            f"{b.ram_bytes:,} B | {b.stack_bytes:,} / {b.stack_bytes_measured:,} B | {_agreement(b)} | {rms} "
            f"| {b.max_rel_err_vs_sim:.1e} |")
    lines += ["", "## Targets", "",
              "| target | core | QEMU machine | architecture, FPU | typical part (clock for the share) | CPI assumed |",
              "|---|---|---|---|---|---|"]
    for t in r.targets:
        lines.append(f"| {t.name} | {t.core} | `{t.machine}` | {t.isa} | {t.part} | {t.cycles_per_instruction:g} |")
    lines += ["", "## Acceptance", ""]
    names = {"instructions_per_step": "instructions per step (max)", "flash_bytes": "flash",
             "ram_bytes": "RAM (static + stack)"}
    for key, (value, limit, ok) in r.acceptance().items():
        build, figure = key.split(": ")
        lines.append(f"- {build}, {names[figure]}: {value:,.0f} ≤ {limit:,} — {'PASS' if ok else 'FAIL'}")
    lines.append(f"- target and host agree (with the host's libm: double bit for bit, float ≤ {FLOAT_TOLERANCE:g}; "
                 f"with picolibc: float ≤ {OTHER_LIBM_TOLERANCE['float']:g}, double ≤ "
                 f"{OTHER_LIBM_TOLERANCE['double']:g}): "
                 f"{'PASS' if all(b.agrees for b in r.builds) else 'FAIL'}; stand-alone images ran: "
                 f"{'PASS' if all(b.firmware_status == 0 for b in r.builds) else 'FAIL'}")
    lines += ["", "## Building blocks of `ansmc_itsm` (instructions per call)", ""]
    for real in ("float", "double"):
        lines += _blocks_table(r, "ansmc_itsm", real)
    first = next((b for b in r.builds if b.target == "m4f" and b.controller == "ansmc_itsm"), r.builds[0])
    maps = [b for b in r.builds if b.target == first.target and b.controller == first.controller]
    lines += [f"## Flash of the stand-alone `{first.controller}` image on {first.target} by origin (bytes)", "",
              "| origin | " + " | ".join(b.precision for b in maps) + " |", "|---|" + "---|" * len(maps)]
    for origin in dict.fromkeys(o for b in maps for o in b.flash_by_origin):
        lines.append(f"| {origin} | " + " | ".join(f"{b.flash_by_origin.get(origin, 0):,}" for b in maps) + " |")
    uncounted = sorted({f for b in r.builds for f in b.stack_uncounted})
    lines += [
        "", "## Notes", "",
        f"- FK: warm start from the previous sample, {r.fk_steps} Newton step(s). Pose error against the "
        f"plant ({first.target}, {first.controller} {first.precision}): max {first.fk_max_error:.1e} m, residual "
        f"max {first.fk_max_residual:.1e} rad; the cold start converges to a correction of "
        f"{first.fk_init_correction:.1e} m. The stack's deepest chain: {' → '.join(first.stack_path)}.",
        f"- Stack: not counted by -fstack-usage (no data: assembly, builtins, picolibc): {', '.join(uncounted) or 'none'}; "
        "the painted figure includes them.",
        "- RAM: `.data` + `.bss` of the stand-alone image plus the step's stack; an interrupt adds its "
        "exception frame (on a Cortex-M 104 B with the FPU context).",
        "- libm: newlib 3.3.0's fdlibm routines compiled from source for the host and every Cortex-M "
        "(the same C with the same flags, hence bit-identical results); picolibc's prebuilt libm on RISC-V "
        "(the \"target vs host\" column says how it agrees with the host's newlib).",
        "- \"vs ansmc.sim\": the target's torques against `ansmc.sim.simulate(mode='sampled')` (Python, "
        "double, the plant's exact pose instead of the FK estimate), relative to each joint's range.",
        "- Toolchain: " + "; ".join(f"{v}" for v in r.toolchain.values()) +
        f". Builds, runs and comparison took {r.elapsed_s:.0f} s.",
    ]
    return "\n".join(lines) + "\n"
