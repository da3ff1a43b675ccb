"""Review of the viewer's scene data for silent wrong answers (no browser).

Slider ends against the joint limits, the Delta plates against the robot's joints, and the
URDF visuals against Pinocchio's placements of the same geometry.
"""

from __future__ import annotations

import io
import math
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from robotik.parallel import DeltaRobot
from robotik.robots import SerialRobot
from robotik.viewer import Viewer
from robotik.viewer._scenes import DeltaScene


class _Recorder:
    """A stand-in for ``server.scene``: every ``add_*`` call returns a handle with its
    arguments, kept by node name."""

    def __init__(self) -> None:
        self.nodes: dict[str, SimpleNamespace] = {}

    def __getattr__(self, name: str):
        def add(path: str, *args, **kwargs):
            handle = SimpleNamespace(args=args, kwargs=kwargs)
            self.nodes[path] = handle
            return handle

        return add


def _from_page(viewer: Viewer, i: int, value: float) -> None:
    """Slider ``i`` moved to ``value`` in the page (what viser's callback receives)."""
    viewer.sliders[i].value = value
    viewer._on_slider(i, SimpleNamespace(client=object()))


# ------------------------------------------------------------------------ slider ends
def test_slider_ends_stay_inside_the_joint_limits() -> None:
    # 1 rad = 57.29578 deg and 0.12345 m = 123.45 mm: the nearest 0.1 lies outside
    lower = np.array([-1.0, 0.0, -2.0])
    upper = np.array([1.0, 0.12345, 2.5])
    robot = SerialRobot.from_modified_dh([[0.0, 0.0, 0.0, 0.0], [0.0, 0.3, 0.0, 0.0],
                                          [0.0, 0.2, 0.1, 0.0]], joint_types="RPR",
                                         lower=lower, upper=upper)
    scale = np.array([180.0 / math.pi, 1000.0, 180.0 / math.pi])
    with Viewer(robot, verbose=False) as v:
        ends = np.array([[s.min, s.max] for s in v.sliders])
        # on the 0.1 grid, inside the limits, less than one step short of them
        np.testing.assert_allclose(ends, [[-57.2, 57.2], [0.0, 123.4], [-114.5, 143.2]],
                                   atol=1e-12)  # was [-57.3, 57.3], [0, 123.5]
        for i in range(3):
            for end in ends[i]:
                _from_page(v, i, float(end))
                assert robot.within_limits(v.q), (i, end, v.q)
                assert bool(np.all(v.readout["within_limits"])), (i, end)
                np.testing.assert_allclose(v.q[i], end / scale[i], atol=1e-15)
            assert ends[i, 0] - lower[i] * scale[i] < 0.1
            assert upper[i] * scale[i] - ends[i, 1] < 0.1


def test_slider_ends_of_round_limits_and_a_range_narrower_than_a_step() -> None:
    robot = SerialRobot.from_modified_dh([[0.0, 0.0, 0.0, 0.0]], lower=[0.2154],
                                         upper=[0.2156])  # 12.342 .. 12.353 deg
    with Viewer(robot, q=[0.2155], verbose=False) as v:
        s = v.sliders[0]
        assert s.min == pytest.approx(math.degrees(0.2154))
        assert s.max == pytest.approx(math.degrees(0.2156))
        assert s.min <= s.value <= s.max
        v.q = [0.3]  # outside: the slider shows its end, the robot the value
        assert s.value == s.max
        np.testing.assert_allclose(v.q, [0.3])
    from robotik.viewer._viewer import slider_range

    # deg2rad(170) in degrees is 170.00000000000003: not floored to 169.9
    assert slider_range(*np.rad2deg(np.deg2rad([-170.0, 170.0]))) == (-170.0, 170.0)
    assert slider_range(12.34, 12.36) == (12.34, 12.36)  # no 0.1 step inside: exact ends


# ------------------------------------------------------------------------ Delta plates
def _inside_xy(points: np.ndarray, plate: np.ndarray, margin: float) -> bool:
    hull = ConvexHull(plate[:, :2])
    return bool(np.all(points[:, :2] @ hull.equations[:, :2].T + hull.equations[:, 2]
                       <= -margin))


@pytest.mark.parametrize("dims", [(0.2, 0.05, 0.3, 0.8), (0.15, 0.04, 0.25, 0.6)])
def test_delta_plates_hold_the_arm_joints(dims) -> None:
    robot = DeltaRobot(*dims)
    scene = DeltaScene(robot, None)
    server = SimpleNamespace(scene=_Recorder())
    scene.build(server)
    base = np.asarray(server.scene.nodes["/delta/base"].args[0])
    plate = np.asarray(server.scene.nodes["/delta/effector/plate"].args[0])
    p = np.array([0.02, -0.01, -0.6])
    joints = robot.effector_joints(p) - p  # in the effector node's frame (a translation)
    # the upper arms turn about axes on the base plate, the forearms end on the effector
    # (was: the joints 0.425 base radii / 0.35 effector radii outside the triangles)
    assert _inside_xy(np.asarray(robot.base_joints), base, 0.1 * dims[0])
    assert _inside_xy(joints, plate, 0.1 * dims[1])
    # with an edge across each arm: its middle line is the arm's direction
    for u in np.asarray(robot.base_joints)[:, :2]:
        u = u / np.linalg.norm(u)
        proj = base[:, :2] @ u
        assert proj.max() == pytest.approx(1.15 * dims[0], rel=1e-9)


