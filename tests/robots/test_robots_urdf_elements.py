"""URDF elements: read (joints, inertials, visuals), skipped knowingly (geometry, simulator and
controller tags) or refused by name (mimic on the chain, unknown or dynamics-changing tags)."""

from __future__ import annotations

import re

import numpy as np
import pytest

from robotik.robots import LinkVisual, SerialRobot
from robotik.robots._urdf import matrix_from_rpy

ARM = """<robot name="arm">
  {robot_extra}
  <material name="blue"><color rgba="0 0 1 1"/></material>
  <link name="base">
    <visual><geometry><box size="0.2 0.2 0.1"/></geometry><material name="blue"/></visual>
  </link>
  <link name="l1">{link_extra}
    <inertial><mass value="2"/><origin xyz="0 0 0.1"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.05"/></inertial>
    <visual><origin xyz="0 0 0.2" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05" length="0.4"/></geometry>
      <material name="red"><color rgba="1 0 0 1"/></material></visual>
  </link>
  <link name="l2">
    <visual><geometry><mesh filename="package://arm/l2.stl" scale="0.001 0.001 0.001"/>
      </geometry></visual>
  </link>
  <link name="tip"><visual><origin xyz="0.01 0 0"/><geometry><sphere radius="0.02"/></geometry>
    </visual></link>
  <link name="finger"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 0 1"/>{joint_extra}
    <limit lower="-1" upper="1" effort="10" velocity="2"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.4" rpy="0 0.3 0"/><axis xyz="0 1 0"/>{j2_extra}
    <limit lower="-1" upper="1" effort="10" velocity="2"/></joint>
  <joint name="flange" type="fixed"><parent link="l2"/><child link="tip"/>
    <origin xyz="0.3 0 0"/></joint>
  <joint name="finger_joint" type="prismatic"><parent link="tip"/><child link="finger"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.04" effort="10" velocity="1"/>
    {finger_extra}</joint>
</robot>"""


def arm(**extra: str) -> str:
    fields = {"robot_extra": "", "link_extra": "", "joint_extra": "", "j2_extra": "",
              "finger_extra": ""}
    return ARM.format(**{**fields, **extra})


def load(text: str, **kw: str | None) -> SerialRobot:
    return SerialRobot.from_urdf(text, tip_link=kw.get("tip_link", "tip"))


def test_harmless_elements_are_skipped_and_change_nothing() -> None:
    plain = load(arm())
    busy = load(arm(
        robot_extra="""<gazebo reference="l1"><mu1>0.2</mu1></gazebo>
          <transmission name="t1"><joint name="j1"/><actuator name="m1"/></transmission>
          <sensor name="cam"/><ros2_control name="arm" type="system"/>""",
        link_extra="""<collision><geometry><box size="1 1 1"/></geometry></collision>
          <contact><lateral_friction value="1.0"/></contact><kinematic>0</kinematic>
          <gravity>1</gravity><origin xyz="0 0 0" rpy="0 0 0"/>""",
        joint_extra="""<calibration rising="0.1"/><dynamics damping="0.5" friction="0.2"/>
          <safety_controller soft_lower_limit="-0.9" soft_upper_limit="0.9" k_position="10"
           k_velocity="1"/>"""))
    q = np.array([[0.3, -0.2], [1.0, 0.5]])
    np.testing.assert_array_equal(busy.forward_kinematics(q), plain.forward_kinematics(q))
    np.testing.assert_array_equal(busy.chain.inertias, plain.chain.inertias)
    np.testing.assert_array_equal(busy.chain.viscous, [0.5, 0.0])  # <dynamics> is read
    np.testing.assert_array_equal(busy.chain.coulomb, [0.2, 0.0])


def test_mimic_joint_on_the_chain_is_refused_naming_element_joint_and_file(tmp_path) -> None:
    path = tmp_path / "arm.urdf"
    path.write_text(arm(j2_extra='<mimic joint="j1" multiplier="2" offset="0"/>'))
    with pytest.raises(ValueError, match=re.escape(
            f"URDF element <mimic> of joint 'j2' (it follows joint 'j1') on the chain from "
            f"'base' to 'tip' in file '{path}': robotik has no coupled joints")):
        SerialRobot.from_urdf(path, tip_link="tip")
    # the same mimic in URDF text: the message says so
    with pytest.raises(ValueError, match=r"joint 'j2' .* in the URDF text: robotik has no"):
        load(arm(j2_extra='<mimic joint="j1"/>'))


