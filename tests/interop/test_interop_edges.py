"""to_pinocchio at the edges: no joints, friction ranges, reserved names, prismatic chains."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import robotik.transforms as tf
from robotik.interop.pinocchio import to_pinocchio
from robotik.kinematics import Chain
from robotik.models import irb1100, planar, scara
from robotik.robots import SerialRobot


def _no_joint_robot():
    chain = Chain(placements=np.zeros((0, 4, 4)), axes=np.zeros((0, 3)), prismatic=[],
                  base=tf.trans_z(1.0) @ tf.rot_x(0.5), flange=tf.trans_x(0.5),
                  tool=tf.rot_z(0.3) @ tf.trans_y(0.2))
    return SerialRobot(chain)


def test_robot_without_joints_keeps_its_base():
    # before: the flange and tcp frames sat on the universe without the base,
    # oMf[tcp] = flange @ tool: z was 0 instead of 1 m (and the base's tilt was lost)
    robot = _no_joint_robot()
    model, tcp = to_pinocchio(robot)
    data = model.createData()
    pin.framesForwardKinematics(model, data, np.zeros(0))
    expected = robot.forward_kinematics(np.zeros(0))
    np.testing.assert_allclose(expected, robot.base @ robot.flange @ robot.tool, atol=1e-15)
    np.testing.assert_allclose(data.oMf[tcp].homogeneous, expected, atol=1e-15)
    flange = data.oMf[model.getFrameId("flange", pin.FrameType.OP_FRAME)].homogeneous
    np.testing.assert_allclose(flange, robot.base @ robot.flange, atol=1e-15)
    assert model.nq == 0


def test_coulomb_friction_is_a_symmetric_dry_friction_range():
    # before: lowerDryFrictionLimit stayed -0 while upperDryFrictionLimit = coulomb;
    # Pinocchio's own URDF parser gives [-f_c, f_c]
    robot = irb1100()
    model, _ = to_pinocchio(robot)
    np.testing.assert_array_equal(model.upperDryFrictionLimit, robot.chain.coulomb)
    np.testing.assert_array_equal(model.lowerDryFrictionLimit, -robot.chain.coulomb)
    np.testing.assert_array_equal(model.friction, robot.chain.coulomb)
    np.testing.assert_array_equal(model.damping, robot.chain.viscous)
    np.testing.assert_array_equal(model.lowerDryFrictionLimit,
                                  [-1.2, -1.5, -0.9, -0.3, -0.3, -0.15])


def test_friction_range_matches_pinocchios_urdf_parser(tmp_path):
    urdf = """<robot name="r"><link name="a"/>
      <link name="b"><inertial><mass value="1"/><origin xyz="0.1 0 0"/>
        <inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
        <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="5" velocity="2"/>
        <dynamics friction="0.5" damping="0.1"/></joint></robot>"""
    path = tmp_path / "r.urdf"
    path.write_text(urdf)
    reference = pin.buildModelFromUrdf(str(path))
    robot = SerialRobot.from_urdf(path)
    model, _ = to_pinocchio(robot)
    np.testing.assert_array_equal(model.damping, [0.1])
    np.testing.assert_array_equal(model.lowerDryFrictionLimit,
                                  reference.lowerDryFrictionLimit)
    np.testing.assert_array_equal(model.upperDryFrictionLimit,
                                  reference.upperDryFrictionLimit)


@pytest.mark.parametrize(("names", "index", "bad"), [
    (("universe", "j2"), 1, "universe"),   # before: model.getJointId("universe") == 0
    (("j1", "universe"), 2, "universe"),   # before: Pinocchio's "Several frames match"
    (("tcp", "j2"), 1, "tcp"),             # before: two frames "tcp", getFrameId failed
    (("j1", "flange"), 2, "flange"),
    (("base", "j2"), 1, "base"),
])
def test_reserved_joint_names_are_refused(names, index, bad):
    robot = planar([1.0, 0.5]).replace(joint_names=names)
    with pytest.raises(ValueError, match=rf"got joint {index} named '{bad}'; rename it"):
        to_pinocchio(robot)


def test_frames_are_unique_by_name():
    model, tcp = to_pinocchio(irb1100())
    names = [f.name for f in model.frames]
    assert len(names) == len(set(names))
    assert model.getFrameId("tcp") == tcp
    assert model.getJointId("axis1") == 1


def _prismatic_chain(rng, n):
    placements = []
    for _ in range(n):
        A = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        A[:, 0] *= np.sign(np.linalg.det(A))
        placements.append(tf.transform_from(A, rng.normal(size=3)))
    axes = rng.normal(size=(n, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    axes[0] = [0.0, 0.0, -1.0]  # a negative unit axis: an unaligned joint in Pinocchio
    B = rng.normal(size=(n, 3, 3))
    chain = Chain(placements=placements, axes=axes, prismatic=np.ones(n, bool),
                  offsets=rng.normal(size=n), base=tf.rot_y(2.0) @ tf.trans_x(0.3),
                  flange=tf.trans_z(0.1), tool=tf.rot_x(0.7),
                  masses=rng.uniform(0.5, 2.0, n), coms=rng.normal(size=(n, 3)),
                  inertias=B @ np.swapaxes(B, 1, 2) + 0.1 * np.eye(3))
    return SerialRobot(chain, name="PPP")


@pytest.mark.parametrize("factory", [lambda rng: _prismatic_chain(rng, 3),
                                     lambda rng: scara().with_base(tf.rot_x(np.pi / 2)),
                                     lambda rng: irb1100("0.475").with_base(
                                         tf.rot_z(0.4) @ tf.rot_y(np.pi)).with_tool(
                                         tf.trans_z(0.12))])
def test_kinematics_and_dynamics_match_pinocchio(factory, rng):
    robot = factory(rng)
    model, tcp = to_pinocchio(robot)
    data = model.createData()
    n = robot.n_joints
    for q, v, a in rng.uniform(-2, 2, (8, 3, n)):
        pin.computeJointJacobians(model, data, q)
        pin.framesForwardKinematics(model, data, q)
        np.testing.assert_allclose(data.oMf[tcp].homogeneous, robot.forward_kinematics(q),
                                   atol=1e-13)
        J = pin.getFrameJacobian(model, data, tcp, pin.LOCAL_WORLD_ALIGNED)
        np.testing.assert_allclose(J, robot.jacobian(q), atol=1e-13)
        J_tool = pin.getFrameJacobian(model, data, tcp, pin.LOCAL)
        np.testing.assert_allclose(J_tool, robot.jacobian(q, frame="tool"), atol=1e-13)
        tau = robot.inverse_dynamics(q, v, a) - robot.friction_torques(v)
        np.testing.assert_allclose(pin.rnea(model, data, q, v, a), tau, atol=1e-12)
        M = pin.crba(model, data, q)
        np.testing.assert_allclose(np.triu(M), np.triu(robot.mass_matrix(q)), atol=1e-12)
