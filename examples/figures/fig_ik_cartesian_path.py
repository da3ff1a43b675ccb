"""Singularity factors along three straight lines: regular, close to q5 = 0 (the joints
stay continuous with more steps) and through q5 = 0 (a configuration change)."""

import matplotlib.pyplot as plt
import numpy as np

from robotik.kinematics import cartesian_path
from robotik.models import irb1100


def make_figure():
    robot = irb1100("0.58")
    qa = np.deg2rad([20, 10, -30, 40, 50, 60])
    T0 = robot.forward_kinematics(qa)
    T_down = T0.copy()
    T_down[2, 3] -= 0.10
    flipped = robot.forward_kinematics(np.deg2rad([20, 10, -30, 40, -50, 60]))
    fine = cartesian_path(robot, T0, T_down, 41)
    close = cartesian_path(robot, T0, flipped, 401)
    T_a = robot.forward_kinematics(np.deg2rad([0, 10, -20, 0, 40, 0]))
    T_b = robot.forward_kinematics(np.deg2rad([0, 10, -20, 0, -40, 0]))
    across = cartesian_path(robot, T_a, T_b, 41, on_failure="report")
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.6), sharey=True, layout="constrained")
    names = ("wrist |sin q5|", "elbow |sin(theta3 + psi3)|", "shoulder |r| / reach")
    for ax, path, title in ((axes[0], fine, "10 cm straight down: regular"),
                            (axes[1], close, "to the flipped wrist: close to q5 = 0"),
                            (axes[2], across, "q5 from 40 to -40 deg: through q5 = 0")):
        for j, name in enumerate(names):
            ax.plot(path.s, path.factors[:, j], label=name)
        if path.step is not None:
            ax.axvline(path.s[path.step], color="k", ls="--", lw=1)
            ax.annotate(f"{path.singularity} singularity\nstep {path.step}",
                        (path.s[path.step], 0.5), xytext=(8, 0), textcoords="offset points")
        ax.set_title(title)
        ax.set_xlabel("path parameter s")
        ax.set_ylim(0, 1.05)
    axes[0].set_ylabel("singularity factor (0 = singular)")
    axes[0].legend(loc="lower left", fontsize=8)
    return fig


if __name__ == "__main__":
    make_figure().savefig("fig_ik_cartesian_path.png")
