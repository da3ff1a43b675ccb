"""Regression tests of the second review of the exercises: seeds without a gradable task,
hints that pointed the wrong way, tolerances the graders did not test, and the command
line's handling of seeds and summaries."""

from __future__ import annotations

import io
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from exercise_helpers import grade, student_with

import robotik.rotations as rot
from robotik.__main__ import main
from robotik.exercises import get_chapter, list_chapters, start
from robotik.mobile import OccupancyGrid, distance_transform
from robotik.parallel import DeltaRobot

# ----------------------------------------------------------------- every seed is gradable

# seeds whose random map walled the goal (or the start) off from the corridor: the
# reference solution's None was graded as "plan returned None, but the goal can be reached"
MOBILE_SEEDS = [28, 50, 51, 76, 162]


@pytest.mark.parametrize("seed", MOBILE_SEEDS)
def test_mobile_variant_goal_can_be_reached(seed: int) -> None:
    data = get_chapter("mobile").make_variant(seed)
    occupied = np.array([[ch == "#" for ch in row] for row in data["map"]])
    d = distance_transform(OccupancyGrid(occupied), tuple(data["goal"]))
    assert np.isfinite(d[tuple(data["start"])])
    for test in ("test_ex3_plan", "test_ex3_unreachable_goal", "test_ex1_distance_transform"):
        grade("mobile", test, student_with("mobile"), seed)


def test_mobile_variant_maps_unchanged_where_they_were_fine() -> None:
    assert get_chapter("mobile").make_variant(0)["map"][:2] == ["...#.......#.#",
                                                              ".#.....#......"]
    # seed 28 only gets its edge columns opened (rows 0-4 of column 0, rows 4-8 of column 13)
    assert get_chapter("mobile").make_variant(28)["map"][5] == ".#........#.#."


# seeds whose actuator angles could not be assembled: the grader crashed with
# UnreachablePoseError inside robot.forward_kinematics instead of grading
PARALLEL_SEEDS = [79, 336, 449, 1382]


@pytest.mark.parametrize("seed", PARALLEL_SEEDS)
def test_parallel_variant_angles_assemble(seed: int) -> None:
    data = get_chapter("parallel").make_variant(seed)
    robot = DeltaRobot(*data["dimensions"])
    for theta in data["theta"]:
        assert robot.reachable(robot.forward_kinematics(theta))
    for test in ("test_ex1_delta_elbows", "test_ex2_delta_ik", "test_ex3_unreachable_goal"):
        grade("parallel", test, student_with("parallel"), seed)


def test_parallel_variant_unchanged_where_it_was_fine() -> None:
    assert get_chapter("parallel").make_variant(0)["theta"] == [[0.676, 0.795, 0.428],
                                                                [0.575, 0.352, 0.822]]


# ----------------------------------------------------------------- hints


def zyz_alpha_from_first_column(R: Any) -> np.ndarray:
    """What the old NaN hint said: at gimbal lock gamma = 0, alpha from r21 and r11."""
    M = np.asarray(R)
    beta = np.arctan2(np.hypot(M[0, 2], M[1, 2]), M[2, 2])
    if np.hypot(M[0, 2], M[1, 2]) < 1e-12:
        return np.array([np.arctan2(M[1, 0], M[0, 0]), beta, 0.0])
    return np.array([np.arctan2(M[1, 2], M[0, 2]), beta, np.arctan2(M[2, 1], -M[2, 0])])


@pytest.mark.parametrize("seed", [None, 3])
def test_rotations_gimbal_lock_at_180_names_the_sign_of_r11(seed: int | None) -> None:
    # before: "likely mistake: these are the intrinsic ZXZ angles" (wrong), after a NaN hint
    # that recommended exactly this answer
    student = student_with("rotations", zyz_from_matrix=zyz_alpha_from_first_column)
    with pytest.raises(AssertionError, match=r"r11 = -cos\(alpha - gamma\).*atan2\(-r12, r22\)"):
        grade("rotations", "test_ex2_zyz_at_gimbal_lock", student, seed)


def test_rotations_gimbal_lock_nan_hint_gives_a_formula_valid_at_180() -> None:
    def sheet(R: Any) -> np.ndarray:
        beta = np.arccos(R[2, 2])
        return np.array([np.arctan2(R[1, 2] / np.sin(beta), R[0, 2] / np.sin(beta)), beta,
                         np.arctan2(R[2, 1] / np.sin(beta), -R[2, 0] / np.sin(beta))])

    with np.errstate(all="ignore"), pytest.raises(AssertionError) as err:
        grade("rotations", "test_ex2_zyz_at_gimbal_lock",
              student_with("rotations", zyz_from_matrix=sheet), None)
    assert "atan2(-r12, r22)" in str(err.value)
    assert "take alpha from r21 and r11" not in str(err.value)
    # and the recommended formula passes at beta = 0 and beta = 180 deg
    for beta in (0.0, np.pi):
        R = rot.matrix_from_euler([0.4, beta, 0.3], "ZYZ", extrinsic=False)
        R_back = rot.matrix_from_euler([np.arctan2(-R[0, 1], R[1, 1]), beta, 0.0], "ZYZ",
                                       extrinsic=False)
        assert np.abs(R_back - R).max() < 1e-12


