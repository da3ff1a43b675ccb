"""Edge cases of the mobile planners: bad weights, bad distance fields, segments and arcs far
outside the map, and cross-checks at the edges (1 x N maps, borders, zero weights, seeds)."""

from __future__ import annotations

import itertools
import math
import time
from fractions import Fraction

import networkx as nx
import numpy as np
import pytest
from scipy.ndimage import label

from robotik.errors import NoPathFoundError
from robotik.mobile import (
    PRM,
    RRT,
    OccupancyGrid,
    arc_poses,
    astar,
    bug1,
    bug2,
    dijkstra,
    distance_transform,
    distance_transform_path,
    shortest_path,
)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20240611)


# ---------------------------------------------------------------- graph search: weights
def test_astar_refuses_a_negative_edge_the_search_never_relaxes():
    # A* settles B at cost 10 before it relaxes D -> B; the true shortest A-C-D-B costs -89
    roads = {"A": {"B": 10, "C": 5}, "C": {"D": 6}, "D": {"B": -100}}
    with pytest.raises(ValueError, match=r"edge weights >= 0, got -100.0 on edge 'D' -> 'B'"):
        astar(roads, "A", "B")
    with pytest.raises(ValueError, match=r"got -100.0 on edge 'D' -> 'B'"):
        astar(roads, "A", "B", lambda u, t: 0.0)
    g = nx.DiGraph()
    g.add_weighted_edges_from([("A", "B", 10), ("A", "C", 5), ("C", "D", 6), ("D", "B", -100)])
    with pytest.raises(ValueError, match=r"got -100.0 on edge 'D' -> 'B'"):
        astar(g, "A", "B")
    with pytest.raises(ValueError, match=r"got -100.0 on edge 'D' -> 'B'"):
        astar(g, "A", "B", weight=lambda u, v, d: d["weight"])
    # the same graph with the edge repaired by hand gives networkx's answer
    roads["D"]["B"] = 1
    assert astar(roads, "A", "B") == ["A", "B"]
    assert shortest_path(roads, "A", "B") == nx.shortest_path(
        nx.DiGraph({u: {v: {"weight": w} for v, w in n.items()} for u, n in roads.items()}),
        "A", "B", weight="weight")


@pytest.mark.parametrize("graph", [{1: {2: "3"}}, {1: {2: 1.0, 3: "3"}, 3: {2: 0.5}},
                                   {1: {2: b"3"}}])
def test_text_weights_are_refused_not_read_as_numbers(graph):
    # before: dijkstra read "3" as 3.0, astar raised a bare TypeError from a comparison
    with pytest.raises(ValueError, match=r"Expected edge weights to be numbers, got b?'3' on "
                                         r"edge 1 -> [23]"):
        dijkstra(graph, 1)
    with pytest.raises(ValueError, match=r"to be numbers, got b?'3' on edge 1 -> [23]"):
        shortest_path(graph, 1, 2)
    with pytest.raises(ValueError, match=r"to be numbers, got b?'3' on edge 1 -> [23]"):
        astar(graph, 1, 2)


def test_number_types_and_zero_weights_and_self_loops_equal_networkx():
    graph = {0: {0: 0.0, 1: Fraction(1, 2), 2: 2}, 1: {1: 3.0, 2: np.float32(0.25), 3: 0},
             2: {3: True, 0: 0.0}, 3: {}, 4: {0: 1.0}}
    g = nx.DiGraph()
    for u, nbrs in graph.items():
        g.add_node(u)
        for v, w in nbrs.items():
            g.add_edge(u, v, weight=float(w))
    dist, prev = dijkstra(graph, 0)
    ref = nx.single_source_dijkstra_path_length(g, 0)
    assert dist == {0: 0.0, 1: 0.5, 2: 0.75, 3: 0.5, 4: math.inf}
    assert {v: d for v, d in dist.items() if math.isfinite(d)} == ref
    assert prev[4] is None and prev[0] is None
    for target in (1, 2, 3):
        for path in (shortest_path(graph, 0, target), astar(graph, 0, target),
                     astar(graph, 0, target, lambda u, t: 0.0)):
            assert path[0] == 0 and path[-1] == target
            assert sum(float(graph[a][b]) for a, b in itertools.pairwise(path)) == ref[target]
    with pytest.raises(NoPathFoundError, match="No path from 0 to 4"):
        astar(graph, 0, 4)


