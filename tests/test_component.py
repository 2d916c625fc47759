"""The controller component (generated/<robot>/<real>/ansmc_ctrl_<controller>.[ch]).

- Its kernel against the laws it is built from (CasADi, no C).
- 100,000 hostile measurements and references (tests/component_hostile.c) through ``step`` in
  both precisions on the host, and the same cases on the emulated Cortex-M4F: every call
  returns, the torque is finite and saturated, a rejected sample leaves the learned state bit
  for bit, returns the safe torque and latches the right reason, reset() recovers, and (host)
  finite inputs within the limits raise no FE_INVALID, FE_DIVBYZERO or FE_OVERFLOW.
- A consumer CMake project outside the repo builds against the installed package with GCC and
  clang, float and double, with no warning under the strict flags.
- ``ansmc generate`` of a non-paper robot writes a component that works for that robot.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from ansmc.codegen.component import control_function
from ansmc.controllers import Controller, get, make_controller, names, with_overrides
from ansmc.controllers.library.computed_torque import ComputedTorqueGains
from ansmc.controllers.library.super_twisting import SuperTwistingGains
from ansmc.controllers.tunable import gain_vector, tunable_fields, tunable_step
from ansmc.derive.casadi_model import model_functions
from ansmc.geometry import Geometry

ROOT = Path(__file__).resolve().parents[1]
GEN = ROOT / "generated" / "table_i"
FIRMWARE = ROOT / "firmware"
HOSTILE = Path(__file__).with_name("component_hostile.c")
STRICT = ["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Wconversion", "-Wdouble-promotion", "-Wshadow"]
OPT = ["-O2", "-ffp-contract=off", "-fno-math-errno"]
FIELDS = ("cases", "failures", "ok", "measurement", "reference", "fk", "pose", "output", "recovered",
          "fenv_cases", "fenv_flagged")
M4F = ["-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16"]
PAPER = ("smc", "ansmc_pid", "ansmc_itsm")
#: The controllers the hostile program knows (-DCTRL_<NAME>): every listed one.
HOSTILE_CONTROLLERS = (*PAPER, "computed_torque", "super_twisting")
M4F_APT = "gcc-arm-none-eabi libnewlib-arm-none-eabi binutils-arm-none-eabi qemu-system-arm"


# ------------------------------------------------------------------ the kernel
def _step_args(ctrl: Controller, rng: np.random.Generator) -> list[object]:
    args: list[object] = [rng.normal(size=ctrl.step.size_in(i)) for i in range(ctrl.step.n_in())]
    args[6] = np.diag(rng.uniform(0.03, 0.07, 3)) + 0.01 * rng.normal(size=(3, 3))
    args[8] = 1e-3
    return args


#: Gains other than the defaults, every tunable field changed (computed_torque: with the
#: friction model of eq. 31, the term its defaults leave out of the compiled-in law).
CHANGED = {
    "computed_torque": ComputedTorqueGains(kp=(90.0, 100.0, 110.0), kd=(18.0, 21.0, 22.0), viscous=(2.0, 1.5, 2.5),
                                           coulomb=(0.01, 0.02, 0.0)),
    "super_twisting": SuperTwistingGains(c=(8.0, 10.0, 12.0), H=(4.0, 5.0, 6.0), k1=(4.0, 4.5, 5.0), k2=(9.0, 9.9, 11.0)),
}


@pytest.mark.parametrize("name", names())
def test_tunable_step_is_the_step_at_its_gains(name: str) -> None:
    ctrl, tunable = make_controller(name), tunable_step(name)
    assert tunable.size_in("gains") == (3 * len(get(name).tunable), 1)
    rng = np.random.default_rng(1)
    for _ in range(20):
        args = _step_args(ctrl, rng)
        for a, b in zip(ctrl.step(*args), tunable(*args, gain_vector(name, ctrl.gains))):
            assert np.array_equal(np.asarray(a), np.asarray(b))  # the same operations


@pytest.mark.parametrize("name", sorted(CHANGED))
def test_tunable_step_at_other_gains_is_their_step(name: str) -> None:
    """Built at the defaults, given other gains at run time: the step built with those gains."""
    changed, tunable = make_controller(name, CHANGED[name]), tunable_step(name)
    rng = np.random.default_rng(4)
    for _ in range(20):
        args = _step_args(changed, rng)
        want = changed.step(*args)
        for a, b in zip(want, tunable(*args, gain_vector(name, CHANGED[name]))):
            np.testing.assert_allclose(np.asarray(b), np.asarray(a), rtol=1e-13, atol=1e-13)
        assert not np.allclose(np.asarray(want[0]), np.asarray(make_controller(name).step(*args)[0]))


@pytest.mark.parametrize("name", PAPER)
def test_kernel_is_the_law_on_the_scaled_model(name: str) -> None:
    geom = Geometry.table_i()
    ctrl, model = make_controller(name), model_functions(geom)
    kernel = control_function(geom, name, ctrl.gains)
    rng = np.random.default_rng(2)
    home = np.asarray(geom.home)
    for _ in range(20):
        X = home + rng.uniform(-0.02, 0.02, 3)
        theta_a = np.asarray(model["ik"](X)[0]).ravel()
        dtheta_a, theta_d, dtheta_d, ddtheta_d = (rng.normal(size=3) for _ in range(4))
        xc = ctrl.initial_state() + 0.1 * rng.normal(size=ctrl.n_state)
        k = 0.9
        M, C = (np.asarray(v) for v in model["mass_and_coriolis"](X, dtheta_a))
        want = ctrl.step(xc, theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a, k * M, k * C, 1e-3)
        got = kernel(X, theta_a, dtheta_a, theta_d, dtheta_d, ddtheta_d, xc, 1e-3, gain_vector(name, ctrl.gains), k)
        for a, b in zip(want, got[:4]):
            np.testing.assert_allclose(np.asarray(b), np.asarray(a), rtol=1e-12, atol=1e-12)
        cos_p = np.asarray(got[4]).ravel()
        assert np.all(np.abs(cos_p) < 1.0) and 0.0 < float(got[5]) <= 1.0


# ------------------------------------------------------------------ run-time gains in the compiled component
_GAINS_MAIN = """#include <stdio.h>
#include <stdlib.h>
#include "ansmc_ctrl_@NAME@.h"

