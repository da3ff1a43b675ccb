"""Denavit-Hartenberg parameters and forward kinematics: the reference solution."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["dh_transform", "forward_kinematics", "tool_pose"]


def dh_transform(alpha: float, a: float, theta: float, d: float) -> NDArray[np.float64]:
    """Exercise 1: the sheet's matrix of one modified DH row.

    >>> dh_transform(0.0, 0.5, 0.0, 0.1)[:3, 3] + 0.0
    array([0.5, 0. , 0.1])
    """
    ca, sa, ct, st = np.cos(alpha), np.sin(alpha), np.cos(theta), np.sin(theta)
    return np.array([[ct, -st, 0.0, a],
                     [ca * st, ca * ct, -sa, -d * sa],
                     [sa * st, sa * ct, ca, d * ca],
                     [0.0, 0.0, 0.0, 1.0]])


def forward_kinematics(dh_rows: ArrayLike, q: ArrayLike) -> NDArray[np.float64]:
    """Exercise 2: T_0_n = T_1 T_2 ... T_n, from the base outwards.

    >>> forward_kinematics([[0, 0, 0, 0], [0, 1.0, 0, 0]], [np.pi / 2, 0.0])[:2, 3].round(12)
    array([0., 1.])
    """
    T = np.eye(4)
    for (alpha, a, offset, d), qi in zip(np.asarray(dh_rows, dtype=np.float64),
                                         np.asarray(q, dtype=np.float64), strict=True):
        T = T @ dh_transform(alpha, a, offset + qi, d)
    return T


def tool_pose(dh_rows: ArrayLike, q: ArrayLike, T_world_base: ArrayLike,
              T_flange_tool: ArrayLike) -> NDArray[np.float64]:
    """Exercise 3: T_world_tool = T_world_base T_0_n T_flange_tool (subscripts cancel).

    >>> tool_pose([[0, 0, 0, 0]], [0.0], np.eye(4), np.eye(4))
    array([[1., 0., 0., 0.],
           [0., 1., 0., 0.],
           [0., 0., 1., 0.],
           [0., 0., 0., 1.]])
    """
    return np.asarray(np.asarray(T_world_base, dtype=np.float64) @ forward_kinematics(dh_rows, q)
                      @ np.asarray(T_flange_tool, dtype=np.float64), dtype=np.float64)
