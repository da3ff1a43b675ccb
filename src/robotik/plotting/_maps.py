"""Maps: occupancy grids with cost fields and paths, roadmaps, trees, Bug traces, vehicles.

Maps are drawn in world coordinates ``(x, y)`` in metres, with the conventions of
:class:`robotik.mobile.OccupancyGrid`: cell ``(row, col)`` is the square of side
``resolution`` centred on ``x = origin_x + col * resolution``, ``y = origin_y + row *
resolution``, so rows grow upwards (``origin="lower"``). Start, goal and raw path arrays are
grid positions ``(row, col)``, as the planners take them; result objects carry their own
world points. The data objects are used by their attributes (duck typing), so this module
does not import :mod:`robotik.mobile`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.colorbar import Colorbar
from matplotlib.image import AxesImage
from matplotlib.lines import Line2D
from matplotlib.patches import Polygon
from numpy.typing import ArrayLike, NDArray

from robotik._validation import check_array, check_scalar
from robotik.plotting._style import (
    axes_2d,
    has_layout,
    label_axes,
    outside_legend,
    set_axes_equal,
)

__all__ = [
    "GridArtists",
    "VehicleArtists",
    "draw_marker",
    "draw_path",
    "grid_extent",
    "marker_point",
    "path_points",
    "plot_grid",
    "plot_vehicle",
    "vehicle_outline",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class GridArtists:
    """What :func:`plot_grid` drew.

    Attributes
    ----------
    occupancy : AxesImage
        The map: image data 1 for occupied, 0 for free cells (rows upwards).
    cost : AxesImage or None
        The cost field (masked where it is ``inf``), with ``colorbar``.
    colorbar : Colorbar or None
    path : Line2D or None
        The path through its world points.
    start, goal : Line2D or None
        Start and goal markers.
    ax : matplotlib.axes.Axes
        The axes drawn on, to continue drawing there (e.g. ``plot_grid(grid).ax``).
    """

    occupancy: AxesImage
    cost: AxesImage | None
    colorbar: Colorbar | None
    path: Line2D | None
    start: Line2D | None
    goal: Line2D | None
    ax: Axes


@dataclass(frozen=True)
class VehicleArtists:
    """What :func:`plot_vehicle` drew.

    Attributes
    ----------
    patches : list of matplotlib.patches.Polygon
        One outline per pose (batch flattened in C order), corners from
        :func:`vehicle_outline`.
    poses : ndarray, shape (..., 3)
        The drawn poses ``(x, y, theta)``.
    ax : matplotlib.axes.Axes
        The axes drawn on, to continue drawing there (e.g. ``plot_vehicle(pose).ax``).
    """

    patches: list[Polygon]
    poses: FloatArray
    ax: Axes


def _check_grid(grid: Any) -> tuple[NDArray[np.bool_], float, FloatArray]:
    occ = getattr(grid, "occupied", None)
    if occ is None or not hasattr(grid, "resolution") or not hasattr(grid, "origin"):
        raise ValueError(f"Expected an OccupancyGrid, got {type(grid).__name__}")
    occ = np.asarray(occ, dtype=bool)
    return occ, float(grid.resolution), np.asarray(grid.origin, dtype=float)


def grid_extent(grid: Any) -> tuple[float, float, float, float]:
    """World extent ``(x_min, x_max, y_min, y_max)`` of the map's cells (their outer edges).

    Examples
    --------
    >>> from robotik.mobile import OccupancyGrid
    >>> grid_extent(OccupancyGrid(np.zeros((2, 3), bool), resolution=0.5, origin=(1, 0)))
    (0.75, 2.25, -0.25, 0.75)
    """
    occ, res, origin = _check_grid(grid)
    n_rows, n_cols = occ.shape
    x0, y0 = origin - 0.5 * res
    return (float(x0), float(x0 + n_cols * res), float(y0), float(y0 + n_rows * res))


def _world_from_grid(grid: Any, positions: ArrayLike, name: str) -> FloatArray:
    p = check_array(positions, name, (2,))
    _, res, origin = _check_grid(grid)
    return origin + res * p[..., ::-1]


def marker_point(grid: Any, position: ArrayLike, name: str) -> FloatArray:
    """World point (2,) of a start or goal grid position ``(row, col)`` on the map.

    A position off the map (e.g. ``(col, row)`` given for ``(row, col)``) would be drawn
    outside the map's limits, that is not at all, so it is refused.

    Examples
    --------
    >>> from robotik.mobile import OccupancyGrid
    >>> grid = OccupancyGrid(np.zeros((2, 3), bool), resolution=0.5, origin=(1, 0))
    >>> marker_point(grid, (1, 2), "goal")
    array([2. , 0.5])
    >>> marker_point(grid, (2, 1), "goal")
    Traceback (most recent call last):
    ...
    ValueError: Expected goal as a grid position (row, col) on the 2 x 3 map ...
    """
    p = check_array(position, name, (2,), batch=False)
    _check_on_map(grid, p, f"{name} as a grid position")
    return _world_from_grid(grid, p, name)


def _check_on_map(grid: Any, positions: FloatArray, what: str) -> None:
    """Refuse grid positions ``(row, col)`` (..., 2) off the map (drawn, they would not show)."""
    occ, _, _ = _check_grid(grid)
    hi = np.array(occ.shape) - 0.5
    off = np.flatnonzero(np.any((positions < -0.5) | (positions > hi), axis=-1).reshape(-1))
    if off.size:
        p = positions.reshape(-1, 2)[off[0]]
        where = f" at waypoint {off[0]}" if positions.ndim > 1 else ""
        raise ValueError(f"Expected {what} (row, col) on the "
                         f"{occ.shape[0]} x {occ.shape[1]} map (row in [-0.5, {hi[0]:g}], "
                         f"col in [-0.5, {hi[1]:g}]), got ({p[0]:g}, {p[1]:g}){where}")


def path_points(path: Any, grid: Any = None) -> FloatArray:
    """World points (k, 2) of a path: a ``Path``'s ``points``, or grid positions via ``grid``.

    Without ``grid``, a raw array is taken as world points ``(x, y)`` already; with it,
    grid positions off the map are refused (as in :func:`marker_point`).
    """
    if hasattr(path, "points"):
        return check_array(path.points, "path.points", (2,))
    if grid is not None:
        cells = check_array(path, "path", (2,))
        _check_on_map(grid, cells, "path as grid positions")  # e.g. (x, y) given instead
        return _world_from_grid(grid, cells, "path")
    return check_array(path, "path", (2,))


def draw_marker(ax: Axes, p: FloatArray, kind: str) -> Line2D:
    """The start (green circle) or goal (red star) marker at world point ``p``."""
    style = {"start": ("o", "tab:green", 9), "goal": ("*", "tab:red", 14)}[kind]
    (mk,) = ax.plot(p[0], p[1], style[0], color=style[1], markersize=style[2],
                    markeredgecolor="k", label=kind, zorder=7)
    return mk


def draw_path(ax: Axes, path: Any, grid: Any, label: str = "path") -> Line2D:
    """A planned path (red) through its world points (see :func:`path_points`)."""
    pts = path_points(path, grid)
    (line,) = ax.plot(pts[:, 0], pts[:, 1], "-", color="tab:red", linewidth=2.0, label=label,
                      zorder=6)
    return line


def plot_grid(
    grid: Any,
    *,
    path: Any = None,
    start: ArrayLike | None = None,
    goal: ArrayLike | None = None,
    cost: ArrayLike | None = None,
    ax: Axes | None = None,
    cmap: str = "viridis",
    colorbar: bool = True,
    path_label: str = "path",
) -> GridArtists:
    """Draw an occupancy grid in world coordinates, with an optional cost field and path.

    Parameters
    ----------
    grid : OccupancyGrid
        The map (``occupied``, ``resolution``, ``origin``).
    path : Path or array_like, shape (k, 2), optional
        A planner's ``Path`` (its world ``points`` are drawn) or grid positions
        ``(row, col)``.
    start, goal : array_like, shape (2,), optional
        Grid positions ``(row, col)`` (as given to the planners); a green circle and a red
        star.
    cost : array_like, shape (n_rows, n_cols), optional
        A cost field on the cells, e.g. :func:`robotik.mobile.distance_transform`; drawn as
        a colour map with a colour bar, ``inf`` cells (obstacles, unreachable) left out:
        obstacles stay black, unreachable free cells white.
    ax : matplotlib.axes.Axes, optional
        2-D axes; a new figure when None.
    cmap : str
        Colour map of the cost field.
    colorbar : bool
        Add a colour bar for the cost field.
    path_label : str
        Legend entry of the path.

    Returns
    -------
    GridArtists
        The occupancy image, the cost image and colour bar, path, start and goal artists.

    Raises
    ------
    ValueError
        If ``grid`` is not a grid, ``cost`` does not have the map's shape or has NaN,
        ``start`` or ``goal`` is not one grid position on the map, or a raw ``path`` leaves
        the map.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> from robotik.mobile import OccupancyGrid, distance_transform
    >>> grid = OccupancyGrid.from_ascii('''
    ... ....
    ... .##.
    ... ....
    ... ''')
    >>> D = distance_transform(grid, (0, 0))
    >>> art = plot_grid(grid, cost=D, start=(2, 3), goal=(0, 0))
    >>> bool(np.array_equal(art.cost.get_array().filled(np.inf), D))
    True
    >>> plt.close("all")
    """
    occ, _, _ = _check_grid(grid)
    extent = grid_extent(grid)
    # everything is checked before a figure is made: a bad call leaves no empty figure
    C = None
    if cost is not None:
        C = check_array(cost, "cost", occ.shape, batch=False, finite=False)
        if np.any(np.isnan(C)):
            raise ValueError("Expected cost without NaN (use inf for unreachable cells)")
    path_xy = None if path is None else path_points(path, grid)
    start_xy = None if start is None else marker_point(grid, start, "start")
    goal_xy = None if goal is None else marker_point(grid, goal, "goal")
    ax = axes_2d(ax)
    occupancy = ax.imshow(occ.astype(float), origin="lower", extent=extent, cmap="gray_r",
                          vmin=0.0, vmax=1.0, interpolation="nearest", zorder=1)
    cost_image, bar = None, None
    if C is not None:
        masked = np.ma.masked_invalid(C)
        cost_image = ax.imshow(masked, origin="lower", extent=extent, cmap=cmap,
                               interpolation="nearest", zorder=2)
        # obstacles stay black on top of the cost colours
        overlay = np.ma.masked_where(~occ, occ.astype(float))
        ax.imshow(overlay, origin="lower", extent=extent, cmap="gray_r", vmin=0.0, vmax=1.0,
                  interpolation="nearest", zorder=3)
        if colorbar:
            # with a layout engine the legend goes right of the map and the bar below it
            where: dict[str, Any] = ({"location": "bottom", "shrink": 0.8, "aspect": 40}
                                     if has_layout(ax) else {"location": "right",
                                                             "shrink": 0.85})
            bar = ax.figure.colorbar(cost_image, ax=ax, label="cost to goal (cells)", **where)
    path_line = None if path_xy is None else draw_path(ax, path_xy, None, path_label)
    start_mk = None if start_xy is None else draw_marker(ax, start_xy, "start")
    goal_mk = None if goal_xy is None else draw_marker(ax, goal_xy, "goal")
    ax.set_xlim(extent[0], extent[1])
    ax.set_ylim(extent[2], extent[3])
    ax.set_aspect("equal")
    label_axes(ax)
    outside_legend(ax)
    return GridArtists(occupancy, cost_image, bar, path_line, start_mk, goal_mk, ax)


def vehicle_outline(pose: ArrayLike, length: float) -> FloatArray:
    """Corners (4, 2) of a pointed vehicle outline of ``length`` at pose ``(x, y, theta)``.

    The nose is at ``(x, y) + 0.6 length (cos theta, sin theta)``; the reference point
    ``(x, y)`` (e.g. the rear axle's centre) lies inside the outline.
    """
    x, y, th = (float(v) for v in np.asarray(pose, dtype=float)[:3])
    body = length * np.array([[0.6, 0.0], [-0.4, 0.3], [-0.2, 0.0], [-0.4, -0.3]])
    c, s = np.cos(th), np.sin(th)
    return np.asarray(body @ np.array([[c, s], [-s, c]]) + [x, y])


def plot_vehicle(
    pose: ArrayLike,
    *,
    ax: Axes | None = None,
    size: float = 0.5,
    color: Any = "tab:orange",
    label: str | None = None,
) -> VehicleArtists:
    """Draw vehicles as pointed outlines at poses ``(x, y, theta)``.

    Parameters
    ----------
    pose : array_like, shape (..., 3)
        Position (m) and heading theta (rad, from the x axis, counter-clockwise).
    ax : matplotlib.axes.Axes, optional
        2-D axes; a new figure when None.
    size : float
        Vehicle length in m (> 0).
    color : optional
        Fill colour.
    label : str, optional
        Legend label (first vehicle).

    Returns
    -------
    VehicleArtists
        One outline per pose (``patches``); the nose of each is at
        ``(x, y) + 0.6 size (cos, sin)``.

    Raises
    ------
    ValueError
        If ``pose`` is not (..., 3) and finite, or ``size`` is not positive.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> art = plot_vehicle([1.0, 2.0, np.pi / 2], size=1.0)
    >>> np.round(art.patches[0].get_xy()[0], 6)    # the nose points along +y
    array([1. , 2.6])
    >>> plt.close("all")
    """
    poses = check_array(pose, "pose", (3,))
    P = poses.reshape(-1, 3)
    length = check_scalar(size, "size", positive=True)
    ax = axes_2d(ax)
    patches = []
    for k, p in enumerate(P):
        patch = Polygon(vehicle_outline(p, length), closed=True, facecolor=color, edgecolor="k",
                        linewidth=1.0, zorder=5, label=label if (label and k == 0) else None)
        ax.add_patch(patch)
        patches.append(patch)
    pad = np.array([length, length])
    set_axes_equal(ax, np.concatenate([P[:, :2] - pad, P[:, :2] + pad]))
    label_axes(ax)
    return VehicleArtists(patches, poses, ax)

