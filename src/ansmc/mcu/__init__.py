"""The microcontroller targets: the firmware control loop on emulated cores, against the host.

``firmware/`` holds a fixed-rate control loop written as firmware is written (static
buffers, no heap, ``ansmc_ctrl_step()`` called from the user's timer interrupt) and a
bare-metal test harness that runs the paper's plant in C. This package, by concern:

- :mod:`~ansmc.mcu.targets`: the targets (Cortex-M0, M3, M4F, M7, M33, M55 and RV32IMAFC
  under QEMU), controllers, precisions, the tools and their Debian packages;
- :mod:`~ansmc.mcu.sources`: the C rendered into ``firmware/gen/`` (reference, plant,
  scenario constants);
- :mod:`~ansmc.mcu.files`: where the sources are (a checkout or package data) and the
  folder a build runs in;
- :mod:`~ansmc.mcu.build`: ``make`` per target, image sizes;
- :mod:`~ansmc.mcu.logs`: parsing the harness' logs, ``size``, link maps, call graphs;
- :mod:`~ansmc.mcu.run`: build, run and compare target and host (:func:`run`);
- :mod:`~ansmc.mcu.report`: the Markdown matrix (:func:`report_markdown`);
- :mod:`~ansmc.mcu.cli`: ``ansmc mcu`` (:func:`register_cli`).

The host build links newlib's own libm compiled from Debian's ``newlib-source``, as every
Cortex-M build does: with glibc's libm every transcendental function differs from newlib's
in the last bits, and the double build could not agree bit for bit.

>>> from ansmc.mcu import DEFAULT_TARGET, TARGETS
>>> sorted(TARGETS) == sorted(["m0", "m3", "m4f", "m7", "m33", "m55", "rv32imafc"]), DEFAULT_TARGET
(True, 'm4f')
>>> TARGETS["m4f"].core, TARGETS["m4f"].machine
('Cortex-M4F', 'mps2-an386')
"""

from ansmc.mcu.cli import main, register_cli
from ansmc.mcu.files import firmware_dir, work_folder
from ansmc.mcu.logs import Run, parse_log, parse_map, parse_size, parse_stack
from ansmc.mcu.report import report_markdown
from ansmc.mcu.run import LIMITS, PAPER_LIMITS, Build, McuResult, run
from ansmc.mcu.sources import render_firmware_sources, write_firmware_sources
from ansmc.mcu.targets import (DEFAULT_TARGET, FLOAT_TOLERANCE, LOOP_HZ, OTHER_LIBM_TOLERANCE,
                               PRECISIONS, TARGETS,
                               MissingToolError, Target, missing_packages, missing_tools, require_tools,
                               resolve_targets)

__all__ = [
    "PRECISIONS", "TARGETS", "DEFAULT_TARGET", "LOOP_HZ", "LIMITS", "PAPER_LIMITS", "FLOAT_TOLERANCE", "OTHER_LIBM_TOLERANCE",
    "MissingToolError", "Target", "Build", "Run", "McuResult", "firmware_dir", "work_folder",
    "render_firmware_sources", "write_firmware_sources", "missing_tools", "missing_packages", "require_tools",
    "resolve_targets", "parse_log", "parse_size", "parse_map", "parse_stack", "run", "report_markdown",
    "register_cli", "main",
]
