"""Review: path costs that overflow float64, and positions far off the map.

Shortest-path sums of finite weights near 1e308 round to inf; robotik read that inf as "not
connected" (a silent wrong answer). networkx (the peer) returns the inf cost with the path;
robotik, where inf means unreachable, refuses with a ValueError naming the node instead.
"""

import math

import networkx as nx
import numpy as np
import pytest

from robotik.errors import NoPathFoundError
from robotik.mobile import OccupancyGrid, astar, dijkstra, shortest_path

pytestmark = pytest.mark.filterwarnings("error")  # no RuntimeWarning may escape

BIG = 1e308
OVERFLOW = r"path sums fit in float64: .* from source 'A' to node '{}' overflows to inf"


def _nx(graph):
    g = nx.DiGraph()
    for u, nbrs in graph.items():
        g.add_node(u)
        for v, w in nbrs.items():
            g.add_edge(u, v, weight=w)
    return g


CHAIN = {"A": {"B": BIG}, "B": {"C": BIG}, "C": {"D": 1.0}, "D": {}}


def test_the_peer_reaches_the_node_whose_cost_overflows():
    dist, paths = nx.single_source_dijkstra(_nx(CHAIN), "A")
    assert dist == {"A": 0, "B": BIG, "C": math.inf, "D": math.inf}
    assert paths["D"] == ["A", "B", "C", "D"]  # reachable: only its cost is not a float


@pytest.mark.parametrize("graph", [CHAIN, _nx(CHAIN)], ids=["dict", "networkx"])
def test_dijkstra_refuses_an_overflowed_distance(graph):
    # before: ({'A': 0.0, 'B': 1e308, 'C': inf, 'D': inf}, {..., 'C': None}): "unreachable"
    with pytest.raises(ValueError, match=OVERFLOW.format("C")):
        dijkstra(graph, "A")


@pytest.mark.parametrize("target", ["C", "D"])
@pytest.mark.parametrize("search", [
    lambda g, s, t: shortest_path(g, s, t),
    lambda g, s, t: astar(g, s, t),
    lambda g, s, t: astar(g, s, t, lambda u, v: 0.0),
    lambda g, s, t: astar(g, s, t, weight=lambda u, v, w: w),
], ids=["shortest_path", "astar", "astar-heuristic", "astar-weight-callable"])
def test_searches_name_the_node_where_the_cost_overflowed(search, target):
    assert nx.shortest_path(_nx(CHAIN), "A", target, weight="weight")[-1] == target
    # before: NoPathFoundError "No path from 'A' to 'C': not connected"
    with pytest.raises(ValueError, match=OVERFLOW.format("C")):
        search(CHAIN, "A", target)


def test_an_overflow_elsewhere_leaves_other_answers_alone():
    graph = {"A": {"B": BIG, "E": 2.0}, "B": {"C": BIG}, "C": {}, "E": {"F": 0.5},
             "F": {}, "G": {"A": 1.0}}
    ref_dist, ref_paths = nx.single_source_dijkstra(_nx(graph), "A")
    assert ref_dist["F"] == 2.5
    for search in (shortest_path, astar):
        assert search(graph, "A", "F") == ref_paths["F"] == ["A", "E", "F"]
        # G is not reachable from A at all: that stays a NoPathFoundError (networkx agrees)
        assert "G" not in ref_dist
        with pytest.raises(NoPathFoundError, match="not connected"):
            search(graph, "A", "G")
    with pytest.raises(ValueError, match=OVERFLOW.format("C")):
        dijkstra(graph, "A")  # C is reachable but its distance is no float


def test_a_finite_detour_around_the_overflow_is_the_answer():
    graph = {"A": {"B": BIG, "C": 5.0}, "B": {"C": BIG}, "C": {}}
    ref_dist, ref_paths = nx.single_source_dijkstra(_nx(graph), "A")
    dist, prev = dijkstra(graph, "A")
    assert dist == ref_dist == {"A": 0.0, "B": BIG, "C": 5.0}
    assert prev == {"A": None, "B": "A", "C": "A"}
    assert shortest_path(graph, "A", "C") == astar(graph, "A", "C") == ref_paths["C"]


def test_large_sums_that_fit_are_exact():
    graph = {"A": {"B": 8e307}, "B": {"C": 8e307}, "C": {}}
    ref_dist, ref_paths = nx.single_source_dijkstra(_nx(graph), "A")
    assert dijkstra(graph, "A")[0] == ref_dist == {"A": 0.0, "B": 8e307, "C": 1.6e308}
    assert shortest_path(graph, "A", "C") == astar(graph, "A", "C") == ref_paths["C"]


def test_an_infinite_weight_is_still_no_edge():
    # documented: weight inf acts as no edge (networkx would return cost inf)
    graph = {"A": {"B": math.inf}, "B": {}}
    dist, prev = dijkstra(graph, "A")
    assert dist == {"A": 0.0, "B": math.inf} and prev["B"] is None
    for search in (shortest_path, astar):
        with pytest.raises(NoPathFoundError, match="not connected"):
            search(graph, "A", "B")


def _random_graph(rng, scale):
    graph = {u: {} for u in range(60)}
    for u, v in rng.integers(0, 50, size=(150, 2)).tolist():  # nodes 50..59: unreachable
        graph[u][v] = float(rng.uniform(0.0, scale))
    graph[55] = {56: 1.0}  # an island, reached by nothing
    return graph


