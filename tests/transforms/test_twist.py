"""Twists: the SE(3) logarithm and exponential and the adjoint, checked against Pinocchio,
scipy's rotation vectors and mpmath, at angle 0, near and exactly at pi, single and batched."""

from __future__ import annotations

import math
import re

import mpmath as mp
import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import robotik.rotations as rot
import robotik.transforms as tf
from robotik._columns import ARRAY, FLOAT
from robotik.transforms._twist import _v_coefficients, _v_inverse_coefficient

SHAPES = [(), (1,), (3, 1, 2)]
#: rotation angles sampled on purpose: 0, tiny, Pinocchio's Taylor switch (~3.5e-4), the
#: series switch (1), near pi, pi itself
ANGLES = [0.0, 1e-300, 1e-12, 1e-8, 1e-4, 3.5e-4, 0.1, 0.999, 1.0, 1.001, 2.0, 3.0, 3.13,
          math.pi - 1e-3, math.pi - 1e-7, math.pi - 1e-12, math.pi]


def twists(rng: np.random.Generator, angles: np.ndarray, scale: float = 2.0) -> np.ndarray:
    """Twists [v; w] with |w| = angles (any shape) and v uniform in [-scale, scale]."""
    angles = np.asarray(angles, dtype=float)
    k = rng.normal(size=(*angles.shape, 3))
    k /= np.linalg.norm(k, axis=-1, keepdims=True)
    return np.concatenate([rng.uniform(-scale, scale, (*angles.shape, 3)),
                           angles[..., None] * k], axis=-1)


def mp_exp(xi: np.ndarray) -> np.ndarray:
    """exp of the 4x4 twist matrix in 40 digits, rounded to float64 (the reference)."""
    with mp.workdps(40):
        v, w = [mp.mpf(float(x)) for x in xi[:3]], [mp.mpf(float(x)) for x in xi[3:]]
        X = mp.matrix(4, 4)
        X[0, 1], X[0, 2], X[1, 2] = -w[2], w[1], -w[0]
        X[1, 0], X[2, 0], X[2, 1] = w[2], -w[1], w[0]
        for i in range(3):
            X[i, 3] = v[i]
        return np.array(mp.expm(X).tolist(), dtype=float)


def test_the_names_are_public_and_all_stays_sorted() -> None:
    for name in ("adjoint", "transform_from_twist", "twist_from_transform"):
        assert name in tf.__all__ and callable(getattr(tf, name))
    assert tf.__all__ == sorted(tf.__all__)


# --- the coefficient functions of V and V^-1 against mpmath ------------------------------

def mp_coefficients(t: float) -> tuple[float, float, float]:
    with mp.workdps(50):
        x = mp.mpf(t)
        b = (1 - mp.cos(x)) / x**2
        c = (x - mp.sin(x)) / x**3
        d = (1 - x * mp.sin(x) / (2 * (1 - mp.cos(x)))) / x**2
        return float(b), float(c), float(d)


@pytest.mark.parametrize("t", [1e-8, 1e-4, 0.1, 0.5, 1.0 - 1e-12, 1.0, 1.0 + 1e-12,
                               1.3, 2.0, 3.0, math.pi - 1e-6, math.pi])
def test_coefficients_are_accurate_to_a_few_ulps(t: float) -> None:
    # (t - sin t) / t^3 and (1 - t sin t / (2 (1 - cos t))) / t^2 cancel towards t = 0: the
    # closed forms alone are off by 2e-14 (C) and 1e-13 (D) at t = 0.1, 3e-8 and 8e-8 at
    # t = 1e-4, and give 0 at 1e-8 (100 %); the series below t = 1 keep a few ulps
    ref = mp_coefficients(t)
    for ops, tt in ((FLOAT, t), (ARRAY, np.array([t]))):
        b, c = _v_coefficients(ops, tt, tt * tt)
        d = _v_inverse_coefficient(ops, tt, tt * tt)
        for name, got, want in zip("BCD", (b, c, d), ref, strict=True):
            rel = abs(float(np.asarray(got).ravel()[0]) - want) / want
            assert rel <= 2e-15, (name, t, rel)


def test_coefficients_at_zero_and_at_pi() -> None:
    # D(pi) = (1 - pi * 0 / 4) / pi^2 = 1 / pi^2: V^-1 is regular up to and at pi
    d = _v_inverse_coefficient(FLOAT, math.pi, math.pi**2)
    assert d == pytest.approx(1.0 / math.pi**2, rel=1e-15)
    for t in (0.0, 1e-300):  # the limits at 0 (mpmath would need 600 digits at 1e-300)
        b, c = _v_coefficients(FLOAT, t, t * t)
        assert (b, c, _v_inverse_coefficient(FLOAT, t, t * t)) == (0.5, 1 / 6, 1 / 12)


