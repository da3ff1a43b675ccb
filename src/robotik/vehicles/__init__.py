"""Planar vehicle models shared by estimation and mobile robotics.

``robotik.vehicles`` holds the motion models (unicycle, differential drive, kinematic
bicycle), the range-bearing landmark measurement and angle wrapping. Both
``robotik.estimation`` (EKF localisation) and ``robotik.mobile`` (planning, RRT along arcs)
import them, so they live in this small neutral subpackage that depends on numpy only (a
layout refinement of ARCHITECTURE.md, which lists the models under ``mobile/``).

Conventions: state ``(x, y, theta)`` in m, m, rad, heading counter-clockwise from the world
x axis; measurements ``(range, bearing)`` with the bearing relative to the heading, wrapped
to (-pi, pi]. Every function batches over leading axes.

Examples
--------
>>> from robotik.vehicles import Unicycle, range_bearing
>>> pose = Unicycle().step([0.0, 0.0, 0.0], [1.0, 0.0], 2.0)
>>> range_bearing(pose, [5.0, 0.0]).round(4)
array([3., 0.])
"""

from robotik.vehicles._angles import wrap_angle
from robotik.vehicles._motion import Bicycle, DifferentialDrive, Unicycle
from robotik.vehicles._range_bearing import range_bearing, range_bearing_jacobian

__all__ = [
    "Bicycle",
    "DifferentialDrive",
    "Unicycle",
    "range_bearing",
    "range_bearing_jacobian",
    "wrap_angle",
]
