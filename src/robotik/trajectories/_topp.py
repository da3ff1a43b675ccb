"""Time-optimal time scaling of a joint path (phase plane, reachability form of TOPP)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._validation import check_array, check_count, check_scalar

from ._pieces import check_limit, compose
from ._trajectory import JointTrajectory
from ._via import spline

__all__ = ["time_optimal"]

FloatArray = NDArray[np.float64]


def _interval(c: FloatArray, d: FloatArray, lo: float, hi: float) -> tuple[float, float]:
    """The x in [lo, hi] with c x <= d for every row."""
    for ci, di in zip(c.tolist(), d.tolist(), strict=True):
        if ci > 0:
            hi = min(hi, di / ci)
        elif ci < 0:
            lo = max(lo, di / ci)
        elif di < 0:
            return 1.0, 0.0
    return lo, hi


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
    :math:`\\dot q = q'(s)\\dot s` and :math:`\\ddot q = q'(s) u + q''(s) x`, so the limits
    are, at each grid point :math:`s_i`, the linear constraints
    :math:`|q'_j| \\sqrt{x} \\le \\dot q_{max,j}` and :math:`|q'_j u + q''_j x| \\le
    \\ddot q_{max,j}`, and :math:`x_{i+1} = x_i + 2 u_i (s_{i+1} - s_i)` with :math:`u`
    constant on each interval. The acceleration limits hold at both ends of each interval:
    at :math:`s_{i+1}` with :math:`x_{i+1} = x_i + 2 u_i \\Delta s_i`, again rows
    :math:`|(q'_j + 2 \\Delta s_i q''_j) u + q''_j x| \\le \\ddot q_{max,j}` (the
    *interpolation* scheme). Imposed at :math:`s_i` only, a joint whose :math:`q'` passes
    through zero (a path that turns back) allows a huge :math:`u_i` there, and the
    acceleration at the interval's end exceeded the limit 2 to 5 times over whatever
    ``n_grid``. A backward pass computes the largest :math:`x_i` from which
    the end can still be reached (the controllable sets), a forward pass then takes the
    largest :math:`u_i` that stays inside them (Pham and Pham, *A new approach to
    time-optimal path parameterization based on reachability analysis*, IEEE T-RO 2018;
    the same discretisation as toppra's default). The time of interval i is
    :math:`2\\Delta s_i / (\\sqrt{x_i} + \\sqrt{x_{i+1}})`. The limits hold at the grid
    points; between them they can be exceeded by a discretisation error. It falls with
    ``n_grid`` where :math:`q'` is regular (random waypoints, a joint with a tight speed
    limit where its :math:`|q'_j|` changes fast: 25 % over at ``n_grid = 100``, 1 % at
    1000), but stays near 2 % next to a point with :math:`q' = 0` (the ends of a quintic
    path) whatever ``n_grid``; toppra's timings show the same errors.

    Segments of a JointTrajectory path on which q is constant (a dwell in s) take no time:
    they are left out. Where the path stands still between two pieces that move
    (:math:`q' = q'' = 0` for every joint, as where two rest-to-rest quintics meet), the
    timing stops (:math:`\\dot s = 0`): that point's own limits leave :math:`x` free, and
    the acceleration next to it came out 2.2 times the limit for every ``n_grid`` (toppra's
    too). Two pieces that continue in the same direction could be passed without a stop:
    give waypoints (one spline) to get that faster motion.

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
        P = check_array(path, "path")
        if P.ndim == 1:
            P = P[:, None]
        if P.ndim != 2 or P.shape[0] < 2:
            raise ValueError(f"Expected path with shape (m, n), m >= 2, got shape {P.shape}")
        geometry = spline(np.linspace(0.0, 1.0, P.shape[0]), P, bc_type="not-a-knot")
    n = geometry.n_joints
    vmax = check_limit(qd_lim, "qd_max", n, allow_inf=True)
    amax = check_limit(qdd_lim, "qdd_max", n)
    N = check_count(n_grid, "n_grid", 2)
    x_start = check_scalar(sd_start, "sd_start", nonnegative=True) ** 2
    x_end = check_scalar(sd_end, "sd_end", nonnegative=True) ** 2
    s0, s1 = float(geometry.breaks[0]), float(geometry.breaks[-1])
    if not s1 > s0:
        raise ValueError("Expected a path with a parameter range of positive length")
    q_rest = geometry.sample(s0)[0]
    moved = _without_rests(geometry)  # a dwell in s is no motion: it takes no time
    if moved is None:
        raise ValueError(f"Expected a path that moves, got one of zero length (it stays at "
                         f"q = {np.round(q_rest, 12).tolist()})")
    geometry = moved
    s0, s1 = float(geometry.breaks[0]), float(geometry.breaks[-1])
    grid = np.unique(np.concatenate([np.linspace(s0, s1, N + 1), geometry.breaks]))
    # every segment gets a grid point inside it (a rest-to-rest piece that spans a whole grid
    # interval would otherwise be seen only where it stands still)
    b = geometry.breaks
    lone = ((np.searchsorted(grid, b[1:], side="left")
             - np.searchsorted(grid, b[:-1], side="right")) == 0) & (np.diff(b) > 0)
    if lone.any():
        grid = np.unique(np.concatenate([grid, 0.5 * (b[:-1] + b[1:])[lone]]))
    _, dq, ddq = geometry.sample(grid)
    ds = np.diff(grid)
    M = grid.size
    # u bounds per joint: lower = -alpha - r x, upper = alpha - r x (alpha = a/|q'|)
    moving = np.abs(dq) > 1e-12
    if not moving.any():
        raise ValueError(f"Expected a path that moves, got one of zero length (it stays at "
                         f"q = {np.round(q_rest, 12).tolist()})")
    # where the path stands still (q' = q'' = 0 for every joint: two rest-to-rest pieces
    # meet) its own limits leave x free, and the acceleration next to it came out 2.2 times
    # the limit whatever n_grid (toppra's too): the timing stops there, as at a path end
    still = np.asarray(~moving.any(axis=1) & ~(np.abs(ddq) > 1e-12).any(axis=1))
    still[[0, -1]] = False
    with np.errstate(divide="ignore", invalid="ignore"):
        alpha = np.where(moving, amax / np.abs(dq), np.inf)
        r = np.where(moving, ddq / np.where(moving, dq, 1.0), 0.0)
        x_vel = np.where(moving, (vmax / np.abs(dq)) ** 2, np.inf).min(axis=1)
        x_acc = np.where(~moving & (np.abs(ddq) > 0), amax / np.abs(ddq), np.inf).min(axis=1)
        # the same limits at the end of each interval, with x_{i+1} = x_i + 2 ds_i u_i:
        # |(q'_{i+1} + 2 ds_i q''_{i+1}) u + q''_{i+1} x| <= qdd_max, rows of the same form
        c_end = dq[1:] + 2.0 * ds[:, None] * ddq[1:]
        moving_end = np.abs(c_end) > 1e-12
        alpha_end = np.where(moving_end, amax / np.abs(c_end), np.inf)
        r_end = np.where(moving_end, ddq[1:] / np.where(moving_end, c_end, 1.0), 0.0)
        x_acc_end = np.where(~moving_end & (np.abs(ddq[1:]) > 0), amax / np.abs(ddq[1:]),
                             np.inf).min(axis=1)
    x_hi = np.minimum(x_vel, x_acc)
    # rows of interval i: the limits at s_i and at s_{i+1}; the last point has its own only
    A = np.concatenate([alpha[:-1], alpha_end], axis=1)
    R = np.concatenate([r[:-1], r_end], axis=1)
    x_top = np.concatenate([np.minimum(x_hi[:-1], x_acc_end), x_hi[-1:]])
    # L(x) <= H(x): (r_k - r_j) x <= alpha_j + alpha_k for every pair of rows (all points
    # at once; the last point has only its own rows, padded with free ones)
    a_pts = np.concatenate([A, np.concatenate([alpha[-1:], np.full((1, n), np.inf)], axis=1)])
    r_pts = np.concatenate([R, np.concatenate([r[-1:], np.zeros((1, n))], axis=1)])
    pair_c = (r_pts[:, None, :] - r_pts[:, :, None]).reshape(M, -1)
    pair_d = (a_pts[:, None, :] + a_pts[:, :, None]).reshape(M, -1)
    finite = np.isfinite(pair_d)  # a pair with a free row does not constrain x
    with np.errstate(divide="ignore", invalid="ignore"):
        bound = pair_d / pair_c
    feas_hi = np.minimum(x_top, np.where(finite & (pair_c > 0), bound, np.inf).min(axis=1))
    feas_lo = np.maximum(0.0, np.where(finite & (pair_c < 0), bound, -np.inf).max(axis=1))
    blocked = (finite & (pair_c == 0.0) & (pair_d < 0.0)).any(axis=1)  # (never: alpha > 0)
    feas_lo[blocked], feas_hi[blocked] = 1.0, 0.0
    feas_hi[still] = np.minimum(feas_hi[still], 0.0)
    # backward pass: controllable sets K_i = [k_lo, k_hi]
    k_lo, k_hi = np.zeros(M), np.zeros(M)
    k_lo[-1] = k_hi[-1] = x_end
    if not feas_lo[-1] <= x_end <= feas_hi[-1] * (1 + 1e-12):
        raise ValueError(f"Expected sd_end^2 within [{feas_lo[-1]:.6g}, {feas_hi[-1]:.6g}] "
                         f"at the end of the path, got {x_end:.6g}")
    sel_j = np.isfinite(A)
    for i in range(M - 2, -1, -1):
        h2 = 2.0 * ds[i]
        sj = sel_j[i]
        # x + 2 ds L(x) <= k_hi[i+1] and x + 2 ds H(x) >= k_lo[i+1]
        c = np.concatenate([1.0 - h2 * R[i, sj], -(1.0 - h2 * R[i, sj])])
        d = np.concatenate([k_hi[i + 1] + h2 * A[i, sj], -(k_lo[i + 1] - h2 * A[i, sj])])
        if not sj.any():  # no joint moves here: u is free
            c = np.array([1.0, -1.0])
            d = np.array([np.inf, np.inf])
        lo, hi = _interval(c, d, float(feas_lo[i]), float(feas_hi[i]))
        if lo > hi * (1 + 1e-12) + 1e-300:
            raise ValueError(f"The path cannot be followed within the limits: no feasible path "
                             f"speed at s = {grid[i]:.6g}")
        k_lo[i], k_hi[i] = lo, max(hi, lo)
    if not k_lo[0] * (1 - 1e-12) <= x_start <= k_hi[0] * (1 + 1e-12):
        raise ValueError(f"Expected sd_start^2 within [{k_lo[0]:.6g}, {k_hi[0]:.6g}] so that "
                         f"the end can be reached, got {x_start:.6g}")
    # forward pass: the largest u that stays controllable
    x = np.empty(M)
    u = np.empty(M - 1)
    x[0] = min(max(x_start, k_lo[0]), k_hi[0])
    for i in range(M - 1):
        sj = sel_j[i]
        H = float(np.min(A[i, sj] - R[i, sj] * x[i])) if sj.any() else math.inf
        u[i] = min(H, (k_hi[i + 1] - x[i]) / (2.0 * ds[i]))
        x[i + 1] = min(max(x[i] + 2.0 * ds[i] * u[i], k_lo[i + 1]), k_hi[i + 1])
        u[i] = (x[i + 1] - x[i]) / (2.0 * ds[i])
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
    s_of_t = JointTrajectory(breaks, timing, name="s(t)")
    return compose(geometry, s_of_t, "time-optimal")
