"""Filter inputs that numpy reads as numbers although they are none, and measure_lag's bound.

Before this change ``correct(True)`` corrected with the measurement 1.0, ``correct(["1.5"])``
with 1.5, ``correct([1.0, None])`` left the second component out as if it were NaN, and
``predict([True])`` pushed the state by B * 1. ``measure_lag(..., max_lag=0)`` searched a
shift of one sample and could return dt.
"""

from __future__ import annotations

import numpy as np
import pytest
from filterpy.kalman import KalmanFilter as FilterpyKF

from robotik.estimation import (
    ExtendedKalmanFilter,
    KalmanFilter,
    UnscentedKalmanFilter,
    measure_lag,
)


def scalar_kf(**kw: object) -> KalmanFilter:
    return KalmanFilter([[1.0]], [[1.0]], [[0.0]], [[1.0]], x0=[0.0], P0=[[1.0]], **kw)


NOT_NUMBERS = [True, [True], np.array([False]), ["1.5"], np.array(["1.5"]), b"1", [None]]


@pytest.mark.parametrize("z", NOT_NUMBERS, ids=repr)
def test_kf_correct_refuses_non_numbers(z: object) -> None:
    kf = scalar_kf()
    with pytest.raises(ValueError, match="Expected z to be a numeric array"):
        kf.correct(z)  # type: ignore[arg-type]
    np.testing.assert_array_equal(kf.x, [0.0])  # nothing changed
    assert kf.history == [] or all(step.kind != "correct" for step in kf.history)


def test_kf_correct_refuses_none_entry_naming_it() -> None:
    kf = KalmanFilter(np.eye(2), np.eye(2), np.zeros((2, 2)), np.eye(2), x0=[0.0, 0.0],
                      P0=np.eye(2))
    with pytest.raises(ValueError, match="entry None"):
        kf.correct([1.0, None])  # type: ignore[list-item]
    # NaN is the documented way to leave a component out: only the first one corrects
    c = kf.correct([1.0, np.nan])
    np.testing.assert_allclose(c.x, [0.5, 0.0], rtol=0, atol=1e-15)


@pytest.mark.parametrize("z", [[[True], [False]], np.array([["1"], ["2"]])], ids=repr)
def test_batched_kf_correct_refuses_non_numbers(z: object) -> None:
    kf = KalmanFilter([[1.0]], [[1.0]], [[0.0]], [[1.0]], x0=[[0.0], [1.0]], P0=[[1.0]])
    with pytest.raises(ValueError, match="Expected z to be a numeric array"):
        kf.correct(z)  # type: ignore[arg-type]
    np.testing.assert_array_equal(kf.x, [[0.0], [1.0]])


@pytest.mark.parametrize("u", [True, [True], np.array([True]), ["2"]], ids=repr)
def test_kf_predict_refuses_non_number_input(u: object) -> None:
    kf = scalar_kf(B=[[1.0]])
    with pytest.raises(ValueError, match="Expected u to be a numeric array"):
        kf.predict(u)  # type: ignore[arg-type]
    np.testing.assert_array_equal(kf.x, [0.0])


def test_numbers_still_match_filterpy() -> None:
    """Integers, lists and scalars for m = 1 are still read as numbers, and the step is
    filterpy's (cross-check; passes before and after)."""
    kf = scalar_kf(B=[[0.5]])
    ref = FilterpyKF(dim_x=1, dim_z=1)
    ref.x, ref.P, ref.F, ref.H = np.zeros((1, 1)), np.eye(1), np.eye(1), np.eye(1)
    ref.Q, ref.R, ref.B = np.zeros((1, 1)), np.eye(1), np.array([[0.5]])
    for u, z in [([2], 3), (np.array([1]), [2]), ([1.5], np.array([4]))]:
        kf.predict(u)
        kf.correct(z)
        ref.predict(u=np.atleast_1d(np.asarray(u, dtype=float)))
        ref.update(np.atleast_1d(np.asarray(z, dtype=float)))
        np.testing.assert_allclose(kf.x, ref.x[:, 0], rtol=1e-14, atol=1e-15)
        np.testing.assert_allclose(kf.P, ref.P, rtol=1e-14, atol=1e-15)


def test_run_refuses_text_measurements() -> None:
    with pytest.raises(ValueError, match="Expected zs to be a numeric array"):
        scalar_kf().run([[1.0], ["2.0"]])
    with pytest.raises(ValueError, match="Expected zs to be a numeric array"):
        scalar_kf().run(np.array([[True], [False]]))


def test_ekf_and_ukf_correct_refuse_bools() -> None:
    common = dict(f=lambda x, u: x, h=lambda x: x[..., :1], Q=np.eye(2) * 1e-3, R=[[0.1]],
                  x0=[0.0, 0.0], P0=np.eye(2))
    filters = [ExtendedKalmanFilter(**common),  # type: ignore[arg-type]
               UnscentedKalmanFilter(**common, alpha=1.0, beta=2.0, kappa=1.0)]  # type: ignore[arg-type]
    for flt in filters:
        with pytest.raises(ValueError, match="Expected z to be a numeric array"):
            flt.correct([True])
        np.testing.assert_array_equal(flt.x, [0.0, 0.0])
        assert np.isfinite(flt.correct([0.5]).x).all()


def test_measure_lag_never_exceeds_max_lag() -> None:
    t = np.arange(0.0, 20.0, 0.01)
    ref, late = np.sin(t), np.sin(t - 0.3)
    assert measure_lag(ref, late, 0.01, max_lag=0) == 0.0  # was 0.01: one sample searched
    assert measure_lag(ref, late, 0.01, max_lag=0.006) == 0.0  # (rounded up to 0.01 before)
    assert measure_lag(ref, late, 0.01, max_lag=0.1) <= 0.1
    # 0.3 / 0.01 is 29.999999999999996 in floats: the shift of 30 samples is still searched
    assert measure_lag(ref, late, 0.01, max_lag=0.3) == pytest.approx(0.3, abs=1e-12)
    assert measure_lag(ref, late, 0.01) == pytest.approx(0.3, abs=1e-5)
    assert measure_lag(ref[:2], late[:2], 0.01) == 0.0  # two samples: only the zero shift
