"""Edge cases of robotik.control found in a second review (after test_control_edges.py)."""

from __future__ import annotations

import numpy as np
import pytest

from robotik.control import computed_torque, pd, pd_gravity, pid_feedforward, tracking_study
from robotik.drives import LinearDrive
from robotik.models import planar
from robotik.trajectories import JointTrajectory, quintic

LIGHT = LinearDrive(mass=1.0, viscous=0.5, coulomb=0.0, weight=0.0)
ROBOT = planar([0.5, 0.4])  # horizontal: G = 0, so a held reference needs no torque


def _held(q: list[float]) -> JointTrajectory:  # the reference at rest
    return quintic(q, q, 1.0)


def test_a_nan_state_is_refused_and_does_not_poison_the_pid_integral() -> None:
    # kp = kd = 0, ki = 1, the slide held 1 m from its reference
    ctrl = pid_feedforward(LIGHT, _held([1.0]), 0.0, 1.0, 0.0)
    ctrl(0.0, 0.0, 0.0)
    # (was: nan, and every later call nan too: the integral kept the NaN)
    with pytest.raises(ValueError, match=r"q and qd with finite entries, got q = \[nan\], "
                                         r"qd = \[0.0\] at t = 0.5 s"):
        ctrl(0.5, np.nan, 0.0)
    assert float(ctrl(1.0, 0.0, 0.0)) == pytest.approx(1.0)  # e = 1 over 1 s
    with pytest.raises(ValueError, match=r"qd = \[0.0, inf\]"):
        pd(_held([0.0, 0.0]), 1.0, 1.0)(0.5, [0.0, 0.0], [0.0, np.inf])  # was [0, -inf]
    with pytest.raises(ValueError, match="finite entries"):  # (its model checks q only)
        pd_gravity(ROBOT, _held([0.0, 0.0]), 1.0, 1.0)(0.5, [0.0, 0.0], [np.nan, 0.0])
    # huge but finite values still pass (the quick test's sum overflows; the exact one not)
    big = pd(_held([0.0, 0.0]), 0.0, 0.0)(0.5, [1e308, 1e308], [0.0, 0.0])
    np.testing.assert_array_equal(big, [0.0, 0.0])


def test_a_new_integral_gain_is_checked_like_the_others() -> None:
    ctrl = pid_feedforward(ROBOT, _held([1.0, 2.0]), 0.0, 0.0, 0.0)
    ctrl.ki = [1.0, 10.0]  # a diagonal, as kp and kd take it
    np.testing.assert_array_equal(ctrl.ki, np.diag([1.0, 10.0]))
    ctrl(0.0, [0.0, 0.0], [0.0, 0.0])
    # integral [1, 2] after 1 s: diag(1, 10) @ [1, 2] (was 1 * 1 + 10 * 2 = 21 on both)
    np.testing.assert_allclose(ctrl(1.0, [0.0, 0.0], [0.0, 0.0]), [1.0, 20.0], atol=1e-12)
    with pytest.raises(ValueError, match=r"ki as a scalar, shape \(2,\) or \(2, 2\), got "
                                         r"shape \(3,\)"):
        ctrl.ki = [1.0, 2.0, 3.0]
    with pytest.raises(ValueError, match="ki with non-negative diagonal"):
        ctrl.ki = -1.0
    with pytest.raises(ValueError, match="read-only"):
        ctrl.ki[0, 0] = 5.0


def test_a_new_torque_limit_is_checked() -> None:
    ctrl = pd(_held([1.0, 1.0]), 10.0, 0.0, tau_max=[2.0, 20.0])
    np.testing.assert_allclose(ctrl(0.0, [0.0, 0.0], [0.0, 0.0]), [2.0, 10.0])
    ctrl.tau_max = 5.0
    np.testing.assert_array_equal(ctrl.tau_max, [5.0, 5.0])
    np.testing.assert_allclose(ctrl(0.0, [0.0, 0.0], [0.0, 0.0]), [5.0, 5.0])
    # (was: accepted; np.clip to [0, 0] and [1, -1] gave 0 and -1 for every torque)
    for bad in (0.0, -1.0, [1.0, 2.0, 3.0]):
        with pytest.raises(ValueError, match=r"tau_max > 0 as a scalar or with shape \(2,\)"):
            ctrl.tau_max = bad
    ctrl.tau_max = None
    np.testing.assert_allclose(ctrl(0.0, [0.0, 0.0], [0.0, 0.0]), [10.0, 10.0])
    assert "saturated" not in repr(ctrl)


def test_a_saturated_joint_does_not_stop_the_other_joints_integral() -> None:
    # kp = kd = 0, ki = 1, both joints 0.1 rad off; joint 1 saturates at 1 mN m
    ctrl = pid_feedforward(ROBOT, _held([0.1, 0.1]), 0.0, 1.0, 0.0, tau_max=[1e-3, 1e6])
    taus = [ctrl(t, [0.0, 0.0], [0.0, 0.0]) for t in (0.0, 1.0, 2.0, 3.0)]
    # joint 2 integrates 0.1 per second (was: held at 0 with joint 1, so 0.1 every call)
    np.testing.assert_allclose([tau[1] for tau in taus], [0.0, 0.1, 0.2, 0.3], atol=1e-12)
    assert all(tau[0] == pytest.approx(1e-3) for tau in taus[1:])
    # the saturated joint's own integral held at 0: lifting the limit shows no wind-up
    ctrl.tau_max = None
    np.testing.assert_allclose(ctrl(3.0, [0.0, 0.0], [0.0, 0.0]), [0.0, 0.3], atol=1e-12)
    # a full ki couples the joints: an error that feeds the saturated torque holds too
    full = pid_feedforward(ROBOT, _held([0.1, 0.1]), 0.0, [[1.0, 1.0], [0.0, 1.0]], 0.0,
                           tau_max=[1e-3, 1e6])
    for t in (0.0, 1.0, 2.0):
        full(t, [0.0, 0.0], [0.0, 0.0])
    full.tau_max = None
    np.testing.assert_allclose(full(2.0, [0.0, 0.0], [0.0, 0.0]), [0.0, 0.0], atol=1e-12)


def test_computed_torque_refuses_a_nan_velocity_before_its_model() -> None:
    ctrl = computed_torque(ROBOT, _held([0.0, 0.0]), 100.0, 20.0)
    with pytest.raises(ValueError, match=r"qd = \[nan, 0.0\] at t = 0.25 s"):
        ctrl(0.25, [0.0, 0.0], [np.nan, 0.0])


def test_tracking_rms_error_is_the_plain_mean_over_the_equal_time_grid() -> None:
    ref = quintic([0.0, 0.0], [0.4, -0.2], 0.2)
    study = tracking_study(ROBOT, ref, {"PD": pd(ref, kp=50.0, kd=5.0)}, dt=1e-3)
    r = study.results["PD"]
    dt = np.diff(r.simulation.t)
    np.testing.assert_allclose(dt, 1e-3, rtol=1e-9)  # simulate's grid is equal
    np.testing.assert_allclose(r.rms_error, np.sqrt(np.mean(r.error**2, axis=0)))
    assert r.error[0] == pytest.approx([0.0, 0.0])  # started on the reference
    assert r.max_error == pytest.approx(np.abs(r.error).max(axis=0))