# ----------------------------------------------------- URDF visuals against Pinocchio
def test_urdf_visuals_are_placed_as_pinocchio_places_them(tmp_path) -> None:
    import pinocchio as pin
    import trimesh

    (tmp_path / "meshes").mkdir()
    tet = trimesh.Trimesh(vertices=[[0, 0, 0], [1, 0.2, 0], [0.1, 2, 0.3], [0.2, 0.1, 3]],
                          faces=[[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    tet.export(tmp_path / "meshes" / "tet.stl")
    mesh = f'<mesh filename="{tmp_path}/meshes/tet.stl"'
    urdf = f"""<robot name="t">
<link name="base_link"><visual><origin xyz="0.1 0.2 0.3" rpy="0.3 -0.2 0.5"/>
  <geometry><box size="0.1 0.2 0.3"/></geometry></visual></link>
<joint name="f0" type="fixed"><parent link="base_link"/><child link="b2"/>
  <origin xyz="0.05 0 0.1" rpy="0.1 0.2 0.3"/></joint>
<link name="b2"><visual><origin xyz="0.01 0.02 0.03" rpy="0.4 0.1 -0.3"/>
  <geometry>{mesh} scale="0.01 0.02 0.03"/></geometry></visual></link>
<joint name="j1" type="revolute"><parent link="b2"/><child link="l1"/>
  <origin xyz="0 0.1 0.2" rpy="0.5 0 0.2"/><axis xyz="0 1 0"/>
  <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<link name="l1"><visual><origin xyz="0.1 0 0.05" rpy="0 1.2 0"/>
  <geometry><cylinder radius="0.02" length="0.3"/></geometry></visual></link>
<joint name="j2" type="prismatic"><parent link="l1"/><child link="l2"/>
  <origin xyz="0.3 0 0" rpy="0 0 0.7"/><axis xyz="1 0 0"/>
  <limit lower="0" upper="0.2" effort="1" velocity="1"/></joint>
<link name="l2"><visual><origin xyz="0 0.05 0" rpy="0.2 0.3 0.4"/>
  <geometry>{mesh} scale="0.05 0.03 0.02"/></geometry></visual></link>
<joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
  <origin xyz="0.1 0.02 0.03" rpy="-0.4 0.3 0"/><axis xyz="0.6 0 0.8"/>
  <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
<link name="l3"/>
<joint name="ft" type="fixed"><parent link="l3"/><child link="tool"/>
  <origin xyz="0 0 0.2" rpy="0 0.5 0"/></joint>
<link name="tool"><visual><origin xyz="0.03 0 0" rpy="0 0 0.9"/>
  <geometry>{mesh} scale="0.02 0.02 0.05"/></geometry></visual></link>
</robot>"""
    path = tmp_path / "t.urdf"
    path.write_text(urdf)
    q = np.array([0.4, 0.08, -0.7])
    model = pin.buildModelFromUrdf(str(path))
    geoms = pin.buildGeomFromUrdf(model, str(path), pin.GeometryType.VISUAL)
    data, gdata = model.createData(), pin.GeometryData(geoms)
    pin.forwardKinematics(model, data, q)
    pin.updateGeometryPlacements(model, data, geoms, gdata, q)
    robot = SerialRobot.from_urdf(str(path))
    with Viewer(robot, q=q, verbose=False) as v:
        F = v.link_poses
        meshes = v._scene.meshes
        assert len(meshes) == len(geoms.geometryObjects) == 5
        for m, g, oMg in zip(meshes, geoms.geometryObjects, gdata.oMg, strict=True):
            if m.glb is not None:
                loaded = trimesh.load(io.BytesIO(m.glb), file_type="glb")
                local = loaded.to_geometry().vertices
                ref = tet.vertices * g.meshScale  # Pinocchio: mesh scale, then placement
            else:
                local = m.vertices
                # the primitive in Pinocchio's geometry frame: centred, the box's extents
                # or the cylinder's radius and length along z
                ref = None
            world = local @ F[m.body][:3, :3].T + F[m.body][:3, 3]
            M = oMg.homogeneous
            if ref is not None:
                ref_world = ref @ M[:3, :3].T + M[:3, 3]
                gap = np.linalg.norm(world[:, None] - ref_world[None], axis=2)
                assert gap.min(axis=1).max() < 1e-6 and gap.min(axis=0).max() < 1e-6, m.name
            else:
                in_geom = (world - M[:3, 3]) @ M[:3, :3]
                half = {"visual0_base_link": [0.05, 0.1, 0.15],
                        "visual2_l1": [0.02, 0.02, 0.15]}[m.name]
                np.testing.assert_allclose(in_geom.max(axis=0), half, atol=1e-9)
                np.testing.assert_allclose(in_geom.min(axis=0), -np.array(half), atol=1e-9)
