"""Radial basis function network shared by both neural controllers (eqs. 15-17, 20).

Input x = [e; ė] (6), L hidden Gaussian nodes, 3 outputs. The symbolic functions build CasADi
SX expressions (they are compiled into the controllers and later into C); :func:`sigma_numpy`
is a vectorised NumPy evaluation of the same activation for post-processing (for instance the
least-squares fit of W* on σ(x(t)) over a run, SPEC §8).
"""

from __future__ import annotations

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike, NDArray

from .gains import RBFParams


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
        Activations, dimensionless, in (0, 1].
    """
    inv_b2 = 1.0 / params.width**2
    # Each centre is z_j (1, ..., 1), so ||x - z_j||^2 = ||x||^2 - 2 z_j sum(x) + n z_j^2:
    # the two sums are shared by all nodes (fewer operations in the generated code).
    n = x.shape[0]
    norm2, total = ca.sumsqr(x), ca.sum1(x)
    return ca.vertcat(*[ca.exp((2.0 * z * inv_b2) * total - inv_b2 * norm2 - n * z * z * inv_b2)
                        for z in params.centers])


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
    """Weight update Ŵ̇ = σ·sᵀ·Φ with Φ = diag(Phi) (eq. 20 as corrected in SPEC §6).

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
    """
    return ca.mtimes(sig, (ca.DM(params.Phi) * s).T)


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
    """
    x = np.asarray(x, dtype=float)
    centers = np.asarray(params.centers)
    d2 = np.sum((x[..., None, :] - centers[:, None]) ** 2, axis=-1)
    return np.exp(-d2 / params.width**2)
