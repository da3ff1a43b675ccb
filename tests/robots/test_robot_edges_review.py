"""SerialRobot, DH and URDF front ends at their edges: joint limits given in degrees, limits no
joint value can satisfy, joint names that are not text, URDF text with a byte-order mark.
Real limits are cross-checked against example_robot_data as Pinocchio reads it."""

from __future__ import annotations

import pickle
import warnings
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from example_robot_data.robots_loader import getModelPath

from robotik.errors import DegreesWarning
from robotik.models import irb1100
from robotik.robots import SerialRobot

ROBOTS = Path(getModelPath("ur_description/urdf/ur5_robot.urdf"))
ROWS = [[0, 0, 0, 0.3], [np.pi / 2, 0.1, 0, 0]]


def one_joint_urdf(kind: str = "revolute", lower: str = "-170", upper: str = "170") -> str:
    return f"""<robot name="one"><link name="base"/><link name="l1"/>
  <joint name="j1" type="{kind}"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="{lower}" upper="{upper}" effort="10" velocity="3"/></joint></robot>"""


# --------------------------------------------------------------- limits given in degrees
@pytest.mark.parametrize("build", [
    lambda: SerialRobot.from_modified_dh(ROWS, lower=[-170, -2], upper=[170, 2]),
    lambda: SerialRobot.from_standard_dh(ROWS, lower=[-170, -2], upper=[170, 2]),
    lambda: SerialRobot(SerialRobot.from_modified_dh(ROWS).chain, lower=[-170, -2],
                        upper=[170, 2]),
    lambda: SerialRobot.from_modified_dh(ROWS).replace(lower=[-170, -2], upper=[170, 2]),
], ids=["modified_dh", "standard_dh", "init", "replace"])
def test_revolute_limits_in_degrees_warn_at_the_caller_and_are_kept(build) -> None:
    # upper=170 read as radians is 27 turns: the robot's IK with all_turns enumerates them,
    # and q in degrees no longer warns (170 "rad" is within the joint's range)
    with pytest.warns(DegreesWarning, match=r"lower of joint 1 \(joint1\) = -170, upper of "
                                            r"joint 1 \(joint1\) = 170: looks like degrees"
                      ) as record:
        robot = build()
    assert len(record) == 1
    assert record[0].filename == __file__  # the caller's line, not robotik's
    np.testing.assert_array_equal(robot.upper, [170.0, 2.0])  # kept as given, not repaired


def test_urdf_limit_in_degrees_warns_at_the_caller() -> None:
    with pytest.warns(DegreesWarning, match=r"joint 1 \(j1\) = 170: looks like degrees.*"
                                            r"in URDF too") as record:
        robot = SerialRobot.from_urdf(one_joint_urdf())
    assert record[0].filename == __file__
    np.testing.assert_array_equal(robot.lower, [-170.0])


def test_a_whole_robot_in_degrees_warns_once_naming_three_joints_and_the_rest() -> None:
    r = irb1100()
    with pytest.warns(DegreesWarning, match=r"\(axis3\) = -205 and 9 more: looks like") as rec:
        rd = r.replace(lower=np.rad2deg(r.lower), upper=np.rad2deg(r.upper))
    assert len(rec) == 1
    with warnings.catch_warnings():  # derived copies do not warn again
        warnings.simplefilter("error", DegreesWarning)
        rd.with_tool(np.eye(4))
        rd.with_payload(1.0)
        pickle.loads(pickle.dumps(rd))


@pytest.mark.parametrize("lower, upper", [
    (-2 * np.pi, 2 * np.pi),                    # UR
    (np.deg2rad(-400), np.deg2rad(400)),        # ABB IRB 1100 / 140 axis 6
    (-3 * np.pi, 3 * np.pi),                    # ANYmal
    (-10.0, 10.0),                              # Solo, Bolt
    (np.deg2rad(-720), np.deg2rad(720)),        # two turns, exactly at the threshold
    (-1e16, 1e16),                              # example_robot_data's iris: "unlimited"
    (-np.inf, np.inf),                          # continuous
])
def test_real_multi_turn_limits_and_unlimited_stand_ins_do_not_warn(lower, upper) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error", DegreesWarning)
        robot = SerialRobot.from_modified_dh(ROWS, lower=[lower, -1], upper=[upper, 1])
        # prismatic limits are metres: large ones never look like degrees
        SerialRobot.from_modified_dh(ROWS, joint_types="RP", lower=[-1, -170], upper=[1, 170])
    assert robot.upper[0] == upper


