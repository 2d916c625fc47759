"""Ctrl-C and SIGTERM with real signals at random moments: every command stops within a
second or so with one line and exit 130/143, and leaves the complete old or the complete new
output, no staging folder, no live worker process.

``test_random_interrupts`` is the stress test: ``ANSMC_INTERRUPTS`` interrupts (default 12,
24-29 s in the full suite on 2 cores, 2026-12-16; the acceptance run of issue 14 used 200) over ``generate``,
``reproduce`` and ``sweep`` into folders that hold an earlier output.
"""

from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from ansmc import cli
from ansmc.interrupts import Interrupted
from ansmc.outputs import MARK, _listing, file_digest, read_mark

ROOT = Path(__file__).resolve().parents[1]
TABLE_I = ROOT / "examples" / "geometries" / "table_i.toml"
ENV = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")])}

COMMANDS = {
    "generate": ["generate", "--geometry", str(TABLE_I)],
    "reproduce": ["reproduce", "--backend", "c", "--mode", "sampled"],
    "sweep": ["sweep", "--preset", "quick", "--runs", "24", "--workers", "2"],
}


def start(args: list[str], cwd: Path) -> subprocess.Popen[str]:
    """``python -m ansmc ARGS`` in its own session (so its workers can be found afterwards)."""
    return subprocess.Popen([sys.executable, "-m", "ansmc", *args], cwd=cwd, env=ENV, text=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True)


def group_alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True


def assert_complete(out: Path) -> None:
    """``out`` holds exactly the files its mark lists, each with its recorded hash, and its
    parent folder holds no staging folder."""
    mark = read_mark(out)
    assert mark is not None, f"{out} has no mark"
    assert _listing(out)[0] == sorted(mark["files"]), f"{out} is not one run's complete output"
    for rel, entry in mark["files"].items():
        assert file_digest(out / rel) == entry["sha256"], f"{out / rel} differs from its mark"
    assert sorted(p.name for p in out.parent.iterdir()) == [out.name], f"stray files beside {out}"


#: The first line each command writes once its work is under way (stderr is a pipe, so a run's
#: progress bar writes one line, when it finishes; a sweep's one at each tenth): generate's
#: verification (--no-cache, with the libraries compiled, its verification and build take 1.6-2.3 s
#: after it on an idle machine), the first of reproduce's five runs (the others, the hand-over and
#: the nine figures follow: 2 s or more), and the sweep's start (its libraries are cached: the runs
#: start at once).
UNDER_WAY = {"generate": "verifying:", "reproduce": "(sampled)", "sweep": " runs on the "}
#: A line of the sweep's progress in a log: one at each tenth of its runs.
SWEEP_PROGRESS = " %"


def interrupt(args: list[str], cwd: Path, after: float, sig: signal.Signals,
              sign: str | None = None) -> tuple[int, str, float, float]:
    """Run, send ``sig`` after ``after`` s, counted from the first stderr line holding ``sign`` if
    one is given (SIGINT to the process group, as a terminal does; SIGTERM to the process only, as
    ``kill`` does); returns exit code, stderr, seconds to stop and seconds from start to exit.
    Waiting for a line, not for a fraction of an earlier run's duration, keeps the moment inside
    the run however loaded the machine was when that duration was measured."""
    begin = time.perf_counter()
    proc = start(args, cwd)
    lines: list[str] = []
    seen = threading.Event()

    def read() -> None:
        assert proc.stderr is not None
        for line in proc.stderr:
            lines.append(line)
            if sign is not None and sign in line:
                seen.set()
        seen.set()  # the end of the run came first: the signal finds it finished (or gone)

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    if sign is not None:
        seen.wait(timeout=120)
    time.sleep(after)
    sent = time.perf_counter()
    try:
        if sig == signal.SIGINT:
            os.killpg(proc.pid, sig)
        else:
            proc.send_signal(sig)
    except ProcessLookupError:
        pass
    try:
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:  # pragma: no cover - the assertions below fail first
            os.killpg(proc.pid, signal.SIGKILL)
    ended = time.perf_counter()
    reader.join(timeout=10)
    deadline = time.perf_counter() + 5.0
    while group_alive(proc.pid) and time.perf_counter() < deadline:
        time.sleep(0.05)
    assert not group_alive(proc.pid), f"worker processes of {args[0]} outlived it"
    return proc.returncode, "".join(lines), ended - sent, ended - begin


