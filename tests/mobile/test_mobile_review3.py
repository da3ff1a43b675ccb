"""Third review of the mobile planners: an A* heuristic of -inf (admissible in name, as it is
never above the true cost) made g + h = -inf for every node, so the heap order was lost and
a longer path came back silently; it is refused now. Cross-checked with networkx."""

from __future__ import annotations

import math

import networkx as nx
import pytest

from robotik.mobile import astar


def test_astar_refuses_a_heuristic_of_minus_infinity():
    roads = {"S": {"T": 10.0, "A": 1.0}, "A": {"T": 1.0}}
    g = nx.DiGraph([(u, v, {"weight": w}) for u, nbrs in roads.items() for v, w in nbrs.items()])
    assert nx.astar_path(g, "S", "T") == ["S", "A", "T"]  # the shortest, length 2
    # before: ['S', 'T'] (length 10), silently
    for h in (lambda u, t: -math.inf, lambda u, t: -math.inf if u == "A" else 0.0):
        with pytest.raises(ValueError, match=r"Expected heuristic\('[SA]', 'T'\) > -inf"):
            astar(roads, "S", "T", h)
    # admissible finite heuristics, negative ones and inf where the goal is unreachable are
    # still accepted and give the shortest path
    for h in (None, lambda u, t: 0.0, lambda u, t: -5.0, lambda u, t: {"S": 2, "A": 1}.get(u, 0)):
        assert astar(roads, "S", "T", h) == nx.astar_path(g, "S", "T") == ["S", "A", "T"]
    roads["S"]["B"] = 0.5  # a dead end: h = inf there is admissible
    assert astar(roads, "S", "T", lambda u, t: math.inf if u == "B" else 0.0) == ["S", "A", "T"]
