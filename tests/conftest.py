"""Shared fixtures and helpers."""

import re

import numpy as np
import pytest

import slungload as sl
from slungload.cli.main import main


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


def cli(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    """Run ``slungload ARGV``: exit status (returned or raised by argparse), stdout, stderr."""
    try:
        rc = main(argv)
    except SystemExit as exc:
        rc = exc.code
    cap = capsys.readouterr()
    return rc, cap.out, cap.err


def assert_one_error_line(rc: int, out: str, err: str, *needles: str) -> str:
    """Exit 2, exactly one 'slungload[ CMD]: error: ...' line on stderr naming the field."""
    assert rc == 2, (rc, err)
    assert "Traceback" not in err and "Traceback" not in out
    lines = err.splitlines()
    assert len(lines) == 1, err
    line = lines[0]
    assert re.match(r"^slungload( [a-z]+)?: error: \S", line), line
    for needle in needles:
        assert needle in line, (needle, line)
    return line


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line(
        "markers", "fuzz: property-based fuzzing of the input contract (tests/test_fuzz.py); "
                   "SLUNGLOAD_FUZZ_EXAMPLES sets its budget"
    )


#: The slow tier (``-m slow``): whole files, or single tests, that compile a copy of the
#: package, start other processes or a browser, or fly long runs. ``python -m pytest -m
#: "not slow" -n 2`` is the quick check; CI runs both tiers.
SLOW_FILES = ("test_report_browser.py", "test_notebook.py", "test_sweep_dask.py",
              "test_vector_width.py")
SLOW_TESTS = ("test_nothing_in_the_users_process_changes", "test_a_borrowed_array_cannot_leave",
              "test_a_compiled_controller_is_one_module_and_one_registry_line")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Mark the slow tier (see :data:`SLOW_FILES`, :data:`SLOW_TESTS`)."""
    for item in items:
        if (item.path.name in SLOW_FILES
                or any(item.name.startswith(name) for name in SLOW_TESTS)):
            item.add_marker(pytest.mark.slow)
