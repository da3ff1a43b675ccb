# ---
# jupyter:
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 9. Mobile robots: Bug, distance transform, PRM, RRT, Dijkstra
#
# Formula sheet: *Mobile Roboter*. Reactive navigation without a map (Bug), planning on a
# grid map (distance transform, PRM, RRT) and on a topological map (Dijkstra).
#
# Grid cells are (row, col); with resolution 1 m, cell (r, c) is the 1 m square centred on
# x = c, y = r. In a map drawn as text the first line is the top row (highest y), so the
# text looks like the plot.

# %%
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np

import robotik.plotting as rplt
from robotik.errors import NoPathFoundError
from robotik.mobile import (
    PRM,
    RRT,
    OccupancyGrid,
    bug2,
    dijkstra,
    distance_transform,
    distance_transform_path,
    shortest_path,
)
from robotik.testing import assert_path_valid
from robotik.vehicles import Bicycle

# %% [markdown]
# ## Exercise 9.1: Dijkstra on a topological map
#
# Follow the sheet's pseudocode by hand for the road map below (weights in km), from A.

# %%
roads = {
    "A": {"B": 7, "C": 9, "F": 14},
    "B": {"A": 7, "C": 10, "D": 15},
    "C": {"A": 9, "B": 10, "D": 11, "F": 2},
    "D": {"B": 15, "C": 11, "E": 6},
    "E": {"D": 6, "F": 9},
    "F": {"A": 14, "C": 2, "E": 9},
}
def dijkstra_by_hand(graph, source):
    dist = {v: np.inf for v in graph}                  # lines 3-6
    prev = {v: None for v in graph}
    Q = set(graph)
    dist[source] = 0.0                                 # line 7
    while Q:                                           # line 9
        u = min(Q, key=lambda v: dist[v])              # line 10
        Q.remove(u)                                    # line 11
        for v, weight in graph[u].items():             # line 13
            if v in Q and dist[u] + weight < dist[v]:  # lines 14-15
                dist[v], prev[v] = dist[u] + weight, u  # lines 16-17
    return dist, prev


dist_hand, prev_hand = dijkstra_by_hand(roads, "A")
dist, prev = dijkstra(roads, "A")
print("dist:", dist)
print("prev:", prev)
assert dist == dist_hand and prev == prev_hand
print("by hand = robotik.mobile.dijkstra")

# %% [markdown]
# **Check yourself:** the shortest route from A to E is A-C-F-E, 20 km.

# %%
route = shortest_path(roads, "A", "E")
assert route == ["A", "C", "F", "E"] and dist["E"] == 20
print(" - ".join(route), dist["E"], "km")

# %% [markdown]
# ## Exercise 9.2: distance transform
#
# Give every free cell its path cost to the goal (+1 orthogonal, +sqrt(2) diagonal), then
# follow the gradient from the start.

# %%
grid = OccupancyGrid.from_ascii("\n".join([
    "....................",
    "....................",
    "......#######.......",
    "............#.......",
    "............#.......",
    "....#########.......",
    "....................",
    "....................",
]))
start, goal = (7, 1), (0, 18)
cost = distance_transform(grid, goal)
path = distance_transform_path(grid, start, goal)
print(f"cost at start {cost[start]:.3f}, path length {path.length:.3f}")
rplt.plot_grid(grid, path=path, start=start, goal=goal, cost=cost)
plt.gca().set_title("distance transform: cost to the goal and the gradient path");

# %% [markdown]
# **Check yourself:** the path is collision-free and as long as the cost says.

# %%
assert_path_valid(grid, path, start, goal)
np.testing.assert_allclose(path.length, cost[start])
print("valid; its length equals the cost at the start")

# %% [markdown]
# ## Exercise 9.3: Bug2
#
# Follow the m-line; at an obstacle turn and follow it clockwise; leave it when back on the
# m-line closer to the goal.

# %%
bug = bug2(grid, start, goal)
print("hit points", bug.hit_points.tolist(), "leave points", bug.leave_points.tolist())
rplt.plot_bug_trace(bug, grid=grid)
plt.gca().set_title("Bug2: follow the m-line, go around the obstacle clockwise");

# %% [markdown]
# ## Exercise 9.4: PRM and RRT
#
# A roadmap of random free samples with straight, collision-checked edges; and a tree of
# circular arcs for a car that cannot turn tighter than its minimum turning radius.

# %%
prm = PRM(grid, 150, k_nearest=8, rng=np.random.default_rng(0))
prm_path = prm.plan(start, goal)
assert_path_valid(grid, prm_path, start, goal)
print(f"PRM path length {prm_path.length:.2f} m (distance transform: {cost[start]:.2f} m)")
rplt.plot_roadmap(prm, path=prm_path, start=start, goal=goal)
plt.gca().set_title("PRM: 150 samples, 8 nearest neighbours");

# %% [markdown]
# The PRM path is *shorter* than the distance transform's "optimal" one: the distance
# transform is optimal only among paths that step between neighbouring cells (0°, 45°, 90°
# moves); the PRM's straight edges may run at any angle. Both are valid paths.

# %%
car = Bicycle(wheelbase=0.5, max_steer=np.deg2rad(35.0))
rrt = RRT(grid, car, step=1.0, max_iterations=3000, goal_tolerance=1.0,
          rng=np.random.default_rng(1))
x0, y0 = grid.world_from_grid(start)
x1, y1 = grid.world_from_grid(goal)
rrt_path = rrt.plan((x0, y0, 0.0), (x1, y1, 0.0))
print(f"RRT: {len(rrt.tree.poses)} nodes, path length {rrt_path.length:.2f} m, "
      f"minimum turning radius {car.min_turning_radius:.2f} m")
rplt.plot_tree(rrt, path=rrt_path, goal=(x1, y1))
plt.gca().set_title("RRT for a car: arcs no tighter than the turning radius");

# %% [markdown]
# ## Your turn: an unreachable goal
#
# Close the three roads to D (from B, C and E) in `roads`, in both directions. Which towns can you still reach from A, and what does `shortest_path` do
# for a town you cannot reach? A planner must say "no path", never return a made-up one.

# %%
reachable_from_A = None   # your turn: the set of towns with a finite distance from A

# %%
closed = {u: {v: w for v, w in nbrs.items() if "D" not in (u, v)} for u, nbrs in roads.items()}
if reachable_from_A is None:
    print("your turn: fill in reachable_from_A above, then run this cell")
else:
    dist_closed, _ = dijkstra(closed, "A")
    assert set(reachable_from_A) == {v for v, d in dist_closed.items() if np.isfinite(d)}
    print("correct")
try:
    shortest_path(closed, "A", "D")
except NoPathFoundError as err:
    print("shortest_path says:", err)
