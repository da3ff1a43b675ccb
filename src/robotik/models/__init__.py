"""The robot library: ready-made :class:`~robotik.robots.SerialRobot` models.

- :func:`irb1100`: the ABB IRB 1100-like arm of the course (modified DH, OPW parameters);
- :func:`ur3`, :func:`ur5`, :func:`ur10`: Universal Robots arms (standard DH);
- :func:`puma560`, :func:`planar`, :func:`scara`: textbook arms.

>>> from robotik.models import irb1100
>>> irb1100().n_joints
6
"""

from robotik.models._classic import planar, puma560, scara
from robotik.models._irb1100 import irb1100, irb1100_dh_rows
from robotik.models._ur import ur3, ur5, ur10

__all__ = ["irb1100", "irb1100_dh_rows", "planar", "puma560", "scara", "ur3", "ur5", "ur10"]