# --- the exponential ------------------------------------------------------------------

@pytest.mark.parametrize("angle", ANGLES)
def test_exponential_matches_mpmath_and_pinocchio(angle: float, rng) -> None:
    for xi in twists(rng, np.full(4, angle)):
        T = tf.transform_from_twist(xi)
        np.testing.assert_allclose(T, mp_exp(xi), rtol=0.0, atol=2e-15)
        # Pinocchio's exp6 is off by up to 4e-13 near |w| = 3.5e-4 (its Taylor switch;
        # mpmath agrees with robotik there)
        np.testing.assert_allclose(T, pin.exp6(xi).homogeneous, rtol=0.0, atol=1e-12)
        tf.check_transform(T, atol=1e-14)


def test_exponential_rotation_part_matches_scipy(rng) -> None:
    # (scipy's RigidTransform, which has the whole exponential, is newer than the declared
    # scipy floor 1.15; the translation part is checked against Pinocchio and mpmath above)
    xi = twists(rng, rng.uniform(0.0, 3.0, 20))
    ref = Rotation.from_rotvec(xi[:, 3:]).as_matrix()
    np.testing.assert_allclose(tf.transform_from_twist(xi)[:, :3, :3], ref, atol=1e-14)


def test_exponential_of_special_twists() -> None:
    np.testing.assert_array_equal(tf.transform_from_twist(np.zeros(6)), np.eye(4))
    # a pure translation: V = I exactly
    np.testing.assert_array_equal(tf.transform_from_twist([1.0, -2.0, 3.0, 0, 0, 0]),
                                  tf.transform_from(np.eye(3), [1.0, -2.0, 3.0]))
    # a pure rotation: the rotation-vector exponential, bit for bit
    w = np.array([0.3, -0.2, 0.5])
    T = tf.transform_from_twist(np.r_[0.0, 0.0, 0.0, w])
    np.testing.assert_array_equal(T[:3, :3], rot.matrix_from_rotation_vector(w))
    np.testing.assert_array_equal(T[:3, 3], 0.0)
    # a screw about z: rotation by the angle, translation along the axis by v_z
    T = tf.transform_from_twist([0.0, 0.0, 0.25, 0.0, 0.0, 2.0])
    np.testing.assert_allclose(T, tf.trans_z(0.25) @ tf.rot_z(2.0), atol=1e-15)
    # angles beyond pi and 2 pi are accepted (the exponential is periodic in them)
    np.testing.assert_allclose(tf.transform_from_twist([0, 0, 0, 0, 0, 2 * np.pi]), np.eye(4),
                               atol=1e-15)


# --- the logarithm --------------------------------------------------------------------

@pytest.mark.parametrize("angle", ANGLES[:-1])
def test_logarithm_inverts_the_exponential_and_matches_pinocchio(angle: float, rng) -> None:
    for xi in twists(rng, np.full(4, angle)):
        T = mp_exp(xi)  # the reference pose, independent of robotik's exponential
        got = tf.twist_from_transform(T, atol=1e-15)
        np.testing.assert_allclose(got, xi, rtol=0.0, atol=5e-15)
        # Pinocchio's log6 loses up to 1e-11 near pi (3.13: mpmath agrees with robotik)
        np.testing.assert_allclose(got, pin.log6(T).vector, rtol=0.0,
                                   atol=1e-10 if angle > 2.5 else 1e-13)


def test_logarithm_rotation_part_matches_scipy(rng) -> None:
    T = tf.transform_from_twist(twists(rng, rng.uniform(0.0, 3.0, 20)))
    ref = Rotation.from_matrix(T[:, :3, :3]).as_rotvec()
    np.testing.assert_allclose(tf.twist_from_transform(T)[:, 3:], ref, atol=1e-13)


AXES_AT_PI = [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [0, -1, 1], [1, -2, 3],
              [-0.3, 0.1, 0.9]]


