"""Homogeneous transforms: ``import robotik.transforms as tf``.

``T_a_b`` (shape (..., 4, 4)) maps points in frame b to frame a, so subscripts cancel:
``T_a_c = T_a_b @ T_b_c``. Every function takes one transform or a batch over leading axes.
Twists ``xi = [v; w]`` (shape (..., 6)) are linear first, angular second: the SE(3)
exponential and logarithm are ``transform_from_twist`` and ``twist_from_transform``.

Examples
--------
>>> import robotik.transforms as tf
>>> T_0_1 = tf.trans_x(1.0) @ tf.rot_z(np.pi / 2)
>>> tf.apply_transform(T_0_1, [1.0, 0.0, 0.0]).round(12) + 0.0
array([1., 1., 0.])
"""

from robotik.transforms._pose import check_pose
from robotik.transforms._transform import (
    apply_transform,
    check_transform,
    compose,
    invert_transform,
    rot_x,
    rot_y,
    rot_z,
    rotation_of,
    trans_x,
    trans_y,
    trans_z,
    transform_from,
    translation_of,
)
from robotik.transforms._twist import adjoint, transform_from_twist, twist_from_transform

__all__ = [
    "adjoint",
    "apply_transform",
    "check_pose",
    "check_transform",
    "compose",
    "invert_transform",
    "rot_x",
    "rot_y",
    "rot_z",
    "rotation_of",
    "trans_x",
    "trans_y",
    "trans_z",
    "transform_from",
    "transform_from_twist",
    "translation_of",
    "twist_from_transform",
]
