"""The microcontroller targets (ansmc.mcu, firmware/): generated sources, parsers, the target
table and the command line; the runs on QEMU are in tests/test_mcu_targets.py."""

from __future__ import annotations

import argparse
import re
import struct
from pathlib import Path

import numpy as np
import pytest

from ansmc import Geometry, kinematics, mcu
from ansmc.codegen import docs

# ----- Generated sources -------------------------------------------------------------------

def test_firmware_sources_are_fresh() -> None:
    gen = mcu.firmware_dir() / "gen"
    rendered = mcu.render_firmware_sources()
    for rel, text in rendered.items():
        assert (gen / rel).read_text(encoding="utf-8") == text, \
            f"firmware/gen/{rel} is stale: run 'ansmc mcu --write-sources' and commit it"
    present = {p.relative_to(gen).as_posix() for p in gen.rglob("*") if p.is_file()}
    assert present == set(rendered), f"unexpected files in firmware/gen/: {sorted(present - set(rendered))}"


def test_cached_firmware_objects_depend_only_on_their_own_folder() -> None:
    """firmware/src/objcache.sh keys an object on its source and the headers of the source's own
    folder: the C it caches (the robot's generated C, the plant) must include nothing else but the
    C library, or a changed header elsewhere would be served a stale object."""
    root = Path(__file__).resolve().parents[1]
    libc = {"math.h", "stddef.h", "stdint.h", "string.h", "float.h", "limits.h", "stdbool.h"}
    sources = [*(root / "generated").glob("*/*/*.c"), *(root / "firmware" / "gen" / "plant").glob("*.c")]
    makefile = (root / "firmware" / "Makefile").read_text()
    assert makefile.count("sh src/objcache.sh") == 2, "the cached rules changed: check which sources they take"
    assert sources
    for source in sources:
        for quoted, angled in re.findall(r'^\s*#\s*include\s*(?:"([^"]+)"|<([^>]+)>)', source.read_text(), re.M):
            if quoted:
                assert (source.parent / quoted).is_file() and "/" not in quoted, f"{source}: {quoted}"
            else:
                assert angled in libc, f"{source}: <{angled}>"


def test_rendering_leaves_the_codegen_registries_as_they_were() -> None:
    before = (dict(docs.FUNCTIONS), dict(docs.ARGUMENTS))
    mcu.render_firmware_sources()
    assert (docs.FUNCTIONS, docs.ARGUMENTS) == before


def test_scenario_header_holds_the_python_constants() -> None:
    text = mcu.render_firmware_sources()["ansmc_scenario.h"]

    def values(macro: str) -> np.ndarray:
        m = re.search(rf"#define {macro} \{{(.*)\}}", text)
        assert m, macro
        return np.array([float(v) for v in re.findall(r"ANSMC_R\(([^)]*)\)", m.group(1))])

    geom = Geometry.table_i()
    np.testing.assert_array_equal(values("ANSMC_SCN_HOME"), geom.home)
    np.testing.assert_array_equal(values("ANSMC_SCN_THETA_HOME"), kinematics.ik(geom, np.asarray(geom.home))[0])
    assert "#define ANSMC_SCN_PERIOD_TICKS 2000u" in text       # the circle's 2 s at 1 kHz
    assert "#define ANSMC_SCN_MODEL_SCALE ANSMC_R(0.9)" in text
    assert values("ANSMC_SCN_ANSMC_ITSM_XC0").size == 27


# ----- Parsers (no toolchain needed) -------------------------------------------------------

def _hex_f(x: float) -> str:
    return struct.pack(">f", x).hex()


def _hex_d(x: float) -> str:
    return struct.pack(">d", x).hex()


