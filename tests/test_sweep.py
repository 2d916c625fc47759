"""The robustness sweep: parameters, the compiled parametric loop against the
sampled simulation, physical sanity, divergence, Dask equality, the CLI."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from ansmc.cli import main
from ansmc.controllers import names
from ansmc.sim.closed_loop import build_closed_loop, simulate
from ansmc.sim.scenario import Scenario
from ansmc.sweep import RunParams, Study, load_study, preset
from ansmc.sweep.execute import execute
from ansmc.sweep.loop import E_ABORT, E_FINAL, SweepLoop, library_for, run_one
from ansmc.sweep.report import markdown
from ansmc.sweep.table import read_table, summarize, tolerance


def _same(a: list[dict], b: list[dict]) -> bool:
    def key(rows):
        return [[("nan" if isinstance(v, float) and math.isnan(v) else v) for k, v in r.items() if k != "wall_time"]
                for r in rows]
    return key(a) == key(b)


@pytest.mark.parametrize("change, message", [
    ({"delta_M": 1.5}, "delta_M must be in"), ({"delta_C": -0.6}, "delta_C must be in"),
    ({"payload": -1.0}, "payload must be"), ({"noise_theta": math.nan}, "noise_theta must be"),
    ({"encoder_cpr": 1}, "encoder_cpr"), ({"sample_ratio": 0}, "sample_ratio must be an integer >= 1"),
    ({"delay": 1.5}, "delay must be an integer"), ({"tau_max": 0.0}, "tau_max must be positive"),
    ({"controller": "pid"}, "unknown controller"), ({"payload": "0.1"}, "payload must be a number"),
    ({"delta_M": True}, "delta_M must be a number"),
])
def test_run_params_are_validated(change, message):
    with pytest.raises(ValueError, match=message):
        RunParams(**change)


def test_studies_are_validated():
    with pytest.raises(ValueError, match="unknown parameter 'mass'"):
        Study(grid={"mass": [1.0]})
    with pytest.raises(ValueError, match="uniform"):
        Study(random={"payload": ["normal", 0, 1]})
    with pytest.raises(ValueError, match="delta_M must be in"):
        Study(grid={"model_error": [2.0]})
    with pytest.raises(ValueError, match=f"at least {len(names())}"):
        preset("quick").runs(len(names()) - 1)
    with pytest.raises(ValueError, match="unknown preset"):
        preset("nope")
    with pytest.raises(ValueError, match="sampled mode only"):
        build_closed_loop(None, Scenario(mode="continuous"), parametric=True)


@pytest.mark.parametrize("text, message", [
    ('[grid]\ndelta_M = [0.1, "x"]\n', "delta_M must be a number"),
    ('[random]\npayload = ["uniform", 0, "a"]\n', "payload must be"),
    ("[grid]\ndelta_M = = 1\n", "bad.toml"),
    ('colour = "red"\n', "unknown keys colour"),
])
def test_malformed_study_files_are_refused_by_name(tmp_path, text, message):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ValueError, match=message):
        load_study(path)


def test_runs_depend_on_their_id_only():
    study = preset("robustness")
    assert study.runs(40)[:25] == study.runs(25)
    first = study.runs(len(names()) + 2)
    assert study.controllers == names()
    assert [r.controller for r in first[:len(names())]] == list(study.controllers)
    assert first[0] == RunParams(run=0, controller=study.controllers[0])     # the paper's point


@pytest.mark.parametrize("controller", ["smc", "ansmc_itsm"])
def test_nominal_run_is_the_sampled_simulation(table_i, controller):
    """The paper's point of the sweep = ``ansmc simulate --mode sampled``: same tau, e to rounding."""
    ref = simulate(table_i, Scenario(controller=controller, mode="sampled"), backend="c")
    raw = SweepLoop.get(library_for(table_i, controller)).simulate(RunParams(controller=controller))
    assert raw["reason"] == 0 and raw["steps"] == ref.t.size - 1
    np.testing.assert_allclose(raw["tau"], ref.signals["tau"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(raw["e"], ref.e, rtol=0, atol=1e-12)
    np.testing.assert_allclose(raw["x_end"], ref.x[-1], rtol=0, atol=1e-12)


def test_physical_sanity(table_i):
    info = library_for(table_i, "ansmc_itsm")
    rms = {name: run_one(info, RunParams(controller="ansmc_itsm", **kw))["rms"] for name, kw in {
        "ideal": {"delta_M": 0.0, "delta_C": 0.0, "disturbance_scale": 0.0},
        "paper": {},
        "harsh": {"delta_M": 0.9, "delta_C": 0.9, "disturbance_scale": 20.0},
        "coarse": {"encoder_cpr": 4096},
        "payload": {"payload": 1.0},
        "noisy": {"noise_theta": 1e-4, "noise_omega": 1e-3},
    }.items()}
    assert rms["ideal"] < rms["paper"] < rms["harsh"]
    assert rms["coarse"] > 10 * rms["paper"]             # 1.5 mrad counts: errors of that order
    assert rms["payload"] != rms["paper"] and rms["noisy"] > rms["paper"]
    noisy = RunParams(run=7, controller="ansmc_itsm", noise_theta=1e-4)
    a, b = run_one(info, noisy), run_one(info, noisy)
    assert a["rms"] == b["rms"]                           # the noise is seeded by the run id
    assert run_one(info, RunParams(run=8, controller="ansmc_itsm", noise_theta=1e-4))["rms"] != a["rms"]


def test_saturation_delay_and_period_act(table_i):
    info = library_for(table_i, "smc")
    base = SweepLoop.get(info).simulate(RunParams(controller="smc"))
    tau = SweepLoop.get(info).simulate(RunParams(controller="smc", tau_max=0.3))["tau"]
    assert np.max(np.abs(tau)) <= 0.3 < np.max(np.abs(base["tau"]))
    delayed = SweepLoop.get(info).simulate(RunParams(controller="smc", delay=2))["tau"]
    np.testing.assert_array_equal(delayed[:2], 0.0)       # nothing arrives before the delay
    np.testing.assert_array_equal(delayed[2], base["tau"][0])   # the first command, from the same start
    slow = SweepLoop.get(info).simulate(RunParams(controller="smc", sample_ratio=5))["tau"]
    np.testing.assert_array_equal(slow[:5], np.repeat(slow[:1], 5, axis=0))  # held over the period


def test_divergence_is_detected_and_stops_the_run(table_i):
    row = run_one(library_for(table_i, "ansmc_itsm"),
                  RunParams(controller="ansmc_itsm", disturbance_scale=1000.0))
    assert not row["stable"] and row["reason"] == f"|e| above {E_ABORT} rad"
    assert 8.0 <= row["t_diverged"] < 9.0                 # soon after the onset at 8 s
    assert math.isnan(row["rms"])
    row = run_one(library_for(table_i, "smc"), RunParams(controller="smc", disturbance_scale=5.0))
    assert not row["stable"] and row["reason"] == f"final |e| above {E_FINAL} rad" and row["e_final"] < E_ABORT


def test_tolerance_is_the_reach_through_stable_bins():
    rows = [{"delta_M": d, "disturbance_scale": 1.0, "stable": ok}
            for d, ok in [(-0.5, False), (0.0, True), (0.1, True), (0.5, True), (0.75, False), (1.0, True)]]
    tol = tolerance(rows, "delta_M", {}, 0.1)
    assert (tol["min"], tol["max"], tol["failed"]) == (0.0, 0.5, [-0.5, 0.75])


def test_local_and_dask_give_identical_tables(table_i):
    pytest.importorskip("distributed")
    runs = preset("quick").runs(8)
    runs[4] = RunParams(run=4, controller="smc", noise_theta=1e-4, encoder_cpr=65536, delay=1)
    local = execute(table_i, runs, workers=1)
    dask = execute(table_i, runs, engine="dask", workers=2, batch_size=3)
    assert [r["run"] for r in dask] == list(range(8))
    assert _same(local, dask)


def test_cli_writes_table_and_summary(tmp_path, capsys):
    assert main(["sweep", "--preset", "quick", "--runs", "8", "--out", str(tmp_path), "--workers", "2"]) == 0
    table = tmp_path / "runs.parquet" if (tmp_path / "runs.parquet").exists() else tmp_path / "runs.csv"
    rows = read_table(table)
    assert len(rows) == 8 and {"rms_1", "chattering", "stable", "t_diverged", "wall_time"} <= set(rows[0])
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["runs"] == 8 and "diverged if" in summary["criterion"]
    assert set(summary["controllers"]) == set(names())          # every listed controller, baselines too
    assert (tmp_path / "heatmap_rms.png").exists() and (tmp_path / "heatmap_chattering.png").exists()
    assert "tolerated" in capsys.readouterr().out
    # An interrupted sweep keeps whatever runs finished: any subset gets a summary and its Markdown,
    # with "–" where a controller's nominal run is missing (a SIGTERM once ended in StopIteration here)
    study = preset("quick")
    for subset in (rows[-1:], rows[len(names()):], rows[::3], rows[1:2]):
        partial = summarize(subset, study, 1.0, "local", 2)
        text = markdown(partial, [])
        assert partial["runs"] == len(subset) and "| – |" in text
    bad = tmp_path / "bad.toml"
    bad.write_text("[grid]\ndelta_M = [3.0]\n")
    assert main(["sweep", "--study", str(bad), "--out", str(tmp_path)]) == 2
    assert "delta_M must be in" in capsys.readouterr().err


def test_payload_plant_conserves_energy(table_i):
    """Free motion (no torque, friction or disturbance) of the plant with a payload m keeps
    T = 1/2 v'(M + m J'J) v: the payload's Coriolis term m J'(dJ v) is the matching one."""
    import casadi as ca

    from ansmc.derive.casadi_model import model_terms

    loop = build_closed_loop(table_i, Scenario(controller="smc", mode="sampled"), parametric=True)
    m = model_terms(table_i)
    J = m.J_X[0:2, :]
    energy = ca.Function("T", [m.X, m.dtheta_a], [0.5 * m.dtheta_a.T @ (m.M + 1.0 * J.T @ J) @ m.dtheta_a])
    xp = np.concatenate([table_i.home, [0.3, -0.2, 0.25]])
    start = float(energy(xp[:3], xp[3:]))
    for k in range(300):
        xp = np.array(loop.plant_step(xp, np.zeros(3), k * 1e-3, [0.1, 0.1, 1.0, 0.0, 0.0, 8.0])).ravel()
    assert abs(float(energy(xp[:3], xp[3:])) - start) < 1e-12 * start
    assert np.max(np.abs(xp[3:] - [0.3, -0.2, 0.25])) > 1e-3        # it did move
