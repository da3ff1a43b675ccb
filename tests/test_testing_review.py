"""robotik.testing review: false passes, false fails and wrong diagnoses at the edges.

scipy.spatial.transform.Rotation is the independent reference for the constructed mistakes
(scalar-last quaternions, lower-case = extrinsic Euler sequences).
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import robotik.rotations as rot
import robotik.testing as rt
import robotik.transforms as tf
from robotik.mobile import OccupancyGrid
from robotik.models import irb1100


def message(call: object, *args: object, **kwargs: object) -> str:
    with pytest.raises(AssertionError) as info:
        call(*args, **kwargs)  # type: ignore[operator]
    return str(info.value)


# --- wrong diagnoses: a mistake that gives the right answer is no sign of that mistake ---

HALF_TURN = rot.matrix_from_axis_angle(np.array([1.0, 2.0, 3.0]) / np.sqrt(14.0), np.pi)


@pytest.mark.parametrize("R", [np.eye(3), rot.rot_x(np.pi), HALF_TURN],
                         ids=["identity", "half turn about x", "half turn about (1, 2, 3)"])
def test_a_near_miss_at_a_symmetric_rotation_is_not_called_a_transpose(R: np.ndarray) -> None:
    # R == R.T here: the answer, 1e-7 rad off, was "likely the transpose"
    text = message(rt.assert_rotation_close, R @ rot.rot_x(1e-7), R)
    assert "differ by 5.73e-06 deg" in text
    assert "likely mistake" not in text
    T = tf.transform_from(R, [0.0, 0.0, 0.0])
    assert "likely mistake" not in message(rt.assert_transform_close,
                                           tf.transform_from(R @ rot.rot_x(1e-7), [0, 0, 0]), T)


def test_a_real_transpose_is_still_named() -> None:
    R = Rotation.from_rotvec([0.3, -0.2, 0.5]).as_matrix()
    assert "likely mistake: R is the transpose" in message(rt.assert_rotation_close, R.T, R)


def test_near_misses_at_zero_are_not_called_degrees() -> None:
    # rad2deg(0) = 0: the degrees candidate is the expected answer itself
    text = message(rt.assert_euler_equivalent, [1e-7, 0.0, 0.0], [0.0, 0.0, 0.0], "ZYZ",
                   extrinsic=False)
    assert "likely mistake" not in text
    text = message(rt.assert_joint_angles_close, [1e-7, 0.0], [0.0, 0.0])
    assert "likely mistake" not in text
    # a palindromic ZYX triple at a half turn: reversed order is the same triple
    angles = np.array([np.pi / 2, 0.0, np.pi / 2])
    text = message(rt.assert_euler_equivalent, np.add(angles, [1e-7, 0, 0]), angles, "ZYX",
                   extrinsic=False)
    assert "likely mistake" not in text
    # degrees for radians is still named where it makes a difference
    assert "in degrees" in message(rt.assert_joint_angles_close, [10.0, 20.0],
                                   np.deg2rad([10.0, 20.0]))


def test_a_near_miss_at_the_all_equal_quaternion_is_not_called_scalar_last() -> None:
    q = np.array([0.5, 0.5, 0.5, 0.5])          # np.roll(q, -1) == q
    q_near = rot.quaternion_from_matrix(rot.matrix_from_quaternion(q) @ rot.rot_x(2e-8))
    assert "likely mistake" not in message(rt.assert_quaternion_close, q_near, q)


def test_the_float32_hint_only_for_errors_of_float32_size() -> None:
    # a float32 answer off by 0.5 rad was blamed on float32 precision
    text = message(rt.assert_joint_angles_close, np.float32([1.0, 2.0]), [1.0, 2.5])
    assert "float32" not in text
    assert "float32" not in message(rt.assert_array_close, np.float32([1.0, 2.0]),
                                    [1.0, 2.5])
    R = rot.rot_z(0.3)
    assert "float32" not in message(rt.assert_rotation_close,
                                    rot.rot_z(0.5).astype(np.float32), R)
    # a float32 answer that is right to float32 precision still gets the hint
    assert "float32" in message(rt.assert_rotation_close, R.astype(np.float32), R,
                                atol=1e-12)


@pytest.mark.parametrize("seed", range(5))
@pytest.mark.parametrize("seq", ["ZYZ", "ZYX", "XYZ", "ZXZ"])
@pytest.mark.parametrize("extrinsic", [False, True])
def test_constructed_mistakes_are_named_against_scipy(seed: int, seq: str,
                                                      extrinsic: bool) -> None:
    r = Rotation.random(random_state=seed)
    R = r.as_matrix()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        angles = rot.euler_from_matrix(R, seq, extrinsic=extrinsic)
        right = r.as_euler(seq.lower() if extrinsic else seq.upper())
        other_mode = r.as_euler(seq.upper() if extrinsic else seq.lower())
    rt.assert_euler_equivalent(right, angles, seq, extrinsic=extrinsic)
    text = message(rt.assert_euler_equivalent, other_mode, angles, seq, extrinsic=extrinsic)
    assert "extrinsic = fixed axes" in text or "reversed order" in text
    assert "in degrees" in message(rt.assert_euler_equivalent, np.rad2deg(angles), angles,
                                   seq, extrinsic=extrinsic)
    q = r.as_quat(scalar_first=True)
    rt.assert_quaternion_close(-q, q)
    assert "scalar-last" in message(rt.assert_quaternion_close, r.as_quat(), q)


# --- false passes ---

@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_array_close_refuses_a_nan_or_inf_reference(bad: float) -> None:
    # NaN > bound and inf > inf are False: [5, 1] passed against [nan, 1]
    with pytest.raises(ValueError, match=r"x_expected with finite entries.*(nan|inf)"):
        rt.assert_array_close([5.0, 1.0], [bad, 1.0])


def test_quaternion_against_a_zero_reference_is_an_error() -> None:
    # normalising [0, 0, 0, 0] gave NaN angles, and every q passed
    with pytest.raises(ValueError, match=r"q_expected with a nonzero norm"):
        rt.assert_quaternion_close([1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0])


@pytest.mark.parametrize("call", [
    lambda tol: rt.assert_rotation_close(rot.rot_x(1.0), np.eye(3), atol=tol),
    lambda tol: rt.assert_joint_angles_close([1.0], [0.0], atol=tol),
    lambda tol: rt.assert_quaternion_close([0.0, 1.0, 0.0, 0.0], [1.0, 0, 0, 0], atol=tol),
    lambda tol: rt.assert_euler_equivalent([1.0, 0, 0], [0.0, 0, 0], "ZYZ", extrinsic=False,
                                           atol=tol),
    lambda tol: rt.assert_array_close([1.0], [0.0], atol=tol),
    lambda tol: rt.assert_transform_close(tf.trans_x(1.0), np.eye(4), atol_position=tol),
    lambda tol: rt.assert_ik_solutions_equal([[1.0]], [[0.0]], atol=tol),
])
@pytest.mark.parametrize("tol", [float("nan"), -1e-9])
def test_a_nan_or_negative_tolerance_is_an_error(call: object, tol: float) -> None:
    # with atol = nan every comparison is False: a 1 rad error passed
    with pytest.raises(ValueError, match=r">= 0 \(a tolerance\)"):
        call(tol)  # type: ignore[operator]


def test_a_single_answer_for_a_batch_of_expected_items_fails() -> None:
    R = np.tile(rot.rot_z(0.2), (3, 1, 1))
    with pytest.raises(AssertionError, match=r"R should have shape \(3, 3, 3\) .*got shape"
                                             r" \(3, 3\)"):
        rt.assert_rotation_close(rot.rot_z(0.2), R)
    with pytest.raises(AssertionError, match=r"q should have shape \(2, 2\)"):
        rt.assert_joint_angles_close([0.1, 0.2], [[0.1, 0.2], [0.1, 0.2]])
    # a batch of answers against one expected item is fine
    rt.assert_rotation_close(R, rot.rot_z(0.2))
    rt.assert_joint_angles_close([[0.1, 0.2], [0.1, 0.2]], [0.1, 0.2])


def test_mismatched_batches_fail_as_assertions_not_numpy_errors() -> None:
    with pytest.raises(AssertionError, match=r"R has shape \(2, 3, 3\), which does not match "
                                             r"the expected shape \(3, 3, 3\)"):
        rt.assert_rotation_close(np.tile(np.eye(3), (2, 1, 1)), np.tile(np.eye(3), (3, 1, 1)))
    with pytest.raises(AssertionError, match="does not match"):
        rt.assert_quaternion_close(np.tile([1.0, 0, 0, 0], (2, 1)),
                                   np.tile([1.0, 0, 0, 0], (3, 1)))


@pytest.mark.parametrize("call", [
    lambda: rt.assert_rotation_close(np.zeros((0, 3, 3)), np.eye(3)),
    lambda: rt.assert_transform_close(np.zeros((0, 4, 4)), np.eye(4)),
    lambda: rt.assert_quaternion_close(np.zeros((0, 4)), [1.0, 0, 0, 0]),
    lambda: rt.assert_euler_equivalent(np.zeros((0, 3)), [0.1, 0.2, 0.3], "ZYZ",
                                       extrinsic=False),
    lambda: rt.assert_joint_angles_close(np.zeros((0, 3)), [0.0, 0.0, 0.0]),
])
def test_an_empty_answer_fails_as_an_assertion(call: object) -> None:
    # it crashed with numpy's "zero-size array to reduction operation maximum"
    with pytest.raises(AssertionError, match="is empty"):
        call()  # type: ignore[operator]


def test_a_complex_answer_fails_instead_of_losing_its_imaginary_part() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")   # no ComplexWarning either
        with pytest.raises(AssertionError, match=r"x has complex values \(largest "
                                                 r"\|imaginary part\| 5\)"):
            rt.assert_array_close(np.array([1.0 + 5j, 2.0]), [1.0, 2.0])
        with pytest.raises(AssertionError, match="q has complex values"):
            rt.assert_joint_angles_close(np.array([1.0 + 5j, 2.0]), [1.0, 2.0])
        rt.assert_array_close(np.array([1.0 + 0j, 2.0]), [1.0, 2.0])


def test_ik_solutions_of_a_batch_of_poses_are_not_pooled() -> None:
    # q[valid] pooled both poses' solutions: the answers for swapped poses passed
    robot = irb1100("0.58")
    q = np.deg2rad([[20, 10, -30, 40, 50, 60], [-20, 30, 10, -40, 60, 10]])
    T = robot.forward_kinematics(q)
    with pytest.raises(AssertionError, match=r"solutions of one pose .*\(2, 8, 6\)"):
        rt.assert_ik_solutions_equal(robot.inverse_kinematics(T[::-1]),
                                     robot.inverse_kinematics(T))
    rt.assert_ik_solutions_equal(robot.inverse_kinematics(T[0]),
                                 robot.inverse_kinematics(T[0]))


def test_path_refuses_a_nan_start() -> None:
    grid = OccupancyGrid.from_ascii("\n".join(["....", ".##.", "...."]))
    with pytest.raises(ValueError, match=r"start as a finite \(row, col\) cell"):
        rt.assert_path_valid(grid, [[0, 0], [0, 3]], (np.nan, np.nan), (0, 3))
    with pytest.raises(ValueError, match="goal as a finite"):
        rt.assert_path_valid(grid, [[0, 0], [0, 3]], (0, 0), (0, 3, 0))


# --- false fails ---

def test_a_quaternion_within_the_unit_norm_check_is_measured_after_normalising() -> None:
    # |q| = 1 + 5e-7 passes the unit check but was "a rotation of 5.73e-05 deg" off
    q = Rotation.from_euler("xyz", [0.3, 0.2, 0.1]).as_quat(scalar_first=True)
    rt.assert_quaternion_close(q * (1.0 + 5e-7), q)
    rt.assert_quaternion_close(-q * (1.0 - 5e-7), q)


def test_a_coarse_tolerance_accepts_a_rounded_rotation_and_quaternion() -> None:
    # rounded to 4 digits: |R^T R - I| = 9e-5 was "not a rotation matrix" at atol = 1e-3
    r = Rotation.from_euler("xyz", [0.3, 0.2, 0.1])
    R, q = r.as_matrix(), r.as_quat(scalar_first=True)
    rt.assert_rotation_close(np.round(R, 4), R, atol=1e-3)
    rt.assert_quaternion_close(np.round(q, 4), q, atol=1e-3)
    T_rounded = tf.transform_from(R, [0.1, 0.0, 0.0])
    T_rounded[:3, :3] = np.round(R, 4)
    rt.assert_transform_close(T_rounded, tf.transform_from(R, [0.1, 0, 0]), atol_angle=1e-3)
    # the default tolerance still refuses it
    with pytest.raises(AssertionError, match="not a rotation matrix"):
        rt.assert_rotation_close(np.round(R, 4), R)


@pytest.mark.parametrize("none", [[], np.zeros((0, 2)), [[np.nan, np.nan]]])
def test_no_ik_solutions_equals_no_ik_solutions(none: object) -> None:
    # [] became one solution with zero joints: "0 solutions given, 1 expected"
    rt.assert_ik_solutions_equal(np.zeros((0, 2)), none)
    rt.assert_ik_solutions_equal(none, np.zeros((0, 2)))
    rt.assert_ik_solutions_equal([], none)
    with pytest.raises(AssertionError, match=r"1 solutions given, 0 expected"):
        rt.assert_ik_solutions_equal([[0.1, 0.2]], none)


def test_unreachable_pose_against_an_empty_list() -> None:
    robot = irb1100("0.58")
    far = tf.trans_x(5.0)
    sols = robot.inverse_kinematics(far)
    assert not np.any(np.asarray(sols.valid))
    rt.assert_ik_solutions_equal(sols, [])
    rt.assert_ik_solutions_equal([], sols)


# --- messages name the argument, the expected and the actual value ---

def test_joint_message_gives_both_values_and_names_a_column_vector() -> None:
    text = message(rt.assert_joint_angles_close, [0.0, 0.1], [0.0, 0.2])
    assert "joint 2 differs by 5.73 deg" in text
    assert "q[1] is 5.72958 deg, expected 11.4592 deg" in text
    text = message(rt.assert_joint_angles_close, [[0.0, 0.2], [0.0, 0.3]], [0.0, 0.2],
                   prismatic=[False, True])
    assert "joint 2 differs by 100 mm at batch index (1,)" in text
    assert "q[1, 1] is 300 mm, expected 200 mm" in text
    text = message(rt.assert_joint_angles_close, [[0.1], [0.2]], [0.1, 0.2])
    assert "column vector of shape (2, 1)" in text


def test_prismatic_flags_must_match_the_joints() -> None:
    # prismatic=[True] for two joints crashed with an IndexError (or broadcast silently)
    with pytest.raises(ValueError, match=r"prismatic with shape \(2,\).*got shape \(1,\)"):
        rt.assert_joint_angles_close([0.0, 2 * np.pi], [0.0, 0.0], prismatic=[True])


def test_position_and_quaternion_messages_give_both_values() -> None:
    text = message(rt.assert_transform_close, tf.trans_x(0.1), tf.trans_x(0.102))
    assert "p = [100.0, 0.0, 0.0] mm, expected [102.0, 0.0, 0.0] mm" in text
    text = message(rt.assert_quaternion_close, [1.0, 0, 0, 0], [0.0, 0, 0, 1.0])
    assert "q = [1.0, 0.0, 0.0, 0.0], expected [0.0, 0.0, 0.0, 1.0]" in text
