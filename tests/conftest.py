"""Shared fixtures: the example geometries and seeded random workspace states."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ansmc import Geometry
from ansmc.kinematics import sample_workspace

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples" / "geometries"


@pytest.fixture(scope="session")
def table_i() -> Geometry:
    return Geometry.table_i()


@pytest.fixture(scope="session", params=["table_i", "asymmetric"])
def geom(request: pytest.FixtureRequest) -> Geometry:
    """Each example robot: the paper's, and an asymmetric one with a mixed branch."""
    return Geometry.from_toml(EXAMPLES / f"{request.param}.toml")


@pytest.fixture(scope="session")
def states(geom: Geometry) -> tuple[np.ndarray, np.ndarray]:
    """120 random poses (m, m, rad) clear of singularities, and joint rates (rad/s)."""
    rng = np.random.default_rng(12345)
    X = sample_workspace(geom, 120, rng, half_width=(0.04, 0.04, 0.3))
    return X, rng.normal(0.0, 1.0, (120, 3))