# ---------------------------------------------------------------- distance transform
def test_distance_transform_path_refuses_negative_distances():
    grid = OccupancyGrid(np.zeros((2, 5), bool))
    D = distance_transform(grid, (0, 4))
    bad = D.copy()
    bad[0, 0] = -np.inf  # before: NoPathFoundError "start is not connected to the goal"
    with pytest.raises(ValueError, match=r"distances >= 0 .* got -inf at cell \(0, 0\)"):
        distance_transform_path(grid, (0, 0), (0, 4), distances=bad)
    bad = D.copy()
    bad[1, 2] = -1.0  # off the way down: before it was used without a word
    with pytest.raises(ValueError, match=r"distances >= 0 .* got -1.0 at cell \(1, 2\)"):
        distance_transform_path(grid, (0, 0), (0, 4), distances=bad)
    bad[1, 2] = np.nan
    with pytest.raises(ValueError, match="without NaN"):
        distance_transform_path(grid, (0, 0), (0, 4), distances=bad)
    path = distance_transform_path(grid, (0, 0), (0, 4), distances=D)
    assert path.cells.tolist() == [[0, 0], [0, 1], [0, 2], [0, 3], [0, 4]]
    assert path.length == 4.0


def _networkx_grid(occ: np.ndarray, corner_cutting: bool) -> nx.Graph:
    g = nx.Graph()
    n_rows, n_cols = occ.shape
    for r, c in np.argwhere(~occ).tolist():
        g.add_node((r, c))
        for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
            q = (r + dr, c + dc)
            if not (0 <= q[0] < n_rows and 0 <= q[1] < n_cols) or occ[q]:
                continue
            if dr and dc and not corner_cutting and (occ[r + dr, c] or occ[r, c + dc]):
                continue
            g.add_edge((r, c), q, weight=math.sqrt(2.0) if dr and dc else 1.0)
    return g


@pytest.mark.parametrize("corner_cutting", [False, True])
def test_distance_transform_equals_networkx_exactly_on_thin_and_random_maps(rng,
                                                                           corner_cutting):
    maps = [np.zeros((1, 7), bool), np.zeros((7, 1), bool), np.array([[0, 1, 0, 0]], bool),
            np.zeros((1, 1), bool)]
    maps += [rng.random(tuple(rng.integers(1, 9, size=2))) < 0.35 for _ in range(40)]
    for occ in maps:
        free = np.argwhere(~occ)
        if len(free) == 0:
            continue
        goal = tuple(free[-1].tolist())  # the last free cell: often on the border
        D = distance_transform(OccupancyGrid(occ), goal, corner_cutting=corner_cutting)
        lengths = nx.single_source_dijkstra_path_length(_networkx_grid(occ, corner_cutting),
                                                        goal)
        ref = np.full(occ.shape, np.inf)
        for cell, d in lengths.items():
            ref[cell] = d
        np.testing.assert_array_equal(D, ref)
    D = distance_transform(OccupancyGrid(np.array([[0, 1, 0, 0]], bool)), (0, 3))
    np.testing.assert_array_equal(D, [[np.inf, np.inf, 1.0, 0.0]])
    with pytest.raises(NoPathFoundError, match=r"start \(0, 0\) is not connected"):
        distance_transform_path(OccupancyGrid(np.array([[0, 1, 0, 0]], bool)), (0, 0), (0, 3))


