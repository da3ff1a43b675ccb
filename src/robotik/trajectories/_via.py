"""Multi-point motions: linear segments with parabolic blends, and cubic splines."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._validation import check_array, check_count, check_scalar
from robotik.errors import ConvergenceError

from ._pieces import check_limit
from ._trajectory import JointTrajectory

__all__ = ["spline", "via_points"]

FloatArray = NDArray[np.float64]

_BC_TYPES = ("clamped", "natural", "not-a-knot", "periodic")


def _check_points(points: ArrayLike, name: str = "points") -> FloatArray:
    P = check_array(points, name)
    if P.ndim == 1:
        P = P[:, None]
    if P.ndim != 2 or P.shape[0] < 2:
        raise ValueError(f"Expected {name} with shape (m, n) or (m,), m >= 2, got shape "
                         f"{np.shape(points)}")
    return P


def via_points(points: ArrayLike, *, v_max: ArrayLike, a_max: ArrayLike,
               blend: float = 0.0, max_iterations: int = 1000) -> JointTrajectory:
    """Linear segments through via points with parabolic blends, within the limits.

    Parameters
    ----------
    points : array_like, shape (m, n) or (m,)
        Start, via points and goal (rad or m), m >= 2.
    v_max, a_max : float or array_like, shape (n,)
        Speed and acceleration limits per joint (> 0), kept on every segment and blend.
    blend : float
        Shortest blend duration (s), >= 0 (like RTB's ``tacc``); 0 lets the acceleration
        limit decide. Longer blends round the corners more and accelerate less.
    max_iterations : int
        Limit on the segment-time adjustment (see Notes), >= 1.

    Returns
    -------
    JointTrajectory
        Piecewise quadratic, starting at ``points[0]`` and ending at ``points[-1]`` at rest;
        ``qddd`` is None (the acceleration steps at the blend boundaries).

    Raises
    ------
    ValueError
        On bad shapes, NaN, limits <= 0 or ``max_iterations`` < 1.
    ConvergenceError
        If the segment times do not settle (not seen in practice).

    Notes
    -----
    Every segment k gets the time of its slowest joint, :math:`T_k = \\max_j |\\Delta
    q_{kj}| / v_{max,j}` (velocity :math:`v_k = \\Delta q_k / T_k`), and every via point a
    blend of duration :math:`t_{b,k} = \\max(\\max_j |v_{k+1,j} - v_{kj}|/a_{max,j},
    blend)` centred on it, during which the velocity changes linearly (start and goal: from
    and to rest). Where two blends would overlap, :math:`T_k < (t_{b,k} + t_{b,k+1})/2`,
    the segment is slowed down to make room and the blends are recomputed, until every
    segment fits. The motion passes within :math:`t_{b,k} |v_{k+1} - v_k| / 8` of each via
    point (the corner is cut, as in every blend method) and through start and goal.

    .. warning:: **Pitfall of RTB's mstraj.** ``mstraj`` blends over a fixed time
       ``tacc`` with acceleration :math:`\\Delta v / t_{acc}`, which no limit bounds, and
       its blends can overlap short segments; here the blend length follows from the
       acceleration limit, so the limits hold on every segment.

    Examples
    --------
    >>> traj = via_points([[0.0], [1.0], [1.0]], v_max=1.0, a_max=2.0)
    >>> traj.duration                     # 0.25 + 1 (segment) + 0.25: stop at the corner
    1.5
    >>> float(np.abs(traj.qd).max()), float(np.abs(traj.qdd).max())
    (1.0, 2.0)
    """
    P = _check_points(points)
    m, n = P.shape
    v = check_limit(v_max, "v_max", n)
    a = check_limit(a_max, "a_max", n)
    tb_min = check_scalar(blend, "blend", nonnegative=True)
    iterations = check_count(max_iterations, "max_iterations", 1)
    dP = np.diff(P, axis=0)
    T = (np.abs(dP) / v).max(axis=1)
    for _ in range(iterations):
        with np.errstate(invalid="ignore", divide="ignore"):
            V = np.where(T[:, None] > 0, dP / T[:, None], 0.0)
        Vext = np.concatenate([np.zeros((1, n)), V, np.zeros((1, n))])
        dV = np.diff(Vext, axis=0)  # (m, n): the velocity change at each point
        tb = np.maximum((np.abs(dV) / a).max(axis=1), tb_min)
        need = 0.5 * (tb[:-1] + tb[1:])
        if np.all(T >= need * (1 - 1e-12)):
            break
        T = np.maximum(T, need)
    else:
        raise ConvergenceError(f"via_points: segment times did not settle in {iterations} "
                               "iterations")
    T = np.maximum(T, need)
    # nominal times at the points; the motion starts half a blend before the first point
    t_pts = tb[0] / 2 + np.concatenate([[0.0], np.cumsum(T)])
    breaks, coefs = [], []
    for k in range(m):
        t_lo, t_hi = t_pts[k] - tb[k] / 2, t_pts[k] + tb[k] / 2
        v_in = Vext[k]
        q_lo = P[k] - v_in * tb[k] / 2
        if k == 0:
            q_lo = P[0]
        breaks.append(t_lo)
        coefs.append(np.stack([q_lo, v_in, np.zeros(n) if tb[k] == 0 else dV[k] / (2 * tb[k])]))
        if k < m - 1:  # linear segment to the next blend
            breaks.append(t_hi)
            coefs.append(np.stack([P[k] + V[k] * tb[k] / 2, V[k], np.zeros(n)]))
    breaks.append(t_pts[-1] + tb[-1] / 2)
    # a segment that T_k = (t_b,k + t_b,k+1)/2 leaves without length can end an ulp before
    # it starts (rounding of the sums above): it has length zero
    return JointTrajectory(np.maximum.accumulate(breaks), np.array(coefs), name="via points")


def spline(times: ArrayLike, points: ArrayLike, *,
           bc_type: str = "clamped") -> JointTrajectory:
    """Cubic spline through via points at given times (scipy's ``CubicSpline``).

    Parameters
    ----------
    times : array_like, shape (m,)
        Strictly increasing times (s) of the points, m >= 2.
    points : array_like, shape (m, n) or (m,)
        Joint values at those times (rad or m).
    bc_type : {"clamped", "natural", "not-a-knot", "periodic"}
        End conditions: ``"clamped"`` starts and ends at rest (zero velocity), ``"natural"``
        with zero acceleration, ``"not-a-knot"`` with a continuous jerk at the second and
        last-but-one point, ``"periodic"`` for a closed cycle (first and last point equal).

    Returns
    -------
    JointTrajectory
        Piecewise cubic with continuous acceleration (``qddd`` defined), passing exactly
        through every point.

    Raises
    ------
    ValueError
        On bad shapes, NaN, times that do not increase, an unknown ``bc_type``, or
        ``"periodic"`` with first and last points that differ by more than rounding.

    Notes
    -----
    A spline has no limits: check ``np.abs(traj.qd).max()`` against the drives, or retime
    it with :func:`time_optimal`. A clamped spline through few points overshoots less than
    a natural one at the ends but can still overshoot between points.

    Examples
    --------
    >>> traj = spline([0.0, 1.0, 3.0], [[0.0], [1.0], [0.0]])
    >>> traj.sample([0.0, 1.0, 3.0])[0][:, 0], traj.sample([0.0, 3.0])[1][:, 0]
    (array([0., 1., 0.]), array([0., 0.]))
    """
    from scipy.interpolate import CubicSpline

    t = check_array(times, "times", (None,), batch=False)
    P = _check_points(points)
    if t.size != P.shape[0]:
        raise ValueError(f"Expected one time per point ({P.shape[0]}), got {t.size} times")
    if np.any(np.diff(t) <= 0):
        raise ValueError("Expected strictly increasing times")
    if bc_type not in _BC_TYPES:
        raise ValueError(f"Expected bc_type in {_BC_TYPES}, got {bc_type!r}")
    # scipy's own tolerance: within np.allclose's 1e-8 it raised its message, not this one
    if bc_type == "periodic" and not np.allclose(P[0], P[-1], rtol=1e-15, atol=1e-15):
        raise ValueError(f"Expected points[0] == points[-1] for bc_type='periodic' (to "
                         f"rounding), got {P[0].tolist()} and {P[-1].tolist()}")
    cs = CubicSpline(t, P, axis=0, bc_type=bc_type)
    coefficients = np.transpose(cs.c[::-1], (1, 0, 2))  # (m - 1, 4, n), ascending powers
    return JointTrajectory(t, coefficients, name=f"{bc_type} spline")
