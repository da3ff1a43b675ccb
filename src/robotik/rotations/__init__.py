"""Rotations: elementary rotations, R from frame axes, Euler angles, axis-angle, quaternions.

``import robotik.rotations as rot``. Conventions (see docs/conventions.md): radians;
active rotations, ``v_0 = R_0_1 @ v_1``; quaternions scalar first (w, x, y, z) with
canonical sign w >= 0 wherever a rotation is converted to a quaternion; every function
takes one item or a batch over leading axes, e.g. R of shape (..., 3, 3).

Examples
--------
>>> import robotik.rotations as rot
>>> R = rot.rot_z(np.pi / 2)
>>> q = rot.quaternion_from_matrix(R)
>>> bool(np.allclose(rot.matrix_from_quaternion(q), R))
True
"""

from robotik.rotations._axis_angle import axis_angle_from_matrix, matrix_from_axis_angle
from robotik.rotations._checks import check_rotation_matrix, is_rotation_matrix, project_to_rotation
from robotik.rotations._elementary import compose, matrix_from_axes, rot_x, rot_y, rot_z, skew
from robotik.rotations._euler import (
    GIMBAL_LOCK_TOLERANCE,
    euler_from_matrix,
    euler_from_quaternion,
    matrix_from_euler,
    quaternion_from_euler,
)
from robotik.rotations._quaternion import (
    axis_angle_from_quaternion,
    canonical_quaternion,
    matrix_from_quaternion,
    normalize_quaternion,
    quaternion_conjugate,
    quaternion_from_axis_angle,
    quaternion_from_matrix,
    quaternion_inverse,
    quaternion_multiply,
    quaternion_rotate,
    quaternion_slerp,
    quaternion_wxyz_from_xyzw,
    quaternion_xyzw_from_wxyz,
)
from robotik.rotations._rates import euler_rate_matrix
from robotik.rotations._rotation_vector import matrix_from_rotation_vector

__all__ = [
    "GIMBAL_LOCK_TOLERANCE",
    "axis_angle_from_matrix",
    "axis_angle_from_quaternion",
    "canonical_quaternion",
    "check_rotation_matrix",
    "compose",
    "euler_from_matrix",
    "euler_from_quaternion",
    "euler_rate_matrix",
    "is_rotation_matrix",
    "matrix_from_axes",
    "matrix_from_axis_angle",
    "matrix_from_euler",
    "matrix_from_quaternion",
    "matrix_from_rotation_vector",
    "normalize_quaternion",
    "project_to_rotation",
    "quaternion_conjugate",
    "quaternion_from_axis_angle",
    "quaternion_from_euler",
    "quaternion_from_matrix",
    "quaternion_inverse",
    "quaternion_multiply",
    "quaternion_rotate",
    "quaternion_slerp",
    "quaternion_wxyz_from_xyzw",
    "quaternion_xyzw_from_wxyz",
    "rot_x",
    "rot_y",
    "rot_z",
    "skew",
]
