"""Twists: the SE(3) exponential and logarithm, and the adjoint of a transform.

A twist ``xi = [v; w]`` (shape (..., 6)) is linear first, angular second, as robotik's
spatial vectors and Jacobian rows ``[Jv; Jw]`` and Pinocchio's ``Motion``. Lynch and Park
(*Modern Robotics*), pytransform3d and scipy's ``RigidTransform`` order them ``[w; v]``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, NoReturn

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._columns import ARRAY, FLOAT, assemble, columns, run_batch, run_items, single
from robotik._validation import all_finite
from robotik.rotations._axis_angle import axis_angle_kernel
from robotik.rotations._checks import ATOL, as_float_array
from robotik.rotations._rotation_vector import rotation_vector_kernel
from robotik.transforms._transform import check_transform

__all__ = ["adjoint", "transform_from_twist", "twist_exp_kernel", "twist_from_transform",
           "twist_log_kernel"]

FloatArray = NDArray[np.float64]

#: Below this angle (rad) the coefficients of V and V^-1 are summed as power series in
#: theta^2; above it the closed forms lose at most a few ulps (their cancellation grows as
#: 1 / theta^2 towards 0).
_SERIES_BELOW = 1.0
#: (theta - sin theta) / theta^3 = sum_k (-1)^k theta^2k / (2k + 3)!, k = 0..8: the first
#: omitted term is below 1e-19 of the sum for theta < 1.
_C_SERIES = tuple((-1.0) ** k / math.factorial(2 * k + 3) for k in range(9))
#: (1 - (theta / 2) cot(theta / 2)) / theta^2 = sum_n (-1)^(n+1) B_2n theta^(2n-2) / (2n)!
#: (B_2n the Bernoulli numbers), n = 1..12: the first omitted term is below 2e-18 of the sum
#: for theta < 1.
_D_SERIES = (1 / 12, 1 / 720, 1 / 30240, 1 / 1209600, 1 / 47900160, 691 / 1307674368000,
             1 / 74724249600, 3617 / 10670622842880000, 43867 / 5109094217170944000,
             174611 / 802857662698291200000, 77683 / 14101100039391805440000,
             236364091 / 1693824136731743669452800000)


def _horner(s: Any, coefficients: Sequence[float]) -> Any:
    """``sum_k coefficients[k] s^k`` (Horner's scheme; floats or columns)."""
    acc: Any = coefficients[-1]
    for c in coefficients[-2::-1]:
        acc = acc * s + c
    return acc


def _v_coefficients(ops: Any, t: Any, s: Any) -> tuple[Any, Any]:
    """``(1 - cos t) / t^2`` and ``(t - sin t) / t^3`` for ``t = |w|``, ``s = t^2``.

    The first is ``sinc(t / 2)^2 / 2`` (accurate at every angle, the factor of the SO(3)
    exponential), the second a power series below :data:`_SERIES_BELOW`. Above it the
    closed form divides by ``t^2`` and then by ``t``: ``t^3`` would overflow from
    ``t = 5.6e102`` on, giving ``c = 0`` and ``V(w) v = v`` instead of its component along
    ``w`` (``t^2`` overflows only where ``s`` does, and that is refused).
    """
    half = ops.sinc(0.5 * t)
    b = 0.5 * half * half
    small = t < _SERIES_BELOW
    ts = ops.where(small, 1.0, t)  # (the closed form is evaluated in either branch)
    c = ops.where(small, _horner(s, _C_SERIES), (ts - ops.sin(ts)) / (ts * ts) / ts)
    return b, c


def _v_inverse_coefficient(ops: Any, t: Any, s: Any) -> Any:
    """``(1 - t sin t / (2 (1 - cos t))) / t^2 = (1 - (t/2) cot(t/2)) / t^2`` for t in [0, pi].

    A power series below :data:`_SERIES_BELOW`, the half-angle form above (finite at pi,
    where it is 1 / pi^2).
    """
    small = t < _SERIES_BELOW
    h = 0.5 * ops.where(small, 1.0, t)
    direct = (1.0 - h * ops.cos(h) / ops.sin(h)) / (4.0 * h * h)
    return ops.where(small, _horner(s, _D_SERIES), direct)


def _cross(a0: Any, a1: Any, a2: Any, b0: Any, b1: Any, b2: Any) -> tuple[Any, Any, Any]:
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


def twist_exp_kernel(ops: Any, xi: Sequence[Any]) -> list[Any]:
    """The 16 entries (row-major) of ``exp(xi)`` for the 6 entries of ``xi = [v; w]``.

    ``ops`` is :data:`FLOAT` or :data:`ARRAY` (typed Any: ``where`` gets bool columns).
    No checks: NaN gives NaN, and ``math.sin(inf)`` raises for ``|w|^2`` beyond float64.
    """
    v0, v1, v2, w0, w1, w2 = xi
    r = rotation_vector_kernel(ops, w0, w1, w2)
    s = w0 * w0 + w1 * w1 + w2 * w2
    b, c = _v_coefficients(ops, ops.sqrt(s), s)
    x0, x1, x2 = _cross(w0, w1, w2, v0, v1, v2)  # w x v
    y0, y1, y2 = _cross(w0, w1, w2, x0, x1, x2)  # w x (w x v)
    return [r[0], r[1], r[2], v0 + b * x0 + c * y0,
            r[3], r[4], r[5], v1 + b * x1 + c * y1,
            r[6], r[7], r[8], v2 + b * x2 + c * y2,
            0.0, 0.0, 0.0, 1.0]


def twist_log_kernel(ops: Any, e: Sequence[Any]) -> list[Any]:
    """The 6 entries of ``log(T) = [v; w]`` for the 16 entries (row-major) of a rigid ``T``.

    The rotation part is the robust SO(3) logarithm of
    :func:`robotik.rotations.axis_angle_from_matrix` (angle in [0, pi]).
    """
    kx, ky, kz, t = axis_angle_kernel([e[0], e[1], e[2], e[4], e[5], e[6], e[8], e[9], e[10]],
                                      ops)
    p0, p1, p2 = e[3], e[7], e[11]
    w0, w1, w2 = t * kx, t * ky, t * kz
    d = _v_inverse_coefficient(ops, t, t * t)
    x0, x1, x2 = _cross(w0, w1, w2, p0, p1, p2)  # w x p
    y0, y1, y2 = _cross(w0, w1, w2, x0, x1, x2)  # w x (w x p)
    return [p0 - 0.5 * x0 + d * y0, p1 - 0.5 * x1 + d * y1, p2 - 0.5 * x2 + d * y2,
            w0, w1, w2]


def _adjoint_kernel(e: Sequence[Any]) -> list[Any]:
    """The 36 entries (row-major) of ``[[R, [p]x R], [0, R]]`` of the 16 entries of T."""
    r00, r01, r02, p0, r10, r11, r12, p1, r20, r21, r22, p2 = e[:12]
    # column j of [p]x R is p x (column j of R)
    a0, a1, a2 = _cross(p0, p1, p2, r00, r10, r20)
    b0, b1, b2 = _cross(p0, p1, p2, r01, r11, r21)
    c0, c1, c2 = _cross(p0, p1, p2, r02, r12, r22)
    return [r00, r01, r02, a0, b0, c0,
            r10, r11, r12, a1, b1, c1,
            r20, r21, r22, a2, b2, c2,
            0.0, 0.0, 0.0, r00, r01, r02,
            0.0, 0.0, 0.0, r10, r11, r12,
            0.0, 0.0, 0.0, r20, r21, r22]


def twist_from_transform(T: ArrayLike, *, atol: float = ATOL) -> FloatArray:
    """The SE(3) logarithm: twist coordinates ``xi = [v; w]`` with ``exp(xi) = T``.

    Parameters
    ----------
    T : array_like, shape (..., 4, 4)
        Rigid homogeneous transforms ``T_a_b`` (checked within ``atol``, not repaired).
    atol : float
        Tolerance of the rigidity check (:func:`check_transform`).

    Returns
    -------
    ndarray, shape (..., 6)
        ``[v; w]``, linear part first: ``w`` is the rotation vector of ``R`` (angle
        ``|w|`` in [0, pi], as :func:`robotik.rotations.axis_angle_from_matrix`) and
        ``v = V(w)^{-1} p``. The constant twist that carries frame a into frame b in unit
        time: ``transform_from_twist(t * xi)`` for t from 0 to 1 is the screw motion from
        the identity to ``T``. At angle exactly pi, ``w`` and ``-w`` give the same rotation
        and the axis is signed as in ``axis_angle_from_matrix`` (first nonzero entry
        positive); ``v`` belongs to the ``w`` returned, so ``exp(log T) = T`` holds there
        too (with the other sign, ``v`` differs).

    Raises
    ------
    ValueError
        If ``T`` is not a rigid homogeneous transform (shape, NaN/inf, bottom row, rotation
        block), ``atol`` is NaN or negative, or ``v`` overflows float64 (translations
        beyond about 1e307).

    Notes
    -----
    With :math:`\\omega = \\theta k = \\log(R)^\\vee` and :math:`S(\\omega)` the
    cross-product matrix (:func:`robotik.rotations.skew`):

    .. math:: \\log \\begin{pmatrix} R & p \\\\ 0 & 1 \\end{pmatrix}
              = \\begin{pmatrix} V^{-1}(\\omega)\\, p \\\\ \\omega \\end{pmatrix},
              \\qquad
              V^{-1}(\\omega) = I - \\tfrac12 S(\\omega) + D(\\theta)\\, S(\\omega)^2,
              \\qquad
              D(\\theta) = \\frac{1}{\\theta^2}
              \\left(1 - \\frac{\\theta \\sin\\theta}{2 (1 - \\cos\\theta)}\\right)
              = \\frac{1 - \\frac{\\theta}{2} \\cot\\frac{\\theta}{2}}{\\theta^2}

    :math:`V` is the left Jacobian of SO(3) (see :func:`transform_from_twist`).
    :math:`D` cancels towards :math:`\\theta = 0`; below :math:`\\theta = 1` it is summed
    as its power series :math:`\\frac{1}{12} + \\frac{\\theta^2}{720} +
    \\frac{\\theta^4}{30240} + \\dots` (Bernoulli numbers, 12 terms), above as the
    half-angle form: relative error a few ulps at every angle. :math:`D` is regular on
    :math:`[0, \\pi]` (:math:`D(\\pi) = 1/\\pi^2`; it has its pole at :math:`2\\pi`), so the
    logarithm is accurate up to and at :math:`\\theta = \\pi`.

    References
    ----------
    K. M. Lynch and F. C. Park, *Modern Robotics*, Cambridge University Press, 2017,
    Sec. 3.3.3 (exponential coordinates of rigid-body motion, the matrix logarithm). Their
    twist is ordered :math:`\\mathcal{S}\\theta = [\\omega; v]` and ``MatrixLog6`` returns
    the 4x4 matrix :math:`[\\mathcal{S}]\\theta`; robotik's vector is :math:`[v; \\omega]`
    (Pinocchio's ``log6(M).vector``).

    Examples
    --------
    >>> from robotik.transforms import rot_z, trans_x
    >>> T = trans_x(1.0) @ rot_z(np.pi / 2)
    >>> xi = twist_from_transform(T)
    >>> xi.round(4) + 0.0                     # [v; w]: v = (pi/4, -pi/4, 0), w = (0, 0, pi/2)
    array([ 0.7854, -0.7854,  0.    ,  0.    ,  0.    ,  1.5708])
    >>> bool(np.allclose(transform_from_twist(xi), T, rtol=0.0, atol=1e-15))
    True
    >>> twist_from_transform(np.eye(4)[:3])
    Traceback (most recent call last):
    ...
    ValueError: Expected T (homogeneous transform) with shape (..., 4, 4), got shape (3, 4)
    """
    arr = check_transform(T, atol=atol)
    if arr.ndim == 2:
        out = twist_log_kernel(FLOAT, columns(arr, 2))
        if not all(map(math.isfinite, out)):
            _raise_log_overflow(arr)
        return np.array(out)
    with np.errstate(invalid="ignore", over="ignore"):  # overflow: refused just below
        result = run_items(lambda c: twist_log_kernel(ARRAY, c), arr, 2, 6)
    if result.size and not all_finite(result):
        _raise_log_overflow(arr)
    return result


def _raise_log_overflow(arr: FloatArray) -> NoReturn:
    longest = float(np.max(np.abs(arr[..., :3, 3])))
    raise ValueError(
        f"Expected T whose logarithm fits float64 (translations below about 1e307), got a "
        f"translation entry of magnitude {longest:.3g}"
    )


def transform_from_twist(xi: ArrayLike) -> FloatArray:
    """The SE(3) exponential: the rigid transform ``T = exp(xi)`` of a twist ``[v; w]``.

    Parameters
    ----------
    xi : array_like, shape (..., 6)
        Twist coordinates ``[v; w]``, linear part first (m, rad): the screw motion at the
        constant twist ``xi`` for unit time. Any angle ``|w|`` is accepted (the
        exponential is periodic in it; :func:`twist_from_transform` returns the one with
        ``|w| <= pi``).

    Returns
    -------
    ndarray, shape (..., 4, 4)
        ``[[exp(S(w)), V(w) v], [0, 0, 0, 1]]``.

    Raises
    ------
    ValueError
        On a wrong shape or NaN/inf entries, or if the result does not fit float64
        (``|w|`` beyond 1e154, whose square overflows, or ``V(w) v`` beyond 1e308).

    Notes
    -----
    With :math:`\\theta = |\\omega|` and :math:`S(\\omega)` the cross-product matrix
    (:func:`robotik.rotations.skew`):

    .. math:: \\exp \\begin{pmatrix} v \\\\ \\omega \\end{pmatrix}
              = \\begin{pmatrix} e^{S(\\omega)} & V(\\omega)\\, v \\\\ 0 & 1
              \\end{pmatrix},
              \\qquad
              V(\\omega) = I + \\frac{1 - \\cos\\theta}{\\theta^2}\\, S(\\omega)
              + \\frac{\\theta - \\sin\\theta}{\\theta^3}\\, S(\\omega)^2

    :math:`e^{S(\\omega)}` is Rodrigues' formula
    (:func:`robotik.rotations.matrix_from_rotation_vector`, the same kernel) and
    :math:`V` the left Jacobian of SO(3). Its first coefficient is evaluated as
    :math:`\\tfrac12 \\operatorname{sinc}^2(\\theta/2)`; the second cancels towards
    :math:`\\theta = 0` and is summed below :math:`\\theta = 1` as its power series
    :math:`\\frac16 - \\frac{\\theta^2}{120} + \\frac{\\theta^4}{5040} - \\dots` (9 terms):
    relative error a few ulps at every angle, exact at :math:`\\theta = 0` (a pure
    translation, :math:`V = I`).

    References
    ----------
    K. M. Lynch and F. C. Park, *Modern Robotics*, Cambridge University Press, 2017,
    Sec. 3.3.3 (exponential coordinates of rigid-body motion). Their exponential
    coordinates are ordered :math:`\\mathcal{S}\\theta = [\\omega; v]` and ``MatrixExp6``
    takes the 4x4 matrix :math:`[\\mathcal{S}]\\theta`; robotik's twist is
    :math:`[v; \\omega]` (Pinocchio's ``exp6``).

    Examples
    --------
    >>> T = transform_from_twist([0.0, 0.0, 0.1, 0.0, 0.0, np.pi / 2])  # a screw about z
    >>> T.round(6) + 0.0
    array([[ 0. , -1. ,  0. ,  0. ],
           [ 1. ,  0. ,  0. ,  0. ],
           [ 0. ,  0. ,  1. ,  0.1],
           [ 0. ,  0. ,  0. ,  1. ]])
    >>> transform_from_twist(np.zeros((2, 6))).shape
    (2, 4, 4)
    """
    values = single(xi, (6,))
    if values is not None:
        try:
            out = twist_exp_kernel(FLOAT, values)
        except ValueError:  # math.sin(inf): |w|^2 overflowed ("math domain error")
            _raise_exp_overflow(np.asarray(values))
        if not all(map(math.isfinite, out)):
            _raise_exp_overflow(np.asarray(values))
        return assemble(out, None, (4, 4))
    arr = as_float_array(xi, "xi", (6,), what="twist")
    batch = arr.shape[:-1]
    with np.errstate(invalid="ignore", over="ignore"):  # overflow: refused just below
        result = run_batch(lambda ops, c: twist_exp_kernel(ops, c), [arr], batch, 16)
    if result.size and not all_finite(result):
        _raise_exp_overflow(arr)
    return result.reshape(*batch, 4, 4)


def _raise_exp_overflow(xi: FloatArray) -> NoReturn:
    longest = float(np.max(np.abs(xi)))
    raise ValueError(
        f"Expected xi whose exponential fits float64 (|w| below 1e154, V(w) v below 1e308), "
        f"got an entry of magnitude {longest:.3g}"
    )


def adjoint(T: ArrayLike, *, atol: float = ATOL) -> FloatArray:
    """The adjoint ``Ad(T_a_b)``: maps twists ``[v; w]`` in frame b to frame a.

    Parameters
    ----------
    T : array_like, shape (..., 4, 4)
        Rigid homogeneous transforms ``T_a_b`` (checked within ``atol``, not repaired).
    atol : float
        Tolerance of the rigidity check (:func:`check_transform`).

    Returns
    -------
    ndarray, shape (..., 6, 6)
        ``[[R, S(p) R], [0, R]]``: ``xi_a = Ad(T_a_b) @ xi_b`` for twists ``[v; w]``
        (linear velocity of the point at the frame's origin, angular velocity), so
        subscripts cancel. Pinocchio's ``SE3.action``.

    Raises
    ------
    ValueError
        If ``T`` is not a rigid homogeneous transform (shape, NaN/inf, bottom row, rotation
        block), or ``atol`` is NaN or negative.

    Notes
    -----
    .. math:: \\begin{pmatrix} v_a \\\\ \\omega_a \\end{pmatrix}
              = \\begin{pmatrix} R & S(p)\\, R \\\\ 0 & R \\end{pmatrix}
              \\begin{pmatrix} v_b \\\\ \\omega_b \\end{pmatrix},
              \\qquad v_a = R\\, v_b + p \\times (R\\, \\omega_b), \\quad
              \\omega_a = R\\, \\omega_b

    It turns a twist into a conjugation, :math:`\\exp(\\mathrm{Ad}_T\\, \\xi) = T
    \\exp(\\xi)\\, T^{-1}`, and is a homomorphism, :math:`\\mathrm{Ad}_{T_1 T_2} =
    \\mathrm{Ad}_{T_1} \\mathrm{Ad}_{T_2}`. Wrenches ``[f; m]`` map with
    :math:`\\mathrm{Ad}_{T^{-1}}^T`.

    References
    ----------
    K. M. Lynch and F. C. Park, *Modern Robotics*, Cambridge University Press, 2017,
    Sec. 3.3.2 (twists, the adjoint representation). Their ``Adjoint(T)`` acts on
    :math:`[\\omega; v]` and is :math:`\\begin{pmatrix} R & 0 \\\\ S(p) R & R
    \\end{pmatrix}`, the same matrix with both block rows and columns swapped.

    Examples
    --------
    >>> from robotik.transforms import rot_z, trans_x
    >>> T_a_b = trans_x(1.0) @ rot_z(np.pi / 2)
    >>> xi_b = [0.0, 0.0, 0.0, 0.0, 0.0, 1.0]   # a turn about frame b's z axis
    >>> (adjoint(T_a_b) @ xi_b).round(12) + 0.0  # in frame a: about a's z at x = 1
    array([ 0., -1.,  0.,  0.,  0.,  1.])
    """
    arr = check_transform(T, atol=atol)
    if arr.ndim == 2:
        return assemble(_adjoint_kernel(columns(arr, 2)), None, (6, 6))
    return run_items(_adjoint_kernel, arr, 2, 36).reshape(*arr.shape[:-2], 6, 6)
