"""The output policy (ansmc.outputs): nothing outside ``--out`` changes, foreign folders are
refused, a failed run leaves the previous output, concurrent runs serialise.

Destructive cases run in a sandbox folder; a snapshot of the whole sandbox (every path with
its bytes' hash) before and after proves that nothing outside ``--out`` changed.
"""

from __future__ import annotations

import hashlib
import json
import os
import threading
from pathlib import Path

import pytest

from ansmc import cli
from ansmc.outputs import MARK, OutputError, check_destination, output_folder, read_mark, write_json

ROOT = Path(__file__).resolve().parents[1]
TABLE_I = ROOT / "examples" / "geometries" / "table_i.toml"


def snapshot(root: Path, skip: Path | None = None) -> dict[str, str]:
    """Every path under ``root`` (outside ``skip``) with the hash of its bytes ('dir' for folders)."""
    found = {}
    for path in sorted(root.rglob("*")):
        if skip is not None and (path == skip or skip in path.parents):
            continue
        rel = path.relative_to(root).as_posix()
        found[rel] = "dir" if path.is_dir() else hashlib.sha256(path.read_bytes()).hexdigest()
    return found


@pytest.fixture
def sandbox(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A project folder with user files, the current directory inside it."""
    project = tmp_path / "proj"
    (project / "sub").mkdir(parents=True)
    (project / "robot.toml").write_bytes(TABLE_I.read_bytes())
    (project / "notes.txt").write_text("mine\n")
    (project / "sub" / "data.csv").write_text("1,2\n")
    (tmp_path / "sibling.txt").write_text("keep\n")
    monkeypatch.chdir(project / "sub")
    return tmp_path


def write_two(stage: Path, text: str) -> None:
    (stage / "a.txt").write_text(text)
    (stage / "deep").mkdir()
    (stage / "deep" / "b.txt").write_text(text * 2)


def test_new_folder_is_written_with_a_deterministic_mark(tmp_path: Path) -> None:
    for name in ("one", "two"):
        with output_folder(tmp_path / name, "reproduce", {"geometry": TABLE_I}, {"mode": "sampled"}) as stage:
            write_two(stage, "x")
    one, two = (tmp_path / n / MARK for n in ("one", "two"))
    assert one.read_bytes() == two.read_bytes()  # no time stamp, no path of the staging folder
    mark = read_mark(tmp_path / "one")
    assert set(mark["files"]) == {"a.txt", "deep/b.txt"} and mark["command"] == "reproduce"
    (run,) = mark["runs"].values()
    assert run["inputs"]["geometry"]["sha256"] == hashlib.sha256(TABLE_I.read_bytes()).hexdigest()
    assert run["options"] == {"mode": "sampled"}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["one", "two"]  # no staging folder left


@pytest.mark.parametrize("setup, match", [
    (lambda d: (d.mkdir(), (d / "user.txt").write_text("u")), "not written by ansmc"),
    (lambda d: d.write_text("a file"), "is a file"),
    (lambda d: (d.mkdir(), (d / MARK).write_text("{not json")), "not written by ansmc"),
])
def test_foreign_destinations_are_refused_and_untouched(sandbox: Path, setup, match: str) -> None:
    target = sandbox / "proj" / "out"
    setup(target)
    before = snapshot(sandbox)
    with pytest.raises(OutputError, match=match):
        with output_folder(target, "generate") as stage:
            write_two(stage, "never")
    assert snapshot(sandbox) == before


def test_folders_holding_the_working_directory_are_refused(sandbox: Path) -> None:
    before = snapshot(sandbox)
    for target in (".", "..", "../..", "/"):
        with pytest.raises(OutputError, match="current directory"):
            check_destination(Path(target), "generate")
    assert snapshot(sandbox) == before


def test_a_file_added_by_the_user_blocks_the_replacement_or_is_carried_over(tmp_path: Path) -> None:
    target = tmp_path / "out"
    with output_folder(target, "sweep") as stage:
        write_two(stage, "old")
    (target / "deep" / "mine.txt").write_text("user")
    with pytest.raises(OutputError, match="did not write.*deep/mine.txt"):
        check_destination(target, "sweep")
    with output_folder(target, "sweep", foreign="carry") as stage:  # derive and codegen
        (stage / "a.txt").write_text("new")
    assert (target / "deep" / "mine.txt").read_text() == "user" and (target / "a.txt").read_text() == "new"
    assert not (target / "deep" / "b.txt").exists()  # the run's own earlier file, no longer produced
    assert "deep/mine.txt" not in read_mark(target)["files"]  # still the user's, carried again next time
    with output_folder(target, "sweep", foreign="carry") as stage:
        pass
    assert (target / "deep" / "mine.txt").read_text() == "user"


def test_a_failed_run_keeps_the_previous_output(tmp_path: Path) -> None:
    target = tmp_path / "out"
    with output_folder(target, "sweep") as stage:
        write_two(stage, "old")
    before = snapshot(tmp_path)
    for error in (RuntimeError("late failure"), KeyboardInterrupt()):
        with pytest.raises(type(error)):
            with output_folder(target, "sweep") as stage:
                (stage / "a.txt").write_text("half")
                raise error
        assert snapshot(tmp_path) == before


def test_a_new_run_replaces_its_own_files_and_keeps_other_commands_and_nested_outputs(tmp_path: Path) -> None:
    target = tmp_path / "results"
    with output_folder(target, "reproduce", options={"mode": "continuous"}) as stage:
        (stage / "table3.json").write_text("continuous")
        (stage / "lyapunov.json").write_text("continuous")
    with output_folder(target, "report") as stage:
        (stage / "report.md").write_text("report")
    with output_folder(target / "sweep", "sweep") as stage:
        (stage / "summary.json").write_text("sweep")
    with output_folder(target, "simulate", options={"mode": "sampled"}) as stage:
        (stage / "table3.json").write_text("sampled")
    assert sorted(p.relative_to(target).as_posix() for p in target.rglob("*") if p.is_file()) == [
        ".ansmc-output.json", "report.md", "sweep/.ansmc-output.json", "sweep/summary.json", "table3.json"]
    assert (target / "table3.json").read_text() == "sampled"  # lyapunov.json of the other mode is gone
    mark = read_mark(target)
    commands = {f: mark["runs"][e["run"]]["command"] for f, e in mark["files"].items()}
    assert commands == {"report.md": "report", "table3.json": "simulate"}


def test_keep_updates_part_of_a_folder_and_keeps_time_stamps(tmp_path: Path) -> None:
    target = tmp_path / "gen"
    with output_folder(target, "codegen", keep=True) as stage:
        (stage / "double.c").write_text("d")
        (stage / "float.c").write_text("f")
    os.utime(target / "float.c", (1e9, 1e9))
    with output_folder(target, "codegen", keep=True) as stage:
        (stage / "double.c").write_text("d2")
    assert (target / "float.c").read_text() == "f" and (target / "float.c").stat().st_mtime == 1e9
    assert (target / "double.c").read_text() == "d2"


def test_concurrent_runs_serialise_and_each_output_is_complete(tmp_path: Path) -> None:
    target = tmp_path / "out"
    barrier = threading.Barrier(8)
    errors = []

    def run(k: int) -> None:
        try:
            with output_folder(target, "generate") as stage:
                barrier.wait()
                for i in range(20):
                    (stage / f"f{i}.txt").write_text(str(k))
        except Exception as err:  # pragma: no cover - the assertion below shows it
            errors.append(err)

    threads = [threading.Thread(target=run, args=(k,)) for k in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    values = {(target / f"f{i}.txt").read_text() for i in range(20)}
    assert len(values) == 1  # one run's complete output, never a mix
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_json_outputs_hold_null_for_nan_and_infinity(tmp_path: Path) -> None:
    import numpy as np

    path = write_json(tmp_path / "x.json", {"a": float("nan"), "b": [np.float32(np.inf), 1.5], "c": np.arange(2)})
    assert json.loads(path.read_text()) == {"a": None, "b": [None, 1.5], "c": [0, 1]}
    assert "NaN" not in path.read_text() and "Infinity" not in path.read_text()


# The command line, in the sandbox: the cases of issue 14.

@pytest.mark.parametrize("out", ["..", ".", "../../proj", "../notes.txt"])
def test_generate_never_touches_the_project(sandbox: Path, out: str, capsys: pytest.CaptureFixture[str]) -> None:
    before = snapshot(sandbox)
    assert cli.main(["generate", "--geometry", "../robot.toml", "--out", out]) == 3
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("ansmc generate: error: --out ") and "Traceback" not in "".join(err)
    assert snapshot(sandbox) == before


def test_derive_refuses_a_record_folder_holding_user_files(sandbox: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (sandbox / "proj" / "D" / "table_i").mkdir(parents=True)
    (sandbox / "proj" / "D" / "table_i" / "mine.md").write_text("user")
    before = snapshot(sandbox)
    assert cli.main(["derive", "--out", "../D"]) == 3
    assert "not written by ansmc" in capsys.readouterr().err
    assert snapshot(sandbox) == before


def test_generate_into_an_earlier_output_changes_only_that_folder(sandbox: Path) -> None:
    out = sandbox / "proj" / "robots" / "r"
    assert cli.main(["generate", "--geometry", "../robot.toml", "--out", str(out)]) == 0
    before = snapshot(sandbox, skip=out)
    assert cli.main(["generate", "--geometry", "../robot.toml", "--out", str(out)]) == 0
    assert snapshot(sandbox, skip=out) == before
    mark = read_mark(out)
    assert {"report.json", "report.md", "generated/table_i/double/ansmc_model.c"} <= set(mark["files"])
    assert not [p for p in out.parent.iterdir() if p.name != "r"]
