"""An innovation covariance S singular to rounding is refused for every measurement size.

With R = 0 and more measurement components than states, S = H P H^T has rank n < m in exact
arithmetic; computed, its last pivot is rounding noise, and a gain solved from it is made of
rounding errors (one filter and a batch of the same filter gave different gains). The m = 2
case was refused already; these pin m = 3, 4 (the stack's L D L^T), m >= 5 and one filter's
LU and Cholesky solves.
"""

from __future__ import annotations

import numpy as np
import pytest

from robotik.errors import SingularityError
from robotik.estimation import KalmanFilter, UnscentedKalmanFilter, kf_correct
from robotik.estimation._linalg import solve_right_spd, solve_spd

P = np.array([[2.0, 0.3], [0.3, 1.0]])


def _rank_two(m: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    H = np.random.default_rng(seed).normal(size=(m, 2))
    return H, H @ P @ H.T  # S of rank 2, computed with rounding


@pytest.mark.parametrize("m", [3, 4, 5, 8])
@pytest.mark.parametrize("seed", [0, 2, 4])
def test_gain_of_rank_deficient_S_is_refused_single_and_batch(m: int, seed: int) -> None:
    H, S = _rank_two(m, seed)
    B = P @ H.T
    with pytest.raises(SingularityError, match="innovation covariance"):
        solve_right_spd(B, S)
    with pytest.raises(SingularityError, match="innovation covariance"):
        solve_right_spd(np.stack([B, B]), np.stack([S, S]))


@pytest.mark.parametrize("m", [3, 5])
def test_kf_correct_with_R_zero_and_redundant_measurements(m: int) -> None:
    H, _ = _rank_two(m, 0)
    z = H @ np.array([1.0, 2.0])
    with pytest.raises(SingularityError):
        kf_correct(np.zeros(2), P, z, H, np.zeros((m, m)))
    with pytest.raises(SingularityError):
        kf_correct(np.zeros((3, 2)), np.stack([P] * 3), np.stack([z] * 3), H, np.zeros((m, m)))
    kf = KalmanFilter(np.eye(2), H, np.zeros((2, 2)), np.zeros((m, m)), np.zeros(2), P)
    with pytest.raises(SingularityError):
        kf.correct(z)


def test_spd_solve_of_a_rounding_singular_matrix_is_refused() -> None:
    # (the UKF's gain and the smoother's gain go through this solve)
    _, S = _rank_two(4, 0)
    with pytest.raises(SingularityError):
        solve_spd(S, np.eye(4))
    with pytest.raises(SingularityError):
        solve_spd(np.stack([S, S]), np.stack([np.eye(4)] * 2))
    _, S6 = _rank_two(6, 0)
    with pytest.raises(SingularityError):
        solve_spd(np.stack([S6, S6]), np.stack([np.eye(6)] * 2))


def test_ukf_with_redundant_exact_measurements_is_refused() -> None:
    H, _ = _rank_two(3, 0)
    ukf = UnscentedKalmanFilter(lambda x, u: x, lambda x: x @ H.T, np.zeros((2, 2)),
                                np.zeros((3, 3)), np.zeros(2), P, alpha=1.0, beta=2.0,
                                kappa=0.0)
    with pytest.raises(SingularityError):
        ukf.correct(H @ np.array([1.0, 2.0]))


@pytest.mark.parametrize("m", [3, 4, 5, 8])
def test_well_conditioned_S_single_and_batch_agree(m: int) -> None:
    rng = np.random.default_rng(m)
    A = rng.normal(size=(m, m))
    S = A @ A.T + m * np.eye(m)  # cond of order 10
    B = rng.normal(size=(2, m))
    K = solve_right_spd(B, S)
    np.testing.assert_allclose(K @ S, B, rtol=0, atol=1e-12)
    np.testing.assert_allclose(solve_right_spd(np.stack([B, B]), np.stack([S, S]))[1], K,
                               rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(solve_spd(S, B.T), K.T, rtol=1e-12, atol=1e-14)


def test_ill_conditioned_but_regular_S_is_solved() -> None:
    # cond(S) = 1e10: still about six correct digits, not refused
    Q, _ = np.linalg.qr(np.random.default_rng(7).normal(size=(4, 4)))
    S = Q @ np.diag([1.0, 1e-3, 1e-6, 1e-10]) @ Q.T
    B = np.random.default_rng(8).normal(size=(3, 4))
    exact = B @ Q @ np.diag([1.0, 1e3, 1e6, 1e10]) @ Q.T
    for K in (solve_right_spd(B, S), solve_right_spd(np.stack([B]), np.stack([S]))[0],
              solve_spd(S, B.T).T):
        assert np.linalg.norm(K - exact) <= 1e-5 * np.linalg.norm(exact)
