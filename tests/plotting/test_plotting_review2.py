"""Second review of the plots: pictures that showed something else than the data.

Each test failed on the code before this review (the comment says how); the drawn numbers
are read back from the artists and compared with the library's own values.
"""

from __future__ import annotations

import numpy as np
import pytest

from robotik.mobile import PRM, OccupancyGrid
from robotik.models import planar, scara, ur5
from robotik.plotting import (
    animate_robot,
    animate_vehicle,
    plot_drive_report,
    plot_filter,
    plot_grid,
    plot_roadmap,
    plot_trajectory,
    plot_workspace,
)
from robotik.trajectories import quintic


# ---------------------------------------------------------------------------- trajectories
def test_trajectory_object_in_degrees_draws_degrees() -> None:
    # was: the trajectory's rad values (max 1.57) drawn on the axis labelled "q (deg)"
    robot = ur5()
    goal = np.deg2rad([40, -30, 20, 10, 50, 90])
    traj = quintic(np.zeros(6), goal, 1.0)
    art = plot_trajectory(traj, robot=robot, unit="deg")
    assert [a.get_ylabel() for a in art.axes] == ["q (deg)", "dq/dt (deg/s)",
                                                  "d²q/dt² (deg/s²)"]
    for row, values in enumerate((traj.q, traj.qd, traj.qdd)):
        for j, line in enumerate(art.lines[row]):
            np.testing.assert_allclose(line.get_xydata(),
                                       np.stack([traj.t, np.rad2deg(values[:, j])], axis=1))
    assert art.lines[0][5].get_ydata()[-1] == pytest.approx(90.0)
    # the plain call (rad) is unchanged
    plain = plot_trajectory(traj)
    np.testing.assert_allclose(plain.lines[0][5].get_ydata(), traj.q[:, 5])


def test_trajectory_object_of_a_scara_in_degrees_keeps_metres_for_the_quill() -> None:
    # was: every column drawn in rad / m on the deg axis
    robot = scara()
    q1 = np.array([0.5, -0.4, 0.6 * robot.upper[2] + 0.4 * robot.lower[2], 1.0])
    traj = quintic([0.0, 0.0, robot.lower[2], 0.0], q1, 1.0)
    art = plot_trajectory(traj, robot=robot, unit="deg")
    factor = np.array([180 / np.pi, 180 / np.pi, 1.0, 180 / np.pi])
    drawn = np.stack([line.get_ydata() for line in art.lines[0]], axis=1)
    np.testing.assert_allclose(drawn, traj.q * factor)
    assert art.lines[0][2].get_label().endswith("(m)")


def test_trajectory_object_of_a_gantry_in_mm_draws_mm() -> None:
    # was: metres drawn on the axis labelled "q (mm)"
    from robotik.kinematics import Chain
    from robotik.robots import SerialRobot

    gantry = SerialRobot(Chain(placements=[np.eye(4)] * 2, axes=[[1, 0, 0], [0, 1, 0]],
                               prismatic=[True, True], lower=[0.0, 0.0], upper=[0.4, 0.3]))
    traj = quintic([0.05, 0.05], [0.35, 0.25], 2.0)
    art = plot_trajectory(traj, robot=gantry, unit="mm")
    np.testing.assert_allclose(art.lines[0][0].get_ydata(), 1e3 * traj.q[:, 0])
    np.testing.assert_allclose(art.lines[1][1].get_ydata(), 1e3 * traj.qd[:, 1])
    # the limits (converted before the review already) now sit with the curves: 0 and 400
    assert sorted(float(line.get_ydata()[0]) for line in art.limit_lines) == [
        0.0, 0.0, 300.0, 400.0]
    # without a robot, "mm" means prismatic joints too
    np.testing.assert_allclose(plot_trajectory(traj, unit="mm").lines[0][1].get_ydata(),
                               1e3 * traj.q[:, 1])


