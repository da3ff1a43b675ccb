"""cartesian_path: straight lines in one configuration, stopped at singularities."""

from __future__ import annotations

import numpy as np
import pytest

from robotik.errors import SingularityError, UnreachablePoseError
from robotik.kinematics import CartesianPath, cartesian_path, confdata_from_joints
from robotik.models import irb1100
from robotik.rotations import quaternion_from_matrix
from robotik.transforms import rot_z


@pytest.fixture(scope="module")
def robot():
    return irb1100()


def _fk(robot, deg):
    return robot.forward_kinematics(np.deg2rad(deg))


def test_regular_line_is_straight_and_in_one_configuration(robot) -> None:
    T0 = _fk(robot, [10, 10, -20, 30, 40, 20])
    T1 = _fk(robot, [-20, 25, -35, 10, 60, -30])
    path = cartesian_path(robot, T0, T1, 51)
    assert isinstance(path, CartesianPath) and path.success and path.step is None
    F = robot.forward_kinematics(path.q)
    np.testing.assert_allclose(F, path.T, atol=1e-9)
    # positions on the segment, evenly spaced
    p = path.T[:, :3, 3]
    np.testing.assert_allclose(p, (1 - path.s)[:, None] * T0[:3, 3] + path.s[:, None] * T1[:3, 3],
                               atol=1e-15)
    np.testing.assert_allclose(path.T[0], T0, atol=1e-12)
    np.testing.assert_allclose(path.T[-1], T1, atol=1e-12)
    # orientation: slerp = constant angular step
    quats = quaternion_from_matrix(path.T[:, :3, :3])
    steps = 2 * np.arccos(np.clip(np.abs(np.sum(quats[1:] * quats[:-1], -1)), -1, 1))
    np.testing.assert_allclose(steps, steps[0], atol=1e-7)
    # one configuration throughout and continuous joints
    cfx = confdata_from_joints(robot.opw_parameters, path.q)[:, 3]
    assert np.all(cfx == path.cfx)
    assert np.abs(np.diff(path.q, axis=0)).max() < 0.1
    assert np.all(robot.within_limits(path.q))


def test_path_close_to_the_wrist_singularity_raises_with_step(robot) -> None:
    qa = np.deg2rad([10, 20, -30, 30, 20, 40])
    qb = qa.copy()
    qb[4] = -qb[4]  # the same pose as q5 = +20 deg with q4 and q6 turned by half a turn
    Ta, Tb = robot.forward_kinematics(qa), robot.forward_kinematics(qb)
    with pytest.raises(SingularityError, match=r"step 19 to step 20 of 41 .* close to the "
                                               r"wrist singularity"):
        cartesian_path(robot, Ta, Tb, 41)
    path = cartesian_path(robot, Ta, Tb, 41, on_failure="report")
    assert not path.success and path.singularity == "wrist" and path.step == 20
    # the line passes |sin q5| = 0.0037 from the singular set, it does not cross it: no
    # configuration change is needed, the joints are continuous in cfx 0
    assert path.cfx == 0 and path.cfx_after is None
    assert "without crossing it" in path.message
    assert np.isnan(path.q[20:]).all() and not np.isnan(path.q[:20]).any()
    assert path.factors[20, 0] < 0.01  # |sin q5| at the middle
    fine = cartesian_path(robot, Ta, Tb, 401)  # more steps: the same line succeeds in cfx 0
    assert fine.success and fine.cfx == 0 and np.nanmin(fine.factors[:, 0]) > 3e-3
    np.testing.assert_allclose(np.rad2deg(fine.q[-1]), [10, 20, -30, 210, 20, -140],
                               atol=1e-9)
    np.testing.assert_allclose(robot.forward_kinematics(fine.q[-1]), Tb, atol=1e-12)


def test_path_through_axis_1_is_a_shoulder_singularity(robot) -> None:
    Ta = _fk(robot, [0, -20, -40, 0, 60, 0])
    wc = Ta[:3, 3] - 0.064 * Ta[:3, 2]
    Tb = Ta.copy()
    Tb[0, 3] -= 2 * wc[0]  # the wrist centre moves straight across axis 1
    path = cartesian_path(robot, Ta, Tb, 41, on_failure="report")
    assert not path.success and path.singularity == "shoulder"
    assert path.step == 20
    assert path.cfx_after == path.cfx ^ 4  # the wrist centre goes behind axis 1
    with pytest.raises(SingularityError, match="shoulder"):
        cartesian_path(robot, Ta, Tb, 41)


