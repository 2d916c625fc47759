"""The targets the firmware is measured on, the controllers and precisions, and the tools.

A :class:`Target` names a core, the QEMU machine that emulates it, and a typical part's
clock for the share of a 1 kHz loop. How to build for it (compiler flags, linker script,
startup code, the QEMU command line) lives in ``firmware/port/<name>/target.mk``: the
Makefile is the one place the build is stated, this table only describes it.
"""

from __future__ import annotations

import shutil
import subprocess
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from ansmc.errors import MissingToolError

__all__ = [
    "PRECISIONS", "LOOP_HZ", "FLOAT_TOLERANCE", "OTHER_LIBM_TOLERANCE", "NEWLIB_SOURCE", "Target", "TARGETS",
    "DEFAULT_TARGET", "MissingToolError", "resolve_targets", "missing_tools", "missing_packages",
    "require_tools", "tool_version",
]

#: The precisions the firmware is built in (for every listed controller, ansmc.controllers.names()).
PRECISIONS: tuple[str, ...] = ("float", "double")
#: The control loop's rate, Hz.
LOOP_HZ = 1000.0
#: Agreement required between target and host where they are not bit-identical (relative to
#: each joint's torque range): a float build with the host's libm (newlib from source).
FLOAT_TOLERANCE = 1e-5
#: The same for a target with another libm (picolibc on RISC-V), whose transcendental functions
#: may differ from newlib's in the last bit, which the closed loop amplifies over a run: float as
#: close as the float loop follows the exact-pose double simulation (the tests' bound), double 1e-9.
OTHER_LIBM_TOLERANCE = {"float": 1e-3, "double": 1e-9}
#: The newlib sources libm is compiled from for the host and the Cortex-M targets.
NEWLIB_SOURCE = Path("/usr/src/newlib/newlib-3.3.0.tar.xz")
_PICOLIBC_SPECS = Path("/usr/lib/picolibc/riscv64-unknown-elf/picolibc.specs")
_NEWLIB_ARM = Path("/usr/lib/arm-none-eabi/newlib")


@dataclass(frozen=True)
class Target:
    """One emulated microcontroller.

    Attributes
    ----------
    name : str
        ``firmware/port/<name>/``, ``make TARGET=<name>``, ``ansmc mcu --target <name>``.
    core : str
        The core, e.g. ``"Cortex-M4F"``.
    machine : str
        The QEMU machine (``-M``); also accepted as ``--target``.
    isa : str
        Architecture and floating-point unit.
    fpu : str
        ``"none"``, ``"single"`` or ``"double"``: what the hardware computes.
    compiler, size, qemu : str
        Executables.
    part : str
        A typical part with this core, and its clock.
    clock_hz : float
        That part's core clock, Hz.
    cycles_per_instruction : float
        The cost model's assumption for that part (QEMU has no cycle model).
    libm : str
        ``"newlib"`` (3.3.0 compiled from source with the host's flags: the host's libm) or
        ``"picolibc"`` (the toolchain's prebuilt one).

    Examples
    --------
    >>> from ansmc.mcu import TARGETS
    >>> m4f = TARGETS["m4f"]
    >>> m4f.core, m4f.fpu, m4f.qemu, m4f.part, m4f.libm
    ('Cortex-M4F', 'single', 'qemu-system-arm', 'STM32F407 at 168 MHz', 'newlib')
    """

    name: str
    core: str
    machine: str
    isa: str
    fpu: str
    compiler: str
    size: str
    qemu: str
    part: str
    clock_hz: float
    cycles_per_instruction: float
    libm: str = "newlib"

    @property
    def is_arm(self) -> bool:
        """A Cortex-M (arm-none-eabi toolchain, newlib).

        Examples
        --------
        >>> from ansmc.mcu import TARGETS
        >>> TARGETS["m7"].is_arm, TARGETS["rv32imafc"].is_arm
        (True, False)
        """
        return self.compiler.startswith("arm-")

    def loop_share(self, instructions: float) -> float:
        """Share of a :data:`LOOP_HZ` loop on :attr:`part` at ``instructions`` per step.

        Examples
        --------
        5,000 instructions at 1.25 cycles each, a thousand times a second on a 168 MHz STM32F407:

        >>> from ansmc.mcu import TARGETS
        >>> round(TARGETS["m4f"].loop_share(5000), 4)
        0.0372
        """
        return instructions * self.cycles_per_instruction * LOOP_HZ / self.clock_hz


