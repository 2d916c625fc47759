"""The regressor form Y pi of the dynamics and its base parameters, against the model
(CasADi's M, C and eq. 31 friction) on every example geometry."""

from __future__ import annotations

import numpy as np
import pytest

from ansmc import Geometry
from ansmc.derive.casadi_model import model_functions
from ansmc.derive.regressor import N_PARAMETERS, SymPyRegressor, regressor_function, standard_parameters
from ansmc.identify.base import BASE_NAMES, base_map, base_regressor, numeric_rank, shared_leg_map
from ansmc.kinematics import sample_workspace
from conftest import EXAMPLES

GEOMETRIES = sorted(p.stem for p in EXAMPLES.glob("*.toml"))


@pytest.fixture(scope="module", params=GEOMETRIES)
def case(request: pytest.FixtureRequest):
    geom = Geometry.from_toml(EXAMPLES / f"{request.param}.toml")
    rng = np.random.default_rng(7)
    X = sample_workspace(geom, 40, rng, half_width=(0.04, 0.04, 0.3))
    V, A = rng.normal(0.0, 1.0, (40, 3)), rng.normal(0.0, 3.0, (40, 3))
    return geom, X, V, A


def _model_torque(fns, X, v, a, viscous, coulomb):
    return (fns["mass_matrix"](X).full() @ a + fns["coriolis_matrix"](X, v).full() @ v
            + viscous * v + coulomb * np.sign(v))


def test_regressor_times_parameters_is_the_model(case) -> None:
    geom, X, V, A = case
    fns = model_functions(geom)
    Y_ca, Y_sp = regressor_function(geom), SymPyRegressor(geom)
    viscous, coulomb = np.array([1.5, 2.0, 2.5]), np.array([0.01, 0.02, 0.03])
    pi = standard_parameters(geom, tuple(viscous), tuple(coulomb))
    worst = {"casadi": 0.0, "sympy": 0.0}
    for Xk, v, a in zip(X, V, A):
        tau = _model_torque(fns, Xk, v, a, viscous, coulomb)
        for name, Y in (("casadi", Y_ca(Xk, v, a).full()), ("sympy", Y_sp.regressor(Xk, v, a))):
            assert Y.shape == (3, N_PARAMETERS)
            worst[name] = max(worst[name], float(np.max(np.abs(Y @ pi - tau)) / np.max(np.abs(tau))))
    assert max(worst.values()) <= 1e-12, worst


def test_base_parameters_reproduce_the_torques(case) -> None:
    geom, X, V, A = case
    Y_fn = regressor_function(geom)
    W = np.vstack([Y_fn(Xk, v, a).full() for Xk, v, a in zip(X, V, A)])
    K = base_map(geom)
    assert K.shape == (len(BASE_NAMES), N_PARAMETERS)
    W_b = base_regressor(W)
    # every column of the full regressor is the base columns times K: Y pi = Y_b (K pi) for any pi
    assert np.max(np.abs(W - W_b @ K)) <= 1e-12 * np.max(np.abs(W))
    full, base = numeric_rank(W), numeric_rank(W_b)
    assert full.rank == len(BASE_NAMES) == base.rank == W_b.shape[1]      # 19: full column rank
    assert base.ratios[-1] > 1e-3                                         # far from the tolerance
    # identical legs (robsynth's assumption): 7 inertial + 6 friction
    assert numeric_rank(W @ shared_leg_map().T).rank == 13


def test_base_map_of_table_i_is_the_physics() -> None:
    # Table I: platform centred and equilateral, so each vertex takes a third of its mass.
    geom = Geometry.table_i()
    beta = base_map(geom) @ standard_parameters(geom)
    act, pas, plat, l1, l2 = geom.active_link, geom.passive_link, geom.platform, 0.2, 0.2
    dm = plat.mass / 3.0
    expected = {"ZZR_a1": act.inertia + act.mass * act.com ** 2 + l1 ** 2 * (pas.mass + dm),
                "MXR_p2": pas.mass * pas.com + l2 * dm, "MY_p3": 0.0,
                "ZZR_p1": pas.inertia + pas.mass * pas.com ** 2 + l2 ** 2 * dm,
                "ZZR_P": plat.inertia - plat.mass * plat.circumradius ** 2, "FV_2": 2.0, "FC_3": 0.01}
    for name, value in expected.items():
        assert beta[BASE_NAMES.index(name)] == pytest.approx(value, rel=1e-13, abs=1e-15), name
