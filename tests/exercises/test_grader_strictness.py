"""Regression tests of the third review of the exercises: the mobile graders hold the task's
rules (a path of steps between neighbouring cells; every node in Dijkstra's answer), the
printed variant shows grid cells as integers, and the Kalman tour's Monte Carlo tracks start
at draws from the filter's prior."""

from __future__ import annotations

import importlib
import io
import math
import re
from collections.abc import Callable
from types import ModuleType
from typing import Any

import numpy as np
import pytest

from robotik.estimation import white_noise_acceleration
from robotik.exercises import format_variant, get_chapter
from robotik.exercises.mobile import grade_mobile
from robotik.exercises.mobile.solution import mobile as mobile_solution
from robotik.tour import run_tour
from robotik.tour._kalman import _track

SWEEP = range(300)


def student_with(**functions: Callable[..., Any]) -> ModuleType:
    """The mobile reference solution with some functions replaced."""
    student = ModuleType("student_mobile")
    student.__dict__.update({k: v for k, v in vars(mobile_solution).items()
                             if not k.startswith("__")})
    student.__dict__.update(functions)
    return student


def grader_tests() -> list[Callable[[ModuleType, dict[str, Any]], None]]:
    module = importlib.import_module(get_chapter("mobile").grader)
    return [f for n, f in vars(module).items() if n.startswith("test_") and callable(f)]


def returning(path: Any) -> ModuleType:
    return student_with(plan=lambda occupied, start, goal: path)


def grid_variant(rows: list[str], start: list[int], goal: list[int]) -> dict[str, Any]:
    return {"map": rows, "start": start, "goal": goal, "graph": {"A": {}}, "source": "A"}


def corners_only(occupied: Any, start: Any, goal: Any) -> np.ndarray | None:
    """The reference path with the cells inside straight runs left out: free segments."""
    path = mobile_solution.plan(occupied, start, goal)
    if path is None or len(path) < 3:
        return path
    step = np.diff(path, axis=0)
    turn = np.any(step[1:] != step[:-1], axis=1)
    return np.vstack([path[:1], path[1:-1][turn], path[-1:]])


# ----------------------------------------------------------------- exercise 3: steps


def test_mobile_plan_long_free_step_names_the_step() -> None:
    # before: accepted, although the task asks for steps to neighbouring cells
    variant = grid_variant(["." * 10] * 4, [0, 1], [2, 9])
    path = [[0, 1], [1, 2], [2, 3], [2, 4], [2, 9]]
    with pytest.raises(AssertionError, match=re.escape(
            "step 3 from (2, 4) to (2, 9) is not to a neighbouring cell")):
        grade_mobile.test_ex3_plan(returning(np.array(path, dtype=float)), variant)


def test_mobile_plan_corner_cut_is_named() -> None:
    # before: "segment 0 from [0.0, 0.0] to [1.0, 1.0] crosses an obstacle"
    variant = grid_variant([".#", ".."], [0, 0], [1, 1])
    with pytest.raises(AssertionError, match=re.escape(
            "step 0 from (0, 0) to (1, 1) cuts the corner of the obstacle at (0, 1)")):
        grade_mobile.test_ex3_plan(returning([[0, 0], [1, 1]]), variant)
    grade_mobile.test_ex3_plan(returning([[0, 0], [1, 0], [1, 1]]), variant)


def test_mobile_plan_repeated_or_fractional_cells_fail() -> None:
    variant = grid_variant(["...."], [0, 0], [0, 3])
    # before: both accepted (a zero-length segment, a half-cell waypoint, all free)
    with pytest.raises(AssertionError, match=re.escape(
            "step 2 from (0, 2) to (0, 2) stays in the same cell")):
        grade_mobile.test_ex3_plan(returning([[0, 0], [0, 1], [0, 2], [0, 2], [0, 3]]),
                                   variant)
    with pytest.raises(AssertionError, match=re.escape("waypoint 1 (0, 0.5) is not a cell")):
        grade_mobile.test_ex3_plan(returning([[0, 0], [0, 0.5], [0, 1], [0, 2], [0, 3]]),
                                   variant)


def test_mobile_plan_step_into_an_obstacle_is_named() -> None:
    variant = grid_variant(["..#.", "...."], [0, 0], [0, 3])
    with pytest.raises(AssertionError, match=re.escape(
            "step 1 from (0, 1) to (0, 2) enters an obstacle cell")):
        grade_mobile.test_ex3_plan(returning([[0, 0], [0, 1], [0, 2], [0, 3]]), variant)
    grade_mobile.test_ex3_plan(returning([[0, 0], [1, 1], [1, 2], [1, 3], [0, 3]]), variant)


