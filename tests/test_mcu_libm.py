"""picolibc's libm (RISC-V) against the host's (newlib 3.3.0 compiled from source, as every
Cortex-M links it): the functions the generated C calls, on 20,000 random arguments each,
compared to the bit under QEMU. Measured: every function identical but double ``exp``, which
differs by one ulp at a few arguments near 0 (picolibc's exp is not newlib 3.3.0's); newlib's
exp compiled for RV32 gives the host's bits. That ulp, in the double plant the harness
integrates, is why the RISC-V runs agree with the host to a tolerance, not to the bit."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from ansmc import mcu

_PROGRAM = r"""
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
/* Magnitudes 2^-100 .. 2^13 from random bits, random sign, every other argument clamped to
   +-80 (float) or +-700 (double) so that exp stays finite; one line of result bits each. */
static uint32_t s = 12345u;
static uint32_t rnd(void) { s = s * 1664525u + 1013904223u; return s; }
static unsigned long fb(float x) { uint32_t u; memcpy(&u, &x, 4); return (unsigned long)u; }
static unsigned long long db(double x) { uint64_t u; memcpy(&u, &x, 8); return (unsigned long long)u; }
int main(void)
{
    int i;
    for (i = 0; i < 20000; i++) {
        uint32_t fa = ((rnd() & 1u) << 31) | ((uint32_t)(27u + rnd() % 113u) << 23) | (rnd() & 0x7FFFFFu);
        uint64_t da = ((uint64_t)(rnd() & 1u) << 63) | ((uint64_t)(923u + rnd() % 113u) << 52) |
                      (((uint64_t)rnd() << 20) ^ (uint64_t)rnd());
        float a, p;
        double b, q;
        memcpy(&a, &fa, 4);
        memcpy(&b, &da, 8);
        if (i % 2) {
            a = a > 0 ? (a < 80.0f ? a : 80.0f) : (a > -80.0f ? a : -80.0f);
            b = b > 0 ? (b < 700.0 ? b : 700.0) : (b > -700.0 ? b : -700.0);
        }
        p = fabsf(a);
        q = fabs(b);
        printf("%08lx %08lx %08lx %08lx %08lx %08lx ", fb(sinf(a)), fb(cosf(a)), fb(atanf(a)), fb(expf(a)),
               fb(logf(p)), fb(sqrtf(p)));
        printf("%016llx %016llx %016llx %016llx %016llx %016llx\n", db(sin(b)), db(cos(b)), db(atan(b)), db(exp(b)),
               db(log(q)), db(sqrt(q)));
    }
    return 0;
}
"""
_NAMES = ("sinf", "cosf", "atanf", "expf", "logf", "sqrtf", "sin", "cos", "atan", "exp", "log", "sqrt")
_FLAGS = ["-O2", "-ffp-contract=off", "-fno-math-errno", "-fno-builtin"]


def _ordinal(bits: str) -> int:
    """The IEEE bit pattern as an integer whose differences count ulps."""
    n, width = int(bits, 16), 4 * len(bits)
    return -(n & ((1 << (width - 1)) - 1)) if n >> (width - 1) else n


def test_picolibc_libm_differs_from_newlib_only_in_double_exp(tmp_path: Path) -> None:
    rv = mcu.resolve_targets(["rv32imafc"])
    missing = mcu.missing_packages(rv)
    if missing:
        pytest.skip(f"apt-get install -y {' '.join(missing)}")
    fw = mcu.firmware_dir()
    port = ["build/rv32imafc/startup.o", "build/rv32imafc/port_riscv.o"]
    subprocess.run(["make", "-C", str(fw), "TARGET=rv32imafc", "build/host/newlib/libm.a", *port], check=True,
                   capture_output=True)
    src = tmp_path / "libm_compare.c"
    src.write_text(_PROGRAM)
    host = tmp_path / "host"
    subprocess.run(["cc", *_FLAGS, str(src), str(fw / "build/host/newlib/libm.a"), "-o", str(host)], check=True)
    arch = ["-march=rv32imafc", "-mabi=ilp32f", "-mcmodel=medany", "--specs=picolibc.specs"]
    elf = tmp_path / "rv.elf"
    subprocess.run(["riscv64-unknown-elf-gcc", *arch, *_FLAGS, "-nostartfiles", "-T", str(fw / "port/rv32imafc/virt.ld"),
                    f"-L{fw / 'port/riscv'}", "-Wl,--gc-sections", *(str(fw / p) for p in port), str(src), "-lm",
                    "--oslib=semihost", "-o", str(elf)], check=True)
    qemu = ["qemu-system-riscv32", "-M", "virt", "-bios", "none", "-nographic", "-monitor", "none", "-serial", "none",
            "-chardev", "stdio,id=semihosting", "-semihosting-config", "enable=on,target=native,chardev=semihosting",
            "-kernel", str(elf)]
    target_rows = subprocess.run(qemu, capture_output=True, text=True, check=True, timeout=600).stdout.split("\n")
    host_rows = subprocess.run([str(host)], capture_output=True, text=True, check=True).stdout.split("\n")
    rows = [(h.split(), t.split()) for h, t in zip(host_rows, target_rows) if h]
    assert len(rows) == 20000
    ulps = {name: [abs(_ordinal(h[j]) - _ordinal(t[j])) for h, t in rows] for j, name in enumerate(_NAMES)}
    for name, d in ulps.items():
        if name == "exp":
            assert 0 < sum(x > 0 for x in d) < 100 and max(d) == 1, (name, sum(x > 0 for x in d), max(d))
        else:
            assert max(d) == 0, (name, sum(x > 0 for x in d), max(d))
