"""JointTrajectory itself, via points, splines, Cartesian lines and time-optimal scaling."""

from __future__ import annotations

import numpy as np
import pytest
import toppra
import toppra.algorithm
import toppra.constraint
from scipy.interpolate import CubicSpline

from robotik.errors import SingularityError
from robotik.models import irb1100
from robotik.trajectories import (
    JointTrajectory,
    cartesian_line,
    concatenate,
    quintic,
    spline,
    time_optimal,
    trapezoidal,
    via_points,
)

from .test_trajectories_profiles import one_sided


def test_sample_is_the_same_for_scalars_vectors_and_any_order(rng) -> None:
    traj = trapezoidal(rng.uniform(-1, 1, 3), rng.uniform(-1, 1, 3), v_max=1.0, a_max=3.0)
    t = rng.uniform(-0.5, traj.duration + 0.5, 200)
    q, qd, qdd = traj.sample(t)
    assert q.shape == qd.shape == qdd.shape == (200, 3)
    for k in range(0, 200, 17):
        one = traj.sample(float(t[k]))
        for a, b in zip(one, (q[k], qd[k], qdd[k]), strict=True):
            np.testing.assert_allclose(a, b, atol=1e-14)
    # before the start and after the end the trajectory rests at its end points
    out = t > traj.duration
    np.testing.assert_allclose(q[out], np.broadcast_to(traj.q[-1], q[out].shape), atol=1e-12)
    assert np.all(qd[out] == 0) and np.all(qdd[t < 0] == 0)
    # the grid samples agree with sample()
    np.testing.assert_allclose(traj.sample(traj.t)[0], traj.q)
    steps = np.diff(traj.t)
    assert np.all(steps <= 1e-3) and np.ptp(steps) < 1e-12
    assert traj.resample(0.25).t[-1] == traj.duration


def test_derivatives_are_the_derivatives(rng) -> None:
    traj = quintic(rng.uniform(-1, 1, 2), rng.uniform(-1, 1, 2), 1.3, qd0=[0.5, -0.2])
    t, h = np.linspace(0.1, 1.2, 12), 1e-6
    q_hi, qd_hi, qdd_hi = traj.sample(t + h)
    q_lo, qd_lo, qdd_lo = traj.sample(t - h)
    _, qd, qdd = traj.sample(t)
    np.testing.assert_allclose((q_hi - q_lo) / (2 * h), qd, atol=1e-8)
    np.testing.assert_allclose((qd_hi - qd_lo) / (2 * h), qdd, atol=1e-7)
    np.testing.assert_allclose((qdd_hi - qdd_lo) / (2 * h), traj.jerk(t), atol=1e-6)


def test_construction_checks_continuity_and_shapes() -> None:
    with pytest.raises(ValueError, match="continuous position, got a jump of 1 for joint 1"):
        JointTrajectory([0.0, 1.0, 2.0], [[[0.0], [0.0]], [[1.0], [0.0]]])
    with pytest.raises(ValueError, match="continuous velocity"):
        JointTrajectory([0.0, 1.0, 2.0], [[[0.0], [0.0]], [[0.0], [1.0]]])
    with pytest.raises(ValueError, match="non-decreasing breaks"):
        JointTrajectory([1.0, 0.0], [[[0.0]]])
    with pytest.raises(ValueError, match=r"coefficients with shape \(1, d \+ 1, n\)"):
        JointTrajectory([0.0, 1.0], np.zeros((2, 1, 1)))
    with pytest.raises(ValueError, match="jerk of this trapezoidal is not defined"):
        trapezoidal(0.0, 1.0, v_max=1.0, a_max=1.0).jerk([0.1])
    assert "quintic: 2 joints, 1 s" in repr(quintic([0, 0], [1, 1], 1.0))


def test_concatenation_joins_in_time_and_refuses_gaps() -> None:
    a, b = quintic(0.0, 1.0, 1.0), trapezoidal(1.0, -1.0, v_max=2.0, a_max=4.0)
    both = concatenate(a, b)
    assert both.duration == pytest.approx(a.duration + b.duration)
    t = np.array([0.3, 1.0 + 0.4])
    np.testing.assert_allclose(both.sample(t)[0][:, 0],
                               [a.sample(0.3)[0][0], b.sample(0.4)[0][0]], atol=1e-12)
    assert both.then(quintic(-1.0, 0.0, 1.0)).duration == pytest.approx(both.duration + 1)
    with pytest.raises(ValueError, match="start with the position where trajectory 1 ends"):
        concatenate(a, quintic(0.5, 0.0, 1.0))
    with pytest.raises(ValueError, match="start with the velocity"):
        concatenate(quintic(0.0, 1.0, 1.0, qd1=1.0), quintic(1.0, 0.0, 1.0))
    with pytest.raises(ValueError, match="with 1 joints, got 2"):
        concatenate(a, quintic([1.0, 1.0], [0.0, 0.0], 1.0))


