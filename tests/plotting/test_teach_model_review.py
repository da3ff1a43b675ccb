"""Review of the teach-pendant model for silent wrong answers: the manipulability shown for a
planar arm, and the slider ranges of joints limited on one side only."""

from __future__ import annotations

import numpy as np
import pytest

from robotik.kinematics import Chain, manipulability
from robotik.models import irb1100, planar
from robotik.plotting import teach, teach_model
from robotik.robots import SerialRobot


def test_planar_2r_manipulability_is_l1_l2_sin_q2_and_zero_when_stretched() -> None:
    # Yoshikawa's own example: w = l1 l2 |sin q2| for the TCP position of a planar 2R arm;
    # the 6 x 2 world Jacobian gave w = 1.0 at the stretched (singular) configuration
    l1, l2 = 1.0, 0.5
    robot = planar([l1, l2])
    model = teach_model(robot)
    for q in np.random.default_rng(3).uniform(-np.pi, np.pi, (20, 2)):
        r = model.readout(q)
        assert r["manipulability"] == pytest.approx(l1 * l2 * abs(np.sin(q[1])), abs=1e-12)
        J = robot.jacobian(q)
        assert r["manipulability"] == pytest.approx(abs(np.linalg.det(J[:2])), abs=1e-12)
    stretched = model.readout([0.3, 0.0])
    assert stretched["singularity"]["near"]
    assert stretched["manipulability"] == pytest.approx(0.0, abs=1e-12)


def test_planar_4r_manipulability_is_that_of_x_y_phi_not_zero_everywhere() -> None:
    # the full 6 x 4 Jacobian has rank 3, so its sqrt(det(J^T J)) was 0 at every q
    robot = planar([1.0, 0.5, 0.3, 0.2])
    model = teach_model(robot)
    q = np.array([0.3, 0.5, 0.7, 0.2])
    Jt = robot.jacobian(q)[[0, 1, 5]]  # x, y and the rotation about z (world frame)
    expected = np.sqrt(np.linalg.det(Jt @ Jt.T))
    assert expected > 0.1
    r = model.readout(q)
    assert r["manipulability"] == pytest.approx(expected, rel=1e-12)
    assert not r["singularity"]["near"]


def test_planar_3r_and_spatial_arms_keep_the_full_jacobian_value() -> None:
    robot = planar([1.0, 0.5, 0.3])
    q = np.array([0.3, 0.9, -0.4])
    assert teach_model(robot).readout(q)["manipulability"] == pytest.approx(
        manipulability(robot.jacobian(q)), rel=1e-12)
    arm = irb1100()
    qa = np.deg2rad([10.0, 20.0, -30.0, 40.0, 50.0, 60.0])
    assert teach_model(arm).readout(qa)["manipulability"] == pytest.approx(
        manipulability(arm.jacobian(qa)), rel=1e-12)


def one_sided_robot() -> SerialRobot:
    T = np.eye(4)
    T[0, 3] = 0.05
    chain = Chain(placements=[np.eye(4), T], axes=[[0, 0, 1], [1, 0, 0]],
                  prismatic=[False, True], flange=np.eye(4))
    # joint 1 limited to q1 <= -4 rad only, joint 2 (prismatic) to q2 >= 0.5 m only
    return SerialRobot(chain, lower=[-np.inf, 0.5], upper=[-4.0, np.inf])


def test_one_sided_limits_give_ranges_on_the_allowed_side_and_a_home_inside() -> None:
    robot = one_sided_robot()
    model = teach_model(robot)
    # the open end lies one span (pi for a revolute joint) past the finite one; it was
    # lower = -pi > upper = -4 and lower = 0.5 > upper = 0.1 (the robot's 0.1 m span)
    np.testing.assert_allclose(model.lower, [-4.0 - np.pi, 0.5])
    np.testing.assert_allclose(model.upper, [-4.0, 0.6])
    # zeros clipped into the limits (was q2 = 0.1 m, below its limit 0.5 m: a red slider)
    np.testing.assert_allclose(model.zero, [-4.0, 0.5])
    assert bool(robot.within_limits(model.home))
    assert model.readout(model.home)["within_limits"].all()
    t = teach(robot)
    for slider, lo, hi in zip(t.sliders, model.lower * model.scale, model.upper * model.scale,
                              strict=True):
        assert slider.valmin == pytest.approx(lo) and slider.valmax == pytest.approx(hi)
        assert slider.valmin < slider.valmax


def test_ordinary_one_sided_limits_keep_the_half_turn_span() -> None:
    # the usual case (a finite end on its own side of zero) is unchanged: -pi .. 3 rad
    base = planar([1.0, 0.5])
    robot = base.replace(lower=[-np.inf, -1.0], upper=[3.0, np.inf])
    model = teach_model(robot)
    np.testing.assert_allclose(model.lower, [-np.pi, -1.0])
    np.testing.assert_allclose(model.upper, [3.0, np.pi])
