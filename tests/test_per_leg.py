"""Per-leg mass data (the optional [legs] table): file format, unchanged hashes, and every
model built from it (CasADi, SymPy, Pinocchio, MuJoCo) agreeing."""

from __future__ import annotations

import numpy as np
import pytest

from ansmc import Geometry, GeometryError
from ansmc.derive.casadi_model import model_functions
from ansmc.derive.numeric import SymPyModel
from ansmc.kinematics import sample_workspace
from conftest import EXAMPLES
from engines import consistent_state

#: The content hash of every example written before [legs] existed: adding the table must not move them.
PINNED = {
    "asymmetric": "8e830abf48e1f4c740b5eca85a926a0c03c967ee4295e020235bb1c0cef9855a",
    "asymmetric_base": "f3da399a8c08738a1fa16c526954b1a4cdaee6122e2a313f25575e052293bcab",
    "larger": "7dbe2a100ca8865655fa369373cb33931d5ac645389e95dac78b25fc94b5ee41",
    "mixed_branch": "c5b62a1f226174c7f71389b3fd593171340bd7112c4e83f21a98d320a35613ea",
    "nonuniform_masses": "669af8252aefa9749f59fdb9a172bf02b1dd20ca2357de34d4f29c8cfd7155fa",
    "table_i": "89efb69c02961a882752f55ed2bb795633bc090c90dc26741dd9eb134636d331",
}


@pytest.fixture(scope="module")
def per_leg() -> Geometry:
    return Geometry.from_toml(EXAMPLES / "per_leg.toml")


def test_existing_hashes_do_not_change() -> None:
    for name, digest in PINNED.items():
        geom = Geometry.from_toml(EXAMPLES / f"{name}.toml")
        assert geom.content_hash == digest, name
        assert geom.legs == () and geom.active_links == (geom.active_link,) * 3


def test_legs_table_reads_round_trips_and_changes_the_hash(per_leg: Geometry, tmp_path) -> None:
    assert [link.mass for link in per_leg.active_links] == [0.5028, 0.541, 0.47]
    assert [link.com for link in per_leg.active_links] == [0.1, 0.108, 0.094]
    assert [link.inertia for link in per_leg.active_links] == [0.0019971] * 3          # shared default
    assert [link.inertia for link in per_leg.passive_links] == [0.0024823, 0.0022, 0.0027]
    path = tmp_path / "again.toml"
    path.write_text(per_leg.to_toml())
    assert Geometry.from_toml(path) == per_leg and Geometry.from_toml(path).content_hash == per_leg.content_hash
    assert per_leg.content_hash != PINNED["table_i"]


@pytest.mark.parametrize("edit, message", [
    ("active_mass = [0.5028, 0.541, 0.47]", "unknown key [legs].activ_mass (did you mean 'active_mass'?)"),
    ("passive_mass = [0.5512, 0.52, 0.60]", "[legs].passive_mass[1]: must be positive, got -0.52"),
    ("active_com = [0.1, 0.108, 0.094]", "[legs].active_com: must have 3 entries, got 2"),
])
def test_bad_legs_table_names_the_key(edit: str, message: str, tmp_path) -> None:
    text = (EXAMPLES / "per_leg.toml").read_text()
    bad = {"active_mass": edit.replace("active_mass", "activ_mass"),
           "passive_mass": edit.replace("0.52", "-0.52"),
           "active_com": "active_com = [0.1, 0.108]"}[edit.split(" ")[0]]
    path = tmp_path / "bad.toml"
    path.write_text(text.replace(edit, bad))
    with pytest.raises(GeometryError) as err:
        Geometry.from_toml(path)
    assert message in str(err.value) and str(path) in str(err.value)


def test_every_model_uses_the_legs(per_leg: Geometry) -> None:
    pinocchio = pytest.importorskip("engines.pinocchio_3rrr", reason="pin (Pinocchio) not installed")
    mujoco_engine = pytest.importorskip("engines.mujoco_3rrr", reason="mujoco not installed")
    fns, sympy_model = model_functions(per_leg), SymPyModel(per_leg)
    shared = model_functions(Geometry.table_i())
    rng = np.random.default_rng(3)
    for X in sample_workspace(per_leg, 20, rng):
        v = rng.normal(0.0, 1.0, 3)
        q, dq = consistent_state(per_leg.to_dict(), X, v)
        M, bias = fns["mass_matrix"](X).full(), fns["coriolis_matrix"](X, v).full() @ v
        for engine in (pinocchio, mujoco_engine):
            M_ref, bias_ref = engine.active_joint_dynamics(per_leg.to_dict(), q, dq)
            assert np.max(np.abs(M - M_ref)) <= 1e-9 * np.max(np.abs(M_ref))
            assert np.max(np.abs(bias - bias_ref)) <= 1e-9 * np.max(np.abs(bias_ref))
        assert np.max(np.abs(sympy_model.mass_matrix(X) - M)) <= 1e-12 * np.max(np.abs(M))
        assert np.max(np.abs(M - shared["mass_matrix"](X).full())) > 1e-3 * np.max(np.abs(M))   # the legs matter