def test_mobile_plan_long_jump_through_a_wall_says_both() -> None:
    with pytest.raises(AssertionError, match=r"not to a neighbouring cell.*also crosses an "
                                             "obstacle"):
        grade_mobile.test_ex3_plan(returning([[6, 0], [4, 4]]),
                                   get_chapter("mobile").make_variant(None))


def test_mobile_plan_ends_are_checked_first() -> None:
    variant = grid_variant(["...."], [0, 0], [0, 3])
    with pytest.raises(AssertionError, match=re.escape("the path ends at (0, 2), not at goal "
                                                       "(0, 3)")):
        grade_mobile.test_ex3_plan(returning([[0, 0], [0, 1], [0, 2]]), variant)
    with pytest.raises(AssertionError, match=r"shape \(k, 2\).*got shape \(4,\)"):
        grade_mobile.test_ex3_plan(returning([0, 1, 2, 3]), variant)


@pytest.mark.parametrize("form", [
    lambda p: p.astype(int), lambda p: [tuple(int(v) for v in c) for c in p],
    lambda p: p.tolist()], ids=["int-array", "list-of-tuples", "nested-list"])
def test_mobile_plan_other_forms_of_a_good_path_pass(form: Callable[[np.ndarray], Any]) -> None:
    def plan(occupied: Any, start: Any, goal: Any) -> Any:
        path = mobile_solution.plan(occupied, start, goal)
        return None if path is None else form(path)

    for seed in (None, 0, 3):
        grade_mobile.test_ex3_plan(student_with(plan=plan),
                                   get_chapter("mobile").make_variant(seed))


def test_mobile_reference_passes_and_free_segments_fail_for_seeds_0_to_299() -> None:
    # the sweep of tests/exercises/test_solutions.py over every seed 0-299 of the chapter
    tests = grader_tests()
    rejected = 0
    for seed in SWEEP:
        variant = get_chapter("mobile").make_variant(seed)
        for test in tests:
            test(mobile_solution, variant)
        occupied = np.array([[ch == "#" for ch in row] for row in variant["map"]])
        short = corners_only(occupied, tuple(variant["start"]), tuple(variant["goal"]))
        assert short is not None
        if len(short) < len(mobile_solution.plan(occupied, tuple(variant["start"]),
                                                 tuple(variant["goal"]))):
            with pytest.raises(AssertionError, match="is not to a neighbouring cell"):
                grade_mobile.test_ex3_plan(student_with(plan=corners_only), variant)
            rejected += 1
    assert rejected == len(SWEEP)     # every map's shortest path has a straight run


# ----------------------------------------------------------------- exercise 2: every node


def reachable_only(graph: Any, source: Any) -> dict[Any, float]:
    return {k: v for k, v in mobile_solution.dijkstra(graph, source).items()
            if math.isfinite(v)}


def unreachable_as(value: Any) -> Callable[[Any, Any], dict[Any, Any]]:
    def dijkstra(graph: Any, source: Any) -> dict[Any, Any]:
        return {k: (v if math.isfinite(v) else value)
                for k, v in mobile_solution.dijkstra(graph, source).items()}
    return dijkstra


def test_mobile_dijkstra_missing_unreachable_node_is_named() -> None:
    with pytest.raises(AssertionError, match=r"node 'F' is missing in the result: it cannot be "
                                             "reached from 'A'.*inf"):
        grade_mobile.test_ex2_dijkstra(student_with(dijkstra=reachable_only),
                                       get_chapter("mobile").make_variant(None))


def test_mobile_dijkstra_node_only_named_as_a_neighbour_is_required() -> None:
    variant = grid_variant(["."], [0, 0], [0, 0])
    variant["graph"] = {"A": {"B": 1.0}, "C": {"Z": 2.0}}
    with pytest.raises(AssertionError, match="node 'Z' is missing"):
        grade_mobile.test_ex2_dijkstra(student_with(dijkstra=lambda g, s: {
            "A": 0.0, "B": 1.0, "C": math.inf}), variant)
    grade_mobile.test_ex2_dijkstra(mobile_solution, variant)


@pytest.mark.parametrize("inf", [float("inf"), math.inf, np.inf, np.float64(np.inf)],
                         ids=["float", "math", "numpy", "float64"])
