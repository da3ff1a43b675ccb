"""URDF import at its edges: what real files contain (spec defaults, odd numbers, massless
links, repeated elements, loops), cross-checked against Pinocchio (urdfdom's reading) or a
hand computation, and refused by name where the file is not valid URDF."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from robotik.dynamics import inverse_dynamics
from robotik.robots import SerialRobot
from robotik.robots._urdf import matrix_from_rpy

LIMIT = '<limit lower="-2" upper="2" effort="10" velocity="3"/>'
INERTIA = '<inertia ixx="0.3" ixy="0.01" ixz="0.02" iyy="0.4" iyz="0.03" izz="0.5"/>'


def one_joint(joint: str = f'<axis xyz="0 0 1"/>{LIMIT}', kind: str = "revolute",
              inertial: str = f'<inertial><mass value="2"/>{INERTIA}</inertial>',
              extra: str = "") -> str:
    """A 1-joint URDF: base -> j1 -> l1, with ``joint`` inside <joint> (after parent/child)."""
    return f"""<robot name="one"><link name="base"/><link name="l1">{inertial}</link>{extra}
  <joint name="j1" type="{kind}"><parent link="base"/><child link="l1"/>
    {joint}</joint></robot>"""


# Links listed after the joints that use them and out of order, non-unit and oblique axes,
# rotated and offset inertial frames, a fixed joint (with its own inertial link) between two
# movable joints, a prismatic and a continuous joint, scientific notation, extra whitespace.
EDGE = """<robot name="edge">
  <joint name="j2" type="prismatic"><parent link="l1b"/><child link="l2"/>
    <origin xyz="1e-1 0 4.0E-1" rpy="0.2 -0.3 2.5"/><axis xyz="0 3 4"/>
    <limit lower="0" upper="0.5" effort="100" velocity="1"/></joint>
  <link name="l3"><inertial><origin xyz="0.05 -0.02 0.1" rpy="1.0 0.5 -0.4"/>
    <mass value="0.7"/>
    <inertia ixx="0.02" ixy="0.001" ixz="-0.002" iyy="0.03" iyz="0.003" izz="0.04"/>
  </inertial></link>
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0.1 0.2 0.3" rpy="0.3 -0.7 1.2"/><mass value="2"/>
    <inertia ixx="0.3" ixy="0.01" ixz="0.02" iyy="0.4" iyz="0.03" izz="0.5"/></inertial></link>
  <link name="l1b"><inertial><origin xyz="-0.1 0.05 0.02" rpy="-0.5 0.9 0.1"/>
    <mass value="5e-1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.025"/></inertial></link>
  <link name="l2"><inertial><mass value="1.5"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="tip"><inertial><origin xyz="0.01 0.02 0.03" rpy="0.1 0.2 0.3"/>
    <mass value="0.2"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.003"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="  0 0   0.3 " rpy="0.1 0.2 0.3"/><axis xyz="0.0  1  1"/>
    <limit lower="-2" upper="2" effort="10" velocity="3"/></joint>
  <joint name="fix1" type="fixed"><parent link="l1"/><child link="l1b"/>
    <origin xyz="0 0.2 0" rpy="0.4 0 -1.1"/><axis xyz="0 0 0"/></joint>
  <joint name="j3" type="continuous"><parent link="l2"/><child link="l3"/>
    <origin xyz="0 0.1 0.2" rpy="3.0 1.4 -2.9"/><axis xyz="-1 2 -0.5"/>
    <limit lower="-1" upper="1" effort="5" velocity="4"/></joint>
  <joint name="fix3" type="fixed"><parent link="l3"/><child link="tip"/>
    <origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/></joint>
