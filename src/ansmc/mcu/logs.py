"""Parsing what a build leaves: the harness' log, ``size``, the link map, GCC's call graph."""

from __future__ import annotations

import math
import re
import struct
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["Run", "parse_log", "parse_size", "parse_map", "parse_stack"]


@dataclass(frozen=True)
class Run:
    """One harness run, parsed from its log (see ``firmware/src/harness.c``).

    Attributes
    ----------
    platform, controller, precision : str
    steps, fk_steps, instructions_per_tick : int
    raw : tuple of str
        The records that must agree between platforms, as printed (the hex of the bits):
        every ``S`` record without its tick count, the ``R rms``, ``R fk``, ``I`` records and
        the ``F`` check of the double subtraction libgcc 12.2 misrounds.
    tau : ndarray, (n, 3)
        Torques, N m.
    e : ndarray, (n, 3)
        theta_d - theta_a at each sample, rad.
    fk_error : ndarray, (n,)
        max |X_fk - X| of the controller's pose estimate, m.
    ticks : ndarray, (n,)
        Counter ticks of each step of the component (``ansmc_ctrl_control()``; 0 on the host).
    rms : ndarray, (3,)
        RMS of e over the run as the harness computed it, rad.
    fk_max_error, fk_max_residual : float
        m; rad (max |wrap(theta_a - IK(X_fk))|).
    init_status : int
    init_correction : float
        The cold-start FK's last Newton correction, m.
    stack_bytes : int
        Deepest stack of a step, painted (0 on the host).
    blocks : dict
        Building block -> (ticks, calls).
    status : int
        The harness' exit status (the controller's fault code).

    Examples
    --------
    A two-sample log (the values are the hex of their bits), as the harness prints it:

    >>> import struct
    >>> from ansmc.mcu import parse_log
    >>> f, d = (lambda x: struct.pack(">f", x).hex()), (lambda x: struct.pack(">d", x).hex())
    >>> log = "\\n".join(["H m4f ansmc_itsm float 2 1 40", f"I 0 {f(1e-7)}",
    ...                  *[f"S {k} {f(0.5)} {f(-0.1)} {f(0.0)} {d(1e-3)} {d(0.0)} {d(0.0)} {d(1e-7)} {100 + k}"
    ...                    for k in range(2)],
    ...                  f"R rms {d(1e-6)} {d(2e-6)} {d(3e-6)}", f"R fk {d(5e-7)} {d(4e-8)}", "R stack 420",
    ...                  "B fk_step 108 4", "E 0"])
    >>> run = parse_log(log)
    >>> run.platform, run.controller, run.tau.shape, run.tau[0], run.rms, run.stack_bytes, run.status
    ('m4f', 'ansmc_itsm', (2, 3), array([ 0.5, -0.1,  0. ]), array([0.000001, 0.000002, 0.000003]), 420, 0)
    """

    platform: str
    controller: str
    precision: str
    steps: int
    fk_steps: int
    instructions_per_tick: int
    raw: tuple[str, ...]
    tau: np.ndarray
    e: np.ndarray
    fk_error: np.ndarray
    ticks: np.ndarray
    rms: np.ndarray
    fk_max_error: float
    fk_max_residual: float
    init_status: int
    init_correction: float
    stack_bytes: int
    blocks: dict[str, tuple[int, int]]
    status: int

    def instructions(self) -> np.ndarray:
        """Instructions of each step (ticks times instructions per tick).

        Examples
        --------
        >>> from ansmc.mcu import parse_log
        >>> log = "H m4f smc float 0 1 40\\nB fk_step 108 4\\nE 0\\n"
        >>> parse_log(log).instructions().shape
        (0,)
        >>> import struct
        >>> z = struct.pack(">d", 0.0).hex()
        >>> row = " ".join(["S 0", *[struct.pack(">f", 0.0).hex()] * 3, *[z] * 4, "100"])
        >>> parse_log(f"H m4f smc float 1 1 40\\n{row}\\nE 0\\n").instructions()      # 100 ticks of 40
        array([4000])
        """
        return self.ticks * self.instructions_per_tick

    def block_instructions(self) -> dict[str, float]:
        """Instructions of one call of each building block.

        Examples
        --------
        >>> from ansmc.mcu import parse_log
        >>> parse_log("H m4f smc float 0 1 40\\nB fk_step 108 4\\nB sinf 20 10\\nE 0\\n").block_instructions()
        {'fk_step': 1080.0, 'sinf': 80.0}
        """
        return {name: ticks * self.instructions_per_tick / calls for name, (ticks, calls) in self.blocks.items()}


def _real(text: str) -> float:
    fmt = ">f" if len(text) == 8 else ">d"
    return struct.unpack(fmt, bytes.fromhex(text))[0]


