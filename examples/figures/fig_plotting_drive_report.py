"""plot_drive_report: the IRB 1100's axes 2 and 3 on a fast move with a 4 kg payload."""

import numpy as np

from robotik.drives import Drive, Motor, size_drives
from robotik.models import irb1100
from robotik.trajectories import scurve


def make_figure():
    robot = irb1100()
    move = scurve(np.deg2rad([-60, -20, 20, 0, 30, 0]), np.deg2rad([60, 40, -40, 90, 60, 90]),
                  v_max=0.8 * robot.velocity_limits, a_max=20.0, j_max=200.0)
    motor = Motor(rated_torque=0.64, peak_torque=1.9, max_speed=630.0, rotor_inertia=4e-5,
                  envelope=([0, 350, 630], [1.9, 1.9, 0.9]), name="0.2 kW")
    drives = [Drive(motor, gear_ratio=100.0, efficiency=0.8)] * 6
    report = size_drives(robot, move, drives, payload=4.0)
    return report.plot(joints=[1, 2]).figure


if __name__ == "__main__":
    make_figure().savefig("fig_plotting_drive_report.png")
