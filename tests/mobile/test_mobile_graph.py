"""Dijkstra and A* against networkx on random weighted graphs; errors."""

from __future__ import annotations

import itertools
import math

import networkx as nx
import numpy as np
import pytest

from robotik.errors import NoPathFoundError
from robotik.mobile import astar, dijkstra, shortest_path


def random_graph(rng, n=25, p=0.15, directed=True):
    g = nx.gnp_random_graph(n, p, seed=int(rng.integers(1 << 30)), directed=directed)
    for u, v in g.edges:
        g[u][v]["weight"] = float(rng.uniform(0.1, 10.0))
    return g


def as_mapping(g):
    return {u: {v: d["weight"] for v, d in nbrs.items()} for u, nbrs in g.adj.items()}


def path_cost(g, path):
    return sum(g[u][v]["weight"] for u, v in itertools.pairwise(path))


@pytest.mark.parametrize("directed", [True, False])
def test_dijkstra_distances_and_predecessors_equal_networkx(rng, directed):
    for _ in range(20):
        g = random_graph(rng, directed=directed)
        source = int(rng.integers(len(g)))
        dist, prev = dijkstra(as_mapping(g), source)
        ref = nx.single_source_dijkstra_path_length(g, source)
        assert set(dist) == set(g.nodes)
        for v in g.nodes:
            if v in ref:
                assert dist[v] == pytest.approx(ref[v], rel=1e-12, abs=1e-12)
            else:
                assert math.isinf(dist[v]) and prev[v] is None
        assert prev[source] is None
        for v, u in prev.items():  # each predecessor lies on a shortest path
            if u is not None:
                assert dist[v] == pytest.approx(dist[u] + g[u][v]["weight"])


def test_networkx_graph_input_equals_mapping_input(rng):
    g = random_graph(rng, directed=False)
    assert dijkstra(g, 0)[0] == dijkstra(as_mapping(g), 0)[0]
    unweighted = nx.path_graph(5)
    assert dijkstra(unweighted, 0)[0][4] == 4.0
    multi = nx.MultiGraph()
    multi.add_edge("a", "b", weight=3.0)
    multi.add_edge("a", "b", weight=1.0)
    assert dijkstra(multi, "a")[0]["b"] == 1.0
    bad = nx.Graph()
    bad.add_edge("a", "b", weight=None)
    with pytest.raises(ValueError, match="Expected edge weights to be numbers, got None"):
        dijkstra(bad, "a")


def test_shortest_path_and_astar_equal_networkx_costs(rng):
    for _ in range(20):
        g = random_graph(rng, n=30, p=0.12)
        s, t = (int(x) for x in rng.choice(30, 2, replace=False))
        m = as_mapping(g)
        if not nx.has_path(g, s, t):
            with pytest.raises(NoPathFoundError, match="No path"):
                shortest_path(m, s, t)
            with pytest.raises(NoPathFoundError, match="No path"):
                astar(m, s, t)
            continue
        ref = nx.dijkstra_path_length(g, s, t)
        for path in (shortest_path(m, s, t), astar(m, s, t), astar(m, s, t, lambda u, v: 0.0)):
            assert path[0] == s and path[-1] == t
            assert path_cost(g, path) == pytest.approx(ref)


def test_astar_with_admissible_heuristic_on_geometric_graph(rng):
    pts = rng.uniform(0, 10, size=(60, 2))
    graph = {i: {} for i in range(60)}
    for i in range(60):
        for j in range(60):
            d = float(np.hypot(*(pts[i] - pts[j])))
            if i != j and d < 2.5:
                graph[i][j] = d * float(rng.uniform(1.0, 1.5))  # roads are never shorter

    def h(u, t):
        return float(np.hypot(*(pts[u] - pts[t])))

    g = nx.DiGraph()
    g.add_nodes_from(graph)
    g.add_weighted_edges_from((u, v, w) for u, nb in graph.items() for v, w in nb.items())
    for _ in range(20):
        s, t = (int(x) for x in rng.choice(60, 2, replace=False))
        if not nx.has_path(g, s, t):
            continue
        expect = nx.dijkstra_path_length(g, s, t)
        assert path_cost(g, astar(graph, s, t, h)) == pytest.approx(expect)
        assert path_cost(g, nx.astar_path(g, s, t, h)) == pytest.approx(expect)


