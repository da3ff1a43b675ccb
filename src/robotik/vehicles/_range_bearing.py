"""Range-bearing measurement of point landmarks from a planar pose."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._columns import ARRAY, FLOAT, Column, Ops
from robotik._validation import all_finite, check_array

from ._angles import wrapped

__all__ = ["range_bearing", "range_bearing_jacobian"]

FloatArray = NDArray[np.float64]


_AT_SENSOR = "Expected landmarks away from the sensor position, got range 0"

#: up to this many (pose, landmark) pairs of one pose and several landmarks (or one
#: landmark and several poses), the kernels run on Python floats pair by pair: an EKF's
#: measurement of a few landmarks costs a few microseconds instead of a few numpy calls each
_FEW = 16


def _range_bearing(ops: Ops, x: Column, y: Column, theta: Column, mx: Column, my: Column
                   ) -> list[Column]:
    """``[r, phi]`` of a landmark ``(mx, my)`` seen from the pose ``(x, y, theta)``."""
    dx, dy = mx - x, my - y
    return [ops.hypot(dx, dy), wrapped(ops.atan2(dy, dx) - theta)]


def _jacobian(ops: Ops, x: Column, y: Column, theta: Column, mx: Column, my: Column
              ) -> list[Column]:
    """The 6 entries (row-major) of ``d (r, phi) / d (x, y, theta)``; ``ops`` unused (the
    same signature as :func:`_range_bearing`)."""
    dx, dy = mx - x, my - y
    q = dx * dx + dy * dy
    r = q**0.5
    return [-dx / r, -dy / r, 0.0, dy / q, -dx / q, -1.0]


def _measure(kernel: Callable[..., list[Column]], state: ArrayLike, landmarks: ArrayLike,
             n_out: int) -> tuple[FloatArray, tuple[int, ...]]:
    """Run ``kernel`` on every (pose, landmark) pair: its entries, one row per pair (to be
    reshaped to ``batch + item`` by the caller), and the broadcast batch shape."""
    x = check_array(state, "state", (3,))
    m = check_array(landmarks, "landmarks", (2,))
    try:
        if x.size == 3 and x.ndim <= m.ndim and m.size <= 2 * _FEW:  # one pose, few marks
            pose = x.ravel().tolist()
            rows = [kernel(FLOAT, *pose, *mark) for mark in m.reshape(-1, 2).tolist()]
            return np.array(rows, dtype=np.float64).reshape(-1, n_out), m.shape[:-1]
        if m.size == 2 and m.ndim <= x.ndim and x.size <= 3 * _FEW:  # one mark, few poses
            mark = m.ravel().tolist()
            rows = [kernel(FLOAT, *pose, *mark) for pose in x.reshape(-1, 3).tolist()]
            return np.array(rows, dtype=np.float64).reshape(-1, n_out), x.shape[:-1]
    except ZeroDivisionError:  # (the Jacobian at range 0, on floats)
        raise ValueError(_AT_SENSOR) from None
    try:
        batch = np.broadcast_shapes(x.shape[:-1], m.shape[:-1])
    except ValueError:
        raise ValueError(
            f"Expected state (..., 3) and landmarks (..., 2) with broadcastable batch shapes, "
            f"got {x.shape} and {m.shape}; for a batch of states and m landmarks pass "
            f"state[..., None, :]"
        ) from None
    with np.errstate(divide="ignore", invalid="ignore"):  # (range 0: the caller raises)
        entries = kernel(ARRAY, x[..., 0], x[..., 1], x[..., 2], m[..., 0], m[..., 1])
    out = np.empty((*batch, n_out))
    for i, e in enumerate(entries):
        out[..., i] = e
    return out, batch


def range_bearing(state: ArrayLike, landmarks: ArrayLike) -> FloatArray:
    """Range and bearing of landmarks seen from a pose.

    Parameters
    ----------
    state : array_like, shape (..., 3)
        Pose ``(x, y, theta)`` of the sensor (m, m, rad).
    landmarks : array_like, shape (..., 2)
        Landmark positions ``(x, y)`` in the world frame; broadcast against ``state[..., :2]``
        (a single pose and ``m`` landmarks: shapes (3,) and (m, 2)).

    Returns
    -------
    z : ndarray, shape (..., 2)
        ``(range, bearing)``; the bearing is measured from the heading, counter-clockwise,
        wrapped to (-pi, pi].

    Raises
    ------
    ValueError
        On wrong trailing shapes, non-broadcastable batches or non-finite values, and if a
        landmark coincides with the sensor position (range 0: the bearing is undefined).

    Notes
    -----
    With :math:`\\Delta x = x_L - x,\\ \\Delta y = y_L - y`:

    .. math::

        r = \\sqrt{\\Delta x^2 + \\Delta y^2}, \\qquad
        \\phi = \\operatorname{wrap}(\\operatorname{atan2}(\\Delta y, \\Delta x) - \\theta)

    Examples
    --------
    >>> from robotik.vehicles import range_bearing
    >>> range_bearing([0.0, 0.0, np.pi / 2], [[3.0, 4.0], [0.0, 2.0]]).round(4)
    array([[ 5.    , -0.6435],
           [ 2.    ,  0.    ]])
    """
    z, batch = _measure(_range_bearing, state, landmarks, 2)
    if not (z[..., 0] > 0.0).all():
        raise ValueError(_AT_SENSOR)
    return z.reshape(*batch, 2)


def range_bearing_jacobian(state: ArrayLike, landmarks: ArrayLike) -> FloatArray:
    """Jacobian of :func:`range_bearing` with respect to the pose.

    Parameters
    ----------
    state : array_like, shape (..., 3)
        Pose ``(x, y, theta)``.
    landmarks : array_like, shape (..., 2)
        Landmark positions, broadcast as in :func:`range_bearing`.

    Returns
    -------
    H : ndarray, shape (..., 2, 3)
        ``d (range, bearing) / d (x, y, theta)`` (the EKF's :math:`\\underline{H}`).

    Raises
    ------
    ValueError
        If a landmark coincides with the sensor position (range 0: the bearing is undefined).

    Notes
    -----
    .. math::

        H = \\begin{bmatrix} -\\Delta x / r & -\\Delta y / r & 0 \\\\
                             \\Delta y / r^2 & -\\Delta x / r^2 & -1 \\end{bmatrix}

    Examples
    --------
    >>> from robotik.vehicles import range_bearing_jacobian
    >>> range_bearing_jacobian([0.0, 0.0, 0.0], [2.0, 0.0])
    array([[-1. , -0. ,  0. ],
           [ 0. , -0.5, -1. ]])
    """
    H, batch = _measure(_jacobian, state, landmarks, 6)
    # (inputs are finite: a non-finite entry means q = 0, a landmark at the sensor position)
    if not all_finite(H):
        raise ValueError(_AT_SENSOR)
    return H.reshape(*batch, 2, 3)