def test_via_points_keep_the_limits_and_end_exactly(rng) -> None:
    for _ in range(30):
        P = np.cumsum(rng.uniform(-1, 1, (rng.integers(2, 7), 4)), axis=0)
        v, a = rng.uniform(0.2, 2.0, 4), rng.uniform(0.5, 10.0, 4)
        traj = via_points(P, v_max=v, a_max=a, blend=rng.choice([0.0, 0.2]))
        assert np.all(np.abs(one_sided(traj, 1)) <= v * (1 + 1e-9))
        assert np.all(np.abs(one_sided(traj, 2)) <= a * (1 + 1e-9))
        q, qd, _ = traj.sample([0.0, traj.duration])
        np.testing.assert_allclose(q, P[[0, -1]], atol=1e-12)
        np.testing.assert_allclose(qd, 0.0, atol=1e-12)
    # a via point is passed at t_b |dv| / 8: two unit-speed legs at a right angle,
    # |dv| = sqrt(2), t_b = 1 / a_max = 0.25 s
    traj = via_points([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]], v_max=1.0, a_max=4.0)
    q = traj.sample(np.linspace(0, traj.duration, 20001))[0]
    gap = np.linalg.norm(q - [1.0, 0.0], axis=1).min()
    assert gap == pytest.approx(0.25 * np.sqrt(2) / 8, rel=1e-6)


def test_spline_is_scipys_cubic_spline(rng) -> None:
    times = np.cumsum(rng.uniform(0.2, 1.0, 6))
    P = rng.uniform(-1, 1, (6, 3))
    for bc in ("clamped", "natural", "not-a-knot"):
        traj = spline(times, P, bc_type=bc)
        ref = CubicSpline(times, P, bc_type=bc)
        t = np.linspace(times[0], times[-1], 101)
        q, qd, qdd = traj.sample(t)
        np.testing.assert_allclose(q, ref(t), atol=1e-12)
        np.testing.assert_allclose(qd, ref(t, 1), atol=1e-11)
        np.testing.assert_allclose(qdd, ref(t, 2), atol=1e-10)
        assert traj.qddd is not None
    with pytest.raises(ValueError, match="bc_type in"):
        spline(times, P, bc_type="clamp")
    with pytest.raises(ValueError, match="strictly increasing times"):
        spline(times[::-1], P)


def toppra_duration(waypoints, vlim, alim, gridpoints=None) -> float:
    path = toppra.SplineInterpolator(np.linspace(0, 1, len(waypoints)), waypoints)
    cons = [toppra.constraint.JointVelocityConstraint(vlim),
            toppra.constraint.JointAccelerationConstraint(alim)]
    algo = toppra.algorithm.TOPPRA(cons, path, gridpoints=gridpoints,
                                   parametrizer="ParametrizeConstAccel")
    return float(algo.compute_trajectory(0, 0).duration)


def test_time_optimal_matches_toppra(rng) -> None:
    """Within 1 % of toppra, on its own grid and on the same grid. On the same grid robotik's
    duration is >= toppra's (minus 1e-9 relative), not equal to it: toppra imposes the
    limits at the grid points only and exceeds them in between (its speed by 1 % and more
    at n_grid = 1000), robotik keeps them on the whole path, which costs it ~3e-5 here (it
    agreed with toppra to 2e-5 when it too imposed them at the grid points only)."""
    for _ in range(3):
        wp = rng.uniform(-1, 1, (5, 6))
        vlim, alim = rng.uniform(0.5, 2.0, 6), rng.uniform(1.0, 5.0, 6)
        ours = time_optimal(None, wp, qd_max=vlim, qdd_max=alim)
        # the target: within 1 % of toppra with its own grid
        assert ours.duration == pytest.approx(toppra_duration(wp, vlim, alim), rel=0.01)
        grid = np.unique(np.concatenate([np.linspace(0, 1, 1001), np.linspace(0, 1, 5)]))
        same_grid = toppra_duration(wp, vlim, alim, grid)
        assert ours.duration >= same_grid * (1 - 1e-9)
        assert ours.duration == pytest.approx(same_grid, rel=0.01)
        q, qd, _ = ours.sample([0.0, ours.duration])
        np.testing.assert_allclose(q, wp[[0, -1]], atol=1e-12)
        np.testing.assert_allclose(qd, 0.0, atol=1e-12)
        # the limits hold up to the discretisation error between grid points
        _, qd, qdd = ours.sample(np.linspace(0, ours.duration, 5001))
        assert np.all(np.abs(qd) <= vlim * 1.001)
        assert np.all(np.abs(qdd) <= alim * 1.001)


