"""Text of the generated files other than CasADi's C: banners, headers, README, build files."""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path

import casadi as ca

from ansmc.version import __version__
from ansmc.geometry import Geometry
from ansmc.kinematics import PARALLEL_THRESHOLD, SERIAL_THRESHOLD

from . import docs, guards
from .spec import INT_TYPE, POINTER_SIZE_MCU, PRECISIONS, GeneratedFunction, GroupCode

__all__ = ["banner", "c_comment", "header", "readme", "makefile", "cmake", "example", "hash_comment"]

_PRECISION = {
    "double": "double (casadi_real = double, casadi_int = int).",
    "float": "float, true single precision (casadi_real = float, casadi_int = int; float math "
             "functions sinf, cosf, expf, sqrtf, powf, atan2f... and f-suffixed literals).",
}

# Warning flags every generated file compiles clean under with GCC and clang (the tests add
# -Werror; the build files do not force it on a consumer).
STRICT_FLAGS = "-std=c99 -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Wshadow"

OPERATION_COUNT = (
    "Operations are counted on CasADi's SX algorithm, from which the C is transcribed one "
    "statement per instruction: one per instruction, excluding input reads, output writes "
    "and constant loads; 'arithmetic' is + - * / negation, x*x, 2*x; 'math' are <math.h> "
    "routines (sin, cos, atan2, exp, sqrt, pow...); 'other' are comparisons, selections, "
    "fabs, fmax and sign."
)


#: What the first line of every generated file says after its name.
GENERATED = "GENERATED FILE, DO NOT EDIT."


def banner(geom: Geometry, file: str, real: str | None = None) -> list[str]:
    """The lines every generated file starts with (without comment markers)."""
    lines = [
        f"{file}: {GENERATED} Regenerate with `ansmc codegen [--geometry FILE]`.",
        f"Generator: ansmc {__version__} (ansmc.codegen) with CasADi {ca.__version__}.",
        f"Geometry: {geom.name}, content hash sha256:{geom.content_hash}.",
    ]
    if real is not None:
        lines.append(f"Precision: {_PRECISION[real]}")
    return lines


#: Files that ansmc 0.1.0 wrote before they carried the banner.
_UNMARKED = {".gitignore": b"build/\n"}


def is_generated(path: Path) -> bool:
    """Whether the file ``path`` starts with the banner of a file ansmc generated (so ansmc may
    replace or remove it; a file of the user's never is).

    Examples
    --------
    >>> from pathlib import Path
    >>> from ansmc.codegen.templates import is_generated
    >>> _ = Path("ansmc_model.c").write_text("/*\\n * ansmc_model.c: GENERATED FILE, DO NOT EDIT. Regenerate ...\\n */\\n")
    >>> _ = Path("main.c").write_text("int main(void) { return 0; }\\n")
    >>> is_generated(Path("ansmc_model.c")), is_generated(Path("main.c")), is_generated(Path("absent.c"))
    (True, False, False)
    """
    try:
        with path.open("rb") as f:
            head = f.read(256)
    except OSError:
        return False
    return f"{path.name}: {GENERATED}" in head.decode("utf-8", "replace") or head == _UNMARKED.get(path.name)


def c_comment(lines: list[str]) -> str:
    """A C block comment of ``lines``."""
    body = "\n".join(f" * {line}".rstrip() for line in lines)
    return f"/*\n{body}\n */\n"


def hash_comment(lines: list[str]) -> str:
    """A ``#`` comment block (Makefile, CMake) of ``lines``."""
    return "".join(f"# {line}".rstrip() + "\n" for line in lines)


def _shape(sp: ca.Sparsity) -> str:
    return f"{sp.size1()}x{sp.size2()}"


def _arguments(fn: GeneratedFunction) -> list[str]:
    f = fn.function
    rows = [("arg", i, f.name_in(i), f.sparsity_in(i)) for i in range(f.n_in())]
    rows += [("res", i, f.name_out(i), f.sparsity_out(i)) for i in range(f.n_out())]
    lines = []
    for kind, i, name, sp in rows:
        meaning, units = docs.argument(name)
        order = ", column-major" if sp.size1() > 1 and sp.size2() > 1 else ""
        lines.append(f"  {kind}[{i}] {name:<10} {_shape(sp):<5} {meaning} [{units}{order}]")
    return lines


