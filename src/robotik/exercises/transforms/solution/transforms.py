"""Homogeneous transforms: the reference solution."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["invert_transform", "point_in_frame_0", "transform_from"]


def transform_from(R: ArrayLike, p: ArrayLike) -> NDArray[np.float64]:
    """Exercise 1: T = [[R, p], [0, 1]].

    >>> transform_from(np.eye(3), [1.0, 2.0, 3.0])[:, 3]
    array([1., 2., 3., 1.])
    """
    T = np.eye(4)
    T[:3, :3] = np.asarray(R, dtype=np.float64)
    T[:3, 3] = np.asarray(p, dtype=np.float64)
    return T


def invert_transform(T: ArrayLike) -> NDArray[np.float64]:
    """Exercise 2: T^-1 = [[R^T, -R^T p], [0, 1]].

    From r_0 = R r_1 + p follows r_1 = R^T (r_0 - p) = R^T r_0 - R^T p: the translation of
    the inverse is -p written in the other frame, -R^T p.

    >>> invert_transform(transform_from(np.eye(3), [1.0, 0.0, 0.0]))[:3, 3]
    array([-1., -0., -0.])
    """
    M = np.asarray(T, dtype=np.float64)
    R, p = M[:3, :3], M[:3, 3]
    return transform_from(R.T, -R.T @ p)


def point_in_frame_0(T_0_1: ArrayLike, T_1_2: ArrayLike, r_2: ArrayLike) -> NDArray[np.float64]:
    """Exercise 3: [r_0; 1] = T_0_1 T_1_2 [r_2; 1] (subscripts cancel).

    >>> point_in_frame_0(np.eye(4), transform_from(np.eye(3), [0, 0, 1]), [1, 0, 0])
    array([1., 0., 1.])
    """
    T_0_2 = np.asarray(T_0_1, dtype=np.float64) @ np.asarray(T_1_2, dtype=np.float64)
    return np.asarray(T_0_2[:3, :3] @ np.asarray(r_2, dtype=np.float64) + T_0_2[:3, 3],
                      dtype=np.float64)