def test_mimic_joint_off_the_chain_does_not_matter() -> None:
    robot = load(arm(finger_extra='<mimic joint="j2" multiplier="-1"/>'))
    assert robot.joint_names == ("j1", "j2")
    with pytest.raises(ValueError, match="<mimic> of joint 'finger_joint'"):
        load(arm(finger_extra='<mimic joint="j2"/>'), tip_link="finger")


@pytest.mark.parametrize(("where", "extra", "element", "scope"), [
    ("joint_extra", "<spring stiffness='100'/>", "spring", "joint 'j1'"),
    ("link_extra", "<buoyancy volume='1'/>", "buoyancy", "link 'l1'"),
    ("robot_extra", "<loop_joint name='closure'/>", "loop_joint", "<robot>"),
])
def test_unknown_elements_are_refused_by_name(where: str, extra: str, element: str,
                                              scope: str, tmp_path) -> None:
    path = tmp_path / "arm.urdf"
    path.write_text(arm(**{where: extra}))
    with pytest.raises(ValueError, match=re.escape(
            f"URDF element <{element}> in {scope} of file '{path}' is not one robotik reads "
            f"or knows to be harmless")):
        SerialRobot.from_urdf(path, tip_link="tip")


def test_unknown_element_in_an_inertial_is_refused() -> None:
    text = arm().replace("<mass value=\"2\"/>", "<mass value=\"2\"/><added_mass value=\"1\"/>")
    with pytest.raises(ValueError, match=r"<added_mass> in the <inertial> of link 'l1'"):
        load(text)


@pytest.mark.parametrize(("extra", "message"), [
    ("<gravity>0</gravity>", "<gravity>0</gravity> in link 'l1'"),
    ("<kinematic>true</kinematic>", "<kinematic>true</kinematic> in link 'l1'"),
    ("<origin xyz='0 0 0.1'/>", "<origin> directly in link 'l1'"),
])
def test_link_tags_that_would_change_the_model_are_refused(extra: str, message: str) -> None:
    with pytest.raises(ValueError, match=re.escape(message)):
        load(arm(link_extra=extra))


def test_visuals_are_kept_as_plain_data_in_the_body_frames() -> None:
    robot = load(arm())
    by_link = {v.link: v for v in robot.visuals}
    assert set(by_link) == {"base", "l1", "l2", "tip"}
    assert all(isinstance(v, LinkVisual) for v in robot.visuals)
    base, l1, l2, tip = (by_link[k] for k in ("base", "l1", "l2", "tip"))
    assert (base.body, base.kind, base.size, base.rgba) == (0, "box", (0.2, 0.2, 0.1),
                                                            (0.0, 0.0, 1.0, 1.0))
    assert (l1.body, l1.kind, l1.size, l1.rgba) == (1, "cylinder", (0.05, 0.4),
                                                    (1.0, 0.0, 0.0, 1.0))
    expected = np.eye(4)
    expected[:3, :3] = matrix_from_rpy((0.0, np.pi / 2, 0.0))
    expected[:3, 3] = [0.0, 0.0, 0.2]
    np.testing.assert_allclose(l1.origin, expected, atol=1e-15)
    assert (l2.body, l2.kind, l2.filename, l2.scale) == (2, "mesh", "package://arm/l2.stl",
                                                         (0.001, 0.001, 0.001))
    # the tip is fixed to link 2: its visual sits in body 2, behind the fixed joint's origin
    assert (tip.body, tip.kind, tip.size) == (2, "sphere", (0.02,))
    np.testing.assert_allclose(tip.origin[:3, 3], [0.31, 0.0, 0.0], atol=1e-15)
    # the world pose of a visual: the body's frame times its origin
    q = np.array([0.4, -0.7])
    frames = robot.link_frames(q)
    np.testing.assert_allclose(frames[2] @ tip.origin[:, 3],
                               robot.forward_kinematics(q) @ [0.01, 0.0, 0.0, 1.0], atol=1e-12)
    # derived robots keep them; DH robots have none
    assert robot.with_tool(np.eye(4)).visuals == robot.visuals
    assert SerialRobot.from_modified_dh([[0, 0, 0, 0.3]]).visuals == ()
