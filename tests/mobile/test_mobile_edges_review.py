"""Second review pass of the mobile planners (the first is test_planner_edges.py): huge
inflation radii and coordinates, image thresholds, exact path lengths, a grid that cannot be
edited in place, heuristics that are not numbers; and cross-checks of the distance transform
with scipy.sparse.csgraph, of the graph searches with networkx, and of the planners' edges
(unreachable goals, goals on a border, seeds, start == goal, non-unit resolution)."""

from __future__ import annotations

import itertools
import math
import warnings

import networkx as nx
import numpy as np
import pytest
from scipy.ndimage import label
from scipy.sparse.csgraph import dijkstra as csgraph_dijkstra

from robotik.errors import NoPathFoundError
from robotik.mobile import (
    PRM,
    RRT,
    OccupancyGrid,
    astar,
    bug1,
    bug2,
    dijkstra,
    distance_transform,
    distance_transform_path,
    grid_graph,
    load_map,
    shortest_path,
)


# ---------------------------------------------------------------- fixes
def _inflate_by_brute_force(occ: np.ndarray, radius: float) -> np.ndarray:
    """Occupied where a cell's square is closer than ``radius`` to an occupied square or to
    the outside (the squares of side 1 at integer offset d are max(|d| - 1, 0) apart)."""
    n_rows, n_cols = occ.shape
    pad = int(radius) + 2
    obstacles = np.argwhere(np.pad(occ, pad, constant_values=True)) - pad
    out = occ.copy()
    for r, c in itertools.product(range(n_rows), range(n_cols)):
        gap_r = np.maximum(np.abs(obstacles[:, 0] - r) - 1, 0)
        gap_c = np.maximum(np.abs(obstacles[:, 1] - c) - 1, 0)
        out[r, c] |= bool((np.hypot(gap_r, gap_c) < radius).any())
    return out


def test_inflate_by_a_huge_radius_is_all_occupied_without_a_huge_structure():
    # before: inflate(1e9) built a (2e9)^2 structuring element (the process was killed for
    # memory); every cell of this 7 x 9 map is at most 3 cells from the outside
    occ = np.zeros((7, 9), bool)
    occ[1, 6] = True
    grid = OccupancyGrid(occ, resolution=0.25, origin=(1.0, -2.0))
    for radius in (1e9, 1e300, 3.0000001, 50.0):
        grown = grid.inflate(radius)
        assert grown.occupied.all() and grown.shape == (7, 9)
        assert grown.resolution == 0.25 and grown.origin.tolist() == [1.0, -2.0]
    # at and below the bound, the exact rule (the centre row at 3 cells from the outside)
    for radius in (3.0, 2.5, 1.5, 0.7):
        np.testing.assert_array_equal(grid.inflate(radius).occupied,
                                      _inflate_by_brute_force(occ, radius))
    empty = OccupancyGrid(np.zeros((7, 9), bool))
    assert np.argwhere(empty.inflate(3.0).free).tolist() == [[3, 3], [3, 4], [3, 5]]
    assert empty.inflate(3.0 + 1e-12).occupied.all()
    # a 1 x n map: every cell touches the outside, any radius > 0 fills it
    assert OccupancyGrid(np.zeros((1, 5), bool)).inflate(1e-9).occupied.all()


def test_cell_from_world_beyond_int64_is_refused_not_wrapped_round():
    grid = OccupancyGrid(np.zeros((3, 4), bool), resolution=0.5, origin=(1.0, 2.0))
    # before: x = 1e300 gave column -2^63 (wrapped round, the opposite side), with a warning
    with pytest.raises(ValueError, match=r"cells fit in int64 .* got \[1e\+300, 2.0\] at "
                                         r"resolution 0.5"):
        grid.cell_from_world([1e300, 2.0])
    with pytest.raises(ValueError, match=r"got \[0.0, -1e\+19\]"):
        grid.cell_from_world([[1.0, 2.0], [0.0, -1e19]])
    # 2^60 cells out is fine, and exact
    far = grid.cell_from_world([[1.0 + 0.5 * 2.0**60, 2.0], [1.0, 2.0 - 0.5 * 2.0**60]])
    assert far.tolist() == [[0, 2**60], [-(2**60), 0]]
    assert not grid.contains_cell(far).any()
    # to_ascii rounds a path to cells too: a huge position is simply not marked, no warning
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert grid.to_ascii([[1e300, 0.0], [0.0, 0.0], [1.0, -1e300]]) == "....\n....\n*..."


