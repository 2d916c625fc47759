"""Robot geometry and mass data of a 3-RRR planar parallel manipulator.

A :class:`Geometry` is immutable and validated on construction. It is built
from the paper's Table I (:meth:`Geometry.table_i`) or from the TOML file
format of conventions §3 (:meth:`Geometry.from_toml`). Its :attr:`Geometry.content_hash`
identifies the physical robot (everything but the name) and keys every
derived or generated artefact.

Conventions (conventions §1-§2), SI units throughout:

* base joints ``A_i`` in the world frame, (3, 2) in m;
* platform vertex ``C_i = P + R(phi) * l3 * [cos alpha_i, sin alpha_i]``;
* active link ``A_i -> B_i`` of length ``l1``, passive link ``B_i -> C_i`` of
  length ``l2``; centres of mass at ``com`` from the link's proximal joint;
* ``branch[i] = +1`` selects the elbow with ``theta_p_i in (0, pi)``.
"""

from __future__ import annotations

import difflib
import hashlib
import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

from ansmc.errors import GeometryError
from ansmc.kinematics import check_pose
from ansmc.tomlfile import bounded, read_toml
from ansmc.tomlfile import table as checked_table

__all__ = ["Geometry", "GeometryError", "Link", "Platform"]

#: A robot's name becomes part of every C symbol (``ansmc_<name>_...``) and CasADi function name.
_NAME_MAX = 40
_NAME = re.compile(r"[A-Za-z](?:_?[A-Za-z0-9])*")


@dataclass(frozen=True)
class Link:
    """A rigid link between two hinges.

    Attributes
    ----------
    length : float
        Distance between the two hinges, m.
    mass : float
        kg.
    com : float
        Distance of the centre of mass from the proximal hinge, along the link, m.
    inertia : float
        Moment of inertia about the centre of mass, about z, kg m^2.
    """

    length: float
    mass: float
    com: float
    inertia: float


@dataclass(frozen=True)
class Platform:
    """The moving platform (end effector).

    Attributes
    ----------
    circumradius : float
        Distance ``l3`` from the platform point P to each vertex C_i, m.
    vertex_angles_deg : tuple of 3 float
        Angle of vertex i in the platform frame, degrees.
    mass : float
        kg, centre of mass at P.
    inertia : float
        Moment of inertia about P, about z, kg m^2.
    """

    circumradius: float
    vertex_angles_deg: tuple[float, float, float]
    mass: float
    inertia: float


# The file format of conventions §3: table -> key -> expected kind.
_SCHEMA: dict[str, dict[str, str]] = {
    "base": {"A": "points3"},
    "platform": {"circumradius": "positive", "vertex_angles_deg": "vector3",
                 "mass": "positive", "inertia": "positive"},
    "active_link": {"length": "positive", "mass": "positive", "com": "nonnegative",
                    "inertia": "positive"},
    "passive_link": {"length": "positive", "mass": "positive", "com": "nonnegative",
                     "inertia": "positive"},
    "kinematics": {"branch": "branch3", "home": "vector3"},
}


#: The optional ``[legs]`` table: per-leg mass data overriding the shared
#: ``[active_link]`` / ``[passive_link]`` values, each an array of 3 (leg 1, 2, 3).
_LEG_SCHEMA: dict[str, str] = {f"{part}_{key}": ("nonnegative3" if key == "com" else "positive3")
                               for part in ("active", "passive") for key in ("mass", "com", "inertia")}


#: Tables a geometry file may hold for other readers: ``[trajectory]`` is the
#: reference ``ansmc generate`` checks (see :func:`ansmc.sim.trajectory.trajectory_from_toml`),
#: ``[gains.<controller>]`` the robot's controller gains (:func:`ansmc.controllers.gains_tables`).
_OPTIONAL_TABLES = ("trajectory", "gains")


