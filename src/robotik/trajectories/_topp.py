"""Time-optimal time scaling of a joint path (phase plane, reachability form of TOPP)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._validation import check_count, check_scalar

from ._pieces import check_limit, compose
from ._trajectory import JointTrajectory, taylor_shift
from ._via import _check_points, spline

__all__ = ["time_optimal"]

FloatArray = NDArray[np.float64]


def _bernstein(m: int, pieces: int) -> FloatArray:
    """W with b = W a: the Bernstein coefficients (degree m) of sum_j a_j t^j on each of
    ``pieces`` equal parts of [0, 1], stacked: shape (pieces (m + 1), m + 1)."""
    B = np.zeros((m + 1, m + 1))
    for k in range(m + 1):
        for j in range(k + 1):
            B[k, j] = math.comb(k, j) / math.comb(m, j)
    G = np.zeros((pieces, m + 1, m + 1))  # t = (p + tau) / pieces: powers of t in tau
    for r in range(m + 1):
        for j in range(r, m + 1):
            G[:, r, j] = math.comb(j, r) * np.arange(pieces, dtype=float) ** (j - r) / pieces**j
    return (B @ G).reshape(pieces * (m + 1), m + 1)


def _on_intervals(geometry: JointTrajectory, grid: FloatArray,
                  pieces: int) -> tuple[FloatArray, FloatArray, FloatArray]:
    """On each grid interval, in powers of t = (s - s_i) / ds_i: q'(s), and the Bernstein
    coefficients on ``pieces`` equal parts of it of q''(s) and of q'(s) + 2 (s - s_i) q''(s);
    shapes (M - 1, d, n) and (M - 1, pieces d, n)."""
    b = geometry.breaks
    seg = np.clip(np.searchsorted(b, grid[:-1], side="right") - 1, 0,
                  geometry.n_segments - 1)
    ds = np.diff(grid)
    c = taylor_shift(geometry.coefficients[seg], grid[:-1] - b[seg])  # powers of s - s_i
    d = c.shape[1] - 1
    c = c * (ds[:, None] ** np.arange(d + 1))[:, :, None]  # powers of t
    p = np.arange(1.0, d + 1.0)
    dq = c[:, 1:] * (p / ds[:, None])[:, :, None]
    slope = c[:, 1:] * (p * (2.0 * p - 1.0) / ds[:, None])[:, :, None]
    curve = np.zeros_like(dq)
    curve[:, :-1] = c[:, 2:] * (p[1:] * (p[1:] - 1.0) / ds[:, None] ** 2)[:, :, None]
    W = _bernstein(d - 1, pieces)
    return dq, W @ curve, W @ slope


def _accel_rows(curve: FloatArray, slope: FloatArray,
                amax: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """|curve x + slope u| <= amax as rows -A <= u + R x <= A (A = inf: no row), and the
    bound on x of the rows without u; rows along the last axis."""
    a = np.broadcast_to(amax, curve.shape)
    row = np.abs(slope) > 1e-100 * np.maximum(np.abs(curve), a)
    with np.errstate(divide="ignore", invalid="ignore"):
        A = np.where(row, a / np.abs(slope), np.inf)
        R = np.where(row, curve / np.where(row, slope, 1.0), 0.0)
        x_only = np.where(~row & (curve != 0.0), a / np.abs(curve), np.inf)
    return A, R, x_only.min(axis=-1, initial=np.inf)


def _speed_bounds(dq: FloatArray, vmax: FloatArray,
                  pieces: int) -> tuple[FloatArray, FloatArray]:
    """Bounds X, Y (shape (M - 1,)) with q'_j(s)^2 x(s) <= qd_max_j^2 on the whole of
    interval i for every joint if x_i <= X_i and x_i+1 <= Y_i; q' in powers of t
    (shape (M - 1, d, n)).

    On each of the ``pieces`` parts [t0, t1] of the interval x = x_i (1 - t) + x_i+1 t,
    and with beta_k the Bernstein coefficients of q'^2 there (degree 2d - 2, each bounded
    by max(beta_k, 0)), q'^2 x has Bernstein coefficients (degree N = 2d - 1) no larger
    than w_k x_i + z_k x_i+1, w_k = e_k (1 - t0) + f_k (1 - t1), z_k = e_k t0 + f_k t1,
    e_k = beta_k (N - k) / N, f_k = beta_k-1 k / N (all >= 0). (X, Y) is the largest
    point on the ray (1 / max w_k, 1 / max z_k) that keeps every w_k X + z_k Y <= qd_max^2:
    where the speed limit binds that ray is (1 / q'(s_i)^2, 1 / q'(s_i+1)^2), the path of
    the limit, and the bounds fall short of it by O(ds^2). (The rows themselves, coupling
    x_i and x_i+1, would make the greedy forward pass zigzag: a larger x_i, a smaller
    x_i+1.)
    """
    m, d, n = dq.shape
    square = np.zeros((m, 2 * d - 1, n))
    for i in range(d):
        square[:, i:i + d] += dq[:, i:i + 1] * dq
    beta = np.maximum(_bernstein(2 * d - 2, pieces) @ square, 0.0)
    beta = beta.reshape(m, pieces, 2 * d - 1, n)
    N = 2 * d - 1
    k = np.arange(N + 1, dtype=float)[:, None]
    e = np.zeros((m, pieces, N + 1, n))
    f = np.zeros_like(e)
    e[:, :, :N] = beta * ((N - k[:N]) / N)
    f[:, :, 1:] = beta * (k[1:] / N)
    t0 = (np.arange(pieces, dtype=float) / pieces)[:, None, None]
    t1 = t0 + 1.0 / pieces
    w, z = e * (1.0 - t0) + f * (1.0 - t1), e * t0 + f * t1  # (m, pieces, N + 1, n)
    with np.errstate(divide="ignore", invalid="ignore"):
        d0 = 1.0 / w.max(axis=(1, 2))
        d1 = 1.0 / z.max(axis=(1, 2))
        worst = (w * d0[:, None, None] + z * d1[:, None, None]).max(axis=(1, 2))
        scale = np.where(worst > 0.0, vmax**2 / worst, np.inf)
        X = np.where(np.isfinite(scale), scale * d0, np.inf).min(axis=1)
        Y = np.where(np.isfinite(scale), scale * d1, np.inf).min(axis=1)
    return X, Y


def _largest_x(aL: FloatArray, bL: FloatArray, aU: FloatArray, bU: FloatArray,
               x_cap: FloatArray) -> FloatArray:
    """The largest x in [0, x_cap] with max_k (aL_k + bL_k x) <= min_l (aU_l + bU_l x): some
    u between the lower and the upper rows (rows along the last axis, one problem a row).

    The lower envelope is convex, the upper concave and their gap f(x) positive at x = 0,
    so the x with f(x) >= 0 are an interval [0, r]; Newton steps on f from x_cap (to where
    the active lower and upper rows meet) come down to r from above (each tangent lies
    above f), exactly after a few kinks. Problems not done after 50 steps take the bound
    of every pair of rows.
    """
    x = np.minimum(x_cap, 1e200)
    todo = np.arange(x.size)
    for _ in range(50):
        xt = x[todo]
        low = aL[todo] + bL[todo] * xt[:, None]
        up = aU[todo] + bU[todo] * xt[:, None]
        k, l = low.argmax(axis=1), up.argmin(axis=1)
        r = np.arange(todo.size)
        gap = up[r, l] - low[r, k]
        scale = (np.abs(aL[todo, k]) + np.abs(aU[todo, l])
                 + (np.abs(bL[todo, k]) + np.abs(bU[todo, l])) * xt)
        late = ~(gap >= -1e-13 * scale)
        k, l, todo = k[late], l[late], todo[late]
        gain = bL[todo, k] - bU[todo, l]  # > 0 (f falls beyond r)
        with np.errstate(divide="ignore", invalid="ignore"):  # where the active rows meet
            step = np.where(gain > 0.0, (aU[todo, l] - aL[todo, k]) / gain, 0.0)
        x[todo] = np.maximum(np.minimum(step, xt[late]), 0.0)
        if not todo.size:
            return x
    gain = bL[todo][:, :, None] - bU[todo][:, None, :]  # (bL_k - bU_l) x <= aU_l - aL_k
    room = aU[todo][:, None, :] - aL[todo][:, :, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        bound = np.where(np.isfinite(room) & (gain > 0.0), room / gain, np.inf)
    x[todo] = np.minimum(x[todo], bound.min(axis=(1, 2)))
    return x


def _controllable(C: FloatArray, W: FloatArray, feas_hi: FloatArray, x_end: float,
                  grid: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Backward pass: the controllable sets [k_lo_i, k_hi_i], the x_i from which some
    x_i+1 in [k_lo_i+1, k_hi_i+1] meets C x_i - W <= x_i+1 <= C x_i + W for every row of
    interval i (C > 0): x_i <= (k_hi' + W) / C and x_i >= (k_lo' - W) / C."""
    M = grid.size
    inv, shift = 1.0 / C, W / C
    top = feas_hi.tolist()
    k_lo, k_hi = np.zeros(M), np.zeros(M)
    k_lo[-1] = k_hi[-1] = x_end
    hi_next = lo_next = float(x_end)
    fmin, fmax = np.fmin.reduce, np.fmax.reduce
    for i in range(M - 2, -1, -1):
        hi = min(float(fmin(hi_next * inv[i] + shift[i], initial=np.inf)), top[i])
        lo = 0.0
        if lo_next > 0.0:
            lo = max(float(fmax(lo_next * inv[i] - shift[i], initial=-np.inf)), 0.0)
        if lo > hi * (1 + 1e-12) + 1e-300:
            raise ValueError(f"The path cannot be followed within the limits: no feasible path "
                             f"speed at s = {grid[i]:.6g}")
        hi_next, lo_next = max(hi, lo), lo
        k_lo[i], k_hi[i] = lo_next, hi_next
    return k_lo, k_hi


