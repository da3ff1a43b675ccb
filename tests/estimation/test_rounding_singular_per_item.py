"""A stack of innovation covariances is judged item by item.

A stack is singular to rounding if some item is (R = 0 with redundant measurements: a positive
semi-definite S of lower rank, indefinite only by rounding), and then the gain solves raise
SingularityError; a stack whose items are each clearly positive definite or clearly
indefinite is solved (LU for the indefinite ones), as numpy solves it item by item. Before,
one clearly indefinite item made the well-conditioned positive definite items of the stack
count as singular and the whole stack was refused.

The items are built with a known kind and the kind is checked independently (the eigenvalues
of each item's correlation matrix); the solves are cross-checked with ``np.linalg.solve`` on
each item alone.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from robotik.errors import SingularityError
from robotik.estimation import _linalg
from robotik.estimation._linalg import solve_right_spd, solve_spd

MESSAGE = re.escape(
    "The innovation covariance S = H P H^T + R is singular (e.g. R = 0 and a state the "
    "measurement already determines exactly); make R positive definite")
KINDS = ("pd", "indefinite", "rank")
SIZES = [2, 3, 4, 5, 6]  # m <= 4: the stacked L D L^T kernel; m = 5, 6: the LU path


def _item(rng: np.random.Generator, m: int, kind: str) -> np.ndarray:
    if kind == "pd":  # well conditioned
        G = rng.normal(size=(m, m))
        S = G @ G.T + m * np.eye(m)
    elif kind == "indefinite":  # clearly: one eigenvalue well below zero, positive diagonal
        while True:
            Q, _ = np.linalg.qr(rng.normal(size=(m, m)))
            e = rng.uniform(0.5, 3.0, size=m)
            e[0] = -rng.uniform(0.5, 2.0)
            S = (Q * e) @ Q.T
            if (np.diag(S) > 0.1).all():
                break
    else:  # R = 0 and more measurement components than states: S = H P H^T of rank r < m
        while True:
            r = int(rng.integers(1, m))
            H = rng.normal(size=(m, r))
            G = rng.normal(size=(r, r))
            X = H @ (G @ G.T + np.eye(r)) @ H.T
            S = 0.5 * (X + X.T)
            # (the rule's known limit: about one draw in a hundred has a computed last
            # pivot just above 64 eps and passes as regular; this file is about how items
            # combine in a stack, so such a draw is redrawn)
            if _correlation_eigenvalues(S)[m - r] > 0.05 and _item_rule(S):
                return S
    return 0.5 * (S + S.T)


def _correlation(S: np.ndarray) -> np.ndarray:
    d = np.sqrt(np.diag(S))
    return S / np.outer(d, d)


def _correlation_eigenvalues(S: np.ndarray) -> np.ndarray:
    return np.linalg.eigvalsh(_correlation(S))


def _item_rule(S: np.ndarray) -> bool:
    """The documented rule for one matrix with a positive diagonal, restated: a relative
    pivot (squared diagonal of the correlation matrix's Cholesky factor) of at most 64 eps,
    or, where that factorization fails, a lowest eigenvalue of at least -m 64 eps."""
    pivot = 64 * np.finfo(np.float64).eps
    try:
        return bool(np.diag(np.linalg.cholesky(_correlation(S))).min() ** 2 <= pivot)
    except np.linalg.LinAlgError:
        return bool(_correlation_eigenvalues(S)[0] >= -S.shape[-1] * pivot)


def _stack(rng: np.random.Generator, m: int, kinds: list[str]) -> np.ndarray:
    S = np.stack([_item(rng, m, k) for k in kinds])
    for Si, k in zip(S, kinds, strict=True):  # the kinds, checked independently
        lowest = _correlation_eigenvalues(Si)[0]
        if k == "pd":
            assert lowest > 1e-3
        elif k == "indefinite":
            assert lowest < -1e-2
        else:
            assert abs(lowest) < 1e-12
    return S


def _random_kinds(rng: np.random.Generator, count: int) -> list[list[str]]:
    return [[KINDS[i] for i in rng.integers(0, 3, size=4)] for _ in range(count)]


def _check_solves(S: np.ndarray, kinds: list[str], rng: np.random.Generator) -> None:
    N, m = S.shape[0], S.shape[-1]
    B = rng.normal(size=(N, m, 3))
    Bt = np.swapaxes(B, -1, -2).copy()
    B2 = rng.normal(size=(3, m))  # one right-hand side for the whole stack
    if "rank" in kinds:
        with pytest.raises(SingularityError, match="^" + MESSAGE + "$"):
            solve_spd(S, B)
        with pytest.raises(SingularityError, match="^" + MESSAGE + "$"):
            solve_right_spd(Bt, S)
        with pytest.raises(SingularityError, match="^" + MESSAGE + "$"):
            solve_right_spd(B2, S)
        return
    expected = np.stack([np.linalg.solve(S[i], B[i]) for i in range(N)])
    np.testing.assert_allclose(solve_spd(S, B), expected, rtol=1e-9, atol=1e-11)
    np.testing.assert_allclose(solve_right_spd(Bt, S), np.swapaxes(expected, -1, -2),
                               rtol=1e-9, atol=1e-11)
    expected2 = np.stack([np.linalg.solve(S[i], B2.T).T for i in range(N)])
    np.testing.assert_allclose(solve_right_spd(B2, S), expected2, rtol=1e-9, atol=1e-11)


@pytest.mark.parametrize("m", SIZES)
def test_a_stack_is_singular_to_rounding_if_some_item_is(m: int) -> None:
    rng = np.random.default_rng(100 + m)
    for kinds in _random_kinds(rng, 25):
        S = _stack(rng, m, kinds)
        items = [_linalg._rounding_singular(Si) for Si in S]
        assert items == [_item_rule(Si) for Si in S]  # each item alone, as before
        assert items == [k == "rank" for k in kinds]
        assert _linalg._rounding_singular(S) is ("rank" in kinds)


@pytest.mark.parametrize("m", SIZES)
def test_random_mixed_stacks_are_solved_or_refused_item_by_item(m: int) -> None:
    rng = np.random.default_rng(200 + m)
    for kinds in _random_kinds(rng, 25):
        _check_solves(_stack(rng, m, kinds), kinds, rng)


@pytest.mark.parametrize("m", SIZES)
@pytest.mark.parametrize("kinds", [["pd", "indefinite"], ["indefinite", "pd", "pd"],
                                   ["pd", "rank"], ["indefinite", "rank"], ["rank", "rank"],
                                   ["indefinite", "indefinite"]])
def test_one_clearly_indefinite_item_leaves_a_stack_solvable(m: int, kinds: list[str]) -> None:
    rng = np.random.default_rng(300 + m)
    S = _stack(rng, m, kinds)
    _check_solves(S, kinds, rng)
    for Si, k in zip(S, kinds, strict=True):  # one matrix: refused exactly when a stack is
        B = rng.normal(size=(m, 2))
        if k == "rank":
            with pytest.raises(SingularityError, match="^" + MESSAGE + "$"):
                solve_spd(Si, B)
            with pytest.raises(SingularityError, match="^" + MESSAGE + "$"):
                solve_right_spd(B.T, Si)
        else:
            np.testing.assert_allclose(solve_spd(Si, B), np.linalg.solve(Si, B), rtol=1e-9,
                                       atol=1e-11)


@pytest.mark.parametrize("m", SIZES)
def test_an_item_with_a_negative_diagonal_entry_is_judged_alone(m: int) -> None:
    # an item with S_00 < 0 is clearly indefinite: it is left to LU, while a rounding
    # singular item beside it is still refused
    rng = np.random.default_rng(400 + m)
    negative = np.eye(m)
    negative[0, 0] = -1.0
    for other, refused in (("pd", False), ("rank", True)):
        S = np.stack([negative, _item(rng, m, other)])
        assert _linalg._rounding_singular(S) is refused
        _check_solves(S, ["indefinite", other], rng)
