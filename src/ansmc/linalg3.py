"""Closed-form linear algebra of 3x3 matrices, vectorised over any leading axes.

``numpy.linalg`` calls LAPACK once per matrix: on the 20,000 to 80,000 small
matrices of one run (the workspace check's poses, the Lyapunov monitor's
dM/dt) the calls cost several times the arithmetic. These functions are the
same quantities from the characteristic cubic, in a few array operations.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["symmetric_eigenvalues", "symmetric_norm", "inverse_condition"]


def symmetric_eigenvalues(G: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Eigenvalues (largest, middle, smallest) of each symmetric 3x3 matrix of ``G`` (..., 3, 3).

    The trigonometric solution of the characteristic cubic. The error is about 1e-16 of the
    largest magnitude, up to 1e-8 of it where two eigenvalues (nearly) coincide.

    Examples
    --------
    >>> import numpy as np
    >>> from ansmc.linalg3 import symmetric_eigenvalues
    >>> A = np.random.default_rng(0).normal(size=(1000, 3, 3))
    >>> G = A + np.swapaxes(A, -1, -2)
    >>> largest, middle, smallest = symmetric_eigenvalues(G)
    >>> bool(np.allclose(np.stack([smallest, middle, largest], axis=-1), np.linalg.eigvalsh(G), rtol=0, atol=1e-12))
    True
    >>> [float(v) for v in symmetric_eigenvalues(2.0 * np.eye(3))]
    [2.0, 2.0, 2.0]
    """
    G = np.asarray(G, dtype=float)
    g = [[G[..., i, j] for j in range(3)] for i in range(3)]
    q = (g[0][0] + g[1][1] + g[2][2]) / 3.0
    d0, d1, d2 = g[0][0] - q, g[1][1] - q, g[2][2] - q
    p = np.sqrt((d0 ** 2 + d1 ** 2 + d2 ** 2 + 2.0 * (g[0][1] ** 2 + g[0][2] ** 2 + g[1][2] ** 2)) / 6.0)
    det_d = d0 * (d1 * d2 - g[1][2] ** 2) - g[0][1] * (g[0][1] * d2 - g[1][2] * g[0][2]) \
        + g[0][2] * (g[0][1] * g[1][2] - d1 * g[0][2])
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.clip(np.where(p > 0.0, det_d / (2.0 * p ** 3), 1.0), -1.0, 1.0)     # p = 0: G = q I
    phi = np.arccos(r) / 3.0
    largest = q + 2.0 * p * np.cos(phi)
    smallest = q + 2.0 * p * np.cos(phi + 2.0 * np.pi / 3.0)
    return largest, 3.0 * q - largest - smallest, smallest


def symmetric_norm(G: ArrayLike) -> NDArray[np.float64]:
    """Spectral norm (largest |eigenvalue|) of each symmetric 3x3 matrix of ``G`` (..., 3, 3).

    Examples
    --------
    >>> import numpy as np
    >>> from ansmc.linalg3 import symmetric_norm
    >>> A = np.random.default_rng(1).normal(size=(1000, 3, 3))
    >>> G = A + np.swapaxes(A, -1, -2)
    >>> bool(np.allclose(symmetric_norm(G), np.linalg.norm(G, ord=2, axis=(-2, -1)), rtol=1e-12, atol=0))
    True
    """
    largest, _, smallest = symmetric_eigenvalues(G)
    return np.maximum(np.abs(largest), np.abs(smallest))


def inverse_condition(B: ArrayLike) -> NDArray[np.float64]:
    """sigma_min / sigma_max of each 3x3 matrix of ``B`` (..., 3, 3); 0 for a singular B.

    The squared singular values are the eigenvalues of ``B^T B``: the largest from
    :func:`symmetric_eigenvalues`, the other two from their sum (the trace less the largest)
    and their product (``det(B)^2`` over the largest), so that nothing cancels near a singular
    B. It agrees with the SVD's ratio to 1e-8 relative or better (1e-10 for most matrices;
    the error grows where the two largest singular values nearly coincide, or all but one
    are small).

    Examples
    --------
    >>> import numpy as np
    >>> from ansmc.linalg3 import inverse_condition
    >>> B = np.random.default_rng(0).normal(size=(1000, 3, 3))
    >>> sv = np.linalg.svd(B, compute_uv=False)
    >>> bool(np.allclose(inverse_condition(B), sv[:, -1] / sv[:, 0], rtol=1e-9, atol=0))
    True
    >>> float(inverse_condition(np.eye(3))), float(inverse_condition(np.zeros((3, 3))))
    (1.0, 0.0)
    """
    B = np.asarray(B, dtype=float)
    b = [[B[..., i, j] for j in range(3)] for i in range(3)]
    G = np.swapaxes(B, -1, -2) @ B
    largest, _, _ = symmetric_eigenvalues(G)
    det_b = b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1]) - b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0]) \
        + b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0])
    with np.errstate(divide="ignore", invalid="ignore"):
        product = det_b ** 2 / largest                                          # middle * smallest
        total = np.trace(G, axis1=-2, axis2=-1) - largest                       # middle + smallest
        middle = (total + np.sqrt(np.maximum(total ** 2 - 4.0 * product, 0.0))) / 2.0
        ratio = np.sqrt(product / (middle * largest))
    return np.where((largest > 0.0) & (middle > 0.0), np.minimum(ratio, 1.0), 0.0)
