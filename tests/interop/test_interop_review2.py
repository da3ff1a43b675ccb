"""to_pinocchio review 2: independent peers for friction, payload, TCP wrench, gravity, DH.

Each test compares the converted model with something not computed by robotik's own
kernels: Pinocchio's algorithms on a model built another way, a hand-written DH product or
a finite-difference gradient of the potential energy.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from example_robot_data.robots_loader import ROBOTS, getModelPath

import robotik.transforms as tf
from robotik.interop.pinocchio import to_pinocchio
from robotik.models import irb1100, scara
from robotik.robots import SerialRobot


def test_pinocchio_dynamics_leave_the_joint_friction_out():
    # documented in to_pinocchio: damping and dry friction are copied as data, but rnea and
    # aba do not apply them (the irb1100 has friction)
    robot = irb1100()
    model, _ = to_pinocchio(robot)
    data = model.createData()
    q = np.deg2rad([10, 20, -30, 40, 50, 60])
    v, a = np.full(6, 0.5), np.zeros(6)
    friction = robot.friction_torques(v)
    np.testing.assert_allclose(friction, np.array(robot.chain.viscous) * 0.5
                               + robot.chain.coulomb, atol=1e-15)
    np.testing.assert_allclose(pin.rnea(model, data, q, v, a),
                               robot.inverse_dynamics(q, v, a) - friction, atol=1e-12)
    tau = np.array([3.0, 20.0, 5.0, 0.5, 0.4, 0.1])
    np.testing.assert_allclose(pin.aba(model, data, q, v, tau),
                               robot.forward_dynamics(q, v, tau + friction), atol=1e-10)
    np.testing.assert_array_equal(model.armature, np.zeros(6))


def test_payload_equals_a_body_appended_at_the_tcp_in_pinocchio(rng):
    robot = irb1100().with_tool(tf.trans_z(0.1) @ tf.rot_x(0.4))
    com = np.array([0.01, 0.02, 0.05])
    inertia = np.array([[0.02, 0.001, 0.0], [0.001, 0.03, 0.002], [0.0, 0.002, 0.025]])
    loaded, _ = to_pinocchio(robot.with_payload(2.0, com, inertia))
    peer, tcp = to_pinocchio(robot)
    frame = peer.frames[tcp]
    peer.appendBodyToJoint(frame.parentJoint, pin.Inertia(2.0, com, inertia), frame.placement)
    for q, v, a in rng.uniform(-2, 2, (5, 3, 6)):
        np.testing.assert_allclose(pin.rnea(loaded, loaded.createData(), q, v, a),
                                   pin.rnea(peer, peer.createData(), q, v, a), atol=1e-12)


@pytest.mark.parametrize("factory", [
    lambda: irb1100().with_tool(tf.trans_z(0.1) @ tf.rot_x(0.4)).with_base(tf.rot_y(0.3)),
    scara])
def test_tcp_wrench_is_pinocchios_external_force_with_the_opposite_sign(factory, rng):
    # f_tcp is the wrench the tool exerts on the environment (world-aligned at the TCP);
    # Pinocchio's fext is the force acting on the body, in the joint frame
    robot = factory()
    model, tcp = to_pinocchio(robot)
    data = model.createData()
    n = robot.n_joints
    for q, v, a in rng.uniform(-1, 1, (4, 3, n)):
        f = rng.normal(size=6)
        pin.framesForwardKinematics(model, data, q)
        at_tcp = pin.SE3(np.eye(3), data.oMf[tcp].translation)
        on_body = data.oMi[n].actInv(at_tcp.act(pin.Force(-f[:3], -f[3:])))
        fext = [pin.Force.Zero() for _ in range(model.njoints)]
        fext[n] = on_body
        np.testing.assert_allclose(
            pin.rnea(model, data, q, v, a, fext),
            robot.inverse_dynamics(q, v, a, f_tcp=f) - robot.friction_torques(v), atol=1e-12)


def test_any_gravity_direction_matches_pinocchio(rng):
    robot = irb1100("0.475").with_base(tf.rot_x(0.7))
    model, _ = to_pinocchio(robot)
    g = np.array([1.0, -2.0, -9.0])
    model.gravity = pin.Motion(np.r_[g, 0.0, 0.0, 0.0])
    data = model.createData()
    for q in rng.uniform(-2, 2, (5, 6)):
        np.testing.assert_allclose(pin.computeGeneralizedGravity(model, data, q),
                                   robot.gravity_torques(q, gravity=g), atol=1e-12)


def _rx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _rz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def _dh_frames(convention, rows, types, q):
    """World poses of DH frames 1..n, written as the DH formulas read."""
    T, out = np.eye(4), []
    for i, row in enumerate(rows):
        theta, d = (row[0], row[1]) if convention == "standard" else (row[2], row[3])
        if types[i] == "R":
            theta = theta + q[i]
        else:
            d = d + q[i]
        if convention == "standard":
            T = T @ _rz(theta) @ tf.trans_z(d) @ tf.trans_x(row[2]) @ _rx(row[3])
        else:
            T = T @ _rx(row[0]) @ tf.trans_x(row[1]) @ _rz(theta) @ tf.trans_z(d)
        out.append(T)
    return out


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_dh_robots_with_prismatic_joints_and_offsets_against_the_dh_formulas(convention, rng):
    n, types = 4, "RPRP"
    rows = rng.uniform(-1, 1, (n, 4))  # every offset (theta and d) non-zero
    masses = rng.uniform(1, 2, n)
    coms = 0.2 * rng.normal(size=(n, 3))  # in DH frame i, both conventions
    build = (SerialRobot.from_standard_dh if convention == "standard"
             else SerialRobot.from_modified_dh)
    robot = build(rows, joint_types=types, masses=masses, coms=coms,
                  inertias=np.zeros((n, 3, 3)))
    model, tcp = to_pinocchio(robot)
    data = model.createData()
    gravity = np.array([0.0, 0.0, -9.81])

    def potential(q):
        return sum(-m * gravity @ (F[:3, :3] @ c + F[:3, 3])
                   for m, c, F in zip(masses, coms, _dh_frames(convention, rows, types, q),
                                      strict=True))

    h = 1e-6
    for q in rng.uniform(-1, 1, (4, n)):
        pin.framesForwardKinematics(model, data, q)
        np.testing.assert_allclose(data.oMf[tcp].homogeneous,
                                   _dh_frames(convention, rows, types, q)[-1], atol=1e-14)
        grad = [(potential(q + h * e) - potential(q - h * e)) / (2 * h) for e in np.eye(n)]
        np.testing.assert_allclose(pin.computeGeneralizedGravity(model, data, q), grad,
                                   atol=1e-7)


def test_continuous_urdf_joints_become_unlimited_revolute_joints(rng):
    # Pinocchio's own parser makes a continuous joint a (cos, sin) joint with nq = 2; the
    # converted model keeps one angle per joint, limits -inf..inf, and the same dynamics
    loader = ROBOTS["kinova"]
    path = (f"{getModelPath(loader.path)}/{loader.path}/{loader.urdf_subpath}/"
            f"{loader.urdf_filename}")
    reference = pin.buildModelFromUrdf(path)
    robot = SerialRobot.from_urdf(path)
    model, _ = to_pinocchio(robot)
    continuous = [reference.joints[i].nq == 2 for i in range(1, reference.njoints)]
    assert continuous == [True, False, False, True, False, True]
    assert model.nq == model.nv == reference.nv == 6
    np.testing.assert_array_equal(np.isinf(model.upperPositionLimit), continuous)
    np.testing.assert_array_equal(np.isinf(model.lowerPositionLimit), continuous)
    np.testing.assert_array_equal(model.velocityLimit, reference.velocityLimit)
    np.testing.assert_array_equal(model.effortLimit, reference.effortLimit)

    def reference_q(q):
        return np.concatenate([[np.cos(x), np.sin(x)] if c else [x]
                               for x, c in zip(q, continuous, strict=True)])

    data, reference_data = model.createData(), reference.createData()
    for q, v, a in rng.uniform(-3, 3, (5, 3, 6)):
        np.testing.assert_allclose(pin.rnea(model, data, q, v, a),
                                   pin.rnea(reference, reference_data, reference_q(q), v, a),
                                   atol=1e-12)
