"""A simulation scenario: controller, plant uncertainties, reference, integration.

The defaults are the paper's section IV (conventions §5): Table II gains, 10 % model
error, friction, the disturbance from t = 8 s, the circle of eq. (30), ode5
at h = 1 ms for 20 s, the controller evaluated continuously. Every option is
validated before any simulation starts.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np

from ansmc import kinematics
from ansmc.controllers import default_gains, gains_class, get
from ansmc.geometry import Geometry
from ansmc.sim.integrators import TABLEAUS
from ansmc.sim.plant import PlantOptions
from ansmc.sim.fourier import FourierTrajectory
from ansmc.sim.trajectory import Circle

__all__ = ["BYTES_PER_STEP", "MODES", "Scenario"]

#: Memory of a closed-loop result per step (measured: 464 B for every controller and backend),
#: with a factor 2 for the chunks and copies made while it is assembled.
BYTES_PER_STEP = 2 * 464


def _available_memory() -> int | None:
    """``MemAvailable`` in bytes, or None when /proc/meminfo cannot be read."""
    try:
        with open("/proc/meminfo", encoding="ascii") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        return None
    return None

#: ``continuous``: the controller is evaluated in every integrator stage and its
#: states are integrated with the plant (the paper's Simulink set-up).
#: ``sampled``: tau held for one step (zero-order hold), controller states
#: updated once per step by forward Euler (what a microcontroller runs).
MODES = ("continuous", "sampled")


@dataclass(frozen=True)
class Scenario:
    """One closed-loop simulation.

    Attributes
    ----------
    controller : str
        ``smc``, ``ansmc_pid`` or ``ansmc_itsm``.
    gains : SMCGains | PIDGains | ITSMGains or None
        None: Table II.
    plant : PlantOptions
    trajectory : Circle or FourierTrajectory
        The paper's circle (default) or a trajectory file's series (:mod:`ansmc.sim.fourier`).
    duration : float
        s.
    h : float
        Fixed step, s.
    mode : {"continuous", "sampled"}
    integrator : {"ode5", "rk4"}

    Examples
    --------
    >>> import dataclasses
    >>> from ansmc.sim import Scenario
    >>> paper = Scenario()
    >>> paper.controller, paper.mode, paper.integrator, paper.h, paper.n_steps
    ('ansmc_itsm', 'continuous', 'ode5', 0.001, 20000)
    >>> no_friction = dataclasses.replace(paper, plant=dataclasses.replace(paper.plant, friction=False))
    >>> no_friction.plant.friction, paper.plant.friction
    (False, True)
    """

    controller: str = "ansmc_itsm"
    gains: Any = None
    plant: PlantOptions = field(default_factory=PlantOptions)
    trajectory: Circle | FourierTrajectory = field(default_factory=Circle)
    duration: float = 20.0
    h: float = 1e-3
    mode: str = "continuous"
    integrator: str = "ode5"

    def __post_init__(self) -> None:
        get(self.controller)                    # ValueError naming the registered controllers
        if self.gains is None:
            object.__setattr__(self, "gains", default_gains(self.controller))
        elif type(self.gains) is not gains_class(self.controller):
            raise ValueError(f"controller {self.controller!r} needs {gains_class(self.controller).__name__}, "
                             f"got {type(self.gains).__name__}")
        if self.mode not in MODES:
            raise ValueError(f"unknown mode {self.mode!r}; available: {', '.join(MODES)}")
        if self.integrator not in TABLEAUS:
            raise ValueError(f"unknown integrator {self.integrator!r}; available: {', '.join(TABLEAUS)}")
        if not (math.isfinite(self.h) and self.h > 0):
            raise ValueError(f"step h must be positive and finite, got {self.h}")
        if not (math.isfinite(self.duration) and self.duration > 0):
            raise ValueError(f"duration must be positive and finite, got {self.duration}")
        if abs(self.n_steps * self.h - self.duration) > 1e-9 * self.duration:
            raise ValueError(f"duration {self.duration} s is not a whole number of steps h = {self.h} s")

    @property
    def n_steps(self) -> int:
        """Number of integration steps, ``duration / h``.

        Examples
        --------
        >>> from ansmc.sim import Scenario
        >>> Scenario().n_steps, Scenario(duration=0.5, h=1e-4).n_steps
        (20000, 5000)
        """
        return int(round(self.duration / self.h))

    @property
    def times(self) -> np.ndarray:
        """Sample times ``k h``, k = 0..n_steps, s.

        Examples
        --------
        >>> from ansmc.sim import Scenario
        >>> t = Scenario(duration=0.01).times
        >>> t.shape, t[:3]
        ((11,), array([0.   , 0.001, 0.002]))
        """
        return np.arange(self.n_steps + 1) * self.h

    def replace(self, **changes: Any) -> "Scenario":
        """A copy with fields changed (``gains`` reset to defaults when the controller changes).

        Examples
        --------
        >>> from ansmc.controllers import SMCGains
        >>> from ansmc.sim import Scenario
        >>> short = Scenario(duration=2.0)
        >>> smc = short.replace(controller="smc")
        >>> smc.controller, smc.gains, smc.duration
        ('smc', SMCGains(c=(10.0, 10.0, 10.0), kappa=(0.9, 0.9, 0.9), H=(5.0, 5.0, 5.0)), 2.0)
        >>> short.replace(gains=SMCGains())
        Traceback (most recent call last):
        ...
        ValueError: controller 'ansmc_itsm' needs ITSMGains, got SMCGains
        """
        if "controller" in changes and "gains" not in changes:
            changes["gains"] = None
        return dataclasses.replace(self, **changes)

    def check_workspace(self, geom: Geometry) -> dict[str, float]:
        """Check that the reference stays in the workspace (see :func:`kinematics.check_path`).

        The reference is sampled at every step and at 4 points within it. The margins are
        computed once per process for each robot, reference, duration and step (the
        controllers of one comparison share them).

        Examples
        --------
        >>> import ansmc
        >>> from ansmc.sim import Circle, Scenario
        >>> geom = ansmc.Geometry.table_i()
        >>> margins = Scenario(duration=2.0).check_workspace(geom)
        >>> {name: round(value, 3) for name, value in margins.items()}
        {'serial_min': 0.825, 'serial_threshold': 0.1, 'parallel_min': 0.742, 'parallel_threshold': 0.05}
        >>> Scenario(trajectory=Circle(radius=0.2), duration=2.0).check_workspace(geom)
        Traceback (most recent call last):
        ...
        ansmc.errors.UnreachablePoseError: leg 1 cannot reach the path at t = 0 s, pose [0.45, 0.144338, 0.0]
        """
        self.check_memory()
        return dict(_check_reference(geom, self.trajectory, self.duration, self.n_steps))

    def memory_bytes(self) -> int:
        """Bytes a run of this scenario holds at its peak: the reference sampled 4 times per step
        for the workspace check (poses and times, 32 B a sample) and the result (states, errors,
        torques and the logged signals, :data:`BYTES_PER_STEP` a step).

        Examples
        --------
        The paper's 20 s at 1 ms and a thousand times as many steps:

        >>> from ansmc.sim import Scenario
        >>> round(Scenario().memory_bytes() / 2**20, 1), round(Scenario(h=1e-6).memory_bytes() / 2**30, 1)   # MiB, GiB
        (20.1, 19.7)
        """
        return 4 * self.n_steps * 32 + (self.n_steps + 1) * BYTES_PER_STEP

    def check_memory(self, runs: int = 1) -> None:
        """Refuse, before anything is allocated, ``runs`` runs that would not fit in the memory
        available (``MemAvailable`` of /proc/meminfo; no check where it cannot be read).

        Raises
        ------
        MemoryError
            Naming the duration, the step and the memory needed and available.

        Examples
        --------
        >>> from ansmc.sim import Scenario
        >>> Scenario().check_memory() is None                         # 20 s at 1 ms fits
        True
        >>> Scenario(duration=1e5, h=1e-6).check_memory()
        Traceback (most recent call last):
        ...
        MemoryError: --duration 100000 s at --h 1e-06 s is 100000000000 steps: 1 run(s) need about 9.83e+04 GiB, ... GiB is available; shorten the run or raise the step
        """
        need = runs * self.memory_bytes()
        have = _available_memory()
        if have is not None and need > have:
            raise MemoryError(f"--duration {self.duration:g} s at --h {self.h:g} s is {self.n_steps} steps: "
                              f"{runs} run(s) need about {need / 2**30:.3g} GiB, {have / 2**30:.3g} GiB is "
                              "available; shorten the run or raise the step")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready description.

        Examples
        --------
        >>> import json
        >>> from ansmc.sim import Scenario
        >>> d = Scenario(controller="smc", duration=2.0).to_dict()
        >>> sorted(d), d["gains"]
        (['controller', 'duration', 'gains', 'h', 'integrator', 'mode', 'plant', 'trajectory'], {'c': (10.0, 10.0, 10.0), 'kappa': (0.9, 0.9, 0.9), 'H': (5.0, 5.0, 5.0)})
        >>> len(json.dumps(d)) > 100
        True
        """
        return {
            "controller": self.controller,
            "gains": dataclasses.asdict(self.gains),
            "plant": dataclasses.asdict(self.plant),
            "trajectory": dataclasses.asdict(self.trajectory),
            "duration": self.duration, "h": self.h, "mode": self.mode, "integrator": self.integrator,
        }


@lru_cache(maxsize=32)
def _check_reference(geom: Geometry, trajectory: Circle, duration: float, n_steps: int) -> dict[str, float]:
    t = np.linspace(0.0, duration, 4 * n_steps + 1)
    return kinematics.check_path(geom, trajectory.poses(geom, t), t)
