"""Shared styling: new axes, axis labels with units, equal scaling, legends.

Every plotting function creates its axes through :func:`axes_3d` or :func:`axes_2d` (so a
figure appears inline in Jupyter and nothing is shown on its own: no ``plt.show()``), labels
its axes with units and, where geometry is drawn, scales the axes equally with
:func:`set_axes_equal`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, cast

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from mpl_toolkits.mplot3d import Axes3D
from numpy.typing import ArrayLike, NDArray

from robotik._validation import check_array, check_count, check_scalar

__all__ = [
    "AXIS_COLORS",
    "axes_2d",
    "axes_3d",
    "check_alpha",
    "check_count",
    "check_time",
    "finish_legend",
    "has_layout",
    "include_points",
    "label_axes",
    "outside_legend",
    "rows_of_axes",
    "set_axes_equal",
    "whole_indices",
]

FloatArray = NDArray[np.float64]

#: colours of a frame triad's x, y and z axes (red, green, blue)
AXIS_COLORS: tuple[str, str, str] = ("#d62728", "#2ca02c", "#1f77b4")

#: default figure sizes in inches (small enough for notebooks and the docs gallery)
FIGSIZE_2D: tuple[float, float] = (6.0, 4.5)
FIGSIZE_3D: tuple[float, float] = (6.0, 5.5)


def _check_axes(ax: Any) -> None:
    if not isinstance(ax, Axes):
        raise ValueError(f"Expected ax to be a matplotlib Axes, got {type(ax).__name__}")


def check_alpha(alpha: Any) -> float:
    """``alpha`` as a float in [0, 1] (checked before a figure is made, so none is left).

    Examples
    --------
    >>> check_alpha(0.5)
    0.5
    >>> check_alpha(2)
    Traceback (most recent call last):
    ...
    ValueError: Expected alpha in [0, 1], got 2
    """
    value = check_scalar(alpha, "alpha")
    if not 0.0 <= value <= 1.0:
        raise ValueError(f"Expected alpha in [0, 1], got {alpha}")
    return value


def axes_3d(ax: Axes | None, figsize: tuple[float, float] | None = None) -> Axes3D:
    """Return ``ax`` (which must be 3-D), or the 3-D axes of a new figure when None."""
    if ax is None:
        fig = plt.figure(figsize=figsize or FIGSIZE_3D)
        return cast(Axes3D, fig.add_subplot(projection="3d"))
    _check_axes(ax)
    if not isinstance(ax, Axes3D):
        raise ValueError("Expected ax to be a 3-D axes (add_subplot(projection='3d')), "
                         "got a 2-D axes")
    return ax


def axes_2d(ax: Axes | None, figsize: tuple[float, float] | None = None) -> Axes:
    """Return ``ax`` (which must be 2-D), or the axes of a new figure when None."""
    if ax is None:
        # constrained layout keeps a legend or colour bar outside the axes on the page
        fig = plt.figure(figsize=figsize or FIGSIZE_2D, layout="constrained")
        return fig.add_subplot()
    _check_axes(ax)
    if isinstance(ax, Axes3D):
        raise ValueError("Expected ax to be a 2-D axes, got a 3-D axes")
    return ax


def label_axes(ax: Axes, unit: str = "m", names: Sequence[str] = ("x", "y", "z")) -> None:
    """Label the axes ``x (m)``, ``y (m)`` (and ``z (m)`` on 3-D axes)."""
    suffix = f" ({unit})" if unit else ""
    ax.set_xlabel(f"{names[0]}{suffix}")
    ax.set_ylabel(f"{names[1]}{suffix}")
    if isinstance(ax, Axes3D):
        ax.set_zlabel(f"{names[2]}{suffix}")


def set_axes_equal(ax: Axes, points: ArrayLike | None = None, *, margin: float = 0.05) -> None:
    """Scale the axes equally, so that lengths and angles look right.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        2-D or 3-D axes.
    points : array_like, shape (..., 2) or (..., 3), optional
        Points that must be visible; by default the current axis limits are kept and
        widened to a cube (3-D) or the aspect is set to equal (2-D).
    margin : float
        Extra space around ``points`` as a fraction of their extent.

    Raises
    ------
    ValueError
        If ``points`` do not have 3 columns (3-D axes) or 2 columns (2-D axes). Non-finite
        points (e.g. missing solutions) are skipped.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> ax = plt.figure().add_subplot(projection="3d")
    >>> set_axes_equal(ax, [[0, 0, 0], [2, 1, 0.5]])
    >>> x0, x1 = ax.get_xlim3d(); z0, z1 = ax.get_zlim3d()
    >>> bool(np.isclose(x1 - x0, z1 - z0))
    True
    >>> plt.close("all")
    """
    if isinstance(ax, Axes3D):
        if points is None:
            lo = np.array([ax.get_xlim3d()[0], ax.get_ylim3d()[0], ax.get_zlim3d()[0]])
            hi = np.array([ax.get_xlim3d()[1], ax.get_ylim3d()[1], ax.get_zlim3d()[1]])
        else:
            p = check_array(points, "points", (3,), finite=False).reshape(-1, 3)
            p = p[np.all(np.isfinite(p), axis=1)]
            if p.size == 0:
                return
            lo, hi = p.min(axis=0), p.max(axis=0)
        centre = 0.5 * (lo + hi)
        half = 0.5 * float(np.max(hi - lo)) * (1.0 + 2.0 * margin)
        if half <= 0.0:
            half = 0.5
        ax.set_xlim3d(centre[0] - half, centre[0] + half)
        ax.set_ylim3d(centre[1] - half, centre[1] + half)
        ax.set_zlim3d(centre[2] - half, centre[2] + half)
        ax.set_box_aspect((1.0, 1.0, 1.0))
        return
    if points is not None:
        p = check_array(points, "points", (2,), finite=False).reshape(-1, 2)
        p = p[np.all(np.isfinite(p), axis=1)]
        if p.size:
            lo, hi = p.min(axis=0), p.max(axis=0)
            pad = margin * np.maximum(hi - lo, 1e-9)
            ax.update_datalim(np.array([lo - pad, hi + pad]))
            ax.autoscale_view()
    ax.set_aspect("equal", adjustable="datalim")


def include_points(ax: Axes, points: ArrayLike, *, fresh: bool) -> None:
    """Widen a 3-D axes' limits to include ``points`` and keep the scaling equal.

    ``fresh`` is True when the axes had no data before (then the limits fit ``points``).
    """
    p = np.asarray(points, dtype=float).reshape(-1, 3)
    if not fresh:
        a3: Any = ax
        lo = np.array([a3.get_xlim3d()[0], a3.get_ylim3d()[0], a3.get_zlim3d()[0]])
        hi = np.array([a3.get_xlim3d()[1], a3.get_ylim3d()[1], a3.get_zlim3d()[1]])
        p = np.vstack([p, lo, hi])
    set_axes_equal(ax, p, margin=0.05 if fresh else 0.0)


def finish_legend(ax: Axes, **kwargs: Any) -> None:
    """Add a legend when some artist on ``ax`` has a label (none otherwise)."""
    _, labels = ax.get_legend_handles_labels()
    if labels:
        ax.legend(**{"loc": "best", "fontsize": "small", **kwargs})


def outside_legend(ax: Axes) -> None:
    """A legend right of the axes, where it covers nothing (on a map every place is data).

    Only when the figure has a layout engine (the figures made here are constrained) that
    makes room for it; on a plain figure the legend would leave the page, so it stays inside.
    """
    if has_layout(ax):
        finish_legend(ax, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    else:
        finish_legend(ax)


def has_layout(ax: Axes) -> bool:
    """Whether the figure of ``ax`` has a layout engine (constrained or tight)."""
    fig = ax.get_figure(root=True)
    return fig is not None and fig.get_layout_engine() is not None


def rows_of_axes(ax: Axes | Sequence[Axes] | None, rows: int, figsize: tuple[float, float],
                 ) -> tuple[Figure, tuple[Axes, ...]]:
    """The figure and ``rows`` 2-D axes stacked over a shared time axis: new ones, or the
    caller's ``ax`` (checked: that many 2-D matplotlib Axes)."""
    if ax is None:
        fig, axs = plt.subplots(rows, 1, sharex=True, squeeze=False, figsize=figsize,
                                layout="constrained")
        return fig, tuple(axs[:, 0])
    try:
        axes = (ax,) if isinstance(ax, Axes) else tuple(ax)
    except TypeError:  # (not a sequence)
        raise ValueError(f"Expected ax to be {rows} matplotlib Axes (one per row), "
                         f"got {type(ax).__name__}") from None
    if len(axes) != rows or not all(isinstance(a, Axes) for a in axes):
        raise ValueError(f"Expected ax to be {rows} matplotlib Axes (one per row), "
                         f"got {len(axes)}")
    for a in axes:
        axes_2d(a)  # signals over time need 2-D axes: a clear error for a 3-D one
    # the root figure (also for axes in a subfigure), which savefig and animations need
    fig = cast(Figure, axes[0].get_figure(root=True))
    return fig, axes


def whole_indices(values: Sequence[int], name: str, n: int) -> list[int]:
    """Whole numbers in [0, n) (no bools, no 1.7 read as 1), e.g. state components.

    Examples
    --------
    >>> whole_indices([0, 2.0], "states", 3)
    [0, 2]
    >>> whole_indices([0, 1.7], "states", 3)
    Traceback (most recent call last):
    ...
    ValueError: Expected states in [0, 3) (whole numbers), got [0, 1.7]
    """
    items = list(values)
    try:
        out = [check_count(i, name, 0) for i in items]
    except ValueError:
        out = [-1]
    if any(i >= n or i < 0 for i in out):
        raise ValueError(f"Expected {name} in [0, {n}) (whole numbers), got {items}")
    return out


def check_time(t: ArrayLike) -> FloatArray:
    """Sample times ``t`` (s): 1-D, finite and non-decreasing."""
    ta = check_array(t, "t", (None,), batch=False)
    if ta.size and np.any(np.diff(ta) < 0):
        raise ValueError("Expected t to be non-decreasing")
    return ta
