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