def check_one(name: str, out: Path, after: float, sig: signal.Signals, extra: tuple[str, ...] = (),
              sign: str | None = None) -> tuple[str, float]:
    """Interrupt one run of ``name`` into ``out`` (see :func:`interrupt`) and check what it left:
    the outcome (finished, killed at exit, interrupted) and the run's seconds from start to exit."""
    code, err, stopped, elapsed = interrupt([*COMMANDS[name], *extra, "--out", str(out)], out.parent.parent,
                                            after, sig, sign)
    lines = err.strip().splitlines()
    assert "Traceback" not in err, err
    if code == 0:
        outcome = "finished"
    elif code == -sig:  # arrived during the interpreter's shutdown, after the work (Python restores
        outcome = "killed at exit"  # the default action then): the shell's 143, the output complete
    else:
        assert code == 128 + sig, (code, err)
        assert lines[-1].startswith((f"ansmc {name}: interrupted", "ansmc: interrupted")), err  # or at start-up
        assert stopped < 3.0, f"{name} took {stopped:.1f} s to stop"
        outcome = "interrupted"
    assert_complete(out)
    return outcome, elapsed


#: What ``reproduce --backend c --mode sampled`` and ``sweep --preset quick`` compile (the CLI's own
#: calls: the closed loops and Lyapunov monitors of every controller, the sweep loop of each of the
#: preset's controllers), compiled before their timed runs.
WARM_UP = """if True:
    from ansmc import Geometry
    from ansmc.analysis.table3 import compile_ahead, controller_scenarios
    from ansmc.sim.scenario import Scenario
    from ansmc.sweep import preset
    from ansmc.sweep.loop import library_for
    geom = Geometry.table_i()
    compile_ahead(geom, list(controller_scenarios(Scenario(mode="sampled")).values()), lyapunov=True)
    for controller in preset("quick").controllers:
        library_for(geom, controller)
"""


@pytest.fixture(scope="module")
def earlier(tmp_path_factory: pytest.TempPathFactory) -> dict[str, tuple[Path, float]]:
    """An uninterrupted run of each command into its folder: the earlier output, and the duration
    of a run with warm caches (test_random_interrupts draws its moments from it; a cold run's
    duration would put them after the end of a warm one). ``generate`` runs twice (the first
    derives, compiles and fills its own cache); the libraries of ``reproduce`` and ``sweep`` are
    compiled first by :data:`WARM_UP` (a whole first run of each, only to fill the cache, cost
    10 CPU s more)."""
    base = tmp_path_factory.mktemp("interrupts")
    warm = subprocess.run([sys.executable, "-c", WARM_UP], env=ENV, capture_output=True, text=True, timeout=900)
    assert warm.returncode == 0, warm.stderr
    made = {}
    for name, args in COMMANDS.items():
        out = base / name / "out"
        out.parent.mkdir()
        for _ in range(2 if name == "generate" else 1):
            begin = time.perf_counter()
            proc = start([*args, "--out", str(out)], base)
            _, err = proc.communicate(timeout=900)
            assert proc.returncode == 0, err
        made[name] = (out, time.perf_counter() - begin)
        assert_complete(out)
    return made


def moment(rng: random.Random, duration: float) -> float:
    """A random moment of a run: mostly in its first seconds or four fifths (start-up, compilation,
    the first results), a quarter of the time around its end (writing and switching the output in).
    The first kind ends at 0.8 of the duration, not at its end: a duration measured beside other
    load overstates a later run's (they are 1.5-3 s), and moments at 0.9 of it came after the end."""
    if rng.random() < 0.75:
        return rng.uniform(0.0, min(0.8 * duration, 6.0))
    return rng.uniform(0.8 * duration, 1.05 * duration)


def test_an_interrupt_inside_a_destructor_is_raised_again_silently() -> None:
    """Python cannot raise from a ``__del__`` (pyparsing's, while matplotlib loads, once printed
    "Exception ignored in" and a traceback after the one line): the handler's retry raises the
    interrupt at the next bytecode that can take it, and nothing is printed for the first."""
    code = """if True:
        import os, signal, time
        from ansmc.interrupts import Interrupted, acknowledge, install
        install()
        class Destructor:
            def __del__(self):
                os.kill(os.getpid(), signal.SIGTERM)
                time.sleep(0.01)  # the handler runs here, inside __del__
        try:
            Destructor()
            time.sleep(3.0)
        except Interrupted as err:
            acknowledge()
            print("caught", err)
    """
    done = subprocess.run([sys.executable, "-c", code], env=ENV, capture_output=True, text=True, timeout=60)
    assert (done.returncode, done.stdout, done.stderr) == (0, "caught SIGTERM\n", "")


@pytest.mark.parametrize("name", sorted(COMMANDS))
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_interrupt_midway(earlier: dict[str, tuple[Path, float]], name: str, sig: signal.Signals) -> None:
    out, _ = earlier[name]
    extra = ("--no-cache",) if name == "generate" else ()  # cached, generate finishes in a second or two:
    # interrupt the whole pipeline, inside its verification (the workers running)
    outcome, _ = check_one(name, out, 0.3, sig, extra, sign=UNDER_WAY[name])
    assert outcome == "interrupted"


