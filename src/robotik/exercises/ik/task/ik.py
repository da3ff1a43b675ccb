"""Inverse kinematics: every solution, unreachable goals, and keeping the configuration.

Fill in the three functions (replace each ``raise NotImplementedError``). Angles in rad,
lengths in m. The planar 2R arm has its tip at
(l1 cos q1 + l2 cos(q1 + q2), l1 sin q1 + l2 sin(q1 + q2)).

1. *Derive and apply.* ``planar_ik(x, y, l1, l2)``: **all** joint solutions (q1, q2) that
   put the tip at (x, y), as an array of shape (k, 2): both elbow configurations
   (q2 > 0 and q2 < 0). Law of cosines: cos q2 = (x^2 + y^2 - l1^2 - l2^2) / (2 l1 l2).
2. *The unreachable goal.* The same function must return an empty array of shape (0, 2)
   when (x, y) is out of reach (farther than l1 + l2, or closer than |l1 - l2|), and a
   single solution at the stretched arm (Strecklage), where both configurations meet.
3. *The eight configurations.* ``same_configuration(robot, T_target, q_current)``: of the
   up to eight solutions of a six-axis arm (``robot.inverse_kinematics(T_target)``), the
   one in the same configuration (shoulder front/back, elbow up/down, wrist flip/no flip)
   as the robot's current joints ``q_current``. The sheet: start and end of a Cartesian
   motion must have the same configuration, because changing it passes a singularity.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["planar_ik", "same_configuration"]


def planar_ik(x: float, y: float, l1: float, l2: float) -> NDArray[np.float64]:
    """Exercises 1 and 2: all solutions (k, 2) of the planar 2R arm; (0, 2) if unreachable."""
    raise NotImplementedError("your turn: exercises 1 and 2, planar_ik")


def same_configuration(robot: Any, T_target: ArrayLike,
                       q_current: ArrayLike) -> NDArray[np.float64]:
    """Exercise 3: the IK solution of T_target in the configuration of q_current, (6,)."""
    raise NotImplementedError("your turn: exercise 3, same_configuration")
