"""The terms of the equation of motion: inverse dynamics, M, V qd, F, G and J^T f.

The formula sheet's multibody equation (with the ERRATA fix: the TCP wrench enters through
the *transposed* Jacobian)

.. math::

    \\tau = M(\\theta)\\,\\ddot\\theta + V(\\theta, \\dot\\theta)\\,\\dot\\theta
          + F(\\dot\\theta) + G(\\theta) + J(\\theta)^T f .

Every function takes the robot's :class:`~robotik.kinematics.Chain` (or the robot itself)
and serves one state, shape (n,), or any batch, shape (..., n).
"""

from __future__ import annotations

from collections.abc import Sequence
from operator import add

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._columns import FLOAT, Column, GeneratedKernel, Ops, run_batch, single
from robotik._validation import check_array
from robotik.kinematics import Chain, ChainLike, as_chain

from ._batch import (
    GRAVITY,
    NO_GRAVITY,
    base_gravity,
    check_states,
    check_wrench,
    tcp_wrench_in_last_frame,
)
from ._kernels import (
    composite_inertia_matrix,
    friction,
    full_matrix,
    joint_transforms,
    newton_euler,
    run_traced,
    traced_dynamics,
)

__all__ = [
    "GRAVITY",
    "friction_torques",
    "gravity_torques",
    "inverse_dynamics",
    "mass_matrix",
    "tcp_force_torques",
    "velocity_torques",
]

FloatArray = NDArray[np.float64]


def _torques(ops: Ops, chain: Chain, q: Sequence[Column], qd: Sequence[Column] | None,
             qdd: Sequence[Column] | None, gravity: tuple[float, float, float],
             wrench: Sequence[Column] | None, with_friction: bool) -> list[Column]:
    """Newton-Euler torques plus (optionally) friction: the kernel of :func:`_rnea`."""
    tau = newton_euler(chain, joint_transforms(ops, chain, q), qd, qdd, gravity, wrench)
    if with_friction and qd is not None and chain.canonical_inertials.has_friction:
        return list(map(add, tau, friction(ops, chain, qd)))
    return tau


def _traced_torques(chain: Chain, gravity: tuple[float, float, float], has_qd: bool,
                    has_qdd: bool, with_friction: bool) -> GeneratedKernel:
    """:func:`_torques` without a wrench traced for this chain and gravity (one kernel per
    choice of the given inputs): ``kernel(q[, qd][, qdd], ...)`` for :func:`run_traced`."""
    inputs = ("q", *(("qd",) if has_qd else ()), *(("qdd",) if has_qdd else ()))

    def formula(ops: Ops, q: list[Column], *rest: list[Column]) -> list[Column]:
        given = iter(rest)
        qd = next(given) if has_qd else None
        qdd = next(given) if has_qdd else None
        return _torques(ops, chain, q, qd, qdd, gravity, None, with_friction)

    return traced_dynamics("inverse_dynamics", chain, gravity, inputs, formula,
                           (has_qd, has_qdd, with_friction))


def _rnea(chain: ChainLike, q: ArrayLike, qd: ArrayLike | None, qdd: ArrayLike | None,
          f_tcp: ArrayLike | None, gravity: ArrayLike, with_friction: bool) -> FloatArray:
    """Torques for one state (on floats) or a batch (on columns)."""
    c = as_chain(chain)
    n = c.n_joints
    g = base_gravity(c, gravity)
    if f_tcp is None:
        ql = single(q, (n,))
        qdl = None if qd is None else single(qd, (n,))
        qddl = None if qdd is None else single(qdd, (n,))
        if ql is not None and (qdl is not None or qd is None) and (
                qddl is not None or qdd is None):
            given = [x for x in (ql, qdl, qddl) if x is not None]
            return np.array(run_traced(_traced_torques(c, g, qd is not None, qdd is not None,
                                                       with_friction), *given))
    batch, a = check_states(n, q=q, qd=qd, qdd=qdd)
    qa, qda, qdda = a["q"], a.get("qd"), a.get("qdd")
    if f_tcp is None:
        return run_batch(lambda ops, cq, cqd, cqdd: _torques(
            ops, c, cq, cqd, cqdd, g, None, with_friction), [qa, qda, qdda], batch, n)
    batch, f = check_wrench(f_tcp, batch)
    qb = np.broadcast_to(qa, (*batch, n))
    fb = tcp_wrench_in_last_frame(c, qb, np.broadcast_to(f, (*batch, 6)))
    return run_batch(lambda ops, cq, cqd, cqdd, cf: _torques(
        ops, c, cq, cqd, cqdd, g, cf, with_friction), [qb, qda, qdda, fb], batch, n)