_ARM = ("arm-none-eabi-gcc", "arm-none-eabi-size", "qemu-system-arm")
_RV = ("riscv64-unknown-elf-gcc", "riscv64-unknown-elf-size", "qemu-system-riscv32")

#: Every target, by name. Clocks and cycles per instruction are those of a typical part
#: (datasheet clocks; the CPI an assumption: wait states, FPU and load latencies, branch
#: penalties; the M7's dual issue below 1). The instructions are measured, the share is not.
TARGETS: dict[str, Target] = {t.name: t for t in (
    Target("m0", "Cortex-M0", "microbit", "ARMv6-M, no FPU (soft float and double)", "none", *_ARM,
           "STM32F030 at 48 MHz", 48e6, 1.4),
    Target("m3", "Cortex-M3", "mps2-an385", "ARMv7-M, no FPU (soft float and double)", "none", *_ARM,
           "STM32F103 at 72 MHz", 72e6, 1.3),
    Target("m4f", "Cortex-M4F", "mps2-an386", "ARMv7E-M, FPv4-SP (float in hardware, double soft)", "single",
           *_ARM, "STM32F407 at 168 MHz", 168e6, 1.25),
    Target("m7", "Cortex-M7", "mps2-an500", "ARMv7E-M, FPv5-D16 (float and double in hardware)", "double",
           *_ARM, "STM32F746 at 216 MHz", 216e6, 1.0),
    Target("m33", "Cortex-M33", "mps2-an505", "ARMv8-M Mainline, FPv5-SP-D16 (float in hardware, double soft), "
           "Secure state", "single", *_ARM, "STM32U575 at 160 MHz", 160e6, 1.25),
    Target("m55", "Cortex-M55", "mps3-an547", "ARMv8.1-M, MVE and FPv5 with double (float and double in "
           "hardware), Secure state", "double", *_ARM, "Alif Ensemble E3 (HP core) at 400 MHz", 400e6, 1.0),
    Target("rv32imafc", "RV32IMAFC", "virt", "RISC-V RV32IMAFC, ilp32f (float in hardware, double soft)",
           "single", *_RV, "WCH CH32V307 at 144 MHz", 144e6, 1.25, "picolibc"),
)}
#: ``ansmc mcu`` without ``--target``.
DEFAULT_TARGET = "m4f"

#: Executable or file -> the Debian package that provides it.
_PACKAGES = {
    "make": "make", "cc": "gcc",
    "arm-none-eabi-gcc": "gcc-arm-none-eabi", "arm-none-eabi-size": "binutils-arm-none-eabi",
    "arm-none-eabi-ar": "binutils-arm-none-eabi", "qemu-system-arm": "qemu-system-arm",
    str(_NEWLIB_ARM): "libnewlib-arm-none-eabi", str(NEWLIB_SOURCE): "newlib-source",
    "riscv64-unknown-elf-gcc": "gcc-riscv64-unknown-elf", "riscv64-unknown-elf-size": "binutils-riscv64-unknown-elf",
    "riscv64-unknown-elf-ar": "binutils-riscv64-unknown-elf", "qemu-system-riscv32": "qemu-system-misc",
    str(_PICOLIBC_SPECS): "picolibc-riscv64-unknown-elf",
}


