"""Rotations: rotation matrices, Z-Y-Z Euler angles, axis-angle and quaternions.

Fill in the four functions below (replace each ``raise NotImplementedError``). Angles are in
radians, vectors are 1-D arrays of shape (3,), and rotations are active: ``0R`` maps
coordinates in frame 1 to frame 0.

1. *Apply the formula.* ``rotation_from_axes(x1, y1, z1)``: the rotation matrix 0R from the
   axes of frame 1 written in frame 0 (the sheet: entry (i, j) is axis j of frame 1 dotted
   with axis i of frame 0).
2. *Invert the formula, with its edge case.* ``zyz_from_matrix(R)``: the intrinsic Z-Y-Z
   Euler angles (alpha, beta, gamma) with 0R = Rz(alpha) Ry(beta) Rz(gamma). At gimbal lock
   (beta = 0 or pi, sin(beta) = 0) the sheet's formula divides by zero: only alpha + gamma
   (or alpha - gamma) is determined. Return any valid split, not NaN.
3. *Axis and angle.* ``rotate_about_axis(w, theta, r)``: the vector r rotated by theta
   about the axis w (Rodrigues' formula of the sheet). ``w`` need not have unit length.
4. *The 180 degree case.* ``quaternion_from_matrix(R)``: the unit quaternion
   (E0, E1, E2, E3) = (w, x, y, z) of R. It must also work at (and near) 180 deg, where the
   sheet's formula divides by E0 = cos(theta / 2) = 0.

Grading compares rotations, not numbers, so any equivalent answer passes (alpha = 350 deg
is as right as -10 deg).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["quaternion_from_matrix", "rotate_about_axis", "rotation_from_axes",
           "zyz_from_matrix"]


def rotation_from_axes(x1: ArrayLike, y1: ArrayLike, z1: ArrayLike) -> NDArray[np.float64]:
    """Exercise 1: the rotation matrix 0R, shape (3, 3), from the axes of frame 1."""
    raise NotImplementedError("your turn: exercise 1, rotation_from_axes")


def zyz_from_matrix(R: ArrayLike) -> NDArray[np.float64]:
    """Exercise 2: intrinsic Z-Y-Z angles (alpha, beta, gamma) in rad, also at gimbal lock."""
    raise NotImplementedError("your turn: exercise 2, zyz_from_matrix")


def rotate_about_axis(w: ArrayLike, theta: float, r: ArrayLike) -> NDArray[np.float64]:
    """Exercise 3: the vector r, shape (3,), rotated by theta (rad) about the axis w."""
    raise NotImplementedError("your turn: exercise 3, rotate_about_axis")


def quaternion_from_matrix(R: ArrayLike) -> NDArray[np.float64]:
    """Exercise 4: the unit quaternion (E0, E1, E2, E3) of R, also near 180 deg."""
    raise NotImplementedError("your turn: exercise 4, quaternion_from_matrix")
