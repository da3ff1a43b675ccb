"""A bool among numbers in a list or tuple given to a filter is refused, naming the argument.

Before this change numpy read ``[True, 1.0]`` as ``array([1., 1.])`` (float dtype), so
``kf.correct([True, 0.5])`` corrected with the measurement (1.0, 0.5), ``kf.predict([1,
True])`` pushed the state by B (1, 1), and a batched filter took ``[[0.5, True], ...]`` whole;
only all-bool lists (dtype bool) were refused. A list of numbers (ints, floats, numpy
scalars) is still read as numbers, and gives the filter step of the float array (and of
filterpy)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from filterpy.kalman import KalmanFilter as FilterpyKF

from robotik._validation import bool_entry, check_array
from robotik.estimation import (
    ExtendedKalmanFilter,
    KalmanFilter,
    UnscentedKalmanFilter,
    kf_correct,
    kf_predict,
)

A = np.array([[1.0, 0.1], [0.0, 1.0]])
Q = np.diag([1e-3, 1e-2])
R = np.diag([0.5, 0.25])


def kf(batch: int | None = None) -> KalmanFilter:
    x0 = [0.2, -0.1] if batch is None else np.tile([0.2, -0.1], (batch, 1))
    return KalmanFilter(A, np.eye(2), Q, R, x0, np.eye(2), B=np.eye(2))


def ekf() -> ExtendedKalmanFilter:
    return ExtendedKalmanFilter(lambda x, u: x @ A.T, lambda x: x, Q, R, [0.2, -0.1],
                                np.eye(2))


def ukf() -> UnscentedKalmanFilter:
    return UnscentedKalmanFilter(lambda x, u: x @ A.T, lambda x: x, Q, R, [0.2, -0.1],
                                 np.eye(2), alpha=1.0, beta=2.0, kappa=1.0)


FILTERS: dict[str, Callable[[], Any]] = {"kf": kf, "ekf": ekf, "ukf": ukf}

# (input, what the message names as the bad entry); each reads as numbers in numpy
MIXED = [
    ([True, 0.5], "bool True"),
    ((0.5, False), "bool False"),
    ([1, True], "bool True"),                          # numpy: int64
    ([np.float64(0.5), np.True_], "bool True"),        # numpy bool scalar
    ([0.5, np.array(True)], "array of dtype bool"),    # a 0-d bool array
]


def _float_reading(value: object) -> np.ndarray:
    """What numpy makes of the input (the silent reading before this change)."""
    return np.asarray(value, dtype=float)


@pytest.mark.parametrize("name", list(FILTERS))
@pytest.mark.parametrize("z, bad", MIXED, ids=repr)
def test_correct_refuses_a_bool_among_numbers(name: str, z: object, bad: str) -> None:
    flt = FILTERS[name]()
    assert _float_reading(z).dtype == np.float64  # numpy alone would take it
    x, P, steps = flt.x.copy(), flt.P.copy(), len(flt.history)
    kind = "list" if isinstance(z, list) else "tuple"
    with pytest.raises(ValueError, match=rf"^Expected z to be a numeric array, got {kind} "
                                         rf"with entry {bad}$"):
        flt.correct(z)
    np.testing.assert_array_equal(flt.x, x)  # nothing changed
    np.testing.assert_array_equal(flt.P, P)
    assert len(flt.history) == steps


@pytest.mark.parametrize("z", [
    [[0.5, 1.0], [True, 0.0], [0.1, 0.2]],             # nested lists
    ((0.5, 1.0), (0.3, 0.0), [0.1, np.False_]),        # tuples, numpy bool scalar
    [np.array([0.5, 1.0]), np.array([True, False]), np.array([0.1, 0.2])],  # bool rows
], ids=["nested", "tuples", "bool_row"])
def test_batched_kf_correct_refuses_a_bool_in_a_nested_list(z: object) -> None:
    # before: the batched filter's fast path took np.asarray(z) (float) as complete
    flt = kf(batch=3)
    x = flt.x.copy()
    with pytest.raises(ValueError, match=r"^Expected z to be a numeric array, got (list|tuple) "
                                         r"with entry (bool (True|False)|array of dtype bool)$"):
        flt.correct(z)
    np.testing.assert_array_equal(flt.x, x)


def test_object_arrays_with_a_bool_are_refused_as_before() -> None:
    z = np.array([0.5, True], dtype=object)
    for make in FILTERS.values():
        with pytest.raises(ValueError, match=r"^Expected z to be a numeric array, got array "
                                             r"of dtype object with entry bool True$"):
            make().correct(z)


@pytest.mark.parametrize("u, bad", [*MIXED, ([[0.5, 1.0], [0.0, True]], "bool True")],
                         ids=repr)
def test_kf_predict_refuses_a_bool_among_inputs(u: object, bad: str) -> None:
    flt = kf() if np.ndim(_float_reading(u)) == 1 else kf(batch=2)
    x = flt.x.copy()
    with pytest.raises(ValueError, match=rf"^Expected u to be a numeric array, got \w+ with "
                                         rf"entry {bad}$"):
        flt.predict(u)
    np.testing.assert_array_equal(flt.x, x)


def test_pure_functions_and_run_name_their_argument() -> None:
    x, P = np.zeros(2), np.eye(2)
    with pytest.raises(ValueError, match=r"^Expected u to be a numeric array, got list with "
                                         r"entry bool True$"):
        kf_predict(x, P, A, Q, np.eye(2), [0.5, True])
    with pytest.raises(ValueError, match=r"^Expected z to be a numeric array, got tuple with "
                                         r"entry bool True$"):
        kf_correct(x, P, (True, 0.5), np.eye(2), R)
    with pytest.raises(ValueError, match=r"^Expected zs to be a numeric array, got list with "
                                         r"entry bool True$"):
        kf().run([[0.5, 0.1], [True, 0.2]])
    with pytest.raises(ValueError, match=r"^Expected x0 to be a numeric array, got list with "
                                         r"entry bool True$"):
        KalmanFilter(A, np.eye(2), Q, R, [True, 0.0], np.eye(2))
    flt = kf()
    with pytest.raises(ValueError, match=r"^Expected x to be a numeric array, got list with "
                                         r"entry bool False$"):
        flt.x = [0.0, False]


@pytest.mark.parametrize("name", list(FILTERS))
def test_lists_of_numbers_give_the_step_of_the_float_array(name: str) -> None:
    z_list = [1, np.float64(0.25)]  # an int and a numpy float: numbers, not bools
    a, b = FILTERS[name](), FILTERS[name]()
    a.predict(np.array([0.1, 0.0]) if name == "kf" else None)
    b.predict([0.1, 0] if name == "kf" else None)
    ca, cb = a.correct(np.array([1.0, 0.25])), b.correct(z_list)
    np.testing.assert_array_equal(cb.x, ca.x)
    np.testing.assert_array_equal(cb.P, ca.P)


def test_kf_lists_match_filterpy() -> None:
    """Cross-check: a list input of ints and floats is filterpy's step on the float array."""
    flt = kf()
    ref = FilterpyKF(dim_x=2, dim_z=2, dim_u=2)
    ref.x, ref.P, ref.F, ref.H = np.array([[0.2], [-0.1]]), np.eye(2), A, np.eye(2)
    ref.Q, ref.R, ref.B = Q, R, np.eye(2)
    for u, z in [([1, 0.5], (2, 0.25)), ((0.0, -1), [1.5, 1])]:
        flt.predict(u)
        flt.correct(z)
        ref.predict(u=np.asarray(u, dtype=float)[:, None])
        ref.update(np.asarray(z, dtype=float)[:, None])
        np.testing.assert_allclose(flt.x, ref.x[:, 0], rtol=1e-13, atol=1e-15)
        np.testing.assert_allclose(flt.P, ref.P, rtol=1e-13, atol=1e-15)


def test_batched_kf_lists_of_numbers_match_the_float_array() -> None:
    z = [[0.5, 1], (0.25, np.float32(0.5)), [np.int64(2), 0.0]]
    a, b = kf(batch=3), kf(batch=3)
    ca, cb = a.correct(np.asarray(z, dtype=float)), b.correct(z)
    np.testing.assert_array_equal(cb.x, ca.x)
    # and each filter of the batch is the single filter (a batch equals a loop)
    for i in range(3):
        single = kf().correct(np.asarray(z[i], dtype=float))
        np.testing.assert_allclose(cb.x[i], single.x, rtol=1e-14, atol=1e-15)


def test_the_shared_check() -> None:
    assert bool_entry([1.0, 2, np.float64(3.0), np.int64(4)]) is None
    assert bool_entry([[1.0, 2.0], (3.0, [4.0, np.True_])]) == "bool True"
    assert bool_entry([np.zeros(2), np.array([False, True])]) == "array of dtype bool"
    a = np.array([0.5, 1.0])
    assert check_array(a, "a") is a  # a float64 array passes as it is
    with pytest.raises(ValueError, match=r"^Expected q to be a numeric array, got list with "
                                         r"entry bool True$"):
        check_array([0.5, True], "q")
