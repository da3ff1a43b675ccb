"""Direct (forward) dynamics: joint accelerations for given torques, by a Cholesky solve.

One state (no TCP wrench) takes a lean path: the RNEA bias and the CRBA mass matrix on
Python floats, then a hand-written Cholesky solve on floats (no validation repeated, no
LAPACK call overhead). Batches go through the column kernels and a vectorized solve.
"""

from __future__ import annotations

import math
from functools import cache
from types import ModuleType
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._validation import check_array
from robotik.dynamics._batch import base_gravity, check_states, fast_list
from robotik.dynamics._kernels import crba_columns, rnea_columns
from robotik.dynamics._model import as_chain, dynamics_model
from robotik.dynamics._terms import GRAVITY, inverse_dynamics, mass_matrix
from robotik.errors import SingularityError

__all__ = ["cholesky_solve", "forward_dynamics"]

FloatArray = NDArray[np.float64]


def cholesky_solve(M: ArrayLike, b: ArrayLike) -> FloatArray:
    """Solve ``M x = b`` for a symmetric positive definite M, without forming ``M^-1``.

    Parameters
    ----------
    M : array_like, shape (..., n, n)
        Symmetric positive definite matrices, e.g. mass matrices.
    b : array_like, shape (..., n)
        Right-hand sides; batch shapes broadcast against M's.

    Returns
    -------
    x : ndarray, shape (..., n)

    Raises
    ------
    ValueError
        On shapes that do not fit or NaN/inf entries.
    SingularityError
        If M is not positive definite (a joint that moves no mass).

    Notes
    -----
    Factorizes :math:`M = L L^T` (Cholesky) and substitutes forward, :math:`L y = b`, and
    backward, :math:`L^T x = y`, vectorized over the batch.

    Examples
    --------
    >>> cholesky_solve([[4.0, 2.0], [2.0, 3.0]], [2.0, 1.0])
    array([0.5, 0. ])
    """
    Ma = check_array(M, "M", (None, None), what="symmetric positive definite matrices")
    n = Ma.shape[-1]
    if Ma.shape[-2] != n:
        raise ValueError(f"Expected M with shape (..., n, n), got shape {Ma.shape}")
    ba = check_array(b, "b", (n,), what="right-hand sides")
    try:
        np.broadcast_shapes(Ma.shape[:-2], ba.shape[:-1])
    except ValueError:
        raise ValueError(f"Expected M and b with broadcastable batch shapes, got shapes "
                         f"{Ma.shape} and {ba.shape}") from None
    return _cholesky_solve(Ma, ba)


_NOT_SPD = ("mass matrix is not positive definite (does every joint move a mass "
            "with inertia?)")


def _cholesky_solve_floats(M: list[list[float]], b: list[float]) -> list[float]:
    """Solve ``M x = b`` for one small SPD matrix given as nested lists of Python floats.

    Plain Cholesky ``M = L L^T`` (lower triangle of M only) with forward and backward
    substitution; cheaper than any numpy/LAPACK call for the n <= 10 of a robot arm.
    """
    n = len(b)
    L: list[list[float]] = [[0.0] * n for _ in range(n)]
    for i in range(n):
        Li = L[i]
        Mi = M[i]
        for j in range(i):
            Lj = L[j]
            s = Mi[j]
            for k in range(j):
                s -= Li[k] * Lj[k]
            Li[j] = s / Lj[j]
        s = Mi[i]
        for k in range(i):
            s -= Li[k] * Li[k]
        if not s > 0.0:
            raise SingularityError(_NOT_SPD)
        Li[i] = math.sqrt(s)
    y = [0.0] * n
    for i in range(n):
        Li = L[i]
        s = b[i]
        for k in range(i):
            s -= Li[k] * y[k]
        y[i] = s / Li[i]
    x = [0.0] * n
    for i in range(n - 1, -1, -1):
        s = y[i]
        for k in range(i + 1, n):
            s -= L[k][i] * x[k]
        x[i] = s / L[i][i]
    return x


@cache
def scipy_linalg() -> ModuleType:
    """``scipy.linalg``, imported on first use: its import alone costs more than numpy's."""
    import scipy.linalg

    return scipy.linalg


