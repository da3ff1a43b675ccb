"""Shared fixtures: a seeded random generator and a derandomized hypothesis profile."""

from __future__ import annotations

import os

import matplotlib
import numpy as np
import pytest
from hypothesis import HealthCheck, settings

matplotlib.use("Agg")

settings.register_profile(
    "ci", derandomize=True, max_examples=100, deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
# the floor job (.ci/run) checks that the lowest declared numpy, scipy and matplotlib run
# every test, not the properties' breadth a second time: fewer examples, same derandomized
# choice
settings.register_profile(
    "floor", derandomize=True, max_examples=20, deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile("dev", max_examples=50, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


@pytest.fixture
def rng() -> np.random.Generator:
    """A seeded generator, so every test is repeatable."""
    return np.random.default_rng(20261212)


# The slowest test files first (about a third of the suite's time; measured with
# --durations=0 on the 2-core CI machine). With --dist loadfile each file runs on one
# worker; xdist hands out the files in this order when its reordering by test count is off,
# so the long ones start at once and the many short ones fill in at the end, and no worker
# runs the browser tests alone while the other one idles.
_SLOW_FIRST = (
    "tests/viewer/test_viewer_browser.py",
    "tests/test_notebooks.py",
    "tests/test_benchmarks.py",
    "tests/test_examples.py",
    "tests/symbolic/test_symbolic_jacobian_dynamics.py",
    "tests/symbolic/test_symbolic_forward.py",
    "tests/robots/test_robots_urdf_sweep.py",
)


def pytest_configure(config: pytest.Config) -> None:
    if hasattr(config.option, "loadscopereorder"):  # (pytest-xdist's option)
        config.option.loadscopereorder = False


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    def rank(item: pytest.Item) -> int:
        path = item.nodeid.partition("::")[0]
        return _SLOW_FIRST.index(path) if path in _SLOW_FIRST else len(_SLOW_FIRST)

    items.sort(key=rank)  # (stable: the order within each file and among the rest stays)
