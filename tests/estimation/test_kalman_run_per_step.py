"""KalmanFilter.run with models for each step (As, Qs, Bs, Hs, Rs) and rts_smoother(As=),
against filterpy's batch_filter and rts_smoother with the same per-step lists."""

from __future__ import annotations

import numpy as np
import pytest
from filterpy.kalman import KalmanFilter as FilterpyKF
from filterpy.kalman import rts_smoother as f_rts

from robotik.estimation import KalmanFilter, rts_smoother, white_noise_acceleration

T, N, M, P_IN = 25, 3, 2, 1


def _models(rng):
    """A model for each of T steps: a varying dt in A and Q, a varying sensor."""
    dt = rng.uniform(0.02, 0.3, T)
    As = np.array([[[1.0, d, 0.5 * d * d], [0.0, 1.0, d], [0.0, 0.0, 1.0]] for d in dt])
    Qs = np.array([white_noise_acceleration(d, 0.7, 3) + 1e-6 * np.eye(N) for d in dt])
    Bs = np.array([[[0.5 * d * d], [d], [0.0]] for d in dt])
    Hs = np.array([[[1.0, 0.0, 0.0], [0.0, rng.uniform(0.5, 1.5), 0.0]] for _ in dt])
    Rs = np.array([np.diag(rng.uniform(0.01, 0.2, M)) for _ in dt])
    us = rng.normal(size=(T, P_IN))
    zs = rng.normal(size=(T, M))
    return As, Qs, Bs, Hs, Rs, us, zs


def _filters(x0, P0):
    ours = KalmanFilter(A=np.eye(N), H=np.eye(M, N), Q=np.eye(N), R=np.eye(M), x0=x0, P0=P0,
                        B=np.zeros((N, P_IN)))
    theirs = FilterpyKF(dim_x=N, dim_z=M, dim_u=P_IN)
    theirs.x, theirs.P = x0.copy(), P0.copy()
    return ours, theirs


def test_run_with_models_for_each_step_equals_filterpy_batch_filter(rng) -> None:
    As, Qs, Bs, Hs, Rs, us, zs = _models(rng)
    zs[7] = np.nan  # a dropped sample: skipped on both sides (filterpy: None)
    x0, P0 = np.array([0.1, -0.2, 0.3]), np.diag([0.5, 0.4, 0.3])
    ours, theirs = _filters(x0, P0)
    run = ours.run(zs, us, As=As, Qs=Qs, Bs=Bs, Hs=Hs, Rs=Rs)
    f_zs = [None if np.isnan(z).all() else z for z in zs]
    mu, cov, mu_p, cov_p = theirs.batch_filter(f_zs, Fs=list(As), Qs=list(Qs), Hs=list(Hs),
                                               Rs=list(Rs), Bs=list(Bs), us=list(us))
    np.testing.assert_allclose(run.x, mu, rtol=0, atol=1e-12)
    np.testing.assert_allclose(run.P, cov, rtol=0, atol=1e-12)
    np.testing.assert_allclose(run.x_prior, mu_p, rtol=0, atol=1e-12)
    np.testing.assert_allclose(run.P_prior, cov_p, rtol=0, atol=1e-12)
    assert run.skipped.tolist() == [k == 7 for k in range(T)]
    # the per-step models drove the filter: the filter's own ones would give another result
    plain = _filters(x0, P0)[0].run(zs, us)
    assert np.abs(plain.x - run.x).max() > 0.1
    np.testing.assert_array_equal(ours.A, np.eye(N))  # its own model is unchanged
    np.testing.assert_array_equal(ours.x, run.x[-1])


def test_run_with_models_equals_the_steps_one_by_one(rng) -> None:
    As, Qs, _, Hs, _, _, zs = _models(rng)
    x0, P0 = np.zeros(N), np.eye(N)
    one = KalmanFilter(A=np.eye(N), H=np.eye(M, N), Q=np.eye(N), R=0.1 * np.eye(M), x0=x0,
                       P0=P0)
    run = one.run(zs, As=As, Qs=Qs, Hs=Hs)
    other = KalmanFilter(A=np.eye(N), H=np.eye(M, N), Q=np.eye(N), R=0.1 * np.eye(M), x0=x0,
                         P0=P0)
    for k in range(T):
        other.predict(A=As[k], Q=Qs[k])
        c = other.correct(zs[k], H=Hs[k])
        np.testing.assert_array_equal(run.x[k], c.x)
        np.testing.assert_array_equal(run.K[k], c.K)
    assert [s.kind for s in one.history] == [s.kind for s in other.history]


