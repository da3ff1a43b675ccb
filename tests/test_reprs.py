"""Filters, planners, grids and trees say what they are when printed (no ``<object at 0x..>``)."""

from __future__ import annotations

import re

import numpy as np

from robotik.estimation import ExtendedKalmanFilter, KalmanFilter, UnscentedKalmanFilter
from robotik.mobile import PRM, RRT, OccupancyGrid
from robotik.vehicles import Bicycle

A = [[1.0, 0.1], [0.0, 1.0]]
H = [[1.0, 0.0]]


def _numbers(text: str) -> np.ndarray:
    return np.array([float(v) for v in text.split(",")])


def test_kalman_filter_repr_shows_sizes_estimate_sd_and_history():
    kf = KalmanFilter(A, H, 0.01 * np.eye(2), [[0.5]], [0.0, 1.0], np.diag([4.0, 1.0]))
    assert repr(kf) == ("KalmanFilter(n=2 states, m=1 measurements, x=[0., 1.], sd=[2., 1.], "
                        "0 steps in history)")
    kf.predict()
    kf.correct([0.3])
    match = re.fullmatch(r"KalmanFilter\(n=2 states, m=1 measurements, x=\[(.*)\], "
                         r"sd=\[(.*)\], 2 steps in history\)", repr(kf))
    assert match is not None, repr(kf)
    np.testing.assert_allclose(_numbers(match[1]), kf.x, atol=5e-5)
    np.testing.assert_allclose(_numbers(match[2]), np.sqrt(np.diag(kf.P)), atol=5e-5)


def test_batched_filter_repr_names_the_batch_and_no_history():
    kf = KalmanFilter(A, H, 0.01 * np.eye(2), [[0.5]], np.zeros((7, 2)), np.eye(2),
                      record_history=False)
    assert repr(kf) == ("KalmanFilter(n=2 states, m=1 measurements, batch of (7,) filters, "
                        "no history)")


def test_nonlinear_filters_repr():
    kw = dict(Q=0.01 * np.eye(2), R=[[0.5]], x0=[1.0, 2.0], P0=np.diag([9.0, 0.25]))
    ekf = ExtendedKalmanFilter(lambda x, u: x, lambda x: x[..., :1], **kw)
    ukf = UnscentedKalmanFilter(lambda x, u: x, lambda x: x[..., :1], alpha=1.0, beta=2.0,
                                kappa=1.0, **kw)
    for f in (ekf, ukf):
        assert repr(f) == (f"{type(f).__name__}(n=2 states, m=1 measurements, x=[1., 2.], "
                           f"sd=[3. , 0.5], 0 steps in history)")


def test_grid_planner_and_tree_reprs():
    grid = OccupancyGrid(np.zeros((5, 8), bool))
    assert repr(grid) == "OccupancyGrid(shape=(5, 8), resolution=1, origin=(0, 0), free cells=40)"
    prm = PRM(grid, 20, rng=np.random.default_rng(0))
    assert repr(prm) == (f"PRM(nodes=20, edges={len(prm.edges)}, k_nearest=10, "
                         f"connection_radius=None)")
    rrt = RRT(grid, None, step=2.0, max_iterations=50, goal_tolerance=0.5,
              rng=np.random.default_rng(0))
    assert repr(rrt) == ("RRT(vehicle=None (holonomic, straight edges), step=2, "
                         "max_iterations=50, goal_tolerance=0.5, goal_bias=0.05, "
                         "min_turning_radius=0, no plan yet, grid 5x8)")
    rrt.plan([0.0, 2.0, 0.0], [7.0, 2.0, 0.0])
    tree = rrt.tree
    assert tree is not None
    depth = [0]
    for parent in tree.parents[1:]:
        depth.append(depth[parent] + 1)
    assert repr(tree) == (f"RRTTree({len(tree)} nodes, depth {max(depth)}, edges "
                          f"{tree.arc_lengths.sum():.4g} m in total, root at (0, 2, 0))")
    assert f"last tree {len(tree)} nodes" in repr(rrt)
    car = RRT(grid, Bicycle(wheelbase=0.3, max_steer=0.5), step=1.0, max_iterations=10,
              goal_tolerance=0.5)
    assert repr(car).startswith("RRT(vehicle=Bicycle, step=1, ")
    assert f"min_turning_radius={car.min_turning_radius:g}" in repr(car)