def test_trajectory_object_explicit_rows_stay_as_given() -> None:
    # an explicit qd is the caller's (already in deg/s): only the object's rows convert
    traj = quintic([0.0], [1.0], 1.0)
    qd_deg = np.rad2deg(traj.qd)
    art = plot_trajectory(traj, qd=qd_deg, unit="deg")
    np.testing.assert_allclose(art.lines[1][0].get_ydata(), qd_deg[:, 0])
    np.testing.assert_allclose(art.lines[0][0].get_ydata(), np.rad2deg(traj.q[:, 0]))


@pytest.mark.usefixtures("no_new_figures")
def test_trajectory_object_in_an_unknown_unit_is_refused() -> None:
    # was: rad values drawn on the axis labelled "q (turns)"
    traj = quintic([0.0, 0.0], [1.0, 2.0], 1.0)
    with pytest.raises(ValueError, match=r"Expected unit 'rad', 'deg', 'm' or 'mm' for a "
                                         r"trajectory object .* got 'turns'"):
        plot_trajectory(traj, unit="turns")


# ---------------------------------------------------------------------------- indices
@pytest.mark.usefixtures("no_new_figures")
@pytest.mark.parametrize("states", [[True], [0.7], [1.9]])
def test_filter_states_must_be_whole_numbers(states) -> None:
    # was: [0.7] drew x[0] and [True] / [1.9] drew x[1], silently
    t = np.arange(5.0)
    x = np.stack([t, np.ones(5)], axis=1)
    P = np.tile(np.diag([0.25, 0.01]), (5, 1, 1))
    with pytest.raises(ValueError, match=r"Expected states in \[0, 2\) \(whole numbers\)"):
        plot_filter(t, x, x, P, states=states)
    with pytest.raises(ValueError, match=r"Expected z_index in \[0, 2\) \(whole numbers\)"):
        plot_filter(t, x, x, P, z=x[:, :1], z_index=states)


def test_filter_whole_float_indices_still_work() -> None:
    t = np.arange(5.0)
    x = np.stack([t, 2 * t], axis=1)
    P = np.tile(np.diag([0.25, 0.01]), (5, 1, 1))
    art = plot_filter(t, x, x, P, states=[1.0], z=x[:, 1:], z_index=[1])
    np.testing.assert_allclose(art.estimate[0].get_ydata(), 2 * t)
    np.testing.assert_allclose(art.measurements[0].get_ydata(), 2 * t)


@pytest.mark.usefixtures("no_new_figures")
@pytest.mark.parametrize("joints", [[0.7], [True]])
def test_drive_report_joints_must_be_whole_numbers(joints) -> None:
    # was: joint 0 plotted for [0.7] and [True]
    from robotik.drives import Drive, LinearDrive, Motor, size_drives
    from robotik.trajectories import trapezoidal

    axis = LinearDrive(mass=12.0, viscous=40.0, coulomb=15.0, weight=117.72)
    report = size_drives(axis, trapezoidal(0.0, 0.4, v_max=0.5, a_max=2.0),
                         Drive(Motor(0.64, 1.9, 377.0, 4e-5), 2 * np.pi / 0.01, 0.9))
    with pytest.raises(ValueError, match=r"Expected joints in \[0, 1\) \(whole numbers\)"):
        plot_drive_report(report, joints=joints)


# ---------------------------------------------------------------------------- animations
def test_robot_animation_time_stamp_changes_every_frame() -> None:
    # was: "t = 0.00 s" for the first five frames of a 1 ms trajectory, "0.01" for the rest
    t = np.linspace(0.0, 0.01, 11)
    q = np.linspace([0.0, 0.0], [0.5, -0.5], 11)
    anim = animate_robot(planar([1.0, 1.0]), q, t=t)
    texts = []
    for k in range(11):
        anim.show_frame(k)
        texts.append(anim.time_text.get_text())
    assert texts == [f"t = {v:.3f} s" for v in t]
    assert len(set(texts)) == 11
    # coarser samples keep the two decimals
    coarse = animate_robot(planar([1.0, 1.0]), q, t=np.linspace(0.0, 1.0, 11))
    coarse.show_frame(3)
    assert coarse.time_text.get_text() == "t = 0.30 s"