def test_an_interrupted_sweep_keeps_its_finished_runs(earlier: dict[str, tuple[Path, float]]) -> None:
    out, _ = earlier["sweep"]
    summary = out / "summary.json"
    first = json.loads(summary.read_text())["runs"]
    # 400 runs take about 30 s in batches of 25: interrupt at the log's first progress line (a tenth
    # of the runs finished). A fixed 3 s after the start was less than the first two batches in CI.
    code, err, _, _ = interrupt([*COMMANDS["sweep"][:-4], "--runs", "400", "--workers", "2", "--out", str(out)],
                                out.parent.parent, 0.3, signal.SIGINT, sign=SWEEP_PROGRESS)
    assert code == 130 and "kept the" in err.strip().splitlines()[-1], err
    data = json.loads(summary.read_text())
    assert data["partial"]["requested"] == 400 and data["partial"]["finished"] == data["runs"] < 400
    assert data["runs"] != first or data["partial"]
    assert "**Partial**" in (out / "summary.md").read_text()
    assert_complete(out)


@pytest.mark.slow
@pytest.mark.parametrize("after", [0.5, 6.0])  # while the cluster starts; while the runs are under way
def test_an_interrupted_dask_sweep_closes_its_cluster(earlier: dict[str, tuple[Path, float]], after: float) -> None:
    """A terminal's Ctrl-C reaches the Dask workers too: they ignore it (no traceback of theirs, no
    log lines), the parent stops, closes the cluster and keeps what finished. ``after`` counts from
    the sweep's first line; its cluster starts in about 2 s on an idle machine (a 48-run sweep:
    5.7 s, 3.5 s of them runs), and the 2000 runs take minutes."""
    pytest.importorskip("distributed")
    out, _ = earlier["sweep"]
    args = [*COMMANDS["sweep"][:-4], "--runs", "2000", "--dask", "--workers", "2", "--out", str(out)]
    code, err, stopped, _ = interrupt(args, out.parent.parent, after, signal.SIGINT,  # no worker outlives it
                                      sign=UNDER_WAY["sweep"])
    assert code == 130 and "Traceback" not in err and "distributed" not in err, err
    assert err.strip().splitlines()[-1].startswith("ansmc sweep: interrupted"), err
    # 1.9 s on an idle machine; the bound catches the old 10 s wait for distributed's own close
    # timeout, with room for a loaded machine (5.07 s was seen at load 3)
    assert stopped < 8.0, f"the Dask sweep took {stopped:.1f} s to stop"
    assert_complete(out)


@pytest.mark.slow
def test_random_interrupts(earlier: dict[str, tuple[Path, float]]) -> None:
    """Random moments (:func:`moment`) over the earlier warm runs' durations. Those were measured
    at the file's start, beside whatever the other worker ran then; a run that finishes bounds its
    command's duration, so the next moments come from the shorter one."""
    count = int(os.environ.get("ANSMC_INTERRUPTS", "12"))
    rng = random.Random(14)
    durations = {name: duration for name, (_, duration) in earlier.items()}
    outcomes: dict[str, int] = {}
    for k in range(count):
        name = sorted(COMMANDS)[k % len(COMMANDS)]
        sig = rng.choice([signal.SIGINT, signal.SIGTERM])
        outcome, elapsed = check_one(name, earlier[name][0], moment(rng, durations[name]), sig)
        if outcome == "finished":
            durations[name] = min(durations[name], elapsed)
        outcomes[f"{name} {outcome}"] = outcomes.get(f"{name} {outcome}", 0) + 1
    print(f"{count} interrupts: {outcomes}")
    # Each command was interrupted at least once, and a third of the runs in all: a warm reproduce
    # took 2.9-3.8 s here after 5.3 s in the fixture (beside another file's compiles), so a fixed
    # share of moments inside the runs cannot be promised (12 gave 8-10 interrupted, once 5 of 12).
    assert all(outcomes.get(f"{name} interrupted", 0) for name in COMMANDS) or count < len(COMMANDS), outcomes
    assert sum(v for k, v in outcomes.items() if "interrupted" in k) >= count // 3, outcomes


@pytest.mark.parametrize("where", ["_load_plugins", "_parser"])
def test_an_interrupt_before_the_command_is_one_line(where: str, monkeypatch: pytest.MonkeyPatch,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    """SIGTERM while the plugins load or the parser is built (the CLI's first tenth of a second):
    status 143 and one line, not a traceback (it escaped the error boundary before)."""
    def interrupted(*args: object) -> None:
        raise Interrupted(signal.SIGTERM)

    monkeypatch.setattr(cli, where, interrupted)
    assert cli.main(["simulate", "--help"]) == 143
    err = capsys.readouterr().err
    assert err.strip().splitlines() == ["ansmc: interrupted (SIGTERM); earlier outputs are unchanged, nothing partial was left"]