@pytest.mark.parametrize("axis", AXES_AT_PI)
@pytest.mark.parametrize("batch", [False, True])
def test_logarithm_exactly_at_pi_round_trips(axis: list[float], batch: bool, rng) -> None:
    k = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    T = tf.transform_from(rot.matrix_from_axis_angle(k, np.pi), rng.uniform(-2, 2, 3))
    xi = tf.twist_from_transform(T[None] if batch else T).reshape(6)
    w = xi[3:]
    assert np.linalg.norm(w) == pytest.approx(np.pi, rel=1e-15)
    # axis sign as axis_angle_from_matrix: w and -w are the same rotation at pi
    np.testing.assert_allclose(w, np.pi * rot.axis_angle_from_matrix(T[:3, :3])[0], atol=1e-15)
    np.testing.assert_allclose(tf.transform_from_twist(xi), T, rtol=0.0, atol=1e-14)
    np.testing.assert_allclose(pin.exp6(xi).homogeneous, T, rtol=0.0, atol=1e-14)
    # Pinocchio may pick the other sign; then only its own v belongs to its w
    ref = pin.log6(T).vector
    np.testing.assert_allclose(np.abs(ref[3:]), np.abs(w), atol=1e-7)
    if np.allclose(ref[3:], w, atol=1e-7):
        np.testing.assert_allclose(xi[:3], ref[:3], atol=1e-6)


def test_logarithm_of_exact_half_turns() -> None:
    # entries exactly 0 and -1 (rot_x(pi) has 1.2e-16 off the diagonal; these have none)
    for diag, w in (([1.0, -1.0, -1.0], [np.pi, 0, 0]), ([-1.0, 1.0, -1.0], [0, np.pi, 0]),
                    ([-1.0, -1.0, 1.0], [0, 0, np.pi])):
        T = tf.transform_from(np.diag(diag), [0.5, -1.0, 2.0])
        xi = tf.twist_from_transform(T)
        np.testing.assert_array_equal(xi[3:], w)
        np.testing.assert_allclose(tf.transform_from_twist(xi), T, rtol=0.0, atol=1e-15)
    # R = 2 k k^T - I: symmetric to the last bit, so its skew part, which signs the axis
    # below pi, is exactly 0; the first nonzero entry of the axis is made positive
    for k in ([0.6, 0.8, 0.0], [0.0, -0.6, 0.8], [-2 / 3, 1 / 3, 2 / 3]):
        k = np.array(k)
        R = 2.0 * np.outer(k, k) - np.eye(3)
        assert np.array_equal(R, R.T)
        T = tf.transform_from(R, [1.0, 2.0, -0.5])
        for xi in (tf.twist_from_transform(T), tf.twist_from_transform(T[None])[0]):
            sign = 1.0 if k[k != 0][0] > 0 else -1.0
            np.testing.assert_allclose(xi[3:], sign * np.pi * k, rtol=0.0, atol=1e-15)
            np.testing.assert_allclose(tf.transform_from_twist(xi), T, rtol=0.0, atol=1e-15)
            np.testing.assert_allclose(pin.exp6(xi).homogeneous, T, rtol=0.0, atol=1e-15)


@pytest.mark.parametrize("gap", [1e-3, 1e-7, 1e-10, 1e-13, 4e-16])
def test_logarithm_just_below_pi_keeps_the_sign_of_the_axis(gap: float, rng) -> None:
    xi = twists(rng, np.full(50, np.pi - gap))
    T = tf.transform_from_twist(xi)
    np.testing.assert_allclose(tf.twist_from_transform(T), xi, rtol=0.0, atol=5e-15)


def test_logarithm_of_the_identity_and_of_translations() -> None:
    np.testing.assert_array_equal(tf.twist_from_transform(np.eye(4)), np.zeros(6))
    np.testing.assert_array_equal(tf.twist_from_transform(tf.trans_y(0.7)),
                                  [0.0, 0.7, 0.0, 0.0, 0.0, 0.0])
    np.testing.assert_array_equal(tf.twist_from_transform(np.eye(4, dtype=int)), np.zeros(6))
    np.testing.assert_array_equal(tf.twist_from_transform(np.eye(4).tolist()), np.zeros(6))


# --- hypothesis: the round trips --------------------------------------------------------

finite = st.floats(-10.0, 10.0, allow_nan=False)


@given(st.lists(finite, min_size=3, max_size=3), st.lists(finite, min_size=3, max_size=3),
       st.floats(0.0, math.pi))
def test_exp_of_log_is_the_pose(axis: list[float], p: list[float], angle: float) -> None:
    k = np.asarray(axis)
    if np.linalg.norm(k) < 1e-3:
        k = np.array([0.0, 0.0, 1.0])
    T = tf.transform_from(rot.matrix_from_axis_angle(k, angle), p)
    for T_ in (T, T[None]):
        back = tf.transform_from_twist(tf.twist_from_transform(T_))
        np.testing.assert_allclose(back, T_, rtol=0.0, atol=1e-13)