@dataclass(frozen=True)
class Geometry:
    """Validated, immutable description of one 3-RRR robot.

    Attributes
    ----------
    name : str
        Identifier used for output folders (``derivation/<name>/``).
    base : tuple of 3 (x, y) tuples
        Base joint positions A_i, m.
    platform : Platform
    active_link, passive_link : Link
    branch : tuple of 3 int
        +1: elbow with theta_p in (0, pi); -1: the mirror, per leg.
    home : tuple of 3 float
        Home pose (x, y, phi) in m, m, rad: the robot's initial pose, the
        starting guess of forward kinematics.
    legs : tuple of (key, (3 floats)) pairs
        Per-leg mass data (the optional ``[legs]`` table, sorted by key:
        ``active_mass``, ``passive_inertia``, ...); empty when every leg uses the
        shared tables. Read the links of each leg through :attr:`active_links`
        and :attr:`passive_links`.

    Raises
    ------
    GeometryError
        On construction, if a value is non-finite or non-positive where it
        must be positive, if base joints coincide, or if the home pose cannot
        be reached or is near a singularity.

    Examples
    --------
    >>> import dataclasses
    >>> import ansmc
    >>> geom = ansmc.Geometry.table_i()
    >>> geom.name, geom.active_link.length, geom.branch
    ('table_i', 0.2, (1, 1, 1))
    >>> longer = dataclasses.replace(geom, name="longer",
    ...                              active_link=dataclasses.replace(geom.active_link, length=0.25))
    >>> longer.content_hash == geom.content_hash
    False
    >>> dataclasses.replace(geom, home=(0.9, 0.1, 0.0))
    Traceback (most recent call last):
    ...
    ansmc...GeometryError: geometry 'table_i': [kinematics].home [0.9, 0.1, 0.0]: ...
    """

    name: str
    base: tuple[tuple[float, float], tuple[float, float], tuple[float, float]]
    platform: Platform
    active_link: Link
    passive_link: Link
    branch: tuple[int, int, int]
    home: tuple[float, float, float]
    legs: tuple[tuple[str, tuple[float, float, float]], ...] = ()
    content_hash: str = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        _check_name(self.name, f"geometry {self.name!r}")
        _check_values(self.to_dict(), source=f"geometry {self.name!r}")
        _check_base(self.base, source=f"geometry {self.name!r}")
        _check_scale(self, source=f"geometry {self.name!r}")
        payload = json.dumps(_physical_content(self), sort_keys=True)
        object.__setattr__(self, "content_hash", hashlib.sha256(payload.encode()).hexdigest())
        try:
            check_pose(self, self.home)
        except GeometryError as err:
            raise GeometryError(f"geometry {self.name!r}: [kinematics].home {list(self.home)}: {err}") from None

    # ------------------------------------------------------------------ builders
    @classmethod
    def table_i(cls) -> "Geometry":
        """The paper's robot: Table I with the base and conventions of conventions §1.

        Examples
        --------
        >>> import ansmc
        >>> ansmc.Geometry.table_i().home
        (0.25, 0.14433756729740643, 0.0)
        """
        s3 = math.sqrt(3.0)
        return cls(
            name="table_i",
            base=((0.0, 0.0), (0.5, 0.0), (0.25, 0.25 * s3)),
            platform=Platform(0.072, (210.0, 330.0, 90.0), 1.1985, 6.0742e-3),
            active_link=Link(0.2, 0.5028, 0.1, 1.9971e-3),
            passive_link=Link(0.2, 0.5512, 0.1, 2.4823e-3),
            branch=(1, 1, 1),
            home=(0.25, s3 / 12.0, 0.0),
        )

    @classmethod
    def from_toml(cls, path: str | Path) -> "Geometry":
        """Read a geometry file (conventions §3).

        Raises
        ------
        GeometryError
            Naming the file, the key and the problem, for a file that cannot
            be read or parsed, a missing or unknown key, a value of the wrong
            type or range, or a home pose that cannot be assembled.

        Examples
        --------
        >>> from pathlib import Path
        >>> import ansmc
        >>> _ = Path("robot.toml").write_text(ansmc.Geometry.table_i().to_toml().replace("0.072", "0.08"))
        >>> ansmc.Geometry.from_toml("robot.toml").platform.circumradius
        0.08
        >>> _ = Path("bad.toml").write_text(ansmc.Geometry.table_i().to_toml().replace("mass = 0.5028", "mass = -1"))
        >>> ansmc.Geometry.from_toml("bad.toml")
        Traceback (most recent call last):
        ...
        ansmc...GeometryError: bad.toml: [active_link].mass: must be positive, got -1
        """
        return cls.from_dict(read_toml(path, "geometry", GeometryError), source=str(path))

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], source: str = "geometry") -> "Geometry":
        """Build from the parsed TOML structure of conventions §3 (see :meth:`to_dict`).

        Examples
        --------
        >>> import ansmc
        >>> geom = ansmc.Geometry.table_i()
        >>> ansmc.Geometry.from_dict(geom.to_dict()) == geom
        True
        """
        _check_keys(data, source)
        _check_values(data, source)
        name = data.get("name", Path(source).stem)
        _check_name(name, source)
        base = tuple((float(p[0]), float(p[1])) for p in data["base"]["A"])
        _check_base(base, source)
        pl, al, pa, kin = (data[k] for k in ("platform", "active_link", "passive_link", "kinematics"))
        try:
            return cls(
                name=name,
                base=base,  # type: ignore[arg-type]
                platform=Platform(float(pl["circumradius"]),
                                  tuple(float(a) for a in pl["vertex_angles_deg"]),  # type: ignore[arg-type]
                                  float(pl["mass"]), float(pl["inertia"])),
                active_link=Link(*(float(al[k]) for k in ("length", "mass", "com", "inertia"))),
                passive_link=Link(*(float(pa[k]) for k in ("length", "mass", "com", "inertia"))),
                branch=tuple(int(b) for b in kin["branch"]),  # type: ignore[arg-type]
                home=tuple(float(h) for h in kin["home"]),  # type: ignore[arg-type]
                legs=tuple(sorted((k, tuple(float(x) for x in v)) for k, v in data.get("legs", {}).items())),
            )
        except GeometryError as err:
            raise GeometryError(str(err).replace(f"geometry {name!r}", source, 1)) from None

    # --------------------------------------------------------------- accessors
    def to_dict(self) -> dict[str, Any]:
        """The TOML structure of conventions §3 (round-trips through :meth:`from_dict`).

        Examples
        --------
        >>> import ansmc
        >>> ansmc.Geometry.table_i().to_dict()["kinematics"]
        {'branch': [1, 1, 1], 'home': [0.25, 0.14433756729740643, 0.0]}
        """
        return {
            "name": self.name,
            "base": {"A": [list(p) for p in self.base]},
            "platform": {"circumradius": self.platform.circumradius,
                         "vertex_angles_deg": list(self.platform.vertex_angles_deg),
                         "mass": self.platform.mass, "inertia": self.platform.inertia},
            "active_link": _link_dict(self.active_link),
            "passive_link": _link_dict(self.passive_link),
            "kinematics": {"branch": list(self.branch), "home": list(self.home)},
        } | ({"legs": {key: list(values) for key, values in self.legs}} if self.legs else {})

    def to_toml(self) -> str:
        """The geometry as a TOML file text (floats written with full precision).

        Examples
        --------
        >>> import ansmc
        >>> print(ansmc.Geometry.table_i().to_toml().splitlines()[-3:])
        ['[kinematics]', 'branch = [1, 1, 1]', 'home = [0.25, 0.14433756729740643, 0.0]']
        """
        lines = [f'name = "{self.name}"']
        for table, entries in self.to_dict().items():
            if table == "name":
                continue
            lines.append(f"\n[{table}]")
            lines += [f"{key} = {_toml_value(value)}" for key, value in entries.items()]
        return "\n".join(lines) + "\n"

    @property
    def active_links(self) -> tuple[Link, Link, Link]:
        """The active link of each leg: the shared table with the ``[legs]`` overrides.

        Examples
        --------
        A heavier first leg, given per leg in ``[legs]`` (kg):

        >>> import dataclasses
        >>> import ansmc
        >>> geom = ansmc.Geometry.table_i()
        >>> heavy = dataclasses.replace(geom, legs=(("active_mass", (0.5, 0.2, 0.2)),))
        >>> [link.mass for link in heavy.active_links]
        [0.5, 0.2, 0.2]
        >>> [link.mass for link in geom.active_links] == [geom.active_link.mass] * 3
        True
        """
        return self._leg_links("active", self.active_link)

    @property
    def passive_links(self) -> tuple[Link, Link, Link]:
        """The passive link of each leg: the shared table with the ``[legs]`` overrides.

        Examples
        --------
        >>> import ansmc
        >>> geom = ansmc.Geometry.table_i()
        >>> len(geom.passive_links), geom.passive_links[0] == geom.passive_link
        (3, True)
        """
        return self._leg_links("passive", self.passive_link)

    def _leg_links(self, part: str, shared: Link) -> tuple[Link, Link, Link]:
        given = dict(self.legs)
        return tuple(Link(shared.length, *(given.get(f"{part}_{key}", (getattr(shared, key),) * 3)[i]
                                          for key in ("mass", "com", "inertia")))
                     for i in range(3))  # type: ignore[return-value]

    def vertex_offsets(self) -> tuple[tuple[float, float], ...]:
        """Platform vertices C_i - P in the platform frame, (3, 2) in m.

        Examples
        --------
        >>> import numpy as np
        >>> import ansmc
        >>> np.array(ansmc.Geometry.table_i().vertex_offsets()).round(4)
        array([[-0.0624, -0.036 ],
               [ 0.0624, -0.036 ],
               [ 0.    ,  0.072 ]])
        """
        r = self.platform.circumradius
        return tuple((r * math.cos(math.radians(a)), r * math.sin(math.radians(a)))
                     for a in self.platform.vertex_angles_deg)


