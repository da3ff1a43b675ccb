"""Point-to-point profiles for the same move: cubic, quintic, trapezoidal and S-curve."""

import matplotlib.pyplot as plt
import numpy as np

from robotik.trajectories import cubic, quintic, scurve, trapezoidal


def make_figure():
    v, a, j = 1.0, 2.0, 10.0
    lspb = trapezoidal(0.0, 1.0, v_max=v, a_max=a)
    profiles = {
        "cubic": cubic(0.0, 1.0, lspb.duration),
        "quintic": quintic(0.0, 1.0, lspb.duration),
        "trapezoidal (LSPB)": lspb,
        "S-curve": scurve(0.0, 1.0, v_max=v, a_max=a, j_max=j),
    }
    fig, axes = plt.subplots(4, 1, figsize=(7, 8), sharex=True, layout="constrained")
    for k, (name, traj) in enumerate(profiles.items()):
        t = np.linspace(0.0, traj.duration, 2001)
        q, qd, qdd = (x[:, 0] for x in traj.sample(t))
        for ax, y in zip(axes[:3], (q, qd, qdd), strict=True):
            ax.plot(t, y, color=f"C{k}", label=name)
        if traj.qddd is not None:  # None for the LSPB: its acceleration steps
            axes[3].plot(t, traj.jerk(t)[:, 0], color=f"C{k}", label=name)
    for ax, label in zip(axes, ("q (rad)", "qd (rad/s)", "qdd (rad/s²)", "jerk (rad/s³)"),
                         strict=True):
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[0].set_title("0 -> 1 rad: v_max = 1 rad/s, a_max = 2 rad/s², j_max = 10 rad/s³")
    axes[3].set_xlabel("t (s)")
    axes[3].set_ylim(-40, 40)
    return fig


if __name__ == "__main__":
    make_figure().savefig("fig_motion_profiles.png")
