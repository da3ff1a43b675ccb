"""robotik.testing: each helper passes a right answer and fails a wrong one helpfully."""

from __future__ import annotations

import numpy as np
import pytest

import robotik.rotations as rot
import robotik.testing as rt
import robotik.transforms as tf
from robotik.mobile import OccupancyGrid
from robotik.models import irb1100


def test_all_names_resolve() -> None:
    assert len(set(rt.__all__)) == len(rt.__all__)
    assert rt.__all__ == sorted(rt.__all__)
    for name in rt.__all__:
        assert callable(getattr(rt, name))


class TestRotation:
    def test_passes_for_the_same_rotation_in_a_batch(self, rng: np.random.Generator) -> None:
        R = rot.matrix_from_euler(rng.uniform(-3, 3, (5, 3)), "xyz", extrinsic=True)
        rt.assert_rotation_close(R, R @ rot.rot_x(1e-11))

    def test_reports_the_angle_in_degrees_and_the_batch_index(self) -> None:
        R = rot.rot_z(np.array([0.0, 0.0, 0.1]))
        with pytest.raises(AssertionError, match=r"differ by 5\.73 deg .* at batch index \(2,\)"):
            rt.assert_rotation_close(R, np.eye(3))

    def test_rejects_a_matrix_that_is_not_a_rotation(self) -> None:
        with pytest.raises(AssertionError, match="not a rotation matrix"):
            rt.assert_rotation_close(2 * np.eye(3), np.eye(3))
        with pytest.raises(AssertionError, match="reflection"):
            rt.assert_rotation_close(np.diag([1.0, 1.0, -1.0]), np.eye(3))

    def test_rejects_wrong_shapes_and_nan(self) -> None:
        with pytest.raises(AssertionError, match=r"shape \(\.\.\., 3, 3\), got shape \(3,\)"):
            rt.assert_rotation_close(np.ones(3), np.eye(3))
        with pytest.raises(AssertionError, match="NaN"):
            rt.assert_rotation_close(np.full((3, 3), np.nan), np.eye(3))

    def test_the_angle_is_accurate_near_zero_and_pi(self) -> None:
        # 1e-9 rad is not lost to arccos round-off
        with pytest.raises(AssertionError, match=r"differ by 5\.73e-08 deg"):
            rt.assert_rotation_close(rot.rot_x(1e-9), np.eye(3), atol=1e-10)
        rt.assert_rotation_close(rot.rot_x(np.pi), rot.rot_x(-np.pi), atol=1e-12)


class TestTransform:
    def test_position_error_in_mm(self) -> None:
        with pytest.raises(AssertionError, match="positions differ by 2 mm"):
            rt.assert_transform_close(tf.trans_y(0.002), np.eye(4))

    def test_orientation_error_in_degrees(self) -> None:
        with pytest.raises(AssertionError, match="rotations differ by 90 deg"):
            rt.assert_transform_close(tf.rot_z(np.pi / 2), np.eye(4))

    def test_last_row_is_checked(self) -> None:
        T = np.eye(4)
        T[3, 0] = 1.0
        with pytest.raises(AssertionError, match="last row"):
            rt.assert_transform_close(T, np.eye(4))

    def test_passes_for_a_robot_pose(self) -> None:
        robot = irb1100("0.58")
        q = np.deg2rad([20, 10, -30, 40, 50, 60])
        T = robot.forward_kinematics(q)
        rt.assert_transform_close(T, tf.invert_transform(tf.invert_transform(T)))


class TestQuaternion:
    def test_sign_does_not_matter(self, rng: np.random.Generator) -> None:
        q = rot.quaternion_from_matrix(rot.matrix_from_axis_angle(rng.normal(size=3), 2.0))
        rt.assert_quaternion_close(-q, q)

    def test_reports_the_rotation_angle(self) -> None:
        q = rot.quaternion_from_axis_angle([0, 0, 1], np.deg2rad(10.0))
        with pytest.raises(AssertionError, match="rotation of 10 deg"):
            rt.assert_quaternion_close(q, [1, 0, 0, 0])

    def test_order_hint_for_non_unit_quaternions(self) -> None:
        with pytest.raises(AssertionError, match=r"\(w, x, y, z\)"):
            rt.assert_quaternion_close([1.0, 1.0, 0.0, 0.0], [1, 0, 0, 0])