# ----------------------------------------------------------------- validation
def _check_keys(data: Mapping[str, Any], source: str) -> None:
    if not isinstance(data, Mapping):
        raise GeometryError(f"{source}: expected a table of tables, got {type(data).__name__}")
    for table in data:
        if table not in ("name", "legs", *_OPTIONAL_TABLES) and table not in _SCHEMA:
            raise GeometryError(f"{source}: unknown table [{table}]{_suggest(table, _SCHEMA)}")
        if table in _OPTIONAL_TABLES:
            checked_table(data[table], f"{source}: {table}", GeometryError)
    if "legs" in data:
        if not isinstance(data["legs"], Mapping):
            raise GeometryError(f"{source}: [legs] must be a table, got {type(data['legs']).__name__}")
        for key in data["legs"]:
            if key not in _LEG_SCHEMA:
                raise GeometryError(f"{source}: unknown key [legs].{key}{_suggest(key, _LEG_SCHEMA)}")
    for table, keys in _SCHEMA.items():
        if table not in data:
            raise GeometryError(f"{source}: missing table [{table}]")
        if not isinstance(data[table], Mapping):
            raise GeometryError(f"{source}: [{table}] must be a table, got {type(data[table]).__name__}")
        for key in data[table]:
            if key not in keys:
                raise GeometryError(f"{source}: unknown key [{table}].{key}{_suggest(key, keys)}")
        for key in keys:
            if key not in data[table]:
                raise GeometryError(f"{source}: missing key [{table}].{key}")


