"""time_optimal keeps its limits on the whole path, not only at the grid points, and stays
within 1 % of toppra (which imposes them at the grid points only)."""

from __future__ import annotations

import numpy as np
import pytest
import toppra
import toppra.algorithm
import toppra.constraint

from robotik.trajectories import (
    JointTrajectory,
    concatenate,
    quintic,
    scurve,
    time_optimal,
    via_points,
)

TOL = 1e-9  # relative: rounding only


def dense(traj: JointTrajectory, per: int = 50) -> tuple[np.ndarray, np.ndarray]:
    """qd, qdd at ``per`` samples in every segment of the timed trajectory (its segments are
    the grid intervals, split at the path's knots)."""
    b = traj.breaks
    t = (b[:-1, None] + np.diff(b)[:, None] * np.linspace(0.0, 1.0, per + 1)).ravel()
    _, qd, qdd = traj.sample(t)
    return qd, qdd


def peaks(traj: JointTrajectory, v, a) -> tuple[float, float]:  # type: ignore[no-untyped-def]
    """The largest |qd| / qd_max and |qdd| / qdd_max over the dense samples."""
    qd, qdd = dense(traj)
    n = qd.shape[1]
    return (float((np.abs(qd) / np.broadcast_to(v, (n,))).max()),
            float((np.abs(qdd) / np.broadcast_to(a, (n,))).max()))


def toppra_duration(wp: np.ndarray, v, a, n_grid: int) -> float:  # type: ignore[no-untyped-def]
    n = wp.shape[1]
    v, a = np.broadcast_to(v, (n,)).copy(), np.broadcast_to(a, (n,)).copy()
    grid = np.unique(np.concatenate([np.linspace(0, 1, n_grid + 1),
                                     np.linspace(0, 1, len(wp))]))
    path = toppra.SplineInterpolator(np.linspace(0, 1, len(wp)), wp)
    cons = [toppra.constraint.JointVelocityConstraint(v),
            toppra.constraint.JointAccelerationConstraint(a)]
    algo = toppra.algorithm.TOPPRA(cons, path, gridpoints=grid,
                                   parametrizer="ParametrizeConstAccel")
    return float(algo.compute_trajectory(0, 0).duration)


def random_cases(seed: int) -> list[tuple[str, object, object, object]]:
    rng = np.random.default_rng(seed)
    pts = rng.uniform(-1, 1, (4, 3))
    tight_v = np.array([1.0, 1.0, 1e-3])
    return [
        ("spline", rng.uniform(-1, 1, (5, 6)), rng.uniform(0.5, 2, 6), rng.uniform(1, 5, 6)),
        ("tight speed", rng.uniform(-1, 1, (3, 3)), tight_v, 1.0),
        ("tight joint", rng.uniform(-1, 1, (3, 3)), tight_v, tight_v),
        ("quintics", concatenate(*[quintic(pts[k], pts[k + 1], 1.0 + 0.3 * k)
                                   for k in range(3)]),
         rng.uniform(0.5, 2, 3), rng.uniform(1, 5, 3)),
        ("via points", via_points(pts, v_max=1.0, a_max=2.0), rng.uniform(0.5, 2, 3),
         rng.uniform(1, 5, 3)),
        ("s-curve", scurve(pts[0], pts[1], v_max=1.0, a_max=2.0, j_max=5.0),
         rng.uniform(0.5, 2, 3), rng.uniform(1, 5, 3)),
    ]


FIXED = [
    ("corner", np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]), 1.0, 1.0),
    ("cusp", np.array([[0.0, 0.0], [1.0, 1.0], [0.0, 0.0]]), 1.0, 1.0),
    ("turn back", np.array([[0.0], [1.0], [0.0]]), 2.0, 1.0),
    ("quintic", quintic(np.zeros(2), [1.0, -0.5], 1.0), 2.0, 1.0),
    ("quintic corner", concatenate(quintic([0.0, 0.0], [1.0, 0.0], 1.0),
                                   quintic([1.0, 0.0], [1.0, 1.0], 1.0)), 1.0, 1.0),
]
CASES = [c for seed in (1, 2) for c in random_cases(seed)] + FIXED


@pytest.mark.parametrize("n_grid", [5, 100, 1000])
@pytest.mark.parametrize(("name", "path", "v", "a"), CASES, ids=[c[0] for c in CASES])
def test_time_optimal_keeps_the_limits_between_grid_points(name, path, v, a,  # type: ignore[no-untyped-def]
                                                           n_grid) -> None:
    # before: the limits held at the grid points only; in between the speed of a joint
    # with a tight limit was 52 % over at n_grid = 100 and 2.4 % at 1000, the acceleration
    # where two quintics of different durations meet 147 % (100) and 31 % (1000) over
    traj = time_optimal(None, path, qd_max=v, qdd_max=a, n_grid=n_grid)
    speed, acceleration = peaks(traj, v, a)
    assert speed <= 1.0 + TOL
    assert acceleration <= 1.0 + TOL
    assert max(speed, acceleration) > 0.5  # and some limit is (nearly) reached