def _work(fn: GeneratedFunction, real: str) -> str:
    w = fn.work
    del real
    return (f"Work: SZ_ARG {w.sz_arg}, SZ_RES {w.sz_res}, SZ_IW {w.sz_iw}, SZ_W {w.sz_w}"
            f"{' (iw, w may be NULL)' if w.sz_iw == w.sz_w == 0 else ''}.")


def _statuses(fn: GeneratedFunction, quote: str = "") -> str:
    """The statuses one function can return."""
    if not fn.checked:
        return (f"{quote}ANSMC_STATUS_OK{quote} always: no checks (the controller component checks its "
                "inputs and outputs; call it through the component)")
    return ", ".join(f"{quote}{s.macro}{quote}" for s in guards.statuses_of(fn.function))


def _function_block(fn: GeneratedFunction, real: str) -> str:
    s, t = fn.symbol, real
    lines = [f"{s}: {docs.function(fn.name)}.", "", *_arguments(fn), "", _work(fn, real),
             f"Operations: {fn.ops.summary()}.", f"Returns: {_statuses(fn)}."]
    w = fn.work
    decl = [
        f"#define {s}_SZ_ARG {w.sz_arg}",
        f"#define {s}_SZ_RES {w.sz_res}",
        f"#define {s}_SZ_IW {w.sz_iw}",
        f"#define {s}_SZ_W {w.sz_w}",
        f"int {s}(const {t}** arg, {t}** res, {INT_TYPE}* iw, {t}* w, int mem);",
        f"int {s}_work({INT_TYPE}* sz_arg, {INT_TYPE}* sz_res, {INT_TYPE}* sz_iw, {INT_TYPE}* sz_w);",
        f"int {s}_work_bytes({INT_TYPE}* sz_arg, {INT_TYPE}* sz_res, {INT_TYPE}* sz_iw, {INT_TYPE}* sz_w);",
        f"{INT_TYPE} {s}_n_in(void);",
        f"{INT_TYPE} {s}_n_out(void);",
        f"const char* {s}_name_in({INT_TYPE} i);",
        f"const char* {s}_name_out({INT_TYPE} i);",
        f"const {INT_TYPE}* {s}_sparsity_in({INT_TYPE} i);",
        f"const {INT_TYPE}* {s}_sparsity_out({INT_TYPE} i);",
        f"{t} {s}_default_in({INT_TYPE} i);",
        f"int {s}_checkout(void);",
        f"void {s}_release(int mem);",
        f"void {s}_incref(void);",
        f"void {s}_decref(void);",
    ]
    return c_comment(lines) + "\n".join(decl) + "\n"


def real_macro(prefix: str) -> str:
    """Name of the macro that every header of one build defines as its real type."""
    return f"{prefix.upper()}REAL"


