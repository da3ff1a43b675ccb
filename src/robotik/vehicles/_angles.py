"""Angle wrapping."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._validation import all_finite

__all__ = ["wrap_angle"]

_TWO_PI = 2.0 * math.pi


def wrap_angle(angle: ArrayLike) -> NDArray[np.float64]:
    """Wrap angles to the interval (-pi, pi].

    Parameters
    ----------
    angle : array_like, shape (...)
        Angles in radians, any shape.

    Returns
    -------
    wrapped : ndarray, shape (...)
        ``angle + 2 pi k`` with the integer ``k`` that puts it in (-pi, pi]; a 0-d array for a
        scalar input.

    Raises
    ------
    ValueError
        If an angle is infinite (it has no direction; ``np.mod`` would give NaN).

    Notes
    -----
    .. math::

        \\operatorname{wrap}(\\alpha) = \\pi - \\bigl((\\pi - \\alpha) \\bmod 2\\pi\\bigr)

    so that exactly ``pi`` stays ``pi`` and ``-pi`` maps to ``pi``. NaN stays NaN.

    Examples
    --------
    >>> from robotik.vehicles import wrap_angle
    >>> wrap_angle([0.0, 3 * np.pi / 2, -np.pi, np.pi, 7.0]).round(4)
    array([ 0.    , -1.5708,  3.1416,  3.1416,  0.7168])
    """
    a = np.asarray(angle, dtype=np.float64)
    if not all_finite(a) and np.isinf(a).any():
        raise ValueError("Expected finite angles (or NaN for missing ones), got inf")
    return wrapped(a)  # type: ignore[no-any-return]


def wrapped(a: Any) -> Any:
    """``pi - ((pi - a) mod 2 pi)``: :func:`wrap_angle` without the checks, on a float or an
    array (the same formula for both: Python's ``%`` and ``np.mod`` take the sign of the
    divisor)."""
    return math.pi - (math.pi - a) % _TWO_PI
