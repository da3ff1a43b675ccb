"""Robot dynamics: the reference solution."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["drive_acceleration", "drive_force", "gravity_torques_2r"]

GRAVITY = 9.81


def drive_force(m: float, f_v: float, f_c: float, g: float, a: ArrayLike,
                v: ArrayLike) -> NDArray[np.float64]:
    """Exercise 1: F = m a + f_v v + f_c sign(v) + g; friction opposes the motion.

    >>> drive_force(10.0, 2.0, 5.0, 0.0, 1.0, 0.5)
    array(16.)
    """
    acc, vel = np.asarray(a, dtype=np.float64), np.asarray(v, dtype=np.float64)
    return np.asarray(m * acc + f_v * vel + f_c * np.sign(vel) + g, dtype=np.float64)


def drive_acceleration(m: float, f_v: float, f_c: float, g: float, F: float,
                       v: float) -> float:
    """Exercise 2: the sheet's direct dynamics, with sticking at v = 0.

    At v = 0 the Coulomb force is not f_c sign(0) = 0 but any value in [-f_c, f_c] that
    holds the drive: it stays at rest while |F - g| <= f_c and starts against -f_c
    sign(F - g) otherwise.

    >>> drive_acceleration(10.0, 2.0, 5.0, 0.0, 4.0, 0.0)     # 4 N < 5 N: it sticks
    0.0
    >>> drive_acceleration(10.0, 2.0, 5.0, 0.0, 15.0, 0.0)    # breaks away
    1.0
    """
    if v != 0.0:
        return float((F - f_v * v - f_c * np.sign(v) - g) / m)
    net = F - g
    if abs(net) <= f_c:
        return 0.0
    return float((net - f_c * np.sign(net)) / m)


def gravity_torques_2r(q: ArrayLike, l1: float, l2: float, m1: float,
                       m2: float) -> NDArray[np.float64]:
    """Exercise 3: G = dV/dq with V = g (m1 y_c1 + m2 y_c2) (potential energy).

    y_c1 = l1 s1 / 2 and y_c2 = l1 s1 + l2 s12 / 2, so G1 = g ((m1 / 2 + m2) l1 c1 +
    m2 l2 c12 / 2) and G2 = g m2 l2 c12 / 2.

    >>> gravity_torques_2r([np.pi / 2, 0.0], 1.0, 1.0, 1.0, 1.0).round(12)   # hanging up
    array([0., 0.])
    """
    q1, q2 = np.asarray(q, dtype=np.float64)
    c1, c12 = np.cos(q1), np.cos(q1 + q2)
    return np.array([GRAVITY * ((m1 / 2 + m2) * l1 * c1 + m2 * l2 * c12 / 2),
                     GRAVITY * m2 * l2 * c12 / 2])
