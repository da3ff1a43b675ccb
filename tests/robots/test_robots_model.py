"""SerialRobot and Chain construction: validation at the boundary, limits, repr and HTML."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from robotik.kinematics import Chain
from robotik.models import irb1100, planar
from robotik.robots import SerialRobot

ROWS = np.array([[0.0, 0.0, 0.0, 0.3], [np.pi / 2, 0.1, 0.0, 0.0]])
FRONT_ENDS = {"modified": SerialRobot.from_modified_dh, "standard": SerialRobot.from_standard_dh}


def one_joint_chain(**arrays):
    return Chain(placements=[np.eye(4)], axes=[[0, 0, 1]], prismatic=[False], **arrays)


# ------------------------------------------------------------------ inertials
@pytest.mark.parametrize("convention", sorted(FRONT_ENDS))
def test_dh_keywords_with_a_bad_inertia_raise_naming_the_link(convention):
    build = FRONT_ENDS[convention]
    good = np.diag([0.1, 0.2, 0.25])
    kwargs = {"masses": [1.0, 1.0], "coms": np.zeros((2, 3)), "joint_names": ("hip", "knee")}
    assert build(ROWS, inertias=[good, good], **kwargs).n_joints == 2
    with pytest.raises(ValueError, match=r"positive \(semi-\)definite inertia for link 2 "
                                         r"\(knee\), got principal moments"):
        build(ROWS, inertias=[good, np.diag([0.1, -0.2, 0.25])], **kwargs)
    skew = good.copy()
    skew[0, 1] = 0.05
    with pytest.raises(ValueError, match=r"symmetric inertia for link 1 \(hip\)"):
        build(ROWS, inertias=[skew, good], **kwargs)
    with pytest.raises(ValueError, match=r"non-negative mass for link 2 \(knee\), got -1.0"):
        build(ROWS, masses=[1.0, -1.0], joint_names=("hip", "knee"))
    with pytest.raises(ValueError, match="non-negative viscous friction for joint 2"):
        build(ROWS, viscous=[0.1, -0.1])
    with pytest.raises(ValueError, match="non-negative coulomb friction for joint 1"):
        build(ROWS, coulomb=[-0.1, 0.0])


def _urdf(ixx: str = "0.01", mass: str = "1.0") -> str:
    return f"""<robot name="arm">
  <link name="base"/>
  <link name="upper"><inertial><mass value="1.0"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="fore"><inertial><mass value="{mass}"/><origin xyz="0.1 0 0"/>
    <inertia ixx="{ixx}" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"""


def test_urdf_with_a_bad_inertial_raises_naming_the_urdf_link():
    assert SerialRobot.from_urdf(_urdf()).chain.masses.tolist() == [1.0, 1.0]
    with pytest.raises(ValueError, match=r"positive \(semi-\)definite inertia for link 2 "
                                         r"\(fore\)"):
        SerialRobot.from_urdf(_urdf(ixx="-0.05"))
    with pytest.raises(ValueError, match=r"finite number in <inertial> of link 'fore' "
                                         r"<mass> value, got 'nan'"):
        SerialRobot.from_urdf(_urdf(mass="nan"))
    with pytest.raises(ValueError, match=r"finite number in <inertial> of link 'fore' "
                                         r"<inertia> ixx, got 'inf'"):
        SerialRobot.from_urdf(_urdf(ixx="inf"))


def test_urdf_nan_limit_and_cycle_are_reported():
    with pytest.raises(ValueError, match=r"finite number in <limit> of joint 'elbow' lower"):
        SerialRobot.from_urdf(_urdf().replace('lower="-1" upper="1" effort="1" velocity="1"/>'
                                              "</joint>\n</robot>",
                                              'lower="nan" upper="1"/></joint>\n</robot>'))
    # two links that are each other's child, apart from the rest: no chain from the base
    cycle = _urdf().replace("</robot>", """<link name="a"/><link name="b"/>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint></robot>""")
    with pytest.raises(ValueError, match="'a' is not below 'base'"):
        SerialRobot.from_urdf(cycle, base_link="base", tip_link="a")


def test_models_pass_the_inertial_check():
    for robot in (irb1100(), planar([1.0, 0.5])):
        assert robot.replace(name="copy").name == "copy"  # replace re-validates


# ------------------------------------------------------------------ constructor checks
@pytest.mark.parametrize(("kwargs", "error", "message"), [
    ({"joint_names": ("a",)}, ValueError, "joint_names with 2 entries, got 1"),
    ({"joint_names": ("a", "a")}, ValueError, r"distinct joint_names, got \['a'\]"),
    ({"joint_names": "ab"}, TypeError, "sequence of str"),
    ({"lower": [0.0]}, ValueError, r"lower with shape \(2,\), got shape \(1,\)"),
    ({"upper": [[1.0, 1.0]]}, ValueError, r"upper with shape \(2,\), got shape \(1, 2\)"),
    ({"lower": [0.0, np.nan]}, ValueError, "lower without NaN"),
    ({"upper": ["a", "b"]}, ValueError, "upper to be a numeric array"),
    ({"lower": [0.0, 1.0], "upper": [1.0, 0.5]}, ValueError,
     r"lower <= upper, got joint 2 \(joint2\): 1.0 > 0.5"),
    ({"velocity_limits": [1.0, -1.0]}, ValueError,
     r"velocity_limits >= 0, got joint 2 \(joint2\): -1.0"),
    ({"effort_limits": [-1.0, 1.0]}, ValueError, r"effort_limits >= 0, got joint 1 \(joint1\)"),
])
def test_constructor_arguments_are_validated(kwargs, error, message):
    chain = SerialRobot.from_modified_dh(ROWS).chain
    with pytest.raises(error, match=message):
        SerialRobot(chain, **kwargs)


def test_constructor_rejects_non_chain_and_mismatched_dh():
    with pytest.raises(TypeError, match="Expected chain to be a Chain, got ndarray"):
        SerialRobot(np.eye(4))  # type: ignore[arg-type]
    table = SerialRobot.from_modified_dh(ROWS).dh
    with pytest.raises(ValueError, match="dh with 1 rows, got 2"):
        SerialRobot(one_joint_chain(), dh=table)


def test_defaults_and_copies():
    lower = np.array([-1.0, -2.0])
    r = SerialRobot(SerialRobot.from_modified_dh(ROWS).chain, lower=lower)
    assert r.joint_names == ("joint1", "joint2")
    np.testing.assert_array_equal(r.upper, [np.inf, np.inf])
    np.testing.assert_array_equal(r.velocity_limits, [np.inf, np.inf])
    lower[0] = 5.0  # the robot holds its own read-only copy
    assert r.lower[0] == -1.0
    assert r.lower.dtype == np.float64 and not r.lower.flags.writeable
    with pytest.raises(dataclasses.FrozenInstanceError, match="cannot assign to field 'name'"):
        r.name = "other"  # type: ignore[misc]
    with pytest.raises(ValueError, match="lower <= upper"):
        r.replace(upper=[-5.0, 0.0])


# ------------------------------------------------------------------ chain checks
@pytest.mark.parametrize(("kwargs", "message"), [
    ({"tool": np.diag([2.0, 1.0, 1.0, 1.0])}, r"tool\[\.\.\., :3, :3\]"),
    ({"base": np.vstack([np.eye(4)[:3], [0, 0, 1, 1]])}, "base with bottom row"),
    ({"flange": np.eye(3)}, r"flange with shape \(4, 4\)"),
    ({"offsets": [np.nan]}, "offsets with finite entries"),
    ({"inertias": np.eye(3)}, r"inertias with shape \(1, 3, 3\)"),
])
def test_chain_rejects_bad_arrays_naming_them(kwargs, message):
    with pytest.raises(ValueError, match=message):
        one_joint_chain(**kwargs)


def test_chain_rejects_non_rigid_placements_and_joint_type_letters():
    sheared = np.eye(4)
    sheared[0, 1] = 0.3
    with pytest.raises(ValueError, match="placements"):
        Chain(placements=[sheared], axes=[[0, 0, 1]], prismatic=[False])
    with pytest.raises(ValueError, match=r"booleans \(or 0/1\), got \['R'\]"):
        Chain(placements=[np.eye(4)], axes=[[0, 0, 1]], prismatic=["R"])
    with pytest.raises(ValueError, match=r"booleans \(or 0/1\), got \[0.5\]"):
        Chain(placements=[np.eye(4)], axes=[[0, 0, 1]], prismatic=[0.5])
    assert Chain(placements=[np.eye(4)], axes=[[0, 0, 1]], prismatic=[1]).prismatic.tolist() \
        == [True]
    with pytest.raises(ValueError, match=r"unit joint axes, got axes\[0\] with norm 2"):
        Chain(placements=[np.eye(4)], axes=[[0, 0, 2]], prismatic=[False])


# ------------------------------------------------------------------ limits
@pytest.mark.parametrize("shape", [(), (1,), (3, 1, 2)])
def test_within_limits_batches_like_a_loop(shape, rng):
    r = irb1100()
    q = rng.uniform(-4, 4, (*shape, 6))
    inside = r.within_limits(q)
    assert np.shape(inside) == shape
    for idx in np.ndindex(shape):
        expected = all(lo <= v <= hi for v, lo, hi in zip(q[idx], r.lower, r.upper, strict=True))
        assert bool(np.asarray(inside)[idx]) == expected


def test_within_limits_tolerance_and_errors():
    r = irb1100()
    q = r.upper.copy()
    q[2] += 1e-9  # just above the upper limit of axis 3
    assert r.within_limits(r.upper) and r.within_limits(r.lower)
    assert not r.within_limits(q)
    assert r.within_limits(q, tol=1e-8)
    with pytest.raises(ValueError, match=r"q \(joint values\) with shape \(\.\.\., 6\)"):
        r.within_limits(np.zeros(5))
    with pytest.raises(ValueError, match="finite"):
        r.within_limits([np.nan] * 6)
    with pytest.raises(ValueError, match="tol >= 0"):
        r.within_limits(np.zeros(6), tol=-0.1)
    with pytest.raises(ValueError, match="tol to be finite"):
        r.within_limits(np.zeros(6), tol=np.nan)


# ------------------------------------------------------------------ display
def test_repr_of_a_robot_without_dh_lists_joints_base_and_tool():
    T = np.eye(4)
    T[:3, 3] = [0.0, 0.0, 0.1]
    r = SerialRobot.from_urdf(_urdf()).with_tool(T)
    text = repr(r)
    assert text.splitlines()[0] == "SerialRobot 'arm': 2 joints (RR)"
    assert "DH" not in text
    assert "shoulder" in text and "elbow" in text and "-57.3..57.3 deg" in text
    assert "tool: translation (0, 0, 0.1) m" in text and "base:" not in text


def test_html_repr_escapes_names():
    chain = one_joint_chain()
    html = SerialRobot(chain, name="a<b", joint_names=("j&1",))._repr_html_()
    assert "a&lt;b" in html and "j&amp;1" in html and "<b>SerialRobot" in html
    assert "a<b" not in html and "unlimited" in html


def test_pickled_and_copied_robots_stay_immutable():
    import copy
    import pickle

    r = irb1100()
    q = np.deg2rad([10.0, 20.0, -30.0, 40.0, 50.0, 60.0])
    for clone in (pickle.loads(pickle.dumps(r)), copy.deepcopy(r)):
        assert clone.joint_names == r.joint_names and clone.dh is not None
        np.testing.assert_array_equal(clone.forward_kinematics(q), r.forward_kinematics(q))
        assert not clone.lower.flags.writeable
        assert not clone.chain.placements.flags.writeable
