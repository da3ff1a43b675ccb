"""Third review of robotik.estimation: silent wrong answers at the edges."""

from __future__ import annotations

import numpy as np
import pytest
from filterpy.kalman import MerweScaledSigmaPoints

from robotik.estimation import bearing_mean, merwe_sigma_points, nees, nis
from robotik.estimation._ukf import merwe_weights


def test_nees_and_nis_refuse_a_covariance_semidefinite_only_by_rounding() -> None:
    # check_covariance lets an eigenvalue of -1e-11 pass as semi-definite to rounding; the
    # solve of P then gave NEES = 0^2 + 1^2 / (-1e-11) = -1e11 (and NIS -2e10), silently
    with pytest.raises(ValueError, match=r"Expected P positive definite, got a singular or "
                                         r"indefinite matrix \(smallest eigenvalue -1e-11\)"):
        nees([0.0, 1.0], [0.0, 0.0], np.diag([1.0, -1e-11]))
    with pytest.raises(ValueError, match="Expected P positive definite, got a singular"):
        nees([0.0, 1.0], [0.0, 0.0], np.diag([1.0, 0.0]))  # (refused before too)
    with pytest.raises(ValueError, match="Expected S positive definite, got a singular"):
        nis([1.0, 1.0], np.diag([1.0, -5e-11]))


def test_nees_and_nis_values_are_unchanged(rng) -> None:
    # e^T P^-1 e by an independent computation, for a batch of errors with one P and a
    # stack of P; NaN innovations still give NaN
    A = rng.normal(size=(3, 3))
    P = A @ A.T + 0.1 * np.eye(3)
    e = rng.normal(size=(5, 3))
    expected = np.einsum("ki,ij,kj->k", e, np.linalg.inv(P), e)
    np.testing.assert_allclose(nees(e, np.zeros(3), P), expected, rtol=1e-10)
    Ps = np.stack([P * (k + 1) for k in range(5)])
    np.testing.assert_allclose(nees(e, np.zeros((5, 3)), Ps),
                               expected / np.arange(1, 6), rtol=1e-10)
    np.testing.assert_allclose(nis(e[0], Ps), expected[0] / np.arange(1, 6), rtol=1e-10)
    y = e.copy()
    y[1, 0] = np.nan
    out = nis(y, P)
    assert np.isnan(out[1])
    np.testing.assert_allclose(out[[0, 2, 3, 4]], expected[[0, 2, 3, 4]], rtol=1e-10)
    # a badly conditioned but positive definite P is still solved (NEES = 1 / 2.2e-16)
    eps = np.finfo(float).eps
    assert nees([0.0, 1.0], [0.0, 0.0], [[1.0, 1.0], [1.0, 1.0 + eps]]) == pytest.approx(
        1.0 / eps, rel=1e-12)


def test_bearing_mean_refuses_weights_not_summing_to_one() -> None:
    pts = [[1.0, 0.1], [3.0, 0.3]]
    # old: weights (1, 1) gave the range 3 (relative to the first point: 1 + 2), neither the
    # weighted sum 4 nor the mean 2
    with pytest.raises(ValueError, match=r"Expected weights summing to 1, got a sum of 2\.0"):
        bearing_mean(pts, [1.0, 1.0])
    np.testing.assert_allclose(bearing_mean(pts, [0.5, 0.5]), [2.0, 0.2], atol=1e-15)
    # Merwe's weights for alpha = 1e-3 and n = 50 (central weight -1e6, sum 1 - 3e-10) pass
    Wm, _ = merwe_weights(50, 1e-3, 2.0, 0.0)
    X = np.tile([2.0, np.pi - 0.01], (101, 1))
    np.testing.assert_allclose(bearing_mean(X, Wm), [2.0, np.pi - 0.01], atol=1e-9)


def test_merwe_sigma_points_of_a_stack_of_covariances_around_one_mean(rng) -> None:
    # old: numpy's "all the input arrays must have same number of dimensions"
    A = rng.normal(size=(3, 2, 2))
    P = A @ A.swapaxes(-1, -2) + 0.1 * np.eye(2)
    x = np.array([1.0, -2.0])
    sp = merwe_sigma_points(x, P, alpha=0.5, beta=2.0, kappa=1.0)
    ref = MerweScaledSigmaPoints(2, 0.5, 2.0, 1.0)
    assert sp.points.shape == (3, 5, 2)
    for k in range(3):
        np.testing.assert_allclose(sp.points[k], ref.sigma_points(x, P[k]), atol=1e-12)
    with pytest.raises(ValueError, match=r"Expected x and P with broadcastable batch shapes, "
                                         r"got shapes \(4, 2\) and \(3, 2, 2\)"):
        merwe_sigma_points(np.zeros((4, 2)), P, alpha=0.5, beta=2.0, kappa=1.0)