@given(st.lists(finite, min_size=3, max_size=3), st.lists(finite, min_size=3, max_size=3),
       st.floats(0.0, math.pi - 1e-9))
def test_log_of_exp_is_the_twist_below_pi(v: list[float], axis: list[float],
                                          angle: float) -> None:
    k = np.asarray(axis)
    if np.linalg.norm(k) < 1e-3:
        k = np.array([1.0, 0.0, 0.0])
    xi = np.r_[v, angle * k / np.linalg.norm(k)]
    for xi_ in (xi, xi[None]):
        back = tf.twist_from_transform(tf.transform_from_twist(xi_))
        np.testing.assert_allclose(back, xi_, rtol=0.0, atol=2e-13)


# --- the adjoint ----------------------------------------------------------------------

def test_adjoint_matches_pinocchio_action(rng) -> None:
    T = tf.transform_from_twist(twists(rng, rng.uniform(0, np.pi, 20)))
    for T_ in T:
        np.testing.assert_allclose(tf.adjoint(T_), pin.SE3(T_).action, rtol=0.0, atol=1e-15)
        xi_b = rng.normal(size=6)
        np.testing.assert_allclose(tf.adjoint(T_) @ xi_b,
                                   pin.SE3(T_).act(pin.Motion(xi_b)).vector, atol=1e-14)
    np.testing.assert_array_equal(tf.adjoint(np.eye(4)), np.eye(6))


def test_adjoint_laws(rng) -> None:
    T1, T2 = tf.transform_from_twist(twists(rng, np.array([2.0, 3.1])))
    xi = twists(rng, np.array([0.7]))[0]
    np.testing.assert_allclose(tf.adjoint(T1 @ T2), tf.adjoint(T1) @ tf.adjoint(T2),
                               atol=1e-14)
    np.testing.assert_allclose(tf.adjoint(tf.invert_transform(T1)),
                               np.linalg.inv(tf.adjoint(T1)), atol=1e-13)
    # a twist conjugated by T: exp(Ad_T xi) = T exp(xi) T^-1
    np.testing.assert_allclose(tf.transform_from_twist(tf.adjoint(T1) @ xi),
                               T1 @ tf.transform_from_twist(xi) @ tf.invert_transform(T1),
                               atol=1e-13)


def test_adjoint_maps_a_turn_about_b_to_a_turn_about_a_point_of_a() -> None:
    T_a_b = tf.trans_x(1.0) @ tf.rot_z(np.pi / 2)
    xi_a = tf.adjoint(T_a_b) @ np.array([0.0, 0.0, 0.0, 0.0, 0.0, 1.0])
    # turning about z through (1, 0, 0): the point at a's origin moves with w x (0 - c)
    np.testing.assert_allclose(xi_a, [0.0, -1.0, 0.0, 0.0, 0.0, 1.0], atol=1e-15)


# --- batches ----------------------------------------------------------------------------

@pytest.mark.parametrize("shape", SHAPES)
def test_batch_equals_single_calls(shape: tuple[int, ...], rng) -> None:
    angles = rng.choice(np.array(ANGLES), size=shape)
    xi = twists(rng, angles)
    T = tf.transform_from_twist(xi)
    logs = tf.twist_from_transform(T)
    ads = tf.adjoint(T)
    assert T.shape == (*shape, 4, 4) and logs.shape == (*shape, 6)
    assert ads.shape == (*shape, 6, 6)
    for idx in np.ndindex(*shape):
        # the FLOAT and ARRAY kernels differ by math.sin vs np.sin (an ulp or two)
        np.testing.assert_allclose(T[idx], tf.transform_from_twist(xi[idx]), rtol=1e-15,
                                   atol=1e-15)
        np.testing.assert_allclose(logs[idx], tf.twist_from_transform(T[idx]), rtol=1e-15,
                                   atol=1e-15)
        np.testing.assert_array_equal(ads[idx], tf.adjoint(T[idx]))


