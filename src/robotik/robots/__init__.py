"""The serial robot model and its front ends (DH tables, URDF files).

>>> from robotik.robots import SerialRobot
>>> r = SerialRobot.from_modified_dh([[0, 0, 0, 0.3], [np.pi / 2, 0, 0, 0]])
>>> r.n_joints
2
"""

from robotik.robots._dh import DHTable, dh_modified, dh_standard
from robotik.robots._serial import SerialRobot
from robotik.robots._urdf import LinkVisual

__all__ = ["DHTable", "LinkVisual", "SerialRobot", "dh_modified", "dh_standard"]
