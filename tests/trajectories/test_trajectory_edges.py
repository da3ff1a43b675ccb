"""Edge cases found in review: extreme limits, rounding at phase boundaries, argument checks."""

from __future__ import annotations

import numpy as np
import pytest

from robotik.trajectories import (
    JointTrajectory,
    quintic,
    scurve,
    time_optimal,
    trapezoidal,
    via_points,
)


def extremes(traj: JointTrajectory, order: int) -> np.ndarray:
    """max |d^order q / dt^order| per joint over both ends of every segment (where the
    extremes of these piecewise polynomials with constant top derivative lie)."""
    c = traj._derivatives[order]
    h = np.diff(traj.breaks)
    right = np.einsum("sp,spn->sn", h[:, None] ** np.arange(c.shape[1])[None], c)
    return np.abs(np.concatenate([c[:, 0, :], right])).max(axis=0)


def ends(traj: JointTrajectory) -> tuple[np.ndarray, np.ndarray]:
    q, qd, _ = traj.sample(traj.breaks[[0, -1]])
    return q, qd


@pytest.mark.parametrize("limit", [1e10, 1e50])
def test_trapezoidal_with_large_limits_keeps_its_short_phases(limit: float) -> None:
    # the phases last ~1e-5 s (1e-25 s): they were merged by an absolute 1e-12 s tolerance
    # (1e10: a continuity error; 1e50: one segment starting at q = -1 instead of 0)
    traj = trapezoidal([0.0, 0.0], [1.0, 0.5], v_max=limit, a_max=limit)
    assert traj.duration == pytest.approx(2.0 / np.sqrt(limit), rel=1e-12)  # triangle
    q, qd = ends(traj)
    np.testing.assert_allclose(q, [[0.0, 0.0], [1.0, 0.5]], rtol=0, atol=1e-12)
    np.testing.assert_allclose(qd, 0.0, atol=1e-9 * np.sqrt(limit))
    assert extremes(traj, 2).max() <= limit * (1 + 1e-9)
    assert extremes(traj, 1)[0] == pytest.approx(np.sqrt(limit), rel=1e-9)  # sqrt(h a)


def test_scurve_with_large_limits_starts_and_ends_at_its_end_points() -> None:
    # before: one merged segment from q = 1/6 to q = 5/6
    traj = scurve(0.0, 1.0, v_max=1e50, a_max=1e50, j_max=1e50)
    q, _ = ends(traj)
    np.testing.assert_allclose(q[:, 0], [0.0, 1.0], rtol=0, atol=1e-12)
    # no constant-acceleration phase: T = 4 (h / (2 j))^(1/3)
    assert traj.duration == pytest.approx(4.0 * (0.5e-50) ** (1 / 3), rel=1e-12)
    assert traj.n_segments == 4
    assert traj.jerk([0.5 * traj.breaks[1]])[0, 0] == pytest.approx(1e50, rel=1e-12)
    assert extremes(traj, 2)[0] <= 1e50 * (1 + 1e-9)


def test_scurve_with_huge_limits_does_not_overflow() -> None:
    # v j >= a^2 overflowed to inf >= inf and chose the wrong phase pattern (start at 1.7e299)
    traj = scurve([0.0, 1.0], [1e-3, 1.0 - 1e-3 / 3], v_max=1e300, a_max=1e300, j_max=1e300)
    q, _ = ends(traj)
    np.testing.assert_allclose(q, [[0.0, 1.0], [1e-3, 1.0 - 1e-3 / 3]], rtol=1e-15, atol=0)


def test_trapezoidal_with_tiny_limits_reaches_the_goal() -> None:
    # t_a = T/2 - sqrt(T^2/4 - h/a) cancelled to 0 for T = 1e100: the motion stayed at q0
    traj = trapezoidal(0.0, 1.0, v_max=1e-100, a_max=1e-100)
    assert traj.duration == pytest.approx(1e100 + 1.0, rel=1e-12)
    q, _ = ends(traj)
    np.testing.assert_allclose(q[:, 0], [0.0, 1.0], rtol=0, atol=1e-12)
    assert traj.sample(0.5e100)[0][0] == pytest.approx(0.5, rel=1e-12)


@pytest.mark.parametrize("sync", ["time", "phase"])
def test_synchronised_trapezoid_ends_exactly_with_short_blends(sync: str) -> None:
    # blends of 1e-6 s in a 1000 s move: the cancelling root put the end 2.5e-9 off q1
    q0 = np.array([0.0, 1.0, -2.0])
    q1 = q0 + np.array([1.0, -1.0 / 3.0, 0.0])
    traj = trapezoidal(q0, q1, v_max=1e-3, a_max=1e3, sync=sync)
    q, _ = ends(traj)
    np.testing.assert_allclose(q, [q0, q1], rtol=0, atol=1e-14)
    assert np.all(extremes(traj, 1) <= 1e-3 * (1 + 1e-12))
    assert np.all(extremes(traj, 2) <= 1e3 * (1 + 1e-12))


def test_trapezoid_on_the_triangle_boundary_keeps_v_max() -> None:
    # h = v^2 / a exactly: the time-synchronised root was off by sqrt(eps) (v exceeded 1.4e-8)
    traj = trapezoidal([0.0, 0.0], [1e-9, -1e-9 / 3], v_max=1e-3, a_max=1e3, sync="phase")
    assert extremes(traj, 1)[0] <= 1e-3 * (1 + 1e-12)
    assert extremes(traj, 1)[1] <= 1e-3 / 3 * (1 + 1e-12)


