"""Third review of robotik.vehicles: an angle already in (-pi, pi] is its own wrap (the
formula pi - ((pi - a) mod 2 pi) rounded it: 0.1 -> 0.10000000000000009, 1e-17 -> 0), checked
against the exact IEEE remainder ``math.remainder`` on the float, short-array and long-array
paths, and through range_bearing and bearing_residual."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robotik.estimation import bearing_residual
from robotik.vehicles import range_bearing, wrap_angle

ABOVE_PI = math.nextafter(math.pi, 4.0)


@pytest.mark.parametrize("n", [1, 5, 100], ids=["one", "short-array", "long-array"])
def test_wrap_angle_leaves_an_angle_in_range_unchanged(n, rng):
    # before: 20 % of the angles in (-pi, pi] moved by up to 4.4e-16 (0.1 gave
    # 0.10000000000000009), and tiny angles were lost (1e-17 gave 0.0, 1e-8 9.99999993922529e-09)
    angles = np.concatenate([[0.1, 1e-8, 1e-17, -1e-17, 1e-300, -2.0, math.pi, 3.0],
                             rng.uniform(-math.pi, math.pi, 200)])
    for start in range(0, len(angles), n):
        chunk = angles[start : start + n]
        got = wrap_angle(chunk[0]) if n == 1 else wrap_angle(chunk)
        # math.remainder is exact (IEEE): an angle in [-pi, pi] comes back as itself
        np.testing.assert_array_equal(got, [math.remainder(a, 2 * math.pi) for a in chunk])
        np.testing.assert_array_equal(got, chunk)
    # the rest of the contract holds: -pi and a hair above pi go to pi, others are reduced
    edges = [-math.pi, ABOVE_PI, 3 * math.pi, 7.0, -4.0]
    expected = [math.pi, math.pi, math.pi, 7.0 - 2 * math.pi, -4.0 + 2 * math.pi]
    for edge, value in zip(edges, expected, strict=True):
        assert float(wrap_angle(edge)) == pytest.approx(value, abs=1e-15)
    for reps in (1, 20):
        got = wrap_angle(np.tile(edges, reps))
        np.testing.assert_allclose(got, np.tile(expected, reps), rtol=0, atol=1e-15)
        assert ((got > -math.pi) & (got <= math.pi)).all()
    assert isinstance(wrap_angle(0.1), np.float64) and wrap_angle(0.1) == 0.1
    assert math.isnan(wrap_angle(math.nan))


@pytest.mark.parametrize("n", [1, 40], ids=["float-path", "array-path"])
def test_tiny_bearing_is_not_rounded_away(n):
    # before: a landmark 1e-17 to the left of the heading had bearing 0.0
    z = range_bearing([0.0, 0.0, 0.0], np.tile([1.0, 1e-17], (n, 1)))
    np.testing.assert_array_equal(z, np.tile([1.0, 1e-17], (n, 1)))
    z = range_bearing([0.0, 0.0, 0.0], np.tile([1.0, -3e-10], (n, 1)))
    np.testing.assert_array_equal(z[:, 1], math.atan2(-3e-10, 1.0))


def test_small_innovation_is_its_own_residual():
    # before: a bearing innovation of 1e-9 rad came back as 1.000000082740371e-09
    y = bearing_residual([2.0, 0.5 + 1e-9], [1.5, 0.5])
    assert y.tolist() == [0.5, (0.5 + 1e-9) - 0.5]
    y = bearing_residual([2.0, math.pi - 1e-3], [1.5, -math.pi + 1e-3])  # still the short way
    assert y[1] == pytest.approx(-2e-3, abs=1e-15)
