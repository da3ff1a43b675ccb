"""Small, fast linear-algebra kernels for the filters (single matrices and stacks).

numpy's batched ``matmul`` is quick for contiguous operands but slow when one operand is a
transposed view, and ``np.linalg.solve`` on a stack of 2x2 matrices spends most of its time
per matrix. These helpers pick the quick path: a stack times one matrix as a single BLAS
product of the reshaped stack, contiguous transposes, LAPACK's ``dposv`` (a Cholesky solve)
for one system, and a column-wise (structure of arrays) Cholesky solve for stacks of small
systems. None of them inverts a matrix.
"""

from __future__ import annotations

from functools import cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from robotik.errors import SingularityError

FloatArray = NDArray[np.float64]



@cache
def _lapack_dposv() -> Any:
    """LAPACK's dposv from scipy, imported on first use: scipy.linalg is slow to import."""
    from scipy.linalg.lapack import dposv

    return dposv


def _dposv(S: FloatArray, B: FloatArray) -> Any:
    """LAPACK's Cholesky solve ``dposv(S, B) -> (factor, X, info)``."""
    return _lapack_dposv()(S, B)


def tr(M: FloatArray) -> FloatArray:
    """Transpose of the last two axes, contiguous for stacks (a view for one matrix)."""
    if M.ndim == 2:
        return M.T
    return np.ascontiguousarray(M.swapaxes(-1, -2))


def mm(X: FloatArray, Y: FloatArray) -> FloatArray:
    """``X @ Y``; a stack times one matrix runs as one BLAS product.

    For 2-D operands ``ndarray.dot`` is used: on small matrices it costs a fraction of the
    ``matmul`` gufunc's dispatch.
    """
    if Y.ndim == 2:
        if X.ndim == 2:
            return X.dot(Y)  # type: ignore[no-any-return]
        return X.reshape(-1, X.shape[-1]).dot(Y).reshape(*X.shape[:-1], Y.shape[-1])
    return X @ Y


_KRON_MAX = 6  # largest n for which the Kronecker form of M P M^T pays off


def sandwich_matrix(M: FloatArray) -> FloatArray | None:
    """``kron(M, M)^T`` for a 2-D M (a, n) with n <= 6, else None.

    Row-major, :math:`\\mathrm{vec}(M P M^T) = (M \\otimes M)\\,\\mathrm{vec}(P)`, so for a
    stack of P the congruence is one BLAS product (N, n^2) x (n^2, a^2) instead of two
    stacked matrix products; for larger n its n^2 a^2 cost outgrows them.
    """
    if M.ndim != 2 or M.shape[1] > _KRON_MAX:
        return None
    return np.ascontiguousarray(np.kron(M, M).T)


def sandwich(
    M: FloatArray, P: FloatArray, Mt: FloatArray | None = None, MM: FloatArray | None = None
) -> FloatArray:
    """``M P M^T`` for M (..., a, n) and P (..., n, n), a new array.

    ``Mt`` is M transposed and ``MM`` :func:`sandwich_matrix` of M, both optional
    precomputations; a single M with a stack of small P takes the Kronecker form.
    """
    if M.ndim == 2 and P.ndim > 2:
        if MM is None:
            MM = sandwich_matrix(M)
        if MM is not None:
            a, n = M.shape
            return P.reshape(-1, n * n).dot(MM).reshape(*P.shape[:-2], a, a)  # type: ignore[no-any-return]
    return mm(mm(M, P), tr(M) if Mt is None else Mt)


def mv(M: FloatArray, v: FloatArray) -> FloatArray:
    """``M v`` for M (..., a, b) and v (..., b)."""
    if M.ndim == 2:
        return v.dot(M.T)  # type: ignore[no-any-return]
    return np.einsum("...ij,...j->...i", M, v)


_S_HINT = ("the innovation covariance S = H P H^T + R", "(e.g. R = 0 and a state the "
           "measurement already determines exactly); make R positive definite")


def _lu_solve(S: FloatArray, B: FloatArray, what: tuple[str, str] = _S_HINT) -> FloatArray:
    try:
        return np.asarray(np.linalg.solve(S, B), dtype=np.float64)
    except np.linalg.LinAlgError:
        raise SingularityError(f"{what[0][0].upper()}{what[0][1:]} is singular {what[1]}"
                               ) from None


