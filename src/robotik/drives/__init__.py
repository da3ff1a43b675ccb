"""Drives: the sheet's 1-DOF drive with friction, and motor/gear sizing for a motion.

- :class:`LinearDrive`: ``F = m a + f_v v + f_c sign(v) + g`` with inverse and direct
  dynamics and an exact stick-slip simulation (:class:`DriveTrajectory`);
- :class:`Motor` (data sheet: rated and peak torque, speed, rotor inertia, torque-speed
  envelope) and :class:`Drive` (motor, gear ratio, efficiency);
- :func:`size_drives`: peak and RMS torque, speed, power and energy of a trajectory on a
  robot or a LinearDrive, reflected to the motors, with a pass/fail :class:`DriveReport`;
- :func:`choose_motors`: the smallest motor of a catalogue that passes, per joint.

The sheet's application "Auslegung von Antrieben" of the inverse dynamics.
"""

from ._linear import DriveTrajectory, LinearDrive
from ._sizing import Drive, DriveReport, Motor, choose_motors, size_drives

__all__ = [
    "Drive",
    "DriveReport",
    "DriveTrajectory",
    "LinearDrive",
    "Motor",
    "choose_motors",
    "size_drives",
]