class TestEuler:
    def test_gimbal_lock_equivalents_pass(self) -> None:
        rt.assert_euler_equivalent([0.3, 0.0, 0.4], [0.7, 0.0, 0.0], "ZYZ", extrinsic=False)

    def test_sheet_range_passes(self) -> None:
        a = np.deg2rad([200.0, 30.0, 300.0])
        rt.assert_euler_equivalent(a, np.deg2rad([-160.0, 30.0, -60.0]), "Z-Y-Z",
                                   extrinsic=False)

    def test_different_rotations_fail_naming_the_convention(self) -> None:
        with pytest.raises(AssertionError, match=r"intrinsic ZYZ angles .* different rotations"):
            rt.assert_euler_equivalent([0.3, 0.2, 0.4], [0.4, 0.2, 0.3], "ZYZ", extrinsic=False)

    def test_intrinsic_is_not_extrinsic(self) -> None:
        a = [0.3, 0.2, 0.4]
        R = rot.matrix_from_euler(a, "xyz", extrinsic=False)
        b = rot.euler_from_matrix(R, "xyz", extrinsic=False)
        rt.assert_euler_equivalent(b, a, "xyz", extrinsic=False)
        with pytest.raises(AssertionError, match="extrinsic"):
            rt.assert_euler_equivalent(a, [0.4, 0.2, 0.3], "xyz", extrinsic=True)


class TestJointAngles:
    def test_modulo_two_pi(self) -> None:
        rt.assert_joint_angles_close([np.pi - 1e-12, 0.0], [-np.pi, 4 * np.pi])

    def test_names_the_joint(self) -> None:
        with pytest.raises(AssertionError, match=r"joint 3 differs by 1 deg"):
            rt.assert_joint_angles_close(np.deg2rad([1, 2, 4]), np.deg2rad([1, 2, 3]))

    def test_prismatic_joints_in_mm_without_wrapping(self) -> None:
        with pytest.raises(AssertionError, match=r"joint 2 differs by 6\.28e\+03 mm"):
            rt.assert_joint_angles_close([0.0, 2 * np.pi], [0.0, 0.0], prismatic=[False, True])

    def test_wrong_number_of_joints(self) -> None:
        with pytest.raises(AssertionError, match="q has 2 joints, expected 3"):
            rt.assert_joint_angles_close([0.0, 0.0], [0.0, 0.0, 0.0])


class TestIKSolutions:
    def test_the_eight_irb1100_solutions_in_any_order(self) -> None:
        robot = irb1100("0.58")
        T = robot.forward_kinematics(np.deg2rad([20, 10, -30, 40, 50, 60]))
        sols = robot.inverse_kinematics(T)
        q = np.asarray(sols.q)[np.asarray(sols.valid)]
        assert len(q) == 8
        rt.assert_ik_solutions_equal(sols, q[::-1] + 2 * np.pi)

    def test_missing_and_extra_solutions_are_listed(self) -> None:
        with pytest.raises(AssertionError, match=r"missing: solution \[0\.00, 90\.00\] deg"):
            rt.assert_ik_solutions_equal([[0.0, 0.0]], [[0.0, 0.0], [0.0, np.pi / 2]])
        with pytest.raises(AssertionError, match=r"not expected: solution \[0\.00, 90\.00\]"):
            rt.assert_ik_solutions_equal([[0.0, 0.0], [0.0, np.pi / 2]], [[0.0, 0.0]])

    def test_nan_rows_are_no_solutions(self) -> None:
        rt.assert_ik_solutions_equal([[0.1, 0.2], [np.nan, np.nan]], [[0.1, 0.2]])


class TestPath:
    GRID = OccupancyGrid.from_ascii("\n".join(["......", ".####.", "......"]))

    def test_valid_path(self) -> None:
        rt.assert_path_valid(self.GRID, [[0, 0], [0, 5], [2, 5]], (0, 0), (2, 5))

    def test_path_through_an_obstacle(self) -> None:
        with pytest.raises(AssertionError, match=r"segment 1 .* crosses an obstacle"):
            rt.assert_path_valid(self.GRID, [[0, 0], [0, 2], [2, 2]], (0, 0), (2, 2))

    def test_wrong_ends_and_one_point_paths(self) -> None:
        with pytest.raises(AssertionError, match="not at goal"):
            rt.assert_path_valid(self.GRID, [[0, 0], [0, 5]], (0, 0), (2, 5))
        with pytest.raises(AssertionError, match="not at start"):
            rt.assert_path_valid(self.GRID, [[0, 1], [0, 5]], (0, 0), (0, 5))
        with pytest.raises(AssertionError, match="at least two"):
            rt.assert_path_valid(self.GRID, [[0, 0]], (0, 0), (0, 0))

    def test_outside_the_map(self) -> None:
        with pytest.raises(AssertionError, match="outside the 3x6 map"):
            rt.assert_path_valid(self.GRID, [[0, 0], [-3, 0], [0, 5]], (0, 0), (0, 5))