def resolve_targets(names: Iterable[str | Target] | None) -> list[Target]:
    """Targets by name, QEMU machine or themselves; ``"all"`` is every target; None the default.

    Raises
    ------
    ValueError
        One line naming the unknown target and the known ones.

    Examples
    --------
    >>> from ansmc.mcu import resolve_targets
    >>> [t.name for t in resolve_targets(["m4f,mps2-an500"])], len(resolve_targets(["all"]))
    (['m4f', 'm7'], 7)
    >>> [t.name for t in resolve_targets(None)]
    ['m4f']
    >>> resolve_targets(["m5"])
    Traceback (most recent call last):
    ...
    ValueError: unknown target 'm5': one of m0, m3, m4f, m7, m33, m55, rv32imafc (or their QEMU machines microbit, mps2-an385, mps2-an386, mps2-an500, mps2-an505, mps3-an547, virt), or 'all'
    """
    out: list[Target] = []
    by_machine = {t.machine: t for t in TARGETS.values()}
    for name in [DEFAULT_TARGET] if names is None else names:
        if isinstance(name, Target):
            out += [name] if name not in out else []
            continue
        for part in name.split(","):
            key = part.strip().lower()
            found = list(TARGETS.values()) if key == "all" else [TARGETS.get(key) or by_machine.get(key)]
            if found == [None]:
                raise ValueError(f"unknown target {part!r}: one of {', '.join(TARGETS)} (or their QEMU machines "
                                 f"{', '.join(by_machine)}), or 'all'")
            out += [t for t in found if t is not None and t not in out]
    return out


def _needs(target: Target | None) -> list[str]:
    needs = ["make", "cc", str(NEWLIB_SOURCE)]
    if target is None:
        return needs
    needs += [target.compiler, target.size, target.qemu]
    needs += [str(_NEWLIB_ARM)] if target.is_arm else [str(_PICOLIBC_SPECS)]
    return needs


def missing_tools(targets: Sequence[Target] | None = None) -> list[str]:
    """What the builds for ``targets`` (default: the M4F) lack: executables and files.

    Returns
    -------
    list of str
        Empty when everything is installed.

    Examples
    --------
    >>> from ansmc.mcu import TARGETS, missing_tools
    >>> isinstance(missing_tools([TARGETS["m4f"]]), list)     # empty when everything is installed
    True
    """
    wanted = resolve_targets(None) if targets is None else list(targets)
    missing: list[str] = []
    for target in wanted or [None]:
        for item in _needs(target):
            absent = not Path(item).exists() if item.startswith("/") else shutil.which(item) is None
            if absent and item not in missing:
                missing.append(item)
    return missing


def missing_packages(targets: Sequence[Target] | None = None) -> list[str]:
    """The Debian packages that provide :func:`missing_tools`, for ``apt-get install``.

    Examples
    --------
    >>> from ansmc.mcu import TARGETS, missing_packages, missing_tools
    >>> packages = missing_packages([TARGETS["rv32imafc"]])
    >>> len(packages) <= len(missing_tools([TARGETS["rv32imafc"]]))     # empty when everything is installed
    True
    """
    return list(dict.fromkeys(_PACKAGES[item] for item in missing_tools(targets)))


def require_tools(targets: Sequence[Target]) -> None:
    """Raise :class:`MissingToolError` naming the missing tools and their Debian packages.

    Examples
    --------
    >>> from unittest import mock
    >>> from ansmc.mcu import TARGETS, require_tools
    >>> with mock.patch("shutil.which", return_value=None):
    ...     require_tools([TARGETS["m4f"]])
    Traceback (most recent call last):
    ...
    ansmc.errors.MissingToolError: missing make, cc, arm-none-eabi-gcc, ... (for m4f): apt-get install -y make gcc gcc-arm-none-eabi ...
    """
    missing = missing_tools(targets)
    if missing:
        raise MissingToolError(f"missing {', '.join(missing)} (for {', '.join(t.name for t in targets)}): "
                               f"apt-get install -y {' '.join(missing_packages(targets))}")


def tool_version(cmd: str) -> str:
    """First line of ``cmd --version`` ("?" when it prints nothing)."""
    out = subprocess.run([cmd, "--version"], capture_output=True, text=True, check=False).stdout
    return out.splitlines()[0].strip() if out else "?"
