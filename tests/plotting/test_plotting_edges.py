"""Edge cases of the plotting functions: the drawn numbers, clear errors, no leaked figures.

Each test reads the data back from the artists (3-D segments, line data, axis limits) and
compares it with the library's own numbers.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pytest
from _plotting_helpers import segments3d

from robotik.drives import Drive, LinearDrive, Motor, size_drives
from robotik.mobile import RRT, OccupancyGrid
from robotik.models import scara, ur5
from robotik.parallel import DeltaRobot
from robotik.plotting import (
    animate_robot,
    animate_vehicle,
    plot_drive_report,
    plot_filter,
    plot_frame,
    plot_grid,
    plot_parallel,
    plot_robot,
    plot_rotation,
    plot_trajectory,
    plot_tree,
)
from robotik.trajectories import trapezoidal


def _rot_z(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


# ---------------------------------------------------------------------------- robot, frames
def test_robot_points_are_the_link_frames_with_base_and_tool() -> None:
    T_base = np.eye(4)
    T_base[:3, :3] = _rot_z(0.7)
    T_base[:3, 3] = [1.0, 2.0, 3.0]
    T_tool = np.eye(4)
    T_tool[:3, 3] = [0.0, 0.0, 0.2]
    robot = ur5().with_base(T_base).with_tool(T_tool)
    q = np.array([0.1, -0.5, 0.7, 0.3, 0.4, 0.5])
    art = plot_robot(robot, q, frames=True)
    F = robot.link_frames(q)
    np.testing.assert_allclose(np.array(art.links[0].get_data_3d()).T, F[:, :3, 3])
    np.testing.assert_allclose(F[-1], robot.forward_kinematics(q), atol=1e-12)
    for j, coll in enumerate(art.frames.lines):  # axis j of every frame = column j of R
        seg = segments3d(coll)
        d = seg[:, 1] - seg[:, 0]
        np.testing.assert_allclose(d / np.linalg.norm(d, axis=1)[:, None], F[:-1, :3, j],
                                   atol=1e-12)


@pytest.mark.usefixtures("no_new_figures")
def test_robot_empty_batch_is_a_clear_error_without_a_figure() -> None:
    with pytest.raises(ValueError, match=r"Expected q with at least one configuration.*"
                                         r"got shape \(0, 6\)"):
        plot_robot(ur5(), np.zeros((0, 6)))


@pytest.mark.usefixtures("no_new_figures")
@pytest.mark.parametrize(("plot", "value", "name", "shape"), [
    (plot_frame, np.zeros((0, 4, 4)), "T", r"\(0, 4, 4\)"),
    (plot_rotation, np.zeros((0, 3, 3)), "R", r"\(0, 3, 3\)"),
])
def test_frame_empty_batch_is_a_clear_error_without_a_figure(plot, value, name, shape) -> None:
    with pytest.raises(ValueError, match=rf"Expected {name} with at least one frame, "
                                         rf"got shape {shape}"):
        plot(value)


@pytest.mark.usefixtures("no_new_figures")
def test_frame_bad_colours_or_labels_leave_no_figure() -> None:
    with pytest.raises(ValueError, match="Expected three colours"):
        plot_frame(np.eye(4), colors=["r", "g"])
    with pytest.raises(ValueError, match=r"Expected one label per frame \(2 labels\), got 3"):
        plot_frame(np.stack([np.eye(4)] * 2), label=["a", "b", "c"])


# ---------------------------------------------------------------------------- animation
def test_animation_on_given_axes_keeps_what_was_drawn_in_view() -> None:
    ax = plt.figure().add_subplot(projection="3d")
    ax.plot([5.0], [5.0], [5.0], "o")  # a target far from the arm
    anim = animate_robot(ur5(), np.zeros((3, 6)), ax=ax)
    anim.show_frame(-1)
    for lo, hi in (ax.get_xlim3d(), ax.get_ylim3d(), ax.get_zlim3d()):
        assert lo <= 5.0 <= hi
    # and the arm's whole motion too
    F = ur5().link_frames(np.zeros(6))
    x, y, z = anim.robot_artists.links[0].get_data_3d()
    np.testing.assert_allclose(np.stack([x, y, z], axis=1), F[:, :3, 3])
    assert ax.get_xlim3d()[0] <= F[:, 0, 3].min()


@pytest.mark.usefixtures("no_new_figures")
def test_animate_vehicle_bad_path_leaves_no_figure() -> None:
    poses = np.zeros((3, 3))
    with pytest.raises(ValueError, match=r"Expected path .*shape \(\.\.\., 2\)"):
        animate_vehicle(poses, path=np.zeros((4, 3)))


# ---------------------------------------------------------------------------- parallel
def test_delta_triad_stays_base_aligned_for_a_rotated_pose() -> None:
    delta = DeltaRobot(0.2, 0.05, 0.3, 0.8)
    T = np.eye(4)
    T[:3, :3] = _rot_z(0.5)
    T[:3, 3] = [0.05, -0.02, -0.7]
    art = plot_parallel(delta, T, frame_length=0.1)
    for j, coll in enumerate(art.frame.lines):
        seg = segments3d(coll)[0]
        np.testing.assert_allclose(seg[0], T[:3, 3])
        np.testing.assert_allclose(seg[1] - seg[0], 0.1 * np.eye(3)[:, j], atol=1e-15)
    np.testing.assert_allclose(art.points["platform"], delta.effector_joints(T[:3, 3]))


@pytest.mark.usefixtures("no_new_figures")
def test_parallel_bad_frame_length_leaves_no_figure() -> None:
    delta = DeltaRobot(0.2, 0.05, 0.3, 0.8)
    with pytest.raises(ValueError, match="frame_length"):
        plot_parallel(delta, [0.05, -0.02, -0.7], frame_length=-1.0)


# ---------------------------------------------------------------------------- signals
def test_trajectory_with_limits_and_no_samples_draws_empty_curves() -> None:
    art = plot_trajectory(np.zeros(0), np.zeros((0, 2)), limits=(-1.0, 1.0))
    assert art.limit_lines == ()
    assert [line.get_xydata().shape for line in art.lines[0]] == [(0, 2), (0, 2)]


@pytest.mark.usefixtures("no_new_figures")
@pytest.mark.parametrize("which", ["trajectory", "filter"])
def test_signal_plots_refuse_3d_axes(which) -> None:
    ax = plt.figure().add_subplot(projection="3d")
    t = np.arange(3.0)
    with pytest.raises(ValueError, match="Expected ax to be a 2-D axes, got a 3-D axes"):
        if which == "trajectory":
            plot_trajectory(t, np.zeros((3, 2)), ax=ax)
        else:
            plot_filter(t, None, np.zeros((3, 1)), np.ones((3, 1, 1)), ax=ax)
    assert not ax.lines
    plt.close(ax.get_figure())


def test_trajectory_legend_of_a_scara_names_each_joints_unit() -> None:
    robot = scara()
    t = np.linspace(0.0, 1.0, 5)
    q = np.tile([0.1, 0.2, 0.05, 0.3], (5, 1))
    art = plot_trajectory(t, q, qd=np.zeros((5, 4)), robot=robot)
    assert art.axes[0].get_ylabel() == "q (rad)"  # as test_plotting_signals pins it
    names = robot.joint_names
    assert [line.get_label() for line in art.lines[0]] == [
        f"{names[0]} (rad)", f"{names[1]} (rad)", f"{names[2]} (m)", f"{names[3]} (rad)"]
    np.testing.assert_allclose(art.lines[0][2].get_ydata(), q[:, 2])


# ---------------------------------------------------------------------------- maps
@pytest.mark.usefixtures("no_new_figures")
def test_grid_bad_cost_or_marker_leaves_no_figure() -> None:
    grid = OccupancyGrid(np.zeros((3, 4), bool), resolution=0.5, origin=(1.0, -2.0))
    with pytest.raises(ValueError, match=r"Expected cost with shape \(3, 4\)"):
        plot_grid(grid, cost=np.zeros((4, 3)))
    with pytest.raises(ValueError, match="start"):
        plot_grid(grid, start=(0, 0, 0))


@pytest.mark.usefixtures("no_new_figures")
def test_tree_bad_goal_leaves_no_figure() -> None:
    grid = OccupancyGrid(np.zeros((10, 10), bool))
    rrt = RRT(grid, None, step=2.0, max_iterations=200, goal_tolerance=1.0,
              rng=np.random.default_rng(0))
    rrt.plan([1.0, 1.0, 0.0], [8.0, 8.0, 0.0])
    with pytest.raises(ValueError, match=r"Expected goal with shape \(2,\) or \(3,\)"):
        plot_tree(rrt, goal=[8.0])


def test_grid_path_start_goal_in_world_coordinates() -> None:
    grid = OccupancyGrid(np.zeros((3, 5), bool), resolution=0.5, origin=(1.0, -2.0))
    cells = np.array([[0, 0], [1, 1], [2, 4]])
    art = plot_grid(grid, path=cells, start=(0, 0), goal=(2, 4))
    np.testing.assert_allclose(art.path.get_xydata(), grid.world_from_grid(cells))
    np.testing.assert_allclose(art.start.get_xydata()[0], grid.world_from_grid([0, 0]))
    np.testing.assert_allclose(art.goal.get_xydata()[0], [3.0, -1.0])
    assert art.occupancy.get_extent() == [0.75, 3.25, -2.25, -0.75]


# ---------------------------------------------------------------------------- drives
def test_drive_envelope_ends_at_max_speed_like_available_torque() -> None:
    # the data sheet's curve runs to 400 rad/s, but the motor may only turn 300 rad/s
    motor = Motor(0.64, 1.9, 300.0, 4e-5, envelope=([0.0, 200.0, 400.0], [1.9, 1.9, 0.9]))
    axis = LinearDrive(mass=12.0, viscous=40.0, coulomb=15.0, weight=117.72)
    report = size_drives(axis, trapezoidal(0.0, 0.4, v_max=0.5, a_max=2.0),
                         Drive(motor, 2 * np.pi / 0.01, 0.9))
    art = plot_drive_report(report)
    w, M = art.envelopes[0].get_data()
    upper = w >= 0
    w, M = w[upper][1:], M[upper][1:]  # the right half: 0 .. w_end, then down to 0
    assert w.max() == pytest.approx(300.0)
    np.testing.assert_allclose(w[-2:], [300.0, 300.0])
    np.testing.assert_allclose(M[-2:], [1.4, 0.0])
    speeds = np.array([0.0, 100.0, 250.0, 299.0])
    np.testing.assert_allclose(np.interp(speeds, w[:-1], M[:-1]),
                               motor.available_torque(speeds))
