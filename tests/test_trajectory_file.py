"""A trajectory file (ansmc identify --design) followed by the firmware on an emulated target
and by the sweep's compiled loop, each against ansmc.sim on the same file."""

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


def test_sweep_follows_a_trajectory_file() -> None:
    import dataclasses

    import numpy as np

    from ansmc import Geometry
    from ansmc.analysis.metrics import summary
    from ansmc.sim.closed_loop import simulate
    from ansmc.sim.scenario import Scenario
    from ansmc.sweep.execute import execute
    from ansmc.sweep.params import preset

    geom, traj = Geometry.table_i(), read_trajectory(EXCITATION)
    study = dataclasses.replace(preset("quick"), controllers=("smc",))
    (row,) = execute(geom, study.runs(1), workers=1, trajectory=traj)      # the nominal run: the paper's point
    reference = summary(simulate(geom, Scenario(controller="smc", mode="sampled", trajectory=traj)))["E"]
    sweep = np.array([row[f"rms_{i}"] for i in (1, 2, 3)])
    assert np.allclose(sweep, reference, rtol=1e-6), (sweep, reference)
    circle = execute(geom, study.runs(1), workers=1)[0]["rms_1"]
    assert abs(circle - sweep[0]) > 0.5 * circle                           # not the circle's run
