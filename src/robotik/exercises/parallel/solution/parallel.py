"""Parallel robots: the reference solution."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["delta_elbows", "delta_ik", "delta_reachable"]

PHI = np.deg2rad([0.0, 120.0, 240.0])


def _arm_terms(robot: Any, p: ArrayLike) -> tuple[NDArray[np.float64], ...]:
    """a, c, k and rho of the three arms (step 1 and 2 of the derivation)."""
    u = np.column_stack([np.cos(PHI), np.sin(PHI), np.zeros(3)])
    t = np.column_stack([-np.sin(PHI), np.cos(PHI), np.zeros(3)])
    d = np.asarray(p, dtype=np.float64) + robot.effector_radius * u - robot.base_radius * u
    a, b, c = np.sum(d * u, axis=1), np.sum(d * t, axis=1), d[:, 2]
    rf, re = robot.upper_arm, robot.forearm
    k = (a * a + b * b + c * c + rf * rf - re * re) / (2.0 * rf)
    return a, c, k, np.hypot(a, c)


def delta_elbows(robot: Any, theta: ArrayLike) -> NDArray[np.float64]:
    """Exercise 1: E_i = (R + r_f cos theta_i) u_i - r_f sin theta_i e_z.

    >>> from robotik.parallel import DeltaRobot
    >>> delta_elbows(DeltaRobot(0.2, 0.05, 0.3, 0.8), np.zeros(3))[0] + 0.0
    array([0.5, 0. , 0. ])
    """
    th = np.asarray(theta, dtype=np.float64)
    radial = robot.base_radius + robot.upper_arm * np.cos(th)
    return np.column_stack([radial * np.cos(PHI), radial * np.sin(PHI),
                            -robot.upper_arm * np.sin(th)])


def delta_ik(robot: Any, p: ArrayLike) -> NDArray[np.float64]:
    """Exercise 2: theta_i = psi_i +- arccos(k_i / rho_i), the root with the larger cos.

    >>> from robotik.parallel import DeltaRobot
    >>> robot = DeltaRobot(0.2, 0.05, 0.3, 0.8)
    >>> theta = np.deg2rad([20.0, 30.0, 40.0])
    >>> np.rad2deg(delta_ik(robot, robot.forward_kinematics(theta))).round(9)
    array([20., 30., 40.])
    """
    a, c, k, rho = _arm_terms(robot, p)
    psi = np.arctan2(-c, a)
    spread = np.arccos(np.clip(k / rho, -1.0, 1.0))
    roots = np.stack([psi + spread, psi - spread])
    best = np.argmax(np.cos(roots), axis=0)           # elbow out: the larger cos(theta)
    theta = roots[best, np.arange(3)]
    return np.asarray((theta + np.pi) % (2.0 * np.pi) - np.pi, dtype=np.float64)


def delta_reachable(robot: Any, p: ArrayLike) -> bool:
    """Exercise 3: the effector hangs below the base (z < 0) and a solution exists for every
    arm i, |k_i| <= rho_i.

    The sheet's condition alone also accepts the mirror image of a reachable pose above the
    base plane (k and rho do not change when z changes sign); no real Delta robot gets there.

    >>> from robotik.parallel import DeltaRobot
    >>> robot = DeltaRobot(0.2, 0.05, 0.3, 0.8)
    >>> delta_reachable(robot, [0, 0, -0.7]), delta_reachable(robot, [0, 0, -2.0])
    (True, False)
    """
    _, _, k, rho = _arm_terms(robot, p)
    return bool(np.asarray(p, dtype=float)[2] < 0.0 and np.all(np.abs(k) <= rho))
