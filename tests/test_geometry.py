"""Geometry: Table I, the TOML format, immutability, hashing, and every class of bad input."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import pytest

from ansmc import Geometry, GeometryError
from conftest import EXAMPLES


def test_table_i_matches_spec(table_i: Geometry) -> None:
    assert table_i.base == ((0.0, 0.0), (0.5, 0.0), (0.25, 0.25 * math.sqrt(3.0)))
    assert table_i.home == (0.25, math.sqrt(3.0) / 12.0, 0.0)
    assert table_i.active_link == dataclasses.replace(table_i.active_link, length=0.2, mass=0.5028,
                                                      com=0.1, inertia=1.9971e-3)
    assert (table_i.passive_link.mass, table_i.passive_link.inertia) == (0.5512, 2.4823e-3)
    assert (table_i.platform.mass, table_i.platform.inertia, table_i.platform.circumradius) == (1.1985, 6.0742e-3, 0.072)
    # At phi = 0 with P at the base centroid, C_i points at A_i (conventions §1).
    for (ax, ay), (cx, cy) in zip(table_i.base, table_i.vertex_offsets()):
        dx, dy = ax - table_i.home[0], ay - table_i.home[1]
        assert abs(dx * cy - dy * cx) < 1e-15 and dx * cx + dy * cy > 0


def test_spec_file_equals_table_i(table_i: Geometry) -> None:
    assert Geometry.from_toml(EXAMPLES / "table_i.toml") == table_i


def test_round_trip_and_hash(tmp_path: Path, geom: Geometry) -> None:
    path = tmp_path / "robot.toml"
    path.write_text(geom.to_toml())
    again = Geometry.from_toml(path)
    assert again == geom and again.content_hash == geom.content_hash
    renamed = Geometry.from_dict(geom.to_dict() | {"name": "other"})
    assert renamed.content_hash == geom.content_hash          # the hash is the physics, not the name
    heavier = geom.to_dict()
    heavier["platform"]["mass"] += 1e-12
    assert Geometry.from_dict(heavier).content_hash != geom.content_hash


def test_hash_is_stable(table_i: Geometry) -> None:
    # Recorded once: a change means every cached and generated artefact is invalidated.
    assert table_i.content_hash == "89efb69c02961a882752f55ed2bb795633bc090c90dc26741dd9eb134636d331"


def test_immutable(table_i: Geometry) -> None:
    with pytest.raises(dataclasses.FrozenInstanceError):
        table_i.home = (0.0, 0.0, 0.0)  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        table_i.active_link.length = 1.0  # type: ignore[misc]


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "robot.toml"
    path.write_text(text)
    return path


def _edited(table_i: Geometry, old: str, new: str) -> str:
    text = table_i.to_toml()
    assert old in text
    return text.replace(old, new, 1)


@pytest.mark.parametrize(("old", "new", "message"), [
    ("mass = 0.5028\n", "", r"missing key \[active_link\]\.mass"),
    ("[kinematics]", "[kinematic]", r"unknown table \[kinematic\] \(did you mean 'kinematics'\?\)"),
    ("circumradius", "radius", r"unknown key \[platform\]\.radius \(did you mean 'circumradius'\?\)"),
    ("length = 0.2\n", 'length = "0.2"\n', r"\[active_link\]\.length: must be a number, got str"),
    ("length = 0.2\n", "length = -0.2\n", r"\[active_link\]\.length: must be positive, got -0\.2"),
    ("mass = 0.5512", "mass = 0.0", r"\[passive_link\]\.mass: must be positive, got 0\.0"),
    ("inertia = 0.0060742", "inertia = nan", r"\[platform\]\.inertia: must be finite"),
    ("branch = [1, 1, 1]", "branch = [1, 1]", r"\[kinematics\]\.branch: must have 3 entries, got 2"),
    ("branch = [1, 1, 1]", "branch = [1, 0, 1]", r"\[kinematics\]\.branch\[1\]: must be \+1 or -1, got 0"),
    ("home = [", "home = 3 #", r"\[kinematics\]\.home: must be an array of 3"),
    ("[0.5, 0.0]", "[0.0, 0.0]", r"joints A1 and A2 coincide"),
    ("com = 0.1", "com = -0.1", r"\[active_link\]\.com: must be non-negative"),
])
def test_bad_file_names_key_and_problem(tmp_path: Path, table_i: Geometry, old: str, new: str, message: str) -> None:
    path = _write(tmp_path, _edited(table_i, old, new))
    with pytest.raises(GeometryError, match=message) as err:
        Geometry.from_toml(path)
    assert str(path) in str(err.value)


def test_unreachable_home(tmp_path: Path, table_i: Geometry) -> None:
    path = _write(tmp_path, _edited(table_i, "home = [0.25,", "home = [0.6,"))
    with pytest.raises(GeometryError, match=r"\[kinematics\]\.home .*leg \d cannot reach"):
        Geometry.from_toml(path)


def test_singular_home(tmp_path: Path, table_i: Geometry) -> None:
    # |A_i C_i| = 0.21668 m at home: passive links of 0.01672 m leave every leg almost straight.
    text = _edited(table_i, "[passive_link]\nlength = 0.2\nmass = 0.5512\ncom = 0.1",
                   "[passive_link]\nlength = 0.01672\nmass = 0.5512\ncom = 0.00836")
    with pytest.raises(GeometryError, match=r"\[kinematics\]\.home .*serial singularity: leg \d has "
                       r"\|sin theta_p\| = 0\.07\d* < threshold 0\.1"):
        Geometry.from_toml(_write(tmp_path, text))


def test_parallel_singular_home(tmp_path: Path, table_i: Geometry) -> None:
    # Turned by 0.73 rad the three passive-link lines meet in one point: B loses rank.
    text = _edited(table_i, "home = [0.25, 0.14433756729740643, 0.0]", "home = [0.25, 0.14433756729740643, 0.73]")
    with pytest.raises(GeometryError, match=r"parallel singularity: inverse condition number .* = 0\.0\d+ "
                       r"< threshold 0\.05"):
        Geometry.from_toml(_write(tmp_path, text))


def test_malformed_and_missing_file(tmp_path: Path) -> None:
    with pytest.raises(GeometryError, match=r"not valid TOML"):
        Geometry.from_toml(_write(tmp_path, "name = [unclosed"))
    with pytest.raises(GeometryError, match=r"absent.toml: no such geometry file"):
        Geometry.from_toml(tmp_path / "absent.toml")


def test_direct_construction_is_validated(table_i: Geometry) -> None:
    with pytest.raises(GeometryError, match=r"\[active_link\]\.length: must be positive"):
        dataclasses.replace(table_i, active_link=dataclasses.replace(table_i.active_link, length=0.0))
