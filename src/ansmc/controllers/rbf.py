"""Radial basis function network shared by both neural controllers (eqs. 15-17, 20).

Input x = [e; ė] (6), L hidden Gaussian nodes, 3 outputs. The symbolic functions build CasADi
SX expressions (they are compiled into the controllers and later into C); :func:`sigma_numpy`
is a vectorised NumPy evaluation of the same activation for post-processing (for instance the
least-squares fit of W* on σ(x(t)) over a run, conventions §8).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike, NDArray

from ansmc.leanmath import reciprocal

from .gains import RBFParams

__all__ = ["sigma", "output", "weight_rate", "sigma_numpy"]


def sigma(x: ca.SX, params: RBFParams) -> ca.SX:
    """Hidden-layer activations σ_j = exp(−‖x − z_j‖² / b²).

    Parameters
    ----------
    x : casadi.SX, shape (6, 1)
        Network input [e; ė] (rad, rad/s).
    params : RBFParams
        Width b and centres z_j (each centre has the same value in all input components).

    Returns
    -------
    casadi.SX, shape (L, 1)
        Activations, dimensionless, in (0, 1] (to within a few ulp).
    """
    inv_b2 = 1.0 / params.width**2
    # Each centre is z_j (1, ..., 1), so ||x - z_j||^2 = ||x||^2 - 2 z_j sum(x) + n z_j^2:
    # the two sums are shared by all nodes (fewer operations in the generated code).
    n = x.shape[0]
    norm2, total = ca.sumsqr(x), ca.sum1(x)
    z = params.centers

    def exponent(j: int) -> ca.SX:
        return (2.0 * z[j] * inv_b2) * total - inv_b2 * norm2 - n * z[j] * z[j] * inv_b2

    if not _recurrence_applies(params, n):
        return ca.vertcat(*[ca.exp(exponent(j)) for j in range(len(z))])
    # Equally spaced centres: neighbours differ by the factor exp(2 dz sum(x) / b^2) times a
    # constant, so two exp calls serve all L nodes. Walking out from the middle node keeps
    # every product within range; the clamp (inactive unless every activation underflows
    # anyway, see _recurrence_applies) keeps the factor finite.
    mid, dz = len(z) // 2, z[1] - z[0]
    up = ca.exp(ca.fmax(ca.fmin((2.0 * dz * inv_b2) * total, _CLAMP), -_CLAMP))
    down = reciprocal(up)
    sig: list[ca.SX] = [ca.SX(0)] * len(z)
    sig[mid] = ca.exp(exponent(mid))
    for j in range(mid + 1, len(z)):
        sig[j] = sig[j - 1] * up * math.exp(-n * inv_b2 * (z[j] ** 2 - z[j - 1] ** 2))
    for j in range(mid - 1, -1, -1):
        sig[j] = sig[j + 1] * down * math.exp(-n * inv_b2 * (z[j] ** 2 - z[j + 1] ** 2))
    return ca.vertcat(*sig)


#: |exponent| of the neighbour factor beyond which it is clamped (exp(700) is finite).
_CLAMP = 700.0


def _recurrence_applies(params: RBFParams, n: int) -> bool:
    """Whether :func:`sigma` may use the two-exp recurrence for these parameters.

    It needs equally spaced centres, a middle node that does not underflow while
    an input sits on the farthest centre (half span <= 10 b sqrt(6/n): exponent
    >= -600), and a clamp that only bites when every activation is below the
    smallest double (b >= |dz|: then the clamped sum(x) >= 350 b^2/|dz| puts each
    exponent below -350^2/n).
    """
    z = params.centers
    if len(z) < 3:
        return False
    dz = z[1] - z[0]
    scale = max(abs(v) for v in z)
    uniform = all(abs((z[j + 1] - z[j]) - dz) <= 1e-15 * scale for j in range(len(z) - 1))
    half_span = abs(dz) * (len(z) // 2)
    b = params.width
    return uniform and dz != 0.0 and half_span <= 10.0 * b * math.sqrt(6.0 / n) and b >= abs(dz)


def output(W: ca.SX, sig: ca.SX) -> ca.SX:
    """Network output f̂ = Ŵᵀσ (eq. 17).

    Parameters
    ----------
    W : casadi.SX, shape (L, 3)
        Weights Ŵ (N m).
    sig : casadi.SX, shape (L, 1)
        Activations from :func:`sigma`.

    Returns
    -------
    casadi.SX, shape (3, 1)
        Estimate f̂ of the lumped uncertainty (N m).
    """
    return ca.mtimes(W.T, sig)


def weight_rate(sig: ca.SX, s: ca.SX, params: RBFParams) -> ca.SX:
    """Weight update Ŵ̇ = σ·sᵀ·Φ with Φ = diag(Phi) (eq. 20 as corrected in conventions §6).

    Parameters
    ----------
    sig : casadi.SX, shape (L, 1)
        Activations from :func:`sigma`.
    s : casadi.SX, shape (3, 1)
        Sliding variable (rad/s).
    params : RBFParams
        Provides the learning rates Phi (N m/rad).

    Returns
    -------
    casadi.SX, shape (L, 3)
        Ŵ̇ (N m/s).

    Examples
    --------
    >>> import casadi as ca
    >>> import numpy as np
    >>> from ansmc.controllers import RBFParams, weight_rate
    >>> sig = ca.DM([1.0, 0.5] + [0.0] * 5)                  # (L, 1) activations
    >>> dW = weight_rate(sig, ca.DM([0.01, 0.0, -0.02]), RBFParams())
    >>> np.array(dW).shape, np.array(dW)[:2]                  # sigma s^T Phi, N m/s
    ((7, 3), array([[  5. ,   0. , -10. ],
           [  2.5,   0. ,  -5. ]]))
    """
    return ca.mtimes(sig, (ca.vertcat(*params.Phi) * s).T)


def sigma_numpy(x: ArrayLike, params: RBFParams) -> NDArray[np.float64]:
    """NumPy evaluation of :func:`sigma`, vectorised over leading axes.

    Parameters
    ----------
    x : array_like, shape (..., 6)
        Network inputs [e; ė] (rad, rad/s), one per row.
    params : RBFParams
        Width and centres.

    Returns
    -------
    numpy.ndarray, shape (..., L)
        Activations.

    Examples
    --------
    At x = 0 the node centred at 0 is fully active; the outer nodes at ±0.75 least:

    >>> import numpy as np
    >>> from ansmc.controllers import RBFParams, sigma_numpy
    >>> sigma_numpy(np.zeros(6), RBFParams()).round(4)
    array([0.8737, 0.9418, 0.9851, 1.    , 0.9851, 0.9418, 0.8737])
    >>> sigma_numpy(np.zeros((100, 6)), RBFParams()).shape
    (100, 7)
    """
    x = np.asarray(x, dtype=float)
    centers = np.asarray(params.centers)
    d2 = np.sum((x[..., None, :] - centers[:, None]) ** 2, axis=-1)
    return np.exp(-d2 / params.width**2)