def test_time_optimal_takes_a_robot_or_a_pair_of_limits() -> None:
    robot = irb1100()
    path = quintic(np.zeros(6), np.deg2rad([30, 20, -20, 40, 30, 60]), 1.0)
    fast = time_optimal(robot, path, qdd_max=1000.0)
    peak = np.abs(fast.sample(np.linspace(0, fast.duration, 2001))[1]).max(axis=0)
    assert np.any(peak > 0.98 * robot.velocity_limits)  # some joint reaches its limit
    pair = time_optimal((robot.velocity_limits, 1000.0), path)
    assert pair.duration == pytest.approx(fast.duration, rel=1e-12)
    with pytest.raises(ValueError, match="either as robot_or_limits"):
        time_optimal((1.0, 1.0), path, qd_max=1.0)
    with pytest.raises(TypeError, match="SerialRobot, a pair"):
        time_optimal("ur5", path, qd_max=1.0, qdd_max=1.0)
    with pytest.raises(ValueError, match="Expected qdd_max"):
        time_optimal(robot, path)


def test_cartesian_line_stays_on_the_line_within_the_speed_limit() -> None:
    robot = irb1100()
    T0 = robot.forward_kinematics(np.deg2rad([0, 10, -20, 0, 40, 0]))
    T1 = T0.copy()
    T1[:3, 3] += [0.05, 0.1, -0.05]
    for j_max in (None, 5.0):
        traj = cartesian_line(robot, T0, T1, v_max=0.2, a_max=1.0, j_max=j_max)
        T = robot.forward_kinematics(traj.q)
        p0, d = T0[:3, 3], T1[:3, 3] - T0[:3, 3]
        off = (T[:, :3, 3] - p0) - np.outer((T[:, :3, 3] - p0) @ d / (d @ d), d)
        assert np.abs(off).max() < 1e-6
        np.testing.assert_allclose(T[:, :3, :3], np.broadcast_to(T0[:3, :3], (len(T), 3, 3)),
                                   atol=1e-6)
        np.testing.assert_allclose(T[-1], T1, atol=1e-9)
        speed = np.linalg.norm(np.diff(T[:, :3, 3], axis=0), axis=1) / np.diff(traj.t)
        assert speed.max() == pytest.approx(0.2, rel=1e-3)
    wrist_flip = robot.forward_kinematics(np.deg2rad([0, 10, -20, 0, -40, 0]))
    with pytest.raises(SingularityError, match="wrist"):
        cartesian_line(robot, T0, wrist_flip, v_max=0.2, a_max=1.0,
                       omega_max=1.0, alpha_max=5.0)
    with pytest.raises(ValueError, match="omega_max and alpha_max"):
        turn = T0.copy()
        turn[:3, :3] = turn[:3, :3] @ np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])
        cartesian_line(robot, T0, turn, v_max=0.2, a_max=1.0)


def test_trajectories_feed_the_plotting_functions_directly() -> None:
    import matplotlib.pyplot as plt

    from robotik.plotting import animate_robot, plot_trajectory

    robot = irb1100()
    traj = quintic(np.zeros(6), np.deg2rad([30, 20, -20, 0, 30, 0]), 1.0)
    art = plot_trajectory(traj, robot=robot)
    assert len(art.axes) == 3
    np.testing.assert_allclose(art.lines[1][0].get_ydata(), traj.qd[:, 0])
    anim = animate_robot(robot, traj.resample(0.1))
    assert anim.n_frames == 11
    anim.show_frame(0)  # rendered once, so matplotlib does not warn on deletion
    with pytest.raises(ValueError, match="Expected q \\(joint values\\)"):
        plot_trajectory(np.linspace(0, 1, 5))
    plt.close("all")
