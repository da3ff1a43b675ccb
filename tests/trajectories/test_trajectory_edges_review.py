"""Second review of the trajectories: stationary points of a path, rounding-level lines,
checks against toppra and Ruckig at the edges."""

from __future__ import annotations

import numpy as np
import pytest
import toppra
from ruckig import InputParameter, Ruckig, Trajectory

import robotik.rotations as rot
from robotik.models import irb1100
from robotik.trajectories import (
    JointTrajectory,
    cartesian_line,
    concatenate,
    quintic,
    scurve,
    spline,
    time_optimal,
)


def dense(traj: JointTrajectory, n: int = 200001) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return traj.sample(np.linspace(0.0, traj.duration, n))


# ---------------------------------------------------------------- time_optimal
@pytest.mark.parametrize("n_grid", [100, 1000])
@pytest.mark.parametrize("corner", [False, True])
def test_time_optimal_stops_where_two_rest_to_rest_pieces_meet(n_grid: int,
                                                               corner: bool) -> None:
    # at the junction q' = q'' = 0 for every joint: its own limits left x free, and the
    # acceleration beside it was 2.26 (n_grid 100) and 2.22 (1000) times the limit, as in
    # toppra on the same grid; the timing now stops there as at a path end
    goal = [1.0, 1.0] if corner else [2.0, 0.0]
    path = concatenate(quintic([0.0, 0.0], [1.0, 0.0], 1.0), quintic([1.0, 0.0], goal, 1.0))
    traj = time_optimal(None, path, qd_max=1.0, qdd_max=1.0, n_grid=n_grid)
    q, qd, qdd = dense(traj)
    assert np.abs(qdd).max() <= 1.03  # the discretisation error at a stop (as at the ends)
    assert np.abs(qd).max() <= 1.0 + 1e-9
    np.testing.assert_allclose(q[[0, -1]], [[0.0, 0.0], goal], atol=1e-12)
    # twice the single piece (which stops at its ends) on the matching grid
    one = time_optimal(None, quintic(0.0, 1.0, 1.0), qd_max=1.0, qdd_max=1.0,
                       n_grid=n_grid // 2)
    assert traj.duration == pytest.approx(2.0 * one.duration, rel=1e-9)


def test_time_optimal_skips_a_dwell_in_the_path() -> None:
    # a constant segment (a pause in s): was "The path cannot be followed within the
    # limits: the path speed is zero on a whole interval at s = 1.998"
    there, back = quintic(0.0, 1.0, 1.0), quintic(1.0, 0.0, 1.0)
    hold = JointTrajectory([0.0, 1.0], [[[1.0]]])
    for path in (concatenate(there, hold, back), concatenate(there, hold),
                 concatenate(JointTrajectory([0.0, 0.5], [[[0.0]]]), there)):
        traj = time_optimal(None, path, qd_max=1.0, qdd_max=1.0, n_grid=600)
        q, _, qdd = dense(traj)
        np.testing.assert_allclose(q[[0, -1], 0], path.sample([0.0, path.duration])[0][:, 0],
                                   atol=1e-12)
        assert np.abs(qdd).max() <= 1.03
    # the dwell takes no time: the same as the path without it on the same grid
    with_hold = time_optimal(None, concatenate(there, hold, back), qd_max=1.0, qdd_max=1.0,
                             n_grid=600)
    without = time_optimal(None, concatenate(there, back), qd_max=1.0, qdd_max=1.0,
                           n_grid=600)
    assert with_hold.duration == pytest.approx(without.duration, rel=1e-12)
    with pytest.raises(ValueError, match=r"path that moves, got one of zero length"):
        time_optimal(None, concatenate(hold, hold), qd_max=1.0, qdd_max=1.0)


def test_time_optimal_on_a_coarse_grid_sees_every_piece() -> None:
    # n_grid = 2 put grid points only at the three rests of two quintics: "Expected a path
    # that moves, got one of zero length (it stays at q = [0.0])"
    path = concatenate(quintic(0.0, 1.0, 1.0), quintic(1.0, 2.0, 1.0))
    traj = time_optimal(None, path, qd_max=1.0, qdd_max=1.0, n_grid=2)
    q, qd, _ = traj.sample([0.0, traj.duration / 2, traj.duration])
    np.testing.assert_allclose(q[:, 0], [0.0, 1.0, 2.0], atol=1e-12)
    np.testing.assert_allclose(qd[[0, 2], 0], 0.0, atol=1e-12)
    assert 4.0 < traj.duration < 10.0  # two coarse stop-to-stop pieces (4 s is the bound)


def toppra_trajectory(waypoints, vlim, alim, n_grid):  # type: ignore[no-untyped-def]
    grid = np.unique(np.concatenate([np.linspace(0, 1, n_grid + 1),
                                     np.linspace(0, 1, len(waypoints))]))
    path = toppra.SplineInterpolator(np.linspace(0, 1, len(waypoints)), waypoints)
    cons = [toppra.constraint.JointVelocityConstraint(vlim),
            toppra.constraint.JointAccelerationConstraint(alim)]
    return toppra.algorithm.TOPPRA(cons, path, gridpoints=grid,
                                   parametrizer="ParametrizeConstAccel").compute_trajectory(0, 0)


@pytest.mark.parametrize(("waypoints", "vlim", "alim"), [
    ([[0.0, 0.0], [1.0, 1.0], [0.0, 0.0]], 1.0, 1.0),            # a cusp: both turn back
    ([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]], 1.0, 1.0),            # a corner
    ([[0.0], [1.0], [1.0], [2.0]], 1.0, 1.0),                    # a repeated waypoint
    ([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]], [1.0, 1e-3], [1.0, 1e-3]),  # a joint at rest
    ([[0.3, -0.2, 0.5], [-0.4, 0.9, 0.1], [0.8, 0.2, -0.7]], [1.0, 1.0, 1e-3],
     [1.0, 1.0, 1e-3]),                                          # one very tight joint
])
def test_time_optimal_agrees_with_toppra_at_the_edges(waypoints, vlim, alim) -> None:  # type: ignore[no-untyped-def]
    wp = np.array(waypoints)
    n = wp.shape[1]
    v, a = np.broadcast_to(vlim, (n,)).copy(), np.broadcast_to(alim, (n,)).copy()
    ours = time_optimal(None, wp, qd_max=vlim, qdd_max=alim, n_grid=1000)
    per_joint = time_optimal(None, wp, qd_max=v, qdd_max=a, n_grid=1000)
    assert per_joint.duration == ours.duration  # a scalar limit is the same for every joint
    ref = toppra_trajectory(wp, v, a, 1000)
    assert ours.duration == pytest.approx(ref.duration, rel=1e-4)
    _, qd, qdd = dense(ours)
    assert np.all(np.abs(qd).max(axis=0) <= v * 1.02)
    assert np.all(np.abs(qdd).max(axis=0) <= a * 1.02)


