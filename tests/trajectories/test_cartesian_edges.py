"""Review of edge cases of Cartesian lines: tiny rotations, half turns, bad poses."""

from __future__ import annotations

import numpy as np
import pytest

import robotik.rotations as rot
from robotik.kinematics import cartesian_path
from robotik.models import irb1100
from robotik.trajectories import cartesian_line


@pytest.fixture(scope="module")
def robot():  # type: ignore[no-untyped-def]
    return irb1100()


@pytest.fixture(scope="module")
def T0(robot):  # type: ignore[no-untyped-def]
    return robot.forward_kinematics(np.deg2rad([0, 10, -20, 0, 40, 0]))


@pytest.mark.parametrize("angle", [1e-9, 1e-7, 1e-6])
def test_cartesian_tiny_pure_rotation_timed_by_its_true_angle(robot, T0, angle):  # type: ignore[no-untyped-def]
    # rest-to-rest triangle in s: duration 2 sqrt(theta / alpha_max); acos lost the angle
    T1 = T0.copy()
    T1[:3, :3] = T0[:3, :3] @ rot.rot_z(angle)
    traj = cartesian_line(robot, T0, T1, v_max=0.1, a_max=0.5, omega_max=1.0,
                          alpha_max=2.0)
    assert traj.duration == pytest.approx(2.0 * np.sqrt(angle / 2.0), rel=1e-6)


@pytest.mark.parametrize("axis", [[0, 0, 1], [1, 0, 0], [1, 1, 0]])
def test_cartesian_path_refuses_a_half_turn(robot, T0, axis):  # type: ignore[no-untyped-def]
    T1 = T0.copy()
    T1[:3, :3] = T0[:3, :3] @ rot.matrix_from_axis_angle(axis, np.pi)
    T1[0, 3] += 0.05
    with pytest.raises(ValueError, match="half turn"):
        cartesian_path(robot, T0, T1, 41)
    with pytest.raises(ValueError, match="half turn"):
        cartesian_line(robot, T0, T1, v_max=0.1, a_max=0.5, omega_max=1.0, alpha_max=2.0)


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_cartesian_path_just_short_of_a_half_turn_takes_the_short_way(robot, T0, sign):  # type: ignore[no-untyped-def]
    angle = sign * (np.pi - 1e-9)
    T1 = T0.copy()
    T1[:3, :3] = T0[:3, :3] @ rot.rot_z(angle)
    path = cartesian_path(robot, T0, T1, 41)
    R_mid = T0[:3, :3].T @ path.T[20, :3, :3]
    np.testing.assert_allclose(R_mid, rot.rot_z(angle / 2), atol=1e-9)


def test_cartesian_line_rejects_a_bad_bottom_row(robot, T0):  # type: ignore[no-untyped-def]
    T1 = T0.copy()
    T1[3, 0] = 0.5                  # same rotation and position: was "the same pose"
    with pytest.raises(ValueError, match="bottom row"):
        cartesian_line(robot, T0, T1, v_max=0.1, a_max=0.5)
