"""Error messages a student can act on: rounded rotation matrices and non-unit quaternions."""

from __future__ import annotations

import re

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import robotik.rotations as rot
import robotik.transforms as tf

ANGLES = [0.3, -0.5, 0.7]


def _suggested_atol(message: str) -> float:
    return float(re.search(r"pass atol=([0-9.e+-]+)", message).group(1))


@pytest.mark.parametrize("digits", [3, 4])
def test_rounded_rotation_matrix_states_the_error_and_suggests_atol_or_projection(digits):
    R = np.round(rot.matrix_from_euler(ANGLES, "xyz", extrinsic=True), digits)
    error = np.abs(R @ R.T - np.eye(3)).max()
    with pytest.raises(ValueError, match=re.escape(f"got max |R R^T - I| = {error:.3g}")) as exc:
        rot.euler_from_matrix(R, "xyz", extrinsic=True)
    message = str(exc.value)
    assert "rounded" in message
    assert "project_to_rotation(R)" in message
    atol = _suggested_atol(message)
    assert error <= atol <= 10 * error       # the smallest power of ten that accepts it
    # both suggestions work: the larger atol accepts R, the projection repairs it
    angles = rot.euler_from_matrix(R, "xyz", extrinsic=True, atol=atol)
    np.testing.assert_allclose(angles, ANGLES, atol=10.0 ** -(digits - 1))
    repaired = rot.euler_from_matrix(rot.project_to_rotation(R), "xyz", extrinsic=True)
    np.testing.assert_allclose(repaired, ANGLES, atol=10.0 ** -(digits - 1))


def test_far_from_orthonormal_offers_only_the_projection():
    with pytest.raises(ValueError, match=r"= 3; project_to_rotation\(R\) gives the nearest "
                                         r"rotation matrix$"):
        rot.check_rotation_matrix(2.0 * np.eye(3))


def test_rounded_transform_names_the_rotation_block():
    T = np.round(tf.rot_z(0.4) @ tf.rot_x(0.2), 4)
    with pytest.raises(ValueError, match=re.escape(
            r"Expected T[..., :3, :3] to be a rotation matrix (orthonormal within atol=1e-09)")
                       ) as exc:
        tf.invert_transform(T)
    R = T[:3, :3]
    error = np.abs(R @ R.T - np.eye(3)).max()
    assert error <= _suggested_atol(str(exc.value)) <= 10 * error
    assert "project_to_rotation(T[..., :3, :3])" in str(exc.value)
    np.testing.assert_allclose(tf.invert_transform(T, atol=_suggested_atol(str(exc.value))) @ T,
                               np.eye(4), atol=1e-3)


def test_rounded_frame_axes_suggest_atol_and_stacking():
    with pytest.raises(ValueError, match=re.escape(
            "pass atol=0.001 to accept it as it is or use "
            "project_to_rotation(np.stack([x1, y1, z1], axis=-1)) to repair it")):
        rot.matrix_from_axes([1, 0, 0], [0, 1, 0], [0, 0.001, 1])


def test_non_unit_quaternion_states_the_norm_the_order_and_both_helpers():
    q = [1.0, 0.1, 0.0, 0.0]
    with pytest.raises(ValueError, match=re.escape(
            f"got norm {np.linalg.norm(q):.12g}; normalize_quaternion(q) makes it a unit "
            "quaternion. robotik's quaternions are (w, x, y, z), scalar first: convert "
            "scipy's (x, y, z, w) with quaternion_wxyz_from_xyzw(q)")):
        rot.matrix_from_quaternion(q)
    # the helper named in the message is the right one for scipy's order
    r = Rotation.from_euler("xyz", ANGLES)
    np.testing.assert_allclose(rot.matrix_from_quaternion(rot.quaternion_wxyz_from_xyzw(
        r.as_quat())), r.as_matrix(), atol=1e-14)


def test_quaternion_message_names_the_argument():
    with pytest.raises(ValueError, match=r"Expected q1 to be a unit quaternion .* got norm 2; "
                                         r"normalize_quaternion\(q1\)"):
        rot.quaternion_slerp([1.0, 0, 0, 0], [2.0, 0, 0, 0], 0.5)
