"""Denavit-Hartenberg parameters (modified, the sheet's form) and forward kinematics.

Fill in the three functions (replace each ``raise NotImplementedError``). A DH row is
``(alpha_{i-1}, a_{i-1}, theta_i, d_i)`` in rad and m, in the sheet's order; every joint is
revolute, and ``theta_i`` in the table is the joint's offset (its angle at q_i = 0).

1. *Apply the formula.* ``dh_transform(alpha, a, theta, d)``: the sheet's
   T_i = T_rot(X, alpha_{i-1}) T_trans(X, a_{i-1}) T_rot(Z, theta_i) T_trans(Z, d_i).
2. *Chain the rows.* ``forward_kinematics(dh_rows, q)``: T_0_n = T_1 T_2 ... T_n with
   theta_i = offset_i + q_i (the sheet's Vorwärtskinematik x = f(theta)).
3. *Base and tool.* ``tool_pose(dh_rows, q, T_world_base, T_flange_tool)``: DH does not
   describe the base and the tool (a drawback the sheet lists), so add them separately:
   the pose of the tool in the world frame.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["dh_transform", "forward_kinematics", "tool_pose"]


def dh_transform(alpha: float, a: float, theta: float, d: float) -> NDArray[np.float64]:
    """Exercise 1: the 4x4 transform T_{i-1}_i of one modified DH row."""
    raise NotImplementedError("your turn: exercise 1, dh_transform")


def forward_kinematics(dh_rows: ArrayLike, q: ArrayLike) -> NDArray[np.float64]:
    """Exercise 2: T_0_n for the joint angles q (rad) of a chain of DH rows (n, 4)."""
    raise NotImplementedError("your turn: exercise 2, forward_kinematics")


def tool_pose(dh_rows: ArrayLike, q: ArrayLike, T_world_base: ArrayLike,
              T_flange_tool: ArrayLike) -> NDArray[np.float64]:
    """Exercise 3: T_world_tool, the tool's pose with the base and tool transforms added."""
    raise NotImplementedError("your turn: exercise 3, tool_pose")
