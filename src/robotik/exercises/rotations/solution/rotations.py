"""Rotations: the reference solution (see the task for the exercises).

Written with numpy only, the way the sheet states the formulas, so it can be compared
line by line with a student's answer.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["quaternion_from_matrix", "rotate_about_axis", "rotation_from_axes",
           "zyz_from_matrix"]


def rotation_from_axes(x1: ArrayLike, y1: ArrayLike, z1: ArrayLike) -> NDArray[np.float64]:
    """Exercise 1: 0R has the axes of frame 1 (in frame 0) as its columns.

    Entry (i, j) is axis j of frame 1 dotted with axis i of frame 0, and axis i of frame 0
    is the unit vector e_i, so column j is axis j of frame 1 itself.

    >>> rotation_from_axes([0, 1, 0], [-1, 0, 0], [0, 0, 1]).round(3)   # Rz(90 deg)
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    return np.column_stack([x1, y1, z1]).astype(np.float64)


def zyz_from_matrix(R: ArrayLike) -> NDArray[np.float64]:
    """Exercise 2: intrinsic Z-Y-Z angles; at gimbal lock gamma = 0.

    beta = atan2(sqrt(r13^2 + r23^2), r33) in [0, pi] (no arccos: accurate near 0);
    alpha = atan2(r23, r13), gamma = atan2(r32, -r31) (the sheet's formula; the positive
    factor 1 / sin(beta) drops out of atan2). At beta = 0, R = Rz(alpha + gamma); at
    beta = pi, R = Rz(alpha - gamma) Ry(pi); in both the second column is
    (-sin(phi), cos(phi), 0), so with gamma = 0, alpha = atan2(-r12, r22).

    >>> zyz_from_matrix(np.eye(3))
    array([0., 0., 0.])
    """
    M = np.asarray(R, dtype=np.float64)
    beta = float(np.arctan2(np.hypot(M[0, 2], M[1, 2]), M[2, 2]))
    if np.hypot(M[0, 2], M[1, 2]) < 1e-12:
        # R = Rz(alpha +- gamma) Ry(beta): columns 2 keep (-s, c) in both cases
        return np.array([np.arctan2(-M[0, 1], M[1, 1]), beta, 0.0])
    alpha = np.arctan2(M[1, 2], M[0, 2])
    gamma = np.arctan2(M[2, 1], -M[2, 0])
    return np.array([alpha, beta, gamma])


def rotate_about_axis(w: ArrayLike, theta: float, r: ArrayLike) -> NDArray[np.float64]:
    """Exercise 3: r' = (w w^T + cos(theta) (E - w w^T) + sin(theta) S_w) r, |w| = 1.

    >>> rotate_about_axis([0, 0, 2], np.pi / 2, [1, 0, 0]).round(12)
    array([0., 1., 0.])
    """
    axis = np.asarray(w, dtype=np.float64)
    axis = axis / np.linalg.norm(axis)
    v = np.asarray(r, dtype=np.float64)
    along = np.dot(axis, v) * axis
    return np.asarray(along + np.cos(theta) * (v - along)
                      + np.sin(theta) * np.cross(axis, v), dtype=np.float64)


def quaternion_from_matrix(R: ArrayLike) -> NDArray[np.float64]:
    """Exercise 4: (E0, E1, E2, E3) by Shepperd's method (divide by the largest one).

    4 E0^2 = 1 + r11 + r22 + r33 and 4 E1^2 = 1 + r11 - r22 - r33 (likewise E2, E3): take
    the largest, then the others from the off-diagonal sums and differences. Near 180 deg
    E0 is small, so the sheet's division by 4 E0 would magnify round-off without bound.

    >>> quaternion_from_matrix(np.diag([1.0, -1.0, -1.0]))     # 180 deg about x
    array([0., 1., 0., 0.])
    """
    M = np.asarray(R, dtype=np.float64)
    t = float(np.trace(M))
    k = int(np.argmax([t, M[0, 0], M[1, 1], M[2, 2]]))
    q = np.empty(4)
    if k == 0:
        s = 2.0 * np.sqrt(1.0 + t)
        q[:] = [s / 4, (M[2, 1] - M[1, 2]) / s, (M[0, 2] - M[2, 0]) / s,
                (M[1, 0] - M[0, 1]) / s]
    else:
        i = k - 1
        j, m = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(1.0 + M[i, i] - M[j, j] - M[m, m])
        q[0] = (M[m, j] - M[j, m]) / s
        q[1 + i] = s / 4
        q[1 + j] = (M[j, i] + M[i, j]) / s
        q[1 + m] = (M[m, i] + M[i, m]) / s
    return q if q[0] >= 0 else -q
