"""Edge cases of the filters: shapes, empty and singular measurements, angles, tiny alpha."""

from __future__ import annotations

import numpy as np
import pytest
from filterpy.kalman import MerweScaledSigmaPoints
from filterpy.kalman import UnscentedKalmanFilter as FilterpyUKF

from robotik.errors import SingularityError
from robotik.estimation import (
    ExtendedKalmanFilter,
    KalmanFilter,
    UnscentedKalmanFilter,
    bearing_mean,
    consistency_bounds,
    kf_correct,
    merwe_sigma_points,
    nees,
)

UKF_PARAMS = dict(alpha=1.0, beta=2.0, kappa=0.0)


def _spd(rng, n):
    G = rng.normal(size=(n, n))
    return G @ G.T + n * np.eye(n)


# --- already right: checked here so that it stays so ---------------------------------------

def test_nan_components_equal_the_reduced_sensor_in_a_mixed_batch(rng):
    n, m = 4, 3
    P, R, H = _spd(rng, n), _spd(rng, m), rng.normal(size=(m, n))
    X, Z = rng.normal(size=(3, n)), rng.normal(size=(3, m))
    Z[0, 1] = np.nan
    Z[1, [0, 2]] = np.nan
    c = kf_correct(X, P, Z, H, R)
    for b in range(3):
        keep = ~np.isnan(Z[b])
        ref = kf_correct(X[b], P, Z[b, keep], H[keep], R[np.ix_(keep, keep)])
        np.testing.assert_allclose(c.x[b], ref.x, rtol=0, atol=1e-14)
        np.testing.assert_allclose(c.P[b], ref.P, rtol=0, atol=1e-14)
        np.testing.assert_array_equal(c.K[b][:, ~keep], 0.0)
    np.testing.assert_allclose(c.x[2], kf_correct(X[2], P, Z[2], H, R).x, rtol=0, atol=1e-14)


def test_sequential_fusion_equals_one_stacked_sensor(rng):
    P0, Q = np.diag([0.1, 0.2, 0.05]), 1e-3 * np.eye(3)
    z = rng.normal(size=3)
    seq = KalmanFilter(np.eye(3), np.eye(3)[:2], Q, np.diag([0.01, 0.02]), [0, 0, 0], P0)
    seq.correct(z[:2])
    seq.correct(z[2:], H=np.eye(3)[2:], R=[[0.03]])
    joint = KalmanFilter(np.eye(3), np.eye(3), Q, np.diag([0.01, 0.02, 0.03]), [0, 0, 0], P0)
    joint.correct(z)
    np.testing.assert_allclose(seq.x, joint.x, rtol=0, atol=1e-15)
    np.testing.assert_allclose(seq.P, joint.P, rtol=0, atol=1e-15)


def test_failed_correction_records_nothing():
    kf = KalmanFilter(np.eye(2), np.eye(2), np.zeros((2, 2)), np.zeros((2, 2)), [1.0, 2.0],
                      np.zeros((2, 2)))
    with pytest.raises(SingularityError, match="singular"):
        kf.correct([1.0, 2.0])
    assert kf.history == [] and kf.K is None
    np.testing.assert_array_equal(kf.x, [1.0, 2.0])


def test_consistency_bounds_at_one_degree_of_freedom():
    # chi-square(1) quantiles 0.025 and 0.975 (scipy.stats.chi2.ppf; tables: 0.000982, 5.024)
    low, high = consistency_bounds(1)
    assert low == pytest.approx(0.0009820691171752583, rel=1e-12)
    assert high == pytest.approx(5.023886187314888, rel=1e-12)


# --- fixed -----------------------------------------------------------------------------------

def test_kf_correct_batch_of_states_with_one_covariance(rng):
    # was: ValueError "shapes (2,1) and (5,1) not aligned" from ndarray.dot
    H, R = np.array([[1.0, 0.0]]), np.array([[0.5]])
    X, Z = rng.normal(size=(5, 2)), rng.normal(size=(5, 1))
    P = np.array([[1.0, 0.3], [0.3, 2.0]])
    c = kf_correct(X, P, Z, H, R)
    assert c.x.shape == (5, 2)
    for b in range(5):
        ref = kf_correct(X[b], P, Z[b], H, R)
        np.testing.assert_allclose(c.x[b], ref.x, rtol=0, atol=1e-15)
        np.testing.assert_allclose(np.broadcast_to(c.P, (5, 2, 2))[b], ref.P, rtol=0,
                                   atol=1e-15)
    # K = P H^T / S = [1, 0.3] / 1.5
    np.testing.assert_allclose(c.x[0], X[0] + np.array([1.0, 0.3]) / 1.5 * (Z[0, 0] - X[0, 0]))


