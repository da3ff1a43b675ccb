"""Kalman numerics with diffuse and with sharp priors: P0 and R from 1e-12 to 1e30 (issue 14).

For every pair of exponents the correction is compared with the exact posterior, computed in
rational arithmetic (``fractions.Fraction``) from the same floats: the posterior covariance
stays symmetric and positive semi-definite, and a scalar update never leaves a posterior
variance above ``min(prior, R)`` by more than rounding. filterpy, run on the same inputs, is
the peer: robotik's error is never larger than filterpy's.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
from filterpy.kalman import KalmanFilter as FilterpyKF

from robotik.estimation import kf_correct

EXPONENTS = range(-12, 31, 3)
EPS = np.finfo(float).eps


def exact_correction(x, P, z, H, R):
    """Mean and covariance of the posterior, exactly: P - P H^T S^-1 H P for one measurement."""
    n = len(x)
    Pf = [[Fraction(float(P[i, j])) for j in range(n)] for i in range(n)]
    Hf = [Fraction(float(h)) for h in H[0]]
    PHt = [sum(Pf[i][k] * Hf[k] for k in range(n)) for i in range(n)]
    S = sum(Hf[i] * PHt[i] for i in range(n)) + Fraction(float(R[0, 0]))
    y = Fraction(float(z[0])) - sum(Hf[i] * Fraction(float(x[i])) for i in range(n))
    mean = [Fraction(float(x[i])) + PHt[i] * y / S for i in range(n)]
    cov = [[Pf[i][j] - PHt[i] * PHt[j] / S for j in range(n)] for i in range(n)]
    return np.array([float(v) for v in mean]), np.array([[float(v) for v in r] for r in cov])


def filterpy_correction(x, P, z, H, R):
    f = FilterpyKF(dim_x=len(x), dim_z=1)
    f.x, f.P, f.H, f.R = x.copy(), P.copy(), H.copy(), R.copy()
    f.update(z)
    return f.x, f.P


@pytest.mark.parametrize("p_exp", EXPONENTS)
@pytest.mark.parametrize("r_exp", EXPONENTS)
def test_scalar_update_stays_within_rounding_of_the_exact_posterior(p_exp, r_exp):
    P, R = np.array([[10.0**p_exp]]), np.array([[10.0**r_exp]])
    x, z, H = np.array([1.0]), np.array([3.0]), np.array([[1.0]])
    c = kf_correct(x, P, z, H, R)
    mean, cov = exact_correction(x, P, z, H, R)
    got = c.P[0, 0]
    assert 0.0 <= got <= min(P[0, 0], R[0, 0]) * (1.0 + 4 * EPS)
    assert got == pytest.approx(cov[0, 0], rel=8 * EPS, abs=0.0)
    assert c.x[0] == pytest.approx(mean[0], rel=8 * EPS, abs=4 * EPS)
    _, fP = filterpy_correction(x, P, z, H, R)
    assert abs(got - cov[0, 0]) <= abs(fP[0, 0] - cov[0, 0]) + 8 * EPS * cov[0, 0]


@pytest.mark.parametrize("p_exp", EXPONENTS)
@pytest.mark.parametrize("r_exp", EXPONENTS)
def test_two_states_stay_symmetric_positive_semidefinite(p_exp, r_exp):
    # a diffuse (or sharp) position with a correlated, moderate velocity, position measured
    p = 10.0**p_exp
    P = np.array([[p, 0.5 * np.sqrt(p)], [0.5 * np.sqrt(p), 1.0]])
    R = np.array([[10.0**r_exp]])
    x, z, H = np.array([1.0, -2.0]), np.array([3.0]), np.array([[1.0, 0.0]])
    c = kf_correct(x, P, z, H, R)
    mean, cov = exact_correction(x, P, z, H, R)
    np.testing.assert_allclose(c.x, mean, rtol=1e-12, atol=1e-12 * np.sqrt(p))
    np.testing.assert_array_equal(c.P, c.P.T)
    assert np.linalg.eigvalsh(c.P).min() >= -8 * EPS * np.abs(c.P).max()
    assert c.P[0, 0] <= min(P[0, 0], R[0, 0]) * (1.0 + 4 * EPS)
    assert c.P[1, 1] <= P[1, 1] * (1.0 + 4 * EPS)
    scale = np.sqrt(np.outer(np.diag(cov), np.diag(cov)))
    err = np.abs(c.P - cov) / scale
    _, fP = filterpy_correction(x, P, z, H, R)
    filterpy_err = np.abs(fP - cov) / scale
    assert err.max() <= max(64 * EPS, filterpy_err.max()), (err, filterpy_err)
