"""Closed-form forward kinematics as a sympy matrix."""

from __future__ import annotations

import math
from fractions import Fraction
from typing import TYPE_CHECKING, Any

import numpy as np

from robotik._validation import check_flag
from robotik.kinematics import Chain

if TYPE_CHECKING:
    from robotik.robots import SerialRobot

__all__ = ["chain_of", "count", "joint_frames", "joint_symbols", "number",
           "symbolic_forward_kinematics"]

_TOL = 1e-12
_MAX_DENOMINATOR = 24
_MAX_DENOMINATOR_PI = 360  # every half degree: np.deg2rad(35) -> 7*pi/36


def joint_symbols(n: int) -> tuple[Any, ...]:
    """The real sympy symbols ``q1, ..., qn``.

    Parameters
    ----------
    n : int
        Number of joints (>= 1).

    Returns
    -------
    tuple of sympy.Symbol
        ``(q1, ..., qn)``, declared real, as used by :func:`symbolic_forward_kinematics`.

    Raises
    ------
    ValueError
        If ``n`` is not an integer >= 1 (``2.0`` or ``True`` included).
    ImportError
        If sympy is not installed.

    Notes
    -----
    Substitute numbers for these symbols (or for ``T.free_symbols``), not for a new
    ``sympy.Symbol("q1")``: without ``real=True`` that is another symbol, and ``subs``
    silently leaves the expression unchanged.

    Examples
    --------
    >>> joint_symbols(3)
    (q1, q2, q3)
    >>> import sympy as sp
    >>> q1, = joint_symbols(1)
    >>> sp.cos(q1).subs(q1, 0), sp.cos(q1).subs(sp.Symbol("q1"), 0)
    (1, cos(q1))
    """
    import sympy as sp

    return tuple(sp.symbols(f"q1:{count(n) + 1}", real=True))