def _check_values(data: Mapping[str, Any], source: str) -> None:
    for table, keys in _SCHEMA.items():
        for key, kind in keys.items():
            _check_value(data[table][key], kind, f"{source}: [{table}].{key}")
    for key, value in data.get("legs", {}).items():
        where = f"{source}: [legs].{key}"
        for j, v in enumerate(_sequence(value, 3, where)):
            _check_value(v, _LEG_SCHEMA[key][:-1], f"{where}[{j}]")


def _check_value(value: Any, kind: str, where: str) -> None:
    if kind in ("positive", "nonnegative"):
        x = _number(value, where)
        if kind == "positive" and not x > 0:
            raise GeometryError(f"{where}: must be positive, got {value!r}")
        if kind == "nonnegative" and not x >= 0:
            raise GeometryError(f"{where}: must be non-negative, got {value!r}")
    elif kind == "vector3":
        for j, v in enumerate(_sequence(value, 3, where)):
            _number(v, f"{where}[{j}]")
    elif kind == "points3":
        for j, p in enumerate(_sequence(value, 3, where)):
            for k, v in enumerate(_sequence(p, 2, f"{where}[{j}]")):
                _number(v, f"{where}[{j}][{k}]")
    elif kind == "branch3":
        for j, b in enumerate(_sequence(value, 3, where)):
            if isinstance(b, bool) or b not in (1, -1):
                raise GeometryError(f"{where}[{j}]: must be +1 or -1, got {b!r}")


def _number(value: Any, where: str) -> float:
    return bounded(value, where, error=GeometryError)


def _sequence(value: Any, n: int, where: str) -> list[Any]:
    if isinstance(value, (str, bytes, Mapping)) or not hasattr(value, "__len__"):
        raise GeometryError(f"{where}: must be an array of {n}, got {type(value).__name__} {value!r}")
    if len(value) != n:
        raise GeometryError(f"{where}: must have {n} entries, got {len(value)}")
    return list(value)


def _check_name(name: Any, source: str) -> None:
    if not (isinstance(name, str) and len(name) <= _NAME_MAX and _NAME.fullmatch(name)):
        raise GeometryError(f"{source}: name: {name!r} is not a C-safe name: an ASCII letter, then ASCII "
                            "letters and digits joined by single underscores (no leading, trailing or double _), "
                            f"at most {_NAME_MAX} characters, e.g. 'my_robot'")


