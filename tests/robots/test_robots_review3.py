"""Robot descriptions, third review: a DH table attached to a chain it does not describe (repr
showed it as the robot's), and visuals whose placement could still be changed through the
caller's array or after pickling. Cross-checked against the reference tables and Pinocchio."""

from __future__ import annotations

import copy
import pickle

import numpy as np
import pinocchio as pin
import pytest
from example_robot_data import load

from robotik.models import irb1100, planar, ur5
from robotik.robots import DHTable, LinkVisual, SerialRobot
from robotik.robots._dh import chain_from_dh, dh_mismatch


# ------------------------------------------------------ a DH table must describe the chain
@pytest.mark.parametrize(("rows", "types", "convention", "differs"), [
    (np.zeros((6, 4)), "RRRRRR", "modified", r"placements \(by up to 1\)"),
    (None, "RRRPRR", "modified", r"the joint types \(RRRPRR for RRRRRR\)"),
    (None, "RRRRRR", "standard", r"placements \(by up to 1.85\)"),
])
def test_a_dh_table_that_does_not_describe_the_chain_is_refused(rows, types, convention,
                                                                differs) -> None:
    """Before: accepted (only the row count was checked), and repr(robot) showed the given
    table as the robot's while the kinematics used the old chain."""
    robot = irb1100()
    table = DHTable(convention, robot.dh.rows if rows is None else rows, types)
    with pytest.raises(ValueError, match=rf"Expected dh to describe the chain's joint geometry, "
                                         rf"got a {convention} DH table that differs in "
                                         rf"{differs}"):
        robot.replace(dh=table)
    with pytest.raises(ValueError, match=r"differs in"):
        SerialRobot(robot.chain, dh=table)


def test_a_theta_offset_missing_from_the_table_is_refused() -> None:
    """The IRB 1100 table without theta_2 = -90 deg: same placements, other offsets."""
    robot = irb1100()
    rows = robot.dh.rows.copy()
    rows[1, 2] = 0.0
    with pytest.raises(ValueError, match=r"differs in offsets \(by up to 1.57\)"):
        robot.replace(dh=DHTable("modified", rows, "R" * 6))


def test_tables_that_describe_the_chain_are_kept() -> None:
    robot = irb1100()
    T = np.eye(4)
    T[:3, 3] = [0.1, -0.2, 0.3]
    for derived in (robot.with_tool(T), robot.with_base(T), robot.with_payload(1.5),
                    pickle.loads(pickle.dumps(robot)), robot.replace(dh=robot.dh)):
        assert derived.dh is not None
        np.testing.assert_array_equal(derived.dh.rows, robot.dh.rows)
    # a chain of another robot with that robot's own table (both standard DH)
    other = robot.replace(chain=planar([1.0] * 6).chain, dh=planar([1.0] * 6).dh)
    assert other.dh.convention == "standard"
    for model in (irb1100("0.475"), planar([0.5, 0.3]), ur5()):
        assert dh_mismatch(model.dh, model.chain) is None


@pytest.mark.parametrize("convention", ["modified", "standard"])
def test_dh_mismatch_compares_with_the_chain_built_from_the_table(convention, rng) -> None:
    """Every table describes its own chain, prismatic rows and offsets included; moving one
    entry by 1e-9 is reported, by the field it changes."""
    rows = rng.uniform(-1, 1, (5, 4))
    table = DHTable(convention, rows, "RPRRP")
    chain = chain_from_dh(table)
    assert dh_mismatch(table, chain) is None
    theta = 2 if convention == "modified" else 0
    moved = rows.copy()
    moved[0, theta] += 1e-9  # a revolute joint's offset
    assert dh_mismatch(DHTable(convention, moved, "RPRRP"), chain) == "offsets (by up to 1e-09)"
    moved = rows.copy()
    moved[1, theta] += 1e-9  # a prismatic joint's theta: a placement
    assert dh_mismatch(DHTable(convention, moved, "RPRRP"), chain).startswith("placements")
    assert dh_mismatch(DHTable(convention, rows[:4], "RPRR"), chain) == (
        "the number of joints (4 rows for 5 joints)")


