"""Drive sizing: velocity, acceleration and the force by term of a trapezoidal move."""

import matplotlib.pyplot as plt
import numpy as np

from robotik.drives import LinearDrive
from robotik.trajectories import trapezoidal


def make_figure():
    mass = 12.0
    drive = LinearDrive(mass=mass, viscous=40.0, coulomb=15.0, weight=mass * 9.81)
    move = trapezoidal(0.0, 0.4, v_max=0.5, a_max=2.0)
    t = np.linspace(0.0, move.duration + 0.2, 1201)
    _, v, a = (x[:, 0] for x in move.sample(t))
    F = drive.force(acceleration=a, velocity=v)
    fig, axes = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True, constrained_layout=True)
    axes[0].plot(t, v, label="v (m/s)")
    axes[0].plot(t, a, label="a (m/s^2)")
    axes[0].legend()
    axes[0].set_title("trapezoidal velocity profile (robotik.trajectories.trapezoidal)")
    parts = {"m a": mass * a, "f_v v": drive.viscous * v,
             "f_c sign(v)": drive.coulomb * np.sign(v), "g": np.full_like(t, drive.weight)}
    for label, value in parts.items():
        axes[1].plot(t, value, label=label)
    axes[1].plot(t, F, "k", lw=2, label="F")
    axes[1].axhline(np.abs(F).max(), color="k", ls=":", lw=1)
    axes[1].set_ylabel("force (N)")
    axes[1].set_xlabel("t (s)")
    axes[1].legend(loc="center right", fontsize=8)
    axes[1].set_title(f"F = m a + f_v v + f_c sign(v) + g: peak {np.abs(F).max():.0f} N")
    return fig


if __name__ == "__main__":
    make_figure().savefig("fig_dynamics_drive_sizing.png")