class TestEstimateConsistency:
    @staticmethod
    def monte_carlo(q_scale: float, r_scale: float, runs: int = 100,
                    steps: int = 30) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """A constant-velocity track filtered with Q and R scaled by the given factors."""
        from robotik.estimation import kf_correct, kf_predict, white_noise_acceleration

        rng = np.random.default_rng(7)
        A = np.array([[1.0, 1.0], [0.0, 1.0]])
        H = np.array([[1.0, 0.0]])
        Q, R = white_noise_acceleration(1.0, 0.5, 2), np.array([[4.0]])
        x = rng.multivariate_normal(np.zeros(2), np.eye(2), runs)   # drawn from x0, P0
        x_est, P = np.zeros((runs, 2)), np.tile(np.eye(2), (runs, 1, 1))
        xs, xes, Ps = [], [], []
        for _ in range(steps):
            x = x @ A.T + rng.multivariate_normal(np.zeros(2), Q, runs)
            z = x @ H.T + rng.normal(0.0, 2.0, (runs, 1))
            pred = kf_predict(x_est, P, A, q_scale * Q)
            corr = kf_correct(pred.x, pred.P, z, H, r_scale * R)
            x_est, P = corr.x, corr.P
            xs.append(x)
            xes.append(x_est)
            Ps.append(P)
        return np.stack(xs, 1), np.stack(xes, 1), np.stack(Ps, 1)

    def test_a_well_tuned_filter_passes(self) -> None:
        rt.assert_estimate_consistent(*self.monte_carlo(1.0, 1.0))

    def test_mistuned_filters_fail_with_advice(self) -> None:
        with pytest.raises(AssertionError, match=r"overconfident.*increase Q or R"):
            rt.assert_estimate_consistent(*self.monte_carlo(0.01, 0.01))
        with pytest.raises(AssertionError, match=r"too pessimistic.*decrease Q or R"):
            rt.assert_estimate_consistent(*self.monte_carlo(100.0, 100.0))

    def test_shapes_are_checked(self) -> None:
        with pytest.raises(AssertionError, match=r"P should have shape \(5, 2, 2\)"):
            rt.assert_estimate_consistent(np.zeros((5, 2)), np.zeros((5, 2)), np.eye(2))


class TestLikelyMistakes:
    """The helpers name the typical mistake behind a wrong answer."""

    def test_transposed_rotation(self) -> None:
        R = rot.rot_z(0.5) @ rot.rot_x(0.2)
        with pytest.raises(AssertionError, match="likely mistake: R is the transpose"):
            rt.assert_rotation_close(R.T, R)

    def test_custom_mistake(self) -> None:
        with pytest.raises(AssertionError, match="likely mistake: you rotated about x"):
            rt.assert_rotation_close(rot.rot_x(0.3), rot.rot_z(0.3),
                                     mistakes={"you rotated about x": rot.rot_x(0.3)})

    def test_translation_in_the_bottom_row(self) -> None:
        T = tf.transform_from(rot.rot_z(0.3), [0.1, 0.2, 0.3])
        with pytest.raises(AssertionError, match=r"last row.*translation belongs in the last"):
            rt.assert_transform_close(T.T, T)

    def test_degrees_for_radians(self) -> None:
        with pytest.raises(AssertionError, match="likely mistake: the angles are in degrees"):
            rt.assert_joint_angles_close([10.0, 20.0], np.deg2rad([10.0, 20.0]))
        with pytest.raises(AssertionError, match="likely mistake: the angles are in degrees"):
            rt.assert_euler_equivalent([10.0, 20.0, 30.0], np.deg2rad([10.0, 20.0, 30.0]),
                                       "ZYZ", extrinsic=False)

    @pytest.mark.parametrize("extrinsic", [False, True])
    def test_intrinsic_extrinsic_mix_up(self, extrinsic: bool) -> None:
        angles = np.array([0.3, 0.5, 0.7])
        R = rot.matrix_from_euler(angles, "ZYX", extrinsic=extrinsic)
        wrong = rot.euler_from_matrix(R, "ZYX", extrinsic=not extrinsic)
        with pytest.raises(AssertionError, match="extrinsic = fixed axes"):
            rt.assert_euler_equivalent(wrong, angles, "ZYX", extrinsic=extrinsic)

    def test_zyx_instead_of_zyz(self) -> None:
        angles = np.array([0.3, 0.5, 0.7])
        R = rot.matrix_from_euler(angles, "ZYZ", extrinsic=False)
        wrong = rot.euler_from_matrix(R, "ZYX", extrinsic=False)
        with pytest.raises(AssertionError, match="the intrinsic ZYX angles of the rotation, "
                                                 "not ZYZ"):
            rt.assert_euler_equivalent(wrong, angles, "ZYZ", extrinsic=False)

    def test_column_vector_and_homogeneous_point(self) -> None:
        with pytest.raises(AssertionError, match=r"column vector of shape \(3, 1\)"):
            rt.assert_array_close(np.ones((3, 1)), np.ones(3), name="p")
        with pytest.raises(AssertionError, match=r"row vector of shape \(1, 3\)"):
            rt.assert_array_close(np.ones((1, 3)), np.ones(3), name="p")
        with pytest.raises(AssertionError, match="homogeneous vector with the trailing 1"):
            rt.assert_array_close(np.ones(4), np.ones(3), name="p")

    def test_array_values_name_entry_and_unit(self) -> None:
        with pytest.raises(AssertionError, match=r"F\[1\] is 3 N, expected 2 N \(error 1 N\)"):
            rt.assert_array_close([1.0, 3.0], [1.0, 2.0], name="F", unit="N")
        J = np.array([[1.0, 2.0], [3.0, 4.0]])
        with pytest.raises(AssertionError, match="likely mistake: the transpose"):
            rt.assert_array_close(J.T, J, name="J")

    def test_a_stacked_square_matrix_is_no_transpose(self) -> None:
        # a (1, 2, 2) answer for a 2x2 P ended in ".. (2, 2)" = its shape reversed
        with pytest.raises(AssertionError, match=r"got shape \(1, 2, 2\)$"):
            rt.assert_array_close(np.ones((1, 2, 2)), np.ones((2, 2)), name="P")
        with pytest.raises(AssertionError, match="likely mistake: the transpose"):
            rt.assert_array_close(np.ones((2, 3)), np.ones((3, 2)), name="J")

    def test_scalar_last_quaternion(self) -> None:
        q = rot.quaternion_from_axis_angle([1.0, 2.0, 3.0], 0.8)
        with pytest.raises(AssertionError, match=r"scalar-last order \(x, y, z, w\)"):
            rt.assert_quaternion_close(np.roll(q, -1), q)

    def test_ik_labels_name_the_missing_configuration(self) -> None:
        with pytest.raises(AssertionError, match=r"missing: solution .* \(elbow up\)"):
            rt.assert_ik_solutions_equal([[0.1, 0.2]], [[0.1, 0.2], [0.5, -0.2]],
                                         labels=["elbow down", "elbow up"])


