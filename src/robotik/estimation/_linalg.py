"""Small, fast linear-algebra kernels for the filters (single matrices and stacks).

numpy's batched ``matmul`` is quick for contiguous operands but slow when one operand is a
transposed view, and ``np.linalg.solve`` on a stack of 2x2 matrices spends most of its time
per matrix. These helpers pick the quick path: ``ndarray.dot`` for single matrices, a stack
times one matrix as a single BLAS product of the reshaped stack, contiguous transposes,
LAPACK for one system, and for stacks of small systems the square-root-free Cholesky
factorization :math:`S = L D L^T` on S's entries as columns (structure of arrays): the one
kernel :func:`robotik._columns.cholesky_factor` (``unit=True``), which the dynamics run as
:math:`M = L L^T`. None of them inverts a matrix.

The gain solves are square-root free on purpose, and divide by the diagonal last: where S is
diagonal (a scalar measurement, or independent measurement components) every gain entry is
one correctly rounded division, so a gain that should be 1 to within rounding is at most 1.
That is what keeps the Joseph form accurate for diffuse priors (see docs/kalman.md,
"Diffuse priors").
"""

from __future__ import annotations

from functools import cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from robotik._columns import ARRAY, Column, Ops, cholesky_factor, cholesky_substitute
from robotik.errors import SingularityError

FloatArray = NDArray[np.float64]


@cache
def _lapack() -> Any:
    """scipy's LAPACK wrappers, imported on first use: scipy.linalg is slow to import."""
    from scipy.linalg import lapack

    return lapack


def _dposv(S: FloatArray, B: FloatArray) -> Any:
    """LAPACK's Cholesky solve ``dposv(S, B) -> (factor, X, info)``."""
    return _lapack().dposv(S, B)


def _dgesv(A: FloatArray, B: FloatArray) -> Any:
    """LAPACK's LU solve ``dgesv(A, B) -> (lu, piv, X, info)``."""
    return _lapack().dgesv(A, B)


def tr(M: FloatArray) -> FloatArray:
    """Transpose of the last two axes, contiguous for stacks (a view for one matrix)."""
    if M.ndim == 2:
        result: FloatArray = M.T
        return result
    return np.ascontiguousarray(M.swapaxes(-1, -2))


def mm(X: FloatArray, Y: FloatArray) -> FloatArray:
    """``X @ Y``; a stack times one matrix runs as one BLAS product.

    For 2-D operands ``ndarray.dot`` is used: on small matrices it costs a fraction of the
    ``matmul`` gufunc's dispatch.
    """
    out: FloatArray
    if Y.ndim == 2:
        if X.ndim == 2:
            out = X.dot(Y)
        elif Y.shape[0]:
            out = X.reshape(-1, X.shape[-1]).dot(Y).reshape(*X.shape[:-1], Y.shape[-1])
        else:  # an empty inner axis (no measurement, m = 0): reshape(-1, 0) is ambiguous
            out = X @ Y
        result: FloatArray = out
        return result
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
            out: FloatArray = P.reshape(-1, n * n).dot(MM).reshape(*P.shape[:-2], a, a)
            return out
    return mm(mm(M, P), tr(M) if Mt is None else Mt)


def mv(M: FloatArray, v: FloatArray) -> FloatArray:
    """``M v`` for M (..., a, b) and v (..., b)."""
    out: FloatArray
    if M.ndim == 2:
        out = v.dot(M.T)
    else:
        out = np.einsum("...ij,...j->...i", M, v)
    result: FloatArray = out
    return result


_S_HINT = ("the innovation covariance S = H P H^T + R", "(e.g. R = 0 and a state the "
           "measurement already determines exactly); make R positive definite")


#: relative pivot d_j / S_jj of S = L D L^T below which S counts as singular: with entries
#: rounded to a few eps the computed pivot has no correct digit left (cond(S) > ~1e13)
_PIVOT = 64 * float(np.finfo(np.float64).eps)


def _singular(what: tuple[str, str]) -> SingularityError:
    return SingularityError(f"{what[0][0].upper()}{what[0][1:]} is singular {what[1]}")


