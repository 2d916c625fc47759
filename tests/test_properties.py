"""Property-based tests (hypothesis): the model's invariants over random geometries and states.

Geometries are the paper's robot with every length, mass, inertia and base point perturbed
(and validated by :meth:`Geometry.from_dict`); states are poses around home that pass
:func:`ansmc.kinematics.check_pose` and random joint rates. Invariants: FK(IK(X)) = X, M
symmetric positive definite, dM/dt - 2C skew-symmetric, kinetic energy conserved in free
motion; and for the generated C: the same invariants, and statuses that agree with
:func:`~ansmc.kinematics.check_pose`. Deterministic (``derandomize``), no example database.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from ansmc import Geometry
from ansmc.derive.casadi_model import model_functions
from ansmc.geometry import GeometryError
from ansmc.kinematics import (PARALLEL_THRESHOLD, SERIAL_THRESHOLD, KinematicsError, check_pose, fk, ik,
                              parallel_measure, serial_measure)
from ansmc.export import load
from ansmc.runtime import CompilerNotFoundError, find_compiler
from ansmc.verify import free_motion_energy, skew_residual_function

SETTINGS = settings(deadline=None, derandomize=True, database=None)


def cases(n: int) -> settings:
    """The module's settings with ``n`` examples."""
    return settings(SETTINGS, max_examples=n)
TABLE_I = Geometry.table_i()


def _has_compiler() -> bool:
    try:
        find_compiler()
    except CompilerNotFoundError:
        return False
    return True


needs_cc = pytest.mark.skipif(not _has_compiler(), reason="needs a C compiler")

factor = st.floats(0.85, 1.15)


@st.composite
def geometries(draw: st.DrawFn) -> Geometry:
    """The paper's robot, every parameter perturbed; invalid draws are rejected."""
    d = TABLE_I.to_dict()
    d["name"] = "perturbed"
    d["base"]["A"] = [[a + draw(st.floats(-0.01, 0.01)) for a in point] for point in d["base"]["A"]]
    d["platform"]["circumradius"] *= draw(factor)
    for key in ("mass", "inertia"):
        d["platform"][key] *= draw(st.floats(0.5, 2.0))
    for link in ("active_link", "passive_link"):
        d[link]["length"] *= draw(factor)
        d[link]["com"] = d[link]["length"] * draw(st.floats(0.3, 0.7))
        for key in ("mass", "inertia"):
            d[link][key] *= draw(st.floats(0.5, 2.0))
    try:
        return Geometry.from_dict(d)
    except GeometryError:  # home unreachable or near a singularity for this draw
        assume(False)
        raise  # pragma: no cover


offsets = st.tuples(st.floats(-0.04, 0.04), st.floats(-0.04, 0.04), st.floats(-0.4, 0.4))
rates = st.tuples(*[st.floats(-2.0, 2.0)] * 3)


def valid_pose(geom: Geometry, offset: tuple[float, float, float]) -> np.ndarray:
    """home + offset, when it passes check_pose (else the example is rejected)."""
    X = np.asarray(geom.home) + offset
    try:
        check_pose(geom, X)
    except KinematicsError:
        assume(False)
    return X


@lru_cache(maxsize=64)
def casadi_model(geom: Geometry) -> dict:
    return {**model_functions(geom), "skew": skew_residual_function(geom)}


# ----------------------------------------------------------------- the model (CasADi, NumPy)
@cases(200)
@given(geom=geometries(), offset=offsets, guess=st.tuples(*[st.floats(-0.005, 0.005)] * 3))
def test_fk_of_ik_is_the_identity(geom: Geometry, offset, guess) -> None:
    X = valid_pose(geom, offset)
    theta_a, theta_p = ik(geom, X)
    assert np.all(geom.branch * np.sin(theta_p) > 0)            # the geometry's branch
    np.testing.assert_allclose(fk(geom, theta_a, X_guess=X + guess), X, atol=1e-10)


