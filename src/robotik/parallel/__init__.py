"""Parallel robots: the Delta robot and the Stewart-Gough platform.

The sheet's section *Parallelroboter*: for parallel robots the derivation runs the other way
round than for serial chains. The inverse kinematics is easy and closed-form (one equation
per leg), the forward kinematics can in general not be derived symbolically. robotik shows
both sides on two classic machines:

- :class:`DeltaRobot`: closed-form IK per arm, closed-form FK as a three-sphere
  intersection, Jacobian factors and singularities, workspace sampling.
- :class:`StewartPlatform`: closed-form leg lengths, forward kinematics by Newton-Raphson
  with the analytic Jacobian (:class:`StewartForwardResult`), assembly modes, statics.

Examples
--------
>>> from robotik.parallel import DeltaRobot
>>> robot = DeltaRobot(0.2, 0.05, 0.3, 0.8)
>>> theta = robot.inverse_kinematics([0.05, -0.02, -0.7])
>>> robot.forward_kinematics(theta).round(12) + 0.0
array([ 0.05, -0.02, -0.7 ])
"""

from robotik.parallel._delta import DeltaRobot
from robotik.parallel._stewart import StewartForwardResult, StewartPlatform

__all__ = [
    "DeltaRobot",
    "StewartForwardResult",
    "StewartPlatform",
]