def test_parse_log_reads_every_record() -> None:
    rows = [f"S {k} {_hex_f(1.5 * k)} {_hex_f(-2.0)} {_hex_f(0.25)} {_hex_d(1e-3)} {_hex_d(-2e-3)} "
            f"{_hex_d(0.0)} {_hex_d(1e-7)} {100 + k}" for k in range(3)]
    text = "\n".join(["H m4 ansmc_itsm float 3 1 40", f"I 0 {_hex_f(1e-7)}", *rows,
                      f"R rms {_hex_d(1.0)} {_hex_d(2.0)} {_hex_d(3.0)}", f"R fk {_hex_d(5e-6)} {_hex_d(4e-6)}",
                      "R stack 420", "B fk_step 108 4", "E 0", ""])
    run = mcu.parse_log(text)
    assert (run.platform, run.controller, run.precision, run.steps) == ("m4", "ansmc_itsm", "float", 3)
    np.testing.assert_array_equal(run.tau[:, 0], [0.0, 1.5, 3.0])
    np.testing.assert_array_equal(run.instructions(), [4000, 4040, 4080])
    assert run.block_instructions() == {"fk_step": 108 * 40 / 4}
    assert run.rms.tolist() == [1.0, 2.0, 3.0] and run.fk_max_error == 5e-6 and run.stack_bytes == 420
    assert all(not r.endswith(str(100 + k)) for k, r in enumerate(run.raw[1:4]))   # ticks are not compared
    with pytest.raises(ValueError, match="truncated"):
        mcu.parse_log(text.replace("E 0", ""))


def test_parse_stack_follows_the_deepest_chain() -> None:
    ci = ('node: { title: "root" label: "root\\nf.c:1:1\\n16 bytes (static)" }\n'
          'node: { title: "f.c:a" label: "a\\nf.c:2:1\\n100 bytes (static)" }\n'
          'node: { title: "b" label: "b\\nf.c:3:1\\n40 bytes (static)" }\n'
          'node: { title: "c" label: "c\\nf.c:4:1\\n8 bytes (static)" }\n'
          'edge: { sourcename: "root" targetname: "f.c:a" }\n'
          'edge: { sourcename: "root" targetname: "b" }\n'
          'edge: { sourcename: "b" targetname: "c" }\n'
          'edge: { sourcename: "f.c:a" targetname: "memcpy" }\n')
    assert mcu.parse_stack([ci], root="root") == (116, ["root", "a"], ["memcpy"])
    wrapped = ci + 'node: { title: "w" label: "w\\nf.c:5:1\\n200 bytes (static)" }\n'
    assert mcu.parse_stack([wrapped], root="root", aliases={"memcpy": "w"})[0] == 316
    with pytest.raises(ValueError, match="recursion"):
        mcu.parse_stack([ci + 'edge: { sourcename: "c" targetname: "b" }\n'], root="root")


def test_parse_size_and_map() -> None:
    assert mcu.parse_size("   text\t   data\t    bss\t    dec\t    hex\tfilename\n  22512\t      0\t    408\t"
                          "  22920\t   5988\tx.elf\n") == {"text": 22512, "data": 0, "bss": 408}
    map_text = ("Linker script and memory map\n\n"
                " .text.ansmc_ctrl_step\n                0x00000268      0x288 build/m4f/float/ansmc_itsm/ansmc_ctrl.o\n"
                " .text          0x00005588       0xb0 build/m4f/newlib/libm.a(kf_sin.o)\n"
                " .rodata.x      0x00006000       0x10 build/m4f/float/ansmc_model.o\n"
                " .text.sinf     0x80001000       0x40 /usr/lib/picolibc/riscv64-unknown-elf/lib/rv32imafc/ilp32f/"
                "libm.a(libm_math_sf_sin.c.o)\n")
    assert mcu.parse_map(map_text) == {"control loop (ansmc_ctrl.c)": 0x288, "libm (newlib 3.3.0, from source)": 0xb0,
                                       "generated C (FK step, reference, kernel: model, law, margins)": 0x10,
                                       "libm (picolibc)": 0x40}


