"""Mobile robots: distance transform vs scipy's Dijkstra, PRM build time, graph searches.

- The rows of issue 19, each with its scaling (three work sizes spanning 100x, fitted
  exponent): ``distance_transform`` on a 600 x 600 map with 25 % random obstacles (8-connected,
  one goal) against ``scipy.sparse.csgraph.dijkstra`` on the graph built beforehand (robotik
  builds whatever it needs inside the timed call; a fresh map every call, so nothing cached
  helps), target >= 1x; ``dijkstra`` on a random weighted graph of 3,000 nodes and 15,000
  directed edges (dict-of-dicts adjacency) against ``networkx.single_source_dijkstra``,
  target >= 2x.
- ``distance_transform`` on a 1000 x 1000 grid with 25 % random obstacles, against
  ``scipy.sparse.csgraph.dijkstra`` on the prebuilt 8-connected graph (the issue asks for
  at most 2x its time, i.e. a ratio >= 0.5). robotik's time includes building the graph.
- PRM with 1000 samples on a 500 x 500 map: under 2 s (absolute target).
- ``dijkstra`` on a topological map (dict of dicts) against networkx.
- Where ``roboticstoolbox`` is importable (it is not a dependency): its
  ``DistanceTransformPlanner`` on the same grid (the issue asks for >= 20x), which computes
  the ``corner_cutting=True`` field.
"""

from __future__ import annotations

import networkx as nx
import numpy as np
from scipy.sparse.csgraph import dijkstra as csgraph_dijkstra

from benchmarks._harness import Case
from robotik.mobile import PRM, OccupancyGrid, dijkstra, distance_transform, grid_graph


def _random_grid(n: int, fraction: float, seed: int) -> OccupancyGrid:
    rng = np.random.default_rng(seed)
    occ = rng.random((n, n)) < fraction
    occ[n // 2, n // 2] = False
    return OccupancyGrid(occ)


def _block_map(n: int, seed: int) -> OccupancyGrid:
    rng = np.random.default_rng(seed)
    occ = np.zeros((n, n), dtype=bool)
    for _ in range(n // 10):
        r, c = rng.integers(0, n - 10, size=2)
        h, w = rng.integers(3, n // 8, size=2)
        occ[r : r + h, c : c + w] = True
    return OccupancyGrid(occ)


def _random_graph(n_nodes: int, n_edges: int, seed: int) -> tuple[nx.DiGraph, dict]:
    """A random directed graph with uniform weights in [0.1, 10], and its dict of dicts."""
    rng = np.random.default_rng(seed)
    g = nx.gnm_random_graph(n_nodes, n_edges, seed=seed, directed=True)
    for u, v in g.edges:
        g[u][v]["weight"] = float(rng.uniform(0.1, 10.0))
    adjacency = {u: {v: d["weight"] for v, d in nbrs.items()} for u, nbrs in g.adj.items()}
    return g, adjacency


def _fresh_grid(occ: np.ndarray) -> OccupancyGrid:
    """A new map object each call: what a user's first call on a map pays."""
    return OccupancyGrid(occ)


def issue_cases(quick: bool) -> list[Case]:
    """The workloads of issue 19, exactly as written there."""
    side = 600
    occ = _random_grid(side, 0.25, seed=5).occupied
    goal = (side // 2, side // 2)
    prebuilt = grid_graph(OccupancyGrid(occ))
    index = goal[0] * side + goal[1]

    def transform_of_side(cells: int):
        s = round(cells ** 0.5)
        o = _random_grid(s, 0.25, seed=5).occupied
        return lambda: distance_transform(_fresh_grid(o), (s // 2, s // 2))

    g, adjacency = _random_graph(3000, 15000, seed=6)

    def dijkstra_of_edges(edges: int):
        _, adj = _random_graph(edges // 5, edges, seed=6)
        return lambda: dijkstra(adj, 0)

    return [
        Case(f"grid distance transform {side}x{side}, 25% obstacles, 8-connected",
             robotik=lambda: distance_transform(_fresh_grid(occ), goal),
             reference=lambda: csgraph_dijkstra(prebuilt, directed=True, indices=index),
             reference_name="scipy csgraph.dijkstra, graph built beforehand", target=1.0,
             note="robotik's time includes everything a first call on a new map pays",
             scaling=transform_of_side, sizes=(3600, 36100, 360000), size_unit="cells"),
        Case("dijkstra weighted graph, 3000 nodes / 15000 edges (dict of dicts)",
             robotik=lambda: dijkstra(adjacency, 0),
             reference=lambda: nx.single_source_dijkstra(g, 0),
             reference_name="networkx single_source_dijkstra", target=2.0,
             scaling=dijkstra_of_edges, sizes=(1500, 15000, 150000), size_unit="edges"),
    ]


def make_cases(quick: bool) -> list[Case]:
    cases = issue_cases(quick)
    n = 400 if quick else 1000
    grid = _random_grid(n, 0.25, seed=1)
    goal = (n // 2, n // 2)
    graph = grid_graph(grid)
    index = goal[0] * n + goal[1]

    side = 500
    prm_map = _block_map(side, seed=2)

    rng = np.random.default_rng(3)
    g = nx.gnm_random_graph(2000, 10000, seed=3, directed=True)
    for u, v in g.edges:
        g[u][v]["weight"] = float(rng.uniform(0.1, 10.0))
    adjacency = {u: {v: d["weight"] for v, d in nbrs.items()} for u, nbrs in g.adj.items()}

    cases += [
        Case(f"distance_transform {n}x{n}, 25% obstacles",
             robotik=lambda: distance_transform(grid, goal),
             reference=lambda: csgraph_dijkstra(graph, directed=True, indices=index),
             reference_name="scipy dijkstra, prebuilt graph", target=0.5,
             note="robotik builds the graph inside the call"),
        Case(f"PRM build, 1000 samples, {side}x{side}",
             robotik=lambda: PRM(prm_map, 1000, rng=np.random.default_rng(4)),
             max_seconds=2.0),
        Case("dijkstra, 2000 nodes / 10000 edges",
             robotik=lambda: dijkstra(adjacency, 0),
             reference=lambda: nx.single_source_dijkstra(g, 0),
             reference_name="networkx single_source_dijkstra", target=None),
    ]
    try:
        import roboticstoolbox as rtb
    except ImportError:
        return cases
    planner = rtb.DistanceTransformPlanner(grid.occupied.astype(int), distance="euclidean")
    cases.append(Case(f"distance_transform {n}x{n}, corner cutting",
                      robotik=lambda: distance_transform(grid, goal, corner_cutting=True),
                      reference=lambda: planner.plan(goal=goal),
                      reference_name="Robotics Toolbox DistanceTransformPlanner", target=20.0))
    return cases