def header(geom: Geometry, code: GroupCode) -> str:
    """The header of a group: banner, calling convention, each function documented and declared."""
    t, ip = code.real, code.info_prefix
    other = next(r for r in PRECISIONS if r != t)
    guard = f"{ip.upper()}{t.upper()}_H"
    convention = [
        "",
        f"Group {code.group!r}: {', '.join(fn.symbol for fn in code.functions)}.",
        "",
        "Calling convention (CasADi's), for every function f below:",
        f"  int f(const {t}** arg, {t}** res, {INT_TYPE}* iw, {t}* w, int mem);",
        "arg[i] points to input i and res[i] to output i, each a dense array; matrices are",
        "column-major (M[i + 3*j] is M_ij). A NULL arg[i] reads as zeros; a NULL res[i] is not",
        "written. No output may overlap an input or another output (the code writes outputs while it",
        "still reads inputs: xc and xc_next must be distinct buffers, for instance). arg and res have",
        "room for f_SZ_ARG and f_SZ_RES pointers; iw and w are caller-owned",
        "work arrays of f_SZ_IW ints and f_SZ_W reals. mem: pass 0.",
        "Returns a status, ANSMC_STATUS_OK (0) on success (codes below). Each f checks, in order:",
        "its inputs finite; an input X (platform pose; not fk_step's iterate) reachable and clear",
        "of both singularities; fk's residual at most ANSMC_FK_TOLERANCE; its outputs finite. When",
        "the inputs are rejected nothing is evaluated and every output is NaN; otherwise the",
        "outputs are as computed.",
        "No heap, no mutable static state: reentrant, and safe to call from an interrupt.",
    ]
    if code.documentation:
        convention += ["", *code.documentation]
    parts = [
        c_comment(banner(geom, f"{code.stem}.h", t) + convention),
        f"#ifndef {guard}\n#define {guard}\n\n",
        "#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n",
        "/* The real type of this build. One translation unit sees one precision. */\n",
        f"#ifdef {code.prefix.upper()}{other.upper()}\n",
        f"#error \"{code.stem}.h ({t}) included together with a {other} header of {geom.name}\"\n",
        "#endif\n",
        f"#define {code.prefix.upper()}{t.upper()} 1\n",
        f"#define {real_macro(code.prefix)} {t}\n\n",
        "/* The ansmc version that generated this file and the content hash of the robot's geometry. */\n",
        f"#ifndef {code.prefix.upper()}VERSION\n",
        f"#define {code.prefix.upper()}VERSION \"{__version__}\"\n",
        f"#define {code.prefix.upper()}GEOMETRY_SHA256 \"{geom.content_hash}\"\n",
        "#endif\n\n",
        guards.status_block(t), "\n",
        "/* The CasADi version, and sizeof(casadi_int), sizeof(casadi_real) of this file. */\n",
        f"void {ip}casadi_version(int* major, int* minor, int* patch);\n",
        f"int {ip}casadi_int_size(void);\n",
        f"int {ip}casadi_real_size(void);\n",
    ]
    parts += ["\n" + _function_block(fn, t) for fn in (*code.functions, *code.support)]
    parts.append(f"\n#ifdef __cplusplus\n}} /* extern \"C\" */\n#endif\n\n#endif /* {guard} */\n")
    return "".join(parts)


def _signature(fn: GeneratedFunction) -> str:
    f = fn.function
    ins = ", ".join(f"{f.name_in(i)}[{_shape(f.sparsity_in(i))}]" for i in range(f.n_in()))
    outs = ", ".join(f"{f.name_out(i)}[{_shape(f.sparsity_out(i))}]" for i in range(f.n_out()))
    return f"({ins}) → ({outs})"


def _table(code: GroupCode) -> list[str]:
    lines = [
        "| C function | arguments → results | SZ_ARG, SZ_RES, SZ_IW, SZ_W | caller arrays, B (32-bit) "
        "| operations (arith + math + other) |",
        "|---|---|---|---|---|",
    ]
    for fn in code.functions:
        w, ops = fn.work, fn.ops
        caller = " / ".join(str(w.caller_bytes(r)) for r in PRECISIONS)
        lines.append(f"| `{fn.symbol}` | {_signature(fn)} | {w.sz_arg}, {w.sz_res}, {w.sz_iw}, {w.sz_w} "
                     f"| {caller} | {ops.total} ({ops.arithmetic} + {ops.math_calls} + {ops.other}) |")
    return lines


def _argument_list(codes: list[GroupCode]) -> list[str]:
    names: dict[str, None] = {}
    for code in codes:
        for fn in code.functions:
            f = fn.function
            for name in [*f.name_in(), *f.name_out()]:
                names[name] = None
    return [f"- `{name}`: {docs.argument(name)[0]} [{docs.argument(name)[1]}]" for name in names]


