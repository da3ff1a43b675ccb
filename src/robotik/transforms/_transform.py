"""Homogeneous transforms (Rotation und Translation, homogene Transformation).

``T_a_b`` (shape (..., 4, 4)) maps homogeneous coordinates of points in frame b to frame a,
so subscripts cancel: ``T_a_c = T_a_b @ T_b_c``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._columns import ARRAY, CHUNK, FLOAT, run_items
from robotik.rotations._checks import (
    ATOL,
    as_float_array,
    check_atol,
    check_rotation_matrix,
    rotation_defects,
)
from robotik.rotations._elementary import elementary, matrix_chain

__all__ = [
    "apply_transform",
    "check_transform",
    "compose",
    "invert_transform",
    "rot_x",
    "rot_y",
    "rot_z",
    "rotation_of",
    "trans_x",
    "trans_y",
    "trans_z",
    "transform_from",
    "translation_of",
]

FloatArray = NDArray[np.float64]


def check_transform(T: ArrayLike, *, atol: float = ATOL, name: str = "T") -> FloatArray:
    """Return ``T`` as float64 after checking it is a rigid homogeneous transform.

    Parameters
    ----------
    T : array_like, shape (..., 4, 4)
        Homogeneous transforms ``[[R, p], [0, 0, 0, 1]]``.
    atol : float
        Tolerance of the rotation check of ``R`` and of the bottom row.
    name : str
        The argument's name, used in error messages.

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Raises
    ------
    ValueError
        On a wrong shape, NaN/inf, a bottom row other than (0, 0, 0, 1), a rotation
        block that is not a rotation matrix, or an ``atol`` that is not a real number >= 0.

    Examples
    --------
    >>> check_transform(np.eye(4)).shape
    (4, 4)
    >>> check_transform(np.eye(3))
    Traceback (most recent call last):
    ...
    ValueError: Expected T (homogeneous transform) with shape (..., 4, 4), got shape (3, 3)
    >>> check_transform(trans_x(1.0).T)    # row-major expected: a transposed T is refused
    Traceback (most recent call last):
    ...
    ValueError: Expected T with bottom row (0, 0, 0, 1), got [1. 0. 0. 1.]; T looks transposed
    (the translation in the bottom row, as column-major layouts store it): pass
    np.swapaxes(T, -1, -2)
    """
    if atol is not ATOL:  # (the default needs no check)
        atol = check_atol(atol)
    arr = as_float_array(T, name, (4, 4), what="homogeneous transform")
    if arr.ndim == 2:  # one transform: plain float arithmetic, a few microseconds
        r0, r1, r2, (b0, b1, b2, b3) = arr.tolist()
        if max(abs(b0), abs(b1), abs(b2), abs(b3 - 1.0)) <= atol:
            err, det = rotation_defects([*r0[:3], *r1[:3], *r2[:3]], FLOAT)
            if err <= atol and det > 0.0:
                return arr
    elif arr.size:  # a batch: one fused pass over chunks of whole columns
        d = run_items(_transform_defects, arr, 2, 3)
        if float(d[..., 2].max()) <= atol and float(d[..., 0].max()) <= atol and float(
                d[..., 1].min()) > 0.0:
            return arr
    # something is wrong: find it and say what
    _check_bottom_row(arr, atol, name)
    check_rotation_matrix(arr[..., :3, :3], atol=atol, name=f"{name}[..., :3, :3]")
    return arr


def _check_bottom_row(arr: FloatArray, atol: float, name: str) -> None:
    """Raise unless every bottom row of ``arr`` (..., 4, 4) is (0, 0, 0, 1) within ``atol``.

    Every path that refuses a transform passes here first, so ``atol`` is checked here:
    a NaN or negative ``atol`` refuses every transform, and the message says so instead of
    blaming a bottom row (0, 0, 0, 1). The fast paths that accept a transform need no
    check: no comparison with such an ``atol`` is true.
    """
    _check_atol(atol)
    bottom = arr[..., 3, :]
    dev = np.abs(bottom - _BOTTOM)
    if dev.size and not float(np.max(dev)) <= atol:
        flat = int(np.argmax(dev.reshape(-1, 4).max(axis=1)))
        worst = bottom.reshape(-1, 4)[flat]
        # in a batch, say which item (as check_rotation_matrix does for the rotation block)
        where = "" if arr.ndim == 2 else (
            f" at index {tuple(int(i) for i in np.unravel_index(flat, arr.shape[:-2]))}")
        # the translation in the bottom row and none in the last column: a transposed T
        # (column-major layouts such as OpenGL's or three.js's store it so)
        column = arr.reshape(-1, 4, 4)[flat, :3, 3]
        transposed = float(np.max(np.abs(column))) <= atol and abs(worst[3] - 1.0) <= atol
        hint = (f"; {name} looks transposed (the translation in the bottom row, as "
                f"column-major layouts store it): pass np.swapaxes({name}, -1, -2)"
                if transposed else "")
        raise ValueError(
            f"Expected {name} with bottom row (0, 0, 0, 1), got {np.array2string(worst)}"
            f"{where}{hint}"
        )


def _check_atol(atol: Any) -> None:
    """Raise unless ``atol`` is a tolerance >= 0 (NaN, negative numbers refuse everything;
    None, a string or an array broke the comparisons)."""
    check_atol(atol)


def _transform_defects(c: list[Any]) -> list[Any]:
    """``[max |R R^T - I|, det R, max |bottom row - (0, 0, 0, 1)|]`` of 16 entry columns."""
    err, det = rotation_defects([c[0], c[1], c[2], c[4], c[5], c[6], c[8], c[9], c[10]], ARRAY)
    bottom = np.maximum(np.maximum(np.abs(c[12]), np.abs(c[13])),
                        np.maximum(np.abs(c[14]), np.abs(c[15] - 1.0)))
    return [err, det, bottom]


def transform_from(R: ArrayLike, p: ArrayLike, *, atol: float = ATOL) -> FloatArray:
    """The homogeneous transform ``[[R, p], [0, 0, 0, 1]]``.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices (checked within ``atol``).
    p : array_like, shape (..., 3)
        Translations (origin of the child frame in parent coordinates); batch shapes
        broadcast with ``R``.
    atol : float
        Tolerance of the rotation check.

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Raises
    ------
    ValueError
        On wrong or non-broadcastable shapes, NaN/inf, a non-rotation ``R``, or an ``atol``
        that is NaN or negative.

    Notes
    -----
    .. math:: {}^aT_b = \\begin{pmatrix} {}^aR_b & {}^a p_b \\\\ 0\\;0\\;0 & 1 \\end{pmatrix}

    Examples
    --------
    >>> transform_from(np.eye(3), [1.0, 2.0, 3.0])
    array([[1., 0., 0., 1.],
           [0., 1., 0., 2.],
           [0., 0., 1., 3.],
           [0., 0., 0., 1.]])
    """
    _check_atol(atol)
    Ra = check_rotation_matrix(R, atol=atol)
    pa = as_float_array(p, "p", (3,), what="translation")
    try:
        shape = np.broadcast_shapes(Ra.shape[:-2], pa.shape[:-1])
    except ValueError as exc:
        raise ValueError(
            f"Expected R (..., 3, 3) and p (..., 3) with broadcastable batch shapes, got "
            f"{Ra.shape} and {pa.shape}"
        ) from exc
    T = np.zeros((*shape, 4, 4))
    T[..., :3, :3] = Ra
    T[..., :3, 3] = pa
    T[..., 3, 3] = 1.0
    return T


def rotation_of(T: ArrayLike) -> FloatArray:
    """The rotation block ``T[..., :3, :3]`` (a copy).

    Parameters
    ----------
    T : array_like, shape (..., 4, 4)
        Homogeneous transforms (shape and finiteness are checked, rigidity is not).

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Raises
    ------
    ValueError
        On a wrong shape or NaN/inf entries.

    Examples
    --------
    >>> rotation_of(rot_z(np.pi)).round(12) + 0.0
    array([[-1.,  0.,  0.],
           [ 0., -1.,  0.],
           [ 0.,  0.,  1.]])
    """
    arr = as_float_array(T, "T", (4, 4), what="homogeneous transform")
    return np.array(arr[..., :3, :3])


def translation_of(T: ArrayLike) -> FloatArray:
    """The translation column ``T[..., :3, 3]`` (a copy).

    Parameters
    ----------
    T : array_like, shape (..., 4, 4)
        Homogeneous transforms (shape and finiteness are checked, rigidity is not).

    Returns
    -------
    ndarray, shape (..., 3)

    Raises
    ------
    ValueError
        On a wrong shape or NaN/inf entries.

    Examples
    --------
    >>> translation_of(trans_x(2.0) @ trans_z(0.5))
    array([2. , 0. , 0.5])
    """
    arr = as_float_array(T, "T", (4, 4), what="homogeneous transform")
    return np.array(arr[..., :3, 3])


def invert_transform(T: ArrayLike, *, atol: float = ATOL) -> FloatArray:
    """The inverse ``T_b_a`` of ``T_a_b``, using ``R^T`` (never a general matrix inverse).

    Parameters
    ----------
    T : array_like, shape (..., 4, 4)
        Rigid homogeneous transforms (checked within ``atol``).
    atol : float
        Tolerance of the rigidity check.

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Raises
    ------
    ValueError
        If ``T`` is not a rigid homogeneous transform, or ``atol`` is NaN or negative.

    Notes
    -----
    .. math:: ({}^aT_b)^{-1} = {}^bT_a = \\begin{pmatrix} R^T & -R^T p \\\\ 0\\;0\\;0 & 1
              \\end{pmatrix}

    Examples
    --------
    >>> T = trans_x(1.0) @ rot_z(np.pi / 2)
    >>> bool(np.allclose(invert_transform(T) @ T, np.eye(4)))
    True
    """
    arr = check_transform(T, atol=atol)
    if arr.ndim == 2:
        out: FloatArray = np.eye(4)
        out[:3, :3] = Rt = arr[:3, :3].T
        out[:3, 3] = -(Rt @ arr[:3, 3])
        return out
    R = arr[..., :3, :3]
    out = np.empty(arr.shape)
    out[..., :3, :3] = np.swapaxes(R, -1, -2)
    out[..., :3, 3] = np.einsum("...ji,...j->...i", R, arr[..., :3, 3])
    np.negative(out[..., :3, 3], out=out[..., :3, 3])
    out[..., 3, :] = (0.0, 0.0, 0.0, 1.0)
    return out


def apply_transform(T: ArrayLike, points: ArrayLike, *, atol: float = ATOL) -> FloatArray:
    """Map points from frame b to frame a: ``p_a = R p_b + t`` for ``T = T_a_b``.

    Parameters
    ----------
    T : array_like, shape (..., 4, 4)
        Homogeneous transforms ``[[R, t], [0, 0, 0, 1]]``. Shape, finiteness and the bottom
        row are checked on every call; the rotation block is not (see Notes).
    points : array_like, shape (..., 3)
        Points in frame b; the batch shapes of ``T`` and ``points`` broadcast (one
        transform and many points, or one transform per point).
    atol : float
        Tolerance of the bottom-row check.

    Returns
    -------
    ndarray, shape (..., 3)
        The points in frame a.

    Raises
    ------
    ValueError
        On wrong or non-broadcastable shapes, NaN/inf, a bottom row other than
        (0, 0, 0, 1) (which the formula would silently ignore), or an ``atol`` that is not
        a real number >= 0.

    Notes
    -----
    .. math:: \\begin{pmatrix} {}^a p \\\\ 1 \\end{pmatrix} = {}^aT_b
              \\begin{pmatrix} {}^b p \\\\ 1 \\end{pmatrix}, \\qquad
              {}^a p = R\\, {}^b p + t

    The formula holds for any 3x3 block, so ``apply_transform`` does not test ``R`` for
    orthonormality on every call: on 10^6 transforms that test took twice as long as the
    mapping itself. Transforms built by robotik are rigid by construction; check one that
    comes from elsewhere once with :func:`check_transform` (``invert_transform`` and
    ``compose``, whose results rely on rigidity, check it themselves).

    Examples
    --------
    >>> apply_transform(trans_x(1.0) @ rot_z(np.pi / 2), [[1.0, 0, 0], [0, 1.0, 0]]).round(12)
    array([[1., 1., 0.],
           [0., 0., 0.]])
    """
    if atol is not ATOL:  # (the default needs no check; True would be read as 1.0)
        atol = check_atol(atol)
    arr = as_float_array(T, "T", (4, 4), what="homogeneous transform")
    pts = as_float_array(points, "points", (3,), what="points")
    try:
        np.broadcast_shapes(arr.shape[:-2], pts.shape[:-1])
    except ValueError as exc:
        raise ValueError(
            f"Expected T (..., 4, 4) and points (..., 3) with broadcastable batch shapes, got "
            f"{arr.shape} and {pts.shape}"
        ) from exc
    if arr.ndim == 2:
        b0, b1, b2, b3 = arr[3].tolist()
        if not max(abs(b0), abs(b1), abs(b2), abs(b3 - 1.0)) <= atol:
            _check_bottom_row(arr, atol, "T")
        return np.asarray(pts @ arr[:3, :3].T + arr[:3, 3])
    if arr.shape[:-2] != pts.shape[:-1]:  # broadcasting: T is the smaller operand
        _check_bottom_row(arr, atol, "T")
        return np.asarray(np.einsum("...ij,...j->...i", arr[..., :3, :3], pts)
                          + arr[..., :3, 3])
    # one transform per point: map and check chunk by chunk, so T is read from memory once
    Ts, ps = arr.reshape(-1, 4, 4), pts.reshape(-1, 3)
    out = np.empty(ps.shape)
    for start in range(0, len(Ts), CHUNK):
        part = Ts[start : start + CHUNK]
        o = out[start : start + CHUNK]
        np.einsum("nij,nj->ni", part[:, :3, :3], ps[start : start + CHUNK], out=o)
        o += part[:, :3, 3]
        # min and max of each bottom-row column (1-D reductions; one pass over the (m, 4)
        # view of the rows is several times slower, its inner loop being 4 long)
        cols = [part[:, 3, j] for j in range(4)]
        dev = max(max(float(c.max()), -float(c.min())) for c in cols[:3])
        if not max(dev, float(cols[3].max()) - 1.0, 1.0 - float(cols[3].min())) <= atol:
            _check_bottom_row(arr, atol, "T")
    return out.reshape(pts.shape)


_BOTTOM = np.array([0.0, 0.0, 0.0, 1.0])


def compose(*Ts: ArrayLike, atol: float = ATOL) -> FloatArray:
    """The chain ``T_0_n = T_0_1 @ T_1_2 @ ... @ T_(n-1)_n`` (the same as ``@``).

    Parameters
    ----------
    *Ts : array_like, shape (..., 4, 4)
        Rigid homogeneous transforms; batch shapes broadcast.
    atol : float
        Tolerance of the rigidity check of each factor.

    Returns
    -------
    ndarray, shape (..., 4, 4)
        The product; the identity when no transform is given.

    Raises
    ------
    ValueError
        If a factor is not a rigid homogeneous transform, the batch shapes do not
        broadcast, or ``atol`` is NaN or negative.

    Examples
    --------
    >>> T = compose(trans_z(0.5), rot_x(np.pi / 2), trans_y(1.0))
    >>> translation_of(T).round(12) + 0.0
    array([0. , 0. , 1.5])
    """
    _check_atol(atol)
    return matrix_chain(Ts, lambda T, name: check_transform(T, atol=atol, name=name), 4, "Ts")


def _translation(axis: int, d: ArrayLike) -> FloatArray:
    if isinstance(d, (float, int)) and not isinstance(d, bool):
        try:
            x = float(d)
        except OverflowError:  # an int beyond float64 (10**400), as elementary() says
            raise ValueError(f"Expected d with finite entries, got an integer of "
                             f"{int(d).bit_length()} bits, too large for float64") from None
        if math.isfinite(x):
            out = np.eye(4)
            out[axis, 3] = x
            return out
    arr = as_float_array(d, "d")
    out = np.zeros((*arr.shape, 4, 4))
    out[..., 0, 0] = out[..., 1, 1] = out[..., 2, 2] = out[..., 3, 3] = 1.0
    out[..., axis, 3] = arr
    return out


def _rotation(axis: int, theta: ArrayLike, degrees: bool) -> FloatArray:
    R = elementary(axis, theta, degrees=degrees)
    out = np.zeros((*R.shape[:-2], 4, 4))
    out[..., :3, :3] = R
    out[..., 3, 3] = 1.0
    return out


def trans_x(d: ArrayLike) -> FloatArray:
    """Translation by ``d`` along x as a 4x4 transform (the sheet's T_trans(X, d)).

    Parameters
    ----------
    d : float or array_like, shape (...)
        Distance(s) in metres.

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Raises
    ------
    ValueError
        If ``d`` has NaN or inf entries.

    Examples
    --------
    >>> trans_x(2.0)[:3, 3]
    array([2., 0., 0.])
    """
    return _translation(0, d)


def trans_y(d: ArrayLike) -> FloatArray:
    """Translation by ``d`` along y as a 4x4 transform (the sheet's T_trans(Y, d)).

    Parameters
    ----------
    d : float or array_like, shape (...)
        Distance(s) in metres.

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Raises
    ------
    ValueError
        If ``d`` has NaN or inf entries.

    Examples
    --------
    >>> trans_y([1.0, 2.0])[:, 1, 3]
    array([1., 2.])
    """
    return _translation(1, d)


def trans_z(d: ArrayLike) -> FloatArray:
    """Translation by ``d`` along z as a 4x4 transform (the sheet's T_trans(Z, d)).

    Parameters
    ----------
    d : float or array_like, shape (...)
        Distance(s) in metres.

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Raises
    ------
    ValueError
        If ``d`` has NaN or inf entries.

    Examples
    --------
    >>> trans_z(0.5)[:3, 3]
    array([0. , 0. , 0.5])
    """
    return _translation(2, d)


def rot_x(theta: ArrayLike, *, degrees: bool = False) -> FloatArray:
    """Rotation about x by ``theta`` as a 4x4 transform (the sheet's T_rot(X, theta)).

    Parameters
    ----------
    theta : float or array_like, shape (...)
        Angle(s) in radians (in degrees if ``degrees=True``).
    degrees : bool
        If True, ``theta`` is in degrees.

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Raises
    ------
    ValueError
        If ``theta`` has NaN or inf entries, or ``degrees`` is not True or False.

    Examples
    --------
    >>> rot_x(np.pi / 2).round(12) + 0.0
    array([[ 1.,  0.,  0.,  0.],
           [ 0.,  0., -1.,  0.],
           [ 0.,  1.,  0.,  0.],
           [ 0.,  0.,  0.,  1.]])
    """
    return _rotation(0, theta, degrees)


def rot_y(theta: ArrayLike, *, degrees: bool = False) -> FloatArray:
    """Rotation about y by ``theta`` as a 4x4 transform (the sheet's T_rot(Y, theta)).

    Parameters
    ----------
    theta : float or array_like, shape (...)
        Angle(s) in radians (in degrees if ``degrees=True``).
    degrees : bool
        If True, ``theta`` is in degrees.

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Raises
    ------
    ValueError
        If ``theta`` has NaN or inf entries, or ``degrees`` is not True or False.

    Examples
    --------
    >>> rot_y([0.0, 0.1]).shape
    (2, 4, 4)
    """
    return _rotation(1, theta, degrees)


def rot_z(theta: ArrayLike, *, degrees: bool = False) -> FloatArray:
    """Rotation about z by ``theta`` as a 4x4 transform (the sheet's T_rot(Z, theta)).

    Parameters
    ----------
    theta : float or array_like, shape (...)
        Angle(s) in radians (in degrees if ``degrees=True``).
    degrees : bool
        If True, ``theta`` is in degrees.

    Returns
    -------
    ndarray, shape (..., 4, 4)

    Raises
    ------
    ValueError
        If ``theta`` has NaN or inf entries, or ``degrees`` is not True or False.

    Examples
    --------
    >>> rot_z(np.pi / 2)[:3, :3].round(12) + 0.0
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    >>> bool(np.allclose(rot_z(30.0, degrees=True), rot_z(np.pi / 6)))
    True
    """
    return _rotation(2, theta, degrees)

