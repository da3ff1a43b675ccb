"""plot_tracking: PD against computed torque on the IRB 1100 (axes 1 to 3)."""

import numpy as np

from robotik.control import computed_torque, pd, tracking_study
from robotik.models import irb1100
from robotik.trajectories import quintic


def make_figure():
    robot = irb1100()
    ref = quintic(np.zeros(6), np.deg2rad([40, 30, -30, 0, 30, 0]), 0.5)
    Md = np.diag(robot.mass_matrix(np.zeros(6)))       # PD gains per joint, w = 20 rad/s
    study = tracking_study(robot, ref, {
        "PD": pd(ref, kp=400.0 * Md, kd=40.0 * Md),
        "computed torque": computed_torque(robot, ref, kp=400.0, kd=40.0),
    }, dt=2e-3)
    return study.plot(joints=[0, 1, 2]).figure


if __name__ == "__main__":
    make_figure().savefig("fig_plotting_tracking.png")