def _component_section(prefix: str, components: Sequence[str]) -> list[str]:
    if not components:
        return []
    name = components[-1]
    base = f"{prefix}{name}_ctrl"
    return [
        "## Controller component",
        "",
        "What firmware links and calls from its timer interrupt: `ansmc_ctrl_<controller>.h`, `.c` "
        f"({', '.join(f'`{c}`' for c in components)}), plain C99, no heap, the context owned by the "
        "caller. Pick the controller by the header you include and the precision by the library you "
        f"link (`{prefix.rstrip('_')}::float` or `::double`). For `{name}`:",
        "",
        "```c",
        f'#include "ansmc_ctrl_{name}.h"',
        "",
        f"static {base}_t ctrl;                 /* caller-owned context */",
        "",
        "void setup(void) {",
        f"  {base}_params_t p;",
        f"  {base}_defaults(&p);               /* gains, xc0, h, limits: see the header */",
        "  p.tau_max[0] = p.tau_max[1] = p.tau_max[2] = 2.0;  /* N m: your motors' */",
        f"  if ({base}_init(&ctrl, &p) != ANSMC_CTRL_OK) {{ /* a parameter is out of range */ }}",
        "}",
        "",
        "void timer_isr(void) {                  /* at 1 / p.h */",
        f"  {prefix}ctrl_measurement_t m;       /* theta_a (rad), dtheta_a (rad/s) */",
        f"  {prefix}ctrl_reference_t r;         /* theta_d, dtheta_d, ddtheta_d from your trajectory */",
        f"  {real_macro(prefix)} tau[3];          /* N m; float or double as the library */",
        "  read_encoders(&m); next_reference(&r);",
        f"  if ({base}_step(&ctrl, &m, &r, tau) != ANSMC_CTRL_OK) {{ /* tau is p.tau_safe; see telemetry */ }}",
        "  drive_motors(tau);",
        "}",
        "```",
        "",
        "- **Step**: measurement and reference checked (finite, |theta| <= theta_limit, rates and "
        "accelerations within their limits), the pose by a warm-started Newton FK step (`fk_step`; "
        "the first step after `init`/`reset` iterates from `X0`, at most 20 steps), "
        "`model_scale * (M, C)` by `mass_and_coriolis` (which rejects unreachable and near-singular "
        "poses), the angle error wrapped to [-pi, pi) by a bounded formula, the law with the gains "
        "as data (`<controller>_tunable_step`), its outputs checked, then the state committed and "
        "the torque saturated to +-`tau_max`.",
        "- **Faults**: anything rejected leaves the controller state and the pose estimate bit for "
        "bit as they were, returns `tau_safe` (zero by default) and latches an `ANSMC_CTRL_FAULT_*` "
        "reason (`ansmc_ctrl_fault_string`; telemetry `.status` holds the generated function's "
        "`ANSMC_STATUS_*`) until `reset()`. Every step takes bounded time for every input bit pattern.",
        "- **Parameters are data**: the gains (`.gains`: those the controller declares tunable, "
        "`ControllerType.tunable`, listed with their units in the header), the initial state `xc0`, "
        "`model_scale`, `h`, torque limits, input ranges and the FK cold-start pose `X0`; `defaults()` "
        "gives those this folder was generated with, and `init()` takes a gain of the sign its gains "
        "class takes (positive; non-negative for computed_torque's friction model). The rest is "
        "compiled in (ITSM exponents and eps, RBF width and centres, computed_torque's hold: each "
        "header says which): regenerate to change it.",
        "- **Floating point**: IEEE semantics required (`-ffast-math` / `-ffinite-math-only` are an "
        "`#error`). On finite inputs within the limits no divide-by-zero, invalid or overflow flag is "
        "raised (the tests check with `fetestexcept`); inexact and underflow can be.",
        "- **Reference**: the caller's. The paper's circle (eq. 30) is a separate generated unit in the "
        "firmware (`firmware/gen/<real>/ansmc_reference.c`).",
        "",
    ]


