"""Angle wrapping."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._validation import all_finite, check_array

__all__ = ["wrap_angle"]

_TWO_PI = 2.0 * math.pi
#: arrays up to this size are searched for a modulo that rounded to 2 pi as a Python list
#: (see :func:`wrapped`), longer ones with numpy
_SHORT = 32


def wrap_angle(angle: ArrayLike) -> NDArray[np.float64]:
    """Wrap angles to the interval (-pi, pi].

    Parameters
    ----------
    angle : array_like, shape (...)
        Angles in radians, any shape.

    Returns
    -------
    wrapped : ndarray, shape (...)
        ``angle + 2 pi k`` with the integer ``k`` that puts it in (-pi, pi]; a numpy float64
        scalar for a scalar input.

    Raises
    ------
    ValueError
        If an angle is infinite (it has no direction; ``np.mod`` would give NaN), or if
        ``angle`` is complex (numpy would drop the imaginary part), a bool, a string or None
        (numpy would read them as 1.0, the number written or NaN), or an array of them.

    Notes
    -----
    .. math::

        \\operatorname{wrap}(\\alpha) = \\pi - \\bigl((\\pi - \\alpha) \\bmod 2\\pi\\bigr)

    so that exactly ``pi`` stays ``pi`` and ``-pi`` maps to ``pi``. The modulo can round up
    to ``2 pi`` for an angle a hair above ``pi`` (``np.nextafter(np.pi, 4)``), which would give
    ``-pi``; that result is mapped to ``pi`` too, so the interval holds for every finite
    angle. The absolute error grows like ``|angle| * 1e-16`` (the rounding of ``pi - angle``);
    above ``2**55`` (about 3.6e16) neighbouring floats lie more than ``2 pi`` apart and the
    result, though in (-pi, pi], carries no information. NaN stays NaN.

    Examples
    --------
    >>> from robotik.vehicles import wrap_angle
    >>> wrap_angle([0.0, 3 * np.pi / 2, -np.pi, np.pi, 7.0]).round(4)
    array([ 0.    , -1.5708,  3.1416,  3.1416,  0.7168])
    """
    a = check_array(angle, "angle", finite=False)  # (complex, bools, text, None refused)
    if not all_finite(a) and np.isinf(a).any():
        raise ValueError("Expected finite angles (or NaN for missing ones), got inf")
    return wrapped(a)  # type: ignore[no-any-return]


def wrapped(a: Any) -> Any:
    """``pi - ((pi - a) mod 2 pi)``: :func:`wrap_angle` without the checks, on a float or an
    array (the same formula for both: Python's ``%`` and ``np.mod`` take the sign of the
    divisor).

    An angle already in (-pi, pi] is returned unchanged (``k = 0`` exactly): the formula
    would round ``pi - a`` and give 0.10000000000000009 for 0.1, and 0 for 1e-17.
    The modulo lies in [0, 2 pi] after rounding (a tiny negative ``pi - a`` plus ``2 pi``
    rounds to ``2 pi``), which would give ``-pi``; a modulo equal to ``2 pi`` is taken as 0
    instead, so the result is in (-pi, pi]. The fix costs a comparison on a float; a short
    array is searched as a Python list (cheaper than a numpy pass) and fixed in place only if
    it holds ``2 pi``, a long one is fixed in place with a mask. A short array whose angles
    all lie in (-pi, pi] (a residual, as a rule) is returned as a copy at once.

    Examples
    --------
    >>> wrapped(float(np.nextafter(np.pi, 4.0)))  # (pi - a) % 2 pi rounds to 2 pi here
    3.141592653589793
    """
    if type(a) is np.ndarray and 0 < a.size <= _SHORT and a.ndim:
        # (the usual case of a residual: every angle wrapped already; one pass as a list)
        if all(-math.pi < v <= math.pi for v in a.ravel().tolist()):
            return a.astype(np.float64)  # (a copy, as the formula's result is one)
    m = (math.pi - a) % _TWO_PI
    if type(m) is not np.ndarray:  # a float (or a numpy scalar, which stays one)
        if -math.pi < a <= math.pi:  # already wrapped: itself (pi - (pi - a) rounds)
            return a[()] if isinstance(a, np.ndarray) else a  # (a 0-d array: a scalar)
        return math.pi - m * (m != _TWO_PI)
    if m.size > _SHORT or _TWO_PI in (m if m.ndim == 1 else m.ravel()).tolist():
        np.putmask(m, m == _TWO_PI, 0.0)
    out = math.pi - m
    np.copyto(out, a, where=(a > -math.pi) & (a <= math.pi))  # already wrapped: itself
    return out
