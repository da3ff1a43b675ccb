"""matrix_from_rotation_vector (the SO(3) exponential) against scipy and Pinocchio, accurate
at every angle down to 0, one item and batches alike."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from scipy.spatial.transform import Rotation

import robotik.rotations as rot

SHAPES = [(), (1,), (3, 1, 2), (0,), (2, 0)]
# 0, tiny angles (where 1 - cos(t) would cancel), the usual range, pi and beyond
ANGLES = [0.0, 1e-300, 1e-12, 1e-8, 1e-6, 1e-4, 0.1, 1.0, np.pi / 2, 3.0, np.pi, 5.0, 20.0]


def directions(rng: np.random.Generator, n: int) -> np.ndarray:
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


@pytest.mark.parametrize("angle", ANGLES)
def test_matches_scipy_and_pinocchio(angle: float, rng: np.random.Generator) -> None:
    v = directions(rng, 100) * angle
    R = rot.matrix_from_rotation_vector(v)
    np.testing.assert_allclose(R, Rotation.from_rotvec(v).as_matrix(), rtol=0, atol=2e-15)
    for k in range(10):
        np.testing.assert_allclose(rot.matrix_from_rotation_vector(v[k]), pin.exp3(v[k]),
                                   rtol=0, atol=2e-15)
    assert np.all(rot.is_rotation_matrix(R, atol=5e-15))  # orthonormal to a few ulp


def test_small_angles_keep_the_first_order_term(rng: np.random.Generator) -> None:
    # R = I + [v]x + O(t^2): the skew part is v itself, also where 1 - cos(t) underflows
    for angle in (1e-300, 1e-200, 1e-20, 1e-9):
        v = directions(rng, 1)[0] * angle
        R = rot.matrix_from_rotation_vector(v)
        skew = 0.5 * (R - R.T)
        np.testing.assert_allclose([skew[2, 1], skew[0, 2], skew[1, 0]], v, rtol=1e-15,
                                   atol=0)


def test_agrees_with_matrix_from_axis_angle(rng: np.random.Generator) -> None:
    axes = directions(rng, 200)
    angles = rng.uniform(-7.0, 7.0, 200)
    np.testing.assert_allclose(rot.matrix_from_rotation_vector(axes * angles[:, None]),
                               rot.matrix_from_axis_angle(axes, angles), rtol=0, atol=4e-15)


@pytest.mark.parametrize("shape", SHAPES)
def test_batch_equals_loop(shape: tuple[int, ...], rng: np.random.Generator) -> None:
    v = rng.normal(size=(*shape, 3))
    R = rot.matrix_from_rotation_vector(v)
    assert R.shape == (*shape, 3, 3)
    for idx in np.ndindex(*shape):
        np.testing.assert_allclose(R[idx], rot.matrix_from_rotation_vector(v[idx]), rtol=0,
                                   atol=1e-15)


def test_lists_and_integers_are_one_item() -> None:
    np.testing.assert_array_equal(rot.matrix_from_rotation_vector([0, 0, 0]), np.eye(3))
    np.testing.assert_array_equal(rot.matrix_from_rotation_vector((0.0, 0.0, np.pi / 2)),
                                  rot.matrix_from_rotation_vector(np.array([0, 0, np.pi / 2])))


def test_bad_input() -> None:
    with pytest.raises(ValueError, match=r"Expected rotation_vector \(rotation vector\) with "
                                         r"shape \(\.\.\., 3\), got shape \(4,\)"):
        rot.matrix_from_rotation_vector([0.1, 0.2, 0.3, 0.4])
    with pytest.raises(ValueError, match="Expected rotation_vector with finite entries, got NaN"):
        rot.matrix_from_rotation_vector([0.1, np.nan, 0.3])
