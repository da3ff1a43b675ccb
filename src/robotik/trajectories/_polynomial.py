"""Point-to-point polynomials: cubic and quintic with boundary velocities/accelerations."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._validation import check_array, check_scalar

from ._pieces import check_endpoints
from ._trajectory import JointTrajectory

__all__ = ["cubic", "quintic"]

FloatArray = NDArray[np.float64]


def _boundary(value: ArrayLike, name: str, n: int) -> FloatArray:
    arr = check_array(value, name)
    if arr.ndim > 1 or arr.size not in (1, n):
        raise ValueError(f"Expected {name} as a scalar or with shape ({n},), got shape "
                         f"{arr.shape}")
    return np.broadcast_to(arr.reshape(-1), (n,)).astype(float)


def cubic(q0: ArrayLike, q1: ArrayLike, duration: float, *, qd0: ArrayLike = 0.0,
          qd1: ArrayLike = 0.0) -> JointTrajectory:
    """Cubic polynomial from ``q0`` to ``q1`` in ``duration`` with given end velocities.

    Parameters
    ----------
    q0, q1 : float or array_like, shape (n,)
        Start and goal joint values (rad or m).
    duration : float
        Time T (s), > 0.
    qd0, qd1 : float or array_like, shape (n,)
        Start and end velocities (default 0: rest to rest).

    Returns
    -------
    JointTrajectory
        One segment of degree 3.

    Raises
    ------
    ValueError
        On shapes that do not match, NaN or a non-positive duration.

    Notes
    -----
    With :math:`h = q_1 - q_0`:

    .. math::

        q(t) = q_0 + \\dot q_0 t + \\left(\\frac{3h}{T^2} - \\frac{2\\dot q_0 + \\dot q_1}{T}
        \\right) t^2 + \\left(-\\frac{2h}{T^3} + \\frac{\\dot q_0 + \\dot q_1}{T^2}\\right) t^3.

    The acceleration jumps at both ends (from 0 to :math:`\\pm 6h/T^2` rest to rest): use
    :func:`quintic` when the drives must not see an acceleration step.

    Examples
    --------
    >>> traj = cubic(0.0, 1.0, 2.0)
    >>> traj.sample([0.0, 1.0, 2.0])[1][:, 0]   # peak speed 3 h / (2 T)
    array([0.  , 0.75, 0.  ])
    """
    a, b = check_endpoints(q0, q1)
    n = a.size
    T = check_scalar(duration, "duration", positive=True)
    v0, v1 = _boundary(qd0, "qd0", n), _boundary(qd1, "qd1", n)
    h = b - a
    c = np.stack([a, v0, 3 * h / T**2 - (2 * v0 + v1) / T, -2 * h / T**3 + (v0 + v1) / T**2])
    return JointTrajectory(np.array([0.0, T]), c[None], name="cubic", end=np.stack([b, v1]))


def quintic(q0: ArrayLike, q1: ArrayLike, duration: float, *, qd0: ArrayLike = 0.0,
            qd1: ArrayLike = 0.0, qdd0: ArrayLike = 0.0,
            qdd1: ArrayLike = 0.0) -> JointTrajectory:
    """Quintic polynomial from ``q0`` to ``q1`` in ``duration`` (RTB's ``jtraj``).

    Parameters
    ----------
    q0, q1 : float or array_like, shape (n,)
        Start and goal joint values (rad or m).
    duration : float
        Time T (s), > 0.
    qd0, qd1, qdd0, qdd1 : float or array_like, shape (n,)
        Velocities and accelerations at start and end (default 0: rest to rest).

    Returns
    -------
    JointTrajectory
        One segment of degree 5; its jerk is defined.

    Raises
    ------
    ValueError
        On shapes that do not match, NaN or a non-positive duration.

    Notes
    -----
    With :math:`h = q_1 - q_0` and :math:`q(t) = \\sum_{k=0}^5 a_k t^k`:
    :math:`a_0 = q_0`, :math:`a_1 = \\dot q_0`, :math:`a_2 = \\ddot q_0 / 2`,

    .. math::

        a_3 &= \\frac{20h - (8\\dot q_1 + 12\\dot q_0)T - (3\\ddot q_0 - \\ddot q_1)T^2}
        {2T^3}, \\\\
        a_4 &= \\frac{-30h + (14\\dot q_1 + 16\\dot q_0)T + (3\\ddot q_0 - 2\\ddot q_1)T^2}
        {2T^4}, \\\\
        a_5 &= \\frac{12h - 6(\\dot q_1 + \\dot q_0)T + (\\ddot q_1 - \\ddot q_0)T^2}{2T^5}.

    Rest to rest this is :math:`q_0 + h(10\\sigma^3 - 15\\sigma^4 + 6\\sigma^5)`,
    :math:`\\sigma = t/T`, with peak speed :math:`15h/(8T)` and peak acceleration
    :math:`10h/(\\sqrt3 T^2)`: to meet limits ``v_max``, ``a_max`` choose
    :math:`T \\ge \\max(15|h|/(8 v_{max}), \\sqrt{10|h|/(\\sqrt3 a_{max})})`.
    RTB's ``jtraj`` is the special case with zero end accelerations.

    Examples
    --------
    >>> traj = quintic([0.0, 1.0], [1.0, -1.0], 2.0)
    >>> q, qd, qdd = traj.sample([0.0, 1.0, 2.0])
    >>> q
    array([[ 0. ,  1. ],
           [ 0.5,  0. ],
           [ 1. , -1. ]])
    >>> float(qd[1, 0]), float(qdd[0, 0])   # 15 h / (8 T); rest to rest
    (0.9375, 0.0)
    """
    a, b = check_endpoints(q0, q1)
    n = a.size
    T = check_scalar(duration, "duration", positive=True)
    v0, v1 = _boundary(qd0, "qd0", n), _boundary(qd1, "qd1", n)
    g0, g1 = _boundary(qdd0, "qdd0", n), _boundary(qdd1, "qdd1", n)
    h = b - a
    c = np.stack([
        a, v0, g0 / 2,
        (20 * h - (8 * v1 + 12 * v0) * T - (3 * g0 - g1) * T**2) / (2 * T**3),
        (-30 * h + (14 * v1 + 16 * v0) * T + (3 * g0 - 2 * g1) * T**2) / (2 * T**4),
        (12 * h - 6 * (v1 + v0) * T + (g1 - g0) * T**2) / (2 * T**5),
    ])
    return JointTrajectory(np.array([0.0, T]), c[None], name="quintic", end=np.stack([b, v1]))