def _one_state_filters():
    f, h = (lambda x, u: x), (lambda x: x[..., :1])
    return [
        KalmanFilter([[1.0, 0.1], [0.0, 1.0]], [[1.0, 0.0]], 0.01 * np.eye(2), [[1.0]],
                     [0.0, 0.0], np.eye(2)),
        ExtendedKalmanFilter(f, h, 0.01 * np.eye(2), [[1.0]], [0.0, 0.0], np.eye(2)),
        UnscentedKalmanFilter(f, h, 0.01 * np.eye(2), [[1.0]], [0.0, 0.0], np.eye(2),
                              **UKF_PARAMS),
    ]


@pytest.mark.parametrize("index", [0, 1, 2])
@pytest.mark.parametrize("z", [[[2.0]], [[2.0], [3.0]]])
def test_one_filter_rejects_a_measurement_with_an_extra_axis(index, z):
    # was (KF, z = [[2.0]]): x silently became the (2, 2) outer sum [[1, 1], [0, 0]]
    filt = _one_state_filters()[index]
    with pytest.raises(ValueError, match=r"Expected z with shape \(1,\) .* got shape"):
        filt.correct(z)
    np.testing.assert_array_equal(filt.x, [0.0, 0.0])
    assert filt.history == []


def test_batch_filter_rejects_another_batch_of_measurements():
    # was: numpy's "operands could not be broadcast together with shapes (2,2) (3,2)"
    kf = KalmanFilter(np.eye(2), np.eye(2), 0.01 * np.eye(2), np.eye(2), np.zeros((3, 2)),
                      np.eye(2))
    with pytest.raises(ValueError, match=r"Expected z with shape \(3, 2\).*got shape \(2, 2\)"):
        kf.correct(np.ones((2, 2)))
    c = kf.correct([[1.0, np.nan]])  # one measurement broadcast over the batch is fine
    np.testing.assert_allclose(c.x, [[0.5, 0.0]] * 3)


def test_no_measurement_rows_is_a_skip():
    # was: ValueError "min() arg is an empty sequence" (and "cannot reshape" for a batch)
    x0, P0 = np.array([1.0, 2.0]), np.diag([1.0, 3.0])
    c = kf_correct(x0, P0, np.zeros(0), np.zeros((0, 2)), np.zeros((0, 0)))
    np.testing.assert_array_equal(c.x, x0)
    np.testing.assert_array_equal(c.P, P0)
    assert c.K.shape == (2, 0)
    f, h = (lambda x, u: x), (lambda x: x[..., :0])
    for x in (x0, np.stack([x0, 2 * x0])):
        filters = [
            KalmanFilter(np.eye(2), np.zeros((0, 2)), np.eye(2), np.zeros((0, 0)), x, P0),
            ExtendedKalmanFilter(f, h, np.eye(2), np.zeros((0, 0)), x, P0),
            UnscentedKalmanFilter(f, h, np.eye(2), np.zeros((0, 0)), x, P0, **UKF_PARAMS),
        ]
        for filt in filters:
            c = filt.correct(np.zeros((*x.shape[:-1], 0)))
            np.testing.assert_allclose(c.x, x, rtol=0, atol=1e-15)
            np.testing.assert_allclose(c.P, np.broadcast_to(P0, c.P.shape), rtol=0,
                                       atol=1e-15)
            assert filt.history[-1].kind == "skip"


@pytest.mark.parametrize("batch", [(), (2,)])
def test_innovation_covariance_singular_to_rounding_raises(batch):
    # z = H x has an exact solution, but S = H P H^T (R = 0) has rank 1: det 0.36 * 3.24 -
    # 1.08^2 = 0, computed as a rounding error. Was: a gain of rounding errors, x = [0.278,
    # 1.389] for one filter and [0.153, 0.458] for a batch of the same filter.
    H = np.array([[0.1, 0.7], [0.3, 2.1]])
    P = np.array([[0.3, 0.1], [0.1, 0.7]])
    with pytest.raises(SingularityError, match="singular"):
        kf_correct(np.zeros((*batch, 2)), P, np.broadcast_to([1.0, 3.0], (*batch, 2)), H,
                   np.zeros((2, 2)))
    # a nearly (not numerically) singular S still solves: correlation 1 - 1e-8
    R = np.array([[1.0, 1.0 - 1e-8], [1.0 - 1e-8, 1.0]])
    c = kf_correct(np.zeros((*batch, 2)), np.zeros((2, 2)), np.broadcast_to([1.0, 3.0],
                   (*batch, 2)), H, R)
    np.testing.assert_array_equal(c.x, 0.0)