def _rounding_singular(S: FloatArray) -> bool:
    """Whether S (..., m, m), symmetric, is singular to rounding; for a stack, some item.

    The test is on the correlation matrix :math:`C = D^{-1/2} S D^{-1/2}` (unit diagonal)
    of each item: the squared diagonal of its Cholesky factor are the relative pivots
    :math:`d_j / S_{jj}` of the square-root-free factorization, and a pivot of rounding size
    (``_PIVOT``) leaves the solution no correct digit. Where the factorization fails (C not
    positive definite), an eigenvalue of C above ``-m _PIVOT`` means a positive
    semi-definite S of lower rank, indefinite only by rounding (the usual case: R = 0 and
    redundant measurements); a clearly indefinite item, and one with a diagonal entry that
    is not positive, is left to the caller's LU solve. So a stack whose items are each
    clearly positive definite or clearly indefinite is not singular to rounding (False).
    """
    diag = S.diagonal(axis1=-2, axis2=-1)
    if not (diag > 0).all():
        positive = (diag > 0).all(axis=-1)
        S, diag = S[positive], diag[positive]
    scale = np.sqrt(diag)
    C = S / (scale[..., :, None] * scale[..., None, :])
    try:
        L = np.linalg.cholesky(C)
    except np.linalg.LinAlgError:
        # (numpy does not say which item failed: the clearly indefinite items are set
        # aside, and one of the others failing again is singular to rounding)
        lowest = np.linalg.eigvalsh(C)[..., 0]
        try:
            L = np.linalg.cholesky(C[lowest >= -S.shape[-1] * _PIVOT])
        except np.linalg.LinAlgError:
            return True
    return bool((L.diagonal(axis1=-2, axis2=-1) ** 2 <= _PIVOT).any())


def _lu_solve(S: FloatArray, B: FloatArray, what: tuple[str, str] = _S_HINT) -> FloatArray:
    try:
        return np.asarray(np.linalg.solve(S, B), dtype=np.float64)
    except np.linalg.LinAlgError:
        raise _singular(what) from None


class _NotDefiniteError(Exception):
    """A pivot of S = L D L^T failed the relative test (raised by :func:`_relative_pivot`)."""


def _relative_pivot(ops: Ops, d: Column, s: Column) -> None:
    """The pivot test of the stack solves: ``d_j > _PIVOT S_jj`` for every item."""
    if not np.all(d > _PIVOT * s):
        raise _NotDefiniteError


def _ldl_columns(S: FloatArray, b: list[FloatArray], what: tuple[str, str]
                 ) -> list[Column] | None:
    """``x`` with ``S x = b`` for a stack S (..., m, m) and the rows ``b_i`` (..., k) of the
    right-hand sides: the one square-root-free kernel :func:`robotik._columns.cholesky_factor`
    (``unit=True``) on S's entries, each a column over the stack with a trailing axis for the
    k right-hand sides. Raises :class:`SingularityError` if a pivot fails the relative test
    and S is singular to rounding (:func:`_rounding_singular`); None if S is clearly not
    positive definite (the caller solves by LU).
    """
    m = S.shape[-1]
    lower = [[S[..., i, j, None] for j in range(i + 1)] for i in range(m)]
    try:
        L = cholesky_factor(ARRAY, lower, unit=True, pivot=_relative_pivot)
    except _NotDefiniteError:
        if _rounding_singular(S):
            raise _singular(what) from None
        return None
    return cholesky_substitute(L, b, unit=True)


