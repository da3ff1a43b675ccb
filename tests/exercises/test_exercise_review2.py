"""Second review of the graders: wrong answers that passed, and the right ones still passing.

Each "before" comment says what the grader did with the answer before the fix.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from exercise_helpers import grade, student_with

from robotik.exercises import get_chapter
from robotik.exercises._grading import check_one_answer
from robotik.exercises.dh.solution import dh as dh_solution
from robotik.exercises.dynamics.solution import dynamics as dynamics_solution
from robotik.exercises.ik.solution import ik as ik_solution
from robotik.exercises.mobile.solution import mobile as mobile_solution
from robotik.exercises.parallel.solution import parallel as parallel_solution
from robotik.exercises.rotations.solution import rotations as rotations_solution
from robotik.exercises.transforms.solution import transforms as transforms_solution
from robotik.parallel import DeltaRobot

SEEDS = [None, 0, 3]

# ----------------------------------------------------------------- one answer, not a stack


def stacked(f: Callable[..., Any], copies: int = 1) -> Callable[..., Any]:
    """``f``'s right answer, ``copies`` times along a new leading axis."""
    return lambda *a: np.stack([np.asarray(f(*a))] * copies)


# (chapter, grading test, function, the reference solution's function)
STACKED: list[tuple[str, str, str, Callable[..., Any], int]] = [
    ("rotations", "test_ex1_rotation_from_axes", "rotation_from_axes",
     rotations_solution.rotation_from_axes, 1),
    ("rotations", "test_ex2_zyz_from_matrix", "zyz_from_matrix",
     rotations_solution.zyz_from_matrix, 1),
    ("rotations", "test_ex2_zyz_at_gimbal_lock", "zyz_from_matrix",
     rotations_solution.zyz_from_matrix, 1),
    ("rotations", "test_ex4_quaternion_from_matrix", "quaternion_from_matrix",
     rotations_solution.quaternion_from_matrix, 2),
    ("transforms", "test_ex1_transform_from", "transform_from",
     transforms_solution.transform_from, 1),
    ("transforms", "test_ex2_invert_transform", "invert_transform",
     transforms_solution.invert_transform, 1),
    ("dh", "test_ex1_dh_transform", "dh_transform", dh_solution.dh_transform, 1),
    ("dh", "test_ex2_forward_kinematics", "forward_kinematics",
     dh_solution.forward_kinematics, 1),
    ("dh", "test_ex3_tool_pose", "tool_pose", dh_solution.tool_pose, 1),
]


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize(("chapter", "test", "name", "right", "copies"), STACKED,
                         ids=[f"{c}-{t}" for c, t, *_ in STACKED])
def test_a_stack_of_right_answers_fails(chapter: str, test: str, name: str,
                                        right: Callable[..., Any], copies: int,
                                        seed: int | None) -> None:
    # before: accepted (the helpers broadcast the one expected item against a batch), so
    # a (1, 4, 4) "transform" or two copies of the quaternion passed
    student = student_with(chapter, **{name: stacked(right, copies)})
    with pytest.raises(AssertionError, match=rf"got shape \({copies}, .*a stack of {copies} "
                                             "answer\\(s\\) .* where one is asked for"):
        grade(chapter, test, student, seed)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize(("chapter", "test", "name", "right", "copies"), STACKED,
                         ids=[f"{c}-{t}" for c, t, *_ in STACKED])
def test_the_single_answer_still_passes(chapter: str, test: str, name: str,
                                        right: Callable[..., Any], copies: int,
                                        seed: int | None) -> None:
    grade(chapter, test, student_with(chapter, **{name: lambda *a: np.asarray(right(*a))
                                                  .tolist()}), seed)


def test_check_one_answer_leaves_other_shapes_to_the_helpers() -> None:
    check_one_answer(np.zeros((3, 1)), "q", (3,))     # the helper names the column vector
    check_one_answer(np.zeros((4, 3)), "T", (4, 4))
    check_one_answer([1.0, 2.0, 3.0], "q", (3,))
    with pytest.raises(AssertionError, match="is None"):
        check_one_answer(None, "q", (3,))