</robot>"""


def pin_configuration(model: pin.Model, robot: SerialRobot, q: np.ndarray) -> np.ndarray:
    """Pinocchio's q for robotik's q (a continuous joint is (cos q, sin q) there)."""
    qp = pin.neutral(model)
    for name, value in zip(robot.joint_names, q, strict=True):
        joint = model.joints[model.getJointId(name)]
        if joint.nq == 2:
            qp[joint.idx_q : joint.idx_q + 2] = np.cos(value), np.sin(value)
        else:
            qp[joint.idx_q] = value
    return qp


def check_against_pinocchio(text: str, rng: np.random.Generator, tip: str | None = None,
                            samples: int = 10) -> None:
    """Joint frames, the tip frame and inverse dynamics equal Pinocchio's."""
    robot = SerialRobot.from_urdf(text, tip_link=tip)
    model = pin.buildModelFromXML(text)
    data = model.createData()
    n = robot.n_joints
    for q, qd, qdd in rng.uniform(-1, 1, (samples, 3, n)):
        qp = pin_configuration(model, robot, q)
        pin.framesForwardKinematics(model, data, qp)
        frames = robot.link_frames(q)
        for i, name in enumerate(robot.joint_names):
            np.testing.assert_allclose(frames[i + 1], data.oMi[model.getJointId(name)]
                                       .homogeneous, atol=1e-12)
        if tip is not None:
            np.testing.assert_allclose(frames[-1], data.oMf[model.getFrameId(tip)].homogeneous,
                                       atol=1e-12)
        np.testing.assert_allclose(inverse_dynamics(robot, q, qd, qdd),
                                   pin.rnea(model, data, qp, qd, qdd), atol=1e-12)


# ------------------------------------------------------------------ right before, kept right
def test_edge_chain_matches_pinocchio(rng: np.random.Generator) -> None:
    robot = SerialRobot.from_urdf(EDGE, tip_link="tip")
    assert robot.joint_names == ("j1", "j2", "j3")
    assert robot.chain.prismatic.tolist() == [False, True, False]
    np.testing.assert_allclose(robot.chain.axes, [[0, 2 ** -0.5, 2 ** -0.5], [0, 0.6, 0.8],
                                                  np.array([-1, 2, -0.5]) / 2.29128784747792])
    # body 1 = l1 + l1b (fixed); body 3 = l3 + tip (fixed); continuous: no position limits
    np.testing.assert_allclose(robot.chain.masses, [2.5, 1.5, 0.9])
    np.testing.assert_array_equal(robot.lower, [-2, 0, -np.inf])
    np.testing.assert_array_equal(robot.upper, [2, 0.5, np.inf])
    check_against_pinocchio(EDGE, rng, tip="tip")


def test_rpy_of_an_inertial_rotates_the_inertia_into_the_link_frame() -> None:
    robot = SerialRobot.from_urdf(one_joint(inertial=(
        '<inertial><origin xyz="0.1 -0.2 0.3" rpy="0.3 -0.7 1.2"/><mass value="2"/>'
        f"{INERTIA}</inertial>")))
    R = matrix_from_rpy((0.3, -0.7, 1.2))
    inertia = np.array([[0.3, 0.01, 0.02], [0.01, 0.4, 0.03], [0.02, 0.03, 0.5]])
    np.testing.assert_allclose(robot.chain.inertias[0], R @ inertia @ R.T, atol=1e-15)
    np.testing.assert_allclose(robot.chain.coms[0], [0.1, -0.2, 0.3])


# ------------------------------------------------------------------ numbers
def test_numbers_with_underscores_are_refused_not_read_as_other_numbers() -> None:
    # Python's float("1_0") is 10.0; urdfdom (C strtod) refuses it: it is no URDF number
    with pytest.raises(ValueError, match=r"Malformed number in <origin xyz> of joint 'j1': "
                                         r"'1_0 0 0'"):
        SerialRobot.from_urdf(one_joint(f'<origin xyz="1_0 0 0"/><axis xyz="0 0 1"/>{LIMIT}'))
    with pytest.raises(ValueError, match=r"Malformed number in <limit> of joint 'j1' lower: "
                                         r"'-1_5'"):
        SerialRobot.from_urdf(one_joint('<axis xyz="0 0 1"/><limit lower="-1_5" upper="2" '
                                        'effort="10" velocity="3"/>'))
    with pytest.raises(ValueError, match=r"Malformed number in <inertial> of link 'l1' <mass> "
                                         r"value: '2_0'"):
        SerialRobot.from_urdf(one_joint(inertial=f'<inertial><mass value="2_0"/>{INERTIA}'
                                                 "</inertial>"))


def test_scientific_notation_signs_and_whitespace_are_numbers() -> None:
    robot = SerialRobot.from_urdf(one_joint(
        '<origin xyz=" +1.5e-1\t.5E+0  -2. " rpy="0 0 0"/><axis xyz="0 0 1"/>'
        '<limit lower="-1.5e0" upper=" 2 " effort="1E1" velocity="3."/>'))
    # XML turns the tab of an attribute into a space
    np.testing.assert_allclose(robot.chain.placements[0][:3, 3], [0.15, 0.5, -2.0])
    np.testing.assert_allclose([robot.lower[0], robot.upper[0]], [-1.5, 2.0])
    np.testing.assert_allclose([robot.effort_limits[0], robot.velocity_limits[0]], [10, 3])


