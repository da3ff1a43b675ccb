"""Pose checks: target poses typed in or read from a controller."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik.transforms._transform import check_transform

__all__ = ["POSE_ATOL", "check_pose"]

#: Tolerance of :func:`check_pose` (rotation block and bottom row): poses typed in or read
#: from a controller to 6 or 7 digits are accepted; nothing is repaired.
POSE_ATOL = 1e-6


def check_pose(T: ArrayLike, name: str = "T") -> NDArray[np.float64]:
    """Target poses (..., 4, 4) as float64, checked as rigid transforms within 1e-6.

    The check of :func:`check_transform` with the tolerance :data:`POSE_ATOL`, for poses
    handed to inverse kinematics: a pose whose rotation block is orthonormal to 6 or 7
    digits is accepted as it is (it is not projected onto a rotation).

    Parameters
    ----------
    T : array_like, shape (..., 4, 4)
        Homogeneous transforms.
    name : str
        The argument's name, used in error messages.

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Raises
    ------
    ValueError
        On a wrong shape, NaN/inf, a bottom row other than (0, 0, 0, 1) or a rotation block
        that is not a rotation matrix (within 1e-6).

    Examples
    --------
    >>> T = np.eye(4)
    >>> T[0, 1] = 1e-7                      # rounded to seven digits: accepted
    >>> check_pose(T)[0, 1]
    np.float64(1e-07)
    >>> check_pose(np.eye(3), "T_target")
    Traceback (most recent call last):
    ...
    ValueError: Expected T_target (homogeneous transform) with shape (..., 4, 4), got shape (3, 3)
    """
    return check_transform(T, atol=POSE_ATOL, name=name)