@pytest.mark.usefixtures("no_new_figures")
def test_robot_animation_refuses_time_running_backwards() -> None:
    # was: accepted, the stamp ran 1.00, 0.50, 0.00 s
    with pytest.raises(ValueError, match="Expected t to be non-decreasing"):
        animate_robot(planar([1.0, 1.0]), np.zeros((3, 2)), t=[1.0, 0.5, 0.0])


def test_vehicle_leaving_the_map_stays_in_view() -> None:
    # was: the limits fixed to the 4 x 4 map: at frame 4 (x = 6 m) the car was off the axes
    grid = OccupancyGrid(np.zeros((4, 4), bool))
    s = np.linspace(0.0, 6.0, 5)
    poses = np.stack([s, np.ones(5), np.zeros(5)], axis=1)
    anim = animate_vehicle(poses, grid=grid)
    anim.show_frame(4)
    x0, x1 = anim.ax.get_xlim()
    y0, y1 = anim.ax.get_ylim()
    corners = anim.vehicle.get_xy()
    assert x0 <= corners[:, 0].min() and corners[:, 0].max() <= x1
    assert y0 <= corners[:, 1].min() and corners[:, 1].max() <= y1
    assert x0 <= -0.5 and y0 <= -0.5 and y1 >= 3.5  # the whole map too
    assert anim.ax.get_aspect() == 1.0
    # a drive inside the map keeps the map's own limits
    inside = animate_vehicle(poses * [0.4, 1.0, 1.0], grid=grid)
    inside.show_frame(4)
    assert inside.ax.get_xlim() == (-0.5, 3.5) and inside.ax.get_ylim() == (-0.5, 3.5)


# ---------------------------------------------------------------------------- workspace
@pytest.mark.usefixtures("no_new_figures")
@pytest.mark.parametrize(("kwargs", "match"), [
    ({"size": -1.0}, r"Expected size > 0, got -1.0"),
    ({"alpha": 2.0}, r"Expected alpha in \[0, 1\], got 2.0"),
    ({"section": True}, r"Expected section >= 0 together with a 2-D projection, got "
                        r"section=True"),
])
def test_workspace_bad_style_or_section_is_refused_before_a_figure(kwargs, match) -> None:
    # was: size -1 drew invisible markers, section=True a 1 m slab, alpha=2 failed in
    # matplotlib after the figure was made
    with pytest.raises(ValueError, match=match):
        plot_workspace(planar([1.0, 1.0]), samples=10, rng=0, projection="xy", **kwargs)


# ---------------------------------------------------------------------------- maps
@pytest.mark.usefixtures("no_new_figures")
def test_raw_path_off_the_map_is_refused() -> None:
    # was: the waypoints outside the map drawn beyond the axis limits, i.e. not shown
    grid = OccupancyGrid(np.zeros((3, 8), bool), resolution=0.5, origin=(1.0, -2.0))
    with pytest.raises(ValueError, match=r"Expected path as grid positions \(row, col\) on "
                                         r"the 3 x 8 map .* got \(7, 2\) at waypoint 1"):
        plot_grid(grid, path=[[0, 0], [7, 2]])  # (col, row) given for (row, col)
    prm = PRM(OccupancyGrid.from_ascii("........\n..###...\n........"), 20,
              rng=np.random.default_rng(0))
    with pytest.raises(ValueError, match=r"Expected path as grid positions .* got \(0, 9\)"):
        plot_roadmap(prm, path=[[0, 0], [0, 9]])


def test_raw_path_on_the_map_is_drawn_at_the_cell_centres() -> None:
    grid = OccupancyGrid(np.zeros((3, 8), bool), resolution=0.5, origin=(1.0, -2.0))
    cells = np.array([[0, 0], [2, 7], [-0.5, 7.5]])
    art = plot_grid(grid, path=cells)
    np.testing.assert_allclose(art.path.get_xydata(), grid.world_from_grid(cells))
