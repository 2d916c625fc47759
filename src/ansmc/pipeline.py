"""``ansmc generate``: one command from a geometry file to a verified model and compiled C.

Steps, each reported as it runs:

1. read and validate the geometry (conventions §3), and check that the reference
   (the paper's circle about the home pose, or the file's ``[trajectory]``) stays
   reachable and clear of both singularity types, with its margins;
2. derive the model and write the derivation record;
3. verify it (:func:`ansmc.verify.run_checks`: skew-symmetry, SPD, two derivations,
   KKT, energy, FK);
4. generate the C, compile it, and compare the compiled model with CasADi;
5. run a short closed-loop smoke simulation on the compiled loop.

Input problems (steps 1) and an output folder that is not ours are refused
before anything is written; the output is staged and switched in atomically
(:mod:`ansmc.outputs`). Checks that fail late (the compiled comparison, the
smoke run) become FAIL rows of the report. A passing run is cached under the
geometry's content hash (and the hashes of the ansmc sources and the CasADi
version) with the SHA-256 of every file; an entry is verified before use and
rebuilt when damaged, and an unwritable cache only costs the caching.

Examples
--------
The whole run (it compiles C: a minute or two the first time, then cached; ``ansmc generate
robot.toml --out out`` on the command line), as ``tests/test_generate.py`` runs it::

    result = generate_robot("robot.toml", "out")
    result.passed        # True
    sorted(p.name for p in result.out.iterdir() if not p.name.startswith("."))
    # ['derivation', 'generated', 'report.json', 'report.md']

A reference the robot cannot follow is refused in step 1, before anything is written:

>>> from pathlib import Path
>>> import ansmc
>>> from ansmc.pipeline import generate_robot
>>> _ = Path("far.toml").write_text(ansmc.Geometry.table_i().to_toml() + "[trajectory]\\nradius = 0.2\\n")
>>> generate_robot("far.toml", "out")
Traceback (most recent call last):
...
ansmc.errors.UnreachablePoseError: leg 1 cannot reach the path at t = 0 s, pose [0.45, 0.144338, 0.0]
>>> Path("out").exists()
False
"""

from __future__ import annotations

import hashlib
import json
import multiprocessing
import os
import shutil
import sys
import tempfile
import time
from dataclasses import asdict, dataclass
from multiprocessing.connection import Connection
from pathlib import Path
from typing import Callable

import casadi as ca
import numpy as np

import ansmc
from ansmc import kinematics
from ansmc.controllers import source_digest
from ansmc.derive.casadi_model import model_functions
from ansmc.export import generate as generate_c
from ansmc.export import load
from ansmc.geometry import Geometry
from ansmc.interrupts import terminate, worker_signals
from ansmc.outputs import file_digest, output_folder, write_json
from ansmc.record import write_record
from ansmc.runtime import cache_dir, closed_loop_key, package_digest, unoptimised_c_runner
from ansmc.sim.closed_loop import simulate
from ansmc.sim.scenario import Scenario
from ansmc.sim.trajectory import Circle, trajectory_from_toml
from ansmc.verify import Check, run_checks

__all__ = ["GenerateResult", "generate_robot"]


@dataclass(frozen=True)
class GenerateResult:
    """What ``ansmc generate`` produced: the output folder, the checks, whether it was cached.

    Examples
    --------
    >>> from pathlib import Path
    >>> from ansmc.pipeline import GenerateResult
    >>> from ansmc.verify import Check
    >>> result = GenerateResult(Path("robots/my_robot"), (Check("spd", 0.0, 1e-14, ""),), cached=True)
    >>> result.passed, result.out.name
    (True, 'my_robot')
    """

    out: Path
    checks: tuple[Check, ...]
    cached: bool

    @property
    def passed(self) -> bool:
        """Whether every check passed.

        Examples
        --------
        >>> from pathlib import Path
        >>> from ansmc.pipeline import GenerateResult
        >>> from ansmc.verify import Check
        >>> checks = (Check("spd", 0.0, 1e-14, ""), Check("smoke", 2.0, 1.0, "tracking error too large"))
        >>> GenerateResult(Path("out"), checks, cached=False).passed
        False
        """
        return all(c.passed for c in self.checks)