def count(n: Any) -> int:
    """``n`` as an int >= 1 (a number of joints), else a ValueError naming it."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
        raise ValueError(f"Expected an integer number of joints n >= 1, got n = {n!r}")
    if n < 1:
        raise ValueError(f"Expected at least one joint, got n = {n}")
    return int(n)


def _number(x: float) -> Any:
    """A float as an exact sympy number.

    Within ``1e-12`` (relative above 1) of 0, of a fraction ``p/k`` with ``k <= 24``, of
    ``p/k`` times pi with ``k <= 360`` (every angle in whole or half degrees,
    ``np.deg2rad(35) -> 7*pi/36``), or of ``p/k`` (``k <= 24``) times sqrt(2), sqrt(3) or
    sqrt(6) (the entries of rotations by multiples of 30 and 45 deg), that short form;
    otherwise the exact decimal of the float's repr (``0.4318 -> 2159/5000``), never an
    approximation.
    """
    import sympy as sp

    if not math.isfinite(x):
        raise ValueError(f"Expected a finite number, got {x!r}")
    if abs(x) < _TOL:
        return sp.Integer(0)
    tol = _TOL * max(1.0, abs(x))
    for unit, value, k in ((sp.Integer(1), 1.0, _MAX_DENOMINATOR),
                           (sp.pi, math.pi, _MAX_DENOMINATOR_PI),
                           (sp.sqrt(2), math.sqrt(2), _MAX_DENOMINATOR),
                           (sp.sqrt(3), math.sqrt(3), _MAX_DENOMINATOR),
                           (sp.sqrt(6), math.sqrt(6), _MAX_DENOMINATOR)):
        fraction = Fraction(x / value).limit_denominator(k)
        if abs(float(fraction) * value - x) <= tol:
            return sp.Rational(fraction.numerator, fraction.denominator) * unit
    return sp.Rational(repr(float(x)))


number = _number


def _matrix(A: np.ndarray) -> Any:
    import sympy as sp

    return sp.Matrix(4, 4, [_number(float(v)) for v in np.asarray(A).ravel()])


def _motion(axis: np.ndarray, prismatic: bool, x: Any) -> Any:
    import sympy as sp

    w = [_number(float(a)) for a in axis]
    M = sp.eye(4)
    if prismatic:
        for k in range(3):
            M[k, 3] = w[k] * x
        return M
    K = sp.Matrix([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    M[:3, :3] = sp.eye(3) + sp.sin(x) * K + (1 - sp.cos(x)) * K * K
    return M


def chain_of(robot: SerialRobot | Chain) -> Chain:
    """The Chain of a robot (or the Chain itself); TypeError for anything else."""
    chain = robot if isinstance(robot, Chain) else getattr(robot, "chain", None)
    if not isinstance(chain, Chain):
        raise TypeError(f"Expected a SerialRobot or Chain, got {type(robot).__name__}")
    return chain


def joint_frames(chain: Chain, q: tuple[Any, ...], *,
                 offsets: bool = True) -> tuple[list[Any], Any]:
    """The poses ``T_world_Ji`` (after the joint motion) of every joint frame and of the TCP.

    Exact sympy matrices (not simplified) in the symbols ``q``; with ``offsets=False`` the
    symbols are the joint angles ``q_i + o_i`` themselves (the offsets are left out).
    """
    frames = []
    T = _matrix(chain.base)
    for i in range(chain.n_joints):
        x = q[i] + _number(float(chain.offsets[i])) if offsets else q[i]
        T = T * _matrix(chain.placements[i]) * _motion(chain.axes[i], bool(chain.prismatic[i]),
                                                        x)
        frames.append(T)
    return frames, T * _matrix(chain.flange @ chain.tool)


def symbolic_forward_kinematics(robot: SerialRobot | Chain, *, simplify: bool = True,
                                exact: bool = False) -> Any:
    """The TCP pose ``T_world_TCP`` as a sympy 4x4 matrix in the joint symbols q1..qn.

    Parameters
    ----------
    robot : SerialRobot or Chain
        Any serial robot (DH or URDF built); its constant placements, base, flange and tool
        are turned into exact sympy numbers (entries within 1e-12 of 0, of a fraction with
        denominator <= 24, of such a fraction times sqrt(2), sqrt(3) or sqrt(6), or of a
        fraction with denominator <= 360 times pi (offsets in whole or half degrees:
        ``np.deg2rad(35) -> 7*pi/36``) are recognised, so ``cos(pi/2)`` becomes 0; any
        other entry is the exact decimal of its repr, ``0.4318 -> 2159/5000``).
    simplify : bool
        Apply ``sympy.trigsimp`` to every entry (sums of angles collapse, e.g.
        ``cos(q2)cos(q3) - sin(q2)sin(q3) -> cos(q2 + q3)``). A 6R arm takes a few seconds.
    exact : bool
        Keep lengths as exact rationals (``7/25``); by default they are shown as decimal
        floats (``0.28``) after simplification.

    Returns
    -------
    T : sympy.Matrix, shape (4, 4)
        In the real symbols ``joint_symbols(n)`` (rad for revolute, m for prismatic
        joints; joint offsets appear inside the trigonometric functions or are folded).

    Raises
    ------
    TypeError
        If ``robot`` is neither a robot nor a :class:`~robotik.kinematics.Chain`.
    ValueError
        If ``simplify`` or ``exact`` is not True or False.
    ImportError
        If sympy is not installed.

    Notes
    -----
    The product of the formula sheet's chapter Vorwaertskinematik,

    .. math::

        {}^{W}T_{TCP}(q) = T_{base} \\prod_{i=1}^{n} P_i \\, M_i(q_i + o_i) \\,
        T_{flange} T_{tool},

    with placements :math:`P_i` and joint motions :math:`M_i` (rotation about / translation
    along the joint axis), here derived in closed form as for the sheet's Z-Y-Z product.

    Examples
    --------
    >>> from robotik.models import planar
    >>> T = symbolic_forward_kinematics(planar([0.5, 0.25]))
    >>> T[:2, 3].T
    Matrix([[0.5*cos(q1) + 0.25*cos(q1 + q2), 0.5*sin(q1) + 0.25*sin(q1 + q2)]])
    >>> T[0, 0]
    cos(q1 + q2)
    """
    import sympy as sp

    simplify, exact = check_flag(simplify, "simplify"), check_flag(exact, "exact")
    chain = chain_of(robot)
    _, T = joint_frames(chain, joint_symbols(chain.n_joints))
    if simplify:
        T = T.applyfunc(sp.trigsimp)
    if not exact:
        T = T.applyfunc(lambda e: e.xreplace({r: sp.Float(r) for r in e.atoms(sp.Rational)
                                               if r.q != 1}))
    return T
