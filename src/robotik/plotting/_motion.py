"""Motion pictures: drive operating points over the motor envelope, tracking errors."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from numpy.typing import NDArray

from robotik.plotting._style import axes_2d, outside_legend, rows_of_axes, whole_indices

__all__ = ["DriveReportArtists", "TrackingArtists", "plot_drive_report", "plot_tracking"]


@dataclass(frozen=True)
class DriveReportArtists:
    """What :func:`plot_drive_report` drew.

    Attributes
    ----------
    figure : matplotlib.figure.Figure
    axes : ndarray of Axes, shape (2, k)
        Top row: operating points (speed, torque) over the envelope; bottom row: torque
        over time with the rated and peak lines; one column per plotted joint.
    points : tuple of Line2D
        The operating points, one per joint.
    envelopes : tuple of Line2D
        The motors' torque-speed envelopes.
    """

    figure: Figure
    axes: Any
    points: tuple[Line2D, ...]
    envelopes: tuple[Line2D, ...]


@dataclass(frozen=True)
class TrackingArtists:
    """What :func:`plot_tracking` drew.

    Attributes
    ----------
    figure : matplotlib.figure.Figure
    axes : tuple of Axes
        One row per plotted joint (error over time).
    lines : dict of str to tuple of Line2D
        Per controller its curve in each row.
    """

    figure: Figure
    axes: tuple[Axes, ...]
    lines: dict[str, tuple[Line2D, ...]]


def _joints(joints: Sequence[int] | None, n: int) -> list[int]:
    if joints is None:
        return list(range(n))
    out = whole_indices(joints, "joints", n)  # (a bool or 1.7 is no joint index)
    if not out:
        raise ValueError(f"Expected joints as indices in 0..{n - 1}, got {list(joints)}")
    return out


def _envelope_curve(motor: Any) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The peak-torque curve (speeds >= 0, torques) that ``motor.available_torque`` uses.

    Up to ``w_end = min(last envelope speed, max_speed)`` (an envelope may run past the
    speed limit, where no torque is available), then straight down to zero torque.
    """
    if motor.envelope is None:
        w = np.array([0.0, motor.max_speed])
        M = np.array([motor.peak_torque, motor.peak_torque])
    else:
        speeds = np.asarray(motor.envelope[0], dtype=float)
        torques = np.asarray(motor.envelope[1], dtype=float)
        w_end = min(float(speeds[-1]), float(motor.max_speed))
        inside = speeds < w_end
        w = np.append(speeds[inside], w_end)
        M = np.append(torques[inside], np.interp(w_end, speeds, torques))
    return np.append(w, w[-1]), np.append(M, 0.0)


