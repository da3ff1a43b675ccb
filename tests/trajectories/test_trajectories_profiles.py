"""Point-to-point profiles: exact boundary conditions, RTB's jtraj formula, Ruckig, limits."""

from __future__ import annotations

import numpy as np
import pytest
from ruckig import InputParameter, Ruckig, Synchronization, Trajectory

from robotik.trajectories import JointTrajectory, cubic, quintic, scurve, trapezoidal


def one_sided(traj: JointTrajectory, order: int) -> np.ndarray:
    """The order-th derivative at both ends of every segment, shape (2k, n)."""
    c = traj.coefficients
    d = c.shape[1] - 1
    k = np.arange(order, d + 1)
    factor = np.ones(k.size)
    for r in range(order):
        factor = factor * (k - r)
    dc = c[:, order:, :] * factor[None, :, None]
    h = np.diff(traj.breaks)
    left = dc[:, 0, :]
    right = np.einsum("sp,spn->sn", h[:, None] ** np.arange(dc.shape[1])[None], dc)
    return np.concatenate([left, right])


def jtraj_reference(q0, q1, t, qd0, qd1):
    """RTB's jtraj (Corke, Robotics, Vision and Control, 3rd ed., sec. 3.3.1;
    roboticstoolbox-python ``rtb.jtraj``): time normalised by ``tscal = max(t)``,
    ``A = 6(q1 - q0) - 3(qd1 + qd0) tscal``, ``B = -15(q1 - q0) + (8 qd0 + 7 qd1) tscal``,
    ``C = 10(q1 - q0) - (6 qd0 + 4 qd1) tscal``, ``E = qd0 tscal``, ``F = q0`` and
    ``q = [s^5, s^4, s^3, s^2, s, 1] @ [A, B, C, 0, E, F]``."""
    tscal = t.max()
    s = (t / tscal)[:, None]
    A = 6 * (q1 - q0) - 3 * (qd1 + qd0) * tscal
    B = -15 * (q1 - q0) + (8 * qd0 + 7 * qd1) * tscal
    C = 10 * (q1 - q0) - (6 * qd0 + 4 * qd1) * tscal
    E, F = qd0 * tscal, q0
    q = A * s**5 + B * s**4 + C * s**3 + E * s + F
    qd = (5 * A * s**4 + 4 * B * s**3 + 3 * C * s**2 + E) / tscal
    qdd = (20 * A * s**3 + 12 * B * s**2 + 6 * C * s) / tscal**2
    return q, qd, qdd


def test_quintic_matches_the_jtraj_formula(rng) -> None:
    for _ in range(20):
        q0, q1, qd0, qd1 = rng.uniform(-2, 2, (4, 6))
        T = rng.uniform(0.3, 5.0)
        t = np.linspace(0.0, T, 57)
        ours = quintic(q0, q1, T, qd0=qd0, qd1=qd1).sample(t)
        for a, b in zip(ours, jtraj_reference(q0, q1, t, qd0, qd1), strict=True):
            np.testing.assert_allclose(a, b, rtol=1e-11, atol=1e-11)


@pytest.mark.parametrize("make", ["cubic", "quintic"])
def test_polynomials_meet_their_boundary_conditions_exactly(make: str, rng) -> None:
    q0, q1, v0, v1, g0, g1 = rng.uniform(-2, 2, (6, 3))
    T = 1.7
    if make == "cubic":
        traj = cubic(q0, q1, T, qd0=v0, qd1=v1)
    else:
        traj = quintic(q0, q1, T, qd0=v0, qd1=v1, qdd0=g0, qdd1=g1)
    q, qd, qdd = traj.sample([0.0, T])
    np.testing.assert_allclose(q, [q0, q1], atol=1e-13)
    np.testing.assert_allclose(qd, [v0, v1], atol=1e-13)
    if make == "quintic":
        np.testing.assert_allclose(qdd, [g0, g1], atol=1e-12)
        assert traj.qddd is not None


def test_rest_to_rest_quintic_peaks_are_the_textbook_values() -> None:
    traj = quintic(0.0, 2.0, 4.0).resample(1e-4)
    assert np.abs(traj.qd).max() == pytest.approx(15 * 2 / (8 * 4), rel=1e-9)
    assert np.abs(traj.qdd).max() == pytest.approx(10 * 2 / (np.sqrt(3) * 16), rel=1e-6)


def ruckig_trajectory(q0, q1, v, a, j, sync=Synchronization.Time) -> Trajectory:
    n = len(q0)
    inp = InputParameter(n)
    inp.current_position, inp.target_position = list(q0), list(q1)
    inp.current_velocity = inp.current_acceleration = [0.0] * n
    inp.target_velocity = inp.target_acceleration = [0.0] * n
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = list(v), list(a), list(j)
    inp.synchronization = sync
    out = Trajectory(n)
    Ruckig(n).calculate(inp, out)
    return out


