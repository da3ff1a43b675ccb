"""Tracking on the IRB 1100: PD, PD + gravity, PID + feed-forward and computed torque."""

import numpy as np

from robotik.control import computed_torque, pd, pd_gravity, pid_feedforward, tracking_study
from robotik.models import irb1100
from robotik.trajectories import quintic


def make_figure():
    robot = irb1100()
    ref = quintic(np.zeros(6), np.deg2rad([40, 30, -30, 0, 0, 0]), 0.5)
    Md = np.diag(robot.mass_matrix(np.zeros(6)))      # PD gains per joint, w = 20 rad/s
    kp, kd = 400.0 * Md, 40.0 * Md
    study = tracking_study(robot, ref, {
        "PD": pd(ref, kp, kd),
        "PD + G": pd_gravity(robot, ref, kp, kd),
        "PID + feed-forward": pid_feedforward(robot, ref, kp, 4.0 * kp, kd),
        "computed torque": computed_torque(robot, ref, kp=400.0, kd=40.0),
        "CT, model +1 kg": computed_torque(robot, ref, kp=400.0, kd=40.0,
                                           model=robot.with_payload(1.0)),
    }, t_end=1.0, dt=2e-3)
    return study.plot(joints=[1, 2]).figure


if __name__ == "__main__":
    make_figure().savefig("fig_motion_tracking.png")