def parse_log(text: str) -> Run:
    """Parse a harness log.

    Raises
    ------
    ValueError
        If the log is truncated (no ``E`` record) or a record is malformed.

    Examples
    --------
    >>> from ansmc.mcu import parse_log
    >>> run = parse_log("H m4f smc double 0 1 40\\nR stack 512\\nE 3\\n")
    >>> run.precision, run.stack_bytes, run.status
    ('double', 512, 3)
    >>> parse_log("H m4f smc double 0 1 40\\n")
    Traceback (most recent call last):
    ...
    ValueError: truncated harness log: no H or no E record
    """
    header: list[str] | None = None
    raw, rows, blocks = [], [], {}
    rms = np.full(3, np.nan)
    fk = (math.nan, math.nan)
    init = (-1, math.nan)
    stack, status = 0, None
    for line in text.splitlines():
        parts = line.split()
        if not parts:
            continue
        kind = parts[0]
        if kind == "H":
            header = parts[1:]
        elif kind == "I":
            init = (int(parts[1]), _real(parts[2]))
            raw.append(line)
        elif kind == "F":
            raw.append(line)
        elif kind == "S":
            rows.append(parts[1:])
            raw.append(" ".join(parts[:-1]))
        elif kind == "R" and parts[1] == "rms":
            rms = np.array([_real(p) for p in parts[2:5]])
            raw.append(line)
        elif kind == "R" and parts[1] == "fk":
            fk = (_real(parts[2]), _real(parts[3]))
            raw.append(line)
        elif kind == "R" and parts[1] == "stack":
            stack = int(parts[2])
        elif kind == "B":
            blocks[parts[1]] = (int(parts[2]), int(parts[3]))
        elif kind == "E":
            status = int(parts[1])
    if header is None or status is None:
        raise ValueError("truncated harness log: no H or no E record")
    if any(len(r) != 9 for r in rows):
        raise ValueError("malformed S record")
    table = [[_real(p) for p in r[1:8]] for r in rows]
    values = np.array(table).reshape(-1, 7)
    return Run(platform=header[0], controller=header[1], precision=header[2], steps=int(header[3]),
               fk_steps=int(header[4]), instructions_per_tick=int(header[5]), raw=tuple(raw),
               tau=values[:, 0:3], e=values[:, 3:6], fk_error=values[:, 6],
               ticks=np.array([int(r[8]) for r in rows], dtype=np.int64), rms=rms, fk_max_error=fk[0],
               fk_max_residual=fk[1], init_status=init[0], init_correction=init[1], stack_bytes=stack,
               blocks=blocks, status=status)


def parse_size(text: str) -> dict[str, int]:
    """GNU ``size`` (Berkeley format) of one file -> ``{"text", "data", "bss"}``, bytes.

    Examples
    --------
    >>> from ansmc.mcu import parse_size
    >>> parse_size("   text\\t   data\\t    bss\\t    dec\\t    hex\\tfilename\\n  22512\\t      0\\t    408\\t  22920\\t   5988\\tfw.elf\\n")
    {'text': 22512, 'data': 0, 'bss': 408}
    >>> parse_size("no size here")
    Traceback (most recent call last):
    ...
    ValueError: unexpected size output: 'no size here'
    """
    lines = [line.split() for line in text.strip().splitlines()]
    if len(lines) < 2 or lines[0][:3] != ["text", "data", "bss"]:
        raise ValueError(f"unexpected size output: {text!r}")
    text_b, data_b, bss_b = (int(v) for v in lines[1][:3])
    return {"text": text_b, "data": data_b, "bss": bss_b}


#: Flash by origin: the link map's input file -> a category of the report.
_ORIGINS = (
    ("control loop (ansmc_ctrl.c)", re.compile(r"/ansmc_ctrl\.o$")),
    ("controller component (generated ansmc_ctrl_<controller>.c)", re.compile(r"/ansmc_ctrl_\w+\.o$")),
    ("generated C (FK step, reference, kernel: model, law, margins)",
     re.compile(r"/ansmc_(model|reference|smc|ansmc_pid|ansmc_itsm)\.o$")),
    ("libm (newlib 3.3.0, from source)", re.compile(r"newlib/libm\.a\(")),
    ("libm (picolibc)", re.compile(r"picolibc/.*libm\.a\(")),
    ("libgcc (soft-float double, division)", re.compile(r"libgcc\.a\(")),
    ("libc (memcpy, memset)", re.compile(r"libc(_nano)?\.a\(")),
    ("startup, board, dadd fix", re.compile(r"/(startup|firmware_main|board_\w+|dadd_fix)\.o$")),
)


