"""Position-limit checks of a bare Chain: limits no joint value satisfies are refused, revolute
limits that look like degrees warn (at the caller, once), as SerialRobot's always did.

Before: ``Chain(..., upper=[170])`` was accepted silently (27 turns read as radians), and so
were ``lower=[inf]`` and ``upper=[-inf]``; only SerialRobot checked them."""

from __future__ import annotations

import copy
import math
import pickle
import warnings
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from example_robot_data.robots_loader import getModelPath

import robotik.kinematics._chain as chain_module
import robotik.robots._serial as serial_module
from robotik.errors import DegreesWarning
from robotik.kinematics import Chain
from robotik.robots import SerialRobot

ROBOTS = Path(getModelPath("ur_description/urdf/ur5_robot.urdf"))
P = np.eye(4)
P[0, 3] = 0.4


def two_joint_chain(**kwargs) -> Chain:
    return Chain(placements=[np.eye(4), P], axes=[[0, 0, 1], [0, 0, 1]], **kwargs)


# ------------------------------------------------------------------ degrees on a bare Chain
def test_bare_chain_limit_in_degrees_warns_at_the_caller_and_is_kept() -> None:
    with pytest.warns(DegreesWarning, match=r"^upper of joint 1 = 170: looks like degrees "
                                            r"\(more than two turns") as record:
        c = two_joint_chain(prismatic=[False, False], lower=[-1, -1], upper=[170, 1])
    assert len(record) == 1
    assert record[0].filename == __file__  # the user's line, not robotik's
    assert c.upper.tolist() == [170.0, 1.0]  # kept as given, not repaired
    assert c.ranges.wrap == (0,)  # 171 rad wide: what later code would do with it


def test_bare_chain_names_the_joints_and_counts_the_rest() -> None:
    with pytest.warns(DegreesWarning, match=r"^lower of joint 1 \(a\) = -170, lower of joint 2 "
                                            r"\(b\) = -90, upper of joint 1 \(a\) = 170 and 1 "
                                            r"more: looks like") as record:
        two_joint_chain(prismatic=[False, False], lower=[-170, -90], upper=[170, 90],
                        names=["a", "b"])
    assert len(record) == 1


@pytest.mark.parametrize("lower, upper, prismatic", [
    (-4 * np.pi, 4 * np.pi, False),           # two turns, exactly at the threshold
    (np.deg2rad(-400), np.deg2rad(400), False),  # ABB axis 6
    (-10.0, 10.0, False),                     # Solo, Bolt
    (-1e16, 1e16, False),                     # example_robot_data's "unlimited"
    (-1e4, 1e4, False),                       # the band's upper end is open
    (-np.inf, np.inf, False),                 # continuous
    (-170.0, 170.0, True),                    # metres: prismatic limits never look like degrees
])
def test_bare_chain_real_limits_do_not_warn(lower, upper, prismatic) -> None:
    low, high = chain_module.DEGREES_LIMIT_BAND
    assert prismatic or not low < abs(upper) < high
    with warnings.catch_warnings():
        warnings.simplefilter("error", DegreesWarning)
        c = two_joint_chain(prismatic=[prismatic, False], lower=[lower, -1], upper=[upper, 1])
    assert c.upper[0] == upper


def test_the_band_is_one_constant_shared_with_serial_robot() -> None:
    assert serial_module.DEGREES_LIMIT_BAND is chain_module.DEGREES_LIMIT_BAND
    low, high = chain_module.DEGREES_LIMIT_BAND
    assert math.isclose(low, 4 * math.pi, rel_tol=1e-8) and low > 4 * math.pi
    assert high == 1e4


# ------------------------------------------------------------ limits no value satisfies
@pytest.mark.parametrize("lower, upper, match", [
    ([np.inf, -1], [np.inf, 1], r"^Expected lower < inf, got joint 1: inf \(no joint value "
                                r"would lie within the limits\)"),
    ([-1, -np.inf], [1, -np.inf], r"^Expected upper > -inf, got joint 2: -inf"),
])
def test_bare_chain_refuses_lower_plus_inf_and_upper_minus_inf(lower, upper, match) -> None:
    with pytest.raises(ValueError, match=match):
        two_joint_chain(prismatic=[False, True], lower=lower, upper=upper)
    c = two_joint_chain(prismatic=[False, True])
    with pytest.raises(ValueError, match=match):
        c.replace(lower=lower, upper=upper)
    with pytest.raises(ValueError, match=match.replace(": ", r" \(j\d\): ", 1)):
        c.replace(lower=lower, upper=upper, names=["j1", "j2"])


def test_the_inf_refusal_comes_after_lower_le_upper() -> None:
    with pytest.raises(ValueError, match=r"^Expected lower <= upper, got joint 1: inf > 1"):
        two_joint_chain(prismatic=[False, False], lower=[np.inf, 0], upper=[1, 1])


# ---------------------------------------------------- derived chains do not warn again
@pytest.fixture
def degrees_chain() -> Chain:
    with pytest.warns(DegreesWarning):
        return two_joint_chain(prismatic=[False, False], lower=[-170, -1], upper=[170, 1])