def solve_right_spd(B: FloatArray, S: FloatArray) -> FloatArray:
    """``B S^-1`` for B (..., k, m) and symmetric positive definite S (..., m, m).

    The gain ``K = P H^T S^-1``, square-root free, so that where S is diagonal every entry
    is one correctly rounded division: for m = 1 a division; for a stack with m = 2..4 the
    factorization :math:`S = L D L^T` of :func:`robotik._columns.cholesky_factor` on the
    columns of the stack (as :func:`solve_spd`); for one filter with m = 2 the same formulas
    written out on Python floats (the kernel's loops would cost several times this solve in
    a single filter step); otherwise an LU solve of S scaled to a unit diagonal, the
    diagonal divided out last (LAPACK's triangular solves multiply by reciprocals, which a
    division avoids).
    Raises :class:`robotik.errors.SingularityError` for a singular S, also for one singular
    only to rounding (for m >= 2: a relative pivot of rounding size; e.g. R = 0 with more
    measurement components than states), whose gain would have no correct digit.
    """
    m = S.shape[-1]
    out: FloatArray
    if S.ndim == 2 and B.ndim == 2:  # one filter
        if m == 1:
            if S[0, 0] > 0:
                out = B / S
                return out
        elif m == 2:  # S = L D L^T on Python floats, the kernel's formulas written out (a
            # call of cholesky_factor/cholesky_substitute per row of B costs ~5x this)
            (s11, _), (s21, s22) = S.tolist()
            if s11 > 0:
                l21 = s21 / s11
                d = s22 - l21 * s21
                if d > _PIVOT * s22:
                    flat = []  # (a flat list converts quicker than a list of rows)
                    for b1, b2 in B.tolist():
                        x2 = (b2 - l21 * b1) / d
                        flat.append(b1 / s11 - l21 * x2)
                        flat.append(x2)
                    out = np.array(flat).reshape(B.shape)
                    return out
                if d >= -_PIVOT * s22:  # singular to rounding: a gain of rounding errors
                    raise _singular(_S_HINT)
        else:  # LU of S scaled to a unit diagonal
            diag = S.diagonal()
            # (a Python min: numpy's reductions cost microseconds; m = 0, no measurement:
            # the LU solve below returns the empty gain)
            if m and min(diag.tolist()) > 0:
                lu, _, Yt, info = _dgesv(S / diag, B.T)
                pivots = [abs(u) for u in lu.diagonal().tolist()]
                # (the columns scaled to a unit diagonal: pivots of rounding size relative
                # to the largest leave the gain no correct digit, as in the m = 2 test)
                if info != 0 or min(pivots) <= _PIVOT * max(pivots):
                    raise _singular(_S_HINT)
                out = Yt.T / diag
                result: FloatArray = out
                return result
        result = _lu_solve(S, B.T).T
        return result
    if m == 1:
        if (S > 0).all():
            out = B / S
            return out
        result = _lu_solve(S, tr(B)).swapaxes(-1, -2)
        return result
    if B.ndim > 2 and 0 < m <= 4:  # X S = B, i.e. S X^T = B^T: B's columns are the rows
        x = _ldl_columns(S, [B[..., i] for i in range(m)], _S_HINT)
        if x is None:
            result = _lu_solve(S, tr(B)).swapaxes(-1, -2)
            return result
        out = np.empty((*np.shape(x[0]), m))
        for i, xi in enumerate(x):
            out[..., i] = xi
        return out
    # Y (D^-1 S) = B with D = diag(S), then K = Y D^-1; (D^-1 S)^T = S D^-1 (S symmetric)
    if m and _rounding_singular(S):
        raise _singular(_S_HINT)
    scale = S.diagonal(axis1=-2, axis2=-1)[..., None, :]
    if not (scale > 0).all():
        result = _lu_solve(S, tr(B)).swapaxes(-1, -2)
        return result
    out = _lu_solve(S / scale, tr(B)).swapaxes(-1, -2) / scale
    return out


def solve_spd(S: FloatArray, B: FloatArray, what: tuple[str, str] = _S_HINT) -> FloatArray:
    """``S^-1 B`` for symmetric positive definite S (..., m, m) and B (..., m, k).

    One 2-D system: a Cholesky solve (LAPACK ``dposv``). A stack with m <= 4: the
    square-root-free Cholesky factorization :math:`S = L D L^T` of
    :func:`robotik._columns.cholesky_factor`, entry by entry on the whole stack. Raises
    :class:`robotik.errors.SingularityError` when S is singular, also when only to rounding
    (a relative pivot of rounding size, or an S indefinite only by rounding, see
    :func:`_rounding_singular`); a clearly indefinite S (and m > 4 on a stack) is solved by
    LU.
    """
    if S.ndim == 2 and B.ndim == 2 and S.size:
        factor, X, info = _dposv(S, B)
        if info == 0:
            # pivots d_j / S_jj = c_jj^2 / S_jj of rounding size: no correct digit left
            if min((c * c / s for c, s in zip(factor.diagonal().tolist(),
                                               S.diagonal().tolist(), strict=True))) <= _PIVOT:
                raise _singular(what)
            solution: FloatArray = X
            return solution
        if min(S.diagonal().tolist()) > 0 and _rounding_singular(S):
            raise _singular(what)
        return _lu_solve(S, B, what)
    m = S.shape[-1]
    if m > 4 or m == 0:  # (m = 0: no measurement, an empty solution)
        if m and _rounding_singular(S):
            raise _singular(what)
        return _lu_solve(S, B, what)
    shape = np.broadcast_shapes(S.shape[:-2], B.shape[:-2])
    x = _ldl_columns(S, [B[..., i, :] for i in range(m)], what)
    if x is None:
        return _lu_solve(np.broadcast_to(S, (*shape, m, m)),
                         np.broadcast_to(B, (*shape, *B.shape[-2:])), what)
    out = np.stack(x, axis=-2)
    return np.broadcast_to(out, (*shape, *out.shape[-2:])) if out.shape[:-2] != shape else out
