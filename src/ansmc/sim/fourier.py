"""Periodic reference trajectories as finite Fourier series, and their file format.

A :class:`FourierTrajectory` moves the platform pose ``X = (x, y, phi)`` as

    X(t) = offset + sum_{k=1..N} a_k sin(k w t) + b_k cos(k w t),   w = 2 pi / period

per coordinate, with exact first and second derivatives. It has the interface of
:class:`ansmc.sim.trajectory.Circle` (``pose(xp, geom, t, harmonics)``,
``poses(geom, t)``), so the simulator, the sweep and the MuJoCo plant follow it
unchanged; the excitation design of :mod:`ansmc.identify.design` writes one.

Trajectory file (TOML), ``kind = "fourier"``::

    kind = "fourier"
    period = 10.0                      # s, base period of the series
    offset = [0.25, 0.1443, 0.0]       # m, m, rad
    [x]
    sin = [0.01, -0.004, ...]          # a_k, m (N entries, N the same for x, y, phi)
    cos = [0.002, 0.0, ...]            # b_k, m
    [y]                                # likewise, m
    [phi]                              # likewise, rad
    [design]                           # optional, for people: how it was made (ignored)

Lengths in m, angles in rad; ``sin[k-1]``, ``cos[k-1]`` multiply harmonic k.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ansmc.geometry import Geometry, GeometryError
from ansmc.sim.harmonics import Harmonics
from ansmc.tomlfile import bounded, read_toml

__all__ = ["FourierTrajectory", "read_trajectory", "write_trajectory", "COORDINATES"]

#: The tables of the file, one per pose coordinate.
COORDINATES = ("x", "y", "phi")


@dataclass(frozen=True)
class FourierTrajectory:
    """A periodic platform trajectory (see the module docstring).

    Attributes
    ----------
    period : float
        s.
    offset : tuple of 3 float
        m, m, rad.
    sin, cos : tuple of 3 tuples of N float
        Coefficients a_k, b_k per coordinate (x, y, phi), m or rad.
    """

    period: float
    offset: tuple[float, float, float]
    sin: tuple[tuple[float, ...], ...]
    cos: tuple[tuple[float, ...], ...]

    def __post_init__(self) -> None:
        if not (math.isfinite(self.period) and self.period > 0):
            raise ValueError(f"FourierTrajectory.period must be positive and finite, got {self.period}")
        n = len(self.sin[0]) if len(self.sin) == 3 else -1
        for name in ("sin", "cos"):
            rows = getattr(self, name)
            if len(rows) != 3 or any(len(r) != n for r in rows) or n < 1:
                raise ValueError(f"FourierTrajectory.{name} must be 3 rows of the same N >= 1 coefficients")
        if len(self.offset) != 3 or not np.all(np.isfinite(self.offset)) or not (
                np.all(np.isfinite(self.sin)) and np.all(np.isfinite(self.cos))):
            raise ValueError("FourierTrajectory: offset (3) and coefficients must be finite")

    @classmethod
    def from_arrays(cls, period: float, offset: np.ndarray, a: np.ndarray, b: np.ndarray) -> "FourierTrajectory":
        """From arrays: offset (3,), a and b (3, N)."""
        return cls(float(period), tuple(float(v) for v in offset),  # type: ignore[arg-type]
                   tuple(tuple(float(v) for v in row) for row in np.asarray(a)),
                   tuple(tuple(float(v) for v in row) for row in np.asarray(b)))

    @property
    def omega(self) -> float:
        """Base angular frequency ``2 pi / period``, rad/s."""
        return 2.0 * math.pi / self.period

    @property
    def n_harmonics(self) -> int:
        return len(self.sin[0])

    def pose(self, xp: Any, geom: Geometry, t: Any,
             harmonics: Harmonics | None = None) -> tuple[tuple[Any, Any, Any], ...]:
        """``(X, dX, ddX)``, each a triple (x, y, phi) of xp scalars or arrays (as :meth:`Circle.pose`).

        With ``harmonics`` (CasADi only), ``cos(k w t)``, ``sin(k w t)`` are its symbols.
        """
        w = self.omega
        out: list[list[Any]] = [[], [], []]
        for j in range(3):
            pos, vel, acc = self.offset[j] + 0.0 * t, 0.0 * t, 0.0 * t
            for k in range(1, self.n_harmonics + 1):
                a, b = self.sin[j][k - 1], self.cos[j][k - 1]
                if a == 0.0 and b == 0.0:
                    continue
                kw = k * w
                c, s = harmonics.cos_sin(kw) if harmonics is not None else (xp.cos(kw * t), xp.sin(kw * t))
                pos = pos + a * s + b * c
                vel = vel + kw * (a * c - b * s)
                acc = acc - kw * kw * (a * s + b * c)
            out[0].append(pos)
            out[1].append(vel)
            out[2].append(acc)
        return tuple(tuple(v) for v in out)  # type: ignore[return-value]

    def poses(self, geom: Geometry, t: np.ndarray) -> np.ndarray:
        """Poses at times t, (n, 3)."""
        return np.stack(self.pose(np, geom, np.asarray(t, dtype=float))[0], axis=-1)

    def states(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(X, dX, ddX)`` at times t, each (n, 3)."""
        X, dX, ddX = self.pose(np, None, np.asarray(t, dtype=float))  # type: ignore[arg-type]
        return np.stack(X, axis=-1), np.stack(dX, axis=-1), np.stack(ddX, axis=-1)


