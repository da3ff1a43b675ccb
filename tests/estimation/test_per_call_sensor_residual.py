"""A sensor given for one correction may need its own residual (and, in the UKF, its own
measurement mean): a position fix on a filter built for range-bearing measurements would
have its second coordinate wrapped as a bearing. The per-call result must equal a filter
built for that sensor."""

from __future__ import annotations

import numpy as np

from robotik.estimation import (
    ExtendedKalmanFilter,
    UnscentedKalmanFilter,
    bearing_mean,
    bearing_residual,
)
from robotik.vehicles import range_bearing

LANDMARK = np.array([4.0, 3.0])
X0, P0 = np.array([9.0, 9.5, 0.2]), np.diag([0.5, 0.4, 0.05])


def f(x, u):
    return x


def rb(x):
    return range_bearing(x, LANDMARK)


def gps(x):
    return x[..., :2]


def test_ekf_sensor_of_one_correction_with_its_own_residual() -> None:
    z = np.array([10.0, 14.0])  # a position fix: y = 4.5 m is no bearing to wrap
    built = ExtendedKalmanFilter(f, gps, np.eye(3), np.eye(2), X0, P0)
    expected = built.correct(z)
    ekf = ExtendedKalmanFilter(f, rb, np.eye(3), np.eye(2), X0, P0, residual=bearing_residual)
    got = ekf.correct(z, h=gps, R=np.eye(2), residual=np.subtract)
    np.testing.assert_allclose(got.y, [1.0, 4.5], atol=1e-12)
    np.testing.assert_allclose(got.x, expected.x, atol=1e-9)
    np.testing.assert_allclose(got.P, expected.P, atol=1e-9)
    # without it, the filter's bearing residual wraps the second coordinate (documented)
    other = ExtendedKalmanFilter(f, rb, np.eye(3), np.eye(2), X0, P0, residual=bearing_residual)
    np.testing.assert_allclose(other.correct(z, h=gps, R=np.eye(2)).y,
                               [1.0, 4.5 - 2 * np.pi], atol=1e-12)


def test_ukf_sensor_of_one_correction_with_its_own_residual_and_mean() -> None:
    z = np.array([10.0, 14.0])
    kw = dict(alpha=0.5, beta=2.0, kappa=0.0)
    built = UnscentedKalmanFilter(f, gps, np.eye(3), np.eye(2), X0, P0, **kw)
    expected = built.correct(z)
    ukf = UnscentedKalmanFilter(f, rb, np.eye(3), np.eye(2), X0, P0, residual=bearing_residual,
                                z_mean=bearing_mean, **kw)
    got = ukf.correct(z, h=gps, R=np.eye(2), residual=np.subtract,
                      z_mean=lambda Z, Wm: Wm @ Z)
    np.testing.assert_allclose(got.y, expected.y, atol=1e-12)
    np.testing.assert_allclose(got.x, expected.x, atol=1e-12)
    np.testing.assert_allclose(got.P, expected.P, atol=1e-12)
    # the filter's own sensor afterwards still uses its own residual and mean
    after = ukf.correct(rb(np.array([10.0, 10.0, 0.2])))
    assert np.all(np.abs(after.y) < np.pi)