def _fastest(C: FloatArray, W: FloatArray, x_room: FloatArray, x_room_end: float,
             x_vel: FloatArray, X: FloatArray, Y: FloatArray, x_start: float, x_end: float,
             grid: FloatArray) -> FloatArray:
    """The greedy timing x = sd^2 at the grid points under the rows C x_i - W <= x_i+1 <=
    C x_i + W (C > 0), x_i <= x_room_i, the point bounds x_vel and x_i <= X_i,
    x_i+1 <= Y_i for every interval i."""
    cap = np.minimum(x_vel, np.minimum(np.concatenate([X, [np.inf]]),
                                       np.concatenate([[np.inf], Y])))
    end_hi = min(x_room_end, float(cap[-1]))
    if not x_end <= end_hi * (1 + 1e-12):
        raise ValueError(f"Expected sd_end^2 within [0, {end_hi:.6g}] at the end of the "
                         f"path, got {x_end:.6g}")
    k_lo, k_hi = _controllable(C, W, np.minimum(x_room, cap[:-1]), x_end, grid)
    if not k_lo[0] * (1 - 1e-12) <= x_start <= k_hi[0] * (1 + 1e-12):
        raise ValueError(f"Expected sd_start^2 within [{k_lo[0]:.6g}, {k_hi[0]:.6g}] so that "
                         f"the end can be reached, got {x_start:.6g}")
    # forward pass: the largest x_i+1 (u) that stays controllable, min(C x_i + W); with
    # C > 0 it grows with x_i, so the greedy choice is the fastest
    M = grid.size
    x = np.empty(M)
    x[0] = min(max(x_start, k_lo[0]), k_hi[0])
    lo, hi = k_lo.tolist(), k_hi.tolist()
    fmin = np.fmin.reduce
    xi = float(x[0])
    for i in range(M - 1):
        top = float(fmin(C[i] * xi + W[i], initial=np.inf))
        xi = max(min(top, hi[i + 1]), lo[i + 1])
        x[i + 1] = xi
    return x


