"""Range-bearing measurement of point landmarks from a planar pose."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._validation import check_array

from ._angles import wrap_angle

__all__ = ["range_bearing", "range_bearing_jacobian"]

FloatArray = NDArray[np.float64]


def _deltas(state: ArrayLike, landmarks: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
    x = check_array(state, "state", (3,))
    m = check_array(landmarks, "landmarks", (2,))
    try:
        np.broadcast_shapes(x.shape[:-1], m.shape[:-1])
    except ValueError:
        raise ValueError(
            f"Expected state (..., 3) and landmarks (..., 2) with broadcastable batch shapes, "
            f"got {x.shape} and {m.shape}; for a batch of states and m landmarks pass "
            f"state[..., None, :]"
        ) from None
    dx = m[..., 0] - x[..., 0]
    dy = m[..., 1] - x[..., 1]
    return dx, dy, x[..., 2]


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
    dx, dy, theta = _deltas(state, landmarks)
    r = np.hypot(dx, dy)
    if not (r > 0.0).all():
        raise ValueError("Expected landmarks away from the sensor position, got range 0")
    phi = wrap_angle(np.arctan2(dy, dx) - theta)
    return np.stack(np.broadcast_arrays(r, phi), axis=-1)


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
    dx, dy, _ = _deltas(state, landmarks)
    q = dx * dx + dy * dy
    if (q == 0.0).any():
        raise ValueError("Expected landmarks away from the sensor position, got range 0")
    r = np.sqrt(q)
    zero = np.zeros_like(r)
    return np.stack(
        [
            np.stack([-dx / r, -dy / r, zero], axis=-1),
            np.stack([dy / q, -dx / q, zero - 1.0], axis=-1),
        ],
        axis=-2,
    )
