"""Fourth review of the trajectories: segments of length zero at the ends of the time span,
and copies that stay read-only."""

from __future__ import annotations

import copy
import pickle

import numpy as np
import pytest

from robotik.trajectories import JointTrajectory, quintic, scurve, trapezoidal, via_points


def at_times(traj: JointTrajectory, t: float) -> list[tuple[np.ndarray, ...]]:
    """sample(t) by the scalar path, the gathered path (one time) and the segment loop
    (many times), each as (q, qd, qdd) of shape (n,)."""
    many = traj.sample(np.full(8 * traj.n_segments + 8, t))
    return [traj.sample(t), tuple(x[0] for x in traj.sample([t])), tuple(x[0] for x in many)]


# ---------------------------------------------------------------- zero-length end segments
@pytest.mark.parametrize("points", [[[0.0], [1.0]], [[0.0], [0.0], [1.0]], [[0.0], [1.0], [1.0]],
                                    [[0.0], [0.0], [1.0], [1.0]]])
def test_a_repeated_end_point_does_not_change_the_motion(points) -> None:  # type: ignore[no-untyped-def]
    # a repeated first or last point leaves segments of length zero at the ends of the span
    # (breaks [0, 0, 0, 0.5, ...] and [..., 1.5, 1.5, 1.5]); their qdd = 0 decided the
    # acceleration there: sample(0.0) gave qdd = 0 (the array paths 2), and sample(T) and
    # traj.qdd[-1] gave 0 instead of the brake's -2. The motion is the trapezoid 1/1 + 1/2
    traj = via_points(points, v_max=1.0, a_max=2.0)
    ref = trapezoidal(0.0, 1.0, v_max=1.0, a_max=2.0)
    assert traj.duration == ref.duration == 1.5
    for t, qdd in ((0.0, 2.0), (1.5, -2.0)):
        for q_, qd_, qdd_ in at_times(traj, t):
            np.testing.assert_allclose([q_[0], qd_[0]], [t / 1.5, 0.0], atol=1e-15)
            assert qdd_[0] == qdd
    np.testing.assert_array_equal(traj.qdd[[0, -1], 0], [2.0, -2.0])
    t = np.linspace(0.0, 1.5, 301)
    for got, want in zip(traj.sample(t), ref.sample(t), strict=True):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-15)


def test_a_hand_built_leading_segment_of_length_zero_is_not_evaluated() -> None:
    # q = t^2 on [0, 1] after a zero-length piece with qdd = 10: the scalar path evaluated
    # that piece at t = 0 (qdd 10), the array paths the motion (qdd 2)
    traj = JointTrajectory([0.0, 0.0, 1.0], [[[0.0], [0.0], [5.0]], [[0.0], [0.0], [1.0]]])
    for q_, qd_, qdd_ in at_times(traj, 0.0):
        assert (q_[0], qd_[0], qdd_[0]) == (0.0, 0.0, 2.0)
    for t in (-1.0, 2.0):  # outside the span: at rest, as before
        for q_, qd_, qdd_ in at_times(traj, t):
            assert (q_[0], qd_[0], qdd_[0]) == (0.0 if t < 0 else 1.0, 0.0, 0.0)
    assert traj.qdd[0, 0] == 2.0
    # a trailing one: the end takes the left limit of the motion, as everywhere else
    back = JointTrajectory([0.0, 1.0, 1.0], [[[0.0], [0.0], [1.0]], [[1.0], [2.0], [-7.0]]])
    for _, qd_, qdd_ in at_times(back, 1.0):
        assert (qd_[0], qdd_[0]) == (2.0, 2.0)


def test_the_jerk_at_a_zero_length_end_segment_is_the_motions() -> None:
    # jerk 6 on [0, 1] (q = t^3), then a zero-length piece with its own jerk -6 at t = 1
    traj = JointTrajectory([0.0, 1.0, 1.0], [[[0.0], [0.0], [0.0], [1.0]],
                                             [[1.0], [3.0], [3.0], [-1.0]]])
    assert traj.jerk(1.0)[0] == 6.0
    np.testing.assert_array_equal(traj.jerk([0.5, 1.0])[:, 0], [6.0, 6.0])
    assert traj.qddd is not None and traj.qddd[-1, 0] == 6.0


def test_scurve_phase_boundaries_agree_on_every_sampling_path() -> None:
    # (no zero-length segments here: the same values as before the change)
    curve = scurve([0.0, 0.0], [1.0, -0.3], v_max=1.0, a_max=2.0, j_max=10.0)
    for t in curve.breaks:
        got = at_times(curve, float(t))
        for path in got[1:]:
            for a, b in zip(path, got[0], strict=True):
                np.testing.assert_allclose(a, b, rtol=0, atol=1e-15)


# ---------------------------------------------------------------- copies
@pytest.mark.parametrize("clone", [copy.copy, copy.deepcopy,
                                   lambda tr: pickle.loads(pickle.dumps(tr))])
def test_copies_stay_read_only_and_equal(clone) -> None:  # type: ignore[no-untyped-def]
    # numpy's pickling (and so deepcopy) made breaks, coefficients and the cached grid
    # writable: d.breaks[1] = 2 then gave duration 2 with the grid t still ending at 1 and
    # sample(1.5) = 3.375 (the quintic extrapolated)
    traj = quintic([0.0, 1.0], [1.0, -1.0], 1.0).resample(0.01)
    traj.q, traj.sample(0.5)  # fill the caches
    other = clone(traj)
    for name in ("breaks", "coefficients", "t", "q", "qd", "qdd", "qddd"):
        arr = getattr(other, name)
        assert not arr.flags.writeable, name
        with pytest.raises(ValueError, match="read-only"):
            arr[0] = 5.0
        np.testing.assert_array_equal(arr, getattr(traj, name))
    assert (other.dt, other.name, repr(other)) == (0.01, "quintic", repr(traj))
