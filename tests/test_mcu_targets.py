"""The firmware on every emulated target (QEMU) against the host build: a short run each, and
another robot than the paper's through the same firmware.

Per target, 200 samples (the scenario's first 0.2 s) of the ``ansmc_itsm`` loop in both
precisions (all three controllers on the M4F), built in the checkout's firmware/build; a
target whose toolchain, C library or QEMU is missing is skipped with the Debian packages to
install (CI installs them all: see .ci/run).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from ansmc import Geometry, mcu
from ansmc.mcu.build import make
from ansmc.controllers import names

STEPS = 200


@pytest.fixture(scope="module", params=list(mcu.TARGETS))
def result(request: pytest.FixtureRequest) -> mcu.McuResult:
    target = mcu.resolve_targets([request.param])
    missing = mcu.missing_packages(target)
    if missing:
        pytest.skip(f"{request.param}: apt-get install -y {' '.join(missing)}")
    controllers = names() if request.param == "m4f" else ("ansmc_itsm",)
    return mcu.run(target, controllers, steps=STEPS)


@pytest.mark.parametrize("name", list(mcu.TARGETS))
def test_counter_counts_instructions(name: str) -> None:
    """The port's counter against 100,000 iterations of a two-instruction loop: 200,000
    instructions, to the counter's resolution (the SysTick tick converted by the machine's
    clock on a Cortex-M, 31.25 to 62.5 instructions; minstret on RISC-V, the call's few)."""
    target = mcu.resolve_targets([name])
    missing = mcu.missing_packages(target)
    if missing:
        pytest.skip(f"{name}: apt-get install -y {' '.join(missing)}")
    make(mcu.firmware_dir(), target[0], [f"build/{name}/counter_check.log"], STEPS, 1, 2)
    kind, iterations, instructions, _ = (mcu.firmware_dir() / "build" / name / "counter_check.log").read_text().split()
    assert kind == "C" and int(iterations) == 100_000
    assert abs(int(instructions) - 200_000) <= 63, (name, instructions)


def test_target_agrees_with_host(result: mcu.McuResult) -> None:
    assert result.builds
    for b in result.builds:
        assert b.host_status == b.target_status == b.firmware_status == 0, (b.target, b.controller, b.precision)
        assert b.agrees, (b.target, b.controller, b.precision, b.max_rel_err_vs_host)
        if b.libm == "newlib":
            # The host's libm (newlib compiled from source with the same flags): the same bits,
            # float included.
            assert b.bit_identical, (b.target, b.controller, b.precision)
        else:
            # picolibc (RISC-V): its functions differ from newlib's in the last bit at some
            # arguments; over 200 samples measured 0 (bit-identical), over 2000 up to 8e-5 (float
            # ITSM) and 4e-14 (double).
            assert b.max_rel_err_vs_host <= mcu.OTHER_LIBM_TOLERANCE[b.precision]


def test_figures_are_measured(result: mcu.McuResult) -> None:
    target = result.targets[0]
    for b in result.builds:
        assert 1000 < b.instructions_per_step <= b.instructions_per_step_max, b
        assert b.loop_share == pytest.approx(target.loop_share(b.instructions_per_step))
        assert b.stack_bytes > 0 and b.stack_bytes_measured > 0 and b.flash_bytes > b.static_ram_bytes > 0
        assert b.ram_bytes == b.static_ram_bytes + max(b.stack_bytes, b.stack_bytes_measured)
    for key, (value, limit, ok) in result.acceptance().items():
        assert ok, f"{key}: {value} > {limit}"
    # Double costs what its hardware does: on a double FPU about what float costs, in software
    # beside a float FPU more than 15x; with no FPU both are software, double 1.5x to 3x float.
    f, d = (result.build("ansmc_itsm", real, target.name).instructions_per_step for real in ("float", "double"))
    bounds = {"double": (0.8, 1.5), "single": (15.0, 100.0), "none": (1.5, 3.0)}[target.fpu]
    assert bounds[0] < d / f < bounds[1], (target.name, f, d)


def test_firmware_loop_is_the_python_scenario(result: mcu.McuResult) -> None:
    for b in result.builds:
        assert b.fk_max_error < 1e-5 and b.fk_max_residual < 1e-5      # 1 Newton step a sample
        # The loop against ansmc.sim's sampled mode (double, exact pose): the FK estimate
        # alone separates them in double; float adds its rounding, which each law amplifies
        # its own way (200 samples on the M4F: smc, ansmc_pid, computed_torque ~3e-6,
        # ansmc_itsm 2e-4, super_twisting 3.9e-3: float moves its switching on sign(s)).
        assert b.max_rel_err_vs_sim < (1e-5 if b.precision == "double" else 1e-2), (b.controller, b.precision)


def test_cli_json_has_the_figures(result: mcu.McuResult, capsys: pytest.CaptureFixture[str]) -> None:
    # The fixture built and ran everything: make finds it all up to date.
    target = result.targets[0].name
    assert mcu.main(["--json", "--steps", str(STEPS), "--target", target, "--controller", "ansmc_itsm"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["steps"] == STEPS and data["passed"] and list(data["builds"]) == [target]
    for real in mcu.PRECISIONS:
        entry = data["builds"][target]["ansmc_itsm"][real]
        assert entry["instructions_per_step"] == result.build("ansmc_itsm", real, target).instructions_per_step


def test_another_robot_runs_through_the_same_firmware(tmp_path: Path) -> None:
    """``--geometry FILE``: the robot's C generated into a work folder, its loop on the M4F."""
    missing = mcu.missing_packages(mcu.resolve_targets(["m4f"]))
    if missing:
        pytest.skip(f"apt-get install -y {' '.join(missing)}")
    toml = Path(__file__).resolve().parents[1] / "examples" / "geometries" / "larger.toml"
    result = mcu.run(["m4f"], ["ansmc_itsm"], ["float"], steps=100, work=tmp_path / "work",
                     geometry=Geometry.from_toml(toml))
    (b,) = result.builds
    assert result.robot == "larger" and b.ok and b.bit_identical
    assert 1000 < b.instructions_per_step and b.max_rel_err_vs_sim < 1e-3
    assert (tmp_path / "work" / "generated" / "larger" / "float" / "ansmc_model.c").is_file()
