"""Exact grid cells touched by a circular arc (closed squares), for RRT edge checks."""

from __future__ import annotations

import itertools
import math

import numpy as np
from numpy.typing import NDArray

from ._grid import touched_range

__all__ = ["arc_cells"]

IntArray = NDArray[np.int64]

_QUADRANT_POINTS = ((1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0))


def _unit(phi: float, exact_k: int | None) -> tuple[float, float]:
    if exact_k is not None:
        return _QUADRANT_POINTS[exact_k % 4]
    return math.cos(phi), math.sin(phi)


def arc_cells(center: tuple[float, float], radius: float, phi0: float,
              sweep: float) -> tuple[IntArray, IntArray]:
    """All cells ``(row, col)`` whose closed square the arc touches.

    The arc, in grid coordinates with ``u = col`` and ``v = row``, is
    ``(u, v) = center_uv + radius (cos phi, sin phi)`` for ``phi`` from ``phi0`` to
    ``phi0 + sweep``. It is split at multiples of pi/2, where both ``u`` and ``v`` are
    monotone; on such a piece the rows met inside the column strip ``[c - 1/2, c + 1/2]``
    lie between the ``v`` values at the strip's ends, as for a straight segment.

    Parameters
    ----------
    center : (float, float)
        Circle centre ``(row, col)`` in grid coordinates.
    radius : float
        Radius in cells (> 0).
    phi0, sweep : float
        Start angle and signed sweep (radians, counter-clockwise in the (col, row) plane).

    Returns
    -------
    rows, cols : ndarray of int64
        The touched cells (a cell may appear twice, once per piece).
    """
    cv, cu = center
    a, b = (phi0, phi0 + sweep) if sweep >= 0 else (phi0 + sweep, phi0)
    half_pi = 0.5 * math.pi
    k_first = math.floor(a / half_pi) + 1
    k_last = math.ceil(b / half_pi) - 1
    bounds: list[tuple[float, int | None]] = [(a, None)]
    bounds += [(k * half_pi, k) for k in range(k_first, k_last + 1)]
    bounds.append((b, None))
    rows_out: list[IntArray] = []
    cols_out: list[IntArray] = []
    r2 = radius * radius
    for (p, kp), (q, kq) in itertools.pairwise(bounds):
        cp, sp = _unit(p, kp)
        cq, sq = _unit(q, kq)
        u1, v1 = cu + radius * cp, cv + radius * sp
        u2, v2 = cu + radius * cq, cv + radius * sq
        sign = 1.0 if math.sin(0.5 * (p + q)) >= 0 else -1.0
        if u1 > u2:
            u1, v1, u2, v2 = u2, v2, u1, v1
        cols = np.arange(math.ceil(u1 - 0.5), math.floor(u2 + 0.5) + 1, dtype=np.int64)
        lo = np.maximum(cols - 0.5, u1)
        hi = np.minimum(cols + 0.5, u2)

        def v_at(u: NDArray[np.float64]) -> NDArray[np.float64]:
            return cv + sign * np.sqrt(np.maximum(r2 - (u - cu) ** 2, 0.0))  # noqa: B023

        v_lo = np.where(lo == u1, v1, np.where(lo == u2, v2, v_at(lo)))
        v_hi = np.where(hi == u2, v2, np.where(hi == u1, v1, v_at(hi)))
        strip, rows = touched_range(np.minimum(v_lo, v_hi), np.maximum(v_lo, v_hi))
        rows_out.append(rows)
        cols_out.append(cols[strip])
    return np.concatenate(rows_out), np.concatenate(cols_out)
