"""Review of the static plots: units of drawn limits, clear errors, the figure a record names.

Each test failed on the code before the review (the comment says how); the drawn numbers
are read back from the artists and compared with the library's own.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.figure import Figure
from PIL import Image

from robotik.mobile import PRM, OccupancyGrid
from robotik.models import planar, scara, ur5
from robotik.plotting import (
    animate_robot,
    animate_vehicle,
    plot_covariance_ellipse,
    plot_drive_report,
    plot_ellipsoid,
    plot_filter,
    plot_grid,
    plot_roadmap,
    plot_robot,
    plot_tracking,
    plot_trajectory,
    save_animation,
)


# ---------------------------------------------------------------------------- signals
def test_trajectory_in_degrees_draws_the_robots_limits_in_degrees() -> None:
    # was: the limits in rad (+-6.28) drawn on the degree axis, near the curves
    robot = ur5()
    t = np.linspace(0.0, 1.0, 11)
    q = np.linspace(0.9 * robot.lower, 0.9 * robot.upper, 11)  # near every limit
    art = plot_trajectory(t, np.rad2deg(q), robot=robot, unit="deg")
    assert art.axes[0].get_ylabel() == "q (deg)"
    drawn = sorted(float(line.get_ydata()[0]) for line in art.limit_lines)
    np.testing.assert_allclose(drawn, sorted(np.rad2deg([*robot.lower, *robot.upper])))


def test_trajectory_of_a_scara_in_degrees_keeps_metres_for_the_prismatic_joint() -> None:
    # was: no unit in the legend (the mixed-unit names only for "rad") and rad limits
    robot = scara()
    t = np.linspace(0.0, 1.0, 5)
    q = np.tile([0.1, 0.2, 0.05, 0.3], (5, 1))
    q[:, 2] = np.linspace(robot.lower[2], robot.upper[2], 5)  # the quill's whole stroke
    shown = q * [180 / np.pi, 180 / np.pi, 1.0, 180 / np.pi]
    art = plot_trajectory(t, shown, robot=robot, unit="deg")
    names = robot.joint_names
    assert [line.get_label() for line in art.lines[0]] == [
        f"{names[0]} (deg)", f"{names[1]} (deg)", f"{names[2]} (m)", f"{names[3]} (deg)"]
    colour = art.lines[0][2].get_color()
    quill = sorted(float(line.get_ydata()[0]) for line in art.limit_lines
                   if line.get_color() == colour)
    np.testing.assert_allclose(quill, [robot.lower[2], robot.upper[2]])  # m, unscaled


def test_trajectory_of_a_gantry_in_mm_draws_its_limits_in_mm() -> None:
    # was: the limits in m (0.4 m) drawn on the mm axis
    from robotik.kinematics import Chain
    from robotik.robots import SerialRobot

    gantry = SerialRobot(Chain(placements=[np.eye(4)] * 2, axes=[[1, 0, 0], [0, 1, 0]],
                               prismatic=[True, True], lower=[0.0, 0.0], upper=[0.4, 0.3]))
    t = np.linspace(0.0, 1.0, 5)
    q_mm = 1e3 * np.linspace([0.05, 0.05], [0.35, 0.25], 5)
    art = plot_trajectory(t, q_mm, robot=gantry, unit="mm")
    assert art.axes[0].get_ylabel() == "q (mm)"
    assert sorted(float(line.get_ydata()[0]) for line in art.limit_lines) == [
        0.0, 0.0, 300.0, 400.0]


def test_trajectory_in_an_unknown_unit_draws_no_robot_limits() -> None:
    # was: the rad limits drawn on a plot in turns (+-6.28 lies within the data range)
    robot = planar([1.0, 1.0]).replace(lower=[-2 * np.pi] * 2, upper=[2 * np.pi] * 2)
    t = np.linspace(0.0, 1.0, 5)
    turns = np.stack([np.linspace(-4.0, 4.0, 5)] * 2, axis=1)
    assert plot_trajectory(t, turns, robot=robot, unit="turns").limit_lines == ()
    # explicit limits in that unit are still drawn
    art = plot_trajectory(t, turns, robot=robot, unit="turns", limits=(-1.0, 1.0))
    assert sorted(float(line.get_ydata()[0]) for line in art.limit_lines) == [-1, -1, 1, 1]


def test_a_single_string_label_names_the_single_curve() -> None:
    # was: "Expected 1 labels, got 2" (the string read letter by letter)
    t = np.linspace(0.0, 1.0, 4)
    art = plot_trajectory(t, np.sin(t), labels="q1")
    assert art.lines[0][0].get_label() == "q1"
    filt = plot_filter(t, None, t[:, None], np.full((4, 1, 1), 0.04), labels="x (m)")
    assert filt.axes[0].get_ylabel() == "x (m)"


def test_signal_plots_in_a_subfigure_name_the_root_figure() -> None:
    # was: TrajectoryArtists.figure a SubFigure (no savefig), though documented a Figure
    fig = plt.figure()
    left, right = fig.subfigures(1, 2)
    t = np.arange(3.0)
    art = plot_trajectory(t, np.zeros((3, 2)), ax=left.add_subplot())
    assert art.figure is fig and isinstance(art.figure, Figure)
    filt = plot_filter(t, None, np.zeros((3, 1)), np.ones((3, 1, 1)), ax=right.add_subplot())
    assert filt.figure is fig


@pytest.mark.usefixtures("no_new_figures")
def test_signal_plots_refuse_a_non_axes_clearly() -> None:
    # was: TypeError "'int' object is not iterable"
    with pytest.raises(ValueError, match="Expected ax to be 1 matplotlib Axes"):
        plot_trajectory(np.arange(3.0), np.zeros((3, 2)), ax=3)


# ---------------------------------------------------------------------------- motion
def _drive_report():
    from robotik.drives import Drive, LinearDrive, Motor, size_drives
    from robotik.trajectories import trapezoidal

    axis = LinearDrive(mass=12.0, viscous=40.0, coulomb=15.0, weight=117.72)
    return size_drives(axis, trapezoidal(0.0, 0.4, v_max=0.5, a_max=2.0),
                       Drive(Motor(0.64, 1.9, 377.0, 4e-5), 2 * np.pi / 0.01, 0.9))


@pytest.mark.parametrize("count", [1, 3])
def test_drive_report_names_the_axes_shape_it_needs(count) -> None:
    # was: numpy's "cannot reshape array of size 3 into shape (2,newaxis)"
    report = _drive_report()
    fig = plt.figure()
    axes = fig.subplots(count) if count > 1 else fig.add_subplot()
    with pytest.raises(ValueError, match=r"Expected ax with shape \(2, 1\) \(2 x 1 Axes\), "
                                         rf"got {count} Axes"):
        plot_drive_report(report, ax=axes)
    art = plot_drive_report(report, ax=plt.figure().subplots(2))  # (2,) is (2, 1)
    np.testing.assert_allclose(art.points[0].get_xydata(),
                               np.stack([report.speed[:, 0], report.torque[:, 0]], axis=1))


def test_tracking_takes_a_single_axes_for_one_joint() -> None:
    # was: TypeError "'Axes' object is not iterable"
    from robotik.control import pd, tracking_study
    from robotik.trajectories import quintic

    robot = planar([0.5, 0.5], masses=[1.0, 1.0])
    ref = quintic([0.0, 0.0], [0.5, -0.5], 0.2)
    study = tracking_study(robot, ref, {"PD": pd(ref, kp=50.0, kd=5.0)})
    ax = plt.figure().add_subplot()
    art = plot_tracking(study, joints=[1], ax=ax)
    assert art.axes == (ax,) and len(plt.get_fignums()) == 1
    line = art.lines["PD"][0]
    np.testing.assert_allclose(line.get_ydata(), 1e3 * study.results["PD"].error[:, 1])
    assert ax.get_ylabel() == "e2 (mrad)"


# ---------------------------------------------------------------------------- animations
def test_animations_in_a_subfigure_play_and_save(tmp_path) -> None:
    # was: AttributeError "'SubFigure' object has no attribute 'get_size_inches'" on save
    fig = plt.figure(figsize=(6, 3))
    left, right = fig.subfigures(1, 2)
    q = np.stack([np.linspace(0.0, 1.0, 3), np.linspace(0.0, -0.5, 3)], axis=1)
    arm = animate_robot(planar([1.0, 0.8]), q, ax=left.add_subplot(projection="3d"))
    s = np.linspace(0.0, 1.0, 3)
    car = animate_vehicle(np.stack([s, s, 0 * s], axis=1), ax=right.add_subplot())
    assert arm.figure is fig and car.figure is fig
    for anim, name in ((arm, "arm.gif"), (car, "car.gif")):
        with Image.open(save_animation(anim, tmp_path / name, dpi=30)) as gif:
            assert gif.n_frames == 3


def test_animation_of_a_trajectory_shows_its_samples_and_times() -> None:
    # (a cross-check, fine before the review) frame k = sample k of the trajectory object
    from robotik.trajectories import quintic

    robot = ur5()
    traj = quintic(np.zeros(6), np.deg2rad([40, -30, 20, 10, 50, 90]), 1.0).resample(0.1)
    anim = animate_robot(robot, traj)
    assert anim.n_frames == traj.t.shape[0] == 11
    F = robot.link_frames(traj.q)
    for k in (0, 4, 10):
        anim.show_frame(k)
        np.testing.assert_allclose(np.stack(anim.robot_artists.links[0].get_data_3d(), axis=1),
                                   F[k, :, :3, 3], atol=1e-12)
        assert anim.time_text.get_text() == f"t = {traj.t[k]:.2f} s"


# ---------------------------------------------------------------------------- style checks
@pytest.mark.usefixtures("no_new_figures")
@pytest.mark.parametrize(("call", "match"), [
    (lambda: plot_robot(ur5(), np.zeros(6), alpha=2.0), r"Expected alpha in \[0, 1\], got 2"),
    (lambda: plot_robot(ur5(), np.zeros(6), linewidth=-1.0), "Expected linewidth > 0"),
    (lambda: plot_ellipsoid(np.zeros(3), np.eye(3), alpha=3.0), r"alpha in \[0, 1\]"),
    (lambda: plot_covariance_ellipse(np.zeros(2), np.eye(2), alpha=-0.5), r"alpha in \[0, 1\]"),
])
def test_bad_alpha_or_linewidth_is_named_before_a_figure(call, match) -> None:
    # was: matplotlib's "alpha (2) is outside 0-1 range" after the figure was made (and
    # a negative linewidth accepted)
    with pytest.raises(ValueError, match=match):
        call()


# ---------------------------------------------------------------------------- ellipses
@pytest.mark.usefixtures("no_new_figures")
def test_ellipses_with_unmatched_batches_name_both_arguments() -> None:
    # was: numpy's "shape mismatch: objects cannot be broadcast to a single shape"
    with pytest.raises(ValueError, match=r"Expected center and matrix with broadcastable "
                                         r"batch shapes, got shapes \(2, 3\) and \(3, 3, 3\)"):
        plot_ellipsoid(np.zeros((2, 3)), np.tile(np.eye(3), (3, 1, 1)))
    with pytest.raises(ValueError, match=r"Expected mean and P with broadcastable batch "
                                         r"shapes, got shapes \(2, 2\) and \(3, 2, 2\)"):
        plot_covariance_ellipse(np.zeros((2, 2)), np.tile(np.eye(2), (3, 1, 1)))


@pytest.mark.usefixtures("no_new_figures")
def test_ellipses_of_an_empty_batch_are_refused() -> None:
    # was: an empty figure, silently
    with pytest.raises(ValueError, match=r"Expected at least one ellipsoid, got center of "
                                         r"shape \(0, 3\)"):
        plot_ellipsoid(np.zeros((0, 3)), np.eye(3))
    with pytest.raises(ValueError, match="Expected at least one ellipse, got mean of shape"):
        plot_covariance_ellipse(np.zeros((0, 2)), np.eye(2))


@pytest.mark.usefixtures("no_new_figures")
@pytest.mark.parametrize("indices", [(0, 1.7), (0, -1), (0, True), 0])
def test_covariance_indices_must_be_two_whole_numbers(indices) -> None:
    # was: (0, 1.7) drew components 0 and 1 silently; a plain 0 gave a TypeError
    with pytest.raises(ValueError, match=r"indices"):
        plot_covariance_ellipse(np.zeros(3), np.diag([1.0, 4.0, 9.0]), indices=indices)


def test_covariance_ellipse_of_other_components_is_that_block() -> None:
    # (a cross-check) indices (0, 2) draw the x-vy block of P: semi-axes 2 sqrt(eig)
    P = np.diag([1.0, 4.0, 9.0])
    art = plot_covariance_ellipse(np.array([1.0, 5.0, 2.0]), P, indices=(0, 2))
    np.testing.assert_allclose(art.semi_axes, [2.0, 6.0])
    e = art.ellipses[0]
    np.testing.assert_allclose(e.get_center(), [1.0, 2.0])
    assert (e.width, e.height) == (12.0, 4.0) and abs(e.angle) == pytest.approx(90.0)


# ---------------------------------------------------------------------------- maps
@pytest.mark.usefixtures("no_new_figures")
@pytest.mark.parametrize(("start", "match"), [
    ((4, 2), r"Expected start as a grid position \(row, col\) on the 3 x 5 map "
             r"\(row in \[-0.5, 2.5\], col in \[-0.5, 4.5\]\), got \(4, 2\)"),
    ((-1, 0), r"got \(-1, 0\)"),
    ([[0, 0], [1, 1]], r"Expected start with shape \(2,\)"),
])
def test_grid_start_off_the_map_or_a_batch_is_refused(start, match) -> None:
    # was: (4, 2) (col, row swapped) drawn outside the map's limits, i.e. not at all; a
    # batch of two starts drawn as one marker at scrambled coordinates
    grid = OccupancyGrid(np.zeros((3, 5), bool), resolution=0.5, origin=(1.0, -2.0))
    with pytest.raises(ValueError, match=match):
        plot_grid(grid, start=start)


def test_grid_markers_on_the_map_border_are_drawn_there() -> None:
    grid = OccupancyGrid(np.zeros((3, 5), bool), resolution=0.5, origin=(1.0, -2.0))
    art = plot_grid(grid, start=(-0.5, -0.5), goal=(2.5, 4.5))
    x0, x1, y0, y1 = art.occupancy.get_extent()
    np.testing.assert_allclose(art.start.get_xydata()[0], [x0, y0])
    np.testing.assert_allclose(art.goal.get_xydata()[0], [x1, y1])


@pytest.mark.usefixtures("no_new_figures")
def test_roadmap_goal_off_the_map_is_refused() -> None:
    grid = OccupancyGrid.from_ascii("........\n..###...\n........")
    prm = PRM(grid, 20, rng=np.random.default_rng(0))
    with pytest.raises(ValueError, match=r"Expected goal as a grid position .* got \(7, 2\)"):
        plot_roadmap(prm, start=(0, 0), goal=(7, 2))


@pytest.mark.parametrize("width", [-1.0, 0.0, np.nan])
def test_plot_parallel_refuses_a_linewidth_that_is_not_positive_before_a_figure(width) -> None:  # type: ignore[no-untyped-def]
    import matplotlib.pyplot as plt

    from robotik.parallel import DeltaRobot
    from robotik.plotting import plot_parallel

    plt.close("all")
    with pytest.raises(ValueError, match="linewidth"):
        plot_parallel(DeltaRobot(0.2, 0.05, 0.3, 0.8), [0.05, -0.02, -0.7], linewidth=width)
    assert plt.get_fignums() == []  # no figure left behind
