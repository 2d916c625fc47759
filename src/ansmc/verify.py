"""Verification of the derived model: the figures ``ansmc verify`` prints.

Each check compares the model with something independent of the part being
checked and returns its figure beside the threshold it must meet:

* ``skew_symbolic``: SymPy proves ``dM_q/dt - 2C_q`` skew in full coordinates
  and that the reduction keeps it (:mod:`ansmc.derive.skew`);
* ``skew_numeric``: on the CasADi model, ``max |sym(dM/dt - 2C)| / max |dM/dt - 2C|``
  over random workspace states, ``dM/dt`` by forward-mode AD;
* ``spd``: M symmetric (relative asymmetry) with positive eigenvalues;
* ``sympy_vs_casadi``: the two derivations' M and C agree;
* ``kkt_vs_reduced``: the unreduced system solved with Lagrange multipliers
  gives the reduced model's accelerations;
* ``energy``: free motion (tau = 0) conserves kinetic energy under ode5;
* ``fk_ik``: Newton FK inverts the closed-form IK.

Examples
--------
>>> import ansmc
>>> from ansmc.verify import skew_check
>>> check = skew_check(ansmc.Geometry.table_i(), n_states=50)
>>> check.name, check.passed, check.value < 1e-12
('skew_numeric', True, True)
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import asdict, dataclass

import casadi as ca
import numpy as np

from ansmc import kinematics
from ansmc.derive.casadi_model import model_functions, model_terms, time_derivative
from ansmc.derive.numeric import SymPyModel
from ansmc.derive.skew import prove_skew_symmetry
from ansmc.derive.symbolic import derive
from ansmc.geometry import Geometry
from ansmc.interrupts import forks_in_parallel, process_pool, usable_cores
from ansmc.sim.integrators import ODE5, integrate

__all__ = ["Check", "run_checks", "skew_check", "energy_check", "skew_residual_function", "free_motion_energy"]


@dataclass(frozen=True)
class Check:
    """One verification figure: ``passed`` when ``value <= threshold``.

    Examples
    --------
    >>> from ansmc.verify import Check
    >>> check = Check("fk_ik", 3e-13, 1e-10, "max |FK(IK(X)) - X|")
    >>> check.passed, Check("fk_ik", 1e-9, 1e-10, "").passed
    (True, False)
    """

    name: str
    value: float
    threshold: float
    detail: str

    @property
    def passed(self) -> bool:
        """Whether the figure is within its threshold.

        Examples
        --------
        >>> from ansmc.verify import Check
        >>> Check("spd", 0.0, 1e-14, "").passed, Check("spd", float("inf"), 1e-14, "").passed
        (True, False)
        """
        return bool(self.value <= self.threshold)

    def as_dict(self) -> dict:
        """JSON-ready fields, with ``passed``.

        Examples
        --------
        >>> from ansmc.verify import Check
        >>> Check("energy", 4e-15, 1e-9, "relative drift").as_dict()
        {'name': 'energy', 'value': 4e-15, 'threshold': 1e-09, 'detail': 'relative drift', 'passed': True}
        """
        return asdict(self) | {"passed": self.passed}


def skew_residual_function(geom: Geometry) -> ca.Function:
    """``K(X, dtheta_a) = dM/dt - 2C``, (3, 3), with ``dM/dt`` by forward-mode AD.

    Examples
    --------
    The property the controllers' stability proofs use: K is skew-symmetric.

    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.verify import skew_residual_function
    >>> geom = ansmc.Geometry.table_i()
    >>> K = skew_residual_function(geom)(geom.home, [0.3, -0.2, 0.25]).full()
    >>> K.shape, float(np.abs(K + K.T).max()) < 1e-15, float(np.abs(K).max()) > 1e-3
    ((3, 3), True, True)
    """
    m = model_terms(geom)
    dM = time_derivative(m.M, m.X, m.J_X @ m.dtheta_a)
    return ca.Function("skew_residual", [m.X, m.dtheta_a], [dM - 2 * m.C], ["X", "dtheta_a"], ["K"])


def free_motion_energy(geom: Geometry, X0: np.ndarray, dtheta_a0: np.ndarray, duration: float = 1.0,
                       h: float = 1e-3) -> np.ndarray:
    """Kinetic energy along a free motion (tau = 0) integrated by ode5, (n_steps + 1,), J.

    The state is ``(X, dtheta_a)``: the pose stays on the loop closure by construction.

    Examples
    --------
    0.1 s of free motion: the kinetic energy is conserved to rounding.

    >>> import numpy as np
    >>> import ansmc
    >>> from ansmc.verify import free_motion_energy
    >>> geom = ansmc.Geometry.table_i()
    >>> T = free_motion_energy(geom, np.array(geom.home), np.array([0.3, -0.2, 0.25]), duration=0.1)
    >>> T.shape, round(float(T[0]), 6), float(np.abs(T - T[0]).max() / T[0]) < 1e-12      # J
    ((101,), 0.005481, True)
    """
    fns = model_functions(geom)
    x = ca.SX.sym("x", 6)
    rhs = ca.Function("rhs", [x], [ca.vertcat(fns["velocity_map"](x[:3], x[3:]),
                                              fns["forward_dynamics"](x[:3], x[3:], ca.DM.zeros(3)))])
    states = integrate(lambda t, x: rhs(x).full().ravel(), np.concatenate([X0, dtheta_a0]), h,
                       int(round(duration / h)), tableau=ODE5)
    energy = fns["kinetic_energy"].map(states.shape[0])(states[:, :3].T, states[:, 3:].T)
    return energy.full().ravel()


def random_states(geom: Geometry, n_states: int, seed: int) -> tuple[np.ndarray, np.ndarray, np.random.Generator]:
    """Seeded workspace poses (n, 3) and joint rates (n, 3), and the generator for more draws."""
    rng = np.random.default_rng(seed)
    X = kinematics.sample_workspace(geom, n_states, rng)
    return X, rng.normal(0.0, 1.0, (n_states, 3)), rng


def skew_check(geom: Geometry, n_states: int = 1000, seed: int = 0,
               states: tuple[np.ndarray, np.ndarray] | None = None) -> Check:
    """The numeric skew-symmetry figure over seeded random workspace states.

    Evaluated by CasADi alone (no BLAS), so the figure is reproducible to the bit.
    ``states`` passes the ``(X, V)`` of :func:`random_states` when already drawn.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.verify import skew_check
    >>> check = skew_check(ansmc.Geometry.table_i(), n_states=50)
    >>> check.passed, check.value < 1e-12
    (True, True)
    """
    X, V = random_states(geom, n_states, seed)[:2] if states is None else states
    K = skew_residual_function(geom).map(n_states)(X.T, V.T).full().reshape(3, n_states, 3)
    K = np.moveaxis(K, 1, 0)                                   # (n, 3, 3)
    sym = 0.5 * (K + np.swapaxes(K, 1, 2))
    rel = np.max(np.abs(sym), axis=(1, 2)) / np.max(np.abs(K), axis=(1, 2))
    return Check("skew_numeric", float(rel.max()), 1e-12,
                 f"max |sym(dM/dt - 2C)| / max |dM/dt - 2C| over {n_states} random states "
                 f"(seed {seed}), dM/dt by forward-mode AD")


def energy_check(geom: Geometry) -> Check:
    """Relative kinetic-energy drift of 1 s of free motion from home.

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.verify import energy_check
    >>> check = energy_check(ansmc.Geometry.table_i())
    >>> check.name, check.passed, check.threshold
    ('energy', True, 1e-09)
    """
    v0 = (0.3, -0.2, 0.25)
    energy = free_motion_energy(geom, np.asarray(geom.home), np.array(v0))
    drift = float(np.max(np.abs(energy - energy[0])) / energy[0])
    return Check("energy", drift, 1e-9, f"relative kinetic-energy drift, 1 s of free motion from home "
                 f"with dtheta_a = {v0} rad/s, ode5 at h = 1 ms")


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), np.finfo(float).tiny))


def run_checks(geom: Geometry, n_states: int = 1000, seed: int = 0) -> list[Check]:
    """Run every check on ``n_states`` random workspace states (fewer for the slow ones).

    What ``ansmc verify`` prints; it uses both SymPy derivations (several seconds).

    Examples
    --------
    >>> import ansmc
    >>> from ansmc.verify import run_checks
    >>> [(check.name, check.passed) for check in run_checks(ansmc.Geometry.table_i(), n_states=20)]
    [('skew_symbolic', True), ('skew_numeric', True), ('spd', True), ('sympy_vs_casadi', True), ('kkt_vs_reduced', True), ('energy', True), ('fk_ik', True)]
    """
    X, V, rng = random_states(geom, n_states, seed)
    n_slow = min(n_states, 200)
    tau = rng.normal(0.0, 1.0, (n_slow, 3))
    derive()                    # before the fork: the checks there use this derivation too
    checks: list[Check] = []
    # The checks of the first n_slow states (the SymPy model's, energy, FK) run on the other core
    # while this one proves skew-symmetry and checks skew and SPD on all n_states.
    with _alongside(_model_checks, geom, X[:n_slow], V[:n_slow], tau) as model_checks:
        cert = prove_skew_symmetry()
        checks.append(Check("skew_symbolic", 0.0 if cert.holds else 1.0, 0.0,
                            "K_q + K_q^T = 0 and reduction identity expand to zero: "
                            f"{cert.full_symmetric_part_is_zero}, {cert.reduction_identity_holds}"))

        checks.append(skew_check(geom, n_states, seed, states=(X, V)))

        M = _mass_matrices(geom, X)
        eig = np.linalg.eigvalsh(0.5 * (M + np.swapaxes(M, 1, 2)))
        asym = np.max(np.abs(M - np.swapaxes(M, 1, 2))) / np.max(np.abs(M))
        checks.append(Check("spd", float(asym) if eig[:, 0].min() > 0 else float("inf"), 1e-14,
                            f"relative asymmetry of M; min eigenvalue {eig[:, 0].min():.4g} kg m^2 "
                            f"(max {eig[:, -1].max():.4g}) over {n_states} states"))

        checks += model_checks()
    return checks


def _mass_matrices(geom: Geometry, X: np.ndarray) -> np.ndarray:
    """The CasADi model's M at the poses ``X`` (n, 3), (n, 3, 3)."""
    n = len(X)
    return np.moveaxis(model_functions(geom)["mass_matrix"].map(n)(X.T).full().reshape(3, n, 3), 1, 0)