class TestHalfTurnHint:
    """Issue 14: at 180 deg the hint explains E0 = 0 and never suggests normalising."""

    def sheet_formula(self, R: np.ndarray) -> np.ndarray:
        e0 = 0.5 * np.sqrt(max(1.0 + np.trace(R), 0.0))
        return np.array([e0, (R[2, 1] - R[1, 2]) / (4 * e0), (R[0, 2] - R[2, 0]) / (4 * e0),
                         (R[1, 0] - R[0, 1]) / (4 * e0)])

    @pytest.mark.parametrize("angle", [np.pi - 1e-7, np.pi])
    def test_near_and_at_half_turn(self, angle: float) -> None:
        axis = np.array([1.0, -2.0, 0.5]) / np.linalg.norm([1.0, -2.0, 0.5])
        R = rot.matrix_from_axis_angle(axis, angle)
        with np.errstate(divide="ignore", invalid="ignore"):
            q = self.sheet_formula(R)
        expected = rot.quaternion_from_axis_angle(axis, angle)
        with pytest.raises(AssertionError, match=r"E0 = cos.*divides by .almost. zero: "
                                                 r"normalising does not help") as info:
            rt.assert_quaternion_close(q, expected)
        assert "normalize it" not in str(info.value)

    def test_plain_non_unit_quaternion_still_suggests_normalising(self) -> None:
        with pytest.raises(AssertionError, match=r"normalize it, and remember the order"):
            rt.assert_quaternion_close([2.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0])


def test_joint_angles_against_a_nan_reference_is_an_error_not_a_pass() -> None:
    # NaN differences compare False against the tolerance: any answer used to pass
    with pytest.raises(ValueError, match=r"q_expected with finite entries.*nan"):
        rt.assert_joint_angles_close([0.1, 0.2], [np.nan, 0.2])
    with pytest.raises(AssertionError, match="q is None"):
        rt.assert_joint_angles_close(None, [0.1, 0.2])
    with pytest.raises(AssertionError, match="q is not a numeric array"):
        rt.assert_joint_angles_close("0.1, 0.2", [0.1, 0.2])


def test_a_float32_answer_that_fails_is_told_so() -> None:
    x = np.array([0.318591234567, -1.25])
    with pytest.raises(AssertionError, match=r"float32 \(about 6 significant digits\)"):
        rt.assert_array_close(x.astype(np.float32), x, name="p", unit="m")
    q = np.array([0.3, -1.1, 2.0])
    with pytest.raises(AssertionError, match="float32"):
        rt.assert_joint_angles_close(q.astype(np.float32), q, atol=1e-9)
    # a right float64 answer passes, and a float32 one within a coarse tolerance too
    rt.assert_array_close(x, x, name="p")
    rt.assert_array_close(x.astype(np.float32), x, name="p", atol=1e-6)