# ------------------------------------------------------------ visuals are read-only data
def visual(origin: np.ndarray) -> LinkVisual:
    return LinkVisual("l1", 1, origin, "box", size=(0.1, 0.2, 0.3))


def test_a_visual_keeps_its_own_read_only_copy_of_the_origin() -> None:
    """Before: LinkVisual kept the caller's array, so changing it moved the visual."""
    T = np.eye(4)
    T[:3, 3] = [0.1, 0.2, 0.3]
    v = visual(T)
    T[0, 3] = 5.0
    np.testing.assert_array_equal(v.origin[:3, 3], [0.1, 0.2, 0.3])
    assert not v.origin.flags.writeable
    with pytest.raises(ValueError, match=r"Expected origin with shape \(4, 4\)"):
        visual(np.eye(3))


@pytest.mark.parametrize("duplicate", [lambda r: pickle.loads(pickle.dumps(r)), copy.deepcopy,
                                       copy.copy], ids=["pickle", "deepcopy", "copy"])
def test_visuals_of_copied_robots_stay_read_only_and_in_place(duplicate) -> None:
    """Before: a pickled (or deep-copied) robot's visuals were writable, and the robots derived
    from it share its LinkVisuals, so one write moved the meshes of all of them."""
    data = load("ur5")
    robot = duplicate(SerialRobot.from_urdf(data.urdf, tip_link="tool0"))
    derived = robot.with_tool(np.eye(4))
    assert len(robot.visuals) == 7
    for v in robot.visuals:
        assert not v.origin.flags.writeable
        with pytest.raises(ValueError, match="read-only"):
            v.origin[0, 3] = 1.0
    assert derived.visuals == robot.visuals  # the same LinkVisual objects, shared
    # the placements are Pinocchio's: visual origin in the body frame, world pose at q
    model, geometry = data.model, data.visual_model
    mdata, gdata = model.createData(), geometry.createData()
    q = np.array([0.3, -0.7, 1.1, 0.4, -0.2, 0.9])
    pin.updateGeometryPlacements(model, mdata, geometry, gdata, q)
    frames = robot.link_frames(q)
    for v in robot.visuals:
        # Pinocchio names visual objects "<link>_<index>"
        oid = next(i for i, g in enumerate(geometry.geometryObjects)
                   if g.name.rsplit("_", 1)[0] == v.link)
        np.testing.assert_allclose(frames[v.body] @ v.origin, gdata.oMg[oid].homogeneous,
                                   atol=1e-12)


# ------------------------------------------------------- visual colours as urdfdom reads them
COLOURS = """<robot name="colours"><material name="blue"><color rgba="0 0 0.8 1"/></material>
  <link name="base"><visual><geometry><box size="0.1 0.1 0.1"/></geometry>
    <material name="red"><color rgba="1 0 0 1"/></material></visual></link>
  <link name="l1"><visual><geometry><cylinder radius="0.05" length="0.3"/></geometry>
    <material name="blue"><color rgba="0 1 0 1"/></material></visual></link>
  <link name="l2"><visual><geometry><sphere radius="0.04"/></geometry>
    <material name="red"/></visual></link>
  <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/></joint>
  <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.3"/></joint>
</robot>"""


def test_visual_colours_resolve_material_names_as_pinocchio_does() -> None:
    """A <robot> material wins over an inline colour of the same name (l1 is blue, not
    green), and a material defined inline in one visual names a colour for the later ones
    (l2 is red). Before: l1 green, l2 without a colour."""
    robot = SerialRobot.from_urdf(COLOURS)
    model = pin.buildModelFromXML(COLOURS)
    geometry = pin.buildGeomFromUrdfString(model, COLOURS, pin.GeometryType.VISUAL)
    expected = {g.name.rsplit("_", 1)[0]: g.meshColor for g in geometry.geometryObjects}
    assert [v.link for v in robot.visuals] == ["base", "l1", "l2"]
    for v in robot.visuals:
        np.testing.assert_allclose(v.rgba, expected[v.link], atol=1e-7)  # float32 there
    assert [v.rgba for v in robot.visuals] == [(1, 0, 0, 1), (0, 0, 0.8, 1), (1, 0, 0, 1)]