def test_elbow_singularity_and_reach(robot) -> None:
    T0 = _fk(robot, [0, 10, -20, 0, 40, 0])
    far = T0.copy()
    far[0, 3] += 0.5  # beyond the reach
    with pytest.raises(UnreachablePoseError, match="out of reach in configuration cfx 0"):
        cartesian_path(robot, T0, far, 21)
    # stop exactly at the stretched arm: the last step is elbow-singular. The line reaches
    # the singular set without crossing it (both elbow configurations meet there: the
    # analytic IK merges cfx 2 into cfx 0), so no configuration change is reported, as for
    # the reversed line that starts there
    q_str = np.deg2rad([0, 10, -88.0908, 0, 40, 0])
    q_str[2] = -np.pi / 2 - np.arctan2(-0.010, 0.300)
    T_str = robot.forward_kinematics(q_str)
    path = cartesian_path(robot, T0, T_str, 11, on_failure="report")
    assert path.singularity == "elbow" and path.step == 10 and not path.success
    assert path.cfx_after is None and "configuration change" not in path.message
    assert "ends at the elbow singularity (step 10 of 11" in path.message
    back = cartesian_path(robot, T_str, T0, 11, cfx=path.cfx, on_failure="report")
    assert back.singularity == "elbow" and back.step == 0 and back.cfx_after is None


def test_explicit_configuration_and_q_start(robot) -> None:
    q0 = np.deg2rad([20, 70.303, -146.182, 29.756, 97.195, 92.436])  # cfx 2 (elbow down)
    T0 = robot.forward_kinematics(q0)
    T1 = T0.copy()
    T1[2, 3] += 0.05
    path = cartesian_path(robot, T0, T1, 11, q_start=q0)
    assert path.cfx == 2 and path.success
    # the start pose is reproduced (slerp at s = 0 rounds it) in q_start's own copies
    np.testing.assert_allclose(path.q[0], q0, atol=1e-12)
    forced = cartesian_path(robot, T0, T1, 11, cfx=0)
    assert forced.cfx == 0 and forced.success
    assert confdata_from_joints(robot.opw_parameters, forced.q[0])[3] == 0


def test_joint_limit_on_the_way(robot) -> None:
    # turning the TCP about the vertical axis winds q6 beyond its 400 deg range
    q0 = np.deg2rad([0, 10, -20, 0, 0.0, 350])
    q0[4] = np.deg2rad(90)  # tool pointing down: q6 turns the tool about the vertical
    T0 = robot.forward_kinematics(q0)
    T1 = T0 @ rot_z(np.deg2rad(100))  # q6 + 100 deg (the flange z is axis 6), beyond range
    with pytest.raises(UnreachablePoseError, match="joint 6 leaves its range"):
        cartesian_path(robot, T0, T1, 21, q_start=q0)


def test_invalid_arguments(robot) -> None:
    T = np.eye(4)
    with pytest.raises(ValueError, match="n_steps"):
        cartesian_path(robot, T, T, 1)
    with pytest.raises(ValueError, match="cfx"):
        cartesian_path(robot, _fk(robot, [0] * 6), _fk(robot, [0] * 6), 3, cfx=8)
    with pytest.raises(ValueError, match="on_failure"):
        cartesian_path(robot, T, T, 3, on_failure="ignore")  # type: ignore[arg-type]
    from robotik.models import planar

    with pytest.raises(ValueError, match="opw_parameters"):
        cartesian_path(planar([0.5, 0.4]), T, T, 3)


def test_q_start_must_match_the_start_pose_and_cfx(robot) -> None:
    q0 = np.deg2rad([20, 70.303, -146.182, 29.756, 97.195, 92.436])  # cfx 2
    T0 = robot.forward_kinematics(q0)
    T1 = T0.copy()
    T1[2, 3] += 0.05
    # joint angles of another pose are not silently replaced by the start pose's solution
    with pytest.raises(ValueError, match="q_start to reach T_start"):
        cartesian_path(robot, T0, T1, 11, q_start=np.zeros(6))
    # a configuration that contradicts q_start is not silently preferred
    with pytest.raises(ValueError, match="q_start in configuration cfx 0, got cfx 2"):
        cartesian_path(robot, T0, T1, 11, q_start=q0, cfx=0)
    assert cartesian_path(robot, T0, T1, 11, q_start=q0, cfx=2).cfx == 2
    for bad in (True, 1.5, -1):
        with pytest.raises(ValueError, match=r"cfx in 0\.\.7"):
            cartesian_path(robot, T0, T1, 11, cfx=bad)
    for bad in (2.5, "11", 1):
        with pytest.raises(ValueError, match="n_steps to be an integer >= 2"):
            cartesian_path(robot, T0, T1, bad)
    with pytest.raises(ValueError, match=r"T_start and T_goal with shape \(4, 4\)"):
        cartesian_path(robot, np.stack([T0, T0]), T1, 11)


def test_tool_and_base_are_removed(robot) -> None:
    from robotik.transforms import trans_z

    mounted = robot.with_tool(trans_z(0.12)).with_base(trans_z(0.3))
    q0 = np.deg2rad([10, 10, -20, 30, 40, 20])
    T0 = mounted.forward_kinematics(q0)
    T1 = T0.copy()
    T1[0, 3] -= 0.05
    path = cartesian_path(mounted, T0, T1, 11, q_start=q0)
    assert path.success
    np.testing.assert_allclose(mounted.forward_kinematics(path.q), path.T, atol=1e-9)
    np.testing.assert_allclose(path.q[0], q0, atol=1e-9)