def test_sheet_example_and_trivial_path():
    roads = {"A": {"B": 4, "C": 1}, "C": {"B": 2, "D": 7}, "B": {"D": 1}}
    dist, prev = dijkstra(roads, "A")
    assert dist == {"A": 0.0, "B": 3.0, "C": 1.0, "D": 4.0}
    assert prev == {"A": None, "B": "C", "C": "A", "D": "B"}
    assert shortest_path(roads, "A", "D") == ["A", "C", "B", "D"]
    assert shortest_path(roads, "A", "A") == ["A"]
    with pytest.raises(NoPathFoundError, match="'D' to 'A'"):
        shortest_path(roads, "D", "A")


@pytest.mark.parametrize("func", [dijkstra, lambda g, s: shortest_path(g, s, "b"),
                                  lambda g, s: astar(g, s, "b")])
def test_errors(func):
    with pytest.raises(ValueError, match=r"Expected edge weights >= 0, got -1\.0"):
        func({"a": {"b": -1.0}}, "a")
    with pytest.raises(ValueError, match="Expected edge weights >= 0, got nan"):
        func({"a": {"b": float("nan")}}, "a")
    with pytest.raises(ValueError, match="source 'z' is not a node"):
        func({"a": {"b": 1.0}}, "z")
    with pytest.raises(ValueError, match="Expected graph as a mapping"):
        func([("a", "b")], "a")
    with pytest.raises(ValueError, match=r"Expected graph\['a'\] to be a mapping"):
        func({"a": ["b"]}, "a")
    with pytest.raises(ValueError, match="Expected edge weights to be numbers, got 'far' on "
                       "edge 'a' -> 'b'"):
        func({"a": {"b": "far"}}, "a")


def test_nan_heuristic_is_rejected():
    roads = {"a": {"b": 1.0}, "b": {"c": 1.0}}
    with pytest.raises(ValueError, match=r"Expected heuristic\('a', 'c'\) to be a number"):
        astar(roads, "a", "c", lambda u, t: float("nan"))
    assert astar(roads, "a", "c", lambda u, t: 0.5) == ["a", "b", "c"]


def test_astar_is_optimal_with_an_admissible_but_inconsistent_heuristic(rng):
    """h(3) = 5 is admissible (the cost from 3 to the goal 4 is 6) but not consistent
    (5 > w(3, 1) + h(1) = 1). A* that never reopens an expanded node returns 0 -> 2 -> 4 at
    cost 8 here; the shortest path 0 -> 3 -> 1 -> 4 costs 7."""
    graph = {0: {1: 4.0, 2: 4.0, 3: 1.0}, 1: {2: 5.0, 4: 5.0},
             2: {0: 2.0, 1: 2.0, 3: 3.0, 4: 4.0}, 3: {1: 1.0, 2: 5.0},
             4: {0: 5.0, 1: 5.0, 2: 4.0}}
    h = {0: 6.0, 1: 0.0, 2: 1.0, 3: 5.0, 4: 0.0}
    path = astar(graph, 0, 4, lambda u, t: h[u])
    assert path == shortest_path(graph, 0, 4) == [0, 3, 1, 4]
    # random admissible heuristics (between 0 and the true remaining cost) on random graphs
    for _ in range(300):
        g = random_graph(rng, n=8, p=0.35)
        m = as_mapping(g)
        to_target = nx.single_source_dijkstra_path_length(g.reverse(), 7)
        if 0 not in to_target:
            continue
        guess = {v: float(rng.uniform(0, to_target[v])) if v in to_target else 0.0
                 for v in g.nodes}
        path = astar(m, 0, 7, lambda u, t, guess=guess: guess[u])
        assert path_cost(g, path) == pytest.approx(to_target[0])