def friction_torques(chain: ChainLike, qd: ArrayLike) -> FloatArray:
    """Joint friction torques ``F(qd) = f_v qd + f_c sign(qd)``.

    Parameters
    ----------
    chain : Chain or SerialRobot
        The model; its ``viscous`` (n,) and ``coulomb`` (n,) coefficients are used.
    qd : array_like, shape (..., n)
        Joint velocities (rad/s or m/s).

    Returns
    -------
    ndarray, shape (..., n)
        Friction torques (N m or N), opposing the motion. ``sign(0) = 0``: at rest the
        Coulomb term is set-valued, which :func:`simulate` resolves (stiction).

    Raises
    ------
    ValueError
        On a shape that is not (..., n), NaN or inf, or a negative friction coefficient
        (naming the joint).

    Notes
    -----
    Per joint the sheet's 1-DOF friction law,

    .. math::

        F_i(\\dot\\theta_i) = f_{v,i}\\,\\dot\\theta_i + f_{c,i}\\,\\mathrm{sign}(\\dot\\theta_i).

    Examples
    --------
    >>> import numpy as np
    >>> from robotik.kinematics import Chain
    >>> c = Chain(placements=np.eye(4)[None], axes=[[0, 0, 1]], prismatic=[False],
    ...           viscous=[0.5], coulomb=[2.0])
    >>> friction_torques(c, [[-1.0], [0.0], [3.0]])
    array([[-2.5],
           [ 0. ],
           [ 3.5]])
    """
    c = as_chain(chain)
    n = c.n_joints
    qdl = single(qd, (n,))
    if qdl is not None:
        return np.array(friction(FLOAT, c, qdl))
    qda = check_array(qd, "qd", (n,), what="joint velocities")
    return run_batch(lambda ops, cqd: friction(ops, c, cqd), [qda], qda.shape[:-1], n)


def inverse_dynamics(
    chain: ChainLike,
    q: ArrayLike,
    qd: ArrayLike,
    qdd: ArrayLike,
    *,
    f_tcp: ArrayLike | None = None,
    gravity: ArrayLike = GRAVITY,
) -> FloatArray:
    """Joint torques for a given motion: the sheet's whole right-hand side (recursive Newton-Euler).

    Parameters
    ----------
    chain : Chain or SerialRobot
        The model (inertials, friction, base and tool).
    q, qd, qdd : array_like, shape (..., n)
        Joint positions (rad or m), velocities and accelerations; batch shapes broadcast.
    f_tcp : array_like, shape (..., 6), optional
        The wrench [force; moment] (N, N m) the tool *exerts on the environment*, in
        world-aligned coordinates at the TCP. The environment pushes back with ``-f_tcp``.
    gravity : array_like, shape (3,)
        Gravitational acceleration in world coordinates (m/s^2).

    Returns
    -------
    ndarray, shape (..., n)
        Joint torques (N m) or forces (N).

    Raises
    ------
    ValueError
        On shapes that are not (..., n), NaN or inf, or invalid inertials (naming the link).

    Notes
    -----
    .. math::

        \\tau = M(\\theta)\\ddot\\theta + V(\\theta,\\dot\\theta)\\dot\\theta + F(\\dot\\theta)
              + G(\\theta) + J(\\theta)^T f

    computed in O(n) by the recursive Newton-Euler algorithm (Craig, ch. 6.5) plus the
    friction term :func:`friction_torques`. With zero friction it equals Pinocchio's
    ``rnea``. ERRATA: the sheet writes ``JX(θ) f``; the TCP wrench enters as ``J^T f``.

    Examples
    --------
    A single horizontal link (1 kg at 0.5 m) held still against gravity:

    >>> import numpy as np
    >>> from robotik.kinematics import Chain
    >>> c = Chain(placements=np.eye(4)[None], axes=[[0, -1, 0]], prismatic=[False],
    ...           masses=[1.0], coms=[[0.5, 0, 0]], inertias=[np.zeros((3, 3))])
    >>> float(np.round(inverse_dynamics(c, [0.0], [0.0], [0.0])[0], 4))
    4.905
    """
    return _rnea(chain, q, qd, qdd, f_tcp, gravity, True)


def gravity_torques(chain: ChainLike, q: ArrayLike, *,
                    gravity: ArrayLike = GRAVITY) -> FloatArray:
    """The gravity torques ``G(q)``: what the drives must hold at rest.

    Parameters
    ----------
    chain : Chain or SerialRobot
        The model.
    q : array_like, shape (..., n)
        Joint positions.
    gravity : array_like, shape (3,)
        Gravitational acceleration in world coordinates (m/s^2).

    Returns
    -------
    ndarray, shape (..., n)
        ``G(q)`` (N m or N); equals ``inverse_dynamics(q, 0, 0)`` without friction.

    Raises
    ------
    ValueError
        On a shape that is not (..., n), a gravity that is not a
        finite 3-vector, NaN or inf, or invalid inertials (naming the link).

    Notes
    -----
    .. math:: G(\\theta) = \\sum_k J_{c,k}(\\theta)^T (-m_k g)

    Examples
    --------
    >>> import numpy as np
    >>> from robotik.kinematics import Chain
    >>> c = Chain(placements=np.eye(4)[None], axes=[[0, -1, 0]], prismatic=[False],
    ...           masses=[2.0], coms=[[0.5, 0, 0]], inertias=[np.zeros((3, 3))])
    >>> np.round(gravity_torques(c, [[0.0], [np.pi / 3]]), 4)  # m g r cos(q)
    array([[9.81 ],
           [4.905]])
    """
    return _rnea(chain, q, None, None, None, gravity, False)


