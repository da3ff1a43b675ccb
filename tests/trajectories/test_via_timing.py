"""Segment times of via_points: the shortest the blend construction allows (review fix).

Before, the times came from ``T = max(T, need)`` with blends sized for the first, too fast
guess and never shortened again: 0 -> 0.01 (v_max = 1, a_max = 2) took 0.51 s at a peak
speed of 0.02 instead of the triangle profile's 0.141 s.
"""

from __future__ import annotations

import numpy as np
import pytest

from robotik.trajectories import JointTrajectory, trapezoidal, via_points


# -- an independent model of the documented construction (Notes of via_points) ----------
def model(P: np.ndarray, T: np.ndarray, v: np.ndarray, a: np.ndarray,
          blend: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Speed bounds T_min, velocity changes dv (m, n) and blend times t_b (m,) for times T."""
    dP = np.diff(P, axis=0)
    t_min = (np.abs(dP) / v).max(axis=1)
    V = np.zeros((len(T) + 2, P.shape[1]))
    V[1:-1][T > 0] = dP[T > 0] / T[T > 0, None]
    dv = np.diff(V, axis=0)
    tb = np.maximum((np.abs(dv) / a).max(axis=1), blend)
    return t_min, dv, tb


def feasible(P: np.ndarray, T: np.ndarray, v: np.ndarray, a: np.ndarray, blend: float,
             rtol: float = 1e-12) -> bool:
    """Every speed within v_max (T_k >= T_min,k) and no two blends overlapping (the
    acceleration limit holds only with blends of at least t_b)."""
    t_min, _, tb = model(P, T, v, a, blend)
    return bool(np.all(T >= t_min * (1 - rtol))
                and np.all(2 * T >= (tb[:-1] + tb[1:]) * (1 - rtol)))


def segment_times(traj: JointTrajectory) -> np.ndarray:
    """T_k from the breaks [lo_0, hi_0, lo_1, hi_1, ..., lo_m-1, end]: blends centred on
    the nominal point times."""
    b = traj.breaks
    return np.diff(0.5 * (b[0::2] + b[1::2]))


def as_array(x: object, n: int) -> np.ndarray:
    return np.broadcast_to(np.asarray(x, dtype=float), (n,)).copy()


def check_construction(traj: JointTrajectory, P: np.ndarray, v: np.ndarray, a: np.ndarray,
                       blend: float) -> np.ndarray:
    """The documented guarantees, checked on the returned trajectory; returns T."""
    T = segment_times(traj)
    assert feasible(P, T, v, a, blend)
    # limits, sampled densely (and at every break, where the extremes lie)
    t = np.unique(np.concatenate([np.linspace(0.0, traj.duration, 20001), traj.breaks]))
    q, qd, qdd = traj.sample(t)
    assert np.all(np.abs(qd) <= v * (1 + 1e-9))
    assert np.all(np.abs(qdd) <= a * (1 + 1e-9))
    # start and goal exactly, at rest
    np.testing.assert_allclose(q[[0, -1]], P[[0, -1]], rtol=0, atol=1e-12)
    np.testing.assert_allclose(qd[[0, -1]], 0.0, atol=1e-12)
    # the model is the trajectory: at the nominal time of each via point the motion is
    # t_b dv / 8 off the point (so it passes within that distance)
    _, dv, tb = model(P, T, v, a, blend)
    t_pts = traj.breaks[0] + tb[0] / 2 + np.concatenate([[0.0], np.cumsum(T)])
    q_pts = traj.sample(t_pts[1:-1])[0]
    np.testing.assert_allclose(q_pts, P[1:-1] + tb[1:-1, None] * dv[1:-1] / 8, atol=1e-12)
    assert traj.duration == pytest.approx(tb[0] / 2 + T.sum() + tb[-1] / 2, rel=1e-12)
    return T


def test_short_move_takes_the_triangle_profile() -> None:
    # the review's case: 0.51 s at 0.02 peak speed before; triangle 2 sqrt(0.01 / 2)
    traj = via_points([0.0, 0.01], v_max=1.0, a_max=2.0)
    assert traj.duration == pytest.approx(2 * np.sqrt(0.01 / 2), abs=1e-9)
    ref = trapezoidal(0.0, 0.01, v_max=1.0, a_max=2.0)
    assert traj.duration == pytest.approx(ref.duration, abs=1e-9)
    assert float(np.abs(traj.qd).max()) == pytest.approx(np.sqrt(2 * 0.01), rel=1e-3)


def test_one_segment_is_the_trapezoidal_profile(rng) -> None:
    # two points: a straight line in joint space, so the same profile on every joint
    # (trapezoidal's sync="phase"; for one joint its default)
    for _ in range(300):
        n = int(rng.integers(1, 5))
        q0 = rng.uniform(-1, 1, n)
        q1 = q0 + rng.uniform(-1, 1, n) * 10.0 ** rng.uniform(-6, 1)
        v, a = rng.uniform(0.1, 3.0, n), rng.uniform(0.1, 30.0, n)
        traj = via_points([q0, q1], v_max=v, a_max=a)
        ref = trapezoidal(q0, q1, v_max=v, a_max=a, sync="phase")
        assert traj.duration == pytest.approx(ref.duration, rel=1e-12, abs=1e-9)
        if n == 1:
            assert traj.duration == pytest.approx(
                trapezoidal(q0, q1, v_max=v, a_max=a).duration, rel=1e-12, abs=1e-9)
        check_construction(traj, np.array([q0, q1]), v, a, 0.0)


@pytest.mark.parametrize(("h", "blend", "expected"), [
    (1.0, 0.5, 1.5),   # T = T_min = 1, t_b = max(1/10, 0.5): 1 + 0.5 (was 1.5 as well)
    (0.01, 0.2, 0.4),  # T = blend = 0.2, t_b = 0.2 (was 0.7)
])
def test_one_segment_with_a_shortest_blend(h: float, blend: float, expected: float) -> None:
    # T = max(T_min, sqrt(h / a), blend), duration T + max(h / (a T), blend)
    traj = via_points([0.0, h], v_max=1.0, a_max=10.0 if h == 1.0 else 2.0, blend=blend)
    assert traj.duration == pytest.approx(expected, abs=1e-12)


def test_short_collinear_segments_take_one_triangle() -> None:
    # 0 -> 0.01 -> 0.02 in a straight line: the blends chain into the triangle profile of
    # 0 -> 0.02, 2 sqrt(0.02 / 2) = 0.2 s (was 0.52 s)
    P = np.array([[0.0], [0.01], [0.02]])
    traj = via_points(P, v_max=1.0, a_max=2.0)
    assert traj.duration == pytest.approx(0.2, abs=1e-12)
    check_construction(traj, P, np.ones(1), np.full(1, 2.0), 0.0)


def test_short_corners_by_hand() -> None:
    # there and back (0 -> 0.01 -> 0): symmetric T, |v| = 0.01/T, t_b = 0.005/T at the ends
    # and 0.01/T at the turn; they fit for 2T >= 0.015/T: T = sqrt(0.0075), duration
    # 0.005/T + 2T = 0.4/sqrt(3) = 0.2309 s (was 1.507 s)
    traj = via_points([0.0, 0.01, 0.0], v_max=1.0, a_max=2.0)
    assert traj.duration == pytest.approx(0.4 / np.sqrt(3), abs=1e-12)
    # a right angle of two 0.01 legs: t_b = 0.005/T everywhere, T = sqrt(0.005),
    # duration 0.005/T + 2T = 0.3/sqrt(2) = 0.2121 s (was 1.01 s)
    P = np.array([[0.0, 0.0], [0.01, 0.0], [0.01, 0.01]])
    traj = via_points(P, v_max=1.0, a_max=2.0)
    assert traj.duration == pytest.approx(0.3 / np.sqrt(2), abs=1e-12)
    check_construction(traj, P, np.ones(2), np.full(2, 2.0), 0.0)


def test_no_segment_can_be_shortened(rng) -> None:
    # brute force: the times found keep every guarantee, and 1 % less on any one segment
    # breaks one (a speed above v_max, or blends that overlap, i.e. an acceleration above
    # a_max); mixes long and very short segments, repeated points, 1 to 6 joints
    for _ in range(60):
        m, n = int(rng.integers(2, 8)), int(rng.integers(1, 7))
        scale = rng.choice([0.0, 0.01, 1.0], (m, 1), p=[0.1, 0.45, 0.45])
        P = np.cumsum(rng.uniform(-1, 1, (m, n)) * scale, axis=0)
        if rng.random() < 0.3:  # collinear, the review's short segments
            P = np.cumsum(rng.uniform(0.0, 1.0, (m, 1)) * scale, axis=0) * rng.uniform(-1, 1, n)
        v, a = rng.uniform(0.2, 2.0, n), rng.uniform(0.5, 10.0, n)
        blend = float(rng.choice([0.0, 0.0, 0.05]))
        traj = via_points(P, v_max=v, a_max=a, blend=blend)
        T = check_construction(traj, P, v, a, blend)
        for k in np.flatnonzero(T > 0):
            shorter = T.copy()
            shorter[k] *= 0.99
            assert not feasible(P, shorter, v, a, blend, rtol=0.0), (k, T)


def test_existing_examples_keep_their_times() -> None:
    # where the speed limits decide, nothing changes: a stop at the corner, long legs
    assert via_points([[0.0], [1.0], [1.0]], v_max=1.0, a_max=2.0).duration == 1.5
    assert via_points([0.0, 1.0, 2.0, 3.0], v_max=1.0, a_max=1.0).duration == \
        pytest.approx(4.0, abs=1e-12)  # = trapezoidal 0 -> 3: 3/1 + 1/1
