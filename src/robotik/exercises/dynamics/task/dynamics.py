"""Robot dynamics: the linear drive with friction, and gravity torques of an arm.

Fill in the three functions (replace each ``raise NotImplementedError``). SI units: kg, m,
s, N. The sheet's drive: F = m a + f_v v + f_c sign(v) + g, with viscous friction f_v,
Coulomb friction f_c and the weight (load force) g.

1. *Inverse dynamics.* ``drive_force(m, f_v, f_c, g, a, v)``: the force F for the motion
   (a, v); a and v may be arrays.
2. *Direct dynamics and Coulomb friction at v = 0.* ``drive_acceleration(m, f_v, f_c, g, F,
   v)``: the acceleration a for the force F at speed v (scalars). While moving, the
   sheet's a = (F - f_v v - f_c sign(v) - g) / m. At rest (v = 0) static friction holds
   the drive as long as |F - g| <= f_c (then a = 0); otherwise it starts to move in the
   direction of F - g, and friction acts against that direction.
3. *Gravity torques.* ``gravity_torques_2r(q, l1, l2, m1, m2)``: G(q) (2,) of a planar 2R arm
   in a vertical plane (gravity 9.81 m/s^2 along -y, joints about z) whose links are
   uniform rods (centre of mass in the middle of each link).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["drive_acceleration", "drive_force", "gravity_torques_2r"]


def drive_force(m: float, f_v: float, f_c: float, g: float, a: ArrayLike,
                v: ArrayLike) -> NDArray[np.float64]:
    """Exercise 1: the drive force F (N) for the acceleration a and velocity v."""
    raise NotImplementedError("your turn: exercise 1, drive_force")


def drive_acceleration(m: float, f_v: float, f_c: float, g: float, F: float,
                       v: float) -> float:
    """Exercise 2: the acceleration (m/s^2) for the force F at velocity v, sticking at v = 0."""
    raise NotImplementedError("your turn: exercise 2, drive_acceleration")


def gravity_torques_2r(q: ArrayLike, l1: float, l2: float, m1: float,
                       m2: float) -> NDArray[np.float64]:
    """Exercise 3: the gravity torques G(q) (N m) of the vertical planar 2R arm."""
    raise NotImplementedError("your turn: exercise 3, gravity_torques_2r")