def test_register_cli_adds_mcu() -> None:
    parser = argparse.ArgumentParser()
    mcu.register_cli(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["mcu", "--json", "--steps", "500"])
    assert args.json and args.steps == 500 and args.fk_steps == 1 and callable(args.run)
    args = parser.parse_args(["mcu", "--target", "m0,m7", "--target", "rv32imafc", "--controller", "smc",
                              "--precision", "double", "--geometry", "g.toml"])
    assert args.target == ["m0,m7", "rv32imafc"] and args.controller == ["smc"] and args.precision == ["double"]
    assert args.geometry == "g.toml"


# ----- Targets and tools -------------------------------------------------------------------

def test_targets_resolve_by_name_machine_and_all() -> None:
    assert [t.name for t in mcu.resolve_targets(None)] == ["m4f"]
    assert [t.name for t in mcu.resolve_targets(["mps2-an500", "m0,virt"])] == ["m7", "m0", "rv32imafc"]
    assert [t.name for t in mcu.resolve_targets(["all"])] == ["m0", "m3", "m4f", "m7", "m33", "m55", "rv32imafc"]
    with pytest.raises(ValueError, match="unknown target 'm5'.*m0, m3"):
        mcu.resolve_targets(["m5"])


def test_every_target_has_its_port() -> None:
    port = mcu.firmware_dir() / "port"
    for t in mcu.TARGETS.values():
        mk = (port / t.name / "target.mk").read_text()
        assert f"T_CC := {t.compiler}" in mk and (t.machine in mk), t.name
        assert list((port / t.name).glob("*.ld")), t.name
        # The share of a 1 kHz loop: instructions x CPI / clock.
        assert t.loop_share(t.clock_hz / 1000 / t.cycles_per_instruction) == pytest.approx(1.0)


def test_missing_tools_name_the_debian_packages(monkeypatch: pytest.MonkeyPatch) -> None:
    from ansmc.mcu import targets

    monkeypatch.setattr(targets.shutil, "which", lambda tool: None if "riscv" in tool else f"/usr/bin/{tool}")
    rv = mcu.resolve_targets(["rv32imafc"])
    assert "riscv64-unknown-elf-gcc" in mcu.missing_tools(rv) and "qemu-system-riscv32" in mcu.missing_tools(rv)
    assert {"gcc-riscv64-unknown-elf", "qemu-system-misc"} <= set(mcu.missing_packages(rv))
    with pytest.raises(mcu.MissingToolError, match="apt-get install -y .*gcc-riscv64-unknown-elf"):
        mcu.require_tools(rv)
    assert "riscv64-unknown-elf-gcc" not in mcu.missing_tools(mcu.resolve_targets(["m4f"]))


def test_cli_names_a_bad_argument_in_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    assert mcu.main(["--target", "m5"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "unknown target 'm5'" in err[0]




def test_robot_folder_gives_the_geometry_and_its_complete_c(tmp_path) -> None:
    from ansmc.mcu import cli

    parser = argparse.ArgumentParser()
    mcu.register_cli(parser.add_subparsers(dest="command"))
    (tmp_path / "derivation" / "table_i").mkdir(parents=True)
    (tmp_path / "derivation" / "table_i" / "geometry.toml").write_text(Geometry.table_i().to_toml())
    (tmp_path / "generated" / "table_i" / "float").mkdir(parents=True)
    float_only = parser.parse_args(["mcu", "--robot", str(tmp_path), "--precision", "float"])
    geom, c = cli._robot(float_only)
    assert geom == Geometry.table_i() and c == tmp_path / "generated" / "table_i"
    both = parser.parse_args(["mcu", "--robot", str(tmp_path)])
    assert cli._robot(both)[1] is None                  # double missing: generated into the work folder
    with pytest.raises(ValueError, match="expected one derivation/<name>/geometry.toml, found 0"):
        cli._robot(parser.parse_args(["mcu", "--robot", str(tmp_path / "generated")]))