def velocity_torques(chain: ChainLike, q: ArrayLike, qd: ArrayLike) -> FloatArray:
    """The velocity-dependent torques ``V(q, qd) qd`` (Coriolis and centrifugal).

    Parameters
    ----------
    chain : Chain or SerialRobot
        The model.
    q, qd : array_like, shape (..., n)
        Joint positions and velocities.

    Returns
    -------
    ndarray, shape (..., n)
        ``V(q, qd) qd = C(q, qd) qd`` (N m or N), without gravity and friction.

    Raises
    ------
    ValueError
        On shapes that are not (..., n), NaN or inf, or invalid inertials (naming the link).

    Examples
    --------
    >>> import numpy as np
    >>> from robotik.kinematics import Chain
    >>> c = Chain(placements=np.eye(4)[None], axes=[[0, 0, 1]], prismatic=[False],
    ...           masses=[1.0], coms=[[0.5, 0, 0]], inertias=[np.zeros((3, 3))])
    >>> velocity_torques(c, [0.0], [2.0])  # one joint: no Coriolis torque about its axis
    array([0.])
    """
    return _rnea(chain, q, qd, None, None, NO_GRAVITY, False)


def tcp_force_torques(chain: ChainLike, q: ArrayLike, f_tcp: ArrayLike) -> FloatArray:
    """Joint torques that balance a TCP wrench: ``J(q)^T f``.

    Parameters
    ----------
    chain : Chain or SerialRobot
        The model.
    q : array_like, shape (..., n)
        Joint positions.
    f_tcp : array_like, shape (..., 6)
        Wrench [force; moment] the tool exerts on the environment, world-aligned at the TCP.

    Returns
    -------
    ndarray, shape (..., n)
        ``J^T f`` with J the geometric Jacobian (world-aligned, at the TCP, rows [v; w]).

    Raises
    ------
    ValueError
        On shapes that are not (..., n) and (..., 6), NaN or inf, or invalid inertials
        (naming the link).

    Notes
    -----
    ERRATA: the sheet writes ``JX(θ) f``; by the principle of virtual work
    (``τ^T δθ = f^T δx = f^T J δθ``) it is the transpose,

    .. math:: \\tau_f = J(\\theta)^T f .

    It is computed without forming J: a backward Newton-Euler pass of the wrench alone.

    Examples
    --------
    A 1 m link about z pushing with 10 N along y at its tip needs 10 N m:

    >>> import numpy as np
    >>> from robotik.kinematics import Chain
    >>> c = Chain(placements=np.eye(4)[None], axes=[[0, 0, 1]], prismatic=[False],
    ...           flange=[[1, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
    >>> tcp_force_torques(c, [0.0], [0, 10, 0, 0, 0, 0])
    array([10.])
    """
    return _rnea(chain, q, None, None, f_tcp, NO_GRAVITY, False)


def mass_matrix(chain: ChainLike, q: ArrayLike) -> FloatArray:
    """The joint-space mass matrix ``M(q)`` (composite-rigid-body algorithm).

    Parameters
    ----------
    chain : Chain or SerialRobot
        The model.
    q : array_like, shape (..., n)
        Joint positions.

    Returns
    -------
    ndarray, shape (..., n, n)
        ``M(q)``: symmetric, positive definite when every joint moves some mass.

    Raises
    ------
    ValueError
        On shapes that are not (..., n), NaN or inf, or invalid inertials (naming the link).

    Notes
    -----
    The kinetic energy is :math:`T = \\tfrac12 \\dot\\theta^T M(\\theta) \\dot\\theta`; column
    j is the generalized force for a unit acceleration of joint j alone,

    .. math:: M_{ij} = S_i^T\\, I^c_{\\max(i, j)}\\, S_j

    with :math:`I^c_k` the composite inertia of links k..n (Featherstone, ch. 6.2).

    Examples
    --------
    >>> import numpy as np
    >>> from robotik.kinematics import Chain
    >>> c = Chain(placements=np.eye(4)[None], axes=[[0, 0, 1]], prismatic=[False],
    ...           masses=[2.0], coms=[[0.5, 0, 0]], inertias=[np.zeros((3, 3))])
    >>> mass_matrix(c, [0.3])  # m r^2
    array([[0.5]])
    """
    c = as_chain(chain)
    n = c.n_joints
    ql = single(q, (n,))
    if ql is not None:
        joints = joint_transforms(FLOAT, c, ql)
        return np.array(full_matrix(composite_inertia_matrix(c, joints))).reshape(n, n)
    batch, a = check_states(n, q=q)
    M = run_batch(lambda ops, cq: full_matrix(composite_inertia_matrix(
        c, joint_transforms(ops, c, cq))), [a["q"]], batch, n * n)
    return M.reshape(*batch, n, n)