# ---------------------------------------------------------------- scurve against Ruckig
def ruckig_duration(q0, q1, v, a, j) -> float:  # type: ignore[no-untyped-def]
    n = len(q0)
    inp = InputParameter(n)
    inp.current_position, inp.target_position = list(q0), list(q1)
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = list(v), list(a), list(j)
    out = Trajectory(n)
    Ruckig(n).calculate(inp, out)
    return float(out.duration)


@pytest.mark.parametrize(("h", "v", "a", "j"), [
    (0.01, 1.0, 2.0, 10.0),     # a_max never reached
    (0.5, 2.0, 1.0, 10.0),      # v_max never reached
    (1e-3, 1.0, 1.0, 1.0),      # neither
    (0.16, 1.0, 2.0, 10.0),     # exactly on the a_max boundary (v_c j = a^2)
    (1.4, 1.0, 2.0, 10.0),      # exactly on the v_max boundary
    (1e-12, 1.0, 2.0, 10.0),    # tiny distances
    (1e-9, 1.0, 2.0, 10.0),
    (1.0, 1.0, 2.0, 1e9),       # almost no jerk phases
])
def test_scurve_matches_ruckig_at_the_phase_boundaries(h: float, v: float, a: float,
                                                       j: float) -> None:
    traj = scurve(0.0, h, v_max=v, a_max=a, j_max=j)
    assert abs(traj.duration - ruckig_duration([0.0], [h], [v], [a], [j])) < 1e-9
    _, qd, qdd = dense(traj, 20001)
    assert np.abs(qd).max() <= v * (1 + 1e-12)
    assert np.abs(qdd).max() <= a * (1 + 1e-12)
    assert traj.sample(traj.duration)[0][0] == pytest.approx(h, rel=1e-12)


# ---------------------------------------------------------------- Cartesian lines
@pytest.fixture(scope="module")
def robot():  # type: ignore[no-untyped-def]
    return irb1100()