def _without_rests(geometry: JointTrajectory) -> JointTrajectory | None:
    """The path without its segments of constant q (a dwell in s), or None if all are."""
    c = geometry.coefficients
    rest = ~np.any(c[:, 1:, :] != 0.0, axis=(1, 2))
    if not rest.any():
        return geometry
    if rest.all():
        return None
    keep = ~rest
    breaks = np.concatenate([[geometry.breaks[0]],
                             geometry.breaks[0] + np.cumsum(np.diff(geometry.breaks)[keep])])
    return JointTrajectory(breaks, c[keep], name=geometry.name)


def _limits_from(robot_or_limits: Any, qd_max: Any, qdd_max: Any) -> tuple[Any, Any]:
    if robot_or_limits is None:
        return qd_max, qdd_max
    if isinstance(robot_or_limits, tuple) and len(robot_or_limits) == 2:
        if qd_max is not None or qdd_max is not None:
            raise ValueError("Expected the limits either as robot_or_limits=(qd_max, qdd_max) "
                             "or as keywords, got both")
        return robot_or_limits
    limits = getattr(robot_or_limits, "velocity_limits", None)
    if limits is None:
        raise TypeError("Expected robot_or_limits to be a SerialRobot, a pair (qd_max, "
                        f"qdd_max) or None, got {type(robot_or_limits).__name__}")
    if qd_max is None:
        if not np.all(np.isfinite(limits)):
            raise ValueError(f"robot {robot_or_limits.name!r} has no finite velocity_limits: "
                             "pass qd_max")
        qd_max = limits
    return qd_max, qdd_max