def _cache_key(geom: Geometry, traj: Circle, real: str) -> str:
    text = json.dumps({"geometry": geom.content_hash, "name": geom.name, "trajectory": asdict(traj),
                       "real": real, "ansmc": package_digest(), "controllers": source_digest(),
                       "casadi": ca.__version__}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def _compiled_vs_casadi(geom: Geometry, real: str, n: int = 200) -> Check:
    """Largest relative difference of the compiled model functions from CasADi's."""
    compiled = load(geom, "model", real)
    reference = model_functions(geom)
    rng = np.random.default_rng(1)
    X = kinematics.sample_workspace(geom, n, rng)
    # Single precision loses accuracy in proportion to the conditioning of the pose
    # (near a parallel singularity M and J_X are ill-conditioned): its errors are
    # compared per unit of cond(M) / 10, which leaves well-conditioned poses at 1e-5.
    cond_M = [float(np.linalg.cond(reference["mass_matrix"](x).full())) for x in X]
    condition = [max(1.0, c / 10.0) if real == "float" else 1.0 for c in cond_M]
    worst, where = 0.0, ""
    for name in ("mass_matrix", "coriolis_matrix", "forward_dynamics", "inverse_dynamics", "ik"):
        f = reference[name]
        for k in range(n):
            args = [X[k]] + [rng.normal(0.0, 1.0, 3) for _ in range(f.n_in() - 1)]
            ours = compiled[name](*args)
            ours = ours if isinstance(ours, tuple) else (ours,)
            for mine, ref in zip(ours, f(*args) if f.n_out() > 1 else (f(*args),)):
                ref = ref.full()
                err = float(np.max(np.abs(np.asarray(mine, dtype=float).reshape(ref.shape) - ref))
                            / max(np.max(np.abs(ref)), 1e-300)) / condition[k]
                if err >= worst:
                    worst, where = err, f"{name}, sample {k}"
    if real == "double":
        return Check("compiled_c_double", worst, 1e-13,
                     f"compiled double model functions vs CasADi, relative, {n} random states (worst: {where})")
    return Check("compiled_c_float", worst, 1e-5,
                 f"compiled float model functions vs CasADi, relative error per unit of max(1, cond(M)/10), "
                 f"{n} random states, cond(M) up to {max(cond_M):.3g} (worst: {where})")


def _smoke_scenario(traj: Circle) -> Scenario:
    return Scenario(controller="ansmc_itsm", trajectory=traj, duration=1.0)


def _in_worker(work: Callable[[], tuple[Check, ...]], send: Connection) -> None:
    """Run ``work`` in a worker process (SIGINT ignored, SIGTERM fatal:
    :func:`ansmc.interrupts.worker_signals`) and send its checks to the parent; an error ends it
    with exit status 1 and nothing sent (the parent does the work itself afterwards, and meets
    and reports the error there)."""
    worker_signals()
    try:
        checks = work()
    except Exception:               # reported by the parent, which meets it again
        sys.exit(1)
    send.send(checks)


def _compiled_check(geom: Geometry, real: str) -> Check:
    return _late(f"compiled_c_{real}", lambda: _compiled_vs_casadi(geom, real),
                 1e-13 if real == "double" else 1e-5, "compiled model functions vs CasADi")


def _smoke_check(geom: Geometry, traj: Circle) -> Check:
    return _late("smoke_closed_loop", lambda: _smoke(geom, traj), 1e-3,
                 "1 s closed-loop run (ansmc_itsm, Table II gains, compiled C)")


#: A worker of :func:`_generate_ahead`: its process and the end of the pipe its checks come from.
_Worker = tuple[multiprocessing.process.BaseProcess, Connection]


def _generate_ahead(geom: Geometry, traj: Circle, real: str, generated: Path) -> list[_Worker]:
    """Start the C's generation, compilation and checks in two forked processes, so that they
    run on the other core while SymPy and the verification run on this one: CasADi's code
    generation of ``generated/`` (0.9 CPU s); the build of the model group and its comparison
    with CasADi (the ``compiled_c_<real>`` check, 0.7 CPU s with clang's); and the build of the
    smoke run's closed loop and the run (``smoke_closed_loop``, 0.5 or 1.5 CPU s: :func:`_smoke`).
    The model's check goes with the generation where the smoke loop is built optimised, else
    with the smoke run, so that the two workers take about as long.

    Empty where processes cannot be forked. The caller terminates them if it leaves early
    (:func:`_stopped`).
    """
    if "fork" not in multiprocessing.get_all_start_methods():
        return []

    model_first = _optimised_smoke(geom, traj)

    def write() -> tuple[Check, ...]:
        generate_c(geom, generated, real)
        return (_compiled_check(geom, real),) if model_first else ()

    def run() -> tuple[Check, ...]:
        return (_smoke_check(geom, traj),) if model_first else (_compiled_check(geom, real), _smoke_check(geom, traj))

    context = multiprocessing.get_context("fork")
    workers = []
    for job in (write, run):
        receive, send = context.Pipe(duplex=False)
        process = context.Process(target=_in_worker, args=(job, send), daemon=True)
        process.start()
        send.close()                # the worker's end: recv() sees EOF when it leaves without checks
        workers.append((process, receive))
    return workers


def _collected(workers: list[_Worker]) -> list[tuple[Check, ...] | None]:
    """The checks of each worker of :func:`_generate_ahead`, None for one that failed; waits for them."""
    checks: list[tuple[Check, ...] | None] = []
    for process, receive in workers:
        try:
            checks.append(receive.recv())
        except EOFError:            # it ended without sending: the parent does its work
            checks.append(None)
        process.join()
    return checks


def _stopped(workers: list[_Worker]) -> None:
    """Terminate and reap the processes of :func:`_generate_ahead` that still run."""
    terminate([process for process, _ in workers])
    for _, receive in workers:
        receive.close()


def _optimised_smoke(geom: Geometry, traj: Circle) -> bool:
    """Whether the smoke run's loop is the default scenario's, which ``ansmc simulate`` loads."""
    return closed_loop_key(geom, _smoke_scenario(traj)) == closed_loop_key(geom, Scenario())


def _smoke(geom: Geometry, traj: Circle) -> Check:
    """1 s of the compiled closed loop (ansmc_itsm, the paper's scenario on this robot).

    The loop of the default scenario is the library ``ansmc simulate`` loads for this robot, so it
    is built optimised and cached for it; a loop of the file's own ``[trajectory]``, which no other
    command follows, is built unoptimised for this one run (:func:`ansmc.runtime.unoptimised_c_runner`:
    0.2 s of clang instead of 1.4, the same states to the bit).
    """
    result = simulate(geom, _smoke_scenario(traj),
                      backend="c" if _optimised_smoke(geom, traj) else unoptimised_c_runner)
    late = result.t >= 0.8 - 1e-9
    worst = float(np.max(np.abs(result.e[late]))) if np.all(np.isfinite(result.x)) else float("inf")
    return Check("smoke_closed_loop", worst, 1e-3,
                 "max |e| over t = 0.8..1 s of a 1 s closed-loop run (ansmc_itsm, Table II gains, "
                 f"compiled C); start error {np.max(np.abs(result.e[0])):.3g} rad")


def _report_markdown(geom: Geometry, traj: Circle, margins: dict[str, float], checks: list[Check]) -> str:
    lines = [f"# Verification report: `{geom.name}`", "",
             f"Generated by `ansmc generate` (ansmc {ansmc.__version__}, CasADi {ca.__version__}); "
             f"geometry hash `{geom.content_hash}`.", "",
             f"Reference: circle of radius {traj.radius:g} m about {traj.centre_for(geom)}, "
             f"{traj.omega:g} rad/s, phi = {traj.phi:g} rad.", "",
             "| check | figure | threshold | passed | what |", "|---|---|---|---|---|"]
    for c in checks:
        lines.append(f"| `{c.name}` | {c.value:.3g} | {c.threshold:g} | {'yes' if c.passed else '**no**'} | "
                     + c.detail.replace("|", "\\|") + " |")
    lines += ["", "Workspace margins along the reference: "
              + ", ".join(f"{k} = {v:.4g}" for k, v in margins.items()) + "."]
    return "\n".join(lines) + "\n"


def generate_robot(path: str | Path, out: str | Path | None = None, real: str = "double",
                   say: Callable[[str], None] = lambda message: None, use_cache: bool = True) -> GenerateResult:
    """Run the whole pipeline for one geometry file.

    Parameters
    ----------
    path : str or Path
        Geometry TOML (conventions §3, optionally with a ``[trajectory]`` table).
    out : str or Path, optional
        Output folder; default ``robots/<name>``.
    real : {"double", "float"}
        Precision of the generated and compiled C.

    Raises
    ------
    ansmc.GeometryError
        For a malformed, degenerate or unreachable geometry or reference (nothing is written).

    Examples
    --------
    A full run compiles C (see the module's example); bad input stops before anything is written:

    >>> from pathlib import Path
    >>> from ansmc.pipeline import generate_robot
    >>> _ = Path("robot.toml").write_text('name = "my_robot"\\n')
    >>> generate_robot("robot.toml", "out")
    Traceback (most recent call last):
    ...
    ansmc.errors.GeometryError: robot.toml: missing table [base]
    >>> generate_robot("robot.toml", "out", real="half")
    Traceback (most recent call last):
    ...
    ValueError: unknown precision 'half'; available: double, float
    """
    if real not in ("double", "float"):
        raise ValueError(f"unknown precision {real!r}; available: double, float")
    start = time.perf_counter()

    def step(message: str) -> None:
        say(f"[{time.perf_counter() - start:5.1f} s] {message}")

    geom = Geometry.from_toml(path)  # a bad file stops here with one line, before any progress line
    traj = trajectory_from_toml(path)
    period = 2.0 * np.pi / traj.omega if traj.omega else 1.0
    t = np.linspace(0.0, period, 4001)
    margins = kinematics.check_path(geom, traj.poses(geom, t), t)
    step(f"read {path}; reference inside the workspace: " + ", ".join(f"{k} {v:.3g}" for k, v in margins.items()))
    target = Path(out) if out is not None else Path("robots") / geom.name
    cached = cache_dir() / "generate" / _cache_key(geom, traj, real)
    with output_folder(target, "generate", {"geometry": path}, {"real": real}) as work:
        entry = _verified_entry(cached, step) if use_cache else None
        if entry is not None:
            step(f"unchanged robot (hash {geom.content_hash[:12]}): copying the cached result")
            shutil.copytree(cached, work, dirs_exist_ok=True, ignore=shutil.ignore_patterns(_ENTRY_MANIFEST))
            checks = [Check(**{k: c[k] for k in ("name", "value", "threshold", "detail")}) for c in entry["checks"]]
        else:
            checks = _build(geom, traj, margins, real, work, step)
            if all(c.passed for c in checks):
                _store(cached, work, step)
    step(f"wrote {target}/ ({sum(c.passed for c in checks)}/{len(checks)} checks passed)")
    return GenerateResult(target, tuple(checks), cached=entry is not None)


def _late(name: str, work: Callable[[], Check], threshold: float, what: str) -> Check:
    """Run a check that can fail late (a model that diverges, a compiler that refuses the code):
    its failure becomes a FAIL row naming the error instead of ending the run."""
    try:
        return work()
    except (ArithmeticError, ValueError, RuntimeError) as err:
        return Check(name, float("inf"), threshold, f"{what}: failed, {type(err).__name__}: {err}")


def _build(geom: Geometry, traj: Circle, margins: dict[str, float], real: str, work: Path,
           step: Callable[[str], None]) -> list[Check]:
    """Derive, verify, generate and compile, smoke-run; write the reports into ``work``."""

    ahead = _generate_ahead(geom, traj, real, work / "generated")
    try:
        step("verifying: skew-symmetry, SPD mass matrix, two derivations, KKT, energy, FK"
             + (f"; meanwhile generating and compiling the C ({real}), comparing it with CasADi and "
                "running the smoke simulation" if ahead else ""))
        checks = run_checks(geom)
        step("writing the derivation record (SymPy, CasADi)")
        write_record(geom, work / "derivation", checks)
        home = np.asarray(geom.home)
        checks.insert(0, Check("workspace", max(margins["serial_threshold"] / margins["serial_min"],
                                                margins["parallel_threshold"] / margins["parallel_min"]), 1.0,
                               "largest threshold / margin of the two singularity measures along the reference "
                               f"(serial min {margins['serial_min']:.3g}, parallel min {margins['parallel_min']:.3g}; "
                               f"at home {kinematics.serial_measure(geom, home).min():.3g}, "
                               f"{float(kinematics.parallel_measure(geom, home)):.3g})"))
        if ahead:
            step(f"waiting for the compiled C ({real}), its comparison with CasADi and the smoke simulation")
        results = _collected(ahead) if ahead else [None, None]
        if results[0] is None:
            step(f"generating the C ({real}) and compiling it")
            generate_c(geom, work / "generated", real)
    finally:
        _stopped(ahead)          # an error or an interrupt: the workers go with the command
    done = {check.name: check for result in results if result is not None for check in result}
    checks.append(done.get(f"compiled_c_{real}") or _compiled_check(geom, real))
    if "smoke_closed_loop" not in done:
        step("smoke simulation: 1 s of the compiled closed loop")
    checks.append(done.get("smoke_closed_loop") or _smoke_check(geom, traj))
    write_json(work / "report.json", {
        "geometry": geom.name, "geometry_hash": geom.content_hash, "trajectory": asdict(traj),
        "margins": margins, "real": real, "passed": all(c.passed for c in checks),
        "checks": [c.as_dict() for c in checks]})
    (work / "report.md").write_text(_report_markdown(geom, traj, margins, checks))
    return checks


#: The file of a cache entry listing the SHA-256 of every other file in it.
_ENTRY_MANIFEST = "cache-entry.json"


def _verified_entry(entry: Path, step: Callable[[str], None]) -> dict | None:
    """The report of a cache entry whose files all match its manifest, else None (a damaged
    entry is removed so that this run rebuilds it)."""
    if not entry.is_dir():
        return None
    try:
        listed = json.loads((entry / _ENTRY_MANIFEST).read_text(encoding="utf-8"))["files"]
        present = {p.relative_to(entry).as_posix() for p in entry.rglob("*") if p.is_file()} - {_ENTRY_MANIFEST}
        damaged = sorted(set(listed) ^ present) or [rel for rel, digest in listed.items()
                                                     if file_digest(entry / rel) != digest]
        report = json.loads((entry / "report.json").read_text(encoding="utf-8"))
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        damaged, report = ["the entry's manifest"], None
    if not damaged and isinstance(report, dict) and isinstance(report.get("checks"), list):
        return report
    step(f"cache entry {entry} is damaged ({', '.join(damaged[:3])}): rebuilding")
    shutil.rmtree(entry, ignore_errors=True)
    return None


def _store(entry: Path, work: Path, step: Callable[[str], None]) -> None:
    """Copy a passing result into the cache with its manifest of hashes; an unwritable cache is
    skipped with a warning (the output itself does not depend on it)."""
    tmp = None
    try:
        entry.parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{entry.name}-", dir=entry.parent))
        shutil.copytree(work, tmp / "entry")
        files = {p.relative_to(work).as_posix(): file_digest(p) for p in sorted(work.rglob("*")) if p.is_file()}
        (tmp / "entry" / _ENTRY_MANIFEST).write_text(json.dumps({"files": files}, indent=2) + "\n")
        os.rename(tmp / "entry", entry)
    except OSError as err:
        if not entry.is_dir():  # another run stored the same entry meanwhile: nothing lost
            step(f"warning: cannot write the cache ({err}); the result is not cached")
    finally:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)