/* argv: theta_a, dtheta_a, theta_d, dtheta_d, ddtheta_d (3 each), then a tunable field's index
   (-1: none) and its three values. Prints init's status, or per step: status, pose, torque. */
int main(int argc, char** argv) {
  static @BASE@_t ctx;
  @BASE@_params_t p;
  ansmc_table_i_ctrl_measurement_t m;
  ansmc_table_i_ctrl_reference_t r;
  double v[15], tau[3];
  int i, k, field, status;
  if (argc != 20) return 1;
  for (i = 0; i < 15; ++i) v[i] = strtod(argv[1 + i], NULL);
  field = atoi(argv[16]);
  @BASE@_defaults(&p);
  for (i = 0; i < 3; ++i) {
    const double x = strtod(argv[17 + i], NULL);
    switch (field) {
@CASES@
      default: break;
    }
    m.theta_a[i] = v[i]; m.dtheta_a[i] = v[3 + i];
    r.theta_d[i] = v[6 + i]; r.dtheta_d[i] = v[9 + i]; r.ddtheta_d[i] = v[12 + i];
  }
  status = @BASE@_init(&ctx, &p);
  printf("init %d\\n", status);
  for (k = 0; k < 2 && status == ANSMC_CTRL_OK; ++k) {
    const ansmc_table_i_ctrl_telemetry_t* tm;
    status = @BASE@_step(&ctx, &m, &r, tau);
    tm = @BASE@_telemetry(&ctx);
    printf("%d %.17g %.17g %.17g %.17g %.17g %.17g\\n", status, tm->X[0], tm->X[1], tm->X[2], tau[0], tau[1], tau[2]);
  }
  return 0;
}
"""


@pytest.fixture(scope="module")
def gains_program(tmp_path_factory: pytest.TempPathFactory, host_sources):
    """``name -> run(field, values)``: the double component of ``name`` built with a small main that
    sets one run-time gain before init (built once per controller)."""
    built: dict[str, Path] = {}
    gen = GEN / "double"

    def program(name: str) -> Path:
        if name not in built:
            cases = "\n".join(f"      case {k}: p.gains.{path.rsplit('.', 1)[-1]}[i] = x; break;"
                               for k, path in enumerate(tunable_fields(name)))
            folder = tmp_path_factory.mktemp(f"gains_{name}")
            main = folder / "main.c"
            main.write_text(_GAINS_MAIN.replace("@NAME@", name).replace("@BASE@", f"ansmc_table_i_{name}_ctrl")
                            .replace("@CASES@", cases))
            exe = folder / "gains"
            build = subprocess.run(["cc", *STRICT, "-Werror", *OPT, f"-I{gen}", str(main), *host_sources(gen, name), "-lm",
                                    "-o", str(exe)], capture_output=True, text=True)
            assert build.returncode == 0, build.stderr
            built[name] = exe
        return built[name]

    def run(name: str, inputs: list[np.ndarray], field: int, values: tuple[float, ...]) -> list[list[float]]:
        args = [repr(float(x)) for v in inputs for x in v] + [str(field)] + [repr(float(x)) for x in values]
        proc = subprocess.run([str(program(name)), *args], capture_output=True, text=True, timeout=60, check=True)
        return [[float(x) for x in line.split()[1:]] if line.startswith("init") else [float(x) for x in line.split()]
                for line in proc.stdout.splitlines()]

    return run


def _inputs(geom: Geometry, rng: np.random.Generator) -> list[np.ndarray]:
    X = np.asarray(geom.home) + rng.uniform(-0.01, 0.01, 3)
    theta_a = np.asarray(model_functions(geom)["ik"](X)[0]).ravel()
    return [theta_a, rng.normal(size=3), theta_a + 0.05 * rng.normal(size=3), rng.normal(size=3), rng.normal(size=3)]


@pytest.mark.parametrize("name", sorted(CHANGED))
def test_a_run_time_gain_of_the_compiled_component_is_that_gain(gains_program, name: str) -> None:
    """Each tunable field of a baseline set in the C parameters before init: two steps of the compiled
    component give the torques of ``make_controller(name, gains with that field).step`` at the
    component's pose estimate (and differ from the defaults' torques)."""
    geom, model = Geometry.table_i(), model_functions(Geometry.table_i())
    rng = np.random.default_rng(5)
    for k, path in enumerate(tunable_fields(name)):
        value = getattr(CHANGED[name], path)
        inputs = _inputs(geom, rng)
        theta_a, dtheta_a, theta_d, dtheta_d, ddtheta_d = inputs
        changed = make_controller(name, with_overrides(get(name).gains(), {path: ",".join(map(repr, value))}))
        got, default = gains_program(name, inputs, k, value), gains_program(name, inputs, -1, value)
        assert got[0] == [0.0] and [row[0] for row in got[1:]] == [0.0, 0.0], got
        xc = changed.initial_state()
        for row, row_default in zip(got[1:], default[1:]):
            X, tau = np.array(row[1:4]), np.array(row[4:7])
            M, C = (np.asarray(v) for v in model["mass_and_coriolis"](X, dtheta_a))
            want, xc_next, _, _ = changed.step(xc, theta_d, dtheta_d, ddtheta_d, theta_a, dtheta_a, 0.9 * M, 0.9 * C,
                                               1e-3)
            np.testing.assert_allclose(tau, np.asarray(want).ravel(), rtol=1e-12, atol=1e-12, err_msg=path)
            xc = np.asarray(xc_next).ravel()
        # the gain acts: at the first step, or (k2, the rate of the state) at the second
        assert max(abs(a - b) for a, b in zip(got[2][4:], default[2][4:])) > 1e-6, (path, got, default)


@pytest.mark.parametrize(("name", "path", "value", "fault"), [
    ("computed_torque", "kp", (0.0, 100.0, 100.0), 2),          # kp positive (positive_per_joint)
    ("computed_torque", "viscous", (0.0, 0.0, 0.0), 0),          # friction non-negative: 0 is the default
    ("computed_torque", "coulomb", (0.01, -0.01, 0.0), 2),
    ("computed_torque", "kd", (20.0, float("nan"), 20.0), 2),
    ("super_twisting", "k2", (9.9, 9.9, 0.0), 2),
    ("super_twisting", "c", (10.0, float("inf"), 10.0), 2),
])
def test_init_accepts_the_gains_its_gains_class_accepts(gains_program, name: str, path: str,
                                                       value: tuple[float, ...], fault: int) -> None:
    """``init`` rejects a run-time gain (ANSMC_CTRL_FAULT_PARAMS) exactly where the gains class raises."""
    inputs = _inputs(Geometry.table_i(), np.random.default_rng(6))
    out = gains_program(name, inputs, tunable_fields(name).index(path), value)
    assert out[0] == [float(fault)], out
    raises = False
    try:
        with_overrides(get(name).gains(), {path: ",".join(map(repr, value))})
    except ValueError:
        raises = True
    assert raises == (fault != 0)


# ------------------------------------------------------------------ hostile inputs
def _result(stdout: str) -> dict[str, int]:
    lines = [line for line in stdout.splitlines() if line.startswith("R ")]
    assert len(lines) == 1, stdout[-2000:]
    return dict(zip(FIELDS, map(int, lines[0].split()[1:])))


def _check(r: dict[str, int], out: str, cases: int = 100_000) -> None:
    assert r["cases"] == cases and r["failures"] == 0, out[-3000:]
    # every kind of outcome occurred: accepted, both input rejections, and recoveries
    assert r["ok"] > cases // 50 and r["measurement"] > cases // 4 and r["reference"] > cases // 4, r
    assert r["recovered"] > cases // 200, r
    assert sum(r[k] for k in ("ok", "measurement", "reference", "fk", "pose", "output")) == cases


def _controller_flag(name: str) -> list[str]:
    return [] if name == "ansmc_itsm" else [f"-DCTRL_{name.upper()}"]


def _sources(gen: Path, name: str, model: Path | None = None) -> list[str]:
    """The component's C of controller ``name`` in ``gen``; ``model``: the model's object instead of its C."""
    return [str(gen / f"ansmc_ctrl_{name}.c"), str(model or gen / "ansmc_model.c"), str(gen / f"ansmc_{name}.c")]


@pytest.fixture(scope="module")
def host_sources(tmp_path_factory: pytest.TempPathFactory):
    """``(gen, name) ->`` :func:`_sources` for the host, the model compiled once per folder.

    Compiled alone the model is the same object as in one ``cc`` command with the program and
    the controller: the -D flags of those commands (the controller, FENV_CHECK, the non-paper
    robot's names and precision, CASES) are names the model's C never reads (checked here). A
    build of the 150 kB model per controller and precision was 1 CPU s each, 14 of them.
    """
    built: dict[Path, Path] = {}

    def sources(gen: Path, name: str) -> list[str]:
        if gen not in built:
            model = [gen / "ansmc_model.c", gen / "ansmc_model.h"]
            read = [macro for path in model for macro in ("CTRL_", "FENV", "ANSMC_FN", "ANSMC_ROBOT", "CASES")
                    if macro in path.read_text()]
            assert not read, f"the model's C reads {read}: compile it with each program's flags"
            obj = tmp_path_factory.mktemp("model") / "ansmc_model.o"
            build = subprocess.run(["cc", *STRICT, "-Werror", *OPT, f"-I{gen}", "-c", str(model[0]), "-o", str(obj)],
                                   capture_output=True, text=True)
            assert build.returncode == 0, build.stderr
            built[gen] = obj
        return _sources(gen, name, built[gen])

    return sources


def _host_run(tmp_path: Path, gen: Path, name: str, extra: list[str], sources) -> tuple[dict[str, int], str]:
    exe = tmp_path / "hostile"
    build = subprocess.run(["cc", *STRICT, "-Werror", *OPT, f"-I{gen}", *_controller_flag(name), *extra,
                            str(HOSTILE), *sources(gen, name), "-lm", "-o", str(exe)], capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    run = subprocess.run([str(exe)], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout[-3000:]
    return _result(run.stdout), run.stdout


@pytest.mark.parametrize("name", HOSTILE_CONTROLLERS)
@pytest.mark.parametrize("real", ["float", "double"])
def test_hostile_inputs_on_the_host(tmp_path: Path, real: str, name: str, host_sources) -> None:
    r, out = _host_run(tmp_path, GEN / real, name, ["-DFENV_CHECK"], host_sources)
    _check(r, out)
    assert r["fenv_cases"] == 10_000 and r["fenv_flagged"] == 0, out[-2000:]


def _m4f_tools() -> None:
    missing = [t for t in ("arm-none-eabi-gcc", "qemu-system-arm") if shutil.which(t) is None]
    if missing:
        pytest.skip(f"missing {', '.join(missing)}: apt-get install -y {M4F_APT}")


@pytest.mark.parametrize("real", ["float", "double"])
def test_hostile_inputs_on_the_emulated_m4f(tmp_path: Path, real: str, host_sources) -> None:
    """The same cases on QEMU mps2-an386: the same outcome, case for case counted."""
    _m4f_tools()
    gen, port = GEN / real, FIRMWARE / "port"
    elf = tmp_path / "hostile.elf"
    build = subprocess.run(
        ["arm-none-eabi-gcc", *STRICT, "-Werror", *OPT, *M4F, '-DPORT_NAME="m4f"', "-DPORT_INSTR_PER_TICK_NUM=40u",
         "-DPORT_INSTR_PER_TICK_DEN=1u", f"-I{FIRMWARE / 'include'}", f"-I{gen}",
         str(port / "cortex-m" / "startup.c"), str(port / "cortex-m" / "port_cortex_m.c"),
         str(port / "common" / "stack_paint.c"), str(port / "cortex-m" / "dadd_fix.c"), str(HOSTILE),
         *_sources(gen, "ansmc_itsm"), "-nostartfiles", "-T", str(port / "m4f" / "mps2_an386.ld"),
         f"-L{port / 'cortex-m'}", "-Wl,--gc-sections", "-Wl,--wrap=__aeabi_dadd,--wrap=__aeabi_dsub,--wrap=__aeabi_drsub",
         "--specs=rdimon.specs", "-lm", "-o", str(elf)], capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    run = subprocess.run(["qemu-system-arm", "-M", "mps2-an386", "-nographic", "-monitor", "none", "-serial", "none",
                          "-semihosting-config", "enable=on,target=native", "-kernel", str(elf)],
                         capture_output=True, text=True, timeout=900)
    assert run.returncode == 0, run.stdout[-3000:]
    target = _result(run.stdout)
    _check(target, run.stdout)
    host, _ = _host_run(tmp_path, gen, "ansmc_itsm", [], host_sources)
    assert target == host  # the same outcome counts on both


# ------------------------------------------------------------------ a consumer project
_CONSUMER_CMAKE = """cmake_minimum_required(VERSION 3.13)
project(consumer C)
find_package(ansmc_table_i 0.1 REQUIRED)
foreach(real float double)
  add_executable(app_${real} main.c)
  target_link_libraries(app_${real} PRIVATE ansmc_table_i::${real})
  target_compile_options(app_${real} PRIVATE @FLAGS@ -Werror)
endforeach()
"""

_CONSUMER_MAIN = """#include <stdio.h>
#include "ansmc_ctrl_ansmc_itsm.h"

/* Hold the home pose for 100 samples: every step accepted, the torques finite. */
int main(void) {
  static ansmc_table_i_ansmc_itsm_ctrl_t ctrl;
  ansmc_table_i_ansmc_itsm_ctrl_params_t p;
  ansmc_table_i_ctrl_measurement_t m;
  ansmc_table_i_ctrl_reference_t r;
  ANSMC_TABLE_I_REAL tau[3];
  int i, k;
  ansmc_table_i_ansmc_itsm_ctrl_defaults(&p);
  if (ansmc_table_i_ansmc_itsm_ctrl_init(&ctrl, &p) != ANSMC_CTRL_OK) return 1;
  {
    const ANSMC_TABLE_I_REAL* arg[ansmc_table_i_ik_SZ_ARG];
    ANSMC_TABLE_I_REAL* res[ansmc_table_i_ik_SZ_RES];
    arg[0] = p.X0;
    res[0] = m.theta_a;
    res[1] = 0;
    if (ansmc_table_i_ik(arg, res, 0, 0, 0) != ANSMC_STATUS_OK) return 2;
  }
  for (i = 0; i < 3; ++i) {
    m.dtheta_a[i] = 0;
    r.theta_d[i] = m.theta_a[i];
    r.dtheta_d[i] = 0;
    r.ddtheta_d[i] = 0;
  }
  for (k = 0; k < 100; ++k) {
    if (ansmc_table_i_ansmc_itsm_ctrl_step(&ctrl, &m, &r, tau) != ANSMC_CTRL_OK) return 3;
  }
  printf("%s %s %d\\n", ANSMC_TABLE_I_VERSION, ANSMC_TABLE_I_GEOMETRY_SHA256, (int)sizeof tau[0]);
  return 0;
}
"""


def _cmake(*args: str, cwd: Path | None = None) -> str:
    proc = subprocess.run(["cmake", *args], capture_output=True, text=True, cwd=cwd)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return proc.stdout + proc.stderr


@pytest.mark.parametrize("cc", ["gcc", "clang"])
def test_consumer_cmake_project_builds_against_the_installed_package(tmp_path: Path, cc: str) -> None:
    if shutil.which("cmake") is None or shutil.which(cc) is None:
        pytest.skip(f"missing cmake or {cc}: apt-get install -y cmake {cc}")
    # The commands the package's README gives (no build type: the compiler's own default, -O0).
    # The warnings an optimiser adds (gcc's flow analysis at -O2) are test_codegen's Makefile build.
    prefix = tmp_path / "prefix"
    out = _cmake("-S", str(GEN), "-B", str(tmp_path / "pkg"), f"-DCMAKE_C_COMPILER={cc}", "-DANSMC_WERROR=ON")
    out += _cmake("--build", str(tmp_path / "pkg"), "--verbose")
    out += _cmake("--install", str(tmp_path / "pkg"), "--prefix", str(prefix))
    app = tmp_path / "app"
    app.mkdir()
    (app / "CMakeLists.txt").write_text(_CONSUMER_CMAKE.replace("@FLAGS@", " ".join(STRICT)))
    (app / "main.c").write_text(_CONSUMER_MAIN)
    out += _cmake("-S", str(app), "-B", str(app / "build"), f"-DCMAKE_C_COMPILER={cc}",
                  f"-DCMAKE_PREFIX_PATH={prefix}")
    out += _cmake("--build", str(app / "build"), "--verbose")
    assert "warning" not in out.lower(), [line for line in out.splitlines() if "warning" in line.lower()][:10]
    assert "-Wconversion" in out and "-Werror" in out  # the strict flags were on, for the package and the app
    geom = Geometry.table_i()
    for real, size in (("float", 4), ("double", 8)):
        run = subprocess.run([str(app / "build" / f"app_{real}")], capture_output=True, text=True, check=True)
        assert run.stdout.split() == ["0.1.0", geom.content_hash, str(size)]


# ------------------------------------------------------------------ another robot
def test_generate_writes_the_component_of_a_non_paper_robot(tmp_path: Path, host_sources) -> None:
    geometry = ROOT / "examples" / "geometries" / "asymmetric.toml"
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src") + os.pathsep + os.environ.get("PYTHONPATH", "")}
    proc = subprocess.run([sys.executable, "-m", "ansmc", "generate", "--geometry", str(geometry), "--out",
                           str(tmp_path / "robot"), "--real", "float"], capture_output=True, text=True, env=env)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    gen = tmp_path / "robot" / "generated" / "asymmetric" / "float"
    for name in PAPER:
        assert (gen / f"ansmc_ctrl_{name}.c").is_file() and (gen / f"ansmc_ctrl_{name}.h").is_file()
    header = (gen / "ansmc_ctrl_ansmc_itsm.h").read_text()
    assert "ansmc_asymmetric_ansmc_itsm_ctrl_step(" in header
    assert re.search(r"GEOMETRY_SHA256 \"" + Geometry.from_toml(geometry).content_hash, (gen / "ansmc_model.h").read_text())
    r, out = _host_run(tmp_path, gen, "ansmc_itsm", ["-DANSMC_FN(name)=ansmc_asymmetric_##name", "-DANSMC_ROBOT_REAL=float",
                                                        "-DANSMC_ROBOT_FLOAT", "-DCASES=20000"], host_sources)
    _check(r, out, cases=20_000)


@pytest.mark.parametrize("flag", ["-ffast-math", "-ffinite-math-only"])
def test_fast_math_is_refused_with_the_reason(tmp_path: Path, flag: str) -> None:
    for source in (GEN / "float" / "ansmc_ctrl_ansmc_itsm.c", GEN / "float" / "ansmc_model.c"):
        proc = subprocess.run(["cc", "-std=c99", flag, f"-I{source.parent}", "-c", str(source), "-o",
                               str(tmp_path / "x.o")], capture_output=True, text=True)
        assert proc.returncode != 0 and "would fold to constants" in proc.stderr, proc.stderr[-500:]