@pytest.fixture(scope="module")
def T0(robot):  # type: ignore[no-untyped-def]
    return robot.forward_kinematics(np.deg2rad([0, 10, -20, 0, 40, 0]))


def test_cartesian_rotation_with_a_rounding_length_is_a_pure_rotation(robot, T0) -> None:  # type: ignore[no-untyped-def]
    # a rotation about the TCP computed as T(p) R T(-p) T0 leaves L ~ 1e-17 m; timed by
    # v_max / L it turned 1 rad in 9e-9 s (joint speeds of 4e8 rad/s), without omega_max
    T1 = T0.copy()
    T1[:3, :3] = rot.matrix_from_axis_angle([1.0, 1.0, 1.0], 1.0) @ T0[:3, :3]
    T1[0, 3] = np.nextafter(T0[0, 3], np.inf)  # one ulp away
    assert np.linalg.norm(T1[:3, 3] - T0[:3, 3]) > 0
    with pytest.raises(ValueError, match=r"omega_max and alpha_max .* of a pure rotation"):
        cartesian_line(robot, T0, T1, v_max=0.1, a_max=0.5)
    traj = cartesian_line(robot, T0, T1, v_max=0.1, a_max=0.5, omega_max=1.0, alpha_max=2.0)
    assert traj.duration == pytest.approx(1.0 / 1.0 + 1.0 / 2.0, rel=1e-12)  # theta = 1
    # an ulp away without a rotation is the same pose, not a 1e-16 m line in 1e-8 s
    T2 = T0.copy()
    T2[0, 3] = np.nextafter(T0[0, 3], np.inf)
    with pytest.raises(ValueError, match="T1 to differ from T0"):
        cartesian_line(robot, T0, T2, v_max=0.1, a_max=0.5)


def test_cartesian_short_real_line_is_still_a_line(robot, T0) -> None:  # type: ignore[no-untyped-def]
    T1 = T0.copy()
    T1[1, 3] += 1e-6  # a micrometre: far above rounding, timed as a line
    traj = cartesian_line(robot, T0, T1, v_max=0.1, a_max=0.5)
    assert traj.duration == pytest.approx(2.0 * np.sqrt(1e-6 / 0.5), rel=1e-9)


# ---------------------------------------------------------------- spline
def test_periodic_spline_names_ends_that_differ_by_rounding() -> None:
    # within np.allclose but not equal: scipy's own message ("The first and last `y`
    # point along axis 0 must be identical (within machine precision)")
    with pytest.raises(ValueError, match=r"points\[0\] == points\[-1\] for bc_type='periodic'"):
        spline([0.0, 1.0, 2.0], [[0.0], [1.0], [1e-9]], bc_type="periodic")
    traj = spline([0.0, 1.0, 2.0], [[0.0], [1.0], [0.0]], bc_type="periodic")
    np.testing.assert_allclose(traj.sample([0.0, 2.0])[1][:, 0], 0.0, atol=1e-15)


# ---------------------------------------------------------------- sampling
@pytest.mark.parametrize("t", [True, np.bool_(False), np.array([True, False])])
def test_sample_refuses_bool_times(t) -> None:  # type: ignore[no-untyped-def]
    # were read as 1 s and 0 s: sample(True) gave q = 0.5, the middle of this quintic
    traj = quintic(0.0, 1.0, 2.0)
    with pytest.raises(ValueError, match="Expected t as times in s, got bools"):
        traj.sample(t)
    with pytest.raises(ValueError, match="Expected t as times in s, got bools"):
        traj.jerk(t)


def test_sample_at_the_phase_boundaries_is_the_same_for_scalar_and_array_times() -> None:
    curve = scurve([0.0, 0.0], [1.0, -0.3], v_max=1.0, a_max=2.0, j_max=10.0)
    t = np.concatenate([[-1.0], curve.breaks, [curve.duration + 1.0]])
    for many in (t, np.repeat(t, 40)):  # the gathered and the segment-loop paths
        batch = curve.sample(many)
        single = [np.array([curve.sample(float(x))[r] for x in many]) for r in range(3)]
        for r in range(3):
            np.testing.assert_allclose(batch[r], single[r], rtol=0, atol=1e-15)
    q, qd, qdd = curve.sample(t[[0, -1]])  # outside: resting at the end points
    np.testing.assert_allclose(q, [[0.0, 0.0], [1.0, -0.3]], atol=1e-15)
    np.testing.assert_array_equal(qd, 0.0)
    np.testing.assert_array_equal(qdd, 0.0)