def test_via_points_with_a_zero_length_segment_between_blends() -> None:
    # T_k = (t_b,k + t_b,k+1)/2 exactly: the rounded sums made a break an ulp smaller than
    # the previous one (ValueError "Expected non-decreasing breaks")
    points = [[1.0], [0.0], [0.0], [2.3e-4]]
    traj = via_points(points, v_max=0.117, a_max=8.15, blend=0.1)
    assert np.all(np.diff(traj.breaks) >= 0)
    q, qd = ends(traj)
    np.testing.assert_allclose(q[:, 0], [1.0, 2.3e-4], rtol=0, atol=1e-15)
    np.testing.assert_allclose(qd, 0.0, atol=1e-15)
    assert extremes(traj, 1)[0] <= 0.117 * (1 + 1e-12)
    assert extremes(traj, 2)[0] <= 8.15 * (1 + 1e-12)


@pytest.mark.parametrize("bad", [0, -1, 2.5])
def test_via_points_checks_max_iterations(bad: float) -> None:
    # before: ConvergenceError for 0 and -1, a TypeError without the name for 2.5
    with pytest.raises(ValueError, match=r"Expected max_iterations to be an integer >= 1"):
        via_points([[0.0], [1.0]], v_max=1.0, a_max=1.0, max_iterations=bad)  # type: ignore[arg-type]


def test_time_optimal_with_large_limits_keeps_its_short_intervals() -> None:
    # a 2e-12 s motion: the composition merged every break into one (ValueError: breaks
    # with at least 2 entries)
    traj = time_optimal(None, [[0.0], [1.0]], qd_max=1e24, qdd_max=1e24, n_grid=20)
    assert traj.duration == pytest.approx(2e-12, rel=1e-9)
    q, _ = ends(traj)
    np.testing.assert_allclose(q[:, 0], [0.0, 1.0], rtol=0, atol=1e-12)
    assert traj.sample(traj.duration / 2)[0][0] == pytest.approx(0.5, rel=1e-9)


@pytest.mark.parametrize("name", ["sd_start", "sd_end"])
def test_time_optimal_rejects_a_negative_path_speed(name: str) -> None:
    # before: squared, so -0.5 silently gave a trajectory starting (ending) at +0.5
    with pytest.raises(ValueError, match=rf"Expected {name} >= 0, got -0.5"):
        time_optimal(None, [[0.0], [1.0]], qd_max=1.0, qdd_max=1.0, **{name: -0.5})
    with pytest.raises(ValueError, match=rf"Expected {name} to be a number, got 'a'"):
        time_optimal(None, [[0.0], [1.0]], qd_max=1.0, qdd_max=1.0, **{name: "a"})


def test_time_optimal_names_a_path_of_zero_length() -> None:
    # before: "cannot be followed within the limits: the path speed is zero ... at s = 0.999"
    with pytest.raises(ValueError, match=r"path that moves, got one of zero length"):
        time_optimal(None, [[0.0, 1.0], [0.0, 1.0], [0.0, 1.0]], qd_max=1.0, qdd_max=1.0)


def test_profiles_reject_empty_end_points() -> None:
    # before: "Expected coefficients with shape (1, d + 1, n), got shape (1, 3, 0)"
    with pytest.raises(ValueError, match=r"q0 and q1 with at least one joint, got shape \(0,\)"):
        trapezoidal([], [], v_max=1.0, a_max=1.0)


@pytest.mark.parametrize("n_grid", [100, 1000])
def test_time_optimal_keeps_the_acceleration_limit_where_the_path_turns_back(n_grid) -> None:
    # q(s) = 4 s (1 - s) through 0, 1, 0: q' = 0 at s = 1/2. The fastest motion under
    # |qdd| <= 1 is bang-bang: 2 s to 1 rad and 2 s back, 4 s in all
    traj = time_optimal(None, [[0.0], [1.0], [0.0]], qd_max=2.0, qdd_max=1.0, n_grid=n_grid)
    _, qd, qdd = traj.sample(np.linspace(0.0, traj.duration, 20001))
    # (was: 2.5 times the limit at every n_grid, the limit imposed at s_i only)
    assert np.abs(qdd).max() <= 1.0 + 1e-9
    assert np.abs(qd).max() <= 1.0 + 1e-9  # the bang-bang peak speed, sqrt(a h) = 1 rad/s
    assert traj.duration == pytest.approx(4.0, rel=10.0 / n_grid)
    assert traj.duration >= 4.0


def test_time_optimal_along_a_quintic_stays_near_the_limit() -> None:
    path = quintic(np.zeros(2), [1.0, -0.5], 1.0)  # q' = 0 at both ends of the path
    traj = time_optimal(None, path, qd_max=2.0, qdd_max=1.0, n_grid=1000)
    qdd = traj.sample(np.linspace(0.0, traj.duration, 20001))[2]
    # (was: 5 times the limit) the discretisation error between grid points remains
    assert np.abs(qdd).max() <= 1.03


def test_jerk_takes_a_scalar_time_like_sample() -> None:
    curve = scurve([0.0, 0.0], [1.0, -0.5], v_max=1.0, a_max=2.0, j_max=10.0)
    one = curve.jerk(0.01)
    assert one.shape == (2,)
    np.testing.assert_array_equal(one, curve.jerk([0.01])[0])
    assert one[0] == pytest.approx(10.0)
    with pytest.raises(ValueError, match=r"scalar or with shape \(m,\), got shape \(1, 1\)"):
        curve.jerk([[0.01]])


@pytest.mark.parametrize(("value", "shown"), [("1", "'1'"), (None, "None"), (True, "True")])
def test_a_duration_given_as_text_none_or_bool_is_rejected(value, shown) -> None:
    # (was: numpy turned "1" into 1.0 and None into NaN, "expected finite")
    with pytest.raises(ValueError, match=rf"Expected duration to be a number, got {shown}"):
        quintic(0.0, 1.0, value)