def _cholesky_solve(M: FloatArray, b: FloatArray) -> FloatArray:
    """:func:`cholesky_solve` for checked float arrays."""
    if M.ndim == 2:
        try:
            factor = scipy_linalg().cho_factor(M, lower=True, check_finite=False)
        except np.linalg.LinAlgError as exc:
            raise SingularityError(_NOT_SPD) from exc
        if b.ndim <= 2:  # one vector, or a stack of right-hand sides as rows
            return np.asarray(scipy_linalg().cho_solve(factor, b.T, check_finite=False).T)
    try:
        L = np.linalg.cholesky(M)
    except np.linalg.LinAlgError as exc:
        raise SingularityError(_NOT_SPD) from exc
    n = M.shape[-1]
    b = np.broadcast_to(b, np.broadcast_shapes(b.shape, M.shape[:-1]))
    y = np.empty(b.shape)
    for i in range(n):
        y[..., i] = (b[..., i] - np.einsum("...k,...k->...", L[..., i, :i], y[..., :i])) / L[
            ..., i, i]
    x = np.empty(b.shape)
    for i in range(n - 1, -1, -1):
        x[..., i] = (y[..., i] - np.einsum("...k,...k->...", L[..., i + 1:, i], x[..., i + 1:])
                     ) / L[..., i, i]
    return x


def forward_dynamics(
    chain: Any,
    q: ArrayLike,
    qd: ArrayLike,
    tau: ArrayLike,
    *,
    f_tcp: ArrayLike | None = None,
    gravity: ArrayLike = GRAVITY,
) -> FloatArray:
    """Joint accelerations for given joint torques: the sheet's direct dynamics.

    Parameters
    ----------
    chain : Chain or SerialRobot
        The model (inertials and friction).
    q, qd : array_like, shape (..., n)
        Joint positions and velocities.
    tau : array_like, shape (..., n)
        Joint torques (N m) or forces (N) of the drives.
    f_tcp : array_like, shape (..., 6), optional
        Wrench [force; moment] the tool exerts on the environment (world-aligned, at the TCP).
    gravity : array_like, shape (3,)
        Gravitational acceleration in world coordinates.

    Returns
    -------
    ndarray, shape (..., n)
        ``qdd`` (rad/s^2 or m/s^2). Coulomb friction uses ``sign(0) = 0`` (no stiction
        here; :func:`simulate` handles sticking joints).

    Raises
    ------
    ValueError
        On bad shapes or NaN.
    SingularityError
        If the mass matrix is not positive definite.

    Notes
    -----
    .. math::

        \\ddot\\theta = M(\\theta)^{-1}\\left(\\tau - V(\\theta,\\dot\\theta)\\dot\\theta
        - F(\\dot\\theta) - G(\\theta) - J(\\theta)^T f\\right)

    evaluated as a Cholesky solve ``M = L L^T`` of the bias-corrected torques (one RNEA with
    zero acceleration gives all the other terms at once); ``M^{-1}`` is never formed.
    Agrees with Pinocchio's articulated-body algorithm ``aba`` (see the tests).

    Examples
    --------
    A pendulum (1 kg at 0.5 m, about -y) released horizontally falls with g / r:

    >>> import numpy as np
    >>> from robotik.kinematics import Chain
    >>> c = Chain(placements=np.eye(4)[None], axes=[[0, -1, 0]], prismatic=[False],
    ...           masses=[1.0], coms=[[0.5, 0, 0]], inertias=[np.zeros((3, 3))])
    >>> np.round(forward_dynamics(c, [0.0], [0.0], [0.0]), 4)
    array([-19.62])
    """
    chain = as_chain(chain)
    model = dynamics_model(chain)
    if f_tcp is None:
        # lean path for one state: the RNEA bias and the CRBA mass matrix on Python floats
        # (the kernels of inverse_dynamics and mass_matrix), then a Cholesky solve on floats
        n = model.n
        ql, qdl, tl = fast_list(q, n), fast_list(qd, n), fast_list(tau, n)
        if ql is not None and qdl is not None and tl is not None:
            g = base_gravity(model.base, gravity)
            lean = rnea_columns(model, ql, qdl, [0.0] * n, g, None, math.sin, math.cos)
            if model.has_friction:
                for i, joint in enumerate(model.joints):
                    v = qdl[i]
                    lean[i] += joint[8] * v + (joint[9] if v > 0 else -joint[9] if v < 0
                                               else 0.0)
            return np.array(_cholesky_solve_floats(crba_columns(model, ql, math.sin, math.cos),
                                                  [tl[i] - lean[i] for i in range(n)]))
    t = check_array(tau, "tau", (model.n,), what="joint torques")
    zero = np.zeros(model.n)
    try:
        bias = inverse_dynamics(chain, q, qd, zero, f_tcp=f_tcp, gravity=gravity)
    except ValueError:
        check_states(model.n, q=q, qd=qd, tau=t)  # name the caller's arguments, not qdd
        raise
    try:
        rhs = t - bias
    except ValueError:
        raise ValueError(f"Expected tau with a batch shape that broadcasts against q's and "
                         f"qd's {bias.shape[:-1]}, got shape {t.shape}") from None
    return _cholesky_solve(mass_matrix(chain, q), rhs)
