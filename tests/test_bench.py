"""`ansmc bench --json` has the documented structure (no timing is asserted: speed is benchmarked, not tested)."""

from __future__ import annotations

import json

from ansmc import cli


def test_bench_json_structure(capsys, monkeypatch, tmp_path) -> None:
    monkeypatch.setenv("ANSMC_CACHE", str(tmp_path / "cache"))
    assert cli.main(["bench", "--json", "--numpy-duration", "0.01"]) == 0
    result = json.loads(capsys.readouterr().out)
    for key in ("scenario_wall_s", "realtime_factor"):
        assert set(result[key]) == {"numpy", "casadi", "c", "c_loop"}
        assert all(v > 0 for v in result[key].values())
    assert {"mass_matrix", "coriolis_matrix", "ansmc_itsm_step", "closed_loop_step"} <= set(result["ns_per_call"])
    assert result["operations_per_step"]["total"] > 0