# ---------------------------------------------------------------- segments and arcs outside
def test_segment_free_far_outside_the_map_is_false_without_enumerating_cells():
    grid = OccupancyGrid(np.zeros((3, 3), bool))
    # before: 1e11 raised MemoryError (745 GiB), 1e300 "negative dimensions are not allowed",
    # and a segment to col 1e8 took about a minute to say False
    far = [[0.0, 1e11], [1e300, 1e300], [-1e300, 0.0], [0.0, 1e8]]
    start = time.perf_counter()
    np.testing.assert_array_equal(grid.segment_free([[0.0, 0.0]] * 4, far), [False] * 4)
    assert time.perf_counter() - start < 5.0
    # on the border counts as outside; just inside is free
    np.testing.assert_array_equal(
        grid.segment_free([[0.0, 0.0]] * 4, [[2.5, 0.0], [0.0, -0.5], [2.4, 2.4], [-0.4, 1]]),
        [False, False, True, True])
    assert grid.segment_free(np.zeros((0, 2)), np.zeros((0, 2))).shape == (0,)
    assert grid.segment_free(np.zeros((2, 0, 2)), np.zeros((1, 2))).shape == (2, 0)


def test_rrt_edge_free_of_many_laps_and_huge_radii_is_decided_at_once():
    grid = OccupancyGrid(np.zeros((9, 9), bool))
    rrt = RRT(grid, None, step=1.0, max_iterations=10, goal_tolerance=0.5)
    start = time.perf_counter()
    # a circle of radius 2 around (x, y) = (6, 2) inside the map: free however many laps
    # (before: 1e6 m took about 40 s, 1e7 m did not finish in minutes)
    for distance in (4 * np.pi, 1e6, 1e9):
        assert rrt.edge_free([4.0, 2.0, np.pi / 2], -0.5, distance)
    # radius 2.5 around (6.5, 1.5) reaches y = -1: outside the map
    assert not rrt.edge_free([4.0, 1.5, np.pi / 2], -0.4, 1e9)
    assert not rrt.edge_free([4.0, 1.5, np.pi / 2], -0.4, 2 * np.pi)
    # a radius of 1e12 m (1e12 cells): its arc leaves the map long before its end
    assert not rrt.edge_free([1.0, 1.0, 0.0], 1e-12, 1e9)
    assert time.perf_counter() - start < 5.0
    # one lap and one lap plus a bit touch the same cells
    small = OccupancyGrid.from_ascii(".....\n.....\n..#..\n.....\n.....")
    rrt = RRT(small, None, step=1.0, max_iterations=10, goal_tolerance=0.5)
    for y0 in (0.0, 0.5, 1.0):
        one = rrt.edge_free([2.0, y0, 0.0], 0.5, 2 * np.pi * 2)
        assert rrt.edge_free([2.0, y0, 0.0], 0.5, 2 * np.pi * 2 * 7.3) == one


# ---------------------------------------------------------------- sampling planners
def _dense_free(grid: OccupancyGrid, a: np.ndarray, b: np.ndarray) -> bool:
    t = np.linspace(0.0, 1.0, 4001)[:, None]
    return bool(grid.is_free(a + (b - a) * t).all())