def test_the_float32_hint_survives_the_shape_check() -> None:
    # the answer goes on unconverted, so the helper still sees its dtype
    student = student_with("rotations", rotation_from_axes=lambda *a: rotations_solution
                           .rotation_from_axes(*a).astype(np.float32))
    with pytest.raises(AssertionError, match="the answer is float32"):
        grade("rotations", "test_ex1_rotation_from_axes", student, None)


# ----------------------------------------------------------------- dynamics: the weight g

# seeds whose drive is horizontal (weight 0): the sign of g, or g itself, was never used
HORIZONTAL = [s for s in range(12) if get_chapter("dynamics").make_variant(s)["weight"] == 0]


def test_some_seeds_have_no_weight() -> None:
    assert HORIZONTAL == [0, 2]


def force_minus_g(m: float, fv: float, fc: float, g: float, a: Any, v: Any) -> Any:
    return dynamics_solution.drive_force(m, fv, fc, -g, a, v)


def force_without_g(m: float, fv: float, fc: float, g: float, a: Any, v: Any) -> Any:
    return dynamics_solution.drive_force(m, fv, fc, 0.0, a, v)


def acceleration_plus_g(m: float, fv: float, fc: float, g: float, F: float, v: float) -> float:
    return dynamics_solution.drive_acceleration(m, fv, fc, -g, F, v)


@pytest.mark.parametrize("seed", HORIZONTAL)
@pytest.mark.parametrize(("name", "wrong", "test", "message"), [
    ("drive_force", force_minus_g, "test_ex1_drive_force",
     r"mounted vertically \(weight g = .* N\): .*likely mistake: the sign of the weight g"),
    ("drive_force", force_without_g, "test_ex1_drive_force",
     "mounted vertically .*likely mistake: the weight g is missing"),
    ("drive_acceleration", acceleration_plus_g, "test_ex2_drive_acceleration_moving",
     r"mounted vertically .*: a is .* m/s\^2, expected"),
    ("drive_acceleration", acceleration_plus_g, "test_ex2_coulomb_friction_at_rest",
     "mounted vertically .*: at v = 0 with F - g"),
])
def test_dynamics_wrong_weight_fails_on_a_horizontal_drive(
        name: str, wrong: Callable[..., Any], test: str, message: str, seed: int) -> None:
    # before: accepted for these seeds (g = 0 gives the right numbers)
    with pytest.raises(AssertionError, match=message):
        grade("dynamics", test, student_with("dynamics", **{name: wrong}), seed)


@pytest.mark.parametrize("seed", [None, 0, 2, 3])
def test_dynamics_wrong_weight_message_unchanged_with_a_weight(seed: int | None) -> None:
    variant = get_chapter("dynamics").make_variant(seed)
    with pytest.raises(AssertionError) as info:
        grade("dynamics", "test_ex1_drive_force", student_with("dynamics",
                                                               drive_force=force_minus_g), seed)
    assert ("mounted vertically" in str(info.value)) == (variant["weight"] == 0)


def test_dynamics_vertical_drive_values() -> None:
    # the extra drive of seed 0: the variant's, with weight m * 9.81 (hand check: F of the
    # last motion, v = 0, a = a[3]: m a + 0 + 0 + g)
    from robotik.exercises.dynamics.grade_dynamics import _drives
    variant = get_chapter("dynamics").make_variant(0)
    (drive, prefix), (vertical, text) = _drives(variant)
    assert prefix == "" and drive.weight == 0.0
    assert vertical.weight == pytest.approx(9.81 * variant["mass"], abs=0.005)
    a3 = variant["a"][3]
    assert float(vertical.force(acceleration=a3, velocity=0.0)) == pytest.approx(
        variant["mass"] * a3 + vertical.weight, abs=1e-12)
    assert "128.51 N" in text
    assert len(_drives(get_chapter("dynamics").make_variant(None))) == 1


# ----------------------------------------------------------------- Delta workspace


def _k_over_rho(robot: Any, p: Any) -> np.ndarray:
    *_, k, rho = parallel_solution._arm_terms(robot, p)
    return np.asarray(k / rho)


def reachable_any_arm(robot: Any, p: Any) -> bool:
    return bool(p[2] < 0 and np.any(np.abs(_k_over_rho(robot, p)) <= 1.0))


