"""Edge cases found in review: axes and quaternions whose squared norm under- or overflows,
rotation vectors too long for float64, slerp near antipodal quaternions and outside [0, 1]."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import robotik.rotations as rot


def test_tiny_axis_gives_the_exact_unit_axis() -> None:
    # |k|^2 = 1e-320 is subnormal: k / |k| was 1.0000056, so q had x = 0.4794282 (not
    # sin(0.5) = 0.4794255) and norm 1.0000016; an axis of length 1e-170 raised "length 0"
    expected = [np.cos(0.5), np.sin(0.5), 0.0, 0.0]
    np.testing.assert_allclose(rot.quaternion_from_axis_angle([1e-160, 0.0, 0.0], 1.0),
                               expected, rtol=0, atol=1e-16)
    q = rot.quaternion_from_axis_angle([[1e-160, 0.0, 0.0], [0.0, 1e-320, 0.0]], 1.0)
    np.testing.assert_allclose(q, [expected, [np.cos(0.5), 0.0, np.sin(0.5), 0.0]],
                               rtol=0, atol=1e-16)
    np.testing.assert_allclose(rot.matrix_from_axis_angle([0.0, 0.0, 1e-170], np.pi / 2),
                               rot.rot_z(np.pi / 2), rtol=0, atol=1e-16)
    np.testing.assert_allclose(rot.matrix_from_axis_angle([[0.0, 3e-160, 4e-160]], 0.3),
                               rot.matrix_from_axis_angle([[0.0, 3.0, 4.0]], 0.3),
                               rtol=0, atol=1e-16)
    with pytest.raises(ValueError, match="axis with nonzero length"):
        rot.matrix_from_axis_angle([[0.0, 0.0, 1e-170], [0.0, 0.0, 0.0]], 1.0)


def test_normalize_quaternion_of_huge_and_tiny_norm() -> None:
    # |q|^2 overflowed to inf (the result was the zero quaternion) or was subnormal
    np.testing.assert_array_equal(rot.normalize_quaternion([1e200, 0.0, 0.0, 0.0]),
                                  [1.0, 0.0, 0.0, 0.0])
    np.testing.assert_allclose(rot.normalize_quaternion([1e-160, 0.0, 0.0, 0.0]),
                               [1.0, 0.0, 0.0, 0.0], rtol=0, atol=1e-16)
    q = rot.normalize_quaternion([[0.0, 3e300, -4e300, 0.0], [2.0, 0.0, 0.0, 0.0],
                                  [0.0, 0.0, 3e-170, 4e-170]])
    np.testing.assert_allclose(q, [[0.0, 0.6, -0.8, 0.0], [1.0, 0.0, 0.0, 0.0],
                                   [0.0, 0.0, 0.6, 0.8]], rtol=0, atol=1e-16)
    with pytest.raises(ValueError, match="nonzero norm, got norm 0"):
        rot.normalize_quaternion([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0]])


def test_quaternion_inverse_of_huge_and_tiny_norm() -> None:
    # conj(q) / |q|^2: |q|^2 = inf gave 0 instead of 1e-200; |q| = 1e-170 raised "norm 0"
    np.testing.assert_allclose(rot.quaternion_inverse([1e200, 0.0, 0.0, 0.0]),
                               [1e-200, 0.0, 0.0, 0.0], rtol=1e-15, atol=0)
    np.testing.assert_allclose(rot.quaternion_inverse([0.0, 0.0, 0.0, 1e-170]),
                               [0.0, 0.0, 0.0, -1e170], rtol=1e-15, atol=0)
    q = np.array([[0.5, 0.5, 0.5, 0.5], [1e-160, 0.0, 0.0, 0.0]])
    np.testing.assert_allclose(rot.quaternion_inverse(q),
                               [[0.5, -0.5, -0.5, -0.5], [1e160, 0.0, 0.0, 0.0]], rtol=1e-15)
    with pytest.raises(ValueError, match="nonzero norm, got norm 0"):
        rot.quaternion_inverse([0.0, 0.0, 0.0, 0.0])


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
@pytest.mark.parametrize("v", [[1e155, 0.0, 0.0], [[0.0, 0.0, 1.0], [0.0, -1e200, 0.0]]])
def test_rotation_vector_whose_square_overflows_is_refused(v: list[float]) -> None:
    # was "ValueError: math domain error" (single) and a silent NaN matrix (batch)
    with pytest.raises(ValueError, match="rotation_vector with length below 1e154"):
        rot.matrix_from_rotation_vector(v)


def test_rotation_vector_longer_than_pi_matches_scipy() -> None:
    v = np.array([[0.0, 0.0, 4.0], [1.0, -2.0, 7.0], [1e3, 0.0, 0.0]])
    np.testing.assert_allclose(rot.matrix_from_rotation_vector(v),
                               Rotation.from_rotvec(v).as_matrix(), rtol=0, atol=1e-13)


@pytest.mark.parametrize("eps", [0.0, 1e-12, 1e-7, 1e-3])
@pytest.mark.parametrize("t", [-0.5, 0.25, 1.0, 2.0])
def test_slerp_to_nearly_antipodal_quaternion_takes_the_short_arc(eps: float, t: float
                                                                  ) -> None:
    q0 = rot.quaternion_from_axis_angle([1.0, 2.0, 3.0], 1.0)
    q1 = -rot.quaternion_from_axis_angle([1.0, 2.0, 3.0], 1.0 + eps)
    np.testing.assert_allclose(rot.quaternion_slerp(q0, q1, t),
                               rot.quaternion_from_axis_angle([1.0, 2.0, 3.0], 1.0 + t * eps),
                               rtol=0, atol=1e-15)


def test_complex_arrays_are_refused_not_truncated() -> None:
    # numpy's float conversion only warns and drops the imaginary part: an axis from
    # np.linalg.eig (complex dtype) with a nonzero imaginary part became another axis
    import warnings

    from robotik.rotations import matrix_from_axis_angle, matrix_from_quaternion

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pytest.raises(ValueError, match=r"q to be a real numeric array, got dtype "
                                             r"complex128"):
            matrix_from_quaternion(np.array([1, 0, 0, 0j]))
        with pytest.raises(ValueError, match="real numeric array, got dtype complex64"):
            matrix_from_axis_angle(np.array([0, 0, 1 + 1j], dtype=np.complex64), 0.5)
    # real arrays of other dtypes are still converted
    np.testing.assert_allclose(matrix_from_quaternion(np.array([1, 0, 0, 0], dtype=np.int8)),
                               np.eye(3))