@pytest.mark.parametrize("path, tip", [
    ("bolt_description/robots/bolt.urdf", "FL_LOWER_LEG"),        # +-10 rad
    ("solo_description/robots/solo12.urdf", "HR_LOWER_LEG"),      # +-10 rad
    ("anymal_c_simple_description/urdf/anymal.urdf", "LF_SHANK"),  # +-3 pi
])
def test_example_robot_data_multi_turn_limits_load_without_warning_as_pinocchio_reads_them(
        path: str, tip: str) -> None:
    file = ROBOTS / path
    with warnings.catch_warnings():
        warnings.simplefilter("error", DegreesWarning)
        robot = SerialRobot.from_urdf(file, tip_link=tip)
    assert float(np.max(np.abs(robot.upper))) > 2 * np.pi  # more than a turn: legitimate
    model = pin.buildModelFromUrdf(str(file))
    for name, lo, hi in zip(robot.joint_names, robot.lower, robot.upper, strict=True):
        i = model.idx_qs[model.getJointId(name)]
        assert (lo, hi) == (model.lowerPositionLimit[i], model.upperPositionLimit[i])


# ------------------------------------------------------ limits no joint value satisfies
@pytest.mark.parametrize("lower, upper, match", [
    ([np.inf, -1], [np.inf, 1], r"Expected lower < inf, got joint 1 \(joint1\): inf"),
    ([-1, -np.inf], [1, -np.inf], r"Expected upper > -inf, got joint 2 \(joint2\): -inf"),
])
def test_lower_plus_inf_or_upper_minus_inf_is_refused(lower, upper, match) -> None:
    # before: accepted (lower <= upper holds), and no joint value was ever within limits
    with pytest.raises(ValueError, match=match):
        SerialRobot.from_modified_dh(ROWS, lower=lower, upper=upper)
    with pytest.raises(ValueError, match=match):
        SerialRobot(SerialRobot.from_modified_dh(ROWS).chain, lower=lower, upper=upper)


@pytest.mark.parametrize("lower, upper", [("inf", "inf"), ("-inf", "-inf")])
def test_urdf_limit_lower_inf_or_upper_minus_inf_is_refused_naming_joint_and_text(
        lower: str, upper: str) -> None:
    with pytest.raises(ValueError, match=r"Expected <limit lower> < inf and upper > -inf in "
                                         r"joint 'j1'.*\(in the URDF text\)"):
        SerialRobot.from_urdf(one_joint_urdf("prismatic", lower, upper))
    # infinite limits the right way round are fine (a continuous joint has them)
    robot = SerialRobot.from_urdf(one_joint_urdf("revolute", "-inf", "inf"))
    assert robot.within_limits([5.0])


# ------------------------------------------------------------------------- names
@pytest.mark.parametrize("names, error, match", [
    ([1, 2], TypeError, r"Expected joint_names as str, got int 1 for joint 1"),
    (["a", None], TypeError, r"Expected joint_names as str, got NoneType None for joint 2"),
    (["a", ""], ValueError, r"Expected non-empty joint_names, got '' for joint 2"),
])
def test_joint_names_that_are_not_text_are_refused(names, error, match) -> None:
    # before: accepted, and repr(robot) then failed with "object of type 'int' has no len()"
    robot = SerialRobot.from_modified_dh(ROWS)
    with pytest.raises(error, match=match):
        robot.replace(joint_names=names)
    with pytest.raises(error, match=match):
        SerialRobot.from_standard_dh(ROWS, joint_names=names)


def test_numpy_joint_names_become_plain_str_and_repr_works() -> None:
    robot = SerialRobot.from_modified_dh(ROWS, joint_names=np.array(["s", "e"]))
    assert robot.joint_names == ("s", "e")
    assert all(type(s) is str for s in robot.joint_names)
    assert " 2  e " in repr(robot)


@pytest.mark.parametrize("name", [None, 5, b"arm"])
def test_robot_name_must_be_str(name) -> None:
    # before: SerialRobot(chain, name=None) gave the repr "SerialRobot None: ..."
    with pytest.raises(TypeError, match=r"Expected name to be a str, got"):
        SerialRobot(SerialRobot.from_modified_dh(ROWS).chain, name=name)


# ------------------------------------------------------------------------- URDF text
def test_urdf_text_with_a_byte_order_mark_is_read_as_text() -> None:
    # Path.read_text() keeps a UTF-8 byte-order mark; before, the text was taken for a file
    # name ("Expected a URDF file or XML text, got no file '\ufeff<?xml ...'")
    text = one_joint_urdf("revolute", "-1", "1")
    plain = SerialRobot.from_urdf(text)
    marked = SerialRobot.from_urdf("\ufeff" + '<?xml version="1.0" encoding="utf-8"?>\n' + text)
    assert marked.joint_names == plain.joint_names == ("j1",)
    np.testing.assert_array_equal(marked.upper, [1.0])
    np.testing.assert_allclose(marked.forward_kinematics([0.4]), plain.forward_kinematics([0.4]))


def test_urdf_bytes_are_refused_with_a_clear_type_error() -> None:
    with pytest.raises(TypeError, match=r"Expected a URDF path or XML text as str or "
                                        r"path-like, got bytes"):
        SerialRobot.from_urdf(one_joint_urdf().encode())  # type: ignore[arg-type]
