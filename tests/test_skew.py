"""Skew-symmetry of dM/dt - 2C: the symbolic proof, a negative control, and the numeric figure."""

from __future__ import annotations

import dataclasses

import numpy as np
import sympy as sp

from ansmc import Geometry
from ansmc.derive.skew import prove_skew_symmetry
from ansmc.derive.symbolic import derive
from ansmc.verify import skew_check, skew_residual_function


def test_symbolic_identities_hold() -> None:
    cert = prove_skew_symmetry()
    assert cert.full_symmetric_part_is_zero
    assert cert.reduction_identity_holds
    assert cert.reduced_symmetric_part_is_zero
    # The skew matrix itself is not zero: the identity is not vacuous.
    assert any(sp.expand(entry) != 0 for entry in cert.K_q)


def test_symbolic_proof_rejects_a_wrong_coriolis_matrix() -> None:
    model = derive()
    wrong = dataclasses.replace(model, C_q=model.C_q * sp.Rational(1, 2))
    cert = prove_skew_symmetry(wrong)
    assert not cert.full_symmetric_part_is_zero and not cert.reduced_symmetric_part_is_zero
    # The reduction identity holds for any C_q: it is algebra, not physics.
    assert cert.reduction_identity_holds


def test_numeric_skew_over_1000_states(geom: Geometry) -> None:
    check = skew_check(geom, n_states=1000)
    assert check.passed and check.value <= 1e-12


def test_numeric_skew_residual_is_not_trivially_zero(table_i: Geometry) -> None:
    K = skew_residual_function(table_i)(np.asarray(table_i.home), np.array([0.5, -1.0, 0.3])).full()
    assert np.max(np.abs(K)) > 1e-3              # dM/dt - 2C itself is far from zero ...
    assert np.max(np.abs(K + K.T)) < 1e-15       # ... but skew.