def test_smoother_with_the_run_s_models_equals_filterpy(rng) -> None:
    As, Qs, _, Hs, Rs, _, zs = _models(rng)  # no inputs: filterpy's smoother assumes B u = 0
    x0, P0 = np.array([0.1, -0.2, 0.3]), np.diag([0.5, 0.4, 0.3])
    ours, theirs = _filters(x0, P0)
    run = ours.run(zs, As=As, Qs=Qs, Hs=Hs, Rs=Rs)
    mu, cov, _, _ = theirs.batch_filter(list(zs), Fs=list(As), Qs=list(Qs), Hs=list(Hs),
                                        Rs=list(Rs))
    # filterpy's method uses Fs[k + 1] between steps k and k + 1, as batch_filter applied it
    xs, Ps, Ks, _ = theirs.rts_smoother(mu, cov, list(As), list(Qs))
    smooth = rts_smoother(run, As=As)
    np.testing.assert_allclose(smooth.x, xs, rtol=0, atol=1e-11)
    np.testing.assert_allclose(smooth.P, Ps, rtol=0, atol=1e-11)
    np.testing.assert_allclose(smooth.G[:-1], Ks[:-1], rtol=0, atol=1e-10)
    # its module-level rts_smoother(Xs, Ps, Fs, Qs) uses Fs[k] there: with batch_filter's
    # lists that is one step off (a wrong smoothing), with the lists shifted by one it agrees
    off, *_ = f_rts(mu, cov, list(As), list(Qs))
    assert np.abs(off - smooth.x).max() > 0.05
    shifted, *_ = f_rts(mu, cov, [*As[1:], As[-1]], [*Qs[1:], Qs[-1]])
    np.testing.assert_allclose(shifted, smooth.x, rtol=0, atol=1e-11)
    # one A for every step is the same as A itself
    same = KalmanFilter(A=As[3], H=np.eye(M, N), Q=Qs[3], R=0.1 * np.eye(M), x0=x0, P0=P0)
    r = same.run(zs)
    np.testing.assert_array_equal(rts_smoother(r, As=np.repeat(As[3][None], T, 0)).x,
                                  rts_smoother(r, As[3]).x)


def test_per_step_models_are_checked_before_the_first_step(rng) -> None:
    As, Qs, Bs, _, Rs, _, zs = _models(rng)
    kf = KalmanFilter(A=np.eye(N), H=np.eye(M, N), Q=np.eye(N), R=np.eye(M), x0=np.zeros(N),
                      P0=np.eye(N))
    bad_Q = Qs.copy()
    bad_Q[5, 0, 0] = -1.0
    bad_R = Rs.copy()
    bad_R[3, 0, 1] = 0.5  # not symmetric
    nan_A = As.copy()
    nan_A[9, 0, 1] = np.nan
    cases = [
        (dict(As=As[:-1]), r"Expected As with 25 steps like zs, got shape \(24, 3, 3\)"),
        (dict(As=As[0]), r"Expected As with one A per step, shape \(T, \.\.\., 3, 3\), got "
                         r"shape \(3, 3\)"),
        (dict(As=np.zeros((T, 2, 2))), r"As"),
        (dict(As=nan_A), r"As"),
        (dict(Qs=bad_Q), r"Qs"),
        (dict(Rs=bad_R), r"Rs"),
        (dict(Hs=np.zeros((T, 1, N))), r"Hs"),
        (dict(Bs=Bs), r"Expected us with Bs"),
        (dict(As=np.zeros((T, 4, N, N))), r"As\[k\] with shape \(3, 3\) \(the filter's batch"),
    ]
    for kwargs, message in cases:
        with pytest.raises(ValueError, match=message):
            kf.run(zs, **kwargs)
        # nothing happened to the filter
        assert kf.history == [] and np.array_equal(kf.x, np.zeros(N)), kwargs


def test_smoother_takes_exactly_one_of_a_and_as(rng) -> None:
    As, Qs, _, _, _, _, zs = _models(rng)
    kf = KalmanFilter(A=np.eye(N), H=np.eye(M, N), Q=np.eye(N), R=np.eye(M), x0=np.zeros(N),
                      P0=np.eye(N))
    run = kf.run(zs, As=As, Qs=Qs)
    with pytest.raises(ValueError, match=r"exactly one of A .* and As .*, got neither"):
        rts_smoother(run)
    with pytest.raises(ValueError, match="got both"):
        rts_smoother(run, As[0], As=As)
    with pytest.raises(ValueError, match=r"Expected As with one A per step of the run, shape "
                                         r"\(25, \.\.\., 3, 3\), got shape \(24, 3, 3\)"):
        rts_smoother(run, As=As[1:])