def parse_map(text: str) -> dict[str, int]:
    """Bytes in flash by origin (:data:`_ORIGINS`), from a GNU ld map file.

    Counts the input sections ``.isr_vector``, ``.text*``, ``.rodata*`` and ``.data*``
    (the latter's load image) of the memory map; anything else is ``"other"``.

    Examples
    --------
    >>> from ansmc.mcu import parse_map
    >>> text = ("Linker script and memory map\\n\\n"
    ...         " .text.ansmc_ctrl_step\\n                0x00000268      0x288 build/m4f/ansmc_ctrl.o\\n"
    ...         " .text          0x00005588       0xb0 build/m4f/newlib/libm.a(kf_sin.o)\\n")
    >>> parse_map(text)
    {'control loop (ansmc_ctrl.c)': 648, 'libm (newlib 3.3.0, from source)': 176}
    """
    body = text.split("Linker script and memory map", 1)[-1]
    sizes: dict[str, int] = {}
    pattern = re.compile(r"^ (\.(?:isr_vector|text|rodata|data)[^\s]*)\s+0x([0-9a-f]+)\s+0x([0-9a-f]+) (\S+)$", re.M)
    for m in pattern.finditer(body):
        size, origin = int(m.group(3), 16), m.group(4)
        if size == 0:
            continue
        name = next((label for label, rx in _ORIGINS if rx.search(origin)), "other")
        sizes[name] = sizes.get(name, 0) + size
    return sizes


def parse_stack(ci_texts: Sequence[str], root: str = "ansmc_ctrl_step",
                aliases: Mapping[str, str] | None = None) -> tuple[int, list[str], list[str]]:
    """Worst-case stack of ``root`` from GCC's ``-fcallgraph-info=su`` files.

    Parameters
    ----------
    ci_texts : sequence of str
        The ``.ci`` files of every object that may be on the call path.
    root : str
        The function whose deepest call chain is wanted.
    aliases : mapping, optional
        Calls redirected at link time (``--wrap``): called name -> the function that runs.

    Returns
    -------
    bytes : int
        Frame of ``root`` plus the deepest chain of callee frames (``-fstack-usage``).
    path : list of str
        That chain.
    uncounted : list of str
        Functions on some path with no stack information (assembly of libgcc, builtins),
        counted as 0.

    Raises
    ------
    ValueError
        If the call graph has a cycle below ``root`` (recursion: no static bound).

    Examples
    --------
    ``root`` (16 bytes) calls ``a`` (100 bytes, which calls memcpy) and ``b`` (40 bytes):

    >>> from ansmc.mcu import parse_stack
    >>> ci = ('node: { title: "root" label: "root\\\\nf.c:1:1\\\\n16 bytes (static)" }\\n'
    ...       'node: { title: "a" label: "a\\\\nf.c:2:1\\\\n100 bytes (static)" }\\n'
    ...       'node: { title: "b" label: "b\\\\nf.c:3:1\\\\n40 bytes (static)" }\\n'
    ...       'edge: { sourcename: "root" targetname: "a" }\\n'
    ...       'edge: { sourcename: "root" targetname: "b" }\\n'
    ...       'edge: { sourcename: "a" targetname: "memcpy" }\\n')
    >>> parse_stack([ci], root="root")
    (116, ['root', 'a'], ['memcpy'])
    >>> parse_stack([ci + 'edge: { sourcename: "b" targetname: "root" }\\n'], root="root")
    Traceback (most recent call last):
    ...
    ValueError: recursion through root: no static stack bound
    """
    frame: dict[str, int] = {}
    edges: dict[str, list[str]] = {}
    node = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
    edge = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
    for text in ci_texts:
        for m in node.finditer(text):
            size = re.search(r"\\n(\d+) bytes \((static|dynamic[^)]*)\)", m.group(2))
            if size:
                frame[m.group(1)] = int(size.group(1))
        for m in edge.finditer(text):
            edges.setdefault(m.group(1), [])
            if m.group(2) not in edges[m.group(1)]:
                edges[m.group(1)].append(m.group(2))
    for called, runs in (aliases or {}).items():
        edges.setdefault(called, []).append(runs)
    uncounted: set[str] = set()
    memo: dict[str, tuple[int, list[str]]] = {}

    def deepest(fn: str, active: frozenset[str]) -> tuple[int, list[str]]:
        if fn in active:
            raise ValueError(f"recursion through {fn}: no static stack bound")
        if fn in memo:
            return memo[fn]
        if fn not in frame and fn not in (aliases or {}):
            uncounted.add(fn.split(":")[-1])
        best: tuple[int, list[str]] = (0, [])
        for callee in edges.get(fn, []):
            below = deepest(callee, active | {fn})
            if below[0] > best[0]:
                best = below
        memo[fn] = (frame.get(fn, 0) + best[0], [fn.split(":")[-1], *best[1]])
        return memo[fn]

    total, path = deepest(root, frozenset())
    return total, path, sorted(uncounted)
