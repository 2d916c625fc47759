"""The CLI's one error boundary: every bad input is one line on stderr naming the file, key or
value, exit 2, no traceback, nothing written.

The cases of issue 14 one by one, then a fuzz: 1,000 generated malformed geometry, gains and
study files through ``generate``, ``simulate`` and ``sweep`` (in-process through
:func:`ansmc.cli.main`, a handful as real subprocesses).
"""

from __future__ import annotations

import contextlib
import io
import os
import random
import re
import subprocess
import sys
from pathlib import Path

import pytest

from ansmc import cli

ROOT = Path(__file__).resolve().parents[1]
TABLE_I = (ROOT / "examples" / "geometries" / "table_i.toml").read_text()
ENV = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")])}
GAINS = 'controller = "ansmc_itsm"\nc = [10.0, 10.0, 10.0]\neps = 1e-9\n[rbf]\nPhi = [500.0, 500.0, 500.0]\n'
STUDY = ('name = "s"\ncontrollers = ["smc"]\nseed = 1\n[grid]\nmodel_error = [0.0, 0.5]\n'
         '[random]\npayload = ["uniform", 0.0, 0.5]\n[fixed]\nfriction_scale = 1.0\n')


def run(args: list[str]) -> tuple[int, list[str]]:
    """``cli.main(args)``: the exit status and the lines it wrote to stderr."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = cli.main(args)
    return code, err.getvalue().splitlines()


def assert_refused(args: list[str], cwd: Path, *needles: str, code: int = 2) -> str:
    before = sorted(p.relative_to(cwd).as_posix() for p in cwd.rglob("*"))
    status, lines = run(args)
    assert (status, len(lines)) == (code, 1), (args, status, lines)
    line = lines[0]
    assert line.startswith(f"ansmc {args[0]}: error: ") and "Traceback" not in line, line
    for needle in needles:
        assert needle in line, (needle, line)
    assert sorted(p.relative_to(cwd).as_posix() for p in cwd.rglob("*")) == before, "something was written"
    return line


def write(folder: Path, name: str, text: str | bytes) -> str:
    path = folder / name
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    return str(path)


@pytest.fixture
def here(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(tmp_path)
    return tmp_path


# ------------------------------------------------------------------ the cases of issue 14
GEOMETRY_CASES = {
    "huge_int": (TABLE_I.replace("mass = 1.1985", "mass = " + "9" * 400), ["[platform].mass", "too large"]),
    "trajectory_scalar": ("trajectory = 5\n" + TABLE_I, ["trajectory: must be a table of keys"]),
    "double_underscore": (TABLE_I.replace('"table_i"', '"my__robot"'), ["'my__robot'", "C-safe"]),
    "trailing_underscore": (TABLE_I.replace('"table_i"', '"robot_"'), ["'robot_'"]),
    "leading_underscore": (TABLE_I.replace('"table_i"', '"_robot"'), ["'_robot'"]),
    "non_ascii": (TABLE_I.replace('"table_i"', '"robôt_ü"'), ["robôt_ü", "ASCII"]),
    "com_beyond_link": (TABLE_I.replace("com = 0.1", "com = 5.0", 1), ["[active_link].com", "beyond the link"]),
    "mass_1e300": (TABLE_I.replace("mass = 0.5028", "mass = 1e300"), ["[active_link].mass", "1e+300"]),
    "mass_1e50": (TABLE_I.replace("mass = 0.5028", "mass = 1e50"), ["[active_link].mass", "out of scale"]),
    "utf16": (TABLE_I.encode("utf-16"), ["UTF-16 or binary"]),
    "binary": (bytes(range(256)) * 4, ["UTF-16 or binary"]),
    "latin1": (TABLE_I.replace("table_i", "t\xe9").encode("latin-1"), ["not UTF-8"]),
}


@pytest.mark.parametrize("command", ["generate", "simulate"])
@pytest.mark.parametrize("case", sorted(GEOMETRY_CASES))
def test_bad_geometry_files(here: Path, command: str, case: str) -> None:
    text, needles = GEOMETRY_CASES[case]
    path = write(here, f"{case}.toml", text)
    assert_refused([command, "--geometry", path, "--out", "out"], here, f"{case}.toml", *needles)


def test_a_correct_robot_scaled_by_1e_6_is_accepted() -> None:
    from ansmc import Geometry

    s = 1e-6
    d = Geometry.table_i().to_dict()
    d["name"] = "tiny"
    d["base"]["A"] = [[s * v for v in p] for p in d["base"]["A"]]
    d["platform"]["circumradius"] *= s
    d["platform"]["inertia"] *= s * s
    for link in ("active_link", "passive_link"):
        d[link]["length"] *= s
        d[link]["com"] *= s
        d[link]["inertia"] *= s * s
    d["kinematics"]["home"] = [s * d["kinematics"]["home"][0], s * d["kinematics"]["home"][1], 0.0]
    tiny = Geometry.from_dict(d)
    assert tiny.active_link.length == pytest.approx(2e-7)


STUDY_CASES = {
    "grid_scalar": ("grid = 5\n", ["study [grid]", "must be a table"]),
    "random_scalar": ("random = 5\n", ["study [random]"]),
    "seed_float": ("seed = 1.5\n", ["study seed", "integer"]),
    "seed_huge": ("seed = " + "9" * 400 + "\n", ["study seed"]),
    "infinite_bound": ('[random]\ndelta_M = ["uniform", 0.0, inf]\n', ["delta_M", "inf"]),
    "huge_level": ("[grid]\npayload = [" + "9" * 400 + "]\n", ["payload"]),
    "binary": (b"\x00\x01\x02grid", ["UTF-16 or binary"]),
    "delay_beyond_the_line": ("[grid]\ndelay = [64]\n", ["delay must be at most 63"]),
}


@pytest.mark.parametrize("case", sorted(STUDY_CASES))
def test_bad_study_files(here: Path, case: str) -> None:
    text, needles = STUDY_CASES[case]
    path = write(here, f"{case}.toml", text)
    assert_refused(["sweep", "--study", path, "--runs", "4", "--out", "out"], here, f"{case}.toml", *needles)


@pytest.mark.parametrize("args, needles", [
    (["simulate", "--gains", "missing.toml"], ["missing.toml", "no such gains file"]),
    (["simulate", "--gains", "."], ["is a folder"]),
    (["simulate", "--duration", "0.5"], ["--duration 0.5", "at least 1.001"]),
    (["simulate", "--duration", "1"], ["--duration 1 s"]),
    (["simulate", "--duration", "1e7"], ["1e+07", "GiB"]),
    (["simulate", "--h", "nan"], ["step h"]),
    (["simulate", "--set", "c=" + "9" * 400], ["gain c", "too large"]),
    (["sweep", "--runs", "3", "--readme", "missing.md"], ["--readme missing.md", "no such file"]),
    (["report", "--readme", "missing.md"], ["--readme missing.md"]),
    (["bench", "--readme", "missing.md"], ["--readme missing.md"]),
])
def test_bad_options_are_refused_before_the_work(here: Path, args: list[str], needles: list[str]) -> None:
    assert_refused([*args, *(["--out", "out"] if args[0] in ("simulate", "sweep", "report") else [])], here,
                   *needles)


def test_usage_errors_exit_2_with_argparse_text(here: Path) -> None:
    status, lines = run(["simulate", "--duration", "soon"])
    assert status == 2 and "invalid float value" in lines[-1]
    assert run(["nonsense"])[0] == 2


def test_traceback_only_with_debug(here: Path) -> None:
    path = write(here, "bad.toml", "grid = 5\n")
    status, lines = run(["--debug", "sweep", "--study", path, "--runs", "4", "--out", "out"])
    assert status == 2 and lines[0] == "Traceback (most recent call last):" and lines[-1].startswith("ansmc sweep")


# ------------------------------------------------------------------ the fuzz
#: Mutations that make a valid file invalid, whatever key they hit.
BAD_VALUES = ['"text"', "true", "{ a = 1 }", "nan", "inf", "-inf", "9" * 400, "-" + "9" * 400,
              "[]", "[[1.0]]", "1979-05-27", '""']
POSITIVE_KEYS = ("mass", "inertia", "length", "circumradius")


def _keys(text: str) -> list[tuple[int, str]]:
    return [(i, line.split("=")[0].strip()) for i, line in enumerate(text.splitlines()) if "=" in line]


def mutate_geometry(rng: random.Random) -> str | bytes:
    lines = TABLE_I.splitlines()
    kind = rng.randrange(9)
    i, key = rng.choice(_keys(TABLE_I))
    if kind == 0:  # a value of the wrong type or out of range (a name has its own case below)
        i, key = rng.choice([(j, k) for j, k in _keys(TABLE_I) if k != "name"])
        lines[i] = f"{key} = {rng.choice(BAD_VALUES)}"
    elif kind == 1:  # a required key missing (name is optional: the file's stem)
        del lines[rng.choice([j for j, k in _keys(TABLE_I) if k != "name"])]
    elif kind == 2:  # an unknown key
        lines.insert(i + 1, f"{key}_x = 1.0")
    elif kind == 3:  # a table replaced by a scalar
        table = rng.choice(["base", "platform", "active_link", "passive_link", "kinematics", "trajectory"])
        lines = [table + " = " + rng.choice(["5", "[1, 2]", '"x"'])] + [ln for ln in lines if ln != f"[{table}]"]
    elif kind == 4:  # a broken line
        lines[i] = lines[i].replace("=", rng.choice(["", "==", "= =", "= [", "= 1.0.0"]), 1)
    elif kind == 5:  # a bad name
        name = rng.choice(["my__robot", "robot_", "_robot", "9lives", "robôt", "a" * 41, "", "a-b", "a b"])
        lines = [f'name = "{name}"' if ln.startswith("name") else ln for ln in lines]
    elif kind == 6:  # a positive quantity zero, negative or absurd
        j, k = rng.choice([(j, k) for j, k in _keys(TABLE_I) if k in POSITIVE_KEYS])
        lines[j] = f"{k} = {rng.choice(['0', '-1.0', '1e300', '1e-300', '0.0'])}"
    elif kind == 7:  # truncated inside a line, or bytes that are not UTF-8 text
        text = "\n".join(lines)
        cut = rng.randrange(10, len(text) // 2)
        return rng.choice([text[:cut].rstrip() + " = [", text.encode("utf-16"),
                           text.encode()[:cut] + bytes([rng.randrange(128, 256)]) + b"\x00"])
    else:  # a bad [trajectory] table
        lines.append("[trajectory]")
        lines.append(rng.choice(["radius = -1.0", "omega = nan", "center = [1.0]", "phi = \"x\"", "speed = 1.0",
                                 "radius = " + "9" * 400, "center = [0.25, inf]"]))
    return "\n".join(lines) + "\n"


def mutate_study(rng: random.Random) -> str | bytes:
    lines = STUDY.splitlines()
    choices = [
        lambda: [ln for ln in lines if ln != "[grid]" and not ln.startswith("model_error")] + ["grid = 5"],
        lambda: ["random = " + rng.choice(["5", '"x"', "[1]"])] + [ln for ln in lines if ln != "[random]"
                                                                    and not ln.startswith("payload")],
        lambda: [ln if not ln.startswith("seed") else "seed = " + rng.choice(["1.5", "-1", "9" * 400, "true"])
                 for ln in lines],
        lambda: [ln if not ln.startswith("payload") else "payload = " + rng.choice(
                 ['["uniform", 0.0, inf]', '["uniform", 1.0, 0.0]', '["x", 1]', "5"]) for ln in lines],
        lambda: [ln if not ln.startswith("model_error") else "model_error = " + rng.choice(
                 ["[3.0]", "[]", "[nan]", "5", '["a"]', "[" + "9" * 400 + "]"]) for ln in lines],
        lambda: lines + [rng.choice(["unknown = 1", "[grid]\nnot_a_parameter = [1.0]", "[extra]\nx = 1"])],
        lambda: [ln if not ln.startswith("controllers") else "controllers = " + rng.choice(
                 ['["pid"]', "[]", '"smc"', "[1]"]) for ln in lines],
        lambda: [ln if not ln.startswith("friction_scale") else "friction_scale = " + rng.choice(
                 ["-1.0", "nan", '"x"', "9" * 400]) for ln in lines],
    ]
    if rng.random() < 0.1:
        return rng.choice([STUDY.encode("utf-16"), STUDY.encode()[:20] + b"\xff\x00", STUDY[:30] + " = ["])
    return "\n".join(rng.choice(choices)()) + "\n"


def mutate_gains(rng: random.Random) -> str | bytes:
    lines = GAINS.splitlines()
    i, key = rng.choice(_keys(GAINS))
    if key == "controller":
        lines[i] = "controller = " + rng.choice(['"pid"', "5", '""'])
    elif rng.random() < 0.2:
        lines.append(rng.choice(["unknown = 1.0", "[adapt]\nK0 = \"x\"", "[rbf]\nPhi = -1.0"]))
    else:
        lines[i] = f"{key} = {rng.choice(BAD_VALUES + ['-1.0', '[1.0, 2.0]'])}"
    return "\n".join(lines) + "\n"


def fuzz_cases(n: int, seed: int = 14) -> list[tuple[str, list[str], str | bytes]]:
    """``n`` (kind, argument list with FILE in place of the path, file content) cases."""
    rng = random.Random(seed)
    cases = []
    for k in range(n):
        kind = ("generate", "simulate", "simulate-gains", "sweep")[k % 4]
        if kind == "sweep":
            cases.append((kind, ["sweep", "--study", "FILE", "--runs", "4", "--workers", "1"], mutate_study(rng)))
        elif kind == "simulate-gains":
            cases.append((kind, ["simulate", "--gains", "FILE"], mutate_gains(rng)))
        else:
            cases.append((kind, [kind, "--geometry", "FILE"], mutate_geometry(rng)))
    return cases


def test_fuzz_1000_malformed_files(here: Path) -> None:
    cases = fuzz_cases(1000)
    failures = []
    for k, (kind, args, content) in enumerate(cases):
        path = write(here, f"case{k}.toml", content)
        argv = [path if a == "FILE" else a for a in args] + ["--out", f"out{k}"]
        status, lines = run(argv)
        ok = (status == 2 and len(lines) == 1 and lines[0].startswith(f"ansmc {args[0]}: error: ")
              and "Traceback" not in lines[0] and not (here / f"out{k}").exists())
        if not ok:
            failures.append((kind, content if isinstance(content, str) else content[:60], status, lines[-3:]))
        os.unlink(path)
    assert not failures, f"{len(failures)} of {len(cases)} malformed files not refused cleanly: {failures[:5]}"
    assert sorted(p.name for p in here.iterdir()) == []


def test_fuzz_as_real_processes(here: Path) -> None:
    for k, (kind, args, content) in enumerate(fuzz_cases(8, seed=41)):
        path = write(here, f"case{k}.toml", content)
        argv = [path if a == "FILE" else a for a in args] + ["--out", "out"]
        proc = subprocess.run([sys.executable, "-m", "ansmc", *argv], capture_output=True, text=True, env=ENV,
                              timeout=120)
        lines = proc.stderr.splitlines()
        assert proc.returncode == 2 and len(lines) == 1 and re.match(rf"ansmc {args[0]}: error: ", lines[0]), \
            (kind, content, proc.stderr)
        assert not (here / "out").exists()


def test_a_compiler_that_fails_is_one_line_exit_4(here: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("CC", "/bin/false")
    monkeypatch.setenv("ANSMC_CACHE", str(here / "cache"))
    status, lines = run(["simulate", "--backend", "c", "--duration", "1.5", "--out", "out"])
    assert (status, len(lines)) == (4, 1), lines
    assert lines[0].startswith("ansmc simulate: error: /bin/false") and "failed" in lines[0]
    assert not (here / "out").exists()