def solve_right_spd(B: FloatArray, S: FloatArray) -> FloatArray:
    """``B S^-1`` for B (..., k, m) and symmetric positive definite S (..., m, m).

    The gain ``K = P H^T S^-1`` of a stack of filters: for m <= 2 the square-root-free
    Cholesky factorization :math:`S = L D L^T` solved column by column on the whole stack
    (no transposed copies, no square roots), otherwise :func:`solve_spd` on the transposes.
    """
    m = S.shape[-1]
    if B.ndim > 2 and m <= 2:
        s11 = S[..., 0, 0]
        if m == 1 and (s11 > 0).all():
            return B / s11[..., None, None]  # type: ignore[no-any-return]
        if m == 2 and (s11 > 0).all():
            # L = [[1, 0], [l21, 1]], D = diag(s11, d); X S = B for the columns x1, x2 of X
            s21 = S[..., 1, 0]
            l21 = s21 / s11
            d = S[..., 1, 1] - l21 * s21
            if (d > 0).all():
                b1, b2 = B[..., 0], B[..., 1]
                x2 = b2 - l21[..., None] * b1
                x2 /= d[..., None]
                x1 = b1 - s21[..., None] * x2
                x1 /= s11[..., None]
                out = np.empty((*x1.shape, 2))
                out[..., 0] = x1
                out[..., 1] = x2
                return out
    return tr(solve_spd(S, tr(B)))


def solve_spd(S: FloatArray, B: FloatArray, what: tuple[str, str] = _S_HINT) -> FloatArray:
    """``S^-1 B`` for symmetric positive definite S (..., m, m) and B (..., m, k).

    A Cholesky solve; falls back to an LU solve when S is not positive definite, and raises
    :class:`robotik.errors.SingularityError` when S is singular.
    """
    if S.ndim == 2 and B.ndim == 2:
        _, X, info = _dposv(S, B)
        if info == 0:
            return X  # type: ignore[no-any-return]
        return _lu_solve(S, B, what)
    m = S.shape[-1]
    if m == 1:
        d = S[..., 0, 0]
        if (d > 0).all():
            return B / S[..., :1, :]  # type: ignore[no-any-return]
    if m == 2:
        s11, s21, s22 = S[..., 0, 0], S[..., 1, 0], S[..., 1, 1]
        if (s11 > 0).all():
            l11 = np.sqrt(s11)
            l21 = s21 / l11
            d = s22 - l21 * l21
            if (d > 0).all():
                l22 = np.sqrt(d)
                # L Y = B, then L^T X = Y, on rows of B (..., k)
                y1 = B[..., 0, :] / l11[..., None]
                y2 = (B[..., 1, :] - l21[..., None] * y1) / l22[..., None]
                x2 = y2 / l22[..., None]
                x1 = (y1 - l21[..., None] * x2) / l11[..., None]
                return np.stack(np.broadcast_arrays(x1, x2), axis=-2)
    if m > 4:
        return _lu_solve(S, B, what)
    shape = np.broadcast_shapes(S.shape[:-2], B.shape[:-2])
    # Cholesky S = L L^T entry by entry, each entry an array over the batch
    L: list[list[FloatArray]] = [[] for _ in range(m)]
    for j in range(m):
        d = S[..., j, j] - sum((L[j][k] ** 2 for k in range(j)), start=np.zeros(()))
        if not (d > 0).all():
            return _lu_solve(np.broadcast_to(S, (*shape, m, m)),
                             np.broadcast_to(B, (*shape, *B.shape[-2:])), what)
        ljj = np.sqrt(d)
        L[j].append(ljj)
        for i in range(j + 1, m):
            s = S[..., i, j] - sum((L[i][k] * L[j][k] for k in range(j)), start=np.zeros(()))
            L[i].append(s / ljj)
    # forward: L Y = B, then back: L^T X = Y (rows are (..., k) arrays)
    Y: list[FloatArray] = []
    for i in range(m):
        r = B[..., i, :]
        for k in range(i):
            r = r - L[i][k][..., None] * Y[k]
        Y.append(r / L[i][i][..., None])
    rows: list[FloatArray] = [np.zeros(())] * m
    for i in range(m - 1, -1, -1):
        r = Y[i]
        for k in range(i + 1, m):
            r = r - L[k][i][..., None] * rows[k]
        rows[i] = r / L[i][i][..., None]
    out = np.stack(rows, axis=-2)
    return np.broadcast_to(out, (*shape, *out.shape[-2:])) if out.shape[:-2] != shape else out
