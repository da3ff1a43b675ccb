"""Trajectories: point-to-point and multi-point joint motions, Cartesian lines, time scaling.

Every function returns a :class:`JointTrajectory` (exact piecewise polynomial; ``sample(t)``
at any times, ``t, q, qd, qdd`` on a grid):

- point to point, per joint and vectorised over joints: :func:`cubic`, :func:`quintic`
  (rest to rest or with boundary velocities and accelerations), :func:`trapezoidal`
  (LSPB, from limits or a duration) and the jerk-limited :func:`scurve`; several joints
  are synchronised (``sync="time"``: the slowest sets the time; ``"phase"``: the same
  shape on every joint);
- through via points: :func:`via_points` (linear segments with parabolic blends that keep
  the limits) and :func:`spline` (cubic splines, scipy's ``CubicSpline``);
- :func:`cartesian_line`: a straight TCP line with slerp orientation, timed along its
  length, in one arm configuration;
- :func:`time_optimal`: the fastest timing of a given joint path under velocity and
  acceleration limits (phase plane, TOPP);
- :func:`concatenate` (or ``traj.then(other)``): one motion after another.
"""

from ._cartesian import cartesian_line
from ._polynomial import cubic, quintic
from ._profiles import scurve, trapezoidal
from ._topp import time_optimal
from ._trajectory import JointTrajectory, concatenate
from ._via import spline, via_points

__all__ = [
    "JointTrajectory",
    "cartesian_line",
    "concatenate",
    "cubic",
    "quintic",
    "scurve",
    "spline",
    "time_optimal",
    "trapezoidal",
    "via_points",
]
