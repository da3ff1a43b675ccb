"""Regression tests of the graders' edge cases: data that left no answer to grade, wrong
answers that passed, and answers that crashed inside numpy instead of failing clearly."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from exercise_helpers import grade, student_with

from robotik.exercises import get_chapter
from robotik.exercises.dynamics.solution import dynamics as dynamics_solution
from robotik.exercises.mobile.solution import mobile as mobile_solution
from robotik.models import irb1100

# seeds whose IRB 1100 joints were outside the joint ranges (25, 37) or whose step crossed
# the shoulder singularity (86, 93, 496): no solution in the current configuration
IK_SEEDS = [25, 37, 86, 93, 496]


@pytest.mark.parametrize("seed", IK_SEEDS)
def test_ik_variant_keeps_the_configuration(seed: int) -> None:
    robot = irb1100()
    data = get_chapter("ik").make_variant(seed)
    q_now = np.asarray(data["q_current"])
    q_goal = q_now + np.asarray(data["step"])
    own = robot.inverse_kinematics(robot.forward_kinematics(q_now))
    assert own.valid.any()
    slot = int(np.nanargmin(np.abs((own.q - q_now + np.pi) % (2 * np.pi) - np.pi).max(axis=1)))
    target = robot.inverse_kinematics(robot.forward_kinematics(q_goal))
    assert target.valid[slot]
    wrapped = (target.q[slot] - q_goal + np.pi) % (2 * np.pi) - np.pi
    assert np.max(np.abs(wrapped)) < 1e-9


@pytest.mark.parametrize("seed", IK_SEEDS)
def test_ik_same_configuration_grades_right_and_wrong(seed: int) -> None:
    grade("ik", "test_ex3_same_configuration", student_with("ik"), seed)
    wrong = student_with("ik", same_configuration=lambda robot, T, q: np.zeros(6))
    with pytest.raises(AssertionError, match="joint"):
        grade("ik", "test_ex3_same_configuration", wrong, seed)


def test_ik_variants_unchanged_where_they_were_fine() -> None:
    data = get_chapter("ik").make_variant(0)
    # the values the variant gave before the fix (seed 0 was in range and kept its slot)
    assert data["q_current"] == [0.627, 0.826, 0.213, 0.459, -0.303, 0.87]


def test_ik_same_configuration_wants_shape_6() -> None:
    def as_row(robot: Any, T: Any, q: Any) -> np.ndarray:
        from robotik.exercises.ik.solution.ik import same_configuration
        return same_configuration(robot, T, q).reshape(1, 6)

    with pytest.raises(AssertionError, match=r"shape \(6,\), got shape \(1, 6\)"):
        grade("ik", "test_ex3_same_configuration", student_with("ik", same_configuration=as_row),
              None)


@pytest.mark.parametrize("seed", [124, 194])
def test_ik_unreachable_goal_with_equal_links(seed: int) -> None:
    l1, l2 = get_chapter("ik").make_variant(seed)["lengths"]
    assert l1 == l2                  # no inner hole: (0, 0) is reached with q2 = pi
    grade("ik", "test_ex2_unreachable_goal", student_with("ik"), seed)


def test_dh_tool_pose_rejects_the_inverse_tool() -> None:
    from robotik.exercises.dh.solution.dh import forward_kinematics

    def inverse_tool(rows: Any, q: Any, T_base: Any, T_tool: Any) -> np.ndarray:
        return np.asarray(T_base @ forward_kinematics(rows, q) @ np.linalg.inv(T_tool))

    for seed in (None, 3):
        with pytest.raises(AssertionError, match="the inverse of the tool transform"):
            grade("dh", "test_ex3_tool_pose", student_with("dh", tool_pose=inverse_tool), seed)


def test_dynamics_nan_at_rest_fails() -> None:
    student = student_with("dynamics", drive_acceleration=lambda *args: float("nan"))
    with pytest.raises(AssertionError, match="expected a finite number"):
        grade("dynamics", "test_ex2_coulomb_friction_at_rest", student, None)


def test_dynamics_scalar_answer_is_still_accepted_as_0d_array() -> None:
    def zero_d(*args: Any) -> np.ndarray:
        return np.asarray(dynamics_solution.drive_acceleration(*args))

    grade("dynamics", "test_ex2_coulomb_friction_at_rest",
          student_with("dynamics", drive_acceleration=zero_d), None)


def test_mobile_distance_transform_wants_inf_not_nan() -> None:
    def with_nan(occupied: Any, goal: Any) -> np.ndarray:
        d = mobile_solution.distance_transform(occupied, goal)
        return np.where(np.isinf(d), np.nan, d)

    def with_minus_inf(occupied: Any, goal: Any) -> np.ndarray:
        d = mobile_solution.distance_transform(occupied, goal)
        return np.where(np.isinf(d), -np.inf, d)

    for wrong in (with_nan, with_minus_inf):
        with pytest.raises(AssertionError, match="expected inf"):
            grade("mobile", "test_ex1_distance_transform",
                  student_with("mobile", distance_transform=wrong), None)


def test_mobile_dijkstra_nan_distances_fail() -> None:
    def nan_reachable(graph: Any, source: Any) -> dict[Any, float]:
        return {k: (np.nan if 0 < v < np.inf else v)
                for k, v in mobile_solution.dijkstra(graph, source).items()}

    def nan_unreachable(graph: Any, source: Any) -> dict[Any, float]:
        return {k: (v if np.isfinite(v) else np.nan)
                for k, v in mobile_solution.dijkstra(graph, source).items()}

    with pytest.raises(AssertionError, match="distance to 'B' is nan, expected 3"):
        grade("mobile", "test_ex2_dijkstra", student_with("mobile", dijkstra=nan_reachable),
              None)
    with pytest.raises(AssertionError, match=r"'F' cannot be reached .* inf, not nan"):
        grade("mobile", "test_ex2_dijkstra", student_with("mobile", dijkstra=nan_unreachable),
              None)


def test_kalman_tuning_shapes_fail_clearly() -> None:
    def q_vector(dt: float, sa: float, sp: float) -> tuple[Any, Any]:
        return np.ones(2), np.array([[sp**2]])

    with pytest.raises(AssertionError, match=r"Q should have shape \(2, 2\), got shape \(2,\)"):
        grade("kalman", "test_ex3_tuning",
              student_with("kalman", tune_constant_velocity=q_vector), None)
    with pytest.raises(AssertionError, match=r"the tuple \(Q, R\), got NoneType"):
        grade("kalman", "test_ex3_tuning",
              student_with("kalman", tune_constant_velocity=lambda *a: None), None)


# (chapter, function, grading test): a None or a string fails as an assertion with a message
BAD_TYPES = [
    ("rotations", "zyz_from_matrix", "test_ex2_zyz_at_gimbal_lock"),
    ("ik", "planar_ik", "test_ex1_both_elbow_configurations"),
    ("ik", "planar_ik", "test_ex2_unreachable_goal"),
    ("ik", "planar_ik", "test_ex2_stretched_arm"),
    ("ik", "same_configuration", "test_ex3_same_configuration"),
    ("dynamics", "drive_acceleration", "test_ex2_drive_acceleration_moving"),
    ("dynamics", "drive_acceleration", "test_ex2_coulomb_friction_at_rest"),
    ("parallel", "delta_ik", "test_ex2_delta_ik"),
    ("mobile", "distance_transform", "test_ex1_distance_transform"),
    ("mobile", "dijkstra", "test_ex2_dijkstra"),
    ("mobile", "plan", "test_ex3_plan"),
]


@pytest.mark.parametrize(("answer", "message"),
                         [(None, "None|got None"), ("abc", "numeric|numbers|a number")])
@pytest.mark.parametrize(("chapter", "name", "test"), BAD_TYPES,
                         ids=[f"{c}-{t}" for c, _, t in BAD_TYPES])
def test_none_or_text_fails_with_a_message(chapter: str, name: str, test: str, answer: Any,
                                           message: str) -> None:
    student = student_with(chapter, **{name: lambda *args: answer})
    with pytest.raises(AssertionError, match=message):
        grade(chapter, test, student, None)