# ------------------------------------------------------------------ limits (URDF spec)
@pytest.mark.parametrize("kind", ["revolute", "prismatic"])
def test_revolute_or_prismatic_joint_without_limit_is_refused(kind: str) -> None:
    # the spec requires <limit> there (urdfdom refuses the file); read as unlimited before
    with pytest.raises(ValueError, match=rf"Expected a <limit> in {kind} joint 'j1' .*got "
                                         r"none.* \(in the URDF text\)"):
        SerialRobot.from_urdf(one_joint('<axis xyz="0 0 1"/>', kind=kind))


def test_continuous_joint_needs_no_limit() -> None:
    robot = SerialRobot.from_urdf(one_joint('<axis xyz="0 0 1"/>', kind="continuous"))
    np.testing.assert_array_equal([robot.lower, robot.upper], [[-np.inf], [np.inf]])
    np.testing.assert_array_equal(robot.effort_limits, [np.inf])


@pytest.mark.parametrize("kind", ["revolute", "prismatic"])
def test_missing_lower_and_upper_default_to_zero_like_pinocchio(kind: str) -> None:
    # "lower (optional, defaults to 0)", "upper (optional, defaults to 0)": read as -inf, inf
    # before (a joint the file locks at 0 was free)
    text = one_joint('<axis xyz="0 0 1"/><limit effort="35" velocity="20"/>', kind=kind)
    robot = SerialRobot.from_urdf(text)
    model = pin.buildModelFromXML(text)
    np.testing.assert_array_equal(robot.lower, [0.0])
    np.testing.assert_array_equal(robot.upper, [0.0])
    np.testing.assert_array_equal(robot.lower, model.lowerPositionLimit)
    np.testing.assert_array_equal(robot.upper, model.upperPositionLimit)
    only_upper = SerialRobot.from_urdf(one_joint(
        '<axis xyz="0 0 1"/><limit upper="0.5" effort="35" velocity="20"/>', kind=kind))
    np.testing.assert_array_equal([only_upper.lower[0], only_upper.upper[0]], [0.0, 0.5])
    assert not only_upper.within_limits([-0.1])


@pytest.mark.parametrize(("limit", "missing"), [
    ('<limit lower="-1" upper="1" velocity="3"/>', "effort"),
    ('<limit lower="-1" upper="1" effort="3"/>', "velocity"),
    ('<limit lower="-1" upper="1"/>', "effort and velocity"),
])
@pytest.mark.parametrize("kind", ["revolute", "prismatic", "continuous"])
def test_limit_without_effort_or_velocity_is_refused(limit: str, missing: str,
                                                     kind: str) -> None:
    # both are required by the spec (urdfdom refuses the file); read as inf before
    with pytest.raises(ValueError, match=rf"Expected <limit effort=\.\.\. velocity=\.\.\.> in "
                                         rf"joint 'j1' .*got a <limit> without {missing} "):
        SerialRobot.from_urdf(one_joint(f'<axis xyz="0 0 1"/>{limit}', kind=kind))


def test_lower_above_upper_is_refused_naming_the_joint() -> None:
    with pytest.raises(ValueError, match=r"lower <= upper, got joint 1 \(j1\): 1.0 > -1.0"):
        SerialRobot.from_urdf(one_joint(
            '<axis xyz="0 0 1"/><limit lower="1" upper="-1" effort="1" velocity="1"/>'))


def test_nan_limit_is_refused() -> None:
    with pytest.raises(ValueError, match=r"finite number in <limit> of joint 'j1' upper, got "
                                         r"'NaN'"):
        SerialRobot.from_urdf(one_joint(
            '<axis xyz="0 0 1"/><limit lower="-1" upper="NaN" effort="1" velocity="1"/>'))


# ------------------------------------------------------------------ axes and origins
def test_missing_axis_and_origin_take_the_spec_defaults(rng: np.random.Generator) -> None:
    text = one_joint(LIMIT)  # no <origin>, no <axis>: identity and 1 0 0
    robot = SerialRobot.from_urdf(text)
    np.testing.assert_array_equal(robot.chain.axes, [[1.0, 0.0, 0.0]])
    np.testing.assert_array_equal(robot.chain.placements[0], np.eye(4))
    check_against_pinocchio(text, rng)


