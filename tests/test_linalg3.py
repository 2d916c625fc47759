"""The closed-form 3x3 linear algebra of ansmc.linalg3 against LAPACK (numpy.linalg)."""

from __future__ import annotations

import numpy as np
import pytest

from ansmc.linalg3 import inverse_condition, symmetric_eigenvalues, symmetric_norm


def _symmetric(rng: np.random.Generator, n: int, spectrum: tuple[float, float, float] | None = None) -> np.ndarray:
    if spectrum is None:
        A = rng.normal(size=(n, 3, 3))
        return A + np.swapaxes(A, -1, -2)
    Q = np.linalg.qr(rng.normal(size=(n, 3, 3)))[0]
    return Q @ np.diag(spectrum) @ np.swapaxes(Q, -1, -2)


@pytest.mark.parametrize("spectrum", [None, (1.0, 1.0, 0.3), (1.0, 0.3, 0.3), (2.0, -2.0, 0.0), (1e-9, 1.0, -1.0)])
def test_symmetric_eigenvalues_and_norm_are_lapacks(spectrum: tuple[float, float, float] | None) -> None:
    G = _symmetric(np.random.default_rng(0), 2000, spectrum)
    largest, middle, smallest = symmetric_eigenvalues(G)
    expected = np.linalg.eigvalsh(G)                        # ascending
    scale = np.max(np.abs(expected), axis=-1, keepdims=True)
    # Coinciding eigenvalues cost the cubic's arccos half the digits (1e-8 of the largest).
    tol = 1e-13 if spectrum is None or spectrum[0] == 2.0 else 1e-8
    assert np.all(np.abs(np.stack([smallest, middle, largest], axis=-1) - expected) <= tol * scale)
    np.testing.assert_allclose(symmetric_norm(G), np.linalg.norm(G, ord=2, axis=(-2, -1)), rtol=tol, atol=0)


def test_symmetric_eigenvalues_of_multiples_of_the_identity_and_zero() -> None:
    for G in (3.5 * np.eye(3), np.zeros((3, 3))):
        assert [float(v) for v in symmetric_eigenvalues(G)] == [G[0, 0]] * 3


@pytest.mark.parametrize("columns", ["random", "near_rank_2", "near_rank_1", "equal_largest"])
def test_inverse_condition_is_the_svd_ratio(columns: str) -> None:
    rng = np.random.default_rng(1)
    B = rng.normal(size=(20000, 3, 3))
    if columns == "near_rank_2":
        B[..., 2] = B[..., 1] + 1e-3 * B[..., 2]
    elif columns == "near_rank_1":
        B[..., 1] = B[..., 0] + 1e-2 * B[..., 1]
        B[..., 2] = B[..., 0] + 1e-2 * B[..., 2]
    elif columns == "equal_largest":
        Q = np.linalg.qr(rng.normal(size=(20000, 3, 3)))[0]
        B = Q @ np.diag([1.0, 1.0, 0.3])
    sv = np.linalg.svd(B, compute_uv=False)
    expected = sv[:, -1] / sv[:, 0]
    rtol = 1e-9 if columns in ("random", "near_rank_2") else 1e-8      # see the docstring
    np.testing.assert_allclose(inverse_condition(B), expected, rtol=rtol, atol=1e-14)


def test_inverse_condition_of_singular_and_scaled_identities() -> None:
    assert float(inverse_condition(np.eye(3))) == 1.0
    assert float(inverse_condition(np.zeros((3, 3)))) == 0.0
    assert float(inverse_condition(np.diag([1.0, 1.0, 0.0]))) == 0.0
    assert float(inverse_condition(np.diag([4.0, 2.0, 1.0]))) == pytest.approx(0.25, rel=1e-15)
