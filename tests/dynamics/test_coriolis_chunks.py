"""coriolis_matrix and mass_matrix_derivatives on a batch of several chunks: the same to the
bit as each state alone (and as the whole batch at once), in bounded memory."""

from __future__ import annotations

import tracemalloc

import numpy as np
import pytest

import robotik.dynamics as dyn
from robotik import models
from robotik.dynamics import _coriolis
from robotik.kinematics import Chain

ROBOT = models.ur5()
N = ROBOT.n_joints
# CHUNK_BYTES for chunks of 3 six-joint states (the states-per-chunk rule, inverted)
THREE_STATES = 3 * 8 * 36 * (3 * N**3 + 3 * N**2 + 6 * N)


@pytest.fixture
def three_per_chunk(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    """Chunks of 3 states; the list collects the number of states of every kernel call."""
    monkeypatch.setattr(_coriolis, "CHUNK_BYTES", THREE_STATES)
    calls: list[int] = []
    kernel = _coriolis._derivatives

    def counted(chain: Chain, q: np.ndarray) -> np.ndarray:
        calls.append(int(np.prod(q.shape[:-1])))
        return kernel(chain, q)

    monkeypatch.setattr(_coriolis, "_derivatives", counted)
    return calls


def per_state_coriolis(q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    q, qd = np.broadcast_arrays(q, qd)
    out = np.empty((*q.shape, N))
    for idx in np.ndindex(q.shape[:-1]):
        out[idx] = dyn.coriolis_matrix(ROBOT, q[idx], qd[idx])
    return out


def test_the_chunk_rule_gives_tens_of_mb_per_chunk() -> None:
    assert _coriolis._states_per_chunk(6) == 147
    assert _coriolis._states_per_chunk(1) == 9709
    assert _coriolis._states_per_chunk(60) == 1  # never zero states
    assert _coriolis._states_per_chunk(3) == 924


def test_a_multi_dimensional_batch_broadcast_against_qd_equals_each_state(
        three_per_chunk: list[int], rng: np.random.Generator) -> None:
    q = rng.uniform(-3.0, 3.0, (4, 5, N))
    qd = rng.uniform(-2.0, 2.0, (5, N))  # broadcast over the first axis of q
    C = dyn.coriolis_matrix(ROBOT, q, qd)
    assert three_per_chunk == [3] * 6 + [2]  # 20 states: 7 chunks, the last one short
    assert C.shape == (4, 5, N, N) and C.flags.c_contiguous
    three_per_chunk.clear()
    expected = per_state_coriolis(q, qd)
    assert three_per_chunk == [1] * 20  # each state alone: one kernel call per state
    np.testing.assert_array_equal(C, expected)
    # and qd broadcast the other way: one state of q against a batch of velocities
    C1 = dyn.coriolis_matrix(ROBOT, q[0, 0], qd[None].repeat(2, 0))
    np.testing.assert_array_equal(C1, per_state_coriolis(q[0, 0], qd[None].repeat(2, 0)))


def test_the_chunked_batch_equals_the_whole_batch_at_once(
        monkeypatch: pytest.MonkeyPatch, rng: np.random.Generator) -> None:
    q, qd = rng.uniform(-3.0, 3.0, (2, 7, N)), rng.uniform(-2.0, 2.0, (2, 7, N))
    whole = dyn.coriolis_matrix(ROBOT, q, qd), dyn.mass_matrix_derivatives(ROBOT, q)
    assert 14 <= _coriolis._states_per_chunk(N)  # the default: one chunk for 14 states
    monkeypatch.setattr(_coriolis, "CHUNK_BYTES", THREE_STATES)
    np.testing.assert_array_equal(dyn.coriolis_matrix(ROBOT, q, qd), whole[0])
    np.testing.assert_array_equal(dyn.mass_matrix_derivatives(ROBOT, q), whole[1])


@pytest.mark.parametrize("size", [0, 1, 3, 4, 7])
def test_chunk_boundaries(three_per_chunk: list[int], size: int,
                          rng: np.random.Generator) -> None:
    q, qd = rng.uniform(-3.0, 3.0, (size, N)), rng.uniform(-2.0, 2.0, (size, N))
    C = dyn.coriolis_matrix(ROBOT, q, qd)
    assert C.shape == (size, N, N)
    # at most one chunk: one call on the batch as given; else chunks of 3, the last short
    expected = [size] if size <= 3 else [min(3, size - s) for s in range(0, size, 3)]
    assert three_per_chunk == expected
    np.testing.assert_array_equal(C, per_state_coriolis(q, qd))


def test_mass_matrix_derivatives_returns_the_full_result_per_state(
        three_per_chunk: list[int], rng: np.random.Generator) -> None:
    q = rng.uniform(-3.0, 3.0, (2, 5, N))
    dM = dyn.mass_matrix_derivatives(ROBOT, q)
    assert three_per_chunk == [3, 3, 3, 1]
    assert dM.shape == (2, 5, N, N, N)
    for idx in np.ndindex(2, 5):
        np.testing.assert_array_equal(dM[idx], dyn.mass_matrix_derivatives(ROBOT, q[idx]))
    # an independent check of the values: central differences of M
    eps = 1e-6
    for k in range(N):
        e = np.zeros(N)
        e[k] = eps
        fd = (dyn.mass_matrix(ROBOT, q + e) - dyn.mass_matrix(ROBOT, q - e)) / (2 * eps)
        np.testing.assert_allclose(dM[..., k, :, :], fd, atol=1e-7)


def test_mdot_minus_2c_is_skew_and_c_qd_is_the_rnea_velocity_term_on_the_chunked_path(
        three_per_chunk: list[int], rng: np.random.Generator) -> None:
    q, qd = rng.uniform(-3.0, 3.0, (3, 4, N)), rng.uniform(-2.0, 2.0, (3, 4, N))
    C = dyn.coriolis_matrix(ROBOT, q, qd)
    Mdot = np.einsum("...kij,...k->...ij", dyn.mass_matrix_derivatives(ROBOT, q), qd)
    assert len(three_per_chunk) == 8  # 12 states twice, 3 per chunk
    Nmat = Mdot - 2.0 * C
    # an exact identity: only rounding of the O(100) products remains (~1e-14 observed)
    np.testing.assert_allclose(Nmat, -np.swapaxes(Nmat, -1, -2), rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.einsum("...ij,...j->...i", C, qd),
                               dyn.velocity_torques(ROBOT, q, qd), rtol=0, atol=1e-11)


def test_ten_thousand_states_stay_within_tens_of_mb(rng: np.random.Generator) -> None:
    q, qd = rng.uniform(-3.0, 3.0, (10**4, N)), rng.uniform(-2.0, 2.0, (10**4, N))
    dyn.coriolis_matrix(ROBOT, q[:2], qd[:2])  # (first-call allocations, e.g. cached data)
    tracemalloc.start()
    try:
        C = dyn.coriolis_matrix(ROBOT, q, qd)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    # 27 MiB measured (1.7 GB for the whole batch at once); the result alone is 2.7 MiB
    assert peak < 64 * 2**20
    for i in (0, 146, 147, 9999):  # first, around the first chunk boundary, last
        np.testing.assert_array_equal(C[i], dyn.coriolis_matrix(ROBOT, q[i], qd[i]))