def plot_drive_report(report: Any, *, joints: Sequence[int] | None = None,
                      ax: Any = None) -> DriveReportArtists:
    """Operating points over each motor's torque-speed envelope, and torque over time.

    Parameters
    ----------
    report : DriveReport
        From :func:`robotik.drives.size_drives`.
    joints : sequence of int, optional
        Joint indices (0-based) to plot; all by default.
    ax : array of Axes, shape (2, k), optional
        Where to draw; a new figure when None.

    Returns
    -------
    DriveReportArtists

    Raises
    ------
    ValueError
        For joint indices out of range or axes of the wrong shape.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from robotik.drives import Drive, LinearDrive, Motor, size_drives
    >>> from robotik.trajectories import trapezoidal
    >>> axis = LinearDrive(mass=12.0, viscous=40.0, coulomb=15.0, weight=117.72)
    >>> report = size_drives(axis, trapezoidal(0.0, 0.4, v_max=0.5, a_max=2.0),
    ...                      Drive(Motor(0.64, 1.9, 377.0, 4e-5), 2 * np.pi / 0.01, 0.9))
    >>> art = plot_drive_report(report)
    >>> art.axes.shape, len(art.points)
    ((2, 1), 1)
    >>> plt.close("all")
    """
    cols = _joints(joints, len(report.drives))
    k = len(cols)
    if ax is None:
        fig, axs = plt.subplots(2, k, figsize=(3.4 * k + 1.0, 6.0), squeeze=False,
                                layout="constrained")
    else:
        given = np.asarray(ax, dtype=object)
        if given.size != 2 * k:  # (a reshape would fail with numpy's own message)
            raise ValueError(f"Expected ax with shape (2, {k}) (2 x {k} Axes), got "
                             f"{given.size} Axes of shape {given.shape}")
        axs = given.reshape(2, k)
        for a in axs.flat:
            axes_2d(a)  # a clear error for a 3-D (or no) axes
        # the root figure (also for axes in a subfigure), which savefig needs
        fig = axs[0, 0].get_figure(root=True)
    points, envelopes = [], []
    for c, j in enumerate(cols):
        m = report.drives[j].motor
        w, M = report.speed[:, j], report.torque[:, j]
        top, bottom = axs[0, c], axs[1, c]
        ew, em = _envelope_curve(m)
        (env,) = top.plot(np.concatenate([-ew[::-1], ew]), np.concatenate([em[::-1], em]),
                          color="k", label="envelope (peak)")
        top.plot(np.concatenate([-ew[::-1], ew]), -np.concatenate([em[::-1], em]), color="k")
        top.axhline(m.rated_torque, color="tab:green", ls="--", lw=1, label="rated")
        top.axhline(-m.rated_torque, color="tab:green", ls="--", lw=1)
        colour = "tab:blue" if report.ok[j] else "tab:red"
        (pts,) = top.plot(w, M, ".", ms=2, color=colour, label="operating points")
        top.set_title(f"{report.names[j]}: {'ok' if report.ok[j] else 'FAILS'} "
                      f"(margin {report.margin[j]:.2f})")
        top.set_xlabel("motor speed (rad/s)")
        top.set_ylabel("motor torque (N m)")
        top.grid(True, alpha=0.3)
        bottom.plot(report.t, M, color=colour, label="torque")
        for value, style, label in ((m.rated_torque, "--", "rated"),
                                    (m.peak_torque, ":", "peak")):
            bottom.axhline(value, color="k", ls=style, lw=1, label=label)
            bottom.axhline(-value, color="k", ls=style, lw=1)
        bottom.axhline(report.rms_torque[j], color="tab:orange", lw=1, label="RMS")
        bottom.set_xlabel("t (s)")
        bottom.set_ylabel("motor torque (N m)")
        bottom.grid(True, alpha=0.3)
        points.append(pts)
        envelopes.append(env)
    outside_legend(axs[0, -1])
    outside_legend(axs[1, -1])
    return DriveReportArtists(fig, axs, tuple(points), tuple(envelopes))


def plot_tracking(study: Any, *, joints: Sequence[int] | None = None,
                  ax: Any = None) -> TrackingArtists:
    """Tracking error over time of every controller of a study, one row per joint.

    Parameters
    ----------
    study : TrackingStudy
        From :func:`robotik.control.tracking_study`.
    joints : sequence of int, optional
        Joint indices (0-based); all by default.
    ax : Axes or sequence of Axes, optional
        One per plotted joint (a single Axes for one joint); a new figure when None.

    Returns
    -------
    TrackingArtists

    Raises
    ------
    ValueError
        For joint indices out of range or the wrong number of axes.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from robotik.control import pd, tracking_study
    >>> from robotik.models import planar
    >>> from robotik.trajectories import quintic
    >>> robot = planar([0.5, 0.5], masses=[1.0, 1.0])
    >>> ref = quintic([0.0, 0.0], [0.5, -0.5], 0.2)
    >>> study = tracking_study(robot, ref, {"PD": pd(ref, kp=50.0, kd=5.0)})
    >>> art = plot_tracking(study)
    >>> len(art.axes), list(art.lines)
    (2, ['PD'])
    >>> plt.close("all")
    """
    n = study.trajectory.n_joints
    rows = _joints(joints, n)
    # one 2-D axes per row (a single Axes for one joint), as in plot_trajectory
    fig, ax_list = rows_of_axes(ax, len(rows), (6.5, 1.2 + 1.8 * len(rows)))
    lines: dict[str, tuple[Line2D, ...]] = {}
    unit = getattr(study, "unit", lambda j: "mrad")  # mm for prismatic joints (x 1e3 both)
    for name, r in study.results.items():
        row = []
        for a, j in zip(ax_list, rows, strict=True):
            (line,) = a.plot(r.simulation.t, 1e3 * r.error[:, j],
                             label=f"{name} (RMS {1e3 * r.rms_error[j]:.3g} {unit(j)})")
            row.append(line)
        lines[name] = tuple(row)
    for a, j in zip(ax_list, rows, strict=True):
        a.set_ylabel(f"e{j + 1} ({unit(j)})")
        a.grid(True, alpha=0.3)
        outside_legend(a)
    ax_list[-1].set_xlabel("t (s)")
    ax_list[0].set_title("tracking error q_ref - q")
    return TrackingArtists(fig, ax_list, lines)
