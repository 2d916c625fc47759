"""Parameters of one sweep run, and studies: grids and Monte Carlo draws of them.

A run is the paper's 20 s scenario in the digital (sampled) loop, the plant by
ode5 at h = 1 ms, with the numbers of :class:`RunParams` changed. A study
(:class:`Study`) is a list of controllers, grid axes (every combination is a
cell) and random draws (uniform or a choice, per run); run ``i`` falls in cell
``i mod n_cells`` and draws its random parameters from
``numpy.random.default_rng([seed, i])``, so a run's parameters depend on its id
alone. The first run of each controller is the paper's nominal point.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from ansmc.controllers import get, names
from ansmc.tomlfile import LIMIT, InputError, integer, read_toml, table

__all__ = ["RunParams", "Study", "PRESETS", "MODEL_ERROR_RANGE", "load_study", "preset"]

#: Longest control delay of the compiled sweep loop's delay line, samples.
MAX_DELAY = 63

#: delta_M and delta_C: -0.5 (the model 50 % too large) to 1.0 (no model).
MODEL_ERROR_RANGE = (-0.5, 1.0)


def _is_number(value: Any) -> bool:
    return not isinstance(value, bool) and isinstance(value, (int, float, np.integer, np.floating))


#: The real-valued fields of RunParams (the others are integers or names).
_REAL_FIELDS = ("delta_M", "delta_C", "payload", "friction_scale", "disturbance_scale", "disturbance_onset",
                "noise_theta", "noise_omega", "tau_max")


@dataclass(frozen=True)
class RunParams:
    """One run.

    Attributes
    ----------
    run : int
        Run id (row of the table; also seeds the measurement noise).
    controller : str
    delta_M, delta_C : float
        The controller's model is ``(1 - delta_M) M``, ``(1 - delta_C) C``, in
        :data:`MODEL_ERROR_RANGE` (paper: 0.1, 0.1).
    payload : float
        kg, a point mass at the platform centre (the controller does not know it).
    friction_scale, disturbance_scale : float
        Multiply eq. (31)'s friction and eq. (32)'s disturbance amplitudes (paper: 1).
    disturbance_onset : float
        s (paper: 8).
    noise_theta, noise_omega : float
        Standard deviations of white Gaussian noise on the measured joint angles
        (rad) and rates (rad/s), drawn per sample.
    encoder_cpr : int
        Encoder counts per revolution of the angle measurement, 0 = exact;
        the count is ``floor(theta / q)``, q = 2 pi / cpr.
    tau_max : float
        N m, actuator saturation ``|tau_i| <= tau_max`` (inf: none).
    sample_ratio : int
        Controller period as a multiple of the 1 ms plant step.
    delay : int
        Control delay in controller samples: tau computed at sample j acts from j + delay.

    Examples
    --------
    >>> from ansmc.sweep import RunParams
    >>> run = RunParams(run=3, controller="smc", payload=0.2, encoder_cpr=65536)
    >>> run.delta_M, run.payload, run.tau_max, run.sample_ratio
    (0.1, 0.2, inf, 1)
    >>> RunParams(delta_M=2.0)
    Traceback (most recent call last):
    ...
    ValueError: delta_M must be in [-0.5, 1.0], got 2.0
    """

    run: int = 0
    controller: str = "ansmc_itsm"
    delta_M: float = 0.1
    delta_C: float = 0.1
    payload: float = 0.0
    friction_scale: float = 1.0
    disturbance_scale: float = 1.0
    disturbance_onset: float = 8.0
    noise_theta: float = 0.0
    noise_omega: float = 0.0
    encoder_cpr: int = 0
    tau_max: float = math.inf
    sample_ratio: int = 1
    delay: int = 0

    def __post_init__(self) -> None:
        get(self.controller)                    # ValueError naming the registered controllers
        for name in _REAL_FIELDS:
            value = getattr(self, name)
            if not _is_number(value):
                raise ValueError(f"{name} must be a number, got {value!r}")
            if isinstance(value, (int, np.integer)) and not -LIMIT <= value <= LIMIT:  # float() would overflow
                raise ValueError(f"{name} must be a number of magnitude at most {LIMIT:g}, got {str(value)[:20]}...")
            object.__setattr__(self, name, float(value))
        lo, hi = MODEL_ERROR_RANGE
        for name in ("delta_M", "delta_C"):
            value = getattr(self, name)
            if not (math.isfinite(value) and lo <= value <= hi):
                raise ValueError(f"{name} must be in [{lo}, {hi}], got {value}")
        for name in ("payload", "friction_scale", "disturbance_scale", "disturbance_onset",
                     "noise_theta", "noise_omega"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"{name} must be finite and non-negative, got {value}")
        if not (self.tau_max > 0 and not math.isnan(self.tau_max)):
            raise ValueError(f"tau_max must be positive (inf: no saturation), got {self.tau_max}")
        for name, least in (("encoder_cpr", 0), ("sample_ratio", 1), ("delay", 0), ("run", 0)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not least <= value < 2**31:
                raise ValueError(f"{name} must be an integer >= {least} (and < 2^31), got {value!r}")
            object.__setattr__(self, name, int(value))
        if self.delay > MAX_DELAY:  # the C driver's delay line (checked here: before a sweep starts)
            raise ValueError(f"delay must be at most {MAX_DELAY} samples, got {self.delay}")
        if self.encoder_cpr == 1:
            raise ValueError("encoder_cpr must be 0 (exact) or at least 2")

    @property
    def model_params(self) -> list[float]:
        """``p`` of the parametric loop (:data:`ansmc.sim.closed_loop.PARAMS`).

        Examples
        --------
        >>> from ansmc.sim.closed_loop import PARAMS
        >>> from ansmc.sweep import RunParams
        >>> dict(zip(PARAMS, RunParams(payload=0.2).model_params))
        {'delta_M': 0.1, 'delta_C': 0.1, 'payload': 0.2, 'friction_scale': 1.0, 'disturbance_scale': 1.0, 'disturbance_onset': 8.0}
        """
        return [self.delta_M, self.delta_C, self.payload, self.friction_scale,
                self.disturbance_scale, self.disturbance_onset]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready fields.

        Examples
        --------
        >>> import json
        >>> from ansmc.sweep import RunParams
        >>> row = RunParams(run=1).to_dict()
        >>> row["run"], row["controller"], row["tau_max"], json.dumps(row)[:30]
        (1, 'ansmc_itsm', inf, '{"run": 1, "controller": "ansm')
        """
        return dataclasses.asdict(self)