def readme(geom: Geometry, codes: list[GroupCode], with_example: bool, components: Sequence[str] = ()) -> str:
    """README.md of ``generated/<name>/``: build, call, precision, and every function's API.

    ``codes`` are the groups of one precision; the sizes are the same in both.
    """
    prefix = codes[0].prefix
    lib = f"lib{prefix}"
    home = ", ".join(repr(v) for v in geom.home)
    example_call = [
        "For example the mass matrix at the home pose:",
        "",
        "```c",
        '#include "ansmc_model.h"',
        "",
        f"double X[3] = {{{home}}};  /* m, m, rad */",
        "double M[9];                 /* kg m^2, M[i + 3*j] is M_ij */",
        f"const double* arg[{prefix}mass_matrix_SZ_ARG] = {{X}};",
        f"double* res[{prefix}mass_matrix_SZ_RES] = {{M}};",
        f"{prefix}mass_matrix(arg, res, 0, 0, 0);  /* SZ_IW = SZ_W = 0: no work arrays */",
        "```",
        "",
        "`example.c` does more (IK, FK, dynamics) and checks the results.",
    ] if with_example else []
    lines = [
        f"# Generated C code of the `{geom.name}` robot",
        "",
        *[f"> {line}" for line in banner(geom, "README.md")],
        "",
        "Plain C99 from the CasADi functions of `ansmc`: no heap, no mutable static state, caller-owned "
        "work arrays, only `<math.h>`; clean under",
        f"`{STRICT_FLAGS}`, in both precisions.",
        "",
        "## Files",
        "",
        "| file | content |",
        "|---|---|",
        *[f"| `double/{code.stem}.c`, `.h`; `float/{code.stem}.c`, `.h` | group `{code.group}`: "
          f"{', '.join(fn.name for fn in code.functions)} |" for code in codes],
        "| `Makefile` | static libraries `build/" + lib + "double.a`, `build/" + lib + "float.a` |",
        *[f"| `double/ansmc_ctrl_{c}.c`, `.h`; `float/...` | the {c} controller component (below) |"
          for c in components],
        "| `CMakeLists.txt` | targets `" + prefix.rstrip("_") + "::float`, `::double`; `install()` and a "
        "package config for `find_package(" + prefix.rstrip("_") + ")` |",
        *(["| `example.c` | calls IK, FK, M and the dynamics; `make check` builds and runs it |"]
          if with_example else []),
        "",
        "## Build",
        "",
        "```sh",
        "make                 # both precisions, with the strict flags above",
        "make CC=arm-none-eabi-gcc AR=arm-none-eabi-ar \\",
        "     CFLAGS='-O2 -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16' float",
        *(["make check           # build and run example.c in both precisions"] if with_example else []),
        "```",
        "",
        "`WERROR=-Werror` makes the warnings errors (not the default: a consumer's compiler may warn "
        "where these did not).",
        "",
        f"From CMake: `add_subdirectory(<this folder>)`, or install it (`cmake -S . -B build && cmake "
        f"--build build && cmake --install build --prefix DIR`) and `find_package({prefix.rstrip('_')} "
        f"REQUIRED)`; then `target_link_libraries(app PRIVATE {prefix.rstrip('_')}::float)` (or `::double`). "
        "Link one precision only: both define the same symbols. The math library (`-lm`) comes with "
        f"the target. Each header defines `{prefix.upper()}VERSION` and `{prefix.upper()}GEOMETRY_SHA256`.",
        "",
        "## Calling a function",
        "",
        f"Every C symbol starts with `{prefix}` (the geometry's name), followed by the CasADi function's "
        "name, so several robots can be linked into one program. Every function has CasADi's signature:",
        "",
        "```c",
        "int f(const casadi_real** arg, casadi_real** res, int* iw, casadi_real* w, int mem);",
        "```",
        "",
        "`arg[i]` points to input *i* and `res[i]` to output *i*, dense arrays, matrices column-major "
        "(`M[i + 3*j]` is M_ij; a NumPy array passes as `A.ravel(order=\"F\")`). A NULL input reads as "
        "zeros; a NULL output is skipped. `arg` and `res` need room for `f_SZ_ARG` and `f_SZ_RES` "
        "pointers; `iw` and `w` are work arrays of `f_SZ_IW` ints and `f_SZ_W` reals, owned by the "
        "caller (all zero here: the SX code keeps its intermediate values in local variables, listed "
        "below as stack). `mem` is 0; the return value is a status (next section). Each header documents "
        "its functions: arguments, shapes, units, work sizes, operation counts and statuses.",
        "",
        "## Status codes",
        "",
        "Every function checks its inputs and outputs and returns `ANSMC_STATUS_OK` (0) or the first "
        "problem found, in this order: its inputs finite; an input `X` (a platform pose; not "
        "`fk_step`'s, a Newton iterate) reachable and "
        "clear of both singularity types (by the model's `pose_margins`, the thresholds of "
        "`ansmc.kinematics.check_pose`); `fk`'s residual at most `ANSMC_FK_TOLERANCE`; its outputs "
        "finite. When the inputs are rejected nothing is evaluated and every output is set to NaN; "
        "otherwise the outputs are as computed. The controller and closed-loop steps take matrices "
        "and states, not poses: they check finiteness only (a comparison per real). Every header "
        "defines the codes, the thresholds and `ansmc_status_string(status)` (one include guard, "
        "`ANSMC_STATUS_H`).",
        "",
        "| code | macro | meaning |",
        "|---|---|---|",
        *[f"| {st.code} | `{st.macro}` | {st.meaning.replace('|', chr(92) + '|')} |" for st in guards.STATUSES],
        "",
        f"Thresholds: `ANSMC_SERIAL_THRESHOLD` = {SERIAL_THRESHOLD} (min \\|sin θp\\| of a leg), "
        f"`ANSMC_PARALLEL_THRESHOLD` = {PARALLEL_THRESHOLD} (min inverse condition number of the "
        "dimensionless platform Jacobian), `ANSMC_FK_TOLERANCE` = "
        + " / ".join(f"{guards.FK_TOLERANCE[r]:g}" for r in PRECISIONS) + " rad (double / float).",
        "",
        *example_call,
        "",
        *_component_section(prefix, components),
        "## Precision",
        "",
        "- `double/`: `casadi_real` is `double`, the code CasADi writes (with `casadi_int` = `int`).",
        "- `float/`: true single precision: `casadi_real` is `float`, every math call is the float "
        "routine (`sinf`, `cosf`, `expf`, `sqrtf`, `powf`, `atan2f`, `fabsf`, `fmaxf`...) and every "
        "constant a float literal (`0.2f`), so nothing is promoted to double (CasADi alone changes "
        "only the typedef). It compiles clean under `-Wdouble-promotion -Wfloat-conversion`. Its "
        "results agree with the double build to 1e-5 relative (checked by the tests on 1000 random "
        "inputs per function).",
        f"- Each header defines `{real_macro(prefix)}` as its real type, and `{prefix.upper()}DOUBLE` or "
        f"`{prefix.upper()}FLOAT`: including headers of both precisions in one file is an `#error`.",
        "",
        "## Functions",
        "",
        "Sizes: the caller's arrays in bytes on a 32-bit MCU "
        f"({POINTER_SIZE_MCU}-byte pointers and ints; double / float). Stack depths depend on the "
        "compiler and target: `ansmc mcu` measures them (`-fstack-usage` over the call graph).",
        "",
        OPERATION_COUNT,
        "",
    ]
    for code in codes:
        lines += [f"### Group `{code.group}` (`{code.stem}.h`)", "", *_table(code), ""]
        for note in code.notes:
            lines += [note, ""]
        lines += [f"- `{fn.symbol}`: {docs.function(fn.name)}. Returns {_statuses(fn, '`')}."
                  for fn in code.functions]
        lines.append("")
    lines += ["## Arguments", "", *_argument_list(codes), ""]
    return "\n".join(lines)