def _model_checks(geom: Geometry, X: np.ndarray, V: np.ndarray, tau: np.ndarray) -> list[Check]:
    """``sympy_vs_casadi`` and ``kkt_vs_reduced`` at the states (X, V) and torques ``tau`` (n, 3
    each), ``energy``, and ``fk_ik`` at the poses X."""
    n = len(X)
    fns = model_functions(geom)
    M = _mass_matrices(geom, X)
    sympy_model = SymPyModel(geom)
    C = np.moveaxis(fns["coriolis_matrix"].map(n)(X.T, V.T).full().reshape(3, n, 3), 1, 0)
    err_M = max(_rel(sympy_model.mass_matrix(X[k]), M[k]) for k in range(n))
    err_C = max(_rel(sympy_model.coriolis_matrix(X[k], V[k]), C[k]) for k in range(n))
    fd = fns["forward_dynamics"].map(n)(X.T, V.T, tau.T).full().T
    err_kkt = max(_rel(sympy_model.kkt_accelerations(X[k], V[k], tau[k])[0][:3], fd[k]) for k in range(n))
    err_fk = 0.0
    for k in range(n):
        theta_a = kinematics.ik(geom, X[k])[0]
        err_fk = max(err_fk, float(np.max(np.abs(kinematics.fk(geom, theta_a) - X[k]))))
    return [Check("sympy_vs_casadi", max(err_M, err_C), 1e-12,
                  f"relative difference of M ({err_M:.2g}) and C ({err_C:.2g}) over {n} states"),
            Check("kkt_vs_reduced", err_kkt, 1e-10,
                  f"Lagrange-multiplier solve of the 9+6 system vs reduced M^-1(tau - C v), {n} states"),
            energy_check(geom),
            Check("fk_ik", err_fk, 1e-10, f"max |FK(IK(X)) - X| from home over {n} poses")]


@contextmanager
def _alongside(work: Callable[..., list[Check]], *args: object) -> Iterator[Callable[[], list[Check]]]:
    """``work(*args)`` in a forked process while the block runs, where there is a second core and
    ``fork`` is the start method (:func:`ansmc.interrupts.process_pool`: it stops with an interrupt);
    the block calls what this yields for the result. Elsewhere the work is done at that call."""
    if not forks_in_parallel(usable_cores()):
        yield lambda: work(*args)
        return
    with process_pool(1) as pool:
        yield pool.submit(work, *args).result
