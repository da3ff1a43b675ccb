"""Mobile robots: the reference solution."""

from __future__ import annotations

import heapq
import math
from collections.abc import Hashable, Mapping

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["dijkstra", "distance_transform", "plan"]

MOVES = [(-1, 0), (1, 0), (0, -1), (0, 1), (-1, -1), (-1, 1), (1, -1), (1, 1)]


def _free(occ: NDArray[np.bool_], r: int, c: int) -> bool:
    return 0 <= r < occ.shape[0] and 0 <= c < occ.shape[1] and not occ[r, c]


def _neighbours(occ: NDArray[np.bool_], r: int, c: int) -> list[tuple[int, int, float]]:
    """Free neighbours and step lengths; a diagonal needs both side cells free."""
    out = []
    for dr, dc in MOVES:
        if not _free(occ, r + dr, c + dc):
            continue
        if dr and dc and not (_free(occ, r + dr, c) and _free(occ, r, c + dc)):
            continue
        out.append((r + dr, c + dc, math.sqrt(2.0) if dr and dc else 1.0))
    return out


def distance_transform(occupied: ArrayLike, goal: tuple[int, int]) -> NDArray[np.float64]:
    """Exercise 1: Dijkstra from the goal over the cells (the transform's fixed point).

    >>> distance_transform(np.zeros((1, 3), dtype=bool), (0, 0))
    array([[0., 1., 2.]])
    """
    occ = np.asarray(occupied, dtype=bool)
    dist = np.full(occ.shape, np.inf)
    dist[goal] = 0.0
    queue = [(0.0, int(goal[0]), int(goal[1]))]
    while queue:
        d, r, c = heapq.heappop(queue)
        if d > dist[r, c]:
            continue
        for rr, cc, step in _neighbours(occ, r, c):
            if d + step < dist[rr, cc]:
                dist[rr, cc] = d + step
                heapq.heappush(queue, (d + step, rr, cc))
    return dist


def dijkstra(graph: Mapping[Hashable, Mapping[Hashable, float]],
             source: Hashable) -> dict[Hashable, float]:
    """Exercise 2: the sheet's Dijkstra with a priority queue.

    >>> dijkstra({"a": {"b": 1.0, "c": 5.0}, "b": {"c": 2.0}, "c": {}}, "a")
    {'a': 0.0, 'b': 1.0, 'c': 3.0}
    """
    nodes = set(graph) | {v for nbrs in graph.values() for v in nbrs}
    dist: dict[Hashable, float] = {v: math.inf for v in nodes}
    dist[source] = 0.0
    queue: list[tuple[float, int, Hashable]] = [(0.0, 0, source)]
    count = 1
    while queue:
        d, _, u = heapq.heappop(queue)
        if d > dist[u]:
            continue
        for v, w in graph.get(u, {}).items():
            if d + w < dist[v]:
                dist[v] = d + w
                heapq.heappush(queue, (d + w, count, v))
                count += 1
    return {v: dist[v] for v in sorted(dist, key=str)}


def plan(occupied: ArrayLike, start: tuple[int, int],
         goal: tuple[int, int]) -> NDArray[np.float64] | None:
    """Exercise 3: walk down the distance transform; None where it is inf at the start.

    >>> plan(np.zeros((1, 3), dtype=bool), (0, 2), (0, 0))
    array([[0., 2.],
           [0., 1.],
           [0., 0.]])
    """
    occ = np.asarray(occupied, dtype=bool)
    dist = distance_transform(occ, goal)
    if not np.isfinite(dist[start]):
        return None
    path = [(int(start[0]), int(start[1]))]
    while path[-1] != (int(goal[0]), int(goal[1])):
        r, c = path[-1]
        # the neighbour through which the remaining distance is shortest
        rr, cc, _ = min(_neighbours(occ, r, c), key=lambda n: dist[n[0], n[1]] + n[2])
        path.append((rr, cc))
    return np.array(path, dtype=np.float64)