def makefile(geom: Geometry, codes: list[GroupCode], with_example: bool, extra: Sequence[str] = ()) -> str:
    """GNU Makefile: a static library per precision (the groups and the ``extra`` stems)."""
    prefix = codes[0].prefix
    lines = [
        hash_comment(banner(geom, "Makefile") + [
            "",
            f"make: build/lib{prefix}double.a and build/lib{prefix}float.a;",
            "make double / make float: one of them; CC, AR and CFLAGS as usual, e.g.",
            "make CC=arm-none-eabi-gcc AR=arm-none-eabi-ar CFLAGS='-O2 -mcpu=cortex-m4 -mthumb "
            "-mfloat-abi=hard -mfpu=fpv4-sp-d16' float",
        ]).rstrip("\n"),
        "",
        "CFLAGS ?= -O2",
        f"STRICT := {STRICT_FLAGS}",
        "# WERROR=-Werror turns the warnings into errors (the project's tests do; off by default).",
        "WERROR ?=",
        f"STEMS := {' '.join([*(code.stem for code in codes), *extra])}",
        "",
        ".PHONY: all double float clean" + (" check" if with_example else ""),
        "all: double float",
        *[f"{real}: build/lib{prefix}{real}.a" for real in PRECISIONS],
        "",
        *[f"build/lib{prefix}{real}.a: $(STEMS:%=build/{real}/%.o)" for real in PRECISIONS],
        "build/%.a:",
        "\t$(RM) $@",
        "\t$(AR) rcs $@ $^",
        "",
        "build/%.o: %.c %.h",
        "\t@mkdir -p $(@D)",
        "\t$(CC) $(STRICT) $(WERROR) $(CFLAGS) -c $< -o $@",
        "",
    ]
    if with_example:
        lines += [
            "check: " + " ".join(f"build/example_{real}" for real in PRECISIONS),
            *[f"\t./build/example_{real}" for real in PRECISIONS],
            "",
            *[f"build/example_{real}: example.c build/lib{prefix}{real}.a\n"
              f"\t$(CC) $(STRICT) $(WERROR) $(CFLAGS) -I{real} $< build/lib{prefix}{real}.a -lm -o $@"
              for real in PRECISIONS],
            "",
        ]
    lines += ["clean:", "\t$(RM) -r build", ""]
    return "\n".join(lines)


