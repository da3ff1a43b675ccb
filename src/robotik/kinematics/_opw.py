"""Closed-form inverse kinematics of ortho-parallel arms with a spherical wrist (OPW).

The solver follows the geometry of Brandstoetter, Angerer and Hofbaur (2014): wrist centre,
shoulder (axis 1), elbow (axes 2 and 3 by the law of cosines) and a Z-Y-Z wrist (axes 4, 5,
6). It is written once on *columns*: the same code runs on Python floats (one pose, with
:mod:`math`) and on numpy arrays (a batch of poses, one pass per column), see
:func:`_solve_columns`.

Solution slot ``k`` is the configuration index ``cfx`` of ABB's confdata:

    k = 4 * [wrist centre behind axis 1] + 2 * [wrist centre behind the lower arm]
        + [theta5 < 0]

with the OPW model angles ``theta`` (equal to the robot's joint angles up to ``offsets`` and
``signs``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._columns import ARRAY, FLOAT, Column, Ops, assemble, run_batch, single
from robotik._validation import check_array
from robotik.transforms import check_pose

from ._chain import batch_shape
from ._opw_parameters import OPWParameters

__all__ = ["forward_entries", "opw_forward", "opw_inverse", "pose_entries", "solve"]

FloatArray = NDArray[np.float64]

#: relative slack on the law-of-cosines argument before a pose counts as out of reach
_REACH_TOL = 1e-12
#: a wrist centre within this fraction of the reach c2 + k of the stretched (or folded)
#: elbow is that elbow itself: the forward kinematics of a stretched arm rounds the distance
#: by ~1e-16 (c2 + k), which would otherwise give two elbow branches 1e-8 rad apart instead of
#: one; snapping moves the wrist centre by at most 1e-14 (c2 + k)
_ELBOW_EXACT = 1e-14
#: below this |sin theta5| only theta4 + theta6 (or theta4 - theta6) is determined
_WRIST_EXACT = 1e-12
#: below this distance (m) of the wrist centre from axis 1 (b = 0) theta1 is undetermined
_SHOULDER_EXACT = 1e-13
#: (m^2) c_x^2 + c_y^2 - b^2 down to -RHO2_TOL is rounding: the wrist centre is on the
#: cylinder of radius b about axis 1 (shoulder singularity for b != 0), not inside it
RHO2_TOL = 1e-14
#: and up to this fraction of c_x^2 + c_y^2 (~45 ulp) too: the front and back shoulder are
#: then one branch (the sqrt of the rounding, ~3e-9 m, would part them by ~1e-7 rad)
_RHO2_ROUNDING = 1e-14
_UNIT_SIGNS = (1, 1, 1, 1, 1, 1)


def sqrt_clip(ops: Ops, x: Column, tiny: Column) -> Column:
    """sqrt, with arguments within rounding of 0 (``-RHO2_TOL <= x <= tiny``) read as 0 and
    more negative ones (and NaN) giving NaN."""
    return ops.sqrt(ops.where(x > tiny, x, ops.where(x >= -RHO2_TOL, 0.0, math.nan)))


def _solve_columns(p: OPWParameters, R: tuple[Any, ...], P: tuple[Any, ...], hint1: Any,
                   hint4: Any, xp: Ops) -> dict[str, Any]:
    """The OPW closed form on columns (floats or arrays), in model angles theta.

    ``R`` holds the nine entries r00, r01, ..., r22 of the flange orientation in the OPW base
    frame and ``P`` its position; ``hint1``/``hint4`` are the model angles theta1/theta4 used
    where they are undetermined (shoulder singularity with b = 0, wrist singularity).

    Returns a dict with ``theta``: 8 slots (in cfx order) of 6 columns each (NaN where the
    branch does not exist), and per slot the singularity factors ``r`` (signed distance of
    the wrist centre from axis 1 along the arm's heading), ``sin_elbow``
    (sin(theta3 + psi3)) and ``sin5`` (|sin theta5|), the raw law-of-cosines argument
    ``cos_elbow`` (beyond +-1: too far / too close) and ``rho2`` (negative: the wrist centre
    is closer to axis 1 than the lateral offset b).
    """
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = R
    px, py, pz = P
    a1, a2, b, c1, c2, c3, c4 = p.a1, p.a2, p.b, p.c1, p.c2, p.c3, p.c4
    k2 = a2 * a2 + c3 * c3
    k = math.sqrt(k2)
    psi3 = math.atan2(a2, c3)
    s_len, e_len, inv4 = c2 + k, c2 - k, 1.0 / (4.0 * c2 * k)
    snap = _ELBOW_EXACT * s_len
    # wrist centre C = p - c4 * z_flange
    cx = px - c4 * r02
    cy = py - c4 * r12
    cz = pz - c4 * r22
    h2 = cx * cx + cy * cy
    # shoulder: (cos, sin) of theta1 for the front and the back branch, from
    # theta1 = atan2(cy, cx) - atan2(b, rho) and theta1 + pi - 2 atan2(b, rho)
    if b == 0.0:
        rho2 = h2
        rho = xp.sqrt(h2)
        exact = h2 < _SHOULDER_EXACT**2
        if xp.any(exact):  # wrist centre on axis 1: theta1 is free, take the hint
            cx = xp.where(exact, xp.cos(hint1), cx)
            cy = xp.where(exact, xp.sin(hint1), cy)
        shoulders = ((cx, cy), (xp.where(exact, cx, -cx), xp.where(exact, cy, -cy)))
    else:
        rho2 = h2 - b * b
        rho = sqrt_clip(xp, rho2, _RHO2_ROUNDING * h2)
        shoulders = ((cx * rho + cy * b, cy * rho - cx * b),
                     (cy * b - cx * rho, -(cy * rho + cx * b)))
    Z = cz - c1
    Xs = (rho - a1, -(rho + a1))  # wrist centre in the arm plane, relative to axis 2
    out: dict[str, list[Any]] = {key: [None] * 8 for key in
                                 ("theta", "r", "sin_elbow", "sin5", "cos_elbow")}
    for sh in (0, 1):
        X = Xs[sh]
        cos1, sin1 = shoulders[sh]
        t1 = xp.atan2(sin1, cos1)
        n1 = xp.sqrt(cos1 * cos1 + sin1 * sin1)
        n1 = xp.where(n1 > 0.0, n1, 1.0)
        co1, s1 = cos1 / n1, sin1 / n1
        # the elbow angle beta (0 = stretched) from the distance D of the wrist centre from
        # axis 2, by the half-angle forms of the law of cosines, which stay exact next to the
        # stretched (D = c2 + k) and the folded (D = |c2 - k|) arm, where the textbook
        # cos(beta) = (D^2 - c2^2 - k^2) / (2 c2 k) and arccos lose half the digits:
        #   sin^2(beta/2) = (c2 + k - D)(c2 + k + D) / (4 c2 k),
        #   cos^2(beta/2) = (D - c2 + k)(D + c2 - k) / (4 c2 k)
        D = xp.hypot(X, Z)
        sin2h = (s_len - D) * (s_len + D) * inv4
        cos2h = (D - e_len) * (D + e_len) * inv4
        cos_raw = xp.where(sin2h < 0.5, 1.0 - 2.0 * sin2h, 2.0 * cos2h - 1.0)
        # within rounding of fully stretched or folded: exactly so (one branch, not two
        # 1e-8 rad apart); beyond the reach tolerance (or NaN): no solution
        sin2h = xp.where(xp.abs(s_len - D) <= snap, 0.0, sin2h)
        cos2h = xp.where(xp.abs(D - abs(e_len)) <= snap, 0.0, cos2h)
        reach = (sin2h >= -_REACH_TOL) & (cos2h >= -_REACH_TOL)
        sh_ = xp.sqrt(xp.where(sin2h > 0.0, sin2h, 0.0))
        ch_ = xp.sqrt(xp.where(cos2h > 0.0, cos2h, 0.0))
        beta = xp.where(reach, 2.0 * xp.atan2(sh_, ch_), math.nan)
        nan = 0.0 * beta  # NaN where the elbow cannot reach
        t1 = t1 + nan
        sin_beta = 2.0 * sh_ * ch_ + nan
        A = e_len + 2.0 * k * ch_ * ch_ + nan  # c2 + k cos(beta), exact when folded
        # Rz(-theta1) applied to the columns of R (shared by both elbows)
        ux0, ux1, ux2 = co1 * r00 + s1 * r10, co1 * r01 + s1 * r11, co1 * r02 + s1 * r12
        m10, m11, m12 = co1 * r10 - s1 * r00, co1 * r11 - s1 * r01, co1 * r12 - s1 * r02
        for el in (0, 1):
            sgn = 1.0 if el == 0 else -1.0
            B = sgn * k * sin_beta
            # theta2 = atan2(X, Z) - atan2(B, A), as one atan2 (no wrapping needed)
            t2 = xp.atan2(X * A - Z * B, Z * A + X * B)
            t3 = sgn * beta - psi3
            t23 = t2 + t3
            s23, c23 = xp.sin(t23), xp.cos(t23)
            # M = R_0c^T R with R_0c = Rz(theta1) Ry(theta2 + theta3)
            m00 = c23 * ux0 - s23 * r20
            m01 = c23 * ux1 - s23 * r21
            m02 = c23 * ux2 - s23 * r22
            m22 = s23 * ux2 + c23 * r22
            sin5 = xp.sqrt(m02 * m02 + m12 * m12)
            # theta4 = atan2(m12, m02); Rz(-theta4) M = Ry(theta5) Rz(theta6) gives theta5,
            # theta6 (scaled by sin5 > 0, which atan2 ignores)
            y6 = m02 * m10 - m12 * m00
            x6 = m02 * m11 - m12 * m01
            wrists = [(xp.atan2(m12, m02), xp.atan2(sin5, m22), xp.atan2(y6, x6)),
                      (xp.atan2(-m12, -m02), xp.atan2(-sin5, m22), xp.atan2(-y6, -x6))]
            exact5 = sin5 < _WRIST_EXACT
            if xp.any(exact5):  # only theta4 +- theta6 is fixed: theta4 = hint
                s4, co4 = xp.sin(hint4), xp.cos(hint4)
                # sin theta5 (below _WRIST_EXACT) with the sign of the slot's label, so that
                # the wrist bit of the solution's confdata is the slot's (moves the flange's
                # orientation by at most 2 _WRIST_EXACT rad)
                y5 = xp.abs(co4 * m02 + s4 * m12)
                t6h = xp.atan2(co4 * m10 - s4 * m00, co4 * m11 - s4 * m01)
                t4h = xp.atan2(s4, co4)
                wrists = [(xp.where(exact5, t4h, t4), xp.where(exact5, xp.atan2(sg * y5, m22), t5),
                           xp.where(exact5, t6h, t6))
                          for (t4, t5, t6), sg in zip(wrists, (1.0, -1.0), strict=True)]
            for wr in (0, 1):
                slot = 4 * sh + 2 * el + wr
                out["theta"][slot] = [t1, t2, t3, *wrists[wr]]
                out["r"][slot] = rho if sh == 0 else -rho
                out["sin_elbow"][slot] = B / k
                out["sin5"][slot] = sin5
                out["cos_elbow"][slot] = cos_raw
    out["rho2"] = rho2
    return out


def pose_entries(T: FloatArray) -> tuple[Any, ...]:
    """The 12 entries r00..r22, px, py, pz of ``T``: floats for one pose, else contiguous
    arrays of shape (N,) with N the flattened batch size."""
    if T.ndim == 2:
        rows = T.tolist()
        return (*rows[0][:3], *rows[1][:3], *rows[2][:3], rows[0][3], rows[1][3], rows[2][3])
    flat = T.reshape(-1, 16).T.copy()
    return tuple(flat[i] for i in (0, 1, 2, 4, 5, 6, 8, 9, 10, 3, 7, 11))


def _check_params(params: Any) -> OPWParameters:
    if not isinstance(params, OPWParameters):
        raise ValueError(f"Expected params to be OPWParameters, got {type(params).__name__}")
    return params


def solve(params: OPWParameters, T: FloatArray, hint: FloatArray | None, *,
           info: bool = False, cols: tuple[Any, ...] | None = None
           ) -> tuple[FloatArray, dict[str, Any]]:
    """Solve validated poses ``T`` (..., 4, 4): joint angles (..., 8, 6) and, with ``info``,
    the per-slot factors of :func:`_solve_columns` as arrays of shape (..., 8), and
    ``factors``: ``r``, ``sin_elbow`` and ``sin5`` stacked, shape (..., 3, 8)."""
    offsets, signs = params.offsets, params.signs
    batch = T.shape[:-2]
    if cols is None:
        cols = pose_entries(T)
    if hint is None:
        h1: Any = -offsets[0]
        h4: Any = -offsets[3]
    else:
        h1 = signs[0] * hint[..., 0] - offsets[0]
        h4 = signs[3] * hint[..., 3] - offsets[3]
    shift = np.array(offsets)
    if not batch:
        res = _solve_columns(params, cols[:9], cols[9:], float(h1), float(h4), FLOAT)
        q = np.array(res["theta"]) + shift
        if signs != _UNIT_SIGNS:
            q *= np.array(signs, dtype=float)
        extra: dict[str, Any] = {}
        if info:
            keys = ("r", "sin_elbow", "sin5", "cos_elbow")
            arr = np.array([res[key] for key in keys])
            extra = dict(zip(keys, arr, strict=True))
            extra["factors"] = arr[:3]
            extra["rho2"] = res["rho2"]
        return q, extra
    n = cols[0].shape[0]
    if hint is not None:
        h1 = np.broadcast_to(h1, batch).reshape(n)
        h4 = np.broadcast_to(h4, batch).reshape(n)
    with np.errstate(invalid="ignore", divide="ignore"):
        res = _solve_columns(params, cols[:9], cols[9:], h1, h4, ARRAY)
    theta = np.empty((8, 6, n))
    for slot, columns in enumerate(res["theta"]):
        for j, col in enumerate(columns):
            theta[slot, j] = col
    theta += shift[:, None]
    if signs != _UNIT_SIGNS:
        theta *= np.array(signs, dtype=float)[:, None]
    q = np.ascontiguousarray(np.moveaxis(theta, -1, 0)).reshape(*batch, 8, 6)
    extra = {}
    if info:
        for key in ("r", "sin_elbow", "sin5", "cos_elbow"):
            extra[key] = np.stack(np.broadcast_arrays(*res[key]), axis=-1).reshape(*batch, 8)
        extra["factors"] = np.stack([extra[key] for key in ("r", "sin_elbow", "sin5")], axis=-2)
        extra["rho2"] = np.broadcast_to(res["rho2"], (n,)).reshape(batch)
    return q, extra


def opw_inverse(params: OPWParameters, T: ArrayLike, *, q_near: ArrayLike | None = None
                ) -> FloatArray:
    """All 8 closed-form inverse kinematics solutions of an OPW arm.

    Parameters
    ----------
    params : OPWParameters
        Geometry, joint offsets and signs of the arm.
    T : array_like, shape (..., 4, 4)
        Flange poses ``T_0_flange`` in the arm's base frame (the OPW frame 0: z along axis
        1, at the base plane).
    q_near : array_like, shape (..., 6), optional
        Joint angles used where the pose does not determine them: ``q4`` at the wrist
        singularity (``sin q5 = 0``, only ``q4 + q6`` is fixed) and ``q1`` when the wrist
        centre lies on axis 1 (``b = 0``). Default: zeros (the robot's zero
        configuration). Its batch shape broadcasts with that of ``T``.

    Returns
    -------
    q : ndarray, shape (..., 8, 6)
        Joint angles in rad; row ``k`` is configuration ``cfx = k`` (ABB confdata:
        ``k = 4 * [wrist centre behind axis 1] + 2 * [wrist centre behind the lower arm] +
        [theta5 < 0]``). Rows of branches that do not exist (pose out of reach) are NaN.
        Model angles theta1, theta2, theta4, theta5, theta6 and ``theta3 + psi3`` lie in
        [-pi, pi] (atan2 gives -pi for a sine of -0.0); ``q = signs * (theta + offsets)``.
        No joint limits are applied (see ``SerialRobot.inverse_kinematics``). Where two
        branches coincide (singular poses) both rows hold the same solution (at the wrist
        singularity, ``|sin theta5| < 1e-12``, up to the sign of theta5: each row has its
        own cfx bit).

    Raises
    ------
    ValueError
        If ``params`` is not an :class:`OPWParameters`, ``T`` is not a (batch of) rigid
        homogeneous transform(s) (within 1e-6, NaN/inf rejected) or ``q_near`` has a
        wrong shape, NaN/inf or a batch shape that does not broadcast with ``T``.

    Notes
    -----
    With the wrist centre :math:`C = p - c_4 R e_z`, the shoulder angle and the distance
    :math:`\\rho` of the wrist centre from axis 1 in the arm plane are

    .. math::

        \\rho = \\sqrt{c_x^2 + c_y^2 - b^2}, \\quad
        \\theta_1 = \\operatorname{atan2}(c_y, c_x) - \\operatorname{atan2}(b, \\rho)
        \\ (\\text{front}), \\quad
        \\theta_1 + \\pi - 2 \\operatorname{atan2}(b, \\rho)\\ (\\text{back}).

    In the arm plane, with :math:`X = \\pm\\rho - a_1`, :math:`Z = c_z - c_1`,
    :math:`\\kappa = \\sqrt{a_2^2 + c_3^2}`, :math:`\\psi_3 = \\operatorname{atan2}(a_2, c_3)`,
    the elbow follows from the law of cosines and the shoulder pitch from one atan2:

    .. math::

        \\cos(\\theta_3 + \\psi_3) = \\frac{X^2 + Z^2 - c_2^2 - \\kappa^2}{2 c_2 \\kappa},
        \\quad
        \\theta_2 = \\operatorname{atan2}(X, Z)
        - \\operatorname{atan2}(\\kappa \\sin(\\theta_3 + \\psi_3),
                                c_2 + \\kappa \\cos(\\theta_3 + \\psi_3)).

    The wrist is the Z-Y-Z decomposition of
    :math:`M = (R_z(\\theta_1) R_y(\\theta_2 + \\theta_3))^T R`: :math:`\\theta_4 =
    \\operatorname{atan2}(m_{12}, m_{02})` (or :math:`+\\pi`), then :math:`\\theta_5` and
    :math:`\\theta_6` from :math:`R_z(-\\theta_4) M = R_y(\\theta_5) R_z(\\theta_6)`, which stays
    exact near :math:`\\sin\\theta_5 = 0`. Computing :math:`\\theta_2` by atan2 from
    :math:`\\theta_3` (instead of a second arccos, as in the paper) keeps the pose error at
    rounding level next to the stretched-arm singularity.

    References
    ----------
    M. Brandstoetter, A. Angerer, M. Hofbaur: "An analytical solution of the inverse
    kinematics problem of industrial serial manipulators with an ortho-parallel basis and a
    spherical wrist", Austrian Robotics Workshop 2014.

    Examples
    --------
    The IRB 1100-4/0.58 at the worked example's joint angles:

    >>> from robotik.kinematics import OPWParameters, opw_forward, opw_inverse
    >>> p = OPWParameters(a1=0.0, a2=-0.010, b=0.0, c1=0.327, c2=0.280, c3=0.300, c4=0.064,
    ...                   offsets=(0, 0, -np.pi / 2, 0, 0, 0))
    >>> q = np.deg2rad([20, 10, -30, 40, 50, 60])
    >>> sols = opw_inverse(p, opw_forward(p, q))
    >>> sols.shape
    (8, 6)
    >>> np.round(np.rad2deg(sols[0]), 6)
    array([ 20.,  10., -30.,  40.,  50.,  60.])
    >>> bool(np.allclose(opw_forward(p, sols), opw_forward(p, q)))
    True
    """
    params = _check_params(params)
    Ta = check_pose(T)
    hint = None
    if q_near is not None:
        hint = check_array(q_near, "q_near", (6,), what="joint values")
        batch = batch_shape(Ta, hint, ("T", "q_near"))
        Ta = np.broadcast_to(Ta, (*batch, 4, 4))
        hint = np.broadcast_to(hint, (*batch, 6))
    return solve(params, Ta, hint)[0]


def opw_forward(params: OPWParameters, q: ArrayLike) -> FloatArray:
    """Flange pose of an OPW arm, ``T_0_flange``, shape (..., 4, 4).

    Parameters
    ----------
    params : OPWParameters
        Geometry, joint offsets and signs.
    q : array_like, shape (..., 6)
        Joint angles in rad (the robot's, i.e. ``q = signs * (theta + offsets)``).

    Returns
    -------
    ndarray, shape (..., 4, 4)
        Flange poses in the OPW base frame. NaN joint values give NaN poses.

    Raises
    ------
    ValueError
        If ``q`` does not have shape (..., 6).

    Notes
    -----
    With :math:`\\theta = s \\odot q - o`, :math:`\\kappa`, :math:`\\psi_3` as in
    :func:`opw_inverse`:

    .. math::

        C = R_z(\\theta_1) \\begin{bmatrix} a_1 + c_2 \\sin\\theta_2
            + \\kappa \\sin(\\theta_2 + \\theta_3 + \\psi_3) \\\\ b \\\\
            c_2 \\cos\\theta_2 + \\kappa \\cos(\\theta_2 + \\theta_3 + \\psi_3)
            \\end{bmatrix} + c_1 e_z, \\quad
        R = R_z(\\theta_1) R_y(\\theta_2 + \\theta_3) R_z(\\theta_4) R_y(\\theta_5)
            R_z(\\theta_6), \\quad p = C + c_4 R e_z.

    Examples
    --------
    >>> from robotik.kinematics import OPWParameters, opw_forward
    >>> p = OPWParameters(a1=0.0, a2=-0.010, b=0.0, c1=0.327, c2=0.280, c3=0.300, c4=0.064,
    ...                   offsets=(0, 0, -np.pi / 2, 0, 0, 0))
    >>> T = opw_forward(p, np.zeros(6))
    >>> np.round(T[:3, 3], 6)  # IRB 1100-4/0.58 flange at home, m
    array([0.364, 0.   , 0.617])
    """
    p = _check_params(params)
    qa = check_array(q, "q", (6,), what="joint values", finite=False)
    values = single(qa, (6,))
    if values is not None:
        return assemble([*forward_entries(FLOAT, p, values), *_BOTTOM], None, (4, 4))

    def kernel(ops: Ops, cols: list[Column]) -> list[Column]:
        return [*forward_entries(ops, p, cols), *_BOTTOM]

    return run_batch(kernel, [qa], qa.shape[:-1], 16).reshape(*qa.shape[:-1], 4, 4)


_BOTTOM = (0.0, 0.0, 0.0, 1.0)


def forward_entries(ops: Ops, p: OPWParameters, q: Sequence[Column]) -> list[Column]:
    """The 12 entries (row-major 3x4) of the OPW flange pose for joint angles ``q``."""
    th = [s * x - o for s, x, o in zip(p.signs, q, p.offsets, strict=True)]
    k = math.hypot(p.a2, p.c3)
    psi3 = math.atan2(p.a2, p.c3)
    t23 = th[1] + th[2]
    s1, co1 = ops.sin(th[0]), ops.cos(th[0])
    s23, c23 = ops.sin(t23), ops.cos(t23)
    x1 = p.a1 + p.c2 * ops.sin(th[1]) + k * ops.sin(t23 + psi3)
    z1 = p.c2 * ops.cos(th[1]) + k * ops.cos(t23 + psi3)
    s4, co4 = ops.sin(th[3]), ops.cos(th[3])
    s5, co5 = ops.sin(th[4]), ops.cos(th[4])
    s6, co6 = ops.sin(th[5]), ops.cos(th[5])
    # R_ce = Rz(t4) Ry(t5) Rz(t6)
    e = [[co4 * co5 * co6 - s4 * s6, -co4 * co5 * s6 - s4 * co6, co4 * s5],
         [s4 * co5 * co6 + co4 * s6, -s4 * co5 * s6 + co4 * co6, s4 * s5],
         [-s5 * co6, s5 * s6, co5]]
    R: list[list[Column]] = [[0.0] * 3 for _ in range(3)]
    for j in range(3):
        # R_0c = Rz(t1) Ry(t23) applied to column j of R_ce
        vx = c23 * e[0][j] + s23 * e[2][j]
        vy = e[1][j]
        R[0][j] = co1 * vx - s1 * vy
        R[1][j] = s1 * vx + co1 * vy
        R[2][j] = -s23 * e[0][j] + c23 * e[2][j]
    px = co1 * x1 - s1 * p.b + p.c4 * R[0][2]
    py = s1 * x1 + co1 * p.b + p.c4 * R[1][2]
    pz = z1 + p.c1 + p.c4 * R[2][2]
    return [*R[0], px, *R[1], py, *R[2], pz]
