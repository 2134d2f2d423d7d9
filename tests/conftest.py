"""Shared fixtures."""

import numpy as np
import pytest

import slungload as sl


@pytest.fixture(scope="session")
def params() -> sl.Params:
    return sl.Params.sadr2014()


@pytest.fixture()
def rng() -> np.random.Generator:
    return np.random.default_rng(20141)


def random_state(rng: np.random.Generator, angle: float = 1.2) -> tuple[np.ndarray, np.ndarray]:
    """A random state away from the singularities (|theta|, |alpha| < angle rad)."""
    q = np.empty(8)
    q[:3] = rng.uniform(-5.0, 5.0, 3)
    q[3:6] = rng.uniform(-angle, angle, 3)
    q[5] = rng.uniform(-np.pi, np.pi)
    q[6:8] = rng.uniform(-angle, angle, 2)
    qd = rng.uniform(-3.0, 3.0, 8)
    return q, qd


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line(
        "markers", "fuzz: property-based fuzzing of the input contract (tests/test_fuzz.py); "
                   "SLUNGLOAD_FUZZ_EXAMPLES sets its budget"
    )
