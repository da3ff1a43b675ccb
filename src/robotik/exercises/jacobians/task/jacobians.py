"""Velocities, Jacobians and singularities.

Fill in the three functions (replace each ``raise NotImplementedError``). Angles in rad,
lengths in m; a tool velocity is [v; w] (linear first, as the sheet writes it).

1. *Apply the formula.* ``planar_jacobian(q, l1, l2)``: the 2x2 Jacobian
   J_v = [[dx/dq1, dx/dq2], [dy/dq1, dy/dq2]] of the planar 2R arm's tip
   (l1 c1 + l2 c12, l1 s1 + l2 s12).
2. *Tool velocity.* ``tool_velocity(robot, q, qd)``: the tool's [v; w] (6,) in the base frame
   for the joint velocities qd of a six-axis robot: x_dot = J(q) theta_dot
   (``robot.jacobian(q)`` gives J).
3. *Explain the edge case.* ``wrist_singular(q)``: True when the IRB 1100-like wrist is
   singular: axes 4 and 6 are aligned (the sheet: "2 Drehachsen fluchten"), i.e.
   sin q5 = 0. Use a tolerance of 1e-6 rad. What can the tool not do there?
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["planar_jacobian", "tool_velocity", "wrist_singular"]


def planar_jacobian(q: ArrayLike, l1: float, l2: float) -> NDArray[np.float64]:
    """Exercise 1: the 2x2 Jacobian of the planar 2R arm's tip position."""
    raise NotImplementedError("your turn: exercise 1, planar_jacobian")


def tool_velocity(robot: Any, q: ArrayLike, qd: ArrayLike) -> NDArray[np.float64]:
    """Exercise 2: the tool's [v; w], shape (6,), for joint velocities qd (rad/s)."""
    raise NotImplementedError("your turn: exercise 2, tool_velocity")


def wrist_singular(q: ArrayLike) -> bool:
    """Exercise 3: whether the joints q (6,) put the wrist in its singularity."""
    raise NotImplementedError("your turn: exercise 3, wrist_singular")
