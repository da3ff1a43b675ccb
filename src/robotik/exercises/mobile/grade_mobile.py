"""Grading tests of the mobile-robot exercises (the expected answers come from robotik)."""

from __future__ import annotations

import math
from types import ModuleType
from typing import Any

import numpy as np

from robotik._testing import answer_array
from robotik.mobile import OccupancyGrid
from robotik.mobile import dijkstra as robotik_dijkstra
from robotik.mobile import distance_transform as robotik_distance_transform
from robotik.testing import assert_path_valid


def _occupied(variant: dict[str, Any]) -> np.ndarray:
    return np.array([[ch == "#" for ch in row] for row in variant["map"]])


def _compare_distances(got: Any, expected: np.ndarray, what: str,
                       mistakes: dict[str, np.ndarray]) -> None:
    arr = answer_array(got, "the answer of distance_transform", str(expected.shape))
    if arr.shape != expected.shape:
        raise AssertionError(f"{what} should have shape {expected.shape}, got {arr.shape}")
    finite = np.isfinite(expected)
    # +inf exactly where the expected distance is inf (NaN or -inf are no distance)
    wrong_kind = np.where(finite, ~np.isfinite(arr), arr != np.inf)
    if np.any(wrong_kind):
        k = tuple(int(i) for i in np.argwhere(wrong_kind)[0])
        raise AssertionError(
            f"{what} at cell {k} is {arr[k]}, expected {expected[k]}: obstacles and cells "
            "that cannot reach the goal get inf")
    err = np.where(finite, np.abs(np.where(finite, arr, 0) - np.where(finite, expected, 0)), 0)
    if np.max(err) > 1e-9:
        k = tuple(int(i) for i in np.unravel_index(int(np.argmax(err)), err.shape))
        hint = ""
        for text, wrong in mistakes.items():
            w = np.asarray(wrong)
            if np.allclose(np.where(finite, arr, 0), np.where(finite, w, 0), atol=1e-9):
                hint = f"; likely mistake: {text}"
                break
        raise AssertionError(f"{what} at cell {k} is {arr[k]:.4g}, expected "
                             f"{expected[k]:.4g}{hint}")


def test_ex1_distance_transform(student: ModuleType, variant: dict[str, Any]) -> None:
    occ = _occupied(variant)
    grid = OccupancyGrid(occ)
    goal = tuple(variant["goal"])
    expected = robotik_distance_transform(grid, goal)
    _compare_distances(
        student.distance_transform(occ, goal), expected, "the distance",
        {"diagonal steps cut the corners of obstacles (both side cells must be free)":
         robotik_distance_transform(grid, goal, corner_cutting=True)})


def test_ex2_dijkstra(student: ModuleType, variant: dict[str, Any]) -> None:
    graph, source = variant["graph"], variant["source"]
    expected, _ = robotik_dijkstra(graph, source)
    answer = student.dijkstra(graph, source)
    try:
        got = {node: float(d) for node, d in dict(answer).items()}
    except (TypeError, ValueError):
        raise AssertionError(f"dijkstra should return a dict {{node: distance}} of numbers, "
                             f"got {answer!r}") from None
    for node, d in expected.items():
        if node not in got:
            raise AssertionError(f"node {node!r} (distance {d:.4g}) is missing in the result")
        if math.isinf(d):
            if got[node] != math.inf:
                raise AssertionError(f"node {node!r} cannot be reached from {source!r} (edges "
                                     f"are directed), so its distance is inf, not {got[node]}")
        elif not abs(got[node] - d) <= 1e-9:      # also fails for NaN
            raise AssertionError(
                f"distance to {node!r} is {got[node]}, expected {d:.4g}: a shorter way goes "
                "over more edges; a node's distance is final only when it is taken from the "
                "queue with the smallest distance")
    nodes = set(graph) | {v for nbrs in graph.values() for v in nbrs}
    for node in nodes - set(expected):
        if got.get(node, math.inf) != math.inf:
            raise AssertionError(f"node {node!r} cannot be reached from {source!r} (edges are "
                                 f"directed), so its distance is inf, not {got[node]}")


def test_ex3_plan(student: ModuleType, variant: dict[str, Any]) -> None:
    occ = _occupied(variant)
    start, goal = tuple(variant["start"]), tuple(variant["goal"])
    path = student.plan(occ, start, goal)
    if path is None:
        raise AssertionError(f"plan returned None, but the goal {goal} can be reached from "
                             f"{start}")
    cells = answer_array(getattr(path, "cells", path), "the path from plan", "(k, 2)")
    assert_path_valid(OccupancyGrid(occ), cells, start, goal)


def test_ex3_unreachable_goal(student: ModuleType, variant: dict[str, Any]) -> None:
    occ = _occupied(variant)
    start, goal = tuple(variant["start"]), tuple(variant["goal"])
    walled = occ.copy()
    r, c = goal
    walled[max(r - 1, 0):r + 2, max(c - 1, 0):c + 2] = True
    walled[r, c] = False                            # the goal itself is free, but enclosed
    path = student.plan(walled, start, goal)
    if path is not None:
        raise AssertionError(
            f"the goal {goal} is enclosed by obstacles, so no path exists, but plan returned "
            f"{np.asarray(path).shape[0]} waypoints: return None when the distance "
            "transform is inf at the start")