def test_large_batch_spans_chunks_and_empty_batches(rng) -> None:
    xi = twists(rng, rng.uniform(0.0, np.pi, 20_000))
    T = tf.transform_from_twist(xi)
    np.testing.assert_allclose(T[-3], tf.transform_from_twist(xi[-3]), rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(tf.twist_from_transform(T), xi, rtol=0.0, atol=1e-13)
    assert tf.transform_from_twist(np.zeros((0, 6))).shape == (0, 4, 4)
    assert tf.twist_from_transform(np.zeros((2, 0, 4, 4))).shape == (2, 0, 6)
    assert tf.adjoint(np.zeros((0, 4, 4))).shape == (0, 6, 6)


@pytest.mark.parametrize("name", ["adjoint", "transform_from_twist", "twist_from_transform"])
def test_batch_of_one_and_empty_batch(name: str) -> None:
    # the check of tests/test_batches.py, whose table does not list these functions yet
    fn = getattr(tf, name)
    item = (np.array([0.1, -0.2, 0.3, 0.4, -0.5, 0.6]) if name == "transform_from_twist"
            else tf.trans_x(0.3) @ tf.rot_y(0.4))
    single = fn(item)
    one, empty = fn(item[None]), fn(item[None][:0])
    assert one.shape == (1, *single.shape) and empty.shape == (0, *single.shape)
    np.testing.assert_allclose(one[0], single, rtol=1e-15, atol=1e-15)


# --- bad input ----------------------------------------------------------------------------

@pytest.mark.parametrize("fn", [tf.twist_from_transform, tf.adjoint])
def test_transforms_are_checked_not_repaired(fn) -> None:
    msg = "Expected T (homogeneous transform) with shape (..., 4, 4), got shape (3, 3)"
    with pytest.raises(ValueError, match=re.escape(msg)):
        fn(np.eye(3))
    with pytest.raises(ValueError, match="Expected T with finite entries, got NaN"):
        fn(np.full((2, 4, 4), np.nan))
    with pytest.raises(ValueError, match=re.escape("T[..., :3, :3] to be a rotation matrix")):
        fn(np.diag([2.0, 2.0, 2.0, 1.0]))
    with pytest.raises(ValueError, match="det -1"):
        fn(np.diag([1.0, 1.0, -1.0, 1.0]))
    bad = np.eye(4)
    bad[3, 1] = 0.1
    with pytest.raises(ValueError, match=re.escape("T with bottom row (0, 0, 0, 1)")):
        fn(bad)
    with pytest.raises(ValueError, match="Expected atol to be a tolerance >= 0, got -1"):
        fn(np.eye(4), atol=-1.0)
    # a rotation rounded to 7 digits: refused by default, accepted as it is with atol
    rounded = tf.rot_z(0.3).round(7)
    with pytest.raises(ValueError, match="rotation matrix"):
        fn(rounded)
    assert fn(rounded, atol=1e-6).shape in ((6,), (6, 6))


def test_twist_shape_and_values_are_checked() -> None:
    msg = "Expected xi (twist) with shape (..., 6), got shape (3,)"
    with pytest.raises(ValueError, match=re.escape(msg)):
        tf.transform_from_twist([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="Expected xi with finite entries, got inf"):
        tf.transform_from_twist([0, 0, 0, 0, 0, np.inf])
    with pytest.raises(ValueError, match="Expected xi with finite entries, got NaN"):
        tf.transform_from_twist(np.full((2, 6), np.nan))
    with pytest.raises(ValueError, match="Expected xi to be a numeric array, got str"):
        tf.transform_from_twist("twist")


@pytest.mark.parametrize("batch", [False, True])
def test_overflow_is_refused_not_returned_as_nan(batch: bool) -> None:
    for xi in ([0.0, 0.0, 0.0, 0.0, 0.0, 1e200], [1e308, 0.0, 0.0, 0.0, 0.0, 3.0]):
        arg = np.array([xi]) if batch else xi
        with pytest.raises(ValueError, match=r"^Expected xi whose exponential fits float64"):
            tf.transform_from_twist(arg)
    T = tf.transform_from(np.diag([1.0, -1.0, -1.0]), [1e308, 1e308, 0.0])
    with pytest.raises(ValueError, match=r"^Expected T whose logarithm fits float64"):
        tf.twist_from_transform(T[None] if batch else T)


def test_a_pose_from_random_rotations_round_trips_in_every_shape(rng) -> None:
    R = Rotation.random(6, rng=rng).as_matrix().reshape(3, 2, 3, 3)
    T = tf.transform_from(R, rng.normal(size=(3, 2, 3)))
    np.testing.assert_allclose(tf.transform_from_twist(tf.twist_from_transform(T)), T,
                               rtol=0.0, atol=1e-14)