def test_a_tight_speed_limit_holds_between_grid_points() -> None:
    # the case of the report: one joint at 1e-3 rad/s on a random-waypoint path; between
    # the grid points its speed was 25 % over the limit at n_grid = 100, 1.3 % at 1000
    rng = np.random.default_rng(7)
    for _ in range(3):
        wp = rng.uniform(-1, 1, (4, 3))
        v = np.array([1.0, 1.0, 1e-3])
        for n_grid in (100, 1000):
            traj = time_optimal(None, wp, qd_max=v, qdd_max=1.0, n_grid=n_grid)
            qd, _ = dense(traj)
            assert np.abs(qd[:, 2]).max() <= 1e-3 * (1 + TOL)
            assert np.abs(qd[:, 2]).max() >= 1e-3 * (1 - 1e-3)  # the limit is what binds


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_time_optimal_stays_within_one_percent_of_toppra(seed: int) -> None:
    rng = np.random.default_rng(seed)
    cases = [(rng.uniform(-1, 1, (5, 6)), rng.uniform(0.5, 2, 6), rng.uniform(1, 5, 6),
              True),
             (rng.uniform(-1, 1, (3, 3)), np.array([1.0, 1.0, 1e-3]), 1.0, False)]
    for wp, v, a, regular in cases:
        for n_grid in (100, 1000):
            ours = time_optimal(None, wp, qd_max=v, qdd_max=a, n_grid=n_grid).duration
            ref = toppra_duration(wp, v, a, n_grid)
            assert ours == pytest.approx(ref, rel=0.01)
            if regular:  # stricter than toppra on the same grid, so no faster
                assert ours >= ref * (1 - TOL)
            if n_grid == 1000:
                assert ours == pytest.approx(ref, rel=1e-4)


@pytest.mark.parametrize("n_grid", [30, 300, 999])
def test_a_grid_point_next_to_a_knot_is_dropped(n_grid: int) -> None:
    # the knot at s = 0.1 and the grid point 0.1 - 1.4e-17 were two grid points, both
    # where the path stands still: "The path cannot be followed within the limits: the path
    # speed is zero on a whole interval at s = 0.1"
    path = concatenate(quintic(0.0, 1.0, 0.1), quintic(1.0, 0.5, 0.2))
    traj = time_optimal(None, path, qd_max=1.0, qdd_max=1.0, n_grid=n_grid)
    np.testing.assert_allclose(traj.sample([0.0, traj.duration])[0][:, 0], [0.0, 0.5],
                               atol=1e-12)
    # the timing does not depend on the scale of the path parameter (knots at 1/3, 1)
    scaled = concatenate(quintic(0.0, 1.0, 1.0 / 3.0), quintic(1.0, 0.5, 2.0 / 3.0))
    other = time_optimal(None, scaled, qd_max=1.0, qdd_max=1.0, n_grid=n_grid)
    assert traj.duration == pytest.approx(other.duration, rel=1e-9)
    assert max(peaks(traj, 1.0, 1.0)) <= 1.0 + TOL


def test_a_coarse_grid_keeps_the_limits_and_finishes() -> None:
    # a stop between two quintics on a grid of 5 intervals: the greedy forward pass went
    # to x = 0 on the interval before the stop (no finite timing) when a row coupled a
    # larger x_i to a smaller x_i+1; such rows are bounds on x alone now
    rng = np.random.default_rng(11)
    for _ in range(5):
        pts = rng.uniform(-1, 1, (4, 2))
        path = concatenate(*[quintic(pts[k], pts[k + 1], rng.uniform(0.2, 2.0))
                             for k in range(3)])
        for n_grid in (2, 5, 17):
            traj = time_optimal(None, path, qd_max=1.0, qdd_max=1.0, n_grid=n_grid)
            assert np.isfinite(traj.duration)
            assert max(peaks(traj, 1.0, 1.0)) <= 1.0 + TOL


def test_a_nonzero_end_speed_keeps_the_limits() -> None:
    wp = np.array([[0.0, 0.0], [0.6, -0.3], [1.0, 0.4]])
    traj = time_optimal(None, wp, qd_max=[1.0, 0.8], qdd_max=[2.0, 1.5], sd_start=0.2,
                        sd_end=0.3)
    _, qd0, _ = traj.sample(0.0)
    _, qd1, _ = traj.sample(traj.duration)
    spline_d = time_optimal(None, wp, qd_max=[1.0, 0.8], qdd_max=[2.0, 1.5])
    assert traj.duration < spline_d.duration  # it starts and ends moving
    assert np.linalg.norm(qd0) > 0 and np.linalg.norm(qd1) > 0
    assert max(peaks(traj, [1.0, 0.8], [2.0, 1.5])) <= 1.0 + TOL
    with pytest.raises(ValueError, match=r"Expected sd_end\^2 within \[0, "):
        time_optimal(None, wp, qd_max=[1.0, 0.8], qdd_max=[2.0, 1.5], sd_end=100.0)