def _cmake_version() -> str:
    """``__version__`` as CMake's numeric ``major.minor.patch`` (suffixes dropped)."""
    parts = re.findall(r"\d+", __version__.split("+")[0])[:3]
    return ".".join([*parts, *["0"] * (3 - len(parts))])


def cmake(geom: Geometry, codes: list[GroupCode], extra: Sequence[str] = ()) -> str:
    """CMakeLists.txt: a library per precision, ``install()`` and a package config.

    ``add_subdirectory(<folder>)`` or, once installed, ``find_package(ansmc_<name>)``;
    either way the targets are ``ansmc_<name>::float`` and ``ansmc_<name>::double``.
    """
    pkg = codes[0].prefix.rstrip("_")
    stems = [*(code.stem for code in codes), *extra]
    flags = STRICT_FLAGS.replace("-std=c99 ", "")
    lines = [
        hash_comment(banner(geom, "CMakeLists.txt") + [
            "",
            "A library per precision: targets " + f"{pkg}::float and {pkg}::double. Either",
            "  add_subdirectory(<this folder>)",
            "or build and install it (cmake -S . -B build && cmake --build build && cmake --install build",
            "--prefix DIR), then in the application's CMakeLists.txt",
            f"  find_package({pkg} REQUIRED)   # with CMAKE_PREFIX_PATH=DIR",
            f"then target_link_libraries(app PRIVATE {pkg}::float)   # or {pkg}::double, not both.",
            "The warning flags apply to these sources only; -DANSMC_WERROR=ON makes them errors.",
        ]).rstrip("\n"),
        "",
        "cmake_minimum_required(VERSION 3.13)",
        f"project({pkg} VERSION {_cmake_version()} LANGUAGES C)",
        f'option(ANSMC_WERROR "Treat the warnings of the {pkg} sources as errors" OFF)',
        "include(GNUInstallDirs)",
        "include(CMakePackageConfigHelpers)",
        "",
        "foreach(real double float)",
        f"  set(target {pkg}_${{real}})",
        "  add_library(${target} STATIC",
        *[f"    ${{real}}/{stem}.c" for stem in stems],
        "  )",
        f"  add_library({pkg}::${{real}} ALIAS ${{target}})",
        "  set_target_properties(${target} PROPERTIES EXPORT_NAME ${real} C_STANDARD 99",
        "                        C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)",
        "  target_include_directories(${target} PUBLIC",
        "    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${real}>",
        f"    $<INSTALL_INTERFACE:${{CMAKE_INSTALL_INCLUDEDIR}}/{pkg}/${{real}}>)",
        '  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")',
        f"    target_compile_options(${{target}} PRIVATE {flags})",
        "    if(ANSMC_WERROR)",
        "      target_compile_options(${target} PRIVATE -Werror)",
        "    endif()",
        "  endif()",
        "  if(NOT MSVC)",
        "    target_link_libraries(${target} PUBLIC m)",
        "  endif()",
        f"  install(TARGETS ${{target}} EXPORT {pkg}Targets",
        "          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})",
        "  install(FILES",
        *[f"    ${{real}}/{stem}.h" for stem in stems],
        f"    DESTINATION ${{CMAKE_INSTALL_INCLUDEDIR}}/{pkg}/${{real}})",
        "endforeach()",
        "",
        f"install(EXPORT {pkg}Targets NAMESPACE {pkg}:: DESTINATION ${{CMAKE_INSTALL_LIBDIR}}/cmake/{pkg})",
        f'file(WRITE "${{CMAKE_CURRENT_BINARY_DIR}}/{pkg}Config.cmake"',
        f'     "include(\\"\\${{CMAKE_CURRENT_LIST_DIR}}/{pkg}Targets.cmake\\")\\n")',
        f'write_basic_package_version_file("${{CMAKE_CURRENT_BINARY_DIR}}/{pkg}ConfigVersion.cmake"',
        "                                 COMPATIBILITY SameMinorVersion)",
        f'install(FILES "${{CMAKE_CURRENT_BINARY_DIR}}/{pkg}Config.cmake" "${{CMAKE_CURRENT_BINARY_DIR}}/{pkg}ConfigVersion.cmake"',
        f"        DESTINATION ${{CMAKE_INSTALL_LIBDIR}}/cmake/{pkg})",
        "",
    ]
    return "\n".join(lines)


