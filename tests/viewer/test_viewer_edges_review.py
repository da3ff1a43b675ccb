"""Edge cases of the viewer's and the teach pendant's Python side (review round): mesh
package resolution, map-scene input, the vehicle heading in playback, a closed viewer,
and the Delta robot's teach model (home and slider box). No browser is started.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from robotik.kinematics import confdata_from_joints, manipulability, singularities
from robotik.mobile import OccupancyGrid
from robotik.models import irb1100
from robotik.parallel import DeltaRobot
from robotik.plotting import teach, teach_model
from robotik.rotations import euler_from_matrix
from robotik.viewer import MapScene, Viewer, resolve_mesh_path

STL = "solid x\nendsolid x\n"


# ------------------------------------------------------------------ package:// meshes
def _two_packages(tmp_path):
    """robot_a and robot_b side by side, both with a meshes/base.stl."""
    src = tmp_path / "ws" / "src"
    for name in ("robot_a", "robot_b"):
        (src / name / "meshes").mkdir(parents=True)
        (src / name / "meshes" / "base.stl").write_text(STL)
    return src


def test_package_dirs_as_one_folder_string_or_path(tmp_path) -> None:
    src = _two_packages(tmp_path)
    mesh = src / "robot_b" / "meshes" / "base.stl"
    elsewhere = str(tmp_path / "elsewhere")
    # was: the string was iterated character by character and the mesh was not found
    assert resolve_mesh_path("package://robot_b/meshes/base.stl", elsewhere,
                             package_dirs=str(src)) == mesh
    assert resolve_mesh_path("package://robot_b/meshes/base.stl", elsewhere,
                             package_dirs=src) == mesh  # was: TypeError (not iterable)
    with pytest.raises(ValueError, match=r"Expected package_dirs as a mapping .*got 5"):
        resolve_mesh_path("package://robot_b/meshes/base.stl", elsewhere, package_dirs=5)


def test_a_folder_of_another_package_is_not_taken_for_the_package(tmp_path,
                                                                  monkeypatch) -> None:
    src = _two_packages(tmp_path)
    wanted = src / "robot_b" / "meshes" / "base.stl"
    elsewhere = str(tmp_path / "elsewhere")
    name = "package://robot_b/meshes/base.stl"
    dirs = [str(src / "robot_a"), str(src / "robot_b")]  # package folders themselves
    # was robot_a/meshes/base.stl: the first bare folder was taken for any package
    assert resolve_mesh_path(name, elsewhere, package_dirs=dirs) == wanted
    monkeypatch.setenv("ROS_PACKAGE_PATH", ":".join(dirs))
    assert resolve_mesh_path(name, elsewhere) == wanted  # was robot_a's mesh too
    # a package folder of another name, recognised by its package.xml
    other = tmp_path / "checkout"
    (other / "meshes").mkdir(parents=True)
    (other / "meshes" / "base.stl").write_text(STL)
    (other / "package.xml").write_text("<package format='3'>\n  <name>robot_c</name>\n"
                                       "</package>\n")
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(other))
    assert resolve_mesh_path("package://robot_c/meshes/base.stl", elsewhere) == (
        other / "meshes" / "base.stl")
    with pytest.raises(FileNotFoundError, match="robot_d"):
        resolve_mesh_path("package://robot_d/meshes/base.stl", elsewhere)  # was robot_c's


def test_mesh_not_found_names_the_places_searched(tmp_path) -> None:
    src = _two_packages(tmp_path)
    with pytest.raises(FileNotFoundError) as info:
        resolve_mesh_path("package://robot_b/meshes/nope.stl", str(tmp_path / "u"),
                          package_dirs=[str(src)])
    message = str(info.value)
    assert "Mesh 'package://robot_b/meshes/nope.stl' not found" in message
    assert f"searched {src / 'robot_b' / 'meshes' / 'nope.stl'}" in message  # was absent


# ------------------------------------------------------------------------ map scenes
GRID = OccupancyGrid(np.zeros((5, 8), bool), resolution=0.5)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"path": [[1.0, math.nan], [2.0, 1.0]]}, r"Expected path with finite entries"),
    ({"path": [[1.0, 1.0, 0.0], [2.0, 1.0, 0.0]]},
     r"Expected path with shape \(k, 2\), got shape \(2, 3\)"),
    ({"path": [1.0, 2.0]}, r"Expected path with shape \(k, 2\), got shape \(2,\)"),
    ({"poses": [["1", "2", "3"]]}, r"Expected poses to be a numeric array"),
    ({"vehicle_length": 0.0}, r"Expected vehicle_length > 0, got 0.0"),
    ({"vehicle_length": -0.3}, r"Expected vehicle_length > 0, got -0.3"),
    ({"vehicle_length": math.nan}, r"vehicle_length"),
])
def test_map_scene_refuses_bad_path_poses_and_vehicle_length(kwargs, message) -> None:
    # before: NaN paths, text poses, vehicle_length 0 (silently the default) and negative
    # lengths (a mirrored vehicle) were accepted; a (k, 3) path failed inside viser
    with pytest.raises(ValueError, match=message):
        Viewer(MapScene(GRID, **kwargs), verbose=False)


def test_map_scene_path_of_one_point_draws_no_line() -> None:
    with Viewer(MapScene(GRID, path=[[1.0, 1.0]], vehicle_length=0.4), verbose=False) as v:
        np.testing.assert_allclose(v.q, [1.75, 1.0, 0.0])


def test_map_playback_turns_a_wrapped_heading_the_short_way() -> None:
    poses = np.array([[1.0, 1.0, 3.1], [1.5, 1.0, -3.1], [2.0, 1.0, -3.0]])
    with Viewer(MapScene(GRID, poses=poses, t=[0.0, 1.0, 2.0]), verbose=False) as v:
        v._show_time(0.5)  # what the page's time slider does
        # was theta 0.0: the vehicle faced +x halfway between two headings near -x
        assert v.q[2] == pytest.approx(math.pi, abs=1e-12)
        np.testing.assert_allclose(v.tcp_pose[:2, 0], [-1.0, 0.0], atol=1e-12)
        for k, time_ in enumerate([0.0, 1.0, 2.0]):  # the samples as they are
            v._show_time(time_)
            np.testing.assert_allclose(v.q, poses[k], atol=1e-15)
        v._show_time(1.5)
        assert v.q[2] == pytest.approx(-3.05, abs=1e-12)


# -------------------------------------------------------------------- viewer lifetime
def test_setting_q_on_a_closed_viewer_is_refused() -> None:
    v = Viewer(irb1100(), verbose=False)
    v.close()
    v.close()  # idempotent
    with pytest.raises(ValueError, match="Expected an open Viewer to set q"):
        v.q = np.zeros(6)  # was: stored silently, link_poses no longer matched q
    np.testing.assert_allclose(v.q, np.zeros(6))
    assert v.closed and repr(v) == "Viewer(serial, closed)"


def test_port_true_is_not_port_1() -> None:
    with pytest.raises(ValueError, match=r"Expected port as an int in 0\.\.65535 or None, "
                                         r"got True"):
        Viewer(irb1100(), port=True, verbose=False)  # was: served on port 1 (or the next)


def test_one_readout_per_slider_change(monkeypatch) -> None:
    q0 = np.deg2rad([10.0, 20.0, -30.0, 40.0, 50.0, 60.0])
    with Viewer(irb1100(), q=q0, verbose=False) as v:
        model = v._scene.model
        calls = []
        inner = model._readout

        def counted(x):
            calls.append(1)
            return inner(x)

        object.__setattr__(model, "_readout", counted)
        v.q = q0 + 0.1
        assert len(calls) == 1  # was 2: the markdown computed the read-out again
        assert "TCP  x" in v._readout.content


# --------------------------------------------------------------- teach model read-outs
def test_serial_readout_matches_the_library_with_base_and_tool() -> None:
    T = np.eye(4)
    T[:3, :3] = [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    T[:3, 3] = [0.05, 0.02, 0.1]
    B = np.eye(4)
    B[:3, 3] = [1.0, 2.0, 0.3]
    robot = irb1100().with_tool(T).with_base(B)
    model = teach_model(robot)
    q = np.deg2rad([10.0, 20.0, -30.0, 40.0, 50.0, 60.0])
    r = model.readout(q)
    F = robot.forward_kinematics(q)
    np.testing.assert_allclose(r["position_mm"], 1000.0 * F[:3, 3], atol=1e-9)
    np.testing.assert_allclose(r["euler_deg"],
                               np.rad2deg(euler_from_matrix(F[:3, :3], "ZYZ",
                                                            extrinsic=False)), atol=1e-9)
    assert r["confdata"] == tuple(int(c) for c in confdata_from_joints(robot.opw_parameters, q))
    assert r["manipulability"] == pytest.approx(float(manipulability(robot.jacobian(q))))
    found = {s.kind: s.measure for s in singularities(robot, q, tol=1.0)}
    assert r["singularity"]["measure"] == pytest.approx(min(found.values()))


# ----------------------------------------------------------------------- Delta robots
def test_delta_with_short_forearms_gets_a_home_it_can_assemble() -> None:
    # upper arms horizontal put the elbows 0.45 m from the effector joints: forearms of
    # 0.4 m cannot reach, so FK(0, 0, 0) does not exist
    robot = DeltaRobot(0.2, 0.05, 0.3, 0.4)
    model = teach_model(robot)  # was: UnreachablePoseError from forward_kinematics(0)
    r = model.readout(model.home)
    assert r["reachable"]
    theta = np.deg2rad(r["actuators_deg"])
    np.testing.assert_allclose(theta, theta[0], atol=1e-12)  # equal angles, below the base
    assert theta[0] > 0.0
    np.testing.assert_allclose(robot.forward_kinematics(theta), model.home, atol=1e-12)
    # the elbow is 0.9 forearm lengths from its joint horizontally
    assert 0.15 + 0.3 * math.cos(theta[0]) == pytest.approx(0.36, abs=1e-12)
    t = teach(robot)
    np.testing.assert_allclose(t.tcp, model.home, atol=1e-12)
    import matplotlib.pyplot as plt

    plt.close(t.figure)
    robot_0 = DeltaRobot(0.2, 0.05, 0.3, 0.8)  # assembles at 0: home unchanged
    np.testing.assert_allclose(teach_model(robot_0).home,
                               robot_0.forward_kinematics(np.zeros(3)), atol=1e-15)


@pytest.mark.parametrize("dims", [(0.2, 0.05, 0.3, 0.8), (0.1, 0.3, 0.3, 0.8),
                                  (0.2, 0.05, 0.6, 0.4), (0.2, 0.2, 0.3, 0.8)])
def test_delta_slider_box_holds_the_workspace(dims) -> None:
    robot = DeltaRobot(*dims)
    model = teach_model(robot)
    cloud = robot.workspace(20000, rng=3, angle_range=(-math.pi, math.pi))
    # was base_radius + upper_arm - effector_radius: +-0.45 m for the first robot, whose
    # effector reaches x = -0.9 m; +-0.1 m for the second, which reaches 0.85 m
    assert np.all(cloud >= model.lower - 1e-12) and np.all(cloud <= model.upper + 1e-12)
    assert np.all(model.lower < model.home) and np.all(model.home <= model.upper)
    a, f, offset = dims[2], dims[3], dims[0] - dims[1]
    s = math.sqrt(3.0) / 2.0  # arms at 0, 120, 240 degrees: u . e_x = 1, -1/2, -1/2
    np.testing.assert_allclose(model.upper[:2], [f + min(offset + a, (a - offset) / 2),
                                                 f + min(0.0, s * (a + offset),
                                                         s * (a - offset))], atol=1e-12)
    np.testing.assert_allclose(model.lower[2], -(a + f))


def test_delta_box_lets_the_slider_reach_a_far_position() -> None:
    robot = DeltaRobot(0.2, 0.05, 0.3, 0.8)
    p = robot.forward_kinematics(np.deg2rad([-30.0, 60.0, 60.0]))
    assert abs(p[0]) > 0.45  # beyond the old box
    t = teach(robot, p)
    t.sliders[0].set_val(1000.0 * p[0])
    assert t.sliders[0].valmin <= 1000.0 * p[0] <= t.sliders[0].valmax
    assert t.readout["reachable"] and bool(np.all(t.readout["within_limits"]))
    import matplotlib.pyplot as plt

    plt.close(t.figure)
