"""Parallel robots: the Delta robot's geometry, inverse kinematics and workspace.

Fill in the three functions (replace each ``raise NotImplementedError``). The robot is a
``robotik.parallel.DeltaRobot`` with ``base_radius`` R, ``effector_radius`` r,
``upper_arm`` r_f and ``forearm`` r_e (m). Its frame: origin at the base centre, z up, the
effector below (z < 0). Arm i (i = 0, 1, 2) sits at the azimuth phi_i = 0, 120, 240 deg with
the radial unit vector u_i = (cos phi_i, sin phi_i, 0) and the motor axis along
t_i = (-sin phi_i, cos phi_i, 0) at R u_i; theta_i = 0 is horizontal pointing outwards and
**positive angles turn the arm down**. The forearm joins the elbow to P_i = p + r u_i.

1. *Apply the geometry.* ``delta_elbows(robot, theta)``: the three elbow positions
   E_i = (R + r_f cos theta_i) u_i - r_f sin theta_i e_z, shape (3, 3), one row per arm.
2. *Derive the inverse kinematics step by step.* ``delta_ik(robot, p)``: the actuator
   angles (3,) for the effector position p. For arm i write the effector joint relative to
   the motor axis, d = P_i - R u_i, as a = d . u_i, b = d . t_i, c = d . e_z. The forearm
   length gives |E_i - P_i| = r_e, i.e. a cos(theta) - c sin(theta) = k with
   k = (a^2 + b^2 + c^2 + r_f^2 - r_e^2) / (2 r_f). With rho = sqrt(a^2 + c^2) and
   psi = atan2(-c, a): theta = psi +- arccos(k / rho). Take the root with the elbow out
   (the larger cos theta), and wrap to (-pi, pi].
3. *The unreachable goal.* ``delta_reachable(robot, p)``: True when p lies below the base
   plane (z < 0: the effector hangs under the base; the mirror point above it does not
   count) and every arm can reach p, i.e. |k| <= rho for all three arms (the sheet: for
   parallel robots the inverse kinematics is the easy direction; it also tells you the
   workspace).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["delta_elbows", "delta_ik", "delta_reachable"]


def delta_elbows(robot: Any, theta: ArrayLike) -> NDArray[np.float64]:
    """Exercise 1: the elbow positions (3, 3) for the actuator angles theta (rad)."""
    raise NotImplementedError("your turn: exercise 1, delta_elbows")


def delta_ik(robot: Any, p: ArrayLike) -> NDArray[np.float64]:
    """Exercise 2: the actuator angles (3,) in rad, elbow out, for the effector at p (m)."""
    raise NotImplementedError("your turn: exercise 2, delta_ik")


def delta_reachable(robot: Any, p: ArrayLike) -> bool:
    """Exercise 3: whether p is below the base plane (z < 0) and all three arms can reach
    it."""
    raise NotImplementedError("your turn: exercise 3, delta_reachable")