def reachable_arm_0_only(robot: Any, p: Any) -> bool:
    return bool(p[2] < 0 and abs(_k_over_rho(robot, p)[0]) <= 1.0)


def reachable_without_abs(robot: Any, p: Any) -> bool:
    return bool(p[2] < 0 and np.all(_k_over_rho(robot, p) <= 1.0))


def reachable_sphere(robot: Any, p: Any) -> bool:
    return bool(p[2] < 0 and np.linalg.norm(p) <= robot.upper_arm + robot.forearm)


@pytest.mark.parametrize("seed", [None, 0, 1, 3, 34])
@pytest.mark.parametrize(("wrong", "message"), [
    (reachable_any_arm, r"too far for arm [12] \(k > rho\), not for arm 0"),
    (reachable_arm_0_only, r"too far for arm [12] \(k > rho\), not for arm 0"),
    (reachable_without_abs, r"too close under the base for arm \d \(k < -rho\)"),
    (reachable_sphere, r"is out of reach, but delta_reachable returned True"),
])
def test_parallel_workspace_with_a_wrong_condition_fails(
        wrong: Callable[..., Any], message: str, seed: int | None) -> None:
    # before: all four accepted (only points that every arm or no arm reaches were asked)
    with pytest.raises(AssertionError, match=message):
        grade("parallel", "test_ex3_unreachable_goal",
              student_with("parallel", delta_reachable=wrong), seed)


@pytest.mark.parametrize("seed", [None, *range(0, 300, 7)])
def test_parallel_partly_reachable_points(seed: int | None) -> None:
    # both extra points exist for every seed, lie below the base, are out of reach for
    # robotik's DeltaRobot, and the per-arm ratio says why (with a margin)
    from robotik.exercises.parallel.grade_parallel import _partly_reachable
    variant = get_chapter("parallel").make_variant(seed)
    robot = DeltaRobot(*variant["dimensions"])
    p_in = robot.forward_kinematics(np.asarray(variant["theta"])[0])
    (far, far_text), (close, close_text) = _partly_reachable(robot, p_in)
    for p in (far, close):
        assert p[2] < 0.0 and not robot.reachable(p)
    r_far, r_close = _k_over_rho(robot, far), _k_over_rho(robot, close)
    assert abs(r_far[0]) <= 0.9 and np.max(r_far) >= 1.1
    assert np.min(r_close) <= -1.1 and np.max(r_close) <= 0.9
    assert "not for arm 0" in far_text and "k < -rho" in close_text


# ----------------------------------------------------------------- IK: shape at the stretched arm


@pytest.mark.parametrize("shape", [(2,), (2, 1)])
def test_ik_stretched_arm_wants_k_by_2(shape: tuple[int, ...]) -> None:
    # before: accepted (the answer was reshaped to (-1, 2)); exercise 1 refuses a flat answer
    def flat(*a: Any) -> np.ndarray:
        return ik_solution.planar_ik(*a).reshape(-1, 2)[0].reshape(shape)

    with pytest.raises(AssertionError, match=rf"shape \(k, 2\).*got shape \({shape[0]},"):
        grade("ik", "test_ex2_stretched_arm", student_with("ik", planar_ik=flat), None)


@pytest.mark.parametrize("empty", [[], np.empty((0, 2)), np.zeros(0), np.full((2, 2), np.nan)])
def test_ik_unreachable_still_accepts_every_form_of_none(empty: Any) -> None:
    def answer(*a: Any) -> Any:
        sols = ik_solution.planar_ik(*a)
        return sols if len(sols) else empty

    for seed in SEEDS:
        grade("ik", "test_ex2_unreachable_goal", student_with("ik", planar_ik=answer), seed)
        grade("ik", "test_ex2_stretched_arm", student_with("ik", planar_ik=answer), seed)


# ----------------------------------------------------------------- Dijkstra: no made-up nodes


def test_mobile_dijkstra_node_not_in_the_graph_fails() -> None:
    # before: accepted (only the graph's nodes were looked up)
    student = student_with("mobile", dijkstra=lambda g, s: {**mobile_solution.dijkstra(g, s),
                                                            "Z": 1.0})
    with pytest.raises(AssertionError, match="node 'Z' is not in the graph"):
        grade("mobile", "test_ex2_dijkstra", student, None)
