"""`ansmc bench --json` has the documented structure (no timing is asserted: speed is benchmarked, not tested)."""

from __future__ import annotations

import json

from ansmc import cli


def test_bench_json_structure(capsys) -> None:
    # the session's cache of compiled libraries (a private one compiled the paper's closed loop and model
    # again, which other tests compile too: 39 s -> 12 s here); bench's own timer libraries are its alone
    assert cli.main(["bench", "--json", "--numpy-duration", "0.01"]) == 0
    result = json.loads(capsys.readouterr().out)
    for key in ("scenario_wall_s", "realtime_factor"):
        assert set(result[key]) == {"numpy", "casadi", "c", "c_loop", "mujoco_rk4", "mujoco_euler"}
        assert all(v > 0 for v in result[key].values())
    assert {"mass_matrix", "coriolis_matrix", "ansmc_itsm_step", "closed_loop_step"} <= set(result["ns_per_call"])
    assert result["operations_per_step"]["total"] > 0
    assert result["vs_mujoco_rk4"] == result["scenario_wall_s"]["mujoco_rk4"] / result["scenario_wall_s"]["c_loop"]


def test_the_mujoco_peer_simulates_the_robot_at_rest(table_i) -> None:
    """The peer's rollout runs the project's MJCF: with no torque and no gravity it stays assembled at home."""
    import mujoco
    import numpy as np

    from ansmc.interop.mjcf import MujocoSettings, build_model, mujoco_rollout, spec_indices
    from ansmc.kinematics import ik

    for integrator in ("RK4", "Euler"):
        states = mujoco_rollout(table_i, integrator, 200)()
        model = build_model(table_i, MujocoSettings(timestep=1e-3, integrator=integrator, solref=(2e-3, 1.0)))
        idx_q, _ = spec_indices(model)
        qpos = states[0, -1, 1:1 + model.nq]               # full physics state: time, qpos, qvel, ...
        assert states.shape == (1, 200, mujoco.mj_stateSize(model, mujoco.mjtState.mjSTATE_FULLPHYSICS))
        np.testing.assert_allclose(qpos[idx_q[6:]], table_i.home, atol=1e-9)
        np.testing.assert_allclose(qpos[idx_q[:3]], ik(table_i, np.asarray(table_i.home))[0], atol=1e-9)
