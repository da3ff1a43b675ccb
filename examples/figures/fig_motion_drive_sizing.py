"""Drive sizing on the IRB 1100 with a 4 kg payload: axes 2 and 3 on their envelopes."""

import numpy as np

from robotik.drives import Drive, Motor, size_drives
from robotik.models import irb1100
from robotik.trajectories import scurve


def make_figure():
    robot = irb1100()
    move = scurve(np.deg2rad([-60, -20, 20, 0, 30, 0]), np.deg2rad([60, 40, -40, 90, 60, 90]),
                  v_max=0.8 * robot.velocity_limits, a_max=20.0, j_max=200.0)
    motor = Motor(rated_torque=0.32, peak_torque=0.95, max_speed=630.0, rotor_inertia=2e-5,
                  envelope=([0, 350, 630], [0.95, 0.95, 0.45]), name="100 W")
    report = size_drives(robot, move, [Drive(motor, gear_ratio=100.0, efficiency=0.8)] * 6,
                         payload=4.0)
    return report.plot(joints=[1, 2]).figure


if __name__ == "__main__":
    make_figure().savefig("fig_motion_drive_sizing.png")