@pytest.mark.parametrize("seed", range(5))
def test_random_graphs_against_networkx(seed):
    rng = np.random.default_rng(seed)
    fits = _random_graph(rng, 1e300)  # sums of a few such weights fit float64
    ref_dist, _ = nx.single_source_dijkstra(_nx(fits), 0)
    dist, _ = dijkstra(fits, 0)
    assert {v: d for v, d in dist.items() if d < math.inf} == ref_dist
    assert max(ref_dist.values()) < math.inf  # (a real check: nothing overflowed here)
    huge = _random_graph(rng, 1.7e308)
    ref_dist, _ = nx.single_source_dijkstra(_nx(huge), 0)
    # the peer reaches these at cost inf: first-overflowed nodes have a finite in-neighbour
    overflowed = {v for u, d in ref_dist.items() if d < math.inf for v in huge[u]
                  if ref_dist[v] == math.inf}
    if not overflowed:  # (seed 1: every shortest sum fits) then robotik agrees exactly
        assert dijkstra(huge, 0)[0] == {**dict.fromkeys(huge, math.inf), **ref_dist}
        return
    with pytest.raises(ValueError, match="overflows to inf") as info:
        dijkstra(huge, 0)
    assert f"to node {min(overflowed)} overflows" in str(info.value)
    for v in (v for v, d in ref_dist.items() if d == math.inf):
        for search in (shortest_path, astar):
            with pytest.raises(ValueError, match="overflows to inf"):
                search(huge, 0, v)
    for v in (v for v, d in ref_dist.items() if d < math.inf):
        assert math.isclose(nx.path_weight(_nx(huge), shortest_path(huge, 0, v), "weight"),
                            ref_dist[v], rel_tol=1e-15)


# ---------------------------------------------------------------- positions far off the map
GRID = OccupancyGrid.from_ascii("...\n.#.\n...")


def _is_free_reference(p):
    """Free iff every cell whose closed square contains p is inside and free (plain ints)."""
    rows = range(math.ceil(p[0] - 0.5), math.floor(p[0] + 0.5) + 1)
    cols = range(math.ceil(p[1] - 0.5), math.floor(p[1] + 0.5) + 1)
    cells = [(r, c) for r in rows[:3] for c in cols[:3]]  # (at most 2 of each)
    return all(0 <= r < 3 and 0 <= c < 3 and not GRID.occupied[r, c] for r, c in cells)


def test_is_free_far_off_the_map_is_false_without_a_warning():
    points = [[0.0, 1e300], [-1e300, 0.0], [1e19, 1e19], [-2.0**63, 0.0], [2.0**63, 2.0],
              [0.0, 0.0], [2.0, 2.0], [0.0, 0.5], [-0.5, 0.0], [2.0, 2.49]]
    expected = [False, False, False, False, False, True, True, True, False, True]
    assert [_is_free_reference(p) for p in points[5:]] == expected[5:]
    # before: False, but with "RuntimeWarning: invalid value encountered in cast"
    assert GRID.is_free(points).tolist() == expected
    assert [bool(GRID.is_free(p)) for p in points] == expected
    assert GRID.is_free(np.array(points).reshape(2, 5, 2)).tolist() == [expected[:5],
                                                                          expected[5:]]


@pytest.mark.parametrize("bad", [[np.nan, 0.0], [0.0, np.inf], [-np.inf, 1.0]])
def test_is_free_refuses_nan_and_inf_like_the_other_conversions(bad):
    with pytest.raises(ValueError, match="Expected positions with finite entries"):
        GRID.is_free(bad)
    with pytest.raises(ValueError, match="Expected points with finite entries"):
        GRID.cell_from_world(bad)


def test_other_cell_conversions_far_off_the_map():
    assert GRID.contains_cell([[0.0, 1e300], [-1e300, 0.0], [1.0, 2.0]]).tolist() == [
        False, False, True]
    with pytest.raises(ValueError, match="Expected points whose cells fit in int64"):
        GRID.cell_from_world([0.0, 1e300])
    assert GRID.to_ascii([[0, 0], [1e300, 0], [0, 2]]) == "...\n.#.\nS.G"
    assert not GRID.segment_free([0.0, 0.0], [0.0, 1e300])


@pytest.mark.parametrize(("start", "end", "name"), [
    ([0.0, 0.0], [0.0, 1e300], "end"), ([1e19, 0.0], [0.0, 0.0], "start"),
    ([0.0, 0.0], [-2.0**62, 0.0], "end")])
def test_cells_touched_refuses_cells_beyond_int64(start, end, name):
    # before: RuntimeWarning from the cast, then "negative dimensions are not allowed"
    with pytest.raises(ValueError, match=f"Expected {name} whose cells fit in int64"):
        GRID.cells_touched(start, end)
    # a long segment that fits is still traversed exactly: one cell per column here
    cells = GRID.cells_touched([0.0, 0.0], [0.0, 1000.0])
    assert cells.tolist() == [[0, c] for c in range(1001)]


def test_digital_line_refuses_a_line_that_cannot_fit_in_memory() -> None:
    from robotik.mobile import digital_line

    with pytest.raises(ValueError, match=r"at most 1e\+07 steps apart .* got 1e\+300 steps"):
        digital_line((0, 0), (0, 1e300))
    with pytest.raises(ValueError, match="steps apart"):
        digital_line((-6_000_000, 0), (0, 5_000_000))
    line = digital_line((0, 0), (0, 1000))  # a long line within the limit is drawn
    assert line.shape == (1001, 2) and line[-1].tolist() == [0, 1000]
