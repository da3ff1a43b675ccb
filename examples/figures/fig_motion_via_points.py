"""Through via points: parabolic blends within the limits against a clamped spline."""

import matplotlib.pyplot as plt
import numpy as np

from robotik.trajectories import spline, via_points


def make_figure():
    points = np.array([[0.0, 0.0], [1.0, 0.2], [1.2, 1.0], [0.2, 1.2]])
    blended = via_points(points, v_max=[1.0, 1.0], a_max=[4.0, 4.0])
    times = np.array([0.0, 1.3, 2.4, 3.7])
    smooth = spline(times, points, bc_type="clamped")
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4.2), layout="constrained")
    for name, traj in (("via_points (blends)", blended), ("spline (clamped)", smooth)):
        q = traj.sample(np.linspace(0, traj.duration, 1001))[0]
        ax.plot(q[:, 0], q[:, 1], label=name)
        t = np.linspace(0, traj.duration, 1001)
        bx.plot(t, np.linalg.norm(traj.sample(t)[1], axis=1), label=name)
    ax.plot(points[:, 0], points[:, 1], "ko", label="via points")
    ax.set_xlabel("q1 (rad)")
    ax.set_ylabel("q2 (rad)")
    ax.set_aspect("equal")
    ax.legend(fontsize=8)
    ax.set_title("joint-space path")
    bx.axhline(np.sqrt(2), color="k", ls=":", lw=1, label="|v_max| (both joints at 1 rad/s)")
    bx.set_xlabel("t (s)")
    bx.set_ylabel("|qd| (rad/s)")
    bx.legend(fontsize=8)
    bx.set_title("speed")
    return fig


if __name__ == "__main__":
    make_figure().savefig("fig_motion_via_points.png")
