"""Estimators of the base parameters from prepared samples.

* :func:`ols`: ordinary least squares on the base regressor, with the standard
  deviation of each base parameter from ``sigma^2 (W_b^T W_b)^-1``,
  ``sigma^2 = |r|^2 / (3n - 19)``;
* :func:`wls`: weighted least squares, each joint's rows divided by the
  standard deviation of that joint's OLS residual (the joints' noise differs);
  covariance ``(W_b^T Sigma^-1 W_b)^-1`` scaled by the weighted residual variance;
* :func:`consistent`: a physically consistent estimate through a convex
  program (cvxpy, Clarabel): the standard parameters of every body subject to
  the planar pseudo-inertia LMI
  ``J_b = [[Sigma, h], [h^T, m]] >= eps`` with ``trace Sigma = ZZ``,
  ``h = (MX, MY)``, ``m = M`` (so ``m > 0`` and an inertia about the centre of
  mass ``ZZ - |h|^2/m > 0``), and friction >= 0, minimising the WLS residual.
  The torques do not see the directions outside the base parameters, so they
  are filled in a second program: the standard parameters nearest the
  nominal ones (relative units, :func:`parameter_scale`) subject to the base
  parameters of the first program and the same LMIs. With ``axis_com`` the
  centres of mass lie on the link axes and the platform's at P (``MY_p = 0``,
  ``MX_P = MY_P = 0``), as the robot file describes them;
* :func:`is_feasible`: whether any physically consistent standard parameters
  have given base parameters (the test of an OLS estimate).

Regressor shapes: ``W`` (n, 3, 34) standard, ``W_b`` (n, 3, 19) base; torques
``tau`` (n, 3).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from ansmc.derive.regressor import BODY_NAMES, N_INERTIAL, N_PARAMETERS, PARAMETER_NAMES
from ansmc.identify.base import BASE_COLUMNS
from ansmc.identify.log import Samples

__all__ = ["Estimate", "stacked_regressor", "ols", "wls", "consistent", "is_feasible", "pseudo_inertia",
           "parameter_scale", "predict", "rows_in_motion", "MIN_SPEED", "EPS_MASS", "EPS_INERTIA"]

#: Default smallest joint speed of an equation used in the fit, rad/s (:func:`rows_in_motion`).
MIN_SPEED = 0.05
#: Margins of the LMIs: the smallest mass, kg, and inertia about the centre of mass, kg m^2.
EPS_MASS = 1e-3
EPS_INERTIA = 1e-6


@dataclass(frozen=True)
class Estimate:
    """One estimate.

    Attributes
    ----------
    method : str
        ``OLS``, ``WLS`` or ``consistent``.
    beta : numpy.ndarray, (19,)
        Base parameters (:data:`ansmc.identify.base.BASE_NAMES`).
    std : numpy.ndarray, (19,)
        Their standard deviations (the least-squares ones for the consistent estimate).
    sigma : numpy.ndarray, (3,)
        Standard deviation of each joint's torque residual, N m.
    standard : numpy.ndarray or None, (34,)
        Standard parameters (consistent estimate only).
    status : str
        Solver status (consistent estimate), else ``ok``.

    Examples
    --------
    >>> import numpy as np
    >>> rng = np.random.default_rng(0)
    >>> W_b = rng.normal(size=(200, 3, 19))                # a stacked base regressor
    >>> beta_true = np.arange(1.0, 20.0)
    >>> tau = W_b @ beta_true + 1e-3 * rng.normal(size=(200, 3))
    >>> from ansmc.identify import ols
    >>> estimate = ols(W_b, tau)
    >>> estimate.method, estimate.beta.shape, estimate.std.shape, estimate.sigma.shape, estimate.status
    ('OLS', (19,), (19,), (3,), 'ok')
    """

    method: str
    beta: np.ndarray
    std: np.ndarray
    sigma: np.ndarray
    standard: np.ndarray | None = None
    status: str = "ok"


def stacked_regressor(regressor: ca.Function, samples: Samples) -> np.ndarray:
    """``Y`` at every sample, (n, 3, 34), from :func:`ansmc.derive.regressor.regressor_function`."""
    n = samples.t.size
    out = regressor.map(n)(samples.X.T, samples.dtheta_a.T, samples.ddtheta_a.T).full()
    return out.reshape(3, n, N_PARAMETERS).transpose(1, 0, 2)


def predict(W_b: np.ndarray, beta: np.ndarray) -> np.ndarray:
    """Torques ``W_b beta``, (n, 3), N m.

    Examples
    --------
    >>> import numpy as np
    >>> from ansmc.identify import predict
    >>> predict(np.ones((2, 3, 19)), np.arange(19.0))
    array([[171., 171., 171.],
           [171., 171., 171.]])
    """
    return W_b @ beta


def rows_in_motion(samples: Samples, min_speed: float = MIN_SPEED) -> np.ndarray:
    """Mask (n, 3) of the joint equations used: the joint moves at least ``min_speed``, rad/s.

    Near a velocity reversal the Coulomb column sgn(dtheta) of the filtered rate
    switches where the filtered torque only ramps; those rows are left out.
    """
    return np.abs(samples.dtheta_a) >= min_speed


def _rows(W: np.ndarray, tau: np.ndarray, weights: np.ndarray,
          mask: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    A, y = W / weights[None, :, None], tau / weights[None, :]
    if mask is None:
        return A.reshape(-1, W.shape[-1]), y.ravel()
    return A[mask], y[mask]


def _residual_sigma(W_b: np.ndarray, tau: np.ndarray, beta: np.ndarray, mask: np.ndarray | None) -> np.ndarray:
    r = tau - W_b @ beta
    if mask is None:
        return np.sqrt(np.mean(r ** 2, axis=0))
    return np.array([np.sqrt(np.mean(r[mask[:, j], j] ** 2)) for j in range(3)])


def _least_squares(W_b: np.ndarray, tau: np.ndarray, weights: np.ndarray,
                   mask: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    A, y = _rows(W_b, tau, weights, mask)
    beta, *_ = np.linalg.lstsq(A, y, rcond=None)
    s2 = float(np.sum((y - A @ beta) ** 2)) / (A.shape[0] - A.shape[1])
    return beta, np.sqrt(s2 * np.diag(np.linalg.inv(A.T @ A)))


def ols(W_b: np.ndarray, tau: np.ndarray, mask: np.ndarray | None = None) -> Estimate:
    """Ordinary least squares (see the module docstring); ``mask`` (n, 3) selects joint equations.

    Examples
    --------
    >>> import numpy as np
    >>> rng = np.random.default_rng(0)
    >>> W_b = rng.normal(size=(200, 3, 19))                # a stacked base regressor
    >>> beta_true = np.arange(1.0, 20.0)
    >>> tau = W_b @ beta_true + 1e-3 * rng.normal(size=(200, 3))
    >>> from ansmc.identify import ols
    >>> estimate = ols(W_b, tau)
    >>> float(np.abs(estimate.beta - beta_true).max()) < 1e-3, estimate.sigma.round(4)       # N m
    (True, array([0.001 , 0.001 , 0.0009]))
    """
    beta, std = _least_squares(W_b, tau, np.ones(3), mask)
    return Estimate("OLS", beta, std, _residual_sigma(W_b, tau, beta, mask))


def wls(W_b: np.ndarray, tau: np.ndarray, mask: np.ndarray | None = None) -> Estimate:
    """Weighted least squares, joints weighted by their OLS residual deviations.

    Examples
    --------
    Joint 3 is ten times noisier: WLS weights it less than OLS does:

    >>> import numpy as np
    >>> rng = np.random.default_rng(0)
    >>> W_b = rng.normal(size=(200, 3, 19))                # a stacked base regressor
    >>> beta_true = np.arange(1.0, 20.0)
    >>> tau = W_b @ beta_true + 1e-3 * rng.normal(size=(200, 3))
    >>> tau[:, 2] += 1e-2 * rng.normal(size=200)
    >>> from ansmc.identify import ols, wls
    >>> err = {e.method: float(np.abs(e.beta - beta_true).max()) for e in (ols(W_b, tau), wls(W_b, tau))}
    >>> err["WLS"] < err["OLS"]
    True
    """
    beta, std = _least_squares(W_b, tau, ols(W_b, tau, mask).sigma, mask)
    return Estimate("WLS", beta, std, _residual_sigma(W_b, tau, beta, mask))


def parameter_scale(nominal: np.ndarray) -> np.ndarray:
    """Per standard parameter, the unit of the nominal-distance objective: ``max(|nominal|, floor)``.

    Floors: ZZ 1e-4 kg m^2, MX and MY 1e-3 kg m, M 1e-2 kg, friction 1e-3.
    """
    floor = np.array([{"ZZ": 1e-4, "MX": 1e-3, "MY": 1e-3, "M": 1e-2}.get(n.split("_")[0], 1e-3)
                      for n in PARAMETER_NAMES])
    return np.maximum(np.abs(nominal), floor)


def pseudo_inertia(body: np.ndarray) -> np.ndarray:
    """The planar pseudo-inertia ``[[Sigma, h], [h^T, m]]`` of ``[ZZ, MX, MY, M]``, (3, 3).

    ``Sigma = h h^T / m + (I_com / 2) I`` (the second moment about the centre of
    mass split evenly between x and y), so its eigenvalues are all positive exactly
    when ``m > 0`` and ``I_com = ZZ - |h|^2 / m > 0``.
    """
    zz, mx, my, m = (float(v) for v in body)
    h = np.array([mx, my])
    i_com = zz - h @ h / m if m > 0 else -np.inf
    sigma = np.outer(h, h) / m + 0.5 * i_com * np.eye(2) if m > 0 else np.full((2, 2), np.nan)
    return np.block([[sigma, h[:, None]], [h[None, :], np.array([[m]])]])


def _lmi_constraints(cp, pi, axis_com: bool) -> list:
    cons = [pi[N_INERTIAL:] >= 0]
    for b in range(len(BODY_NAMES)):
        J = cp.Variable((3, 3), symmetric=True)
        zz, mx, my, m = (pi[4 * b + k] for k in range(4))
        cons += [J[2, 2] == m, J[0, 2] == mx, J[1, 2] == my, J[0, 0] + J[1, 1] == zz,
                 J - np.diag([0.5 * EPS_INERTIA, 0.5 * EPS_INERTIA, EPS_MASS]) >> 0]
    if axis_com:
        cons += [pi[PARAMETER_NAMES.index(n)] == 0 for n in ("MY_p1", "MY_p2", "MY_p3", "MX_P", "MY_P")]
    return cons


def _solve(cp, problem) -> str:
    import clarabel  # noqa: F401  (the solver must be installed; cvxpy finds it by name)

    try:
        problem.solve(solver=cp.CLARABEL)
    except cp.error.SolverError as err:
        return f"solver error: {err}"
    return str(problem.status)


def consistent(W: np.ndarray, tau: np.ndarray, K: np.ndarray, nominal: np.ndarray, sigma: np.ndarray,
               mask: np.ndarray | None = None, axis_com: bool = False, regularisation: float = 1e-6) -> Estimate:
    """The physically consistent estimate (see the module docstring).

    Parameters
    ----------
    W : numpy.ndarray, (n, 3, 34)
    tau : numpy.ndarray, (n, 3)
    K : numpy.ndarray, (19, 34)
        Standard -> base map (:func:`ansmc.identify.base.base_map`).
    nominal : numpy.ndarray, (34,)
        Standard parameters of the nominal geometry (the filling's target).
    sigma : numpy.ndarray, (3,)
        Joint weights (the WLS ones).
    mask : numpy.ndarray of bool, (n, 3), optional
        Joint equations used (:func:`rows_in_motion`).
    axis_com : bool
        Centres of mass on the link axes and at P.
    regularisation : float
        Weight of the nominal distance in the first program, relative to the
        residual (keeps it well posed; the second program fixes the filling).

    Examples
    --------
    On a noise-free log the consistent estimate recovers the true base parameters to the pull of
    its regularisation (cvxpy and Clarabel, about 1 s):

    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.identify import JointLog
    >>> geom = ansmc.Geometry.table_i()
    >>> t = np.arange(0.0, 8.0, 0.002)                  # a noise-free log: 8 s at 500 Hz
    >>> w, a = 2 * np.pi * np.array([0.25, 0.375, 0.5]), np.array([0.02, 0.02, 0.3])
    >>> X = geom.home + a * np.sin(w * t[:, None])
    >>> dX, ddX = a * w * np.cos(w * t[:, None]), -a * w**2 * np.sin(w * t[:, None])
    >>> log = JointLog.of_motion(geom, t, X, dX, ddX)          # noise-free, eq. (31) friction
    >>> from ansmc.derive import regressor_function, standard_parameters
    >>> from ansmc.identify import base_map, consistent, prepare
    >>> from ansmc.identify.estimate import stacked_regressor
    >>> samples = prepare(geom, log)
    >>> W = stacked_regressor(regressor_function(geom), samples)
    >>> K, nominal = base_map(geom), standard_parameters(geom)
    >>> estimate = consistent(W, samples.tau, K, nominal, np.ones(3))
    >>> estimate.method, float(np.abs(estimate.beta - K @ nominal).max()) < 1e-4, estimate.standard.shape
    ('consistent', True, (34,))
    """
    import cvxpy as cp

    A, y = _rows(W, tau, sigma, mask)
    # Compress the rows: |A pi - y|^2 = |R pi - Q^T y|^2 + const.
    Q, R = np.linalg.qr(A)
    z = Q.T @ y
    scale = parameter_scale(nominal)
    pi = cp.Variable(N_PARAMETERS)
    residual = cp.sum_squares(R @ pi - z) / y.size
    distance = cp.sum_squares(cp.multiply(1.0 / scale, pi - nominal)) / N_PARAMETERS
    status = _solve(cp, cp.Problem(cp.Minimize(residual + regularisation * float(np.mean(y ** 2)) * distance),
                                   _lmi_constraints(cp, pi, axis_com)))
    if pi.value is None:
        return Estimate("consistent", np.full(K.shape[0], np.nan), np.full(K.shape[0], np.nan), np.full(3, np.nan),
                        None, status)
    beta = K @ pi.value
    fill = cp.Variable(N_PARAMETERS)
    fill_status = _solve(cp, cp.Problem(cp.Minimize(cp.sum_squares(cp.multiply(1.0 / scale, fill - nominal))),
                                        [*_lmi_constraints(cp, fill, axis_com), K @ fill == beta]))
    standard = fill.value if fill.value is not None else pi.value
    W_b = W[..., list(BASE_COLUMNS)]
    std = wls(W_b, tau, mask).std
    return Estimate("consistent", beta, std, _residual_sigma(W_b, tau, beta, mask), standard,
                    status if fill.value is None else f"{status}; filling {fill_status}")


def is_feasible(beta: np.ndarray, K: np.ndarray, axis_com: bool = False) -> tuple[bool, str]:
    """Whether physically consistent standard parameters with ``K pi = beta`` exist (status of the SDP)."""
    import cvxpy as cp

    pi = cp.Variable(N_PARAMETERS)
    status = _solve(cp, cp.Problem(cp.Minimize(0), [*_lmi_constraints(cp, pi, axis_com), K @ pi == beta]))
    return status == "optimal", status

