"""Data of the parallel-robot exercises: a Delta robot, angles and positions, from a seed."""

from __future__ import annotations

from typing import Any

import numpy as np

from robotik.errors import UnreachablePoseError
from robotik.parallel import DeltaRobot

__all__ = ["make_variant"]


def make_variant(seed: int | None) -> dict[str, Any]:
    """Delta dimensions (m) and two triples of actuator angles (rad) that assemble.

    Examples
    --------
    >>> make_variant(None)["dimensions"]
    [0.2, 0.05, 0.3, 0.8]
    """
    if seed is None:
        return {"dimensions": [0.2, 0.05, 0.3, 0.8],
                "theta": np.deg2rad([[20.0, 30.0, 40.0], [-10.0, 45.0, 5.0]]).tolist()}
    rng = np.random.default_rng(seed)
    R = float(rng.uniform(0.1, 0.3))
    dims = [round(R, 3), round(float(rng.uniform(0.02, 0.08)), 3),
            round(float(rng.uniform(0.2, 0.4)), 3), round(float(rng.uniform(0.6, 1.0)), 3)]
    theta = rng.uniform(-0.3, 0.9, (2, 3)).round(3)
    robot = DeltaRobot(*dims)
    for k in range(len(theta)):
        # a wide base with short forearms cannot assemble every triple (about 1 seed in
        # 200): draw that row again, so that exercises 2 and 3 have a pose to grade
        while not _assembles(robot, theta[k]):
            theta[k] = rng.uniform(-0.3, 0.9, 3).round(3)
    return {"dimensions": dims, "theta": theta.tolist()}


def _assembles(robot: DeltaRobot, theta: np.ndarray) -> bool:
    """Whether the arms at ``theta`` meet in an effector position the robot can reach."""
    try:
        p = robot.forward_kinematics(theta)
    except UnreachablePoseError:
        return False
    return bool(robot.reachable(p))
