"""plot_parallel: the drawn legs have the robot's link lengths and end on its joints."""

from __future__ import annotations

import numpy as np
import pytest
from _plotting_helpers import segments3d
from matplotlib.colors import to_rgba

from robotik.errors import UnreachablePoseError
from robotik.parallel import DeltaRobot
from robotik.plotting import plot_parallel


def line_points(line) -> np.ndarray:
    return np.stack(line.get_data_3d(), axis=1)


@pytest.mark.parametrize("p", [[0.0, 0.0, -0.7], [0.05, -0.02, -0.7], [-0.1, 0.12, -0.55]])
def test_delta_arms_and_forearms_have_their_lengths(p) -> None:
    robot = DeltaRobot(0.2, 0.05, 0.3, 0.8)
    art = plot_parallel(robot, p)
    theta = robot.inverse_kinematics(p)
    np.testing.assert_allclose(art.points["theta"], theta)
    arms, forearms = segments3d(art.arms), segments3d(art.legs)
    np.testing.assert_allclose(arms[:, 0], robot.base_joints, atol=1e-15)
    np.testing.assert_allclose(arms[:, 1], robot.elbows(theta), atol=1e-15)
    np.testing.assert_allclose(forearms[:, 1], robot.effector_joints(p), atol=1e-15)
    # the laws of the mechanism: rigid upper arms and forearms
    np.testing.assert_allclose(np.linalg.norm(arms[:, 1] - arms[:, 0], axis=1), 0.3,
                               rtol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(forearms[:, 1] - forearms[:, 0], axis=1), 0.8,
                               rtol=1e-12)
    # platform triangle and its centre
    plat = line_points(art.platform)
    np.testing.assert_allclose(plat[:-1], robot.effector_joints(p), atol=1e-15)
    np.testing.assert_allclose(plat[-1], plat[0])  # closed polygon
    np.testing.assert_allclose(plat[:-1].mean(axis=0), p, atol=1e-15)
    np.testing.assert_allclose(art.frame.origins, p)
    np.testing.assert_allclose(line_points(art.base)[:-1], robot.base_joints)


def test_delta_accepts_a_transform_and_rejects_bad_poses() -> None:
    robot = DeltaRobot(0.2, 0.05, 0.3, 0.8)
    T = np.eye(4)
    T[:3, 3] = [0.0, 0.05, -0.6]
    art = plot_parallel(robot, T)
    np.testing.assert_allclose(art.frame.origins, T[:3, 3])
    with pytest.raises(UnreachablePoseError, match="outside the Delta workspace"):
        plot_parallel(robot, [0.0, 0.0, -5.0])
    with pytest.raises(ValueError, match=r"Expected pose \(effector position\) with shape"):
        plot_parallel(robot, [0.0, 0.0])
    with pytest.raises(ValueError, match="DeltaRobot or StewartPlatform"):
        plot_parallel(object(), [0.0, 0.0, -0.5])


def stewart():
    from robotik.parallel import StewartPlatform

    return StewartPlatform.hexagonal(0.5, 0.3, np.deg2rad(20), np.deg2rad(20),
                                     leg_range=(0.4, 0.9))


def tilted_pose(sp, angle: float = 0.2, dz: float = 0.0) -> np.ndarray:
    T = sp.home_pose().copy()
    c, s = np.cos(angle), np.sin(angle)
    T[:3, :3] = [[1, 0, 0], [0, c, -s], [0, s, c]]
    T[:3, 3] += [0.05, -0.03, dz]
    return T


def test_stewart_legs_are_the_inverse_kinematics_lengths() -> None:
    sp = stewart()
    T = tilted_pose(sp)
    art = plot_parallel(sp, T)
    legs = segments3d(art.legs)
    np.testing.assert_allclose(legs, sp.leg_segments(T), atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(legs[:, 1] - legs[:, 0], axis=1),
                               sp.inverse_kinematics(T), rtol=1e-12)
    np.testing.assert_allclose(art.points["lengths"], sp.inverse_kinematics(T), rtol=1e-12)
    np.testing.assert_allclose(line_points(art.platform)[:-1], sp.attachment_points(T))
    np.testing.assert_allclose(art.frame.origins, T[:3, 3])
    # triad axes along the platform's rotation columns
    d = art.frame.tips - T[:3, 3, None]
    np.testing.assert_allclose(d / np.linalg.norm(d, axis=0), T[:3, :3], atol=1e-12)
    assert art.arms is None
    # all legs within the stroke: drawn in the leg colour, none red
    red = np.array(to_rgba("tab:red"))
    assert not any(np.allclose(c, red) for c in art.legs.get_colors())


def test_stewart_legs_outside_the_stroke_are_red() -> None:
    sp = stewart()
    T = tilted_pose(sp, angle=0.0, dz=0.4)  # lifted far: legs too long
    art = plot_parallel(sp, T)
    lengths = art.points["lengths"]
    assert np.all(lengths > 0.9)
    red = np.array(to_rgba("tab:red"))
    assert all(np.allclose(c, red) for c in art.legs.get_colors())


def test_stewart_pose_must_be_one_transform() -> None:
    sp = stewart()
    with pytest.raises(ValueError, match=r"shape \(4, 4\)"):
        plot_parallel(sp, np.tile(np.eye(4), (2, 1, 1)))


def test_frame_length_must_be_positive() -> None:
    robot = DeltaRobot(0.2, 0.05, 0.3, 0.8)
    art = plot_parallel(robot, [0.0, 0.0, -0.7], frame_length=0.2)
    np.testing.assert_allclose(art.frame.tips - art.frame.origins[:, None], 0.2 * np.eye(3))
    for bad in (0.0, -0.1, np.nan):
        with pytest.raises(ValueError, match="frame_length"):
            plot_parallel(robot, [0.0, 0.0, -0.7], frame_length=bad)