def test_prm_and_rrt_paths_are_collision_free_by_fine_sampling_and_reproducible():
    occ = np.zeros((12, 16), bool)
    occ[0:9, 5] = True  # a wall from the bottom border
    occ[3:12, 10] = True  # a wall from the top border
    grid = OccupancyGrid(occ, resolution=0.25, origin=(-1.0, 2.0))
    start, goal = np.array([1.0, 1.0]), np.array([10.0, 14.0])
    paths = [PRM(grid, 150, rng=np.random.default_rng(7)).plan(start, goal) for _ in range(2)]
    np.testing.assert_array_equal(paths[0].cells, paths[1].cells)
    cells = paths[0].cells
    np.testing.assert_array_equal(cells[[0, -1]], [start, goal])
    assert all(_dense_free(grid, a, b) for a, b in itertools.pairwise(cells))
    assert paths[0].length == pytest.approx(np.hypot(*np.diff(cells, axis=0).T).sum(), 1e-12)
    np.testing.assert_allclose(paths[0].points, grid.world_from_grid(cells))

    trees = []
    for _ in range(2):
        rrt = RRT(grid, None, step=0.5, max_iterations=4000, goal_tolerance=0.25,
                  rng=np.random.default_rng(3))
        path = rrt.plan([*grid.world_from_grid(start), 0.0], [*grid.world_from_grid(goal), 0.0])
        trees.append(rrt.tree)
    np.testing.assert_array_equal(trees[0].poses, trees[1].poses)
    p = grid.grid_from_world(path.poses[:, :2])
    assert all(_dense_free(grid, a, b) for a, b in itertools.pairwise(p))
    np.testing.assert_allclose(path.poses[-1, :2], grid.world_from_grid(goal))
    assert path.length * 0.25 == pytest.approx(path.arc_lengths.sum(), 1e-12)

    rrt = RRT(grid, None, step=0.5, max_iterations=25, goal_tolerance=0.25, goal_bias=0.0,
              rng=np.random.default_rng(3))
    with pytest.raises(NoPathFoundError, match="within max_iterations=25"):
        rrt.plan([*grid.world_from_grid(start), 0.0], [*grid.world_from_grid(goal), 0.0])
    assert rrt.tree is not None and len(rrt.tree) <= 26
    # every arc of a car-like tree is free too, sampled finely along the true arc
    from robotik.vehicles import Bicycle

    car = RRT(grid, Bicycle(wheelbase=0.3, max_steer=0.6), step=0.5, max_iterations=300,
              goal_tolerance=0.25, rng=np.random.default_rng(5))
    try:  # reached or not, the tree it grew is checked
        car.plan([*grid.world_from_grid(start), 0.0], [*grid.world_from_grid(goal), 0.0])
    except NoPathFoundError:
        pass
    tree = car.tree
    assert tree is not None and len(tree) > 10
    for i in range(1, len(tree)):
        s = np.linspace(0.0, tree.arc_lengths[i], 2001)
        xy = arc_poses(tree.poses[tree.parents[i]], tree.curvatures[i], s)[:, :2]
        assert grid.is_free(grid.grid_from_world(xy)).all()


# ---------------------------------------------------------------- Bug and coordinates
@pytest.mark.parametrize("bug", [bug1, bug2])
def test_bug_on_obstacles_touching_the_border_gives_valid_traces(bug, rng):
    for _ in range(150):
        shape = tuple(rng.integers(1, 14, size=2))
        occ = rng.random(shape) < 0.4
        occ[0, :] |= rng.random(shape[1]) < 0.5  # obstacles on the border
        free = np.argwhere(~occ)
        if len(free) == 0:
            continue
        s, g = (tuple(free[i].tolist()) for i in rng.integers(len(free), size=2))
        components = label(~occ)[0]
        try:
            path = bug(OccupancyGrid(occ), s, g)
        except NoPathFoundError:
            assert components[s] != components[g]
            continue
        assert components[s] == components[g]
        cells = path.cells
        assert tuple(cells[0].tolist()) == s and tuple(cells[-1].tolist()) == g
        assert not occ[cells[:, 0], cells[:, 1]].any()
        steps = np.abs(np.diff(cells, axis=0)).sum(axis=1)
        assert np.all(steps == 1) or (s == g and steps.tolist() == [0])
        assert path.length == (len(cells) - 1 if s != g else 0)


def test_cell_from_world_on_exact_cell_borders_and_negative_coordinates():
    grid = OccupancyGrid(np.zeros((4, 4), bool), resolution=0.25, origin=(-1.0, -0.5))
    # x = -1 + 0.25 * (k + 1/2) is exact in binary: the border goes to the larger index
    x = -1.0 + 0.25 * (np.arange(-3, 4) + 0.5)
    cells = grid.cell_from_world(np.stack([x, np.full_like(x, -0.5)], axis=-1))
    np.testing.assert_array_equal(cells[:, 1], np.arange(-2, 5))
    np.testing.assert_array_equal(cells[:, 0], 0)
    below = np.nextafter(x, -np.inf)
    np.testing.assert_array_equal(
        grid.cell_from_world(np.stack([below, np.zeros_like(x)], axis=-1))[:, 1],
        np.arange(-3, 4))
    centres = grid.world_from_grid(np.array([[r, c] for r in range(4) for c in range(4)]))
    np.testing.assert_array_equal(grid.cell_from_world(centres),
                                  [[r, c] for r in range(4) for c in range(4)])
    assert grid.contains_cell(grid.cell_from_world([[-1.125, -0.5], [-0.125, 0.2]])).tolist() \
        == [True, False]