def test_axis_element_without_xyz_is_refused() -> None:
    # read as 1 0 0 before; urdfdom leaves a zero axis: an <axis> must say which axis
    with pytest.raises(ValueError, match=r"Expected <axis xyz=\.\.\.> in joint 'j1', got an "
                                         r"<axis> without xyz"):
        SerialRobot.from_urdf(one_joint(f"<axis/>{LIMIT}"))
    fixed = SerialRobot.from_urdf(one_joint(f'<axis xyz="0 0 1"/>{LIMIT}', extra=(
        '<link name="l2"/><joint name="f" type="fixed"><parent link="l1"/><child link="l2"/>'
        '<origin xyz="0.1 0 0"/><axis/></joint>')), tip_link="l2")  # no motion: harmless
    np.testing.assert_allclose(fixed.flange[:3, 3], [0.1, 0.0, 0.0])


def test_zero_axis_of_a_movable_joint_is_refused() -> None:
    with pytest.raises(ValueError, match=r"non-zero <axis xyz> of joint 'j1'"):
        SerialRobot.from_urdf(one_joint(f'<axis xyz="0 0 0"/>{LIMIT}'))


# ------------------------------------------------------------------ inertials
@pytest.mark.parametrize(("inertial", "got"), [
    (f"<inertial>{INERTIA}</inertial>", "no <mass>"),
    (f"<inertial><mass/>{INERTIA}</inertial>", "<mass> without value"),
    ('<inertial><mass value="2"/></inertial>', "no <inertia>"),
    ('<inertial><mass value="2"/><inertia ixx="0.3" ixy="0" ixz="0" iyy="0.4" iyz="0"/>'
     "</inertial>", "<inertia> without izz"),
    ('<inertial><mass value="2"/><inertia ixx="0.3" iyy="0.4" izz="0.5"/></inertial>',
     "<inertia> without ixy, ixz, iyz"),
])
def test_inertial_missing_a_required_part_is_refused(inertial: str, got: str) -> None:
    # read as 0 before (a 2 kg link with izz = 0, or a massless one); urdfdom refuses them
    with pytest.raises(ValueError, match=rf"in <inertial> of link 'l1' \(the URDF "
                                         rf"specification requires it\), got {got} "):
        SerialRobot.from_urdf(one_joint(inertial=inertial))


def test_massless_link_keeps_its_rotational_inertia_like_pinocchio(rng: np.random.Generator
                                                                   ) -> None:
    # A rotor-like link: mass 0, inertia given (in a rotated inertial frame), and a second
    # massless link fixed to it. Before, the body's inertia was dropped: zero torque.
    text = f"""<robot name="rotor"><link name="base"/>
  <link name="l1"><inertial><origin xyz="0.1 0 0" rpy="0.3 -0.7 1.2"/><mass value="0"/>
    {INERTIA}</inertial></link>
  <link name="l1b"><inertial><origin rpy="0 0.4 0"/><mass value="0"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/>{LIMIT}</joint>
  <joint name="f" type="fixed"><parent link="l1"/><child link="l1b"/>
    <origin xyz="0 0.3 0" rpy="0.5 0 0"/></joint></robot>"""
    robot = SerialRobot.from_urdf(text)
    R1, R2 = matrix_from_rpy((0.3, -0.7, 1.2)), matrix_from_rpy((0.5, 0.0, 0.0))
    R2 = R2 @ matrix_from_rpy((0.0, 0.4, 0.0))
    inertia = (R1 @ np.array([[0.3, 0.01, 0.02], [0.01, 0.4, 0.03], [0.02, 0.03, 0.5]]) @ R1.T
               + R2 @ np.diag([0.01, 0.02, 0.03]) @ R2.T)
    np.testing.assert_allclose(robot.chain.inertias[0], inertia, atol=1e-15)
    assert robot.chain.masses[0] == 0.0
    # tau = I_zz qdd about the z axis (no mass: no gravity, no centripetal terms)
    np.testing.assert_allclose(inverse_dynamics(robot, [0.3], [0.0], [2.0]),
                               [2.0 * inertia[2, 2]], atol=1e-15)
    check_against_pinocchio(text, rng)