def _check_base(base: Any, source: str) -> None:
    # Relative to the base's own size: a correct robot scaled by 1e-6 is still a triangle.
    size = max(math.dist(base[i], base[j]) for i in range(3) for j in range(i + 1, 3))
    for i in range(3):
        for j in range(i + 1, 3):
            if not math.dist(base[i], base[j]) > 1e-9 * size:
                raise GeometryError(f"{source}: [base].A: joints A{i + 1} and A{j + 1} coincide")
    (ax, ay), (bx, by), (cx, cy) = base
    if abs((bx - ax) * (cy - ay) - (by - ay) * (cx - ax)) < 1e-9 * size * size:
        raise GeometryError(f"{source}: [base].A: the three base joints are collinear")


#: Ranges relative to the robot's own scale (the active link length L and the platform mass m):
#: lengths within RATIO of L, masses within RATIO of m, each inertia within [1e-9, 1e3] of
#: its body's mass times its length squared, every centre of mass on its link.
RATIO = 1e6
_LENGTH_RANGE = (1e-9, 1e9)  # m, absolute: what double precision represents with margin
_MASS_RANGE = (1e-12, 1e12)  # kg


def _check_scale(geom: "Geometry", source: str) -> None:
    L, m = geom.active_link.length, geom.platform.mass
    if not _LENGTH_RANGE[0] <= L <= _LENGTH_RANGE[1]:
        raise GeometryError(f"{source}: [active_link].length: must be in [{_LENGTH_RANGE[0]:g}, "
                            f"{_LENGTH_RANGE[1]:g}] m, got {L!r}")
    if not _MASS_RANGE[0] <= m <= _MASS_RANGE[1]:
        raise GeometryError(f"{source}: [platform].mass: must be in [{_MASS_RANGE[0]:g}, {_MASS_RANGE[1]:g}] kg, "
                            f"got {m!r}")
    size = max(math.dist(a, b) for a in geom.base for b in geom.base)
    lengths = {"[passive_link].length": geom.passive_link.length, "[platform].circumradius":
               geom.platform.circumradius, "[base].A (its largest side)": size}
    for where, value in lengths.items():
        if not L / RATIO <= value <= L * RATIO:
            raise GeometryError(f"{source}: {where}: {value!r} m is out of scale with [active_link].length = {L!r} m "
                                f"(must be within a factor {RATIO:g})")
    bodies = [(f"[{part}_link]" + (f" (leg {i + 1})" if geom.legs else ""), link.mass, link.inertia, link.length)
              for part in ("active", "passive") for i, link in enumerate(getattr(geom, f"{part}_links"))]
    bodies.append(("[platform]", geom.platform.mass, geom.platform.inertia, geom.platform.circumradius))
    for body, mass, inertia, length in bodies:
        if not m / RATIO <= mass <= m * RATIO:
            raise GeometryError(f"{source}: {body}.mass: {mass!r} kg is out of scale with [platform].mass = "
                                f"{m!r} kg (must be within a factor {RATIO:g})")
        ref = mass * length * length
        if not 1e-9 * ref <= inertia <= 1e3 * ref:
            raise GeometryError(f"{source}: {body}.inertia: {inertia!r} kg m^2 is out of scale with its mass "
                                f"times its length squared ({ref:.3g} kg m^2; must be within 1e-9 to 1e3 times it)")
    for part in ("active", "passive"):
        for i, link in enumerate(getattr(geom, f"{part}_links")):
            if not link.com <= link.length:
                raise GeometryError(f"{source}: [{part}_link].com" + (f" (leg {i + 1})" if geom.legs else "")
                                    + f": {link.com!r} m is beyond the link (length {link.length!r} m); "
                                    "the centre of mass lies on the link")


def _suggest(word: str, choices: Any) -> str:
    close = difflib.get_close_matches(word, list(choices), n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _link_dict(link: Link) -> dict[str, float]:
    return {"length": link.length, "mass": link.mass, "com": link.com, "inertia": link.inertia}


def _toml_value(value: Any) -> str:
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return repr(value)


def _physical_content(geom: Geometry) -> dict[str, Any]:
    # float.hex makes the hash exact and independent of repr rounding.
    def exact(v: Any) -> Any:
        if isinstance(v, float):
            return v.hex()
        if isinstance(v, dict):
            return {k: exact(x) for k, x in v.items()}
        if isinstance(v, list):
            return [exact(x) for x in v]
        return v

    content = geom.to_dict()
    del content["name"]
    return exact(content)