def test_scurve_durations_match_ruckig(rng) -> None:
    # both time-optimal: the same duration to within 1e-6 s (seen: ~1e-14 s)
    worst, phase_cases = 0.0, 0
    for _ in range(60):
        q0, q1 = rng.uniform(-3, 3, (2, 6))
        v, a, j = rng.uniform(0.1, 3, 6), rng.uniform(0.2, 10, 6), rng.uniform(0.5, 200, 6)
        ours = scurve(q0, q1, v_max=v, a_max=a, j_max=j)
        worst = max(worst, abs(ours.duration - ruckig_trajectory(q0, q1, v, a, j).duration))
        phase = scurve(q0, q1, v_max=v, a_max=a, j_max=j, sync="phase")
        assert phase.duration >= ours.duration - 1e-12  # a straight line is never faster
        # Ruckig's Phase mode falls back to Time when phase sync would be slower; where its
        # result is a straight line in joint space, it must equal ours
        other = ruckig_trajectory(q0, q1, v, a, j, Synchronization.Phase)
        s = np.array([(np.array(other.at_time(t)[0]) - q0) / (q1 - q0)
                      for t in np.linspace(0, other.duration, 9)])
        if np.ptp(s, axis=1).max() < 1e-9:
            phase_cases += 1
            worst = max(worst, abs(phase.duration - other.duration))
    for _ in range(40):  # one joint: phase and time are the same thing
        q0, q1 = rng.uniform(-3, 3, (2, 1))
        v, a, j = rng.uniform(0.1, 3, 1), rng.uniform(0.2, 10, 1), rng.uniform(0.5, 200, 1)
        other = ruckig_trajectory(q0, q1, v, a, j, Synchronization.Phase)
        worst = max(worst, abs(scurve(q0, q1, v_max=v, a_max=a, j_max=j,
                                      sync="phase").duration - other.duration))
        phase_cases += 1
    assert worst < 1e-6, worst
    assert phase_cases >= 40


def test_scurve_phases_are_exact() -> None:
    traj = scurve(0.0, 1.0, v_max=1.0, a_max=2.0, j_max=10.0)
    np.testing.assert_allclose(traj.breaks, [0, 0.2, 0.5, 0.7, 1.0, 1.2, 1.5, 1.7], atol=1e-15)
    _, qd, qdd = traj.sample(traj.breaks)
    np.testing.assert_allclose(qdd[:, 0], [0, 2, 2, 0, 0, -2, -2, 0], atol=1e-12)
    np.testing.assert_allclose(qd[:, 0], [0, 0.2, 0.8, 1, 1, 0.8, 0.2, 0], atol=1e-12)
    np.testing.assert_allclose(traj.jerk([0.1, 0.3, 0.6, 0.9, 1.1])[:, 0],
                               [10, 0, -10, 0, -10], atol=1e-9)
    # a short move never reaches a_max: peak acceleration sqrt(v_c j) with v_c = (h^2 j/4)^(1/3)
    short = scurve(0.0, 0.01, v_max=1.0, a_max=2.0, j_max=10.0)
    vc = (0.01**2 * 10 / 4) ** (1 / 3)
    assert np.abs(one_sided(short, 1)).max() == pytest.approx(vc, rel=1e-12)
    assert np.abs(one_sided(short, 2)).max() == pytest.approx(np.sqrt(vc * 10), rel=1e-12)


def test_trapezoidal_variants_and_the_lspb_pitfall() -> None:
    # cruise exists: T = h/v + v/a
    assert trapezoidal(0.0, 1.0, v_max=0.5, a_max=1.0).duration == pytest.approx(2.5)
    # v^2/a = 0.25 > h = 0.1: the usual formula would give a negative cruise (T = 0.7):
    # robotik's triangle takes 2 sqrt(h/a) and stays within v_max
    tri = trapezoidal(0.0, 0.1, v_max=0.5, a_max=1.0)
    assert tri.duration == pytest.approx(2 * np.sqrt(0.1))
    assert np.abs(one_sided(tri, 1)).max() == pytest.approx(np.sqrt(0.1))
    # a duration alone: RTB's default cruise at 1.5 h / T
    d = trapezoidal(0.0, 3.0, duration=2.0)
    assert np.abs(one_sided(d, 1)).max() == pytest.approx(1.5 * 3.0 / 2.0)
    np.testing.assert_allclose(d.breaks, [0, 2 / 3, 4 / 3, 2])
    # duration and v_max: cruise at v_max
    dv = trapezoidal(0.0, 3.0, v_max=2.0, duration=2.0)
    assert np.abs(one_sided(dv, 1)).max() == pytest.approx(2.0)
    # duration and a_max: keeps a_max
    da = trapezoidal(0.0, 3.0, a_max=4.0, duration=2.0)
    assert np.abs(one_sided(da, 2)).max() == pytest.approx(4.0)
    for traj in (tri, d, dv, da):
        assert traj.qddd is None
        _, qd, _ = traj.sample([traj.breaks[-1]])
        np.testing.assert_allclose(qd, 0.0, atol=1e-12)