def test_mobile_dijkstra_every_form_of_inf_passes(inf: Any) -> None:
    for seed in (None, 1, 2):
        grade_mobile.test_ex2_dijkstra(student_with(dijkstra=unreachable_as(inf)),
                                       get_chapter("mobile").make_variant(seed))


@pytest.mark.parametrize(("value", "message"), [
    (None, "the distance of node 'F' is None, not a number"),
    ("inf", "the distance of node 'F' is 'inf', not a number"),   # before: accepted
    (-1.0, "'F' cannot be reached .* inf, not -1.0"),
    (1e300, "'F' cannot be reached .* inf, not 1e[+]300"),
])
def test_mobile_dijkstra_other_marks_for_unreachable_fail(value: Any, message: str) -> None:
    with pytest.raises(AssertionError, match=message):
        grade_mobile.test_ex2_dijkstra(student_with(dijkstra=unreachable_as(value)),
                                       get_chapter("mobile").make_variant(None))


def test_mobile_dijkstra_sweep_seeds_0_to_299() -> None:
    rejected = 0
    for seed in SWEEP:
        variant = get_chapter("mobile").make_variant(seed)
        grade_mobile.test_ex2_dijkstra(mobile_solution, variant)
        grade_mobile.test_ex2_dijkstra(student_with(dijkstra=unreachable_as(np.inf)), variant)
        if all(math.isfinite(v) for v in mobile_solution.dijkstra(
                variant["graph"], variant["source"]).values()):
            continue
        with pytest.raises(AssertionError, match="is missing in the result: it cannot be "
                                                 "reached"):
            grade_mobile.test_ex2_dijkstra(student_with(dijkstra=reachable_only), variant)
        rejected += 1
    assert rejected > 100     # most random graphs have a node the source cannot reach


# ----------------------------------------------------------------- printed variant


def test_format_variant_prints_cells_as_integers() -> None:
    # before: "start = [0., 0.]" and "goal = [ 8., 13.]"
    text = format_variant(get_chapter("mobile"), 3)
    assert "  start = [0, 0]\n" in text
    assert "  goal = [8, 13]\n" in text
    assert "  start = [6, 0]\n  goal = [4, 4]\n" in format_variant(get_chapter("mobile"), None)
    rows = get_chapter("mobile").make_variant(3)["map"]
    lines = text.splitlines()
    for row in rows:                 # one map row a line, the rows aligned
        assert sum(f"'{row}'" in line for line in lines) >= 1
    columns = {line.index("'") for line in lines if any(f"'{r}'" in line for r in rows)}
    assert len(columns) == 1


def test_format_variant_floats_unchanged() -> None:
    text = format_variant(get_chapter("dh"), 3)
    assert "  q = [ 0.951,  1.825, -0.863,  0.594]\n" in text
    assert "  tool_translation = [0.    , 0.    , 0.0948]" in text
    kalman = format_variant(get_chapter("kalman"), 3)
    assert "  u = [-0.681]\n" in kalman and "  dt = 0.061\n" in kalman


# ----------------------------------------------------------------- Kalman tour


def test_kalman_tour_tracks_start_at_draws_from_the_prior() -> None:
    dt, runs = 0.1, 40000
    A = np.array([[1.0, dt], [0.0, 1.0]])
    x0, P0 = np.tile([0.0, 1.0], (runs, 1)), np.diag([0.25, 0.25])
    truth, _ = _track(np.random.default_rng(1), 1, dt, 0.3, 0.5, x0, P0)
    # after one step: N(A x0, A P0 A^T + Q); before, every track started at (0, 1)
    want = A @ P0 @ A.T + white_noise_acceleration(dt, 0.3, dim=2)
    assert np.allclose(truth[0].mean(axis=0), A @ [0.0, 1.0], atol=0.02)
    assert np.allclose(np.cov(truth[0].T), want, rtol=0.05, atol=1e-3)


def test_kalman_tour_consistency_near_95_percent() -> None:
    # before: "at 89 % of the steps" (the first 7 steps' mean NEES 1.0-1.65, below the band)
    stream = io.StringIO()
    run_tour(stream, chapters=["kalman"])
    text = stream.getvalue()
    match = re.search(r"inside the 95 % band \[1\.73, 2\.29\] at (\d+) % of the steps", text)
    assert match is not None, text
    assert 90 <= int(match[1]) <= 100
    assert "filter's prior x0 = (0 m, 1 m/s)" in text
