"""Data of the mobile-robot exercises: a random map, start and goal, a graph, from a seed."""

from __future__ import annotations

from typing import Any

import numpy as np

from robotik.mobile import OccupancyGrid, distance_transform

__all__ = ["make_variant"]


def _ascii(occupied: np.ndarray) -> list[str]:
    return ["".join("#" if v else "." for v in row) for row in occupied]


def _connected(occupied: np.ndarray, start: tuple[int, int], goal: tuple[int, int]) -> bool:
    """Whether a robot can drive from start to goal (8 neighbours, no corner cutting)."""
    return bool(np.isfinite(distance_transform(OccupancyGrid(occupied), goal)[start]))


def make_variant(seed: int | None) -> dict[str, Any]:
    """A map (rows of '.' free and '#' obstacle), start and goal cells, a weighted graph.

    The goal can always be reached from the start (exercise 3 grades a path).

    Examples
    --------
    >>> make_variant(None)["map"][1]
    '..#######...'
    """
    if seed is None:
        rows = ["............", "..#######...", "........#...", "..####..#...",
                "..#.....#...", "..#..####...", "............"]
        book_graph = {"A": {"B": 4.0, "C": 2.0}, "B": {"D": 5.0}, "C": {"B": 1.0, "D": 8.0},
                 "D": {"E": 3.0}, "E": {}, "F": {"A": 1.0}}
        return {"map": rows, "start": [6, 0], "goal": [4, 4], "graph": book_graph,
                "source": "A"}
    rng = np.random.default_rng(seed)
    occ = rng.random((9, 14)) < 0.22
    start, goal = (0, 0), (8, 13)
    occ[start] = occ[goal] = False
    occ[0, :3] = occ[:3, 0] = False            # keep the corners open
    occ[8, 11:] = occ[6:, 13] = False
    occ[4, :] = False                          # a corridor so that start and goal connect
    occ[:, 6] = False
    if not _connected(occ, start, goal):
        # the corners alone do not reach the corridor (about 1 seed in 90): open the edge
        # columns down to it, so that exercise 3 has a path to grade
        occ[:5, 0] = occ[4:, 13] = False
    names = "ABCDEFG"
    graph: dict[str, dict[str, float]] = {n: {} for n in names}
    for u in names:
        for v in rng.choice(list(names), 2, replace=False):
            if v != u:
                graph[u][str(v)] = round(float(rng.uniform(1.0, 9.0)), 1)
    return {"map": _ascii(occ), "start": list(start), "goal": list(goal), "graph": graph,
            "source": "A"}
