"""Third review pass of robotik.rotations: a bool among the numbers of a list, and the
``atol`` of the quaternion functions (cross-checked against scipy.spatial.transform)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import robotik.rotations as rot

Q = [0.9, 0.3, -0.3, 0.1]  # not unit: normalized below
Q_UNIT = (np.array(Q) / np.linalg.norm(Q)).tolist()

# (call, argument list with a bool among its numbers): numpy reads [0.1, True, 0.2] as
# [0.1, 1.0, 0.2], so these ran with 1.0 (or 0.0) in place of the bool
BOOL_AMONG_NUMBERS: list[tuple[str, Callable[[], Any]]] = [
    ("angles", lambda: rot.matrix_from_euler([0.1, True, 0.2], "zyx", extrinsic=False)),
    ("angles", lambda: rot.quaternion_from_euler((0.1, 0.2, np.True_), "zyz",
                                                 extrinsic=True)),
    ("angles", lambda: rot.matrix_from_euler([1, True, 0], "zyz", extrinsic=False)),
    ("angles", lambda: rot.euler_rate_matrix([1.0, True, 0.0], "zyz", extrinsic=False)),
    ("rotation_vector", lambda: rot.matrix_from_rotation_vector([0.1, True, 0.2])),
    ("q", lambda: rot.matrix_from_quaternion([0.0, True, 0.0, 0.0])),
    ("q", lambda: rot.canonical_quaternion([1.0, True, 0.0, 0.0])),
    ("p", lambda: rot.quaternion_multiply([1.0, 0.0, 0.0, False], Q_UNIT)),
    ("q1", lambda: rot.quaternion_slerp(Q_UNIT, [False, 1.0, 0.0, 0.0], 0.5)),
    ("t", lambda: rot.quaternion_slerp(Q_UNIT, [0.0, 1.0, 0.0, 0.0], [0.5, True])),
    ("R", lambda: rot.euler_from_matrix([[1.0, 0, 0], [0, True, 0], [0, 0, 1]], "zyx",
                                        extrinsic=False)),
    ("R", lambda: rot.quaternion_from_matrix(((1.0, 0, 0), (0, 1, 0), (0, 0, np.True_)))),
    ("axis", lambda: rot.matrix_from_axis_angle([1.0, 0.0, False], 0.5)),
    ("angle", lambda: rot.matrix_from_axis_angle([1.0, 0.0, 0.0], [0.5, True])),
    ("theta", lambda: rot.rot_z((0.1, True))),
    ("v", lambda: rot.skew([1.0, True, 0.0])),
    ("x1", lambda: rot.matrix_from_axes([True, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0])),
]


@pytest.mark.parametrize(("name", "call"), BOOL_AMONG_NUMBERS)
def test_bool_among_numbers_of_a_list_is_refused(name: str, call: Callable[[], Any]) -> None:
    # the fast list path of as_float_array took numpy's float64 reading as it was, so
    # matrix_from_euler([0.1, True, 0.2], "zyx", ...) returned R(0.1, 1.0, 0.2); an array of
    # bools and check_array (project_to_rotation([[1.0, True], ...])) were refused already
    with pytest.raises(ValueError, match=f"Expected {name} to be a numeric array, got "
                                         r"(list|tuple) with entry bool (True|False)"):
        call()


@given(st.lists(st.floats(-10.0, 10.0), min_size=3, max_size=3))
def test_list_of_plain_numbers_is_read_as_the_array(angles: list[float]) -> None:
    # the bool test leaves plain lists alone: the same result as from the ndarray and scipy
    from_list = rot.matrix_from_euler(angles, "ZYX", extrinsic=False)
    np.testing.assert_array_equal(
        from_list, rot.matrix_from_euler(np.array(angles), "ZYX", extrinsic=False))
    np.testing.assert_allclose(from_list, Rotation.from_euler("ZYX", angles).as_matrix(),
                               rtol=0, atol=1e-15)
    ints = [int(a) for a in angles]
    np.testing.assert_allclose(rot.matrix_from_rotation_vector(ints),
                               Rotation.from_rotvec(ints).as_matrix(), rtol=0, atol=1e-15)


# ------------------------------------------------------------------ atol of quaternions
NOT_UNIT = [1.5, 0.0, 0.0, 0.3]

QUATERNION_CALLS: list[Callable[..., Any]] = [
    lambda q, atol: rot.matrix_from_quaternion(q, atol=atol),
    lambda q, atol: rot.matrix_from_quaternion(np.array([q, q]), atol=atol),
    lambda q, atol: rot.euler_from_quaternion(q, "zyx", extrinsic=False, atol=atol),
    lambda q, atol: rot.axis_angle_from_quaternion(q, atol=atol),
    lambda q, atol: rot.quaternion_rotate(q, [1.0, 0.0, 0.0], atol=atol),
    lambda q, atol: rot.quaternion_slerp(q, Q_UNIT, 0.5, atol=atol),
]


@pytest.mark.parametrize("call", QUATERNION_CALLS)
def test_quaternion_atol_true_is_refused_not_read_as_one(call: Callable[..., Any]) -> None:
    # 2.0 * atol with atol=True is 2: | |q|^2 - 1 | = 1.34 passed, and
    # quaternion_rotate([1.5, 0, 0, 0.3], [1, 0, 0], atol=True) gave [0.82, 0.9, 0] (length
    # 1.22, no rotation); check_rotation_matrix refused atol=True already
    with pytest.raises(ValueError, match=r"Expected atol to be a tolerance >= 0 \(a real "
                                         r"number\), got True"):
        call(NOT_UNIT, True)


@pytest.mark.parametrize("call", QUATERNION_CALLS)
@pytest.mark.parametrize(("atol", "message"), [
    (None, r"\(a real number\), got None"),  # was TypeError: float * NoneType
    ("1e-6", r"\(a real number\), got '1e-6'"),  # was TypeError: sequence * float
    (-1e-9, "got -1e-09"),  # was "not a unit quaternion ... got norm 1", blaming q
    (float("nan"), "got nan"),  # the same
    (np.array([1e-9, 1e-9]), r"\(a real number\), got array"),  # was "truth value ..."
])
def test_quaternion_atol_that_is_no_tolerance_is_named(call: Callable[..., Any], atol: Any,
                                                       message: str) -> None:
    with pytest.raises(ValueError, match="Expected atol to be a tolerance >= 0" + ".*"
                                         + message):
        call(Q_UNIT, atol)


def test_quaternion_atol_as_a_number_still_accepts_and_refuses() -> None:
    # a real tolerance keeps working: 0, an int, np.float32, a 0-d array
    R = Rotation.from_quat(np.roll(Q_UNIT, -1)).as_matrix()  # scipy is (x, y, z, w)
    for atol in (0.0, 0, np.float32(1e-6), np.array(1e-6)):
        np.testing.assert_allclose(rot.matrix_from_quaternion(Q_UNIT, atol=atol), R,
                                   rtol=0, atol=1e-15)
    slightly = np.array(Q_UNIT) * (1.0 + 1e-7)
    np.testing.assert_allclose(rot.quaternion_rotate(slightly, [1.0, 2.0, 3.0], atol=1e-6),
                               R @ [1.0, 2.0, 3.0], rtol=0, atol=1e-6)
    with pytest.raises(ValueError, match=r"got norm 1\.0000001"):
        rot.quaternion_rotate(slightly, [1.0, 2.0, 3.0], atol=1e-8)
