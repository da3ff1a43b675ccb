"""Velocities, Jacobians and singularities: the reference solution."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["planar_jacobian", "tool_velocity", "wrist_singular"]


def planar_jacobian(q: ArrayLike, l1: float, l2: float) -> NDArray[np.float64]:
    """Exercise 1: J = [[-l1 s1 - l2 s12, -l2 s12], [l1 c1 + l2 c12, l2 c12]].

    Its determinant l1 l2 sin q2 vanishes at the stretched and the folded arm.

    >>> planar_jacobian([0.0, 0.0], 1.0, 1.0) + 0.0
    array([[0., 0.],
           [2., 1.]])
    """
    q1, q2 = np.asarray(q, dtype=np.float64)
    s1, c1, s12, c12 = np.sin(q1), np.cos(q1), np.sin(q1 + q2), np.cos(q1 + q2)
    return np.array([[-l1 * s1 - l2 * s12, -l2 * s12], [l1 * c1 + l2 * c12, l2 * c12]])


def tool_velocity(robot: Any, q: ArrayLike, qd: ArrayLike) -> NDArray[np.float64]:
    """Exercise 2: [v; w] = J(q) qd with the geometric Jacobian in the base frame.

    >>> from robotik.models import irb1100
    >>> tool_velocity(irb1100(), np.zeros(6), np.zeros(6))
    array([0., 0., 0., 0., 0., 0.])
    """
    return np.asarray(robot.jacobian(q) @ np.asarray(qd, dtype=np.float64), dtype=np.float64)


def wrist_singular(q: ArrayLike) -> bool:
    """Exercise 3: sin q5 = 0 aligns axes 4 and 6, so only q4 + q6 moves the tool.

    The tool then cannot rotate about the axis normal to axes 5 and 4/6: the Jacobian
    loses a rank and the joint speeds of a Cartesian motion through it grow without bound.

    >>> wrist_singular([0.1, 0.2, 0.3, 0.4, 0.0, 0.5]), wrist_singular(np.full(6, 0.5))
    (True, False)
    """
    return bool(abs(np.sin(np.asarray(q, dtype=np.float64)[4])) < 1e-6)
