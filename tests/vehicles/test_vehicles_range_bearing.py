"""Range-bearing measurement, its Jacobian and angle wrapping."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from robotik.vehicles import range_bearing, range_bearing_jacobian, wrap_angle


@given(st.floats(-1e4, 1e4))
def test_wrap_angle_range_and_equivalence(a):
    w = float(wrap_angle(a))
    assert -np.pi < w <= np.pi
    k = (a - w) / (2 * np.pi)
    assert abs(k - round(k)) < 1e-9 * max(1.0, abs(a))


def test_wrap_angle_edges():
    np.testing.assert_array_equal(wrap_angle([np.pi, -np.pi, 0.0, 3 * np.pi]),
                                  [np.pi, np.pi, 0.0, np.pi])
    assert wrap_angle(np.nan) != wrap_angle(np.nan)  # NaN stays NaN
    assert wrap_angle(np.zeros((2, 3))).shape == (2, 3)
    with pytest.raises(ValueError, match="Expected finite angles"):  # was NaN and a warning
        wrap_angle([0.0, np.inf])


def test_range_bearing_values():
    z = range_bearing([1.0, 1.0, np.pi], [[1.0, 3.0], [0.0, 1.0], [2.0, 1.0 - 1e-12]])
    np.testing.assert_allclose(z[:, 0], [2.0, 1.0, 1.0])
    # landmark at +y is 90 deg left of +x; robot faces -x, so it is to the right (-90 deg)
    np.testing.assert_allclose(z[:, 1], [-np.pi / 2, 0.0, np.pi], atol=1e-11)
    assert np.all(z[:, 1] > -np.pi)


@pytest.mark.parametrize("shape", [(), (1,), (3, 1, 2)], ids=str)
def test_batch_equals_loop(shape, rng):
    x = np.concatenate([rng.normal(size=(*shape, 2)), rng.uniform(-4, 4, (*shape, 1))], -1)
    m = rng.normal(size=(*shape, 2)) * 5
    z = range_bearing(x, m)
    H = range_bearing_jacobian(x, m)
    assert z.shape == (*shape, 2)
    assert H.shape == (*shape, 2, 3)
    for idx in np.ndindex(*shape):
        np.testing.assert_array_equal(z[idx], range_bearing(x[idx], m[idx]))
        np.testing.assert_array_equal(H[idx], range_bearing_jacobian(x[idx], m[idx]))


def test_many_landmarks_from_batch_of_states(rng):
    x = rng.normal(size=(4, 3))
    m = rng.normal(size=(6, 2)) * 3
    z = range_bearing(x[:, None, :], m)
    assert z.shape == (4, 6, 2)
    np.testing.assert_allclose(z[2, 5], range_bearing(x[2], m[5]))
    with pytest.raises(ValueError, match=r"state\[\.\.\., None, :\]"):
        range_bearing(x, m)


def test_jacobian_matches_finite_differences(rng):
    x = np.concatenate([rng.normal(size=(30, 2)), rng.uniform(-3, 3, (30, 1))], -1)
    m = rng.normal(size=(30, 2)) * 4
    H = range_bearing_jacobian(x, m)
    eps = 1e-6
    for i in range(3):
        d = np.zeros(3)
        d[i] = eps
        diff = range_bearing(x + d, m) - range_bearing(x - d, m)
        diff[:, 1] = wrap_angle(diff[:, 1])
        np.testing.assert_allclose(H[:, :, i], diff / (2 * eps), atol=1e-6)


def test_zero_range_is_rejected():
    # the bearing of a landmark at the sensor position is undefined (atan2(0, 0) gave 0)
    with pytest.raises(ValueError, match="range 0"):
        range_bearing_jacobian([1.0, 2.0, 0.0], [1.0, 2.0])
    with pytest.raises(ValueError, match="range 0"):
        range_bearing([1.0, 2.0, 0.0], [[3.0, 2.0], [1.0, 2.0]])
    with pytest.raises(ValueError, match=r"landmarks with shape \(\.\.\., 2\)"):
        range_bearing([0.0, 0.0, 0.0], [1.0, 2.0, 3.0])


def test_float_path_equals_the_array_path(rng):
    # one pose and up to 16 landmarks run on Python floats, more landmarks on arrays: the
    # same kernel, equal to rounding (math.atan2 and np.arctan2 may differ in the last bit)
    for _ in range(20):
        x = np.concatenate([rng.normal(size=2) * 3, rng.uniform(-4, 4, 1)])
        m = rng.normal(size=(40, 2)) * 5
        z, H = range_bearing(x, m), range_bearing_jacobian(x, m)  # arrays
        z_f = np.array([range_bearing(x, mi) for mi in m])  # floats, one landmark each
        H_f = np.array([range_bearing_jacobian(x, mi) for mi in m])
        np.testing.assert_allclose(z_f[:, 0], z[:, 0], rtol=3e-16, atol=0)
        np.testing.assert_allclose(z_f[:, 1], z[:, 1], rtol=0, atol=4e-15)
        np.testing.assert_allclose(H_f, H, rtol=1e-15, atol=1e-15)
        np.testing.assert_allclose(range_bearing(x, m[:16]), z[:16], rtol=3e-16, atol=4e-15)
    # a batch of few poses against one landmark takes the float path too
    xs = np.concatenate([rng.normal(size=(5, 2)), rng.uniform(-3, 3, (5, 1))], -1)
    np.testing.assert_allclose(range_bearing(xs, [2.0, 1.0]),
                               [range_bearing(p, [2.0, 1.0]) for p in xs], rtol=0, atol=0)
    with pytest.raises(ValueError, match="range 0"):  # on floats: a division by zero
        range_bearing_jacobian(xs[:2], xs[1, :2])