# ------------------------------------------------------------------ repeated or unnamed
def test_two_links_of_one_name_are_refused() -> None:
    # the second replaced the first before: here a 5 kg body instead of the 2 kg one
    text = one_joint(extra=f'<link name="l1"><inertial><mass value="5"/>{INERTIA}</inertial>'
                           "</link>")
    with pytest.raises(ValueError, match=r"Expected distinct <link> names in the URDF text, "
                                         r"got link 'l1' twice"):
        SerialRobot.from_urdf(text)


def test_two_joints_of_one_name_are_refused() -> None:
    text = one_joint(extra=('<link name="cup"/><joint name="j1" type="fixed">'
                            '<parent link="base"/><child link="cup"/></joint>'))
    with pytest.raises(ValueError, match=r"Expected distinct <joint> names in the URDF text, "
                                         r"got joint 'j1' twice"):
        SerialRobot.from_urdf(text)


def test_unnamed_joint_is_refused() -> None:
    # read as a joint named '' before
    with pytest.raises(ValueError, match=r"Expected every <joint> to have a name, got a "
                                         r"'revolute' joint without one in the URDF text"):
        SerialRobot.from_urdf(one_joint().replace('name="j1" ', ""))


@pytest.mark.parametrize(("text", "tag", "where"), [
    (one_joint(f'<origin xyz="1 0 0"/><origin xyz="0 1 0"/><axis xyz="0 0 1"/>{LIMIT}'),
     "origin", "joint 'j1'"),
    (one_joint(f'<axis xyz="0 0 1"/><axis xyz="1 0 0"/>{LIMIT}'), "axis", "joint 'j1'"),
    (one_joint(f'<axis xyz="0 0 1"/>{LIMIT}<limit lower="-3" upper="3" effort="1" '
               'velocity="1"/>'), "limit", "joint 'j1'"),
    (one_joint(f'<axis xyz="0 0 1"/>{LIMIT}<dynamics damping="1"/><dynamics friction="2"/>'),
     "dynamics", "joint 'j1'"),
    (one_joint(inertial=f'<inertial><mass value="2"/>{INERTIA}</inertial>'
                        f'<inertial><mass value="5"/>{INERTIA}</inertial>'), "inertial",
     "link 'l1'"),
    (one_joint(inertial=f'<inertial><mass value="2"/><mass value="5"/>{INERTIA}</inertial>'),
     "mass", "the <inertial> of link 'l1'"),
])
def test_a_second_element_the_spec_allows_once_is_refused(text: str, tag: str,
                                                          where: str) -> None:
    # only the first was read before, the others dropped silently
    with pytest.raises(ValueError, match=rf"Expected at most one <{tag}> in {where} of the "
                                         r"URDF text, got 2"):
        SerialRobot.from_urdf(text)


def test_several_visuals_are_still_fine() -> None:
    box = '<visual><geometry><box size="1 1 1"/></geometry></visual>'
    robot = SerialRobot.from_urdf(one_joint(inertial=box + box))
    assert [v.link for v in robot.visuals] == ["l1", "l1"]


# ------------------------------------------------------------------ tree shape
def test_base_link_on_a_loop_of_joints_is_refused_by_name() -> None:
    # a and b are each other's child: a RecursionError before (no tip) or a "chain" a -> b
    loop = one_joint(extra=f"""<link name="a"/><link name="b"/>
  <joint name="ab" type="revolute"><parent link="a"/><child link="b"/>{LIMIT}</joint>
  <joint name="ba" type="revolute"><parent link="b"/><child link="a"/>{LIMIT}</joint>""")
    for tip in (None, "b"):
        with pytest.raises(ValueError, match=r"URDF is not a tree: joints \['ba', 'ab'\] form "
                                             r"a loop through base_link 'a' in the URDF text"):
            SerialRobot.from_urdf(loop, base_link="a", tip_link=tip)
    # a loop apart from the chosen chain changes nothing
    assert SerialRobot.from_urdf(loop, base_link="base").joint_names == ("j1",)


def test_tip_link_off_the_chain_is_refused() -> None:
    text = one_joint(extra=('<link name="cup"/><joint name="f" type="fixed">'
                            '<parent link="base"/><child link="cup"/></joint>'))
    with pytest.raises(ValueError, match=r"no serial chain from base_link 'l1' to tip_link "
                                         r"'cup': 'cup' is not below 'l1'"):
        SerialRobot.from_urdf(text, base_link="l1", tip_link="cup")