def write_trajectory(traj: FourierTrajectory, path: str | Path, design: dict[str, Any] | None = None) -> Path:
    """Write a trajectory file (format in the module docstring); ``design`` goes to ``[design]``."""
    def value(v: Any) -> str:
        if isinstance(v, (list, tuple)):
            return "[" + ", ".join(value(x) for x in v) + "]"
        if isinstance(v, str):
            return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
        return repr(float(v)) if not isinstance(v, (bool, int)) else repr(v).lower()

    lines = ["# ansmc trajectory file: X(t) = offset + sum_k sin[k-1] sin(k w t) + cos[k-1] cos(k w t),",
             "# w = 2 pi / period; x, y in m, phi in rad (see ansmc.sim.fourier).",
             'kind = "fourier"', f"period = {value(traj.period)}", f"offset = {value(traj.offset)}"]
    for j, name in enumerate(COORDINATES):
        lines += ["", f"[{name}]", f"sin = {value(traj.sin[j])}", f"cos = {value(traj.cos[j])}"]
    if design:
        lines += ["", "[design]"] + [f"{k} = {value(v)}" for k, v in design.items()]
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def read_trajectory(path: str | Path) -> FourierTrajectory:
    """Read a trajectory file.

    Raises
    ------
    GeometryError
        Naming the file and the key, for an unreadable file, a missing or unknown
        key, or a value of the wrong type or length.
    """
    path = Path(path)
    data = read_toml(path, "trajectory", GeometryError)
    known = {"kind", "period", "offset", "design", *COORDINATES}
    for key in data:
        if key not in known:
            raise GeometryError(f"{path}: unknown key {key!r}; known: {', '.join(sorted(known))}")
    for key in ("kind", "period", "offset", *COORDINATES):
        if key not in data:
            raise GeometryError(f"{path}: missing key {key!r} (see the format in ansmc.sim.fourier)")
    if data["kind"] != "fourier":
        raise GeometryError(f"{path}: kind: only \"fourier\" is known, got {data['kind']!r}")
    rows: dict[str, list[list[float]]] = {"sin": [], "cos": []}
    for name in COORDINATES:
        table = data[name]
        if not isinstance(table, dict) or set(table) != {"sin", "cos"}:
            raise GeometryError(f"{path}: [{name}] must hold exactly the keys sin and cos")
        for key in ("sin", "cos"):
            rows[key].append(_numbers(table[key], f"{path}: [{name}].{key}"))
    offset = _numbers(data["offset"], f"{path}: offset")
    period = _numbers([data["period"]], f"{path}: period")[0]
    if len(offset) != 3:
        raise GeometryError(f"{path}: offset: must have 3 entries (x, y, phi), got {len(offset)}")
    lengths = {len(r) for r in rows["sin"] + rows["cos"]}
    if len(lengths) != 1:
        raise GeometryError(f"{path}: every sin and cos array must have the same number of harmonics, "
                            f"got lengths {sorted(lengths)}")
    try:
        return FourierTrajectory.from_arrays(period, np.array(offset), np.array(rows["sin"]), np.array(rows["cos"]))
    except ValueError as err:
        raise GeometryError(f"{path}: {err}") from None


def _numbers(value: Any, where: str) -> list[float]:
    if not isinstance(value, list) or not value:
        raise GeometryError(f"{where}: expected a non-empty array of finite numbers, got {value!r}")
    return [bounded(v, f"{where}[{j}]", error=GeometryError) for j, v in enumerate(value)]