def test_weight_attribute_name_and_callable_equal_networkx(rng):
    """``weight`` as networkx takes it: an attribute name or ``(u, v, data) -> float | None``;
    the distances equal networkx's exactly (the same float sums)."""
    for _ in range(10):
        g = random_graph(rng, n=30, p=0.15)
        for u, v in g.edges:
            g[u][v]["time"] = float(rng.uniform(0.0, 5.0))
        source = int(rng.integers(30))

        def toll(u, v, data):
            return None if (u + v) % 3 == 0 else data["weight"] + data["time"]

        for weight in ("time", toll):
            ref = nx.single_source_dijkstra_path_length(g, source, weight=weight)
            dist, _ = dijkstra(g, source, weight=weight)
            assert {v: d for v, d in dist.items() if not math.isinf(d)} == ref
            for target in ref:
                ours = shortest_path(g, source, target, weight=weight)
                assert ours[0] == source and ours[-1] == target
                expect = nx.dijkstra_path_length(g, source, target, weight=weight)
                cost = nx.path_weight(g, ours, weight="time") if weight == "time" else sum(
                    toll(u, v, g[u][v]) for u, v in itertools.pairwise(ours))
                assert cost == pytest.approx(expect, rel=1e-12)
                assert astar(g, source, target, weight=weight)[-1] == target
        # on a plain mapping the callable gets the stored weight as its data
        m = as_mapping(g)
        hide_odd = lambda u, v, w: None if v % 2 else 2.0 * w  # noqa: E731
        ref = nx.single_source_dijkstra_path_length(
            g, source, weight=lambda u, v, d: None if v % 2 else 2.0 * d["weight"])
        dist, _ = dijkstra(m, source, weight=hide_odd)
        assert {v: d for v, d in dist.items() if not math.isinf(d)} == ref


def test_hidden_edges_and_multigraph_callable():
    roads = {"A": {"B": 1.0, "C": 5.0}, "B": {"C": 1.0}}
    assert dijkstra(roads, "A")[0]["C"] == 2.0
    closed = dijkstra(roads, "A", weight=lambda u, v, w: None if (u, v) == ("B", "C") else w)
    assert closed[0]["C"] == 5.0 and closed[1]["C"] == "A"
    with pytest.raises(NoPathFoundError, match="No path from 'A' to 'C'"):
        shortest_path(roads, "A", "C", weight=lambda u, v, w: None if v == "C" else w)
    multi = nx.MultiDiGraph()
    multi.add_edge("a", "b", weight=3.0, lanes=2)
    multi.add_edge("a", "b", weight=1.0, lanes=1)
    # networkx hands a multigraph's callable the dict of keyed edges
    widest = lambda u, v, keyed: min(d["weight"] for d in keyed.values() if d["lanes"] > 1)  # noqa: E731
    assert dijkstra(multi, "a", weight=widest)[0]["b"] == 3.0
    assert nx.single_source_dijkstra_path_length(multi, "a", weight=widest)["b"] == 3.0
    assert dijkstra(multi, "a", weight="lanes")[0]["b"] == 1.0


@pytest.mark.parametrize("func", [dijkstra, lambda g, s, **kw: shortest_path(g, s, "b", **kw),
                                  lambda g, s, **kw: astar(g, s, "b", **kw)])
@pytest.mark.parametrize("weight", [1, None, 2.5, ["weight"]])
def test_weight_of_a_wrong_type_raises_type_error(func, weight):
    """Never a silent fallback to unit weights."""
    graph = nx.DiGraph()
    graph.add_edge("a", "b", weight=4.0)
    for g in (graph, {"a": {"b": 4.0}}):
        with pytest.raises(TypeError, match=r"Expected weight to be an edge-attribute name "
                                            r"\(str\) or a callable \(u, v, data\)"):
            func(g, "a", weight=weight)


def test_zero_weights_and_nodes_only_seen_as_neighbours():
    graph = {"a": {"b": 0.0, "c": 2.0}, "b": {"d": 0.0}}  # c, d are not keys
    dist, prev = dijkstra(graph, "a")
    assert dist == {"a": 0.0, "b": 0.0, "c": 2.0, "d": 0.0}
    assert prev == {"a": None, "b": "a", "c": "a", "d": "b"}
    assert dijkstra({"x": {"y": 1.0}, "a": {}}, "a")[0] == {"x": math.inf, "a": 0.0,
                                                            "y": math.inf}
    assert shortest_path(graph, "a", "d") == ["a", "b", "d"]
