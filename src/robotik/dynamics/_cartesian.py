"""Cartesian-space (operational-space) dynamics at the TCP: ``f = Lambda x_dd + mu + p``."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._validation import check_array
from robotik.errors import SingularityError
from robotik.kinematics import ChainLike, as_chain, jacobian, jacobian_derivative, raise_if_singular

from ._batch import GRAVITY, check_states
from ._kernels import NOT_POSITIVE_DEFINITE
from ._terms import friction_torques, gravity_torques, mass_matrix, velocity_torques

__all__ = ["CartesianDynamics", "cartesian_dynamics", "jacobian_derivative_times_velocity"]

FloatArray = NDArray[np.float64]

#: J counts as singular where sigma_min <= _SINGULAR_TOL * sigma_max (as joint_velocities)
_SINGULAR_TOL = 1e-10


@dataclass(frozen=True)
class CartesianDynamics:
    """Operational-space terms at the TCP (world-aligned, rows [linear; angular]).

    ``f = Lambda @ x_dd + mu + p`` is the wrench the drives must produce at the TCP
    (``tau = J^T f``) for the TCP acceleration ``x_dd = [a; alpha]``.

    Attributes
    ----------
    Lambda : ndarray, shape (..., 6, 6)
        Operational-space inertia ``(J M^-1 J^T)^-1`` (the sheet's M(x)).
    mu : ndarray, shape (..., 6)
        Velocity (and friction) terms ``Lambda (J M^-1 (V qd + F) - J_dot qd)``
        (the sheet's V(x, x_d) x_d + F(x_d)).
    p : ndarray, shape (..., 6)
        Gravity term ``Lambda J M^-1 G`` (the sheet's G(x)).
    J : ndarray, shape (..., 6, n)
        The geometric Jacobian (world-aligned, at the TCP).
    J_dot_qd : ndarray, shape (..., 6)
        ``J_dot qd``: the TCP acceleration at ``qdd = 0``.
    """

    Lambda: FloatArray
    mu: FloatArray
    p: FloatArray
    J: FloatArray
    J_dot_qd: FloatArray

    def wrench(self, x_dd: ArrayLike) -> FloatArray:
        """The TCP wrench ``f = Lambda x_dd + mu + p`` for a Cartesian acceleration (..., 6).

        ``x_dd`` (..., 6) is ``[a; alpha]`` (m/s^2, rad/s^2), world-aligned, its batch shape
        broadcast against the states'; ``ValueError`` on a wrong shape, a batch shape that
        does not broadcast, or NaN. :meth:`torques` maps the wrench to joint torques,
        ``J^T f``.
        """
        a = check_array(x_dd, "x_dd", (6,), what="TCP acceleration [a; alpha]")
        batch = self.mu.shape[:-1]
        try:
            np.broadcast_shapes(batch, a.shape[:-1])
        except ValueError:
            raise ValueError(f"Expected x_dd with a batch shape that broadcasts against the "
                             f"states' {batch}, got shape {a.shape}") from None
        f: FloatArray = np.einsum("...ij,...j->...i", self.Lambda, a) + self.mu + self.p
        return f

    def torques(self, x_dd: ArrayLike) -> FloatArray:
        """Joint torques ``tau = J^T (Lambda x_dd + mu + p)`` for a desired TCP acceleration.

        Parameters
        ----------
        x_dd : array_like, shape (..., 6)
            Desired TCP acceleration [linear (m/s^2); angular (rad/s^2)], world-aligned; the
            batch shape broadcasts against the states'.

        Returns
        -------
        ndarray, shape (..., n)
            Joint torques; with them :func:`forward_dynamics` gives exactly ``x_dd`` (6-joint
            arm, regular configuration).

        Examples
        --------
        Accelerate the IRB 1100's TCP straight up at 1 m/s^2 from rest:

        >>> import numpy as np
        >>> from robotik.models import irb1100
        >>> robot = irb1100()
        >>> q = np.deg2rad([0, 20, -10, 0, 40, 0])
        >>> tau = robot.cartesian_dynamics(q, np.zeros(6)).torques([0, 0, 1.0, 0, 0, 0])
        >>> qdd = robot.forward_dynamics(q, np.zeros(6), tau)
        >>> np.round(robot.jacobian(q) @ qdd, 9) + 0.0
        array([0., 0., 1., 0., 0., 0.])
        """
        tau: FloatArray = np.einsum("...ji,...j->...i", self.J, self.wrench(x_dd))
        return tau


def jacobian_derivative_times_velocity(chain: ChainLike, q: ArrayLike, qd: ArrayLike) -> FloatArray:
    """``J_dot(q, qd) qd``: the TCP acceleration [a; alpha] (world-aligned) at ``qdd = 0``.

    Parameters
    ----------
    chain : Chain or SerialRobot
        The model.
    q, qd : array_like, shape (..., n)
        Joint positions and velocities.

    Returns
    -------
    ndarray, shape (..., 6)
        Classical linear acceleration of the TCP point and angular acceleration.

    Raises
    ------
    ValueError
        On shapes that are not (..., n) or do not broadcast, or NaN or inf.

    Notes
    -----
    :math:`\\ddot x = J \\ddot\\theta + \\dot J \\dot\\theta`, so at zero joint acceleration
    the TCP accelerates with :math:`\\dot J \\dot\\theta`; ``J_dot`` is
    :func:`robotik.kinematics.jacobian_derivative` (world frame).

    Examples
    --------
    A 1 m link spinning at 2 rad/s: centripetal acceleration 4 m/s^2 towards the axis.

    >>> import numpy as np
    >>> from robotik.kinematics import Chain
    >>> T = np.eye(4); T[0, 3] = 1.0
    >>> c = Chain(placements=np.eye(4)[None], axes=[[0, 0, 1]], prismatic=[False], flange=T)
    >>> np.round(jacobian_derivative_times_velocity(c, [0.0], [2.0]), 4)
    array([-4.,  0.,  0.,  0.,  0.,  0.])
    """
    chain = as_chain(chain)
    _, a = check_states(chain.n_joints, q=q, qd=qd)
    qa, qda = a["q"], a["qd"]
    acc: FloatArray = np.einsum("...ij,...j->...i", jacobian_derivative(chain, qa, qda), qda)
    return acc


def cartesian_dynamics(chain: ChainLike, q: ArrayLike, qd: ArrayLike, *,
                       gravity: ArrayLike = GRAVITY) -> CartesianDynamics:
    """Equation of motion in Cartesian (TCP) coordinates: ``f = Lambda x_dd + mu + p``.

    Parameters
    ----------
    chain : Chain or SerialRobot
        The model; needs at least 6 joints and a regular configuration.
    q, qd : array_like, shape (..., n)
        Joint positions and velocities.
    gravity : array_like, shape (3,)
        Gravitational acceleration (world).

    Returns
    -------
    CartesianDynamics
        ``Lambda, mu, p, J, J_dot_qd``; ``.torques(x_dd)`` gives the joint torques for a
        desired TCP acceleration.

    Raises
    ------
    SingularityError
        If ``J M^-1 J^T`` is singular: fewer than 6 joints, or a singular configuration
        (``sigma_min(J) <= 1e-10 sigma_max(J)``; the message gives both singular values);
        or if the mass matrix is not positive definite.
    ValueError
        On shapes that are not (..., n) or do not broadcast, NaN or inf, or a gravity that
        is not a finite 3-vector.

    Notes
    -----
    From :math:`\\ddot x = J\\ddot\\theta + \\dot J\\dot\\theta` and
    :math:`\\tau = M\\ddot\\theta + V\\dot\\theta + F + G = J^T f` (Khatib 1987), the
    sheet's :math:`f = M(x)\\ddot x + V(x,\\dot x)\\dot x + F(\\dot x) + G(x)` with

    .. math::

        \\Lambda = (J M^{-1} J^T)^{-1}, \\quad
        \\mu = \\Lambda (J M^{-1}(V\\dot\\theta + F) - \\dot J\\dot\\theta), \\quad
        p = \\Lambda J M^{-1} G,

    and :math:`\\tau = J^T(\\Lambda\\ddot x + \\mu + p)`. Neither ``M^{-1}`` nor
    ``J M^{-1} J^T`` is formed: with the Cholesky factor ``M = L L^T`` and the QR
    factorization ``L^{-1} J^T = Q R``, ``J M^{-1} J^T = R^T R``, so
    ``Lambda = R^{-1} R^{-T}`` and ``M^{-1} J^T Lambda = L^{-T} Q R^{-T}``. The error of
    Lambda then grows with ``cond(J)``, not ``cond(J)^2`` (near a singularity the product
    ``J M^{-1} J^T`` would lose every digit). Here f is the wrench the drives produce at
    the TCP (no contact).

    Examples
    --------
    >>> import numpy as np
    >>> from robotik.models import irb1100
    >>> robot = irb1100()
    >>> cd = cartesian_dynamics(robot, np.deg2rad([0, 20, -10, 0, 40, 0]), np.zeros(6))
    >>> cd.Lambda.shape, bool(np.allclose(cd.Lambda, cd.Lambda.T))
    ((6, 6), True)
    """
    chain = as_chain(chain)
    n = chain.n_joints
    batch, a = check_states(n, q=q, qd=qd)
    qa, qda = a["q"], a["qd"]
    qa = np.broadcast_to(qa, (*batch, n))
    qda = np.broadcast_to(qda, (*batch, n))
    J = jacobian(chain, qa, frame="world")
    M = mass_matrix(chain, qa)
    try:
        L = np.linalg.cholesky(M)  # M = L L^T
    except np.linalg.LinAlgError:
        raise SingularityError(NOT_POSITIVE_DEFINITE) from None
    if n < 6:
        raise SingularityError(f"J M^-1 J^T (6 x 6) is singular with fewer than 6 joints, "
                               f"got {n}: the TCP cannot be accelerated in every direction")
    raise_if_singular(J, _SINGULAR_TOL, ": a singular configuration, J M^-1 J^T has no "
                      "inverse")
    # J M^-1 J^T = B^T B with B = L^-1 J^T = Q R (reduced QR), so Lambda = R^-1 R^-T: never
    # forming J M^-1 J^T keeps cond(J) from being squared: Lambda's relative error is about
    # cond(J) eps instead of cond(J)^2 eps (all digits lost near a singularity)
    Q, R = np.linalg.qr(np.linalg.solve(L, np.swapaxes(J, -1, -2)))
    R_inv_T = np.swapaxes(np.linalg.inv(R), -1, -2)
    Lambda = np.swapaxes(R_inv_T, -1, -2) @ R_inv_T
    Lambda = 0.5 * (Lambda + np.swapaxes(Lambda, -1, -2))
    h_v = velocity_torques(chain, qa, qda)
    if chain.canonical_inertials.has_friction:
        h_v = h_v + friction_torques(chain, qda)
    G = gravity_torques(chain, qa, gravity=gravity)
    jdqd = jacobian_derivative_times_velocity(chain, qa, qda)
    # Lambda J M^-1 x = K^T x with K = M^-1 J^T Lambda = L^-T Q R^-T
    K = np.linalg.solve(np.swapaxes(L, -1, -2), Q @ R_inv_T)  # (..., n, 6)
    mu = np.einsum("...ia,...i->...a", K, h_v) - np.einsum("...ab,...b->...a", Lambda, jdqd)
    p = np.einsum("...ia,...i->...a", K, G)
    return CartesianDynamics(Lambda=Lambda, mu=mu, p=p, J=J, J_dot_qd=jdqd)
