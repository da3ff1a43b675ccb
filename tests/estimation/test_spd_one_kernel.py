"""One Cholesky / L D L^T kernel (robotik._columns) for the filters and the dynamics.

The kernel is cross-checked on Python floats and on numpy columns against numpy's Cholesky
factor and scipy's ``cho_solve`` for random SPD matrices of sizes 1..6, near-singular and
indefinite ones; the estimation stack solves and the dynamics solves are checked to run it.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

import robotik._columns as columns
import robotik.dynamics as dyn
from robotik._columns import ARRAY, FLOAT, cholesky_factor, cholesky_substitute, single
from robotik.dynamics import _kernels as dynamics_kernels
from robotik.errors import SingularityError
from robotik.estimation import _linalg
from robotik.estimation._linalg import solve_right_spd, solve_spd
from robotik.models import ur5
from robotik.vehicles import Unicycle

SIZES = [1, 2, 3, 4, 5, 6]


def _spd(rng: np.random.Generator, n: int, batch: tuple[int, ...] = ()) -> np.ndarray:
    G = rng.normal(size=(*batch, n, n))
    return G @ np.swapaxes(G, -1, -2) + 0.5 * np.eye(n)


def _lower_floats(S: np.ndarray) -> list[list[float]]:
    return [S[i, : i + 1].tolist() for i in range(S.shape[-1])]


def _lower_columns(S: np.ndarray) -> list[list[np.ndarray]]:
    return [[S[..., i, j] for j in range(i + 1)] for i in range(S.shape[-1])]


def _as_matrix(L: list[list[object]], n: int, batch: tuple[int, ...] = ()) -> np.ndarray:
    out = np.zeros((*batch, n, n))
    for i, row in enumerate(L):
        for j, e in enumerate(row):
            out[..., i, j] = e
    return out


@pytest.mark.parametrize("n", SIZES)
def test_factor_on_floats_equals_numpy_cholesky(n: int, rng: np.random.Generator) -> None:
    S = _spd(rng, n)
    C = np.linalg.cholesky(S)
    L = cholesky_factor(FLOAT, _lower_floats(S))
    assert all(type(e) is float for row in L for e in row)
    np.testing.assert_allclose(_as_matrix(L, n), C, rtol=1e-12, atol=1e-13)
    # L D L^T: the unit factor is C scaled by its diagonal, D the squared diagonal
    Lu = _as_matrix(cholesky_factor(FLOAT, _lower_floats(S), unit=True), n)
    c = np.diag(C)
    np.testing.assert_allclose(np.diag(Lu), c**2, rtol=1e-12)
    np.testing.assert_allclose(np.tril(Lu, -1), np.tril(C / c, -1), rtol=1e-11, atol=1e-13)


@pytest.mark.parametrize("n", SIZES)
@pytest.mark.parametrize("unit", [False, True])
def test_substitute_on_floats_equals_scipy(n: int, unit: bool, rng: np.random.Generator) -> None:
    S = _spd(rng, n)
    b = rng.normal(size=n)
    x = cholesky_substitute(cholesky_factor(FLOAT, _lower_floats(S), unit=unit), b.tolist(),
                            unit=unit)
    expected = scipy.linalg.cho_solve(scipy.linalg.cho_factor(S, lower=True), b)
    np.testing.assert_allclose(x, expected, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(S @ np.array(x), b, rtol=0, atol=1e-11)


@pytest.mark.parametrize("n", SIZES)
@pytest.mark.parametrize("unit", [False, True])
def test_columns_equal_a_loop_of_floats_and_numpy(n: int, unit: bool,
                                                  rng: np.random.Generator) -> None:
    S = _spd(rng, n, (7,))
    b = rng.normal(size=(7, n))
    L = cholesky_factor(ARRAY, _lower_columns(S), unit=unit)
    x = np.stack(cholesky_substitute(L, [b[:, i] for i in range(n)], unit=unit), axis=-1)
    np.testing.assert_allclose(x, np.linalg.solve(S, b[..., None])[..., 0], rtol=1e-10,
                               atol=1e-12)
    for k in range(7):  # the same arithmetic on floats: bit for bit
        Lk = cholesky_factor(FLOAT, _lower_floats(S[k]), unit=unit)
        np.testing.assert_array_equal(_as_matrix(L, n, (7,))[k], _as_matrix(Lk, n))
        np.testing.assert_array_equal(x[k], cholesky_substitute(Lk, b[k].tolist(), unit=unit))
    if not unit:
        np.testing.assert_allclose(_as_matrix(L, n, (7,)), np.linalg.cholesky(S), rtol=1e-12,
                                   atol=1e-13)


def test_columns_broadcast_to_several_right_hand_sides(rng: np.random.Generator) -> None:
    # L's columns with a trailing axis of length 1, b rows of k = 3 right-hand sides
    S = _spd(rng, 3, (5,))
    B = rng.normal(size=(5, 3, 3))
    L = cholesky_factor(ARRAY, [[S[..., i, j, None] for j in range(i + 1)] for i in range(3)],
                        unit=True)
    X = np.stack(cholesky_substitute(L, [B[..., i, :] for i in range(3)], unit=True), axis=-2)
    np.testing.assert_allclose(X, np.linalg.solve(S, B), rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("n", [2, 4, 6])
def test_near_singular_spd_is_solved_to_its_condition(n: int) -> None:
    Q, _ = np.linalg.qr(np.random.default_rng(n).normal(size=(n, n)))
    eig = np.logspace(0, -9, n)
    S = Q @ np.diag(eig) @ Q.T
    S = (S + S.T) / 2
    b = np.random.default_rng(n + 1).normal(size=n)
    exact = Q @ ((Q.T @ b) / eig)
    for unit in (False, True):
        x = cholesky_substitute(cholesky_factor(FLOAT, _lower_floats(S), unit=unit), b.tolist(),
                                unit=unit)
        assert np.linalg.norm(np.array(x) - exact) <= 1e-4 * np.linalg.norm(exact)
        L = cholesky_factor(ARRAY, _lower_columns(np.stack([S, np.eye(n)])), unit=unit)
        xc = cholesky_substitute(L, [np.array([bi, bi]) for bi in b], unit=unit)
        np.testing.assert_array_equal(np.array(xc)[:, 0], x)


@pytest.mark.parametrize("n", [2, 3, 5])
def test_indefinite_matrix_is_refused(n: int, rng: np.random.Generator) -> None:
    S = _spd(rng, n)
    S[-1, -1] = -1.0  # the last pivot is negative
    for unit in (False, True):
        with pytest.raises(SingularityError, match=r"^matrix is not positive definite$"):
            cholesky_factor(FLOAT, _lower_floats(S), unit=unit)
        # one indefinite item of a batch refuses the batch
        with pytest.raises(SingularityError, match="not positive definite"):
            cholesky_factor(ARRAY, _lower_columns(np.stack([np.eye(n), S])), unit=unit)


def test_pivot_hook_sees_every_pivot_and_its_diagonal_entry(rng: np.random.Generator) -> None:
    S = _spd(rng, 4)
    seen: list[tuple[float, float]] = []
    cholesky_factor(FLOAT, _lower_floats(S), unit=True,
                    pivot=lambda ops, d, s: seen.append((d, s)))
    C = np.linalg.cholesky(S)
    np.testing.assert_allclose([d for d, _ in seen], np.diag(C) ** 2, rtol=1e-12)
    assert [s for _, s in seen] == np.diag(S).tolist()

    def refuse(ops: object, d: float, s: float) -> None:
        raise RuntimeError("refused")

    with pytest.raises(RuntimeError, match="refused"):
        cholesky_factor(FLOAT, _lower_floats(S), pivot=refuse)


# ----------------------------------------------------------------- estimation uses the kernel
def _spy(monkeypatch: pytest.MonkeyPatch, module: object, name: str) -> list[dict[str, object]]:
    calls: list[dict[str, object]] = []
    inner = getattr(module, name)

    def spy(*args: object, **kwargs: object) -> object:
        calls.append(kwargs)
        return inner(*args, **kwargs)

    monkeypatch.setattr(module, name, spy)
    return calls


@pytest.mark.parametrize("m", [1, 2, 3, 4])
def test_estimation_stack_solves_run_the_kernel(m: int, monkeypatch: pytest.MonkeyPatch,
                                                rng: np.random.Generator) -> None:
    calls = _spy(monkeypatch, _linalg, "cholesky_factor")
    S = _spd(rng, m, (6,))
    B = rng.normal(size=(6, m, 3))
    np.testing.assert_allclose(solve_spd(S, B), np.linalg.solve(S, B), rtol=1e-10, atol=1e-12)
    assert len(calls) == 1 and calls[0]["unit"] is True
    if m > 1:  # (m = 1 is one division)
        K = solve_right_spd(np.swapaxes(B, -1, -2), S)
        np.testing.assert_allclose(K, np.swapaxes(np.linalg.solve(S, B), -1, -2), rtol=1e-10,
                                   atol=1e-12)
        assert len(calls) == 2 and calls[1]["unit"] is True


def test_one_filter_m2_gain_equals_the_kernel_on_a_stack_bit_for_bit(
        rng: np.random.Generator) -> None:
    # one filter's m = 2 gain is the kernel's formulas written out on floats: the same
    # arithmetic as the stack, so a filter alone and in a batch agree exactly
    for _ in range(20):
        S = _spd(rng, 2)
        B = rng.normal(size=(4, 2))
        K = solve_right_spd(B, S)
        np.testing.assert_array_equal(K, solve_right_spd(np.stack([B, -B]), np.stack([S, S]))[0])
        L = cholesky_factor(FLOAT, _lower_floats(S), unit=True)
        np.testing.assert_array_equal(K, [cholesky_substitute(L, b, unit=True)
                                          for b in B.tolist()])
        np.testing.assert_allclose(K @ S, B, rtol=0, atol=1e-12)


@pytest.mark.parametrize("m", [2, 3, 4])
def test_diagonal_S_gives_correctly_rounded_divisions(m: int, rng: np.random.Generator) -> None:
    S = np.zeros((5, m, m))
    diag = rng.uniform(0.1, 3.0, size=(5, m))
    S[:, np.arange(m), np.arange(m)] = diag
    B = rng.normal(size=(5, 4, m))
    np.testing.assert_array_equal(solve_right_spd(B, S), B / diag[:, None, :])
    np.testing.assert_array_equal(solve_spd(S, np.swapaxes(B, -1, -2)),
                                  np.swapaxes(B, -1, -2) / diag[:, :, None])


@pytest.mark.parametrize("m", [2, 3, 4])
def test_estimation_rounding_singular_and_indefinite_stacks(m: int) -> None:
    H = np.random.default_rng(m).normal(size=(m, 1))
    S = H @ H.T  # rank 1: singular (to rounding)
    B = np.ones((2, 3, m))
    with pytest.raises(SingularityError, match=r"^The innovation covariance S = H P H\^T"):
        solve_right_spd(B, np.stack([S, S]))
    with pytest.raises(SingularityError, match=r"^The innovation covariance S = H P H\^T"):
        solve_spd(np.stack([S, S]), np.swapaxes(B, -1, -2))
    # clearly indefinite: solved by LU, not refused
    A = np.eye(m)
    A[0, 1] = A[1, 0] = 2.0
    Sx = np.stack([A, 2.0 * A])
    np.testing.assert_allclose(solve_spd(Sx, np.swapaxes(B, -1, -2)),
                               np.linalg.solve(Sx, np.swapaxes(B, -1, -2)), atol=1e-12)
    np.testing.assert_allclose(solve_right_spd(B, Sx),
                               np.swapaxes(np.linalg.solve(Sx, np.swapaxes(B, -1, -2)), -1, -2),
                               atol=1e-12)


# ------------------------------------------------------------------- dynamics uses the kernel
def test_dynamics_imports_the_one_kernel(monkeypatch: pytest.MonkeyPatch) -> None:
    assert dynamics_kernels.cholesky_substitute is columns.cholesky_substitute
    assert dynamics_kernels.factor_spd is columns.cholesky_factor
    calls = _spy(monkeypatch, dynamics_kernels, "factor_spd")
    M = np.array([[4.0, 2.0], [2.0, 3.0]])
    np.testing.assert_allclose(dyn.cholesky_solve(M, [2.0, 1.0]), [0.5, 0.0], atol=1e-15)
    np.testing.assert_allclose(dyn.cholesky_solve(np.stack([M, 2 * M]), [2.0, 1.0]),
                               [[0.5, 0.0], [0.25, 0.0]], atol=1e-15)
    assert len(calls) == 2 and not any(c.get("unit", False) for c in calls)
    with pytest.raises(SingularityError, match=r"^mass matrix is not positive definite"):
        dyn.cholesky_solve(np.diag([1.0, -1.0]), [1.0, 1.0])
    with pytest.raises(SingularityError, match=r"^mass matrix is not positive definite"):
        dyn.cholesky_solve(np.diag([1.0, -1.0])[None], [1.0, 1.0])


def test_traced_forward_dynamics_factors_with_the_kernel(monkeypatch: pytest.MonkeyPatch,
                                                         rng: np.random.Generator) -> None:
    from robotik.dynamics._forward import _accelerations

    chain = ur5().chain
    gravity = (0.0, 0.0, -9.81)
    calls = _spy(monkeypatch, dynamics_kernels, "factor_spd")
    # (a variant of its own: traced here, not taken from the chain's store)
    kernel = dynamics_kernels.traced_dynamics(
        "forward_dynamics", chain, gravity, ("q", "qd", "tau"),
        lambda ops, q, qd, tau: _accelerations(ops, chain, q, qd, tau, gravity, None),
        variant=("test_spd_one_kernel",))
    assert len(calls) == 1
    assert kernel.source.count("sqrt_pd(") == 6  # the kernel's sqrt, one per pivot
    q, qd, tau = rng.uniform(-1, 1, 6), rng.uniform(-1, 1, 6), rng.uniform(-5, 5, 6)
    qdd = dynamics_kernels.run_traced(kernel, q.tolist(), qd.tolist(), tau.tolist())
    M = dyn.mass_matrix(chain, q)
    h = dyn.inverse_dynamics(chain, q, qd, np.zeros(6))
    np.testing.assert_allclose(qdd, np.linalg.solve(M, tau - h), rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(dyn.forward_dynamics(chain, q, qd, tau), qdd, rtol=1e-12,
                               atol=1e-12)


# ------------------------------------------------------------------- huge ints are ValueErrors
def test_single_item_path_refuses_an_int_beyond_the_float_range() -> None:
    assert single([10**400, 0.0], (2,)) is None
    assert single((0.0, -(10**400)), (2,)) is None
    assert single(10**400, ()) is None
    robot = ur5()
    with pytest.raises(ValueError, match="Expected q to be a numeric array"):
        robot.forward_kinematics([10**400, 0, 0, 0, 0, 0])
    with pytest.raises(ValueError, match="Expected q to be a numeric array"):
        dyn.forward_dynamics(robot, (0, 10**400, 0, 0, 0, 0), np.zeros(6), np.zeros(6))
    with pytest.raises(ValueError, match="Expected dt to be a numeric array"):
        Unicycle().step([0.0, 0.0, 0.0], [1.0, 0.0], 10**400)
    with pytest.raises(ValueError, match="Expected state to be a numeric array"):
        Unicycle().step([0.0, 0.0, 10**400], [1.0, 0.0], 0.1)
