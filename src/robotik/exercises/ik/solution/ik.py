"""Inverse kinematics: the reference solution."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["planar_ik", "same_configuration"]


def planar_ik(x: float, y: float, l1: float, l2: float) -> NDArray[np.float64]:
    """Exercises 1 and 2: q2 = +-arccos(c2), q1 = atan2(y, x) - atan2(l2 s2, l1 + l2 c2).

    >>> planar_ik(0.7, 0.0, 0.4, 0.3)          # stretched: one solution
    array([[0., 0.]])
    >>> planar_ik(1.0, 0.0, 0.4, 0.3).shape    # out of reach
    (0, 2)
    """
    c2 = (x * x + y * y - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
    if abs(c2) > 1.0 + 1e-12:
        return np.empty((0, 2))
    c2 = float(np.clip(c2, -1.0, 1.0))
    s2 = np.sqrt(1.0 - c2 * c2)
    signs = (1.0,) if 1.0 - abs(c2) < 1e-12 else (1.0, -1.0)   # stretched or folded
    rows = []
    for sign in signs:
        q2 = np.arctan2(sign * s2, c2)
        q1 = np.arctan2(y, x) - np.arctan2(l2 * np.sin(q2), l1 + l2 * c2)
        rows.append([q1, q2])
    return np.array(rows)


def same_configuration(robot: Any, T_target: ArrayLike,
                       q_current: ArrayLike) -> NDArray[np.float64]:
    """Exercise 3: the solution slot of q_current's own pose picks the configuration.

    ``robot.inverse_kinematics`` orders its eight slots by configuration (``labels``), so
    the slot in which the current joints appear among the solutions of their own pose is
    the current configuration; the target's solution in that slot keeps it.

    >>> from robotik.models import irb1100
    >>> robot = irb1100()
    >>> q = np.array([0.3, 0.2, 0.1, 0.4, 0.5, 0.2])
    >>> same_configuration(robot, robot.forward_kinematics(q), q).round(6)
    array([0.3, 0.2, 0.1, 0.4, 0.5, 0.2])
    """
    q_now = np.asarray(q_current, dtype=np.float64)
    own = robot.inverse_kinematics(robot.forward_kinematics(q_now))
    diff = np.abs((own.q - q_now + np.pi) % (2.0 * np.pi) - np.pi).max(axis=1)
    slot = int(np.nanargmin(diff))
    return np.asarray(robot.inverse_kinematics(T_target).q[slot], dtype=np.float64)
