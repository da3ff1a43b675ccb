"""Second review of robotik.transforms: silent wrong answers at the edges.

Each test failed before its fix (the failure is described in its comment)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import robotik.transforms as tf


@pytest.mark.parametrize("angle", [6e102, 1e120, 1e150])
@pytest.mark.parametrize("batch", [False, True])
def test_exponential_of_a_huge_angle_keeps_the_screw_translation(angle: float,
                                                                 batch: bool) -> None:
    # (t - sin t) / t^3 divided by t^3, which overflows from t = 5.6e102 on: c was 0 and
    # the translation V(w) v came out as v = (1, 2, 3) instead of its component along w,
    # (0, 0, 3) (|w| is accepted up to 1e154, as documented)
    v = np.array([1.0, 2.0, 3.0])
    xi = np.r_[v, 0.0, 0.0, angle]
    T = tf.transform_from_twist(xi[None] if batch else xi)
    T = T[0] if batch else T
    ref = pin.exp6(xi).homogeneous
    # |V(w) v - v_parallel| <= 3 |v| / t: Pinocchio's translation is (~1e-103, ~1e-103, 3)
    np.testing.assert_allclose(T[:3, 3], [0.0, 0.0, 3.0], rtol=0.0, atol=1e-15)
    np.testing.assert_allclose(T, ref, rtol=0.0, atol=1e-12)
    # the same at every axis direction: the translation is the projection of v on w
    k = np.array([2.0, -1.0, 2.0]) / 3.0
    T = tf.transform_from_twist(np.r_[v, angle * k])
    np.testing.assert_allclose(T[:3, 3], (v @ k) * k, rtol=0.0, atol=1e-15)


def test_exponential_just_below_the_old_overflow_is_unchanged() -> None:
    # the reordered division changes no result where t^3 was finite (up to rounding)
    xi = np.array([1.0, 2.0, 3.0, 0.0, 0.0, 5e102])
    np.testing.assert_allclose(tf.transform_from_twist(xi)[:3, 3], [0.0, 0.0, 3.0],
                               rtol=0.0, atol=1e-15)
    for t in (1.0, 2.0, np.pi, 10.0, 1e5):
        xi = np.array([0.3, -0.7, 1.1, 0.0, t * 0.6, t * 0.8])
        np.testing.assert_allclose(tf.transform_from_twist(xi), pin.exp6(xi).homogeneous,
                                   rtol=0.0, atol=2e-15)


@pytest.mark.parametrize("shape", ["single", "batch", "broadcast"])
def test_apply_transform_refuses_an_atol_that_is_no_tolerance(shape: str) -> None:
    # apply_transform compared atol without checking it: atol=True was read as 1.0, so a
    # bottom row (0.5, 0, 0, 1) was silently ignored and T @ [p; 1] misreported (its last
    # entry is 1.5, not 1); None or a string raised TypeError, an array numpy's "truth
    # value is ambiguous"
    T = np.eye(4)
    T[3, 0] = 0.5
    p = np.array([1.0, 2.0, 3.0])
    args = {"single": (T, p), "batch": (np.stack([T, T]), np.stack([p, p])),
            "broadcast": (np.stack([T, T]), p)}[shape]
    for atol in (True, None, "1e-6", np.array([1e-9, 1e-9])):
        with pytest.raises(ValueError, match=r"^Expected atol to be a tolerance >= 0"):
            tf.apply_transform(*args, atol=atol)
        with pytest.raises(ValueError, match=r"^Expected atol to be a tolerance >= 0"):
            tf.apply_transform(np.eye(4), p, atol=atol)  # a rigid T too
    with pytest.raises(ValueError, match=r"bottom row \(0, 0, 0, 1\)"):
        tf.apply_transform(*args)
    # real tolerances still are: the default, a float, an int, a numpy number
    for atol in (1e-9, 1, np.float32(1e-6), np.array(1e-6)):
        np.testing.assert_array_equal(tf.apply_transform(np.eye(4), p, atol=atol), p)
    # an int tolerance large enough is honoured, as before (here 1 >= 0.5)
    np.testing.assert_array_equal(tf.apply_transform(*args, atol=1),
                                  np.broadcast_to(p, (*args[0].shape[:-2], 3)))