@pytest.mark.parametrize("derive", [
    lambda c: c.replace(masses=[1.0, 2.0]),
    lambda c: c.replace(tool=P),
    lambda c: c.replace(names=["a", "b"]),
    lambda c: c.replace(lower=[-170, -1], upper=[170, 1]),  # the same values
    lambda c: c.replace(upper=[170, 2]),                    # another joint's limit changes
    lambda c: pickle.loads(pickle.dumps(c)),
    lambda c: copy.deepcopy(c),
    lambda c: copy.copy(c),
    lambda c: SerialRobot(c),
    lambda c: SerialRobot(c, lower=c.lower).with_tool(P).with_base(P),
    lambda c: SerialRobot(c).with_payload(1.0).with_friction([0.1, 0.1], [0.0, 0.0]),
    lambda c: pickle.loads(pickle.dumps(SerialRobot(c))),
], ids=["masses", "tool", "names", "same_limits", "other_limit", "pickle", "deepcopy", "copy",
        "robot", "robot_with_tool", "robot_payload", "robot_pickle"])
def test_a_chain_derived_from_a_checked_one_does_not_warn_again(degrees_chain, derive) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error", DegreesWarning)
        derived = derive(degrees_chain)
    chain = getattr(derived, "chain", derived)
    assert chain.upper[0] == 170.0 and chain.lower[0] == -170.0  # the limits carried over


@pytest.mark.parametrize("derive, match", [
    (lambda c: c.replace(upper=[180, 1]), r"^upper of joint 1 = 180: looks"),
    (lambda c: c.replace(lower=[-170, -90]), r"^lower of joint 2 = -90: looks"),
    (lambda c: SerialRobot(c, upper=[180, 1]), r"^upper of joint 1 \(joint1\) = 180: looks"),
    # one joint fewer: another chain, whose limits were not checked (same values or not)
    (lambda c: c.replace(placements=[np.eye(4)], axes=[[0, 0, 1]], prismatic=[False],
                         offsets=[0], masses=[0], coms=[[0, 0, 0]], inertias=[np.zeros((3, 3))],
                         viscous=[0], coulomb=[0], lower=[-170], upper=[170],
                         velocity_limits=[1], effort_limits=[1]),
     r"^lower of joint 1 = -170, upper of"),
], ids=["upper_changes", "other_joint", "robot_upper", "other_joint_count"])
def test_only_limits_that_change_warn_again(degrees_chain, derive, match) -> None:
    with pytest.warns(DegreesWarning, match=match) as record:
        derive(degrees_chain)
    assert len(record) == 1
    assert record[0].filename == __file__


def test_a_prismatic_joint_made_revolute_warns_about_its_limits() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error", DegreesWarning)
        c = two_joint_chain(prismatic=[True, False], lower=[-170, -1], upper=[170, 1])
    with pytest.warns(DegreesWarning, match=r"^lower of joint 1 = -170, upper of joint 1 = 170"
                      ) as record:
        c.replace(prismatic=[False, False])
    assert len(record) == 1


# ------------------------------------------------------------ robots: once, at the caller
@pytest.mark.parametrize("build", [
    lambda: SerialRobot.from_modified_dh([[0, 0, 0, 0], [0, 0.4, 0, 0]], lower=[-1, -170],
                                         upper=[1, 170]),
    lambda: SerialRobot(SerialRobot.from_standard_dh([[0, 0, 0.4, 0], [0, 0, 0.3, 0]]).chain,
                        lower=[-1, -170], upper=[1, 170]),
    lambda: SerialRobot.from_urdf(ROBOTS / "ur_description/urdf/ur5_robot.urdf").replace(
        lower=[-1, -170, -1, -1, -1, -1], upper=[1, 170, 1, 1, 1, 1]),
], ids=["modified_dh", "init", "urdf_replace"])
def test_a_robot_warns_once_pointing_at_the_caller(build) -> None:
    with pytest.warns(DegreesWarning, match=r"^lower of joint 2 \(\w+\) = -170, upper of "
                                            r"joint 2 \(\w+\) = 170: looks") as record:
        robot = build()
    assert len(record) == 1
    assert record[0].filename == __file__
    assert robot.upper[1] == 170.0


def test_urdf_with_example_robot_data_unlimited_stand_in_does_not_warn() -> None:
    # iris's rotors are written as fixed joints with +-1e16 limits; read one as the revolute
    # joint it stands for (a spinning rotor), Pinocchio keeps the same limits
    text = (ROBOTS / "iris_description/robots/iris_simple.urdf").read_text()
    text = text.replace('name="iris__rotor_0_joint" type="fixed"',
                        'name="iris__rotor_0_joint" type="revolute"', 1)
    with warnings.catch_warnings():
        warnings.simplefilter("error", DegreesWarning)
        robot = SerialRobot.from_urdf(text, tip_link="iris__rotor_0")
    model = pin.buildModelFromXML(text)
    i = model.idx_qs[model.getJointId("iris__rotor_0_joint")]
    assert robot.lower.tolist() == [-1e16] == [model.lowerPositionLimit[i]]
    assert robot.upper.tolist() == [1e16] == [model.upperPositionLimit[i]]


def test_urdf_limit_in_degrees_warns_once() -> None:
    xml = """<robot name="one"><link name="base"/><link name="l1"/>
      <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
        <axis xyz="0 0 1"/><limit lower="-170" upper="170" effort="1" velocity="1"/></joint>
    </robot>"""
    with pytest.warns(DegreesWarning, match=r"joint 1 \(j1\) = -170.*in URDF too") as record:
        SerialRobot.from_urdf(xml)
    assert len(record) == 1
    assert record[0].filename == __file__