def test_trapezoidal_errors_name_the_bound() -> None:
    with pytest.raises(ValueError, match=r"v_max > \|q1 - q0\| / duration = 1.5"):
        trapezoidal(0.0, 3.0, v_max=1.0, duration=2.0)
    with pytest.raises(ValueError, match=r"a_max >= 4 \|q1 - q0\| / duration\^2 = 3"):
        trapezoidal(0.0, 3.0, a_max=1.0, duration=2.0)
    with pytest.raises(ValueError, match=r"Expected duration >= 3\.5 s"):
        trapezoidal(0.0, 3.0, v_max=1.0, a_max=2.0, duration=2.0)
    with pytest.raises(ValueError, match=r"a_max .* or a duration"):
        trapezoidal(0.0, 1.0, v_max=1.0)
    with pytest.raises(ValueError, match=r"Expected a_max > 0 for every joint"):
        trapezoidal(0.0, 1.0, v_max=1.0, a_max=[1.0, 0.0][1])
    with pytest.raises(ValueError, match="sync in"):
        trapezoidal(0.0, 1.0, v_max=1.0, a_max=1.0, sync="fast")
    with pytest.raises(ValueError, match="j_max to be finite"):
        scurve(0.0, 1.0, v_max=1.0, a_max=1.0, j_max=np.inf)
    with pytest.raises(ValueError, match="same shape"):
        scurve([0.0, 1.0], [1.0], v_max=1.0, a_max=1.0, j_max=1.0)


def test_synchronised_axes_start_and_stop_together_and_phase_sync_is_a_line(rng) -> None:
    q0, q1 = rng.uniform(-2, 2, (2, 5))
    v, a, j = rng.uniform(0.2, 2, 5), rng.uniform(0.5, 5, 5), rng.uniform(2, 50, 5)
    for make in (lambda s: trapezoidal(q0, q1, v_max=v, a_max=a, sync=s),
                 lambda s: scurve(q0, q1, v_max=v, a_max=a, j_max=j, sync=s)):
        timed, phased, free = make("time"), make("phase"), make("none")
        assert timed.duration == pytest.approx(free.duration, rel=1e-12)
        assert phased.duration >= timed.duration * (1 - 1e-12)
        t = np.linspace(0, timed.duration, 400)
        # every axis moves until the end (no axis at rest before the duration is over)
        _, qd, _ = timed.sample(t[1:-1])
        assert np.all(np.abs(qd).max(axis=0) > 0)
        q, _, _ = phased.sample(np.linspace(0, phased.duration, 50))
        s = (q - q0) / (q1 - q0)
        np.testing.assert_allclose(s, s[:, :1] * np.ones(5), atol=1e-12)


def test_limits_never_exceeded_on_ten_thousand_random_cases(rng) -> None:
    # 500 batches of 20 independent axes (sync="none"): the extremes of these piecewise
    # polynomials lie on segment ends, where one_sided evaluates them exactly
    for _ in range(500):
        q0, q1 = rng.uniform(-5, 5, (2, 20)) * rng.choice([1e-3, 1.0, 10.0], (2, 20))
        v, a, j = (10.0 ** rng.uniform(-2, 2, (3, 20)))
        tr = trapezoidal(q0, q1, v_max=v, a_max=a, sync="none")
        sc = scurve(q0, q1, v_max=v, a_max=a, j_max=j, sync="none")
        for traj in (tr, sc):
            assert np.all(np.abs(one_sided(traj, 1)) <= v * (1 + 1e-9))
            assert np.all(np.abs(one_sided(traj, 2)) <= a * (1 + 1e-9))
            end = traj.sample([traj.breaks[-1]])
            np.testing.assert_allclose(end[0][0], q1, rtol=1e-12, atol=1e-12)
            np.testing.assert_allclose(end[1][0], 0.0, atol=1e-9 * v.max())
        assert np.all(np.abs(sc.jerk(0.5 * (sc.breaks[1:] + sc.breaks[:-1]))) <= j * (1 + 1e-12))