def time_optimal(robot_or_limits: Any, path: Any, *, qd_max: ArrayLike | None = None,
                 qdd_max: ArrayLike | None = None, n_grid: int = 1000,
                 sd_start: float = 0.0, sd_end: float = 0.0) -> JointTrajectory:
    """The fastest timing of a joint path under per-joint speed and acceleration limits.

    Parameters
    ----------
    robot_or_limits : SerialRobot, (qd_max, qdd_max) or None
        A robot supplies ``qd_max`` (its ``velocity_limits``) when the keyword is not given;
        a pair gives both limits; with None give them as keywords.
    path : JointTrajectory or array_like, shape (m, n)
        The geometric path q(s): a JointTrajectory (its time axis is taken as the path
        parameter s; only the geometry is used), or waypoints, interpolated by a
        not-a-knot cubic spline over s = 0 ... 1 (as toppra's ``SplineInterpolator``).
    qd_max, qdd_max : float or array_like, shape (n,)
        Speed and acceleration limits per joint (> 0).
    n_grid : int
        Number of grid intervals in s (>= 2); the path's knots are added to the grid.
    sd_start, sd_end : float
        Path speed ds/dt at start and end, >= 0 (default 0: rest to rest).

    Returns
    -------
    JointTrajectory
        q(s(t)) as an exact polynomial composition; ``qddd`` is None.

    Raises
    ------
    ValueError
        On bad limits or shapes, a negative ``sd_start`` or ``sd_end``, a path of zero
        length (q constant on every segment), or a path that cannot be followed from
        ``sd_start`` to ``sd_end`` within the limits.

    Notes
    -----
    With :math:`x = \\dot s^2` and :math:`u = \\ddot s`, along the path
    :math:`\\dot q = q'(s)\\dot s` and :math:`\\ddot q = q'(s) u + q''(s) x`; :math:`u` is
    constant on each grid interval, so :math:`x_{i+1} = x_i + 2 u_i \\Delta s_i` and
    :math:`x` is linear in :math:`s` there. On interval i, with :math:`\\sigma = s - s_i`,

    .. math::

        \\dot q_j^2 = q'_j(s)^2 (x_i + 2\\sigma u_i), \\qquad
        \\ddot q_j = q''_j(s)\\, x_i + (q'_j(s) + 2\\sigma q''_j(s))\\, u_i

    are polynomials in :math:`s` (the path is piecewise polynomial; its knots are grid
    points), linear in :math:`(x_i, u_i)`. A polynomial stays within the range of its
    Bernstein coefficients on an interval (taken on ``ceil(32 / n_grid)`` equal parts of
    it), and each coefficient is linear in :math:`(x_i, u_i)`. Every coefficient of
    :math:`\\ddot q_j` within :math:`\\pm\\ddot q_{max,j}` gives linear rows in
    :math:`(x_i, u_i)`: the first and the last are the limits at :math:`s_i` and at
    :math:`s_{i+1}` (toppra's *interpolation* constraints), the others cover the inside.
    For the speed, :math:`x_i` and :math:`x_{i+1}` get bounds of their own: the largest
    point on a ray in the :math:`(x_i, x_{i+1})` plane that keeps every coefficient of
    :math:`q'^2_j x` below :math:`\\dot q_{max,j}^2`. So the speed and the acceleration of
    the result stay within the limits along the whole path, not only at the grid points
    (to rounding: below 1e-10 relative in the tests; the composition is exact).

    A backward pass computes the largest :math:`x_i` from which the end can still be
    reached (the controllable sets), a forward pass then takes the largest :math:`u_i` that
    stays inside them (Pham and Pham, *A new approach to time-optimal path parameterization
    based on reachability analysis*, IEEE T-RO 2018; the :math:`x_i` that leave some
    :math:`u_i` come from Newton steps on the gap between the rows' lower and upper
    envelopes). That greedy pass is the fastest only if a larger :math:`x_i` never lowers
    the largest :math:`x_{i+1}`; a row that couples them so
    (:math:`x_{i+1} + c\\, x_i \\le w`, :math:`c \\ge 0`, next to a joint's :math:`q' = 0`
    and on coarse grids; the speed rows too) is replaced by bounds on :math:`x_i` and
    :math:`x_{i+1}` alone, a corner of it: on the diagonal in a first solution, on the ray
    through the first solution's :math:`(x_i, x_{i+1})` in the second (no slower). The time
    of interval i is :math:`2\\Delta s_i / (\\sqrt{x_i} + \\sqrt{x_{i+1}})`.

    The price of the guarantee is small: the inside coefficients exceed the polynomial by
    :math:`O(\\Delta s^2)`, and the corners fall short of the coupled rows where the
    timing bends. At ``n_grid = 1000`` durations are within 4e-5 of toppra's on the same
    grid (0.5 % at 100) and up to 2 % below toppra's on its own default grid. toppra's
    timings, and this function's before, exceeded the limits between the grid points: a
    joint with a tight speed limit by up to 50 % at ``n_grid = 100`` and 1 to 2.4 % at
    1000 (toppra's default grid: up to 30 %); robotik's acceleration next to a point with
    :math:`q' = 0` by 2 % for every ``n_grid``, and by 30 % (1000) to 150 % (100) where
    quintics of different durations meet.

    Segments of a JointTrajectory path on which q is constant (a dwell in s) take no time:
    they are left out. Where the path stands still between two pieces that move
    (:math:`q' = q'' = 0` for every joint, as where two rest-to-rest quintics meet), the
    timing stops (:math:`\\dot s = 0`), as at a path end: that point's own limits leave
    :math:`x` free. Two pieces that continue in the same direction could be passed without
    a stop: give waypoints (one spline) to get that faster motion. Grid points a rounding
    error away from a knot are dropped.

    Examples
    --------
    A straight joint path: the fastest timing is the time-optimal trapezoid.

    >>> from robotik.trajectories import trapezoidal
    >>> traj = time_optimal(None, [[0.0], [1.0]], qd_max=0.5, qdd_max=1.0)
    >>> round(traj.duration, 3), trapezoidal(0.0, 1.0, v_max=0.5, a_max=1.0).duration
    (2.5, 2.5)
    """
    qd_lim, qdd_lim = _limits_from(robot_or_limits, qd_max, qdd_max)
    if isinstance(path, JointTrajectory):
        geometry = path
    else:
        P = _check_points(path, "path")
        geometry = spline(np.linspace(0.0, 1.0, P.shape[0]), P, bc_type="not-a-knot")
    n = geometry.n_joints
    vmax = check_limit(qd_lim, "qd_max", n, allow_inf=True)
    amax = check_limit(qdd_lim, "qdd_max", n)
    N = check_count(n_grid, "n_grid", 2)
    x_start = check_scalar(sd_start, "sd_start", nonnegative=True) ** 2
    x_end = check_scalar(sd_end, "sd_end", nonnegative=True) ** 2
    s0, s1 = float(geometry.breaks[0]), float(geometry.breaks[-1])
    if not s1 > s0:
        raise ValueError(f"Expected a path with a parameter range of positive length, got s "
                         f"from {s0:.6g} to {s1:.6g}")
    q_rest = geometry.sample(s0)[0]
    moved = _without_rests(geometry)  # a dwell in s is no motion: it takes no time
    if moved is None:
        raise ValueError(f"Expected a path that moves, got one of zero length (it stays at "
                         f"q = {np.round(q_rest, 12).tolist()})")
    geometry = moved
    s0, s1 = float(geometry.breaks[0]), float(geometry.breaks[-1])
    b = geometry.breaks
    # the grid and the knots; a grid point a rounding error away from a knot is dropped (two
    # points 1e-17 apart where two rest-to-rest pieces meet both stopped the timing: "the path
    # speed is zero on a whole interval")
    even = np.linspace(s0, s1, N + 1)
    at = np.clip(np.searchsorted(b, even), 1, b.size - 1)
    near = np.minimum(even - b[at - 1], b[at] - even) <= 1e-6 * (s1 - s0) / N
    grid = np.unique(np.concatenate([even[~near], b]))
    # every segment gets a grid point inside it (a rest-to-rest piece that spans a whole grid
    # interval would otherwise be seen only where it stands still)
    lone = ((np.searchsorted(grid, b[1:], side="left")
             - np.searchsorted(grid, b[:-1], side="right")) == 0) & (np.diff(b) > 0)
    if lone.any():
        grid = np.unique(np.concatenate([grid, 0.5 * (b[:-1] + b[1:])[lone]]))
    ds = np.diff(grid)
    M = grid.size
    # the bounds are taken on ceil(32 / n_grid) equal pieces of each grid interval
    pieces = -(-32 // N)
    dq_on, curve_on, slope_on = _on_intervals(geometry, grid, pieces)
    d = dq_on.shape[1]
    # q' and q'' at the grid points (the last one from its left)
    dq = np.concatenate([dq_on[:, 0], dq_on[-1:].sum(axis=1)])
    ddq = np.concatenate([curve_on[:, 0], curve_on[-1:, -1]])  # (Bernstein ends: values)
    # zero relative to the path's own scale (1e-12 rad/s was every q' of a 1e-12 rad path,
    # or of a path over s in [0, 1e12]), so that scaling q or s changes nothing
    dq_scale = float(np.abs(dq).max(initial=0.0))
    moving = np.abs(dq) > 1e-12 * dq_scale
    if not moving.any():
        raise ValueError(f"Expected a path that moves, got one of zero length (it stays at "
                         f"q = {np.round(q_rest, 12).tolist()})")
    # where the path stands still (q' = q'' = 0 for every joint: two rest-to-rest pieces
    # meet) its own limits leave x free: the timing stops there, as at a path end
    still = np.asarray(~moving.any(axis=1)
                       & ~(np.abs(ddq) > 1e-12 * dq_scale / (s1 - s0)).any(axis=1))
    still[[0, -1]] = False
    h2 = (2.0 * ds)[:, None]
    # speed: x is linear in s on each interval, q'^2 x a polynomial; x-only bounds at both
    # ends of every interval keep it under qd_max^2
    X, Y = _speed_bounds(dq_on, vmax, pieces)
    x_vel = np.minimum(np.concatenate([X, [np.inf]]), np.concatenate([[np.inf], Y]))
    # acceleration on interval i: qdd = q''(s) x_i + (q'(s) + 2 (s - s_i) q''(s)) u_i, a
    # polynomial in s whose Bernstein coefficients, each linear in (x_i, u_i), bound it:
    # rows -A <= u + R x <= A
    A, R, x_acc = _accel_rows(curve_on.reshape(M - 1, -1), slope_on.reshape(M - 1, -1),
                              np.tile(amax, pieces * d))
    # in terms of y = x_i+1 = x_i + h2 u a row is C x - W <= y <= C x + W, C = 1 - h2 R,
    # W = h2 A. Where C <= 0 it is y + |C| x <= W: a larger x_i, a smaller x_i+1, so the
    # greedy forward pass would not be the fastest (next to a stop it ran into x = 0 on a
    # whole interval). Such a row becomes bounds on x_i and x_i+1 alone, a corner (X, Y) of
    # it: first on the diagonal, then on the ray through the first solution's (x_i, x_i+1)
    C, W = 1.0 - h2 * R, h2 * A
    sums = C <= 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        slant = np.where(sums, -C, 0.0)
        W_sum = np.where(sums, W, np.inf)
        box = (W_sum / (1.0 + slant)).min(axis=1, initial=np.inf)
    C, W = np.where(sums, 1.0, C), np.where(sums, np.inf, W)
    x_room = _largest_x(-W, C, W, C, x_acc)  # some x_i+1 within the other rows
    x_room[still[:-1]] = 0.0
    A_end, R_end, x_acc_end = _accel_rows(ddq[-1:], dq[-1:], amax)  # the end point's limits
    x_room_end = float(_largest_x(-A_end, -R_end, A_end, -R_end, x_acc_end)[0])
    x = _fastest(C, W, x_room, x_room_end, x_vel, box, box, x_start, x_end, grid)
    if sums.any():
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (W_sum / (x[1:, None] + slant * x[:-1, None])).min(axis=1, initial=np.inf)
            ray = np.isfinite(t)
            X, Y = np.where(ray, t * x[:-1], box), np.where(ray, t * x[1:], box)
        x = _fastest(C, W, x_room, x_room_end, x_vel, X, Y, x_start, x_end, grid)
    u = np.diff(x) / (2.0 * ds)
    sd = np.sqrt(np.maximum(x, 0.0))
    with np.errstate(divide="ignore"):
        dt = 2.0 * ds / (sd[:-1] + sd[1:])
    if not np.all(np.isfinite(dt)):
        k = int(np.argmax(~np.isfinite(dt)))
        raise ValueError(f"The path cannot be followed within the limits: the path speed is "
                         f"zero on a whole interval at s = {grid[k]:.6g}")
    breaks = np.concatenate([[0.0], np.cumsum(dt)])
    timing = np.zeros((M - 1, 3, 1))
    timing[:, 0, 0], timing[:, 1, 0], timing[:, 2, 0] = grid[:-1], sd[:-1], u / 2.0
    # (the end: the last grid point at the end speed, exactly 0 at rest)
    s_of_t = JointTrajectory(breaks, timing, name="s(t)", end=np.array([[grid[-1]], [sd[-1]]]))
    return compose(geometry, s_of_t, "time-optimal")
