"""Rotation vectors (Drehvektor): the exponential map ``R = exp([v]x)`` as a column kernel."""

from __future__ import annotations

import math
from typing import NoReturn

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._columns import FLOAT, Column, Ops, assemble, run_batch, single
from robotik.rotations._checks import as_float_array

__all__ = ["matrix_from_rotation_vector", "rotation_vector_kernel"]

FloatArray = NDArray[np.float64]


def rotation_vector_kernel(ops: Ops, x: Column, y: Column, z: Column) -> list[Column]:
    """The column kernel of :func:`matrix_from_rotation_vector`, for other kernels.

    Column kernels (:mod:`robotik._columns`) of other packages that need the SO(3)
    exponential inside their own arithmetic (the Newton step of the Stewart platform's
    forward kinematics) call this instead of the array function, on Python floats or on
    numpy columns alike.

    Parameters
    ----------
    ops : robotik._columns.Ops
        ``FLOAT`` for one rotation vector, ``ARRAY`` for columns.
    x, y, z : float or ndarray, shape (m,)
        The entries of the rotation vector ``v`` (rad).

    Returns
    -------
    list of float or ndarray
        The nine entries of ``R = exp([v]x)``, row-major.

    Raises
    ------
    Nothing
        NaN entries give NaN (no checks: the caller validates its input).

    Notes
    -----
    ``R = I + a [v]x + b [v]x^2`` with ``a = sin(t) / t`` and ``b = (1 - cos t) / t^2 =
    sinc(t / 2)^2 / 2``, ``t = |v|``: both factors are written with ``sinc``, which is
    accurate down to ``t = 0`` (``1 - cos t`` would cancel for small ``t``), and
    ``[v]x^2 = v v^T - t^2 I``. See :func:`matrix_from_rotation_vector` for the formula.

    Examples
    --------
    >>> from robotik._columns import FLOAT
    >>> [round(e, 12) + 0.0 for e in rotation_vector_kernel(FLOAT, 0.0, 0.0, np.pi / 2)]
    [0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]
    """
    angle = ops.sqrt(x * x + y * y + z * z)
    a = ops.sinc(angle)
    half = ops.sinc(0.5 * angle)
    b = 0.5 * half * half
    bxy, bxz, byz = b * x * y, b * x * z, b * y * z
    ax, ay, az = a * x, a * y, a * z
    return [1.0 - b * (y * y + z * z), bxy - az, bxz + ay,
            bxy + az, 1.0 - b * (x * x + z * z), byz - ax,
            bxz - ay, byz + ax, 1.0 - b * (x * x + y * y)]


def matrix_from_rotation_vector(rotation_vector: ArrayLike) -> FloatArray:
    """Rotation matrix of a rotation vector: ``R = exp([v]x)``, the rotation by ``|v|`` about
    ``v / |v|``.

    Parameters
    ----------
    rotation_vector : array_like, shape (..., 3)
        Rotation vectors ``v = theta k`` (rad): unit axis ``k`` times the angle ``theta``
        (right-hand rule). ``v = 0`` is the identity. This is scipy's ``rotvec`` and
        Pinocchio's ``exp3``.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Raises
    ------
    ValueError
        On a wrong shape or NaN/inf entries.

    Notes
    -----
    The exponential of the cross-product matrix :math:`S(v)` (see :func:`skew`), Rodrigues'
    formula with :math:`\\theta = |v|` and :math:`k = v / \\theta`:

    .. math:: R = e^{S(v)} = I + \\frac{\\sin\\theta}{\\theta}\\, S(v)
              + \\frac{1 - \\cos\\theta}{\\theta^2}\\, S(v)^2

    Both factors are evaluated as :math:`\\operatorname{sinc}\\theta` and
    :math:`\\tfrac12 \\operatorname{sinc}^2(\\theta/2)`, accurate at every angle including
    :math:`\\theta \\to 0` (no division by :math:`\\theta`, no cancellation in
    :math:`1 - \\cos\\theta`). :func:`matrix_from_axis_angle` is the same rotation for
    axis and angle given separately.

    References
    ----------
    J. J. Craig, *Introduction to Robotics*, 3rd ed., Sec. 2.8 (equivalent angle-axis).

    Examples
    --------
    >>> matrix_from_rotation_vector([0.0, 0.0, np.pi / 2]).round(12) + 0.0
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    >>> matrix_from_rotation_vector(np.zeros((2, 3))).shape
    (2, 3, 3)
    """
    try:
        values = single(rotation_vector, (3,))
    except OverflowError:  # an int entry beyond float64 (10**400): refused below
        values = None
    if values is not None:
        try:
            return assemble(rotation_vector_kernel(FLOAT, *values), None, (3, 3))
        except ValueError:  # math.sin(inf): |v|^2 overflowed ("math domain error")
            _raise_too_long(np.asarray(values))
    v = as_float_array(rotation_vector, "rotation_vector", (3,), what="rotation vector")
    batch = v.shape[:-1]
    out = run_batch(lambda ops, c: rotation_vector_kernel(ops, *c), [v], batch, 9)
    if out.size and not math.isfinite(float(out[..., 0].sum())):  # |v|^2 overflowed: NaN
        _raise_too_long(v)
    return out.reshape(*batch, 3, 3)


def _raise_too_long(v: FloatArray) -> NoReturn:
    longest = float(np.max(np.abs(v)))
    raise ValueError(
        f"Expected rotation_vector with length below 1e154 (its squared length must fit "
        f"float64), got an entry of magnitude {longest:.3g}"
    )
