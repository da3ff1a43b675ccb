"""Mobile robots: occupancy grids, Bug algorithms, distance transform, PRM, RRT and graphs.

The sheet's chapter "Mobile Roboter": reactive navigation (Bug1, Bug2), planning on a grid map
(distance transform, probabilistic roadmap, rapidly-exploring random tree for car-like
vehicles) and on a topological map (Dijkstra, A*).

Conventions: grid positions are ``(row, col)`` (cell ``(r, c)`` is the closed unit square
centred there); world points are ``(x, y)`` with ``x = origin_x + col * resolution`` and
``y = origin_y + row * resolution``; outside the map is occupied. Planners return a
:class:`Path` or raise :class:`~robotik.errors.NoPathFoundError`. The vehicle models
``Bicycle``, ``DifferentialDrive`` and ``Unicycle`` of :mod:`robotik.vehicles` can be imported
from here too (on first use); they are documented (and listed in ``__all__``) there only.
"""

from typing import Any as _Any

from robotik.mobile._bug import bug1, bug2, digital_line
from robotik.mobile._distance import distance_transform, distance_transform_path, grid_graph
from robotik.mobile._graph import astar, dijkstra, shortest_path
from robotik.mobile._grid import OccupancyGrid
from robotik.mobile._maps import MAP_NAMES, load_map
from robotik.mobile._path import BugPath, Path, RRTPath
from robotik.mobile._prm import PRM, sample_free
from robotik.mobile._rrt import RRT, RRTTree, arc_poses

__all__ = [
    "MAP_NAMES",
    "PRM",
    "RRT",
    "BugPath",
    "OccupancyGrid",
    "Path",
    "RRTPath",
    "RRTTree",
    "arc_poses",
    "astar",
    "bug1",
    "bug2",
    "digital_line",
    "dijkstra",
    "distance_transform",
    "distance_transform_path",
    "grid_graph",
    "load_map",
    "sample_free",
    "shortest_path",
]

#: names of :mod:`robotik.vehicles` that can be imported from here too (not in ``__all__``)
_VEHICLES = ("Bicycle", "DifferentialDrive", "Unicycle")


def __getattr__(name: str) -> _Any:
    if name in _VEHICLES:
        import robotik.vehicles

        return getattr(robotik.vehicles, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
