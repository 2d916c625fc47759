"""The C code export (ansmc.codegen): strict C99, true single precision, documentation,
reproducibility and freshness of the committed generated/table_i."""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

import ansmc
from ansmc import Geometry
from ansmc.codegen import Group, render_group
from ansmc.codegen import docs
from ansmc.codegen import render_files
from ansmc.export import build_group, catalogue, generate, group_code, register_cli, render
from ansmc.codegen.cfloat import double_constructs, float_literal, to_single_precision
from ansmc.codegen.ctext import silence_unused_parameters
from ansmc.codegen.opcount import count_operations
from ansmc.errors import OutputError
from ansmc.outputs import MARK
from ansmc.runtime import CompilerNotFoundError, find_compiler

ROOT = Path(__file__).resolve().parents[1]
COMMITTED = ROOT / "generated" / "table_i"
STRICT = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic"]
SINGLE = ["-Wdouble-promotion", "-Wfloat-conversion"]


def _compiler() -> list[str] | None:
    try:
        return find_compiler()
    except CompilerNotFoundError:
        return None


CC = _compiler()
needs_cc = pytest.mark.skipif(CC is None, reason="needs a C compiler (cc, gcc or clang, or set CC)")


def _tree(root: Path) -> dict[str, bytes]:
    """Relative path -> bytes of every file under ``root``, build output and the output mark excluded."""
    return {p.relative_to(root).as_posix(): p.read_bytes() for p in sorted(root.rglob("*"))
            if p.is_file() and "build" not in p.relative_to(root).parts and p.name != MARK}


def _generate_both(out: Path) -> Path:
    geom = Geometry.table_i()
    for real in ("double", "float"):
        generate(geom, out, real)
    return out / geom.name


