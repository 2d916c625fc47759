"""Base (identifiable) parameters of the 3-RRR regressor.

Not every standard parameter of :mod:`ansmc.derive.regressor` changes the
torques. The rank structure, found numerically and explained physically:

* an active link turns about the fixed A_i, so its ``MX``, ``MY``, ``M`` do
  not enter (9 zero columns);
* the passive link's mass moves with B_i on the active link: ``M_pi`` lumps
  into the active link's inertia as ``l1^2 M_pi``;
* a point mass at the platform vertex C_i moves exactly as one at the tip of
  passive link i: the platform's ``M_P``, ``MX_P``, ``MY_P`` are spread over
  the three vertices, ``dm = V^-1 [M_P, MX_P, MY_P]`` with
  ``V = [[1, 1, 1], [c_1x, c_2x, c_3x], [c_1y, c_2y, c_3y]]`` (vertices in the
  platform frame), and each ``dm_i`` moves to passive link i (``M += dm_i``,
  ``MX += l2 dm_i``, ``ZZ += l2^2 dm_i``) while the platform keeps
  ``ZZ_P - sum dm_i |c_i|^2``.

That leaves 13 inertial base parameters, 4 per leg and 1 for the platform, plus
the 6 friction coefficients (:data:`BASE_NAMES`, 19 in all)::

    ZZR_ai = ZZ_ai + l1^2 (M_pi + dm_i)     MXR_pi = MX_pi + l2 dm_i
    MY_pi                                    ZZR_pi = ZZ_pi + l2^2 dm_i
    ZZR_P  = ZZ_P - sum_i dm_i |c_i|^2       FV_i, FC_i

The base regressor is the 19 columns of Y of the standard parameters named
first in each group (:data:`BASE_COLUMNS`); :func:`base_map` gives the matrix K
with ``Y pi = Y_b (K pi)``. :func:`numeric_rank` checks the count on stacked
regressors by pivoted QR with the tolerance :data:`RANK_TOL`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.linalg
import sympy as sp

from ansmc.derive.regressor import N_PARAMETERS, PARAMETER_NAMES, geometry_substitution
from ansmc.geometry import Geometry

__all__ = ["BASE_NAMES", "BASE_COLUMNS", "RANK_TOL", "RankReport", "symbolic_base", "base_map",
           "base_regressor", "numeric_rank", "shared_leg_map"]

#: Names of the 19 base parameters.
BASE_NAMES: tuple[str, ...] = (tuple(f"ZZR_a{i + 1}" for i in range(3)) + tuple(f"MXR_p{i + 1}" for i in range(3))
                               + tuple(f"MY_p{i + 1}" for i in range(3)) + tuple(f"ZZR_p{i + 1}" for i in range(3))
                               + ("ZZR_P",) + tuple(f"FV_{i + 1}" for i in range(3))
                               + tuple(f"FC_{i + 1}" for i in range(3)))
#: Index in :data:`ansmc.derive.regressor.PARAMETER_NAMES` of the standard
#: parameter whose regressor column is each base parameter's column.
BASE_COLUMNS: tuple[int, ...] = tuple(PARAMETER_NAMES.index(n.replace("R_", "_")) for n in BASE_NAMES)
#: Relative tolerance on |R_kk| / |R_00| of the pivoted QR of column-normalised
#: stacked regressors below which a column counts as dependent.
RANK_TOL = 1e-9


@lru_cache(maxsize=1)
def symbolic_base() -> tuple[dict[str, sp.Expr], dict[str, sp.Symbol]]:
    """The base parameters as SymPy expressions of the standard ones.

    Returns
    -------
    base : dict
        Base name -> expression in the standard parameter symbols (named as
        :data:`PARAMETER_NAMES`) and the geometry symbols ``l_1``, ``l_2``,
        ``c_ix``, ``c_iy`` of :func:`ansmc.derive.symbolic.parameter_values`.
    symbols : dict
        Standard parameter name -> its symbol.
    """
    p = {name: sp.Symbol(name, real=True) for name in PARAMETER_NAMES}
    l1, l2 = sp.Symbol("l_1", positive=True), sp.Symbol("l_2", positive=True)
    c = [(sp.Symbol(f"c_{i + 1}x", real=True), sp.Symbol(f"c_{i + 1}y", real=True)) for i in range(3)]
    V = sp.Matrix([[1, 1, 1], [c[0][0], c[1][0], c[2][0]], [c[0][1], c[1][1], c[2][1]]])
    dm = V.adjugate() / V.det() * sp.Matrix([p["M_P"], p["MX_P"], p["MY_P"]])
    base: dict[str, sp.Expr] = {}
    for i in range(3):
        base[f"ZZR_a{i + 1}"] = p[f"ZZ_a{i + 1}"] + l1 ** 2 * (p[f"M_p{i + 1}"] + dm[i])
    for i in range(3):
        base[f"MXR_p{i + 1}"] = p[f"MX_p{i + 1}"] + l2 * dm[i]
    for i in range(3):
        base[f"MY_p{i + 1}"] = p[f"MY_p{i + 1}"]
    for i in range(3):
        base[f"ZZR_p{i + 1}"] = p[f"ZZ_p{i + 1}"] + l2 ** 2 * dm[i]
    base["ZZR_P"] = p["ZZ_P"] - sum(dm[i] * (c[i][0] ** 2 + c[i][1] ** 2) for i in range(3))
    for name in PARAMETER_NAMES[-6:]:
        base[name] = p[name]
    return base, p


def base_map(geom: Geometry) -> np.ndarray:
    """K, (19, 34): base parameters ``beta = K pi`` of the standard ones for a geometry.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.identify import BASE_NAMES, base_map
    >>> K = base_map(ansmc.Geometry.table_i())
    >>> K.shape == (len(BASE_NAMES), 34)
    True
    """
    symbols, K = _base_jacobian()
    values = geometry_substitution(geom)
    return np.array(K(*(values[s] for s in symbols)), dtype=float)


@lru_cache(maxsize=1)
def _base_jacobian() -> tuple[tuple[sp.Symbol, ...], object]:
    """K as a compiled function of the geometry symbols it depends on."""
    base, p = symbolic_base()
    J = sp.Matrix([list(base.values())]).T.jacobian([p[name] for name in PARAMETER_NAMES])
    symbols = tuple(sorted(J.free_symbols, key=str))
    return symbols, sp.lambdify(symbols, J, modules="numpy")


def base_regressor(Y: np.ndarray) -> np.ndarray:
    """The base columns of a (stacked) regressor, (..., 19).

    Examples
    --------
    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.derive import regressor_function
    >>> from ansmc.identify import base_regressor
    >>> geom = ansmc.Geometry.table_i()
    >>> Y = regressor_function(geom)(geom.home, [0.2, -0.1, 0.3], [1.0, 0.5, -2.0]).full()
    >>> Y.shape, base_regressor(Y).shape, base_regressor(np.zeros((100, 3, 34))).shape
    ((3, 34), (3, 19), (100, 3, 19))
    """
    return Y[..., list(BASE_COLUMNS)]


def shared_leg_map() -> np.ndarray:
    """L, (22, 34) transposed use: ``pi = L^T pi_shared`` for legs with identical parameters.

    The shared vector is ``[ZZ, MX, MY, M]`` of the active link, of the passive
    link, of the platform (12), then the 6 friction coefficients and 4 unused
    slots; only its 18 first entries matter. Used to compare the count with
    robsynth's, whose legs share one parameter set.
    """
    L = np.zeros((18, N_PARAMETERS))
    for b in range(7):
        kind = 0 if b < 3 else 1 if b < 6 else 2
        L[4 * kind:4 * kind + 4, 4 * b:4 * b + 4] = np.eye(4)
    L[12:, 28:] = np.eye(6)
    return L


@dataclass(frozen=True)
class RankReport:
    """Rank of a stacked regressor.

    Attributes
    ----------
    rank : int
    n_columns : int
    ratios : numpy.ndarray
        |R_kk| / |R_00| of the pivoted QR of the column-normalised matrix, decreasing.
    singular_values : numpy.ndarray
        Of the column-normalised matrix, decreasing.
    independent : tuple of int
        Pivot columns, the first ``rank`` of them independent.

    Examples
    --------
    >>> import numpy as np
    >>> from ansmc.identify import numeric_rank
    >>> W = np.random.default_rng(0).normal(size=(50, 3))
    >>> report = numeric_rank(np.column_stack([W, W[:, 0] + W[:, 1]]))      # a dependent 4th column
    >>> report.rank, report.n_columns, report.singular_values.shape
    (3, 4, (4,))
    """

    rank: int
    n_columns: int
    ratios: np.ndarray
    singular_values: np.ndarray
    independent: tuple[int, ...]


def numeric_rank(W: np.ndarray, tol: float = RANK_TOL) -> RankReport:
    """Rank of a stacked regressor W (n, p) by pivoted QR (columns scaled to unit norm, zero ones dropped).

    Examples
    --------
    The base regressor of a varied motion has full rank 19:

    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc import kinematics
    >>> from ansmc.derive import regressor_function
    >>> from ansmc.identify import base_regressor, numeric_rank
    >>> geom = ansmc.Geometry.table_i()
    >>> rng = np.random.default_rng(0)
    >>> X = kinematics.sample_workspace(geom, 60, rng)
    >>> Y = regressor_function(geom).map(60)(X.T, rng.normal(size=(3, 60)), rng.normal(size=(3, 60))).full()
    >>> W = base_regressor(Y.reshape(3, 60, 34).transpose(1, 0, 2)).reshape(-1, 19)
    >>> numeric_rank(W).rank, numeric_rank(W[:, :5]).n_columns
    (19, 5)
    """
    norms = np.linalg.norm(W, axis=0)
    scale = np.where(norms > 0, norms, 1.0)
    Wn = W / scale
    _, R, piv = scipy.linalg.qr(Wn, mode="economic", pivoting=True)
    d = np.abs(np.diag(R))
    ratios = d / d[0]
    rank = int(np.sum(ratios > tol))
    sv = np.linalg.svd(Wn, compute_uv=False)
    return RankReport(rank, W.shape[1], ratios, sv, tuple(int(k) for k in piv))
