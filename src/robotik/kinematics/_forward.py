"""Forward kinematics: the pose of the TCP and of every joint frame of a serial chain.

The kernels are generated once per chain (:attr:`Chain.kernels`, see
:mod:`robotik.kinematics._kernels`): straight-line code over the twelve entries of 3x4
affine matrices, with the constant placements folded in, so a DH arm with 90 degree twists
needs only a few dozen multiplications. The same generated function runs on Python floats
(one configuration, a few microseconds) and on numpy columns (a batch, chunk by chunk through
:func:`robotik._columns.run_batch`). Joint axes other than ``+z`` are rotated onto ``z`` by
the chain's canonical frames.

Constants within ``1e-15`` of 0 or +-1 (such as ``cos(pi/2) = 6e-17``) are treated as
exactly 0 or +-1; this changes results by less than ``1e-15`` per unit length.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._columns import Column, Ops, assemble, run_batch, single

from ._chain import Chain, ChainLike, as_chain, check_joint_values, warn_if_degrees
from ._kernels import Kernel

__all__ = ["forward_kinematics", "link_frames", "run_kernel"]

FloatArray = NDArray[np.float64]


def run_kernel(chain: Chain, kernel: Kernel, q: ArrayLike, item: tuple[int, ...]
               ) -> FloatArray:
    """Run a generated kernel of ``chain`` on joint values q (..., n): (..., *item).

    One clean configuration runs on Python floats; anything else is validated (ValueError
    naming q) and runs on numpy columns, chunk by chunk. Joint values that look like degrees
    warn (:class:`~robotik.errors.DegreesWarning`).
    """
    n = chain.n_joints
    values = single(q, (n,))
    if values is not None:
        warn_if_degrees(chain, values)
        return assemble(kernel(values, math.sin, math.cos), None, item)
    qa = check_joint_values(q, n)
    warn_if_degrees(chain, qa)

    def columns(ops: Ops, cols: list[Column]) -> tuple[Column, ...]:
        return kernel(cols, ops.sin, ops.cos)

    size = math.prod(item)
    return run_batch(columns, [qa], qa.shape[:-1], size).reshape(*qa.shape[:-1], *item)


def forward_kinematics(chain: ChainLike, q: ArrayLike) -> FloatArray:
    """The world pose of the TCP, ``T_world_TCP``, for joint values q.

    Parameters
    ----------
    chain : Chain or SerialRobot
        The joint chain (a robot is accepted and its ``chain`` used).
    q : array_like, shape (..., n)
        Joint values (rad for revolute, m for prismatic joints). Values outside the joint
        limits are allowed (this is geometry).

    Returns
    -------
    T_world_tcp : ndarray, shape (..., 4, 4)
        ``base @ prod_i (placement_i @ motion_i(q_i + offset_i)) @ flange @ tool``.

    Raises
    ------
    ValueError
        If q does not have shape (..., n) or has NaN or inf entries.

    Notes
    -----
    The formula sheet's forward kinematics :math:`\\vec{x} = f(\\vec{\\theta})` as the
    product of the joint transforms,

    .. math::

        {}^{W}T_{TCP} = T_{base} \\, {}^{0}T_1(\\theta_1) \\, {}^{1}T_2(\\theta_2) \\cdots
        {}^{n-1}T_n(\\theta_n) \\, T_{flange} \\, T_{tool}.

    Examples
    --------
    >>> from robotik.kinematics import Chain
    >>> P = np.eye(4); P[0, 3] = 1.0   # each joint sits 1 m along x of the previous one
    >>> c = Chain(placements=[np.eye(4), P], axes=[[0, 0, 1]] * 2, prismatic=[False] * 2,
    ...           flange=P)
    >>> np.round(forward_kinematics(c, [np.pi / 2, 0.0])[:3, 3], 6)
    array([0., 2., 0.])
    >>> forward_kinematics(c, np.zeros((5, 3, 2))).shape
    (5, 3, 4, 4)
    """
    ch = as_chain(chain)
    return run_kernel(ch, ch.kernels.forward, q, (4, 4))


def link_frames(chain: ChainLike, q: ArrayLike) -> FloatArray:
    """World poses of the base, every joint frame and the TCP.

    Parameters
    ----------
    chain : Chain or SerialRobot
        The joint chain (a robot is accepted and its ``chain`` used).
    q : array_like, shape (..., n)
        Joint values (rad or m).

    Returns
    -------
    frames : ndarray, shape (..., n + 2, 4, 4)
        ``frames[..., 0]`` = ``T_world_link0`` (the base), ``frames[..., i]`` =
        ``T_world_Ji`` (joint frame i, in which joint i moves, after its motion) for
        i = 1..n, ``frames[..., n + 1]`` = ``T_world_TCP``.

    Raises
    ------
    ValueError
        If q does not have shape (..., n) or has NaN or inf entries.

    Examples
    --------
    >>> from robotik.kinematics import Chain
    >>> P = np.eye(4); P[0, 3] = 1.0
    >>> c = Chain(placements=[np.eye(4), P], axes=[[0, 0, 1]] * 2, prismatic=[False] * 2)
    >>> F = link_frames(c, [0.0, 0.0])
    >>> F.shape, F[2, 0, 3]
    ((4, 4, 4), np.float64(1.0))
    """
    ch = as_chain(chain)
    return run_kernel(ch, ch.kernels.frames, q, (ch.n_joints + 2, 4, 4))