def planar_ik_strict(x: float, y: float, l1: float, l2: float) -> np.ndarray:
    """The task read literally: out of reach when |cos q2| > 1, no tolerance."""
    c2 = (x * x + y * y - l1 * l1 - l2 * l2) / (2 * l1 * l2)
    if abs(c2) > 1:
        return np.empty((0, 2))
    q2 = np.arccos(c2)
    if q2 == 0.0:
        return np.array([[np.arctan2(y, x), 0.0]])
    return np.array([[np.arctan2(y, x) - np.arctan2(l2 * np.sin(s * q2), l1 + l2 * c2), s * q2]
                     for s in (1.0, -1.0)])


def test_ik_stretched_arm_round_off_is_explained() -> None:
    l1, l2 = get_chapter("ik").make_variant(1)["lengths"]
    c2 = ((l1 + l2) ** 2 - l1 * l1 - l2 * l2) / (2 * l1 * l2)
    assert c2 > 1.0                  # 1 + 2.2e-16: the stretched arm "out of reach"
    with pytest.raises(AssertionError, match=r"no solution.*1 \+2\.2e-16.*tolerance"):
        grade("ik", "test_ex2_stretched_arm", student_with("ik", planar_ik=planar_ik_strict), 1)
    # the printed task rounds the other way (1 - 3.3e-16): two solutions 2e-8 rad apart
    with pytest.raises(AssertionError, match=r"not twice \(cos q2 comes out as 1 -3\.3e-16"):
        grade("ik", "test_ex2_stretched_arm", student_with("ik", planar_ik=planar_ik_strict),
              None)


@pytest.mark.parametrize(("wrong", "message"), [
    (lambda sol: np.rad2deg(sol), "likely mistake: the angles are in degrees"),
    (lambda sol: sol.T, r"likely mistake: one column per solution.*shape \(k, 2\)")])
@pytest.mark.parametrize("seed", [None, 3])
def test_ik_planar_solutions_in_degrees_or_columns_are_named(
        wrong: Callable[[np.ndarray], np.ndarray], message: str, seed: int | None) -> None:
    from robotik.exercises.ik.solution.ik import planar_ik

    student = student_with("ik", planar_ik=lambda *args: wrong(planar_ik(*args)))
    with pytest.raises(AssertionError, match=message):
        grade("ik", "test_ex1_both_elbow_configurations", student, seed)


@pytest.mark.parametrize("seed", [None, 3])
def test_ik_planar_other_forms_still_pass(seed: int | None) -> None:
    from robotik.exercises.ik.solution.ik import planar_ik

    for form in (lambda s: s + 2 * np.pi, lambda s: s[::-1].tolist()):
        student = student_with("ik", planar_ik=lambda *args, f=form: f(planar_ik(*args)))
        grade("ik", "test_ex1_both_elbow_configurations", student, seed)


@pytest.mark.parametrize("tolerance", [0.1, 1e-2])
def test_jacobians_wrist_singular_with_a_loose_tolerance_fails(tolerance: float) -> None:
    # before: |sin q5| < 0.1 passed every case (0, 180 deg, 1e-9, 0.3, -1.2, 90 deg)
    student = student_with("jacobians",
                           wrist_singular=lambda q: bool(abs(np.sin(q[4])) < tolerance))
    with pytest.raises(AssertionError, match=r"0\.0573 deg the wrist is not singular .*1e-6"):
        grade("jacobians", "test_ex3_wrist_singular", student, None)


def test_jacobians_wrist_singular_with_the_task_tolerance_passes() -> None:
    for form in (lambda q: bool(abs(np.sin(q[4])) < 1e-6),
                 lambda q: bool(np.isclose(np.sin(q[4]), 0.0)),
                 lambda q: np.abs(np.sin(q[4])) < 1e-6):       # a numpy bool
        grade("jacobians", "test_ex3_wrist_singular", student_with("jacobians",
                                                                   wrist_singular=form), 3)


# ----------------------------------------------------------------- command line


def test_negative_seed_is_refused_before_any_file_is_written(tmp_path: Path) -> None:
    # before: numpy's "expected non-negative integer" traceback, after rotations.py and an
    # exercise.json with the bad seed were written (no README)
    with pytest.raises(ValueError, match="Expected seed None or an integer >= 0, got -3"):
        start("rotations", tmp_path, seed=-3)
    assert not (tmp_path / "rotations").exists()
    with pytest.raises(ValueError, match="got -1"):
        get_chapter("dh").make_variant(-1)
    with pytest.raises(ValueError, match="got True"):
        get_chapter("dh").make_variant(True)  # type: ignore[arg-type]
    assert get_chapter("dh").make_variant(np.int64(3)) == get_chapter("dh").make_variant(3)


@pytest.mark.parametrize("command", ["start", "variant"])
def test_negative_seed_on_the_command_line_is_a_usage_error(
        command: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["exercises", command, "rotations", "--seed", "-1"]
    if command == "start":
        argv.insert(3, str(tmp_path))
    with pytest.raises(SystemExit) as exit_:
        main(argv)
    assert exit_.value.code == 2
    assert "argument --seed: expected an integer >= 0, got -1" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_list_prints_whole_summaries() -> None:
    out = io.StringIO()
    list_chapters(out)
    # before: "... and all three arms can reach" (the docstring's first line only)
    line = next(x for x in out.getvalue().splitlines() if "delta_reachable" in x)
    assert line.endswith("all three arms can reach it.")
    assert not re.search(r"\s{2,}\S", line.strip())
