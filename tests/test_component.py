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
from ansmc.controllers import make_controller
from ansmc.controllers.tunable import gain_vector, tunable_step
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
PAPER = ("smc", "ansmc_pid", "ansmc_itsm")  # the hostile program knows these three
M4F_APT = "gcc-arm-none-eabi libnewlib-arm-none-eabi binutils-arm-none-eabi qemu-system-arm"


# ------------------------------------------------------------------ the kernel
@pytest.mark.parametrize("name", PAPER)
def test_tunable_step_is_the_step_at_its_gains(name: str) -> None:
    ctrl, tunable = make_controller(name), tunable_step(name)
    rng = np.random.default_rng(1)
    for _ in range(20):
        args = [rng.normal(size=ctrl.step.size_in(i)) for i in range(ctrl.step.n_in())]
        args[6] = np.diag(rng.uniform(0.03, 0.07, 3)) + 0.01 * rng.normal(size=(3, 3))
        args[8] = 1e-3
        for a, b in zip(ctrl.step(*args), tunable(*args, gain_vector(ctrl.gains))):
            assert np.array_equal(np.asarray(a), np.asarray(b))  # the same operations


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
        got = kernel(X, theta_a, dtheta_a, theta_d, dtheta_d, ddtheta_d, xc, 1e-3, gain_vector(ctrl.gains), k)
        for a, b in zip(want, got[:4]):
            np.testing.assert_allclose(np.asarray(b), np.asarray(a), rtol=1e-12, atol=1e-12)
        cos_p = np.asarray(got[4]).ravel()
        assert np.all(np.abs(cos_p) < 1.0) and 0.0 < float(got[5]) <= 1.0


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


def _sources(gen: Path, name: str) -> list[str]:
    return [str(gen / f"ansmc_ctrl_{name}.c"), str(gen / "ansmc_model.c"), str(gen / f"ansmc_{name}.c")]


def _host_run(tmp_path: Path, gen: Path, name: str, extra: list[str]) -> tuple[dict[str, int], str]:
    exe = tmp_path / "hostile"
    build = subprocess.run(["cc", *STRICT, "-Werror", *OPT, f"-I{gen}", *_controller_flag(name), *extra,
                            str(HOSTILE), *_sources(gen, name), "-lm", "-o", str(exe)], capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    run = subprocess.run([str(exe)], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout[-3000:]
    return _result(run.stdout), run.stdout


@pytest.mark.parametrize("name", PAPER)
@pytest.mark.parametrize("real", ["float", "double"])
def test_hostile_inputs_on_the_host(tmp_path: Path, real: str, name: str) -> None:
    r, out = _host_run(tmp_path, GEN / real, name, ["-DFENV_CHECK"])
    _check(r, out)
    assert r["fenv_cases"] == 10_000 and r["fenv_flagged"] == 0, out[-2000:]


def _m4f_tools() -> None:
    missing = [t for t in ("arm-none-eabi-gcc", "qemu-system-arm") if shutil.which(t) is None]
    if missing:
        pytest.skip(f"missing {', '.join(missing)}: apt-get install -y {M4F_APT}")


@pytest.mark.parametrize("real", ["float", "double"])
def test_hostile_inputs_on_the_emulated_m4f(tmp_path: Path, real: str) -> None:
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
    host, _ = _host_run(tmp_path, gen, "ansmc_itsm", [])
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
    prefix = tmp_path / "prefix"
    out = _cmake("-S", str(GEN), "-B", str(tmp_path / "pkg"), f"-DCMAKE_C_COMPILER={cc}", "-DANSMC_WERROR=ON",
                 "-DCMAKE_BUILD_TYPE=Release")
    out += _cmake("--build", str(tmp_path / "pkg"), "--verbose")
    out += _cmake("--install", str(tmp_path / "pkg"), "--prefix", str(prefix))
    app = tmp_path / "app"
    app.mkdir()
    (app / "CMakeLists.txt").write_text(_CONSUMER_CMAKE.replace("@FLAGS@", " ".join(STRICT)))
    (app / "main.c").write_text(_CONSUMER_MAIN)
    out += _cmake("-S", str(app), "-B", str(app / "build"), f"-DCMAKE_C_COMPILER={cc}",
                  f"-DCMAKE_PREFIX_PATH={prefix}", "-DCMAKE_BUILD_TYPE=Release")
    out += _cmake("--build", str(app / "build"), "--verbose")
    assert "warning" not in out.lower(), [line for line in out.splitlines() if "warning" in line.lower()][:10]
    assert "-Wconversion" in out and "-Werror" in out  # the strict flags were on, for the package and the app
    geom = Geometry.table_i()
    for real, size in (("float", 4), ("double", 8)):
        run = subprocess.run([str(app / "build" / f"app_{real}")], capture_output=True, text=True, check=True)
        assert run.stdout.split() == ["0.1.0", geom.content_hash, str(size)]


# ------------------------------------------------------------------ another robot
def test_generate_writes_the_component_of_a_non_paper_robot(tmp_path: Path) -> None:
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
                                                        "-DANSMC_ROBOT_FLOAT", "-DCASES=20000"])
    _check(r, out, cases=20_000)


@pytest.mark.parametrize("flag", ["-ffast-math", "-ffinite-math-only"])
def test_fast_math_is_refused_with_the_reason(tmp_path: Path, flag: str) -> None:
    for source in (GEN / "float" / "ansmc_ctrl_ansmc_itsm.c", GEN / "float" / "ansmc_model.c"):
        proc = subprocess.run(["cc", "-std=c99", flag, f"-I{source.parent}", "-c", str(source), "-o",
                               str(tmp_path / "x.o")], capture_output=True, text=True)
        assert proc.returncode != 0 and "would fold to constants" in proc.stderr, proc.stderr[-500:]
