"""strict analytic IK on a target that is rigid only to 1e-7 says why no branch is accurate."""

from __future__ import annotations

import numpy as np
import pytest

from robotik.errors import UnreachablePoseError
from robotik.kinematics import analytic_inverse_kinematics
from robotik.models import irb1100
from robotik.rotations import project_to_rotation


def test_a_rounded_rotation_block_is_named_with_the_best_error_and_the_repair() -> None:
    robot = irb1100()
    T = robot.forward_kinematics(np.deg2rad([20.0, 25.0, -15.0, 30.0, 50.0, 10.0]))
    T[:3, :3] = np.round(T[:3, :3], 7)  # rigid to ~1e-7: accepted, but met by no branch
    sols = analytic_inverse_kinematics(robot, T)
    assert not sols.valid.any() and set(sols.status.tolist()) == {"inaccurate"}
    best = float(np.min(sols.error))
    assert 1e-9 < best < 1e-7
    with pytest.raises(UnreachablePoseError, match=(
            rf"inaccurate: the forward kinematics of every configuration misses the pose by "
            rf"more than tol = 1e-09 \(by {best:.3g} at best\); a target whose rotation "
            rf"block is not orthonormal .*project_to_rotation, or a larger tol")):
        analytic_inverse_kinematics(robot, T, strict=True)
    # the repair the message names gives all eight configurations
    T[:3, :3] = project_to_rotation(T[:3, :3])
    assert analytic_inverse_kinematics(robot, T, strict=True).valid.sum() == 8
