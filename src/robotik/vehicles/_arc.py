"""Exact integration of planar rigid-body motion with constant body velocity (v, omega).

Over a step ``dt`` with constant forward speed ``v`` and turn rate ``omega`` the vehicle moves
along a circular arc. With ``d = omega dt`` the closed form

    x' = x + v dt cos(theta + d/2) sinc(d/2)
    y' = y + v dt sin(theta + d/2) sinc(d/2)
    theta' = theta + d

(``sinc(a) = sin(a) / a``) equals the familiar ``x + v/omega (sin(theta + d) - sin(theta))``
and has no 0/0 on a straight line (``omega = 0``), where ``sinc(0) = 1``.

The kernels are column kernels of :mod:`robotik._columns`: written once with plain
arithmetic and the operations ``ops``, they run on Python floats (:data:`~robotik._columns.FLOAT`,
one configuration, a few microseconds a call) and on numpy columns
(:data:`~robotik._columns.ARRAY`, a batch).
"""

from __future__ import annotations

from robotik._columns import Column, Ops

__all__ = ["arc_partials", "arc_step", "dsinc"]

#: below this |a| sinc' is taken from its series (7 terms: the 8th is < 1e-17 relative);
#: the closed form cancels there (``a cos a - sin a ~ -a^3/3`` from terms ~ a: relative error
#: ~ eps / a^2, 7e-9 at 1e-4), up here it is accurate to a few eps
_SMALL = 0.5
#: ``(-1)^n 2n / (2n + 1)!``, n = 1..7: the series ``sum_n c_n a^(2n - 1)`` of sinc'
_C1, _C2, _C3, _C4, _C5, _C6, _C7 = (-1.0 / 3.0, 1.0 / 30.0, -1.0 / 840.0, 1.0 / 45360.0,
                                     -1.0 / 3991680.0, 1.0 / 518918400.0,
                                     -1.0 / 93405312000.0)


def dsinc(ops: Ops, a: Column) -> Column:
    """``d/da sin(a)/a = (a cos a - sin a) / a^2``, by its series ``-a/3 + a^3/30 - ...``
    for ``|a| < 0.5``.

    Examples
    --------
    >>> from robotik._columns import FLOAT
    >>> round(dsinc(FLOAT, 1.0), 12), dsinc(FLOAT, 0.0)
    (-0.301168678940, 0.0)
    """
    small = ops.abs(a) < _SMALL
    # each branch gets only the arguments it is used for: ``a * a`` (the series) and
    # ``safe * safe`` overflowed for |a| > 1.3e154 (a RuntimeWarning on a batch, though the
    # result ~ cos(a) / a is finite), so the exact form divides by ``safe`` twice instead
    safe = ops.where(small, 1.0, a)
    exact = (safe * ops.cos(safe) - ops.sin(safe)) / safe / safe
    t = ops.where(small, a, 0.0)
    t2 = t * t
    series = t * (_C1 + t2 * (_C2 + t2 * (_C3 + t2 * (_C4 + t2 * (_C5 + t2 * (_C6 + t2 * _C7))))))
    return ops.where(small, series, exact)


def arc_step(ops: Ops, x: Column, y: Column, th: Column, v: Column, w: Column,
             dt: Column) -> list[Column]:
    """The pose ``[x', y', theta']`` after ``dt`` along the arc of body velocity (v, w)."""
    half = 0.5 * w * dt
    dist = v * dt * ops.sinc(half)
    heading = th + half
    return [x + dist * ops.cos(heading), y + dist * ops.sin(heading), th + 2.0 * half]


def arc_partials(ops: Ops, th: Column, v: Column, w: Column, dt: Column, *,
                 control: bool = True) -> list[Column]:
    """Non-trivial partial derivatives of :func:`arc_step`.

    Returns ``[dx_dth, dy_dth]`` and, with ``control``, also ``[dx_dv, dy_dv, dx_dw, dy_dw,
    dth_dw]``; the others are 0 or 1 (d x'/d x = d y'/d y = d th'/d th = 1, d th'/d v = 0).
    """
    half = 0.5 * w * dt
    s = ops.sinc(half)
    heading = th + half
    c, sn = ops.cos(heading), ops.sin(heading)
    vdt = v * dt
    dx_dth = -vdt * sn * s
    dy_dth = vdt * c * s
    if not control:
        return [dx_dth, dy_dth]
    ds = dsinc(ops, half)
    # d(half)/d(w) = dt / 2
    dx_dw = vdt * (0.5 * dt) * (-sn * s + c * ds)
    dy_dw = vdt * (0.5 * dt) * (c * s + sn * ds)
    return [dx_dth, dy_dth, dt * c * s, dt * sn * s, dx_dw, dy_dw, dt]