_EXAMPLE = """
#include "ansmc_model.h"

/* The real type of the headers included: the same program builds in both precisions. */
typedef @REAL@ real;

/* Largest |a[i] - b[i]| / max(|b[i]|, 1). */
static real max_error(const real* a, const real* b, int n) {
  real worst = 0;
  int i;
  for (i = 0; i < n; ++i) {
    real d = a[i] - b[i], scale = b[i] < 0 ? -b[i] : b[i];
    d = d < 0 ? -d : d;
    d = scale > 1 ? d / scale : d;
    worst = d > worst ? d : worst;
  }
  return worst;
}

int main(void) {
  /* The home pose (x, y, phi) in m, m, rad, and a start 1 cm and 0.05 rad away. */
  const real X_home[3] = {@HOME@};
  const real X_guess[3] = {@GUESS@};
  const real dtheta_a[3] = {(real)0.5, (real)-0.3, (real)0.2};   /* rad/s */
  const real tau[3] = {(real)0.1, (real)-0.2, (real)0.05};       /* N m */
  const real tol = (real)1e-4;
  real theta_a[3], theta_p[3], X[3], residual, M[9], Mt[9], ddtheta_a[3], tau_back[3];
  int i, j;

  /* Inverse kinematics of the home pose, then forward kinematics back from X_guess. */
  {
    const real* arg[@P@ik_SZ_ARG] = {X_home};
    real* res[@P@ik_SZ_RES] = {theta_a, theta_p};
    if (@P@ik(arg, res, 0, 0, 0)) return 1;
  }
  {
    const real* arg[@P@fk_SZ_ARG] = {theta_a, X_guess};
    real* res[@P@fk_SZ_RES] = {X, &residual};
    if (@P@fk(arg, res, 0, 0, 0)) return 1;
  }
  if (residual > tol || max_error(X, X_home, 3) > tol) return 2;

  /* The mass matrix (column-major: M[i + 3*j] is M_ij) is symmetric. */
  {
    const real* arg[@P@mass_matrix_SZ_ARG] = {X};
    real* res[@P@mass_matrix_SZ_RES] = {M};
    if (@P@mass_matrix(arg, res, 0, 0, 0)) return 1;
  }
  for (i = 0; i < 3; ++i)
    for (j = 0; j < 3; ++j) Mt[i + 3 * j] = M[j + 3 * i];
  if (max_error(Mt, M, 9) > tol || M[0] <= 0) return 3;

  /* Inverse dynamics undoes forward dynamics. */
  {
    const real* arg[@P@forward_dynamics_SZ_ARG] = {X, dtheta_a, tau};
    real* res[@P@forward_dynamics_SZ_RES] = {ddtheta_a};
    if (@P@forward_dynamics(arg, res, 0, 0, 0)) return 1;
  }
  {
    const real* arg[@P@inverse_dynamics_SZ_ARG] = {X, dtheta_a, ddtheta_a};
    real* res[@P@inverse_dynamics_SZ_RES] = {tau_back};
    if (@P@inverse_dynamics(arg, res, 0, 0, 0)) return 1;
  }
  return max_error(tau_back, tau, 3) > tol ? 4 : 0;
}
"""


def example(geom: Geometry, prefix: str) -> str:
    """example.c: IK, FK, the mass matrix and the dynamics, checked; exit status 0 on success."""
    def reals(values: tuple[float, ...]) -> str:
        return ", ".join(f"(real){v!r}" for v in values)

    guess = (geom.home[0] + 0.01, geom.home[1] - 0.01, geom.home[2] + 0.05)
    text = (_EXAMPLE.replace("@P@", prefix).replace("@REAL@", real_macro(prefix))
            .replace("@HOME@", reals(geom.home)).replace("@GUESS@", reals(guess)))
    return c_comment(banner(geom, "example.c") + [
        "", "Calls the model functions the way an application does; build and run: make check.",
    ]) + text
