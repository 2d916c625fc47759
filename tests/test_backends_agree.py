"""One behaviour across backends: :class:`ansmc.Robot` on CasADi, NumPy and the compiled C
rejects the same inputs with the same exception and message, and never returns NaN or inf."""

from __future__ import annotations

import numpy as np
import pytest

from ansmc import Robot
from ansmc.errors import NonFiniteInputError, NonFiniteOutputError, SingularPoseError, UnreachablePoseError
from ansmc.runtime import CompilerNotFoundError, find_compiler

try:
    find_compiler()
    BACKENDS = ("casadi", "numpy", "c")
except CompilerNotFoundError:  # pragma: no cover - the CI has a compiler
    BACKENDS = ("casadi", "numpy")

#: Near a serial singularity (leg 2 almost straight) and a parallel one (test_hardening's poses).
X_SERIAL = np.array([0.10394545861892415, 0.25653955852176347, -0.024466800030532365])
X_PARALLEL = np.array([0.29956860708550814, 0.03968139943286943, 0.7700270896241467])
ZERO = np.zeros(3)
HUGE = np.full(3, 1e200)


@pytest.fixture(scope="module")
def robots() -> dict[str, Robot]:
    return {b: Robot(backend=b) for b in BACKENDS}


def cases(r: Robot) -> dict[str, object]:
    th = r.ik(r.geom.home)[0]
    return {
        "nan_angle": lambda: r.mass_matrix(th + np.array([np.nan, 0.0, 0.0])),
        "inf_rate": lambda: r.coriolis_matrix(th, np.array([np.inf, 0.0, 0.0])),
        "nan_torque": lambda: r.forward_dynamics(th, ZERO, np.array([0.0, np.nan, 0.0])),
        "serial_pose": lambda: r.mass_matrix(r.ik(X_SERIAL)[0], X=X_SERIAL),
        "parallel_pose": lambda: r.forward_dynamics(r.ik(X_PARALLEL)[0], ZERO, ZERO, X=X_PARALLEL),
        "unreachable_pose": lambda: r.mass_matrix(th, X=np.array([1.0, 1.0, 0.0])),
        "huge_rate_forward": lambda: r.forward_dynamics(th, HUGE, ZERO),
        "huge_torque_forward": lambda: r.forward_dynamics(th, ZERO, np.full(3, 1.7e308)),
        "huge_rate_inverse": lambda: r.inverse_dynamics(th, HUGE, ZERO),
        "huge_energy": lambda: r.kinetic_energy(th, HUGE),
    }


EXPECTED = {
    "nan_angle": NonFiniteInputError, "inf_rate": NonFiniteInputError, "nan_torque": NonFiniteInputError,
    "serial_pose": SingularPoseError, "parallel_pose": SingularPoseError, "unreachable_pose": UnreachablePoseError,
    "huge_rate_forward": NonFiniteOutputError, "huge_torque_forward": NonFiniteOutputError,
    "huge_rate_inverse": NonFiniteOutputError, "huge_energy": NonFiniteOutputError,
}


@pytest.mark.parametrize("case", sorted(EXPECTED))
def test_every_backend_raises_the_same(robots: dict[str, Robot], case: str) -> None:
    messages = {}
    for backend, robot in robots.items():
        with pytest.raises(EXPECTED[case]) as info:
            cases(robot)[case]()
        messages[backend] = str(info.value)
    assert len(set(messages.values())) == 1, messages


def test_valid_inputs_agree(robots: dict[str, Robot]) -> None:
    rng = np.random.default_rng(3)
    r0 = robots["casadi"]
    th = r0.ik(r0.geom.home)[0]
    for _ in range(5):
        th_k = th + rng.normal(0.0, 0.05, 3)
        dth, tau = rng.normal(0.0, 1.0, 3), rng.normal(0.0, 1.0, 3)
        results = [r.forward_dynamics(th_k, dth, tau) for r in robots.values()]
        for other in results[1:]:
            np.testing.assert_allclose(other, results[0], rtol=1e-10, atol=1e-12)
