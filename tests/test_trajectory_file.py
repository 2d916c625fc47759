"""A trajectory file (ansmc identify --design) followed by the firmware on an emulated target:
the target's torques against ansmc.sim on the same file, and unlike the circle's."""

from __future__ import annotations

import pytest

from ansmc import mcu
from ansmc.sim.fourier import read_trajectory
from conftest import ROOT

EXCITATION = ROOT / "examples" / "trajectories" / "excitation_table_i.toml"


def test_firmware_follows_a_trajectory_file(tmp_path) -> None:
    target = mcu.resolve_targets(["m4f"])
    missing = mcu.missing_packages(target)
    if missing:
        pytest.skip(f"m4f: apt-get install -y {' '.join(missing)}")
    traj = read_trajectory(EXCITATION)
    sources = mcu.render_firmware_sources(trajectory=traj)
    assert sources != mcu.render_firmware_sources()
    result = mcu.run(target, ("smc",), ("double",), steps=300, work=tmp_path / "work", trajectory=traj)
    (build,) = result.builds
    assert result.passed and build.bit_identical
    assert build.max_rel_err_vs_sim < 1e-6          # the host simulation followed the same file
