"""Every profile ends exactly at its goal, at rest with a velocity of exactly 0.

The polynomials reach the end only to rounding: a rest-to-rest quintic used to end with
velocities of about 1e-15 of either sign, and ``sign(qd)`` switched the Coulomb friction of
``inverse_dynamics`` at the last sample (the IRB 1100's first joint: +1.19 Nm one sample
before the end, -1.2 Nm at it). ``JointTrajectory(..., end=...)`` holds the exact end
position and velocity, and every profile passes its own.
"""

from __future__ import annotations

import copy
import pickle

import numpy as np
import pytest

from robotik.models import irb1100
from robotik.trajectories import (
    JointTrajectory,
    cartesian_line,
    concatenate,
    cubic,
    quintic,
    scurve,
    spline,
    time_optimal,
    trapezoidal,
    via_points,
)

Q0 = np.zeros(6)
Q1 = np.deg2rad([40.0, 30.0, -30.0, 20.0, 30.0, 45.0])


def _profiles() -> dict[str, tuple[JointTrajectory, np.ndarray]]:
    mid = 0.5 * (Q0 + Q1) + 0.1
    points = np.stack([Q0, mid, Q1])
    return {
        "cubic": (cubic(Q0, Q1, 2.0), Q1),
        "quintic": (quintic(Q0, Q1, 2.0), Q1),
        "trapezoidal duration": (trapezoidal(Q0, Q1, duration=2.0), Q1),
        "trapezoidal limits": (trapezoidal(Q0, Q1, v_max=1.3, a_max=7.0), Q1),
        "scurve": (scurve(Q0, Q1, v_max=2.0, a_max=8.0, j_max=80.0), Q1),
        "via points": (via_points(points, v_max=1.0, a_max=4.0), Q1),
        "clamped spline": (spline([0.0, 0.7, 2.0], points), Q1),
        "time optimal": (time_optimal((1.0, 4.0), points, n_grid=200), Q1),
        "concatenated": (concatenate(quintic(Q1, Q0, 1.0), cubic(Q0, Q1, 1.3)), Q1),
    }


@pytest.mark.parametrize("name", list(_profiles()))
def test_every_profile_ends_exactly_at_its_goal_at_rest(name: str) -> None:
    traj, goal = _profiles()[name]
    T = traj.breaks[-1]
    q, qd, _ = traj.sample(np.array([0.5 * T, T, T + 1.0]))
    np.testing.assert_array_equal(q[1:], [goal, goal])
    np.testing.assert_array_equal(qd[1:], np.zeros((2, 6)))
    q1, qd1, _ = traj.sample(float(T))  # the single-time path of the controllers
    np.testing.assert_array_equal(q1, goal)
    np.testing.assert_array_equal(qd1, np.zeros(6))
    np.testing.assert_array_equal(traj.q[-1], goal)  # the sample grid ends at T
    np.testing.assert_array_equal(traj.qd[-1], np.zeros(6))
    np.testing.assert_array_equal(traj.end_state, [goal, np.zeros(6)])
    # elsewhere nothing changes: the samples before the end are the polynomial's
    assert np.all(np.abs(qd[0]) > 0.0)


def test_copies_resamples_and_pickles_keep_the_exact_end() -> None:
    traj = quintic(Q0, Q1, 2.0)
    for other in (traj.resample(0.01), copy.deepcopy(traj), pickle.loads(pickle.dumps(traj))):
        np.testing.assert_array_equal(other.end, [Q1, np.zeros(6)])
        np.testing.assert_array_equal(other.qd[-1], np.zeros(6))
        assert not other.end.flags.writeable


def test_the_friction_at_the_last_sample_is_the_one_at_rest() -> None:
    # sign(0) = 0: at rest the model has no Coulomb term; a velocity of -1.8e-15 gave -f_c
    robot = irb1100()
    assert np.all(robot.chain.coulomb > 0.0)
    for traj in (quintic(Q0, Q1, 2.0), scurve(Q0, Q1, v_max=2.0, a_max=8.0, j_max=80.0)):
        tau = robot.inverse_dynamics(traj.q, traj.qd, traj.qdd)
        at_rest = robot.inverse_dynamics(Q1, np.zeros(6), traj.qdd[-1])
        np.testing.assert_allclose(tau[-1], at_rest, rtol=0.0, atol=1e-12)
        np.testing.assert_array_equal(robot.friction_torques(traj.qd[-1]), np.zeros(6))


def test_the_end_of_a_time_optimal_timing_with_an_end_speed() -> None:
    path = np.stack([Q0, 0.5 * Q1 + 0.1, Q1])
    traj = time_optimal((1.0, 4.0), path, n_grid=200, sd_end=0.5)
    q, qd, _ = traj.sample(float(traj.breaks[-1]))
    np.testing.assert_array_equal(q, Q1)
    # moving at the end: q'(1) times the end speed, to the polynomial's rounding
    assert np.all(np.abs(qd[np.abs(Q1 - 0.5 * Q1 - 0.1) > 0.1]) > 0.01)


def test_a_cartesian_line_ends_at_its_last_ik_solution_at_rest() -> None:
    robot = irb1100()
    q_a = np.deg2rad([10.0, 20.0, -10.0, 30.0, 40.0, 50.0])
    T0 = robot.forward_kinematics(q_a)
    T1 = T0.copy()
    T1[:3, 3] += [0.05, -0.03, 0.02]
    traj = cartesian_line(robot, T0, T1, v_max=0.2, a_max=1.0)
    q, qd, _ = traj.sample(float(traj.breaks[-1]))
    np.testing.assert_array_equal(qd, np.zeros(6))
    np.testing.assert_allclose(robot.forward_kinematics(q), T1, atol=1e-9)


def test_end_is_checked_against_the_polynomial() -> None:
    c = np.array([[[0.0], [1.0]]])  # q = t on [0, 1]
    traj = JointTrajectory([0.0, 1.0], c, end=[[1.0], [1.0]])
    np.testing.assert_array_equal(traj.sample([1.0, 2.0])[0][:, 0], [1.0, 1.0])
    with pytest.raises(ValueError, match=r"Expected end .* with shape \(2, 1\), got shape"):
        JointTrajectory([0.0, 1.0], c, end=[1.0, 1.0])
    with pytest.raises(ValueError, match="agree with the trajectory's velocity at t = 1 s, "
                                         "got 0 for joint 1 where the polynomial ends at 1"):
        JointTrajectory([0.0, 1.0], c, end=[[1.0], [0.0]])
    with pytest.raises(ValueError, match="agree with the trajectory's position"):
        JointTrajectory([0.0, 1.0], c, end=[[1.1], [1.0]])
    with pytest.raises(ValueError, match="end"):
        JointTrajectory([0.0, 1.0], c, end=[[np.nan], [1.0]])
    # without end, the last segment's values (the default)
    np.testing.assert_array_equal(JointTrajectory([0.0, 1.0], c).end_state, [[1.0], [1.0]])
