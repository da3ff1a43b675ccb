"""Multi-point motions: linear segments with parabolic blends, and cubic splines."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._validation import check_array, check_count, check_scalar
from robotik.errors import ConvergenceError

from ._pieces import check_limit
from ._trajectory import JointTrajectory

__all__ = ["spline", "via_points"]

FloatArray = NDArray[np.float64]

_BC_TYPES = ("clamped", "natural", "not-a-knot", "periodic")

#: a segment time counts as settled when a sweep changes it by less than this (relative)
_SETTLED = 1e-13
#: Gauss-Seidel sweeps of the fixed-point iteration before it is damped
_UNDAMPED_SWEEPS = 50
_DAMPING = 0.2
#: sweeps before the fixed-point iteration counts as not settling (then it is left out)
_FIXED_POINT_SWEEPS = 200


def _blend_pieces(v_other: FloatArray, d: FloatArray, a: FloatArray,
                  tb_min: float) -> tuple[FloatArray, FloatArray]:
    """The blend time next to a segment as ``max_i (c_i + D_i s)`` in ``s = 1/T``.

    The blend between this segment (velocity ``d s``) and a neighbour moving at ``v_other``
    lasts ``max(tb_min, max_j |d_j s - v_other_j| / a_j)``.
    """
    c = np.concatenate(([tb_min], -v_other / a, v_other / a))
    D = np.concatenate(([0.0], d / a, -d / a))
    return c, D


def _segment_time(d: FloatArray, v_in: FloatArray, v_out: FloatArray, a: FloatArray,
                  tb_min: float, t_lo: float, cap_in: float = np.inf,
                  cap_out: float = np.inf) -> float:
    """Smallest ``T >= t_lo`` of one segment whose two blends fit, the neighbours fixed.

    With ``s = 1/T`` the blends are ``tb_in(s), tb_out(s)`` (convex, piecewise linear) and
    the condition is ``tb_in(s) + tb_out(s) <= 2/s``; optionally ``tb_in(s) <= cap_in`` and
    ``tb_out(s) <= cap_out`` (room left by the neighbouring segments). Solved exactly: the
    sum is the maximum of the pairwise sums of the affine pieces ``C + D s``, and each pair
    needs ``D s^2 + C s - 2 <= 0``: ``s`` at most the positive root for ``D >= 0``, outside
    the two roots for ``D < 0`` (the infeasible gap where the blends first grow and then
    shrink again). The answer is the largest ``s`` outside every gap.
    """
    c_in, D_in = _blend_pieces(v_in, d, a, tb_min)
    c_out, D_out = _blend_pieces(v_out, d, a, tb_min)
    if not np.any(d):  # no length: the blends do not depend on T
        return max(t_lo, 0.5 * (float(c_in.max()) + float(c_out.max())))
    S = math.inf if t_lo == 0 else 1.0 / t_lo
    for c, D, cap in ((c_in, D_in, cap_in), (c_out, D_out, cap_out)):
        if cap < math.inf:
            rising = D > 0
            S = min(S, float(((cap - c[rising]) / D[rising]).min(initial=math.inf)))
    C = (c_in[:, None] + c_out[None, :]).ravel()
    D = (D_in[:, None] + D_out[None, :]).ravel()
    disc = C * C + 8.0 * D
    root = np.sqrt(np.maximum(disc, 0.0))
    up = D >= 0
    with np.errstate(divide="ignore", invalid="ignore"):
        # positive root of D s^2 + C s - 2, in the form without cancellation
        bound = np.where(C >= 0, 4.0 / (C + root), (root - C) / (2.0 * D))
    bounded = up & ((C > 0) | (D > 0))
    if bounded.any():
        S = min(S, float(bound[bounded].min()))
    gap = ~up & (C > 0) & (disc > 0)
    lo = 4.0 / (C[gap] + root[gap])
    hi = (C[gap] + root[gap]) / (-2.0 * D[gap])
    while True:
        inside = (lo < S) & (S < hi)
        if not inside.any():
            break
        S = float(lo[inside].min())
    if S <= 0:  # a cap below zero by rounding: no room
        return math.inf
    return max(t_lo, 1.0 / S)  # 1 / (1 / t_lo) can round below t_lo


def _velocities(T: FloatArray, dP: FloatArray) -> FloatArray:
    """Segment velocities with rest before the first and after the last, shape (m + 1, n)."""
    V = np.zeros((T.size + 2, dP.shape[1]))
    moving = T > 0
    V[1:-1][moving] = dP[moving] / T[moving, None]
    return V


def _blend_times(V: FloatArray, a: FloatArray, tb_min: float) -> FloatArray:
    """Blend durations at the m points from the velocities of :func:`_velocities`."""
    tb: FloatArray = np.maximum((np.abs(np.diff(V, axis=0)) / a).max(axis=1), tb_min)
    return tb


def _make_feasible(T: FloatArray, dP: FloatArray, a: FloatArray,
                   tb_min: float) -> FloatArray:
    """Times whose blends fit exactly: settled times can miss by rounding (about 1e-13).

    Stretching every moving segment by ``c >= 1`` divides every velocity change by ``c``,
    so no blend gets longer than ``1/c`` of its length or ``tb_min``: ``c`` = the largest
    ratio ``(t_b,k + t_b,k+1) / (2 T_k)`` restores every fit at once. A segment without
    length takes its blends' time directly.
    """
    T = T.copy()
    still = ~np.any(dP != 0, axis=1)
    for _ in range(8):
        tb = _blend_times(_velocities(T, dP), a, tb_min)
        need = 0.5 * (tb[:-1] + tb[1:])
        T[still] = np.maximum(T[still], need[still])
        ratio = float((need[~still] / T[~still]).max(initial=0.0))
        if ratio <= 1.0:
            return T
        T[~still] *= ratio * (1 + 4 * np.finfo(float).eps)
    return T  # not reached: one stretch is enough up to rounding


def _duration(T: FloatArray, dP: FloatArray, a: FloatArray, tb_min: float) -> float:
    tb = _blend_times(_velocities(T, dP), a, tb_min)
    return float(0.5 * (tb[0] + tb[-1]) + T.sum())


def _segment_times(dP: FloatArray, v: FloatArray, a: FloatArray, tb_min: float,
                   iterations: int) -> FloatArray:
    """The segment times of :func:`via_points` (see its Notes)."""
    M, n = dP.shape
    lb = (np.abs(dP) / v).max(axis=1)
    rest = np.zeros(n)

    def velocity(T: FloatArray, k: int) -> FloatArray:
        return dP[k] / T[k] if 0 <= k < M and T[k] > 0 else rest

    def blend(T: FloatArray, k: int) -> float:  # blend time at point k
        dv = np.abs(velocity(T, k) - velocity(T, k - 1)) / a
        return max(tb_min, float(dv.max()))

    def sweep_order(sweep: int) -> range:
        return range(M) if sweep % 2 == 0 else range(M - 1, -1, -1)

    def raised(T: FloatArray) -> FloatArray | None:
        """Raise every time only as far as its own blends need (monotone)."""
        T = T.copy()
        for sweep in range(iterations):
            change = 0.0
            for k in sweep_order(sweep):
                new = _segment_time(dP[k], velocity(T, k - 1), velocity(T, k + 1), a, tb_min,
                                    float(T[k]))
                if new > 0:
                    change = max(change, (new - T[k]) / new)
                T[k] = new
            if change <= _SETTLED:
                return _make_feasible(T, dP, a, tb_min)
        return None

    def shortened(T: FloatArray | None) -> FloatArray | None:
        """Shorten every time of the feasible ``T`` as far as its own and its neighbours'
        blends allow (monotone: every step stays feasible)."""
        if T is None:
            return None
        T = T.copy()
        for sweep in range(iterations):
            change = 0.0
            for k in sweep_order(sweep):
                cap_in = 2 * T[k - 1] - blend(T, k - 1) if k > 0 else math.inf
                cap_out = 2 * T[k + 1] - blend(T, k + 2) if k < M - 1 else math.inf
                new = min(float(T[k]), _segment_time(dP[k], velocity(T, k - 1),
                                                     velocity(T, k + 1), a, tb_min,
                                                     float(lb[k]), cap_in, cap_out))
                if T[k] > 0:
                    change = max(change, (T[k] - new) / T[k])
                T[k] = new
            if change <= _SETTLED:
                return _make_feasible(T, dP, a, tb_min)
        return None

    def fixed_point(T: FloatArray) -> FloatArray | None:
        """Every segment the shortest time its own blends allow, the neighbours as they are
        (Gauss-Seidel, damped if it oscillates)."""
        T = T.copy()
        for sweep in range(min(iterations, _FIXED_POINT_SWEEPS)):
            omega = 1.0 if sweep < _UNDAMPED_SWEEPS else _DAMPING
            change = 0.0
            for k in sweep_order(sweep):
                new = _segment_time(dP[k], velocity(T, k - 1), velocity(T, k + 1), a, tb_min,
                                    float(lb[k]))
                if new > 0:
                    change = max(change, abs(new - T[k]) / new)
                    T[k] += omega * (new - T[k])
                else:
                    T[k] = 0.0
            if change <= _SETTLED:
                return _make_feasible(T, dP, a, tb_min)
        return None

    # four local searches from different starts (the problem is not convex: each can end in
    # a different local optimum); the shortest wins
    candidates = [shortened(raised(lb)), fixed_point(lb),
                  shortened(raised(_profile_times(dP, a, lb))),
                  shortened(_make_feasible(lb, dP, a, tb_min))]
    found = [T for T in candidates if T is not None]
    if not found:
        raise ConvergenceError(f"via_points: segment times did not settle in {iterations} "
                               "iterations")
    return min(found, key=lambda T: _duration(T, dP, a, tb_min))


def _profile_times(dP: FloatArray, a: FloatArray, lb: FloatArray) -> FloatArray:
    """Segment times of the fastest motion along the polygon that ignores its corners.

    The path parameter u runs at most 1 (u = time at the speed limits); segment k has
    length lb_k and allows |u''| <= alpha_k = min_j a_j lb_k / |dq_kj|.
    """
    M = lb.size
    moving = lb > 0
    alpha = np.ones(M)  # (unused where the segment does not move)
    alpha[moving] = lb[moving] / (np.abs(dP[moving]) / a).max(axis=1)
    w = np.ones(M + 1)  # squared path speed at the points
    w[0] = 0.0
    reach = np.zeros(M)  # squared speed gained over a segment at full acceleration
    reach[moving] = 2 * alpha[moving] * lb[moving]
    for k in range(M):
        w[k + 1] = min(1.0, w[k] + reach[k])
    w[-1] = 0.0
    for k in range(M - 1, -1, -1):
        w[k] = min(w[k], w[k + 1] + reach[k])
    T = np.zeros(M)
    for k in range(M):
        if not moving[k]:
            continue
        al, L = alpha[k], lb[k]
        wp = min(1.0, 0.5 * (w[k] + w[k + 1]) + al * L)
        t_acc = (math.sqrt(wp) - math.sqrt(w[k])) / al
        t_dec = (math.sqrt(wp) - math.sqrt(w[k + 1])) / al
        cruise = L - (2 * wp - w[k] - w[k + 1]) / (2 * al)
        T[k] = t_acc + t_dec + max(cruise, 0.0) / math.sqrt(wp)
    return T


def _check_points(points: ArrayLike, name: str = "points") -> FloatArray:
    P = check_array(points, name)
    if P.ndim == 1:
        P = P[:, None]
    if P.ndim != 2 or P.shape[0] < 2 or P.shape[1] < 1:
        raise ValueError(f"Expected {name} with shape (m, n) or (m,), m >= 2, n >= 1, got "
                         f"shape {np.shape(points)}")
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
        Limit on the sweeps of each segment-time iteration (see Notes), >= 1.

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
        If no segment-time iteration settles within ``max_iterations`` sweeps (not seen in
        practice with the default).

    Notes
    -----
    Segment k runs at the constant velocity :math:`v_k = \\Delta q_k / T_k`, so its time
    must be at least that of its slowest joint, :math:`T_k \\ge T_{min,k} = \\max_j |\\Delta
    q_{kj}| / v_{max,j}`. Every point gets a blend of duration :math:`t_{b,k} =
    \\max(\\max_j |v_{k,j} - v_{k-1,j}|/a_{max,j}, \\text{blend})` centred on it (start
    and goal: from and to rest), during which the velocity changes linearly, so
    :math:`|\\ddot q_j| \\le a_{max,j}`. Two blends must not overlap: :math:`T_k \\ge
    (t_{b,k} + t_{b,k+1})/2`. The motion passes within :math:`t_{b,k} |v_k - v_{k-1}| / 8`
    of each via point (the corner is cut, as in every blend method) and through start and
    goal.

    **Timing rule.** The segment times are as short as these conditions allow: no single
    :math:`T_k` can be shortened without two blends overlapping or a limit being exceeded.
    A shorter segment is faster and so needs longer blends; for one segment, the others
    fixed, the shortest feasible :math:`T_k` is found exactly (in :math:`s = 1/T_k` the
    blends are piecewise linear and the condition piecewise quadratic). Four local
    searches use it: a monotone one (raise every time from :math:`T_{min}` only as far as
    its blends need, then shorten every time as far as its neighbours allow), the same
    from the times of the fastest motion along the polygon that ignores its corners, the
    fixed point where every segment takes the shortest time its own blends allow
    (Gauss-Seidel, damped if it oscillates), and shortening from uniformly stretched
    :math:`T_{min}`; the shortest total wins. For two points this is the trapezoidal (or
    triangle) profile along the line, :math:`T = \\max(T_{min}, \\sqrt{\\max_j |\\Delta
    q_j| / a_{max,j}}, \\text{blend})` plus one blend: the duration of
    ``trapezoidal(q0, q1, v_max=..., a_max=..., sync="phase")`` when ``blend`` is 0. With
    more points the shortest total is not a convex problem (a short segment between fast
    neighbours has two separate ranges of feasible times), so the result is a local
    optimum; in random tests it was within 1 % of the best of many random restarts.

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
    >>> round(via_points([0.0, 0.01], v_max=1.0, a_max=2.0).duration, 6)  # 2 sqrt(0.01/2)
    0.141421
    """
    P = _check_points(points)
    m, n = P.shape
    v = check_limit(v_max, "v_max", n)
    a = check_limit(a_max, "a_max", n)
    tb_min = check_scalar(blend, "blend", nonnegative=True)
    iterations = check_count(max_iterations, "max_iterations", 1)
    dP = np.diff(P, axis=0)
    T = _segment_times(dP, v, a, tb_min, iterations)
    Vext = _velocities(T, dP)
    V = Vext[1:-1]
    dV = np.diff(Vext, axis=0)  # (m, n): the velocity change at each point
    tb = _blend_times(Vext, a, tb_min)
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
    return JointTrajectory(np.maximum.accumulate(breaks), np.array(coefs), name="via points",
                           end=np.stack([P[-1], np.zeros(n)]))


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
        k = int(np.argmax(np.diff(t) <= 0))
        raise ValueError(f"Expected strictly increasing times, got times[{k + 1}] = "
                         f"{t[k + 1]:.6g} after times[{k}] = {t[k]:.6g}")
    if bc_type not in _BC_TYPES:
        raise ValueError(f"Expected bc_type in {_BC_TYPES}, got {bc_type!r}")
    # scipy's own tolerance: within np.allclose's 1e-8 it raised its message, not this one
    if bc_type == "periodic" and not np.allclose(P[0], P[-1], rtol=1e-15, atol=1e-15):
        raise ValueError(f"Expected points[0] == points[-1] for bc_type='periodic' (to "
                         f"rounding), got {P[0].tolist()} and {P[-1].tolist()}")
    cs = CubicSpline(t, P, axis=0, bc_type=bc_type)
    coefficients = np.transpose(cs.c[::-1], (1, 0, 2))  # (m - 1, 4, n), ascending powers
    # the end: the last point, and for a clamped spline a velocity of exactly 0
    end = np.stack([P[-1], np.zeros(P.shape[1]) if bc_type == "clamped" else cs(t[-1], 1)])
    return JointTrajectory(t, coefficients, name=f"{bc_type} spline", end=end)