@pytest.fixture(scope="module")
def fresh(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A fresh generation of table_i in both precisions."""
    return _generate_both(tmp_path_factory.mktemp("gen"))


# ------------------------------------------------------------------ single precision
@pytest.mark.parametrize("value, text", [
    (0.2, "0.2f"), (1.0, "1.0f"), (10.0, "10.0f"), (-0.036, "0.036f"), (2.5, "2.5f"),
    (1e-9, "1.0e-09f"), (123456789.0, "1.2345679e+08f"), (0.0, "0.0f"),
    (0.43429448190325176, "0.4342945f"), (6.0742e-3, "0.0060742f"),
])
def test_float_literal_is_shortest_single_precision(value: float, text: str) -> None:
    assert float_literal(abs(value)) == text
    assert np.float32(float(text[:-1])) == np.float32(abs(value))


@pytest.mark.parametrize("value", [1e300, 1e-300, 5e-324])
def test_float_literal_rejects_unrepresentable_constants(value: float) -> None:
    with pytest.raises(ValueError, match="not representable in single precision"):
        float_literal(value)


def test_single_precision_rewrites_code_only() -> None:
    text = ('/* sin(1.5) in a comment, CasADi 3.8.2 */\n'
            'static const char* s = "pow(2.0, x)";\n'
            'a1=sin(a0); a2=atan2(a1,a0); a3=(1./a2); a4=2.5000000000000000e+00; a5=casadi_fabs(a4);\n'
            'a6=pow(a5,1e-3); a7=fmax(a6, .5); a8=arg[0]? arg[0][2] : 0; a9=1.5f; x=12;\n')
    single = to_single_precision(text)
    assert single.splitlines()[:2] == text.splitlines()[:2]
    assert single.splitlines()[2:] == [
        "a1=sinf(a0); a2=atan2f(a1,a0); a3=(1.0f/a2); a4=2.5f; a5=casadi_fabs(a4);",
        "a6=powf(a5,0.001f); a7=fmaxf(a6, 0.5f); a8=arg[0]? arg[0][2] : 0; a9=1.5f; x=12;",
    ]
    assert double_constructs(single) == []


def test_double_constructs_are_found() -> None:
    found = double_constructs("/* exp(1.0) */\na=exp(b);\nc=2.;\ndouble d;\ne=1e5;\nf=sinf(1.0f);\n")
    assert found == ["line 2: exp", "line 3: 2.", "line 4: double", "line 5: 1e5"]


@pytest.mark.parametrize("group", list(catalogue()))
def test_float_sources_have_no_double_left(group: str, table_i: Geometry) -> None:
    single, double = (group_code(table_i, group, real) for real in ("float", "double"))
    for text in (single.source, single.header):
        assert double_constructs(text) == []
    assert "#define casadi_real float" in single.source
    # Every double call became its float twin, one for one.
    for name in ("sin", "cos", "atan2", "sqrt", "exp", "pow", "fabs", "fmax"):
        assert len(re.findall(rf"(?<![\w.]){name}\(", double.source)) == \
            len(re.findall(rf"(?<![\w.]){name}f\(", single.source)), name


def test_unused_parameters_are_silenced_after_declarations() -> None:
    text = ("static int casadi_f0(const casadi_real** arg, casadi_real** res, casadi_int* iw, "
            "casadi_real* w, int mem) {\n  casadi_real a0, a1;\n  a0=arg[0]? arg[0][0] : 0;\n"
            "  if (res[0]!=0) res[0][0]=a0;\n  return 0;\n}\n\n"
            "CASADI_SYMBOL_EXPORT void f_release(int mem) {\n}\n"
            "CASADI_SYMBOL_EXPORT casadi_real f_default_in(casadi_int i) { return 0;}\n"
            "CASADI_SYMBOL_EXPORT int f_n_in(void) { return 1;}\n")
    assert silence_unused_parameters(text) == (
        "static int casadi_f0(const casadi_real** arg, casadi_real** res, casadi_int* iw, "
        "casadi_real* w, int mem) {\n  casadi_real a0, a1;\n  (void)iw;\n  (void)w;\n  (void)mem;\n"
        "  a0=arg[0]? arg[0][0] : 0;\n  if (res[0]!=0) res[0][0]=a0;\n  return 0;\n}\n\n"
        "CASADI_SYMBOL_EXPORT void f_release(int mem) {\n  (void)mem;\n}\n"
        "CASADI_SYMBOL_EXPORT casadi_real f_default_in(casadi_int i) { (void)i; return 0;}\n"
        "CASADI_SYMBOL_EXPORT int f_n_in(void) { return 1;}\n")


# ------------------------------------------------------------------ strict C
@needs_cc
@pytest.mark.parametrize("real", ["double", "float"])
def test_strict_compile(real: str, fresh: Path, tmp_path: Path) -> None:
    flags = STRICT + SINGLE  # -Wfloat-* are harmless in double and essential in float
    for source in sorted((fresh / real).glob("*.c")):
        run = subprocess.run([*CC, *flags, "-c", str(source), "-o", str(tmp_path / "x.o")],
                             capture_output=True, text=True)
        assert run.returncode == 0 and run.stderr == "", f"{source.name}:\n{run.stderr}"


@pytest.mark.skipif(shutil.which("make") is None or shutil.which("gcc") is None, reason="needs make and gcc")
def test_makefile_builds_both_libraries_and_the_example_runs(fresh: Path, tmp_path: Path) -> None:
    """``make check`` with gcc at the Makefile's own -O2, warnings as errors: the project's one
    optimised gcc build of every generated file (the warnings of gcc's flow analysis need the
    optimiser; test_component's CMake builds use the compilers' default -O0)."""
    folder = tmp_path / fresh.name                      # a copy of the module's generation, built here
    shutil.copytree(fresh, folder, ignore=shutil.ignore_patterns("build"))
    run = subprocess.run(["make", "-C", str(folder), "check", "CC=gcc", "WERROR=-Werror"],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "warning" not in (run.stdout + run.stderr).lower(), run.stderr[-3000:]
    assert "-Werror -O2 -c" in run.stdout
    for real in ("double", "float"):
        assert (folder / "build" / f"libansmc_table_i_{real}.a").stat().st_size > 0
        assert f"./build/example_{real}" in run.stdout


@needs_cc
@pytest.mark.skipif(shutil.which("cmake") is None, reason="needs cmake")
def test_cmake_snippet_builds_with_add_subdirectory(fresh: Path, tmp_path: Path) -> None:
    (tmp_path / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.13)\nproject(app C)\n"
        f"add_subdirectory({fresh.as_posix()} ansmc)\n"
        f"add_executable(app {(fresh / 'example.c').as_posix()})\n"
        "target_link_libraries(app PRIVATE ansmc_table_i_float)\n")
    env = {**os.environ, "CC": CC[0]}
    for cmd in (["cmake", "-S", ".", "-B", "b"], ["cmake", "--build", "b"], ["./b/app"]):
        run = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, env=env)
        assert run.returncode == 0, f"{cmd}: {run.stdout}{run.stderr}"


@needs_cc
def test_headers_of_two_precisions_do_not_mix(fresh: Path, tmp_path: Path) -> None:
    main = tmp_path / "main.c"
    main.write_text('#include "double/ansmc_model.h"\n#include "float/ansmc_smc.h"\nint main(void) { return 0; }\n')
    run = subprocess.run([*CC, *STRICT, f"-I{fresh}", "-c", str(main), "-o", str(tmp_path / "main.o")],
                         capture_output=True, text=True)
    assert run.returncode != 0 and "included together with a double header" in run.stderr


def test_no_heap_no_mutable_state_only_math_h() -> None:
    files = _tree(COMMITTED)
    assert files, f"{COMMITTED} is empty: run `ansmc codegen`"
    for rel, data in files.items():
        text = data.decode()
        assert not re.search(r"\b(malloc|calloc|realloc|free)\b", text), rel
        if not rel.endswith((".c", ".h")) or rel == "example.c":
            continue
        if rel.startswith("float/"):
            assert double_constructs(text) == [], rel
        includes = re.findall(r"#include\s*([<\"][^>\"]+[>\"])", text)
        allowed = {"<math.h>", f'"{Path(rel).stem}.h"'}
        if Path(rel).stem.startswith("ansmc_ctrl_"):  # the component: its model and law, NULL, uint32_t
            allowed |= {"<stddef.h>", "<stdint.h>", '"ansmc_model.h"', f'"ansmc_{Path(rel).stem[11:]}.h"'}
        assert set(includes) <= allowed, (rel, includes)
        for line in text.splitlines():
            if line.startswith("static ") and "(" not in line:  # file-scope data, not a function
                assert line.startswith("static const "), (rel, line)


# ------------------------------------------------------------------ documentation
def test_every_file_has_the_banner(fresh: Path, table_i: Geometry) -> None:
    for rel, data in _tree(fresh).items():
        if rel == ".gitignore":
            continue
        head = data.decode()[:1000]
        for needle in ("GENERATED FILE, DO NOT EDIT", f"ansmc {ansmc.__version__}",
                       f"CasADi {ca.__version__}", f"Geometry: {table_i.name}", table_i.content_hash):
            assert needle in head, (rel, needle)
        if rel.endswith((".c", ".h")) and "/" in rel:
            assert f"Precision: {rel.split('/')[0]}" in head, rel


@pytest.mark.parametrize("group", list(catalogue()))
def test_header_documents_and_declares_every_function(group: str, table_i: Geometry) -> None:
    code = group_code(table_i, group, "float")
    for fn in code.functions:
        f, w = fn.function, fn.work
        block = code.header[code.header.index(f"/*\n * {fn.symbol}: "):]
        block = block[:block.index(f"int {fn.symbol}(")]
        for i in range(f.n_in()):
            shape = f"{f.size1_in(i)}x{f.size2_in(i)}"
            assert re.search(rf"arg\[{i}\] {f.name_in(i)} +{shape} .*\[.+\]", block), (fn.symbol, i)
        for i in range(f.n_out()):
            assert re.search(rf"res\[{i}\] {f.name_out(i)} +{f.size1_out(i)}x{f.size2_out(i)} ", block)
        assert f"SZ_ARG {w.sz_arg}, SZ_RES {w.sz_res}, SZ_IW {w.sz_iw}, SZ_W {w.sz_w}" in block
        assert f"Operations: {fn.ops.total} = " in block
        assert f"int {fn.symbol}(const float** arg, float** res, int* iw, float* w, int mem);" in code.header
        assert f"#define {fn.symbol}_SZ_ARG {w.sz_arg}\n" in code.header
    readme = render(table_i, "double", [group])["README.md"]
    assert all(f"`{fn.symbol}`" in readme for fn in code.functions)


def test_operation_counts_and_sizes_match_the_c(table_i: Geometry) -> None:
    code = group_code(table_i, "model", "double")
    for fn in code.functions:
        f = fn.function
        body = re.search(rf"/\* {fn.symbol}:.*?\*/\nstatic int casadi_f\d+\(.*?\n}}\n", code.source, re.S).group()
        statements = len(re.findall(r"^  a\d+=", body, re.M))
        n_const = sum(f.instruction_id(k) == ca.OP_CONST for k in range(f.n_instructions()))
        n_input = sum(f.instruction_id(k) == ca.OP_INPUT for k in range(f.n_instructions()))
        assert statements == fn.ops.total + n_const + n_input  # one C statement per SX instruction
        declared = re.findall(r"^  casadi_real (.*);$", body, re.M)
        assert sum(len(d.split(",")) for d in declared) == fn.work.n_locals
        assert (fn.work.sz_arg, fn.work.sz_res) == (f.sz_arg(), f.sz_res())
        assert fn.ops == count_operations(f)
    mm = next(fn for fn in code.functions if fn.name == "mass_matrix")
    assert mm.ops.math_calls == 5 and dict(mm.ops.by_op)["sqrt"] == 3  # 3 leg IKs, one sin/cos of phi


# ------------------------------------------------------------------ reproducible, fresh
def test_regeneration_is_byte_identical_across_processes(fresh: Path, tmp_path: Path) -> None:
    """Another process, of another string-hash seed than this one, generates the same bytes as the
    module's generation in this process (a second subprocess generated table_i a third time)."""
    code = ("import sys; from ansmc import Geometry; from ansmc.export import generate\n"
            "for real in ('double', 'float'): generate(Geometry.table_i(), sys.argv[1], real)\n")
    seed = "12345" if os.environ.get("PYTHONHASHSEED") == "0" else "0"      # this process's is random, or set
    env = {**os.environ, "PYTHONHASHSEED": seed}
    subprocess.run([sys.executable, "-c", code, str(tmp_path / "b")], env=env, check=True)
    a, b = _tree(fresh), _tree(tmp_path / "b" / "table_i")
    assert a == b
    for rel, data in a.items():
        text = data.decode()
        assert str(tmp_path) not in text and "/home/" not in text and "/tmp" not in text, rel
        assert not re.search(r"\b(19|20)\d\d-\d\d-\d\d\b|\d\d:\d\d:\d\d", text), rel


def test_shared_files_do_not_depend_on_the_precision(table_i: Geometry) -> None:
    double, single = render(table_i, "double"), render(table_i, "float")
    shared = [rel for rel in double if "/" not in rel]
    assert shared == [rel for rel in single if "/" not in rel]
    assert all(double[rel] == single[rel] for rel in shared)


def test_committed_generated_code_is_fresh(fresh: Path) -> None:
    committed, now = _tree(COMMITTED), _tree(fresh)
    stale = sorted(rel for rel in committed.keys() | now.keys() if committed.get(rel) != now.get(rel))
    assert not stale, f"generated/table_i is stale in {stale}: run `ansmc codegen` and commit"


# ------------------------------------------------------------------ API and CLI
def test_generate_removes_its_stale_files_and_never_the_users(tmp_path: Path, table_i: Geometry) -> None:
    folder = generate(table_i, tmp_path, "float")
    assert folder == tmp_path / "table_i" / "float"
    (folder / "ansmc_old_group.c").write_text("/*\n * ansmc_old_group.c: GENERATED FILE, DO NOT EDIT. ...\n */\n")
    (folder / "main.c").write_text("int main(void) { return 0; }\n")          # the user's
    generate(table_i, tmp_path, "float", groups=["smc"])
    assert sorted(p.name for p in folder.iterdir()) == ["ansmc_smc.c", "ansmc_smc.h", "main.c"]
    assert not (tmp_path / "table_i" / "example.c").exists()  # it needs the model group
    assert "ansmc_model" not in (tmp_path / "table_i" / "Makefile").read_text()


def test_generate_stops_before_writing_over_a_file_of_the_users(tmp_path: Path, table_i: Geometry) -> None:
    (tmp_path / "table_i").mkdir()
    (tmp_path / "table_i" / "Makefile").write_text("all:\n\tcc main.c\n")
    with pytest.raises(OutputError, match=r"table_i/Makefile exists and ansmc did not generate it: move it away"):
        generate(table_i, tmp_path, "float", groups=["smc"])
    assert sorted(p.name for p in (tmp_path / "table_i").iterdir()) == ["Makefile"]
    (tmp_path / "a_file").write_text("not a folder\n")
    with pytest.raises(OutputError, match=r"a_file is a file, not a folder: pass another output folder"):
        generate(table_i, tmp_path / "a_file", "float", groups=["smc"])


def test_a_new_group_needs_its_docs(monkeypatch: pytest.MonkeyPatch, table_i: Geometry) -> None:
    X = ca.SX.sym("X", 3)
    f = ca.Function("pose_norm", [X], [ca.norm_2(X)], ["X"], ["T"])
    extra = Group({"pose_norm": f})
    with pytest.raises(KeyError, match="add it to ansmc.codegen.docs.FUNCTIONS"):
        render_group(table_i, "extra", "double", extra)
    monkeypatch.setitem(docs.FUNCTIONS, "pose_norm", "a test function")
    files = render_files(table_i, "float", {"model": build_group(table_i, "model"), "extra": extra})
    assert "int ansmc_table_i_pose_norm(const float** arg" in files["float/ansmc_extra.h"]
    assert "sqrtf(" in files["float/ansmc_extra.c"]


def test_unknown_group_and_precision(table_i: Geometry) -> None:
    with pytest.raises(ValueError, match="unknown group 'nope'; available: model, smc"):
        render(table_i, "double", ["nope"])
    with pytest.raises(ValueError, match="unknown precision 'half'"):
        render(table_i, "half", ["model"])


def test_cli_codegen(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    parser = argparse.ArgumentParser(prog="ansmc")
    register_cli(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(["codegen", "--out", str(tmp_path), "--real", "float",
                              "--geometry", str(ROOT / "examples" / "geometries" / "asymmetric.toml")])
    assert args.run(args) == 0
    out = capsys.readouterr().out
    name = Geometry.from_toml(ROOT / "examples" / "geometries" / "asymmetric.toml").name
    assert f"wrote {tmp_path / name / 'float'}/: ansmc_ansmc_itsm.c" in out
    assert "README.md" in out and not (tmp_path / name / "double").exists()
    defaults = parser.parse_args(["codegen"])
    assert (defaults.real, defaults.out, defaults.geometry) == ("both", "generated", None)
