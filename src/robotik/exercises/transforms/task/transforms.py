"""Homogeneous transforms: build, invert and chain 4x4 matrices.

Fill in the three functions (replace each ``raise NotImplementedError``). ``T_a_b`` maps
coordinates in frame b to frame a (so subscripts cancel: ``T_0_2 = T_0_1 @ T_1_2``); points
are 1-D arrays of shape (3,), not column vectors.

1. *Apply the formula.* ``transform_from(R, p)``: the homogeneous transform
   T = [[R, p], [0 0 0, 1]] of the sheet.
2. *Invert without a matrix inverse.* ``invert_transform(T)``: T^-1 = [[R^T, -R^T p],
   [0, 1]]. (Why is the translation not simply -p?)
3. *Chain frames.* ``point_in_frame_0(T_0_1, T_1_2, r_2)``: the point with coordinates
   ``r_2`` in frame 2, written in frame 0, as a vector of shape (3,).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["invert_transform", "point_in_frame_0", "transform_from"]


def transform_from(R: ArrayLike, p: ArrayLike) -> NDArray[np.float64]:
    """Exercise 1: the 4x4 transform with rotation R (3, 3) and translation p (3,)."""
    raise NotImplementedError("your turn: exercise 1, transform_from")


def invert_transform(T: ArrayLike) -> NDArray[np.float64]:
    """Exercise 2: the inverse of the homogeneous transform T, from R^T and p."""
    raise NotImplementedError("your turn: exercise 2, invert_transform")


def point_in_frame_0(T_0_1: ArrayLike, T_1_2: ArrayLike, r_2: ArrayLike) -> NDArray[np.float64]:
    """Exercise 3: the point r_2 (given in frame 2) in frame 0, shape (3,)."""
    raise NotImplementedError("your turn: exercise 3, point_in_frame_0")