def test_from_image_grey_rgb_pixel_at_the_threshold_is_free_like_a_grey_image(tmp_path):
    from PIL import Image  # (pillow is a test extra: a missing one must fail, not skip)

    levels = np.arange(256, dtype=np.uint8).reshape(16, 16)
    files = {}
    for name, pixels in (("grey", levels), ("rgb", np.stack([levels] * 3, axis=-1))):
        for ext in ("bmp", "png", "tif"):  # BMP and TIFF come back as uint8, PNG as float32
            files[name, ext] = tmp_path / f"{name}.{ext}"
            Image.fromarray(pixels).save(files[name, ext])
    # before: an RGB BMP/TIFF pixel (k, k, k) averaged to just below k/255 for 32 of the
    # 256 levels (k = 11, 15, 22, ...), so at threshold=k/255 it was occupied, the grey
    # pixel free
    for k in (11, 15, 22, 0, 128, 255):
        row, col = 15 - k // 16, k % 16  # the top pixel row is the top grid row
        for key, file in files.items():
            occupied = OccupancyGrid.from_image(file, threshold=k / 255).occupied
            assert not occupied[row, col], (key, k)
            assert occupied.sum() == k, (key, k)  # exactly the levels below k
    for key, file in files.items():
        flips = [k for k in range(256)
                 if OccupancyGrid.from_image(file, threshold=k / 255).occupied[
                     15 - k // 16, k % 16]]
        assert flips == [], key
    # a colour pixel: the mean of its channels, summed exactly
    Image.fromarray(np.array([[[30, 60, 90], [255, 255, 255]]], np.uint8)).save(
        tmp_path / "colour.bmp")
    assert OccupancyGrid.from_image(tmp_path / "colour.bmp",
                                    threshold=60 / 255).occupied.tolist() == [[False, False]]
    assert OccupancyGrid.from_image(tmp_path / "colour.bmp",
                                    threshold=np.nextafter(60 / 255, 1)).occupied.tolist() \
        == [[True, False]]


def test_distance_transform_path_length_is_exactly_the_cost_to_goal():
    grid = OccupancyGrid(np.zeros((4, 6), bool), resolution=0.1)
    D = distance_transform(grid, (0, 0))
    path = distance_transform_path(grid, (3, 4), (0, 0), distances=D)
    # before: the polyline sum 5.242640687119286, one unit in the last place above D(start)
    assert D[3, 4] == 5.242640687119285
    assert path.length == D[3, 4] == path.stats["cost_to_goal"]
    assert path.stats["world_length"] == D[3, 4] * 0.1
    assert path.length == pytest.approx(np.hypot(*np.diff(path.cells, axis=0).T).sum(),
                                        rel=1e-15)
    # every start of an open map and of a map with walls
    occ = np.zeros((6, 7), bool)
    occ[1:5, 3] = True
    for g in (OccupancyGrid(np.zeros((5, 5), bool)), OccupancyGrid(occ)):
        for cc in (False, True):
            D = distance_transform(g, (0, 0), corner_cutting=cc)
            for s in map(tuple, np.argwhere(g.free).tolist()):
                p = distance_transform_path(g, s, (0, 0), corner_cutting=cc, distances=D)
                assert p.length == D[s]


def test_rrt_world_length_is_exactly_the_sum_of_the_arc_lengths():
    rounded = 0
    for res, seed in itertools.product((0.1, 0.3), range(12)):
        grid = OccupancyGrid(np.zeros((20, 20), bool), resolution=res, origin=(0.3, -0.7))
        rrt = RRT(grid, None, step=3 * res, max_iterations=2000, goal_tolerance=res / 2,
                  rng=seed)
        start, goal = grid.world_from_grid([1.0, 1.0]), grid.world_from_grid([12.0, 15.0])
        path = rrt.plan([*start, 0.0], [*goal, 0.0])
        total = float(path.arc_lengths.sum())
        # before: world_length was (total / res) * res, off in the last place for some seeds
        rounded += (total / res) * res != total
        assert path.stats["world_length"] == total
        assert path.length == total / res
        np.testing.assert_allclose(path.points, grid.world_from_grid(path.cells), atol=1e-14)
        np.testing.assert_allclose(path.points[[0, -1]], [start, goal], atol=1e-12)
    assert rounded >= 2  # the cases where the old value was wrong do occur here


def test_a_grid_cannot_be_edited_in_place():
    user = np.zeros((3, 4), bool)
    grid = OccupancyGrid(user, resolution=0.5, origin=(1.0, 2.0))
    prm = PRM(grid, 30, rng=1)
    user[1, 1] = True  # the caller's array is copied
    assert not grid.occupied.any()
    # before: the read-only copy owned its memory, so setflags(write=True) made it writeable
    # again and an edit changed the "frozen" grid under the PRM built on it
    for array in (grid.occupied, grid.origin):
        assert not array.flags.writeable and array.flags.aligned
        with pytest.raises(ValueError, match="WRITEABLE"):
            array.setflags(write=True)
        with pytest.raises(ValueError, match="read-only"):
            array[0] = 1
    assert prm.grid.occupied.sum() == 0 and prm.grid.origin.tolist() == [1.0, 2.0]
    # a grid built from another grid's array, or from a view, is equal
    again = OccupancyGrid(grid.occupied[:, ::-1], origin=grid.origin)
    np.testing.assert_array_equal(again.occupied, grid.occupied)
    assert again.occupied.dtype == bool and again.origin.dtype == np.float64
    assert repr(again) == "OccupancyGrid(shape=(3, 4), resolution=1, origin=(1, 2), free cells=12)"


@pytest.mark.parametrize("value", ["3", b"3", None, [1.0, 2.0], float("nan")])
def test_astar_refuses_a_heuristic_value_that_is_not_a_number(value):
    roads = {"A": {"B": 1.0}, "B": {"C": 1.0}}
    # before: "3" was read as 3.0 (text weights are refused), None raised a bare TypeError
    with pytest.raises(ValueError, match=r"Expected heuristic\('A', 'C'\) to be a number, got "):
        astar(roads, "A", "C", lambda u, t: value)
    assert astar(roads, "A", "C", lambda u, t: np.float32(0.5)) == ["A", "B", "C"]
    assert astar(roads, "A", "C", lambda u, t: math.inf if u == "B" else 0) == ["A", "B", "C"]


# ---------------------------------------------------------------- cross-checks
def test_distance_transform_equals_scipy_csgraph_on_grid_graph_and_multi_goal_minimum():
    rng = np.random.default_rng(11)
    for _ in range(60):
        shape = tuple(rng.integers(1, 13, size=2).tolist())
        occ = rng.random(shape) < 0.3
        free = np.argwhere(~occ)
        if len(free) < 2:
            continue
        grid = OccupancyGrid(occ, resolution=0.3, origin=(-2.0, 5.0))  # placement irrelevant
        goals = free[rng.choice(len(free), size=2, replace=False)]
        for cc in (False, True):
            graph = grid_graph(grid, corner_cutting=cc)
            assert (graph != graph.T).nnz == 0
            index = goals[:, 0] * shape[1] + goals[:, 1]
            ref = csgraph_dijkstra(graph, directed=True, indices=index)
            fields = [distance_transform(grid, tuple(g.tolist()), corner_cutting=cc)
                      for g in goals]
            for field, row in zip(fields, ref, strict=True):
                np.testing.assert_array_equal(field.ravel(), row)  # bit for bit
                assert np.isinf(field[occ]).all()
            # several goals: the elementwise minimum is scipy's multi-source search
            multi = csgraph_dijkstra(graph, directed=True, indices=index, min_only=True)
            np.testing.assert_array_equal(np.minimum(*fields).ravel(), multi)
            # an unreachable free cell is inf, and its path search says why
            lonely = np.isinf(fields[0]) & ~occ
            if lonely.any():
                s = tuple(np.argwhere(lonely)[0].tolist())
                with pytest.raises(NoPathFoundError, match="is not connected"):
                    distance_transform_path(grid, s, tuple(goals[0].tolist()),
                                            corner_cutting=cc)
    grid = OccupancyGrid.from_ascii("..\n#.")
    with pytest.raises(ValueError, match=r"goal cell \(0, 0\) lies inside an obstacle"):
        distance_transform(grid, (0, 0))
    with pytest.raises(ValueError, match=r"goal with shape \(2,\), got shape \(2, 2\)"):
        distance_transform(grid, [[1, 0], [1, 1]])


def test_graph_searches_equal_networkx_with_ties_zero_weights_and_self_loops():
    rng = np.random.default_rng(5)
    for _ in range(40):
        n = int(rng.integers(2, 30))
        g = nx.gnm_random_graph(n, int(rng.integers(0, 4 * n)), seed=int(rng.integers(1e6)),
                                directed=True)
        for u, v in g.edges:  # few distinct weights: many ties; zeros too
            g[u][v]["weight"] = float(rng.choice([0.0, 1.0, 2.0, 0.5]))
        g.add_edge(0, 0, weight=0.0)  # a self-loop
        mapping = {u: {v: d["weight"] for v, d in nbrs.items()} for u, nbrs in g.adj.items()}
        ref = nx.single_source_dijkstra_path_length(g, 0)
        for graph in (g, mapping):
            dist, prev = dijkstra(graph, 0)
            assert {v: d for v, d in dist.items() if math.isfinite(d)} == ref
            assert all(prev[v] is None for v, d in dist.items() if math.isinf(d))
            for target in g.nodes:
                if target not in ref:
                    for search in (shortest_path, astar):
                        with pytest.raises(NoPathFoundError, match="not connected"):
                            search(graph, 0, target)
                    continue
                for path in (shortest_path(graph, 0, target), astar(graph, 0, target)):
                    assert path[0] == 0 and path[-1] == target
                    assert sum(g[a][b]["weight"] for a, b in itertools.pairwise(path)) \
                        == ref[target]
    with pytest.raises(ValueError, match=r"target 'Z' is not a node"):
        shortest_path({"A": {"B": 1}}, "A", "Z")
    with pytest.raises(ValueError, match=r"source 'Z' is not a node"):
        astar({"A": {"B": 1}}, "Z", "A")
    with pytest.raises(ValueError, match=r"got -1.0 on edge 'A' -> 'A'"):
        dijkstra({"A": {"A": -1}}, "A")
    # an infinite weight is no edge (networkx reports a path of length inf)
    dist, prev = dijkstra({"A": {"B": math.inf}}, "A")
    assert dist == {"A": 0.0, "B": math.inf} and prev["B"] is None
    with pytest.raises(NoPathFoundError):
        shortest_path({"A": {"B": math.inf}}, "A", "B")


@pytest.mark.parametrize("bug", [bug1, bug2])
def test_bug_stops_on_an_enclosed_goal_and_reaches_goals_on_a_border(bug):
    rooms = load_map("rooms")
    with pytest.raises(NoPathFoundError, match="unreachable"):
        bug(rooms, (2, 2), (9, 36))  # inside the closed box
    with pytest.raises(NoPathFoundError, match="unreachable"):
        bug(rooms, (9, 37), (2, 2))  # from inside the box out
    path = bug(rooms, (9, 36), (10, 37))
    assert path.cells[[0, -1]].tolist() == [[9, 36], [10, 37]]
    # goals on the map border and against an obstacle, behind a wall touching the border
    occ = np.zeros((6, 9), bool)
    occ[0:5, 4] = True
    grid = OccupancyGrid(occ)
    for start, goal in (((0, 0), (0, 8)), ((0, 8), (0, 0)), ((2, 3), (2, 5)), ((5, 0), (0, 5))):
        path = bug(grid, start, goal)
        cells = path.cells
        assert cells[[0, -1]].tolist() == [list(start), list(goal)]
        assert not occ[cells[:, 0], cells[:, 1]].any()
        assert (np.abs(np.diff(cells, axis=0)).sum(axis=1) == 1).all()
        assert path.length == len(cells) - 1
    occ[5, 4] = True  # now the wall cuts the map in two
    components = label(~occ)[0]
    assert components[0, 0] != components[0, 8]
    with pytest.raises(NoPathFoundError, match="unreachable"):
        bug(OccupancyGrid(occ), (0, 0), (0, 8))


def test_prm_and_rrt_seeds_start_equals_goal_and_goals_in_obstacles():
    grid = OccupancyGrid.from_ascii("..........\n....##....\n....##....\n..........",
                                    resolution=0.5, origin=(-1.0, 3.0))
    a = PRM(grid, 40, rng=3).plan((0, 0), (3, 9))
    b = PRM(grid, 40, rng=np.random.default_rng(3)).plan((0, 0), (3, 9))
    np.testing.assert_array_equal(a.cells, b.cells)
    assert a.stats["world_length"] == a.length * 0.5
    prm = PRM(grid, 40, rng=3)
    same = prm.plan((1.2, 2.0), (1.2, 2.0))
    assert same.cells.tolist() == [[1.2, 2.0], [1.2, 2.0]] and same.length == 0.0
    for goal in ((1, 4), (1.5, 4.5), (0.5, 3.6)):  # inside, on a corner, on the border
        with pytest.raises(ValueError, match=r"goal .* obstacle"):
            prm.plan((0, 0), goal)
    with pytest.raises(ValueError, match="outside the map"):
        prm.plan((0, 0), (3.5, 0))  # on the map border
    world = grid.world_from_grid
    start, goal = [*world([0.0, 0.0]), 0.0], [*world([3.0, 9.0]), 0.0]
    trees = []
    for seed in (4, np.random.default_rng(4)):
        rrt = RRT(grid, None, step=1.0, max_iterations=3000, goal_tolerance=0.2, rng=seed)
        rrt.plan(start, goal)
        trees.append(rrt.tree)
    np.testing.assert_array_equal(trees[0].poses, trees[1].poses)
    rrt = RRT(grid, None, step=1.0, max_iterations=10, goal_tolerance=0.2, rng=4)
    same = rrt.plan(start, start)
    assert same.length == 0.0 and same.stats["iterations"] == 0
    np.testing.assert_array_equal(same.poses, [start, start])
    with pytest.raises(ValueError, match=r"goal_pose \[1.0, 3.5\] lies inside"):
        rrt.plan(start, [*world([1.0, 4.0]), 0.0])


def test_world_and_cell_conversion_with_non_unit_resolution_and_offset_origin():
    grid = OccupancyGrid(np.zeros((4, 5), bool), resolution=0.3, origin=(-1.7, 0.4))
    cells = np.array([[r, c] for r in range(-2, 6) for c in range(-2, 7)])
    points = grid.world_from_grid(cells)
    np.testing.assert_allclose(points[:, 0], -1.7 + 0.3 * cells[:, 1])
    np.testing.assert_allclose(points[:, 1], 0.4 + 0.3 * cells[:, 0])
    np.testing.assert_array_equal(grid.cell_from_world(points), cells)
    np.testing.assert_allclose(grid.grid_from_world(points), cells, atol=1e-13)
    # half a cell up and right: the border goes to the larger index, one float below stays
    border = points + 0.15
    exact = grid.cell_from_world(border)
    below = grid.cell_from_world(np.nextafter(border, -np.inf))
    assert np.all((exact == cells) | (exact == cells + 1))
    assert np.all((below == cells) | (below == exact))
    np.testing.assert_array_equal(grid.contains_cell(cells),
                                  (cells[:, 0] >= 0) & (cells[:, 0] < 4)
                                  & (cells[:, 1] >= 0) & (cells[:, 1] < 5))