@cases(100)
@given(geom=geometries(), offset=offsets)
def test_mass_matrix_is_symmetric_positive_definite(geom: Geometry, offset) -> None:
    X = valid_pose(geom, offset)
    M = casadi_model(geom)["mass_matrix"](X).full()
    assert np.array_equal(M, M.T)                                   # mirrored: symmetric to the bit
    assert np.linalg.eigvalsh(M).min() > 0


@cases(100)
@given(geom=geometries(), offset=offsets, v=rates)
def test_dM_minus_2C_is_skew_symmetric(geom: Geometry, offset, v) -> None:
    X = valid_pose(geom, offset)
    assume(np.max(np.abs(v)) > 1e-3)
    K = casadi_model(geom)["skew"](X, v).full()
    assert np.max(np.abs(K + K.T)) <= 1e-12 * np.max(np.abs(K))


@cases(40)
@given(geom=geometries(), offset=st.tuples(st.floats(-0.02, 0.02), st.floats(-0.02, 0.02), st.floats(-0.2, 0.2)),
       v=st.tuples(*[st.floats(-0.5, 0.5)] * 3))
def test_free_motion_conserves_energy(geom: Geometry, offset, v) -> None:
    X0 = valid_pose(geom, offset)
    assume(np.max(np.abs(v)) > 0.05)
    energy = free_motion_energy(geom, X0, np.asarray(v), duration=0.2)  # ode5, h = 1 ms
    assert np.all(np.isfinite(energy))
    assert np.max(np.abs(energy - energy[0])) <= 1e-9 * energy[0]


# ----------------------------------------------------------------- the generated C (table_i)
@pytest.fixture(scope="module", params=["double", "float"])
def c_model(request: pytest.FixtureRequest):
    if not _has_compiler():
        pytest.skip("needs a C compiler")
    return request.param, load(TABLE_I, "model", request.param)


@cases(200)
@given(offset=offsets, guess=st.tuples(*[st.floats(-0.005, 0.005)] * 3), v=rates)
def test_generated_code_keeps_the_invariants(c_model, offset, guess, v) -> None:
    real, f = c_model
    X = valid_pose(TABLE_I, offset)
    tol = 1e-10 if real == "double" else 2e-4
    theta_a = f["ik"](X)[0]
    np.testing.assert_allclose(np.ravel(theta_a), ik(TABLE_I, X)[0], atol=tol)
    X_fk, residual = f["fk"](ik(TABLE_I, X)[0], X + guess)
    np.testing.assert_allclose(np.ravel(X_fk), X, atol=tol)
    M = f["mass_matrix"](X).astype(float)
    assert np.array_equal(M, M.T) and np.linalg.eigvalsh(M).min() > 0
    T = float(f["kinetic_energy"](X, v)[0, 0])
    np.testing.assert_allclose(T, 0.5 * np.asarray(v) @ M @ np.asarray(v), rtol=1e-5 if real == "float" else 1e-12,
                               atol=1e-30)  # tiny rates: T underflows in float


@cases(500)
@given(offset=st.tuples(st.floats(-0.2, 0.2), st.floats(-0.2, 0.2), st.floats(-np.pi, np.pi)))
def test_statuses_agree_with_check_pose(c_model, offset) -> None:
    """Far and wide around home: the C's verdict is check_pose's (away from the thresholds)."""
    real, f = c_model
    X = np.asarray(TABLE_I.home) + offset
    try:
        serial = serial_measure(TABLE_I, X).min()
        parallel = float(parallel_measure(TABLE_I, X))
        expected = 3 if serial < SERIAL_THRESHOLD or parallel < PARALLEL_THRESHOLD else 0
        margin = min(abs(serial - SERIAL_THRESHOLD), abs(parallel - PARALLEL_THRESHOLD))
    except KinematicsError:
        expected, margin = 2, 1.0
    assume(margin > (1e-9 if real == "double" else 1e-4))      # the threshold's resolution
    status, out = f["mass_matrix"].evaluate(X)
    assert status == expected, (X.tolist(), status, expected)
    assert np.all(np.isfinite(out)) == (status == 0)