@pytest.mark.parametrize("alpha", [1e-3, 0.5])
def test_bearing_mean_with_a_negative_weight_and_a_wide_spread(alpha):
    # bearing sd 1.7 rad: sum_i W_i cos(a_i) ~ 1 - 1.7^2 / 2 < 0 turned the resultant
    # around; was -0.05 (the opposite direction) instead of pi - 0.05 for both alphas
    phi0 = np.pi - 0.05
    sp = merwe_sigma_points([2.0, phi0], np.diag([0.01, 1.7**2]), alpha=alpha, beta=2.0,
                            kappa=0.0)
    assert sp.Wm[0] < 0
    mean = bearing_mean(sp.points, sp.Wm)
    np.testing.assert_allclose(mean, [2.0, phi0], rtol=0, atol=1e-9)


def test_bearing_mean_is_the_circular_mean_for_positive_weights():
    pts = np.array([[1.0, 0.3], [3.0, 2.5], [2.0, -3.0]])
    w = np.array([0.2, 0.3, 0.5])
    expected = np.arctan2(w @ np.sin(pts[:, 1]), w @ np.cos(pts[:, 1]))
    np.testing.assert_allclose(bearing_mean(pts, w), [w @ pts[:, 0], expected], rtol=0,
                               atol=1e-15)


def test_ukf_mean_with_tiny_alpha_has_no_cancellation():
    # W0 = -1e6 for alpha = 1e-3: the direct sum Wm @ Y moved a state of size 50 by 5.6e-9
    # in five predictions with f = identity and Q = 0 (filterpy: 5.3e-9)
    x0, P0 = np.array([50.0, -30.0, 0.2]), np.diag([0.1, 0.2, 0.01])
    ukf = UnscentedKalmanFilter(lambda x, u: x, lambda x: x, np.zeros((3, 3)), np.eye(3), x0,
                                P0, alpha=1e-3, beta=2.0, kappa=0.0)
    ref = FilterpyUKF(dim_x=3, dim_z=3, dt=1.0, fx=lambda x, dt: x, hx=lambda x: x,
                      points=MerweScaledSigmaPoints(3, alpha=1e-3, beta=2.0, kappa=0.0))
    ref.x, ref.P, ref.Q = x0.copy(), P0.copy(), np.zeros((3, 3))
    for _ in range(5):
        ukf.predict()
        ref.predict()
    np.testing.assert_allclose(ukf.x, x0, rtol=0, atol=1e-13)
    np.testing.assert_allclose(ukf.x, ref.x, rtol=0, atol=1e-8)  # filterpy's own rounding
    np.testing.assert_allclose(ukf.P, P0, rtol=0, atol=1e-11)


def test_nonlinear_filters_reject_a_residual_that_makes_nan_or_inf():
    # was (EKF, inf): x and P silently NaN, recorded as "correct"; (UKF, NaN): the component
    # silently left out as if missing
    f, h = (lambda x, u: x), (lambda x: x)

    def bad(a, b):
        y = np.asarray(a, dtype=np.float64) - b
        y[..., 1] = np.nan
        return y

    ekf = ExtendedKalmanFilter(f, h, np.eye(2), np.eye(2), [0.0, 0.0], np.eye(2),
                               residual=lambda a, b: np.asarray(a) - b + np.inf)
    ukf = UnscentedKalmanFilter(f, h, np.eye(2), np.eye(2), [0.0, 0.0], np.eye(2),
                                residual=bad, **UKF_PARAMS)
    for filt in (ekf, ukf):
        with pytest.raises(ValueError, match=r"Expected residual.* finite"):
            filt.correct([1.0, 2.0])
        np.testing.assert_array_equal(filt.x, [0.0, 0.0])
        assert filt.history == []
    short = ExtendedKalmanFilter(f, h, np.eye(2), np.eye(2), [0.0, 0.0], np.eye(2),
                                 residual=lambda a, b: (np.asarray(a) - b)[..., :1])
    with pytest.raises(ValueError, match=r"Expected residual\(z, h\(x\)\) to return shape"):
        short.correct([1.0, 2.0])
    # NaN where z is NaN is a missing component, as before
    c = ExtendedKalmanFilter(f, h, np.eye(2), np.eye(2), [0.0, 0.0], np.eye(2)).correct(
        [1.0, np.nan])
    np.testing.assert_allclose(c.x, [0.5, 0.0])


def test_nees_names_a_covariance_of_another_batch():
    # was numpy's "operands could not be broadcast together with remapped shapes"
    with pytest.raises(ValueError, match=r"Expected P with a batch shape .*\(3,\), got shape"):
        nees(np.ones((3, 2)), np.zeros((3, 2)), np.stack([2 * np.eye(2)] * 2))


def test_sigma_points_of_a_semidefinite_covariance_name_the_eigenvalue():
    ukf = UnscentedKalmanFilter(lambda x, u: x, lambda x: x, np.eye(2), np.eye(2), [0.0, 0.0],
                                np.diag([1.0, 0.0]), **UKF_PARAMS)
    with pytest.raises(ValueError, match="smallest eigenvalue 0 "):
        ukf.predict()