#: Parameters a study may set; ``model_error`` sets delta_M and delta_C together.
_FIELDS = {f.name for f in dataclasses.fields(RunParams)} - {"run", "controller"}
STUDY_KEYS = _FIELDS | {"model_error"}


def _expand(values: Mapping[str, Any]) -> dict[str, Any]:
    out = dict(values)
    if "model_error" in out:
        out["delta_M"] = out["delta_C"] = out.pop("model_error")
    return out


@dataclass(frozen=True)
class Study:
    """A grid (every combination of ``grid`` levels) times Monte Carlo draws.

    Attributes
    ----------
    controllers : tuple of str
        Registered controller names; default every one registered when the study is made.
    grid : dict
        Parameter -> levels; the first two are the heat maps' axes.
    random : dict
        Parameter -> ``["uniform", lo, hi]`` or ``["choice", [values]]``, drawn per run.
    fixed : dict
        Parameter -> value for every run (besides the nominal runs).
    seed : int

    Examples
    --------
    Every level and both ends of every draw are checked when the study is made:

    >>> from ansmc.sweep import Study
    >>> study = Study(controllers=("smc",), grid={"delta_M": [0.0, 0.5]}, random={"payload": ["uniform", 0.0, 0.5]})
    >>> study.axes, len(study.cells())
    (['delta_M'], 2)
    >>> Study(controllers=("smc",), grid={"delta_M": [0.0, 5.0]})
    Traceback (most recent call last):
    ...
    ValueError: delta_M must be in [-0.5, 1.0], got 5.0
    """

    name: str = "custom"
    controllers: tuple[str, ...] = field(default_factory=names)
    grid: dict[str, list[Any]] = field(default_factory=dict)
    random: dict[str, list[Any]] = field(default_factory=dict)
    fixed: dict[str, Any] = field(default_factory=dict)
    seed: int = 0

    def __post_init__(self) -> None:
        if not isinstance(self.name, str):
            raise ValueError(f"study name must be a string, got {self.name!r}")
        if isinstance(self.controllers, (str, bytes)) or not isinstance(self.controllers, (list, tuple)):
            raise ValueError(f"study controllers must be a list of names, got {self.controllers!r}")
        for part in ("grid", "random", "fixed"):
            table(getattr(self, part), f"study [{part}]", error=ValueError)
        integer(self.seed, "study seed", 0, 2**63 - 1, error=ValueError)
        object.__setattr__(self, "controllers", tuple(self.controllers))
        for c in self.controllers:
            get(c)
        if not self.controllers:
            raise ValueError("a study needs at least one controller")
        for part in ("grid", "random", "fixed"):
            for key in getattr(self, part):
                if key not in STUDY_KEYS:
                    raise ValueError(f"study {part}: unknown parameter {key!r}; known: {', '.join(sorted(STUDY_KEYS))}")
        for key, levels in self.grid.items():
            if not isinstance(levels, (list, tuple)) or not levels:
                raise ValueError(f"study grid: {key} needs a non-empty list of levels")
        for key, spec in self.random.items():
            ok = (isinstance(spec, (list, tuple)) and len(spec) >= 2 and
                  ((spec[0] == "uniform" and len(spec) == 3 and all(_is_number(v) for v in spec[1:])
                    and spec[1] <= spec[2]) or
                   (spec[0] == "choice" and isinstance(spec[1], (list, tuple)) and spec[1])))
            if not ok:
                raise ValueError(f"study random: {key} must be ['uniform', lo, hi] or ['choice', [values]], "
                                 f"got {spec!r}")
            ends = spec[1:] if spec[0] == "uniform" else spec[1]
            for value in ends:  # both bounds of a draw, every choice, are valid runs
                RunParams(controller=self.controllers[0], **_expand({**self.fixed, key: value}))
        for key, levels in self.grid.items():       # every level of every axis is a valid run
            for level in levels:
                RunParams(controller=self.controllers[0], **_expand({**self.fixed, key: level}))

    @property
    def axes(self) -> list[str]:
        """Names of the grid's parameters, in order.

        Examples
        --------
        >>> from ansmc.sweep import preset
        >>> preset("digital").axes
        ['sample_ratio', 'delay']
        """
        return list(self.grid)

    def cells(self) -> list[tuple[str, dict[str, Any]]]:
        """(controller, grid values) of every cell, controller-major.

        Examples
        --------
        >>> from ansmc.sweep import Study
        >>> Study(controllers=("smc", "ansmc_itsm"), grid={"delay": [0, 1]}).cells()
        [('smc', {'delay': 0}), ('smc', {'delay': 1}), ('ansmc_itsm', {'delay': 0}), ('ansmc_itsm', {'delay': 1})]
        """
        levels = list(itertools.product(*self.grid.values()))
        return [(c, dict(zip(self.grid, combo))) for c in self.controllers for combo in levels]

    def runs(self, n: int) -> list[RunParams]:
        """``n`` runs: first the nominal point per controller, then the cells round-robin.

        Examples
        --------
        >>> from ansmc.sweep import Study
        >>> study = Study(controllers=("smc",), grid={"delay": [0, 2]}, random={"payload": ["uniform", 0.0, 0.5]}, seed=1)
        >>> [(r.run, r.delay, round(r.payload, 3)) for r in study.runs(4)]
        [(0, 0, 0.0), (1, 0, 0.166), (2, 2, 0.224), (3, 0, 0.007)]
        >>> study.runs(0)
        Traceback (most recent call last):
        ...
        ValueError: --runs must be at least 1 (one nominal run per controller)
        """
        if n < len(self.controllers):
            raise ValueError(f"--runs must be at least {len(self.controllers)} (one nominal run per controller)")
        runs = [RunParams(run=i, controller=c) for i, c in enumerate(self.controllers)]
        cells = self.cells()
        for i in range(len(runs), n):
            controller, values = cells[(i - len(self.controllers)) % len(cells)]
            rng = np.random.default_rng([self.seed, i])
            drawn = {}
            for key, spec in sorted(self.random.items()):
                if spec[0] == "uniform":
                    drawn[key] = float(rng.uniform(spec[1], spec[2]))
                else:
                    drawn[key] = spec[1][int(rng.integers(len(spec[1])))]
            runs.append(RunParams(run=i, controller=controller, **_expand({**self.fixed, **drawn, **values})))
        return runs

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready fields.

        Examples
        --------
        >>> from ansmc.sweep import preset
        >>> preset("quick").to_dict()["grid"]
        {'model_error': [0.0, 0.5, 1.0], 'disturbance_scale': [1.0, 10.0]}
        """
        return dataclasses.asdict(self)


#: ``robustness``, the README's study: Delta M x disturbance amplitude per
#: controller, Delta C drawn over its whole range and the rest around the paper's
#: point (payload, friction, onset, encoder, rate noise). ``paper``: every run the
#: nominal point (the benchmark's 20 s runs). ``quick``: a small smoke study.
#: ``digital``: sample period x control delay.
PRESETS: dict[str, Study] = {
    "robustness": Study(
        name="robustness",
        grid={"delta_M": [-0.5, -0.25, 0.0, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0],
              "disturbance_scale": [0.0, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0]},
        random={"delta_C": ["uniform", -0.5, 1.0], "payload": ["uniform", 0.0, 0.5],
                "friction_scale": ["uniform", 0.5, 1.5],
                "disturbance_onset": ["uniform", 4.0, 12.0], "encoder_cpr": ["choice", [0, 65536, 1048576]],
                "noise_omega": ["uniform", 0.0, 1e-3]},
    ),
    "paper": Study(name="paper"),
    "quick": Study(
        name="quick",
        grid={"model_error": [0.0, 0.5, 1.0], "disturbance_scale": [1.0, 10.0]},
        random={"payload": ["uniform", 0.0, 0.5]},
    ),
    "digital": Study(
        name="digital",
        grid={"sample_ratio": [1, 2, 5, 10], "delay": [0, 1, 2, 5]},
        random={"encoder_cpr": ["choice", [4096, 65536, 1048576]], "noise_omega": ["uniform", 0.0, 1e-2]},
    ),
}


def preset(name: str) -> Study:
    """The study preset ``name`` (one of :data:`PRESETS`) over every controller listed now (plugins included).

    Raises
    ------
    ValueError
        For an unknown name, listing the presets.

    Examples
    --------
    >>> from ansmc.sweep import PRESETS, preset
    >>> sorted(PRESETS)
    ['digital', 'paper', 'quick', 'robustness']
    >>> preset("robustness").axes
    ['delta_M', 'disturbance_scale']
    """
    if name not in PRESETS:
        raise ValueError(f"unknown preset {name!r}; available: {', '.join(PRESETS)}")
    return dataclasses.replace(PRESETS[name], controllers=names())


def load_study(path: str | Path) -> Study:
    """A study from a TOML file: ``name``, ``controllers``, ``seed`` and tables
    ``[grid]``, ``[random]``, ``[fixed]`` as in :class:`Study`.

    Examples
    --------
    >>> from pathlib import Path
    >>> from ansmc.sweep import load_study
    >>> _ = Path("study.toml").write_text('name = "mine"\\ncontrollers = ["smc"]\\nseed = 1\\n[grid]\\ndelta_M = [0.0, 0.5]\\n')
    >>> study = load_study("study.toml")
    >>> study.name, study.controllers, study.grid
    ('mine', ('smc',), {'delta_M': [0.0, 0.5]})
    """
    data = read_toml(path, "study")
    unknown = set(data) - {"name", "controllers", "seed", "grid", "random", "fixed"}
    if unknown:
        raise InputError(f"{path}: unknown keys {', '.join(sorted(unknown))}")
    data.setdefault("name", Path(path).stem)
    try:
        return Study(**data)
    except ValueError as err:
        raise InputError(f"{path}: {err}") from None
