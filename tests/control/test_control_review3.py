"""Edge cases of robotik.control from a fourth review (after test_control_review2.py).

The public Controller class called directly checks its gains and limits as the factory
functions do, and a bool time is refused instead of being read as 1 s.
"""

from __future__ import annotations

import numpy as np
import pytest

from robotik.control import Controller, pd, pid_feedforward
from robotik.models import planar
from robotik.trajectories import quintic

ROBOT = planar([0.5, 0.4])
REF = quintic([0.0, 0.0], [1.0, 1.0], 1.0)  # q_ref(0.5) = [0.5, 0.5]


def test_the_controller_class_takes_gains_as_the_factories_do() -> None:
    rest = [0.0, 0.0]
    # a diagonal as a vector: tau = kp e = [1, 2] * 0.5 (was a (2, 2) matrix diag(0.5, 1))
    direct = Controller("pd", REF, [1.0, 2.0], [0.0, 0.0])
    tau = direct(0.5, rest, rest)
    assert tau.shape == (2,)
    np.testing.assert_allclose(tau, [0.5, 1.0], rtol=1e-14)
    np.testing.assert_array_equal(tau, pd(REF, [1.0, 2.0], 0.0)(0.5, rest, rest))
    np.testing.assert_array_equal(direct.kp, np.diag([1.0, 2.0]))
    # a scalar gain (was numpy's "Input must be 1- or 2-d")
    np.testing.assert_allclose(Controller("pd", REF, 3.0, 0.0)(0.5, rest, rest), [1.5, 1.5])
    # a scalar ki (was a matmul error at the first call): kp = kd = 0, e = q_ref
    pid = Controller("pid_feedforward", REF, 0.0, 0.0, ki=2.0, model=ROBOT)
    twin = pid_feedforward(ROBOT, REF, 0.0, 2.0, 0.0)
    for t in (0.0, 0.25, 0.5):
        np.testing.assert_array_equal(pid(t, rest, rest), twin(t, rest, rest))
    integral = 0.25 * (REF.sample(0.25)[0] + REF.sample(0.5)[0])  # rectangle rule
    np.testing.assert_allclose(pid(0.5, rest, rest) - ROBOT.inverse_dynamics(*REF.sample(0.5)),
                               2.0 * integral, rtol=1e-12)
    with pytest.raises(ValueError, match=r"kd as a scalar, shape \(2,\) or \(2, 2\), got "
                                         r"shape \(3,\)"):
        Controller("pd", REF, 1.0, [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="kp with non-negative diagonal"):
        Controller("pd", REF, [-1.0, 1.0], 0.0)


def test_the_controller_class_checks_its_torque_limit() -> None:
    rest = [0.0, 0.0]
    kp, kd = 10.0 * np.eye(2), np.zeros((2, 2))  # (matrices: taken before, too)
    # (was: accepted; np.clip to [1, -1] gave -1 for every torque, [0, 0] gave 0)
    for bad in (-1.0, 0.0, [1.0, 2.0, 3.0]):
        with pytest.raises(ValueError, match=r"tau_max > 0 as a scalar or with shape \(2,\)"):
            Controller("pd", REF, kp, kd, tau_max=np.array(bad))
    ctrl = Controller("pd", REF, kp, kd, tau_max=2.0)  # 10 * 0.5 = 5, clipped to 2
    np.testing.assert_array_equal(ctrl.tau_max, [2.0, 2.0])
    np.testing.assert_allclose(ctrl(0.5, rest, rest), [2.0, 2.0])


def test_a_bool_time_is_refused() -> None:
    ctrl = pd(REF, 1.0, 0.0)
    rest = [0.0, 0.0]
    # (was: read as t = 1 s, the end of the reference: [1, 1])
    for t in (True, np.bool_(False)):
        with pytest.raises(ValueError, match="t as a time in s, got the bool"):
            ctrl(t, rest, rest)
    np.testing.assert_allclose(ctrl(np.float64(1.0), rest, rest), [1.0, 1.0])
    np.testing.assert_allclose(ctrl(1, rest, rest), [1.0, 1.0])
