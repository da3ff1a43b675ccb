"""Input that numpy would read as a number although it is none is refused at the boundary.

``np.asarray(x, dtype=np.float64)`` reads True as 1.0, ``"1.5"`` as 1.5 and None as NaN, so
``trans_x(True)`` was a 1 m translation, ``rot_x("1.5")`` a rotation by 1.5 rad and
``wrap_angle(None)`` returned NaN. The checks in ``robotik._validation`` (``check_array``,
``check_scalar``, ``rng_from``) and the rotations' fast path ``as_float_array`` now refuse
them with a ValueError naming the argument, the expectation and what was passed; numbers of
every numeric dtype (ints, float32, object arrays of numbers, big ints) are still read. Also
``all_finite`` on more than 32 entries no longer emits numpy's RuntimeWarnings.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from fractions import Fraction
from typing import Any

import numpy as np
import pytest

from robotik import models
from robotik._validation import all_finite, check_array, check_scalar, rng_from
from robotik.estimation import kf_predict
from robotik.mobile import PRM, RRT, OccupancyGrid, bug2, distance_transform
from robotik.rotations import matrix_from_euler, rot_x
from robotik.trajectories import quintic
from robotik.transforms import trans_x
from robotik.vehicles import range_bearing, wrap_angle

_NOT_NUMERIC = "to be a numeric array, got"
_GRID = OccupancyGrid(np.zeros((5, 5), dtype=bool))
_ROBOT = models.irb1100()


def _euler(angles: Any) -> Any:
    return matrix_from_euler(angles, "ZYZ", extrinsic=False)


def _kf_x(x: Any) -> Any:
    return kf_predict(x, np.eye(2), np.eye(2), np.eye(2))


def _kf_u(u: Any) -> Any:
    return kf_predict([0.0, 0.0], np.eye(2), np.eye(2), np.eye(2), B=np.eye(2), u=u)


# (function of one argument, its name in the message, a good value with the right shape)
_TARGETS: list[tuple[str, Callable[[Any], Any], str, Any]] = [
    ("transforms.trans_x", trans_x, "d", 1.5),
    ("rotations.rot_x", rot_x, "theta", 1.5),
    ("rotations.matrix_from_euler", _euler, "angles", [0.1, 0.2, 0.3]),
    ("robot.forward_kinematics", _ROBOT.forward_kinematics, "q", [0.0] * 6),
    ("trajectories.quintic q1", lambda q1: quintic(0.0, q1, 2.0), "q1", 1.0),
    ("estimation.kf_predict x", _kf_x, "x", [0.0, 1.0]),
    ("estimation.kf_predict u", _kf_u, "u", [0.0, 1.0]),
    ("vehicles.wrap_angle", wrap_angle, "angle", 3.0),
    ("vehicles.range_bearing", lambda s: range_bearing(s, [3.0, 4.0]), "state",
     [0.0, 0.0, 0.5]),
    ("mobile.bug2 start", lambda s: bug2(_GRID, s, (4, 4)), "start", (0, 0)),
    ("mobile.distance_transform goal", lambda g: distance_transform(_GRID, g), "goal",
     (1, 1)),
    ("mobile.OccupancyGrid origin",
     lambda o: OccupancyGrid(np.zeros((2, 2), dtype=bool), origin=o), "origin", (0.0, 0.0)),
]
_IDS = [t[0] for t in _TARGETS]


def _like(good: Any, fill: Any) -> Any:
    """``fill`` in the shape of ``good`` (a scalar stays a scalar)."""
    return fill if np.ndim(good) == 0 else [fill] * len(good)


@pytest.mark.parametrize(("label", "fn", "name", "good"), _TARGETS, ids=_IDS)
def test_good_value_still_works(label: str, fn: Callable[[Any], Any], name: str,
                                good: Any) -> None:
    fn(good)  # the sample itself is valid: the refusals below are about the type only
    fn(np.asarray(good))  # and so is it as an int or float ndarray


@pytest.mark.parametrize(("label", "fn", "name", "good"), _TARGETS, ids=_IDS)
def test_python_bool_refused(label: str, fn: Callable[[Any], Any], name: str,
                             good: Any) -> None:
    # trans_x(True) was a translation by 1 m, rot_x(True) a rotation by 1 rad
    if np.ndim(good) == 0:
        with pytest.raises(ValueError, match=rf"Expected {name} {_NOT_NUMERIC} bool True"):
            fn(True)
    with pytest.raises(ValueError, match=rf"Expected {name} {_NOT_NUMERIC} "):
        fn(_like(good, True))


@pytest.mark.parametrize(("label", "fn", "name", "good"), _TARGETS, ids=_IDS)
def test_bool_array_refused(label: str, fn: Callable[[Any], Any], name: str,
                            good: Any) -> None:
    value = np.ones(np.shape(good), dtype=bool)
    with pytest.raises(ValueError, match=rf"Expected {name} {_NOT_NUMERIC} array of dtype bool"):
        fn(value)
    if np.ndim(good):  # a list of bools: numpy infers dtype bool
        with pytest.raises(ValueError, match=rf"Expected {name} {_NOT_NUMERIC} "
                                             r"(list|tuple) with bool entries"):
            fn(type(good)(value.tolist()))


@pytest.mark.parametrize(("label", "fn", "name", "good"), _TARGETS, ids=_IDS)
def test_numeric_string_refused(label: str, fn: Callable[[Any], Any], name: str,
                                good: Any) -> None:
    # trans_x("1.5") was 1.5 m, wrap_angle("3") was 3.0
    if np.ndim(good) == 0:
        with pytest.raises(ValueError, match=rf"Expected {name} {_NOT_NUMERIC} str '1'"):
            fn("1")
        with pytest.raises(ValueError, match=rf"Expected {name} {_NOT_NUMERIC} bytes b'1'"):
            fn(b"1")
    strings = _like(good, "1")
    with pytest.raises(ValueError, match=rf"Expected {name} {_NOT_NUMERIC} "):
        fn(strings)
    with pytest.raises(ValueError, match=rf"Expected {name} {_NOT_NUMERIC} array of dtype <U1"):
        fn(np.asarray(strings))


@pytest.mark.parametrize(("label", "fn", "name", "good"), _TARGETS, ids=_IDS)
def test_none_refused(label: str, fn: Callable[[Any], Any], name: str, good: Any) -> None:
    # numpy read None as NaN: "got NaN" (or, for wrap_angle, a NaN result)
    if np.ndim(good) == 0:
        with pytest.raises(ValueError, match=rf"Expected {name} {_NOT_NUMERIC} None$"):
            fn(None)
    else:
        with pytest.raises(ValueError, match=rf"Expected {name} {_NOT_NUMERIC} "
                                             r"(list|tuple) with entry None"):
            fn(type(good)([*list(good)[:-1], None]))


@pytest.mark.parametrize(("label", "fn", "name", "good"), _TARGETS, ids=_IDS)
def test_object_array_with_non_numbers_refused(label: str, fn: Callable[[Any], Any],
                                               name: str, good: Any) -> None:
    for bad, shown in ((None, "None"), ("2", "str '2'"), (True, "bool True")):
        values = np.empty(np.shape(good), dtype=object)
        values[...] = 0.5
        values[(0,) * values.ndim] = bad
        with pytest.raises(ValueError, match=rf"Expected {name} {_NOT_NUMERIC} "):
            fn(values)
        if values.ndim:
            with pytest.raises(ValueError, match=rf"array of dtype object with entry {shown}"):
                fn(values)


def test_messages_of_check_array() -> None:
    cases = [
        (True, "bool True"), (np.True_, "bool True"), ("1.5", "str '1.5'"), (None, "None"),
        (np.array([True, False]), "array of dtype bool"),
        (np.array(["1", "2"]), "array of dtype <U1"),
        ([True, False], r"list with bool entries \(dtype bool\)"),
        (["1", "2"], r"list with string entries \(dtype <U1\)"),
        ([1.0, "2"], r"list with string entries \(dtype <U32\)"),
        ([[1.0, None]], "list with entry None"),
        (np.array([1.0, "a"], dtype=object), "array of dtype object with entry str 'a'"),
        (np.array(["2000-01-01"], dtype="datetime64[D]"), r"array of dtype datetime64\[D\]"),
    ]
    for value, shown in cases:
        with pytest.raises(ValueError, match=rf"^Expected v_max to be a numeric array, got "
                                             rf"{shown}$"):
            check_array(value, "v_max")
    with pytest.raises(ValueError, match="Expected v to be a real numeric array, got dtype "
                                         "complex128"):
        check_array([1.0, 1j], "v")
    with pytest.raises(ValueError, match="Expected v to be a numeric array, got list"):
        check_array([[1.0, 2.0], [3.0]], "v")  # ragged
    with pytest.raises(ValueError, match=r"Expected v to be a numeric array, got object$"):
        check_array(object(), "v")
    with pytest.raises(ValueError, match=r"Expected v to be a numeric array, got array of dtype "
                                         r"object$"):
        check_array(np.array([object()]), "v")


def test_numbers_of_every_kind_still_read() -> None:
    expected = np.array([1.0, 2.0, 3.0])
    for value in ([1, 2, 3], (1.0, 2.0, 3.0), np.array([1, 2, 3], dtype=np.uint8),
                  np.array([1, 2, 3], dtype=np.float32), np.array([1.0, 2.0, 3.0], dtype=">f8"),
                  np.array([1, 2, 3], dtype=object), [Fraction(1), Fraction(2), 3.0],
                  [np.float32(1), np.int64(2), 3]):
        out = check_array(value, "v", (3,))
        assert out.dtype == np.float64
        np.testing.assert_array_equal(out, expected)
    f = np.array([0.1, 0.2])
    assert check_array(f, "v") is f  # the float64 ndarray is still returned as it is
    assert check_array([2**70], "v")[0] == 2.0**70  # numpy's object dtype for a big int
    assert check_array(7, "v").shape == ()
    np.testing.assert_array_equal(_euler([0, 0, 0]), np.eye(3))  # an int list (fast path)
    np.testing.assert_allclose(_euler(np.array([0.1, 0.2, 0.3], dtype=object)),
                               _euler([0.1, 0.2, 0.3]), rtol=0, atol=0)
    np.testing.assert_allclose(rot_x([0, 1]), rot_x([0.0, 1.0]), rtol=0, atol=0)
    assert wrap_angle(np.nan) != wrap_angle(np.nan)  # NaN for a missing angle still passes


def test_none_was_reported_as_nan() -> None:
    # was "Expected d with finite entries, got NaN"
    with pytest.raises(ValueError, match="Expected d to be a numeric array, got None"):
        trans_x(None)
    # wrap_angle(None) returned NaN without a word
    with pytest.raises(ValueError, match="Expected angle to be a numeric array, got None"):
        wrap_angle(None)


def test_check_scalar_refuses_zero_dim_bool_and_text_arrays() -> None:
    # np.array(True) and np.array("2") passed as 1.0 and 2.0
    with pytest.raises(ValueError, match="Expected mass to be a number, got array of dtype bool"):
        check_scalar(np.array(True), "mass")
    with pytest.raises(ValueError, match="Expected mass to be a number, got array of dtype <U1"):
        check_scalar(np.array("2"), "mass")
    with pytest.raises(ValueError, match="Expected mass to be a number, got array of dtype "
                                         "object"):
        check_scalar(np.array(None, dtype=object), "mass")  # was a TypeError from float()
    with pytest.raises(ValueError, match="Expected duration to be a number, got array of dtype "
                                         "bool"):
        quintic(0.0, 1.0, np.array(True))
    with pytest.raises(ValueError, match="Expected step to be a number, got array of dtype bool"):
        RRT(_GRID, None, step=np.array(True), max_iterations=10, goal_tolerance=0.5)
    with pytest.raises(ValueError, match="Expected connection_radius to be a number, got array "
                                         "of dtype <U1"):
        PRM(_GRID, 10, connection_radius=np.array("2"))
    assert check_scalar(np.array(2), "mass") == 2.0
    assert check_scalar(np.float32(0.5), "mass") == 0.5
    assert check_scalar(Fraction(1, 4), "mass") == 0.25
    assert check_scalar(np.array(2.5, dtype=object), "mass") == 2.5


def test_mobile_planner_scalars_refuse_bools_and_text() -> None:
    for bad in (True, "1", None):
        with pytest.raises(ValueError, match="Expected step to be a number"):
            RRT(_GRID, None, step=bad, max_iterations=10, goal_tolerance=0.5)
        with pytest.raises(ValueError, match="Expected goal_tolerance to be a number"):
            RRT(_GRID, None, step=0.5, max_iterations=10, goal_tolerance=bad)
    with pytest.raises(ValueError, match="Expected connection_radius to be a number"):
        PRM(_GRID, 10, connection_radius=True)


def test_rng_refuses_bool_seed() -> None:
    # rng=True seeded a generator with 1 without a word
    with pytest.raises(ValueError, match="Expected rng to be a numpy Generator, an int seed or "
                                         "None, got bool True"):
        rng_from(True)
    with pytest.raises(ValueError, match=r"Expected rng to be .* got bool True"):
        PRM(_GRID, 10, rng=True)
    with pytest.raises(ValueError, match="got str '3'"):  # was numpy's TypeError
        rng_from("3")
    assert rng_from(3).integers(100) == np.random.default_rng(3).integers(100)


def test_all_finite_large_arrays_without_runtime_warnings() -> None:
    # over 32 entries all_finite took numpy's x.sum(): "overflow encountered in reduce" for
    # large finite entries, "invalid value encountered in reduce" for +inf beside -inf
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for n in (40, 64, 66, 100, 1000):  # (both sides of the Python-sum size)
            huge = np.full(n, 1e308)
            both = np.array([np.inf, -np.inf] * (n // 2))
            assert all_finite(huge) is True
            assert all_finite(-huge.reshape(-1, 1)) is True
            assert all_finite(both) is False
            assert all_finite(np.append(np.zeros(n), np.nan)) is False
            assert all_finite(np.append(np.zeros(n), -np.inf)) is False
            assert all_finite(np.zeros(n)) is True
            # through the public functions that test finiteness on the way in
            np.testing.assert_allclose(check_array(huge.reshape(-1, 2), "p", (2,)), 1e308)
            assert rot_x(huge).shape == (n, 3, 3)  # (rotations' own fast path)
            assert wrap_angle(huge).shape == (n,)
            with pytest.raises(ValueError, match="Expected theta with finite entries, got inf"):
                rot_x(both)
            with pytest.raises(ValueError, match="Expected p with finite entries, got inf"):
                check_array(both, "p")
        assert all_finite(np.full(3, 1e308)) is True
        assert _euler(np.full((40, 3), 1e308)).shape == (40, 3, 3)


def test_none_with_a_due_shape_names_the_shape() -> None:
    # a controller that forgot its return: the shape message, with "got None" (was shape ())
    with pytest.raises(ValueError, match=r"^Expected torque\(t, q, qd\) with shape \(1,\), "
                                         r"got None$"):
        check_array(None, "torque(t, q, qd)", (1,), batch=False)
    with pytest.raises(ValueError, match=r"^Expected q \(joint values\) with shape \(\.\.\., 6\), "
                                         r"got None$"):
        _ROBOT.forward_kinematics(None)


def test_huge_python_ints_are_value_errors() -> None:
    # numpy's OverflowError escaped both checks
    with pytest.raises(ValueError, match="Expected mass to be finite, got inf"):
        check_scalar(10**400, "mass")
    with pytest.raises(ValueError, match="Expected d to be a numeric array, got int"):
        check_array(10**400, "d")
    assert check_scalar(-(2**1023), "mass") == -(2.0**1023)


def test_single_item_path_refuses_bool_and_text_arrays_inside_lists() -> None:
    # the fast single-item path (robotik._columns.single) read np.array(True) inside a list
    # as 1.0; it now leaves it to the full check, which names it
    from robotik.models import irb1100

    robot = irb1100()
    for bad in (np.array(True), np.array("0.5")):
        with pytest.raises(ValueError, match="Expected q to be a numeric array"):
            robot.forward_kinematics([bad, 0.0, 0.0, 0.0, 0.0, 0.0])
    # a 0-d float array stays a number: the same pose as the float
    np.testing.assert_array_equal(robot.forward_kinematics([np.array(0.5), 0, 0, 0, 0, 0]),
                                  robot.forward_kinematics([0.5, 0, 0, 0, 0, 0]))


def test_a_masked_array_is_refused_not_read_through_its_mask() -> None:
    # np.asarray reads the values under the mask: apply_transform used the masked 2.0
    import robotik.rotations as rot
    import robotik.transforms as tf
    from robotik.estimation import KalmanFilter
    from robotik.models import irb1100
    from robotik.vehicles import wrap_angle

    masked = np.ma.array([1.0, 2.0, 3.0], mask=[False, True, False])
    kf = KalmanFilter(np.eye(3), np.eye(3), np.eye(3), np.eye(3), np.zeros(3), np.eye(3))
    R = np.ma.array(rot.rot_z(0.3), mask=np.eye(3, dtype=bool))
    q = np.ma.array(np.zeros(6), mask=[0, 0, 1, 0, 0, 0])
    for call, name in ((lambda: tf.apply_transform(np.eye(4), masked), "points"),
                       (lambda: wrap_angle(masked), "angle"),
                       (lambda: kf.correct(masked), "z"),
                       (lambda: rot.quaternion_from_matrix(R), "R"),
                       (lambda: irb1100().forward_kinematics(q), "q")):
        with pytest.raises(ValueError, match=rf"Expected {name} to be a numeric array, got a "
                                             rf"masked array.*{name}\.filled\(np\.nan\)"):
            call()
    assert kf.history == []
    # without a masked entry it is just its data
    np.testing.assert_array_equal(tf.apply_transform(np.eye(4), np.ma.array([1.0, 2.0, 3.0])),
                                  [1.0, 2.0, 3.0])
