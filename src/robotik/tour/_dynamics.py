"""Tour chapter "dynamics": gravity and inverse-dynamics torques of the IRB 1100."""

from __future__ import annotations

from typing import Any

import numpy as np

from robotik.drives import LinearDrive
from robotik.models import irb1100
from robotik.trajectories import quintic


def _row(label: str, values: np.ndarray, width: int = 8) -> str:
    values = np.round(values, 2) + 0.0  # no "-0.00"
    return f"  {label:<24}" + "".join(f"{v:>{width}.2f}" for v in values)


def run(ctx: Any) -> None:
    """Print gravity torques, the terms of an inverse-dynamics move and a drive sizing."""
    robot = irb1100()
    chain = robot.chain
    ctx.heading("Dynamics: tau = M(q) qdd + V(q, qd) qd + F(qd) + G(q) + J^T f")
    ctx.print(f"Model {robot.name}: link masses {np.round(chain.masses, 2).tolist()} kg "
              f"(total {chain.masses.sum():.1f} kg, approximate inertials),")
    ctx.print(f"  viscous friction {chain.viscous.tolist()} N m s/rad,")
    ctx.print(f"  Coulomb friction {chain.coulomb.tolist()} N m.")

    ctx.print()
    ctx.print("Gravity torques G(q) (N m): what the drives hold at rest")
    ctx.print("  " + " " * 24 + "".join(f"{'J' + str(i + 1):>8}" for i in range(6)))
    poses = {
        "home (0, 0, 0, ...)": [0, 0, 0, 0, 0, 0],
        "reach forward (q2=60)": [0, 60, -60, 0, 0, 0],
        "folded (q2=-30, q3=30)": [0, -30, 30, 0, 60, 0],
        "upper arm forward q2=90": [0, 90, -90, 0, 0, 0],
    }
    for label, deg in poses.items():
        ctx.print(_row(label, robot.gravity_torques(np.deg2rad(deg))))

    # a 1 s rest-to-rest move of joints 1-3 (batched: every sample in one call)
    q_start = np.deg2rad([-60, 0, 0, 0, 30, 0])
    q_goal = np.deg2rad([60, 50, -40, 90, 60, 90])
    move = quintic(q_start, q_goal, 1.0).resample(0.005)
    t, q, qd, qdd = move.t, move.q, move.qd, move.qdd
    M = robot.mass_matrix(q)
    terms = {
        "M qdd": np.einsum("...ij,...j->...i", M, qdd),
        "V qd": robot.velocity_torques(q, qd),
        "F(qd)": robot.friction_torques(qd),
        "G(q)": robot.gravity_torques(q),
    }
    tau = robot.inverse_dynamics(q, qd, qdd)
    ctx.print()
    ctx.print("A 1 s quintic move (all joints): peak |torque| of each term (N m)")
    ctx.print("  " + " " * 24 + "".join(f"{'J' + str(i + 1):>8}" for i in range(6)))
    for label, value in terms.items():
        ctx.print(_row(label, np.abs(value).max(axis=0)))
    ctx.print(_row("tau (inverse dynamics)", np.abs(tau).max(axis=0)))
    check = sum(terms.values()) - tau
    ctx.print(f"  sum of the terms - RNEA: {np.abs(check).max():.1e} N m")

    # the 1-DOF drive of the sheet: sizing for a trapezoidal velocity profile
    drive = LinearDrive(mass=12.0, viscous=40.0, coulomb=15.0, weight=12.0 * 9.81)
    v_max, a_max = 0.5, 2.0
    ctx.print()
    ctx.print("1-DOF vertical drive (m = 12 kg, f_v = 40 N s/m, f_c = 15 N, g = m 9.81):")
    for phase, a, v in (("accelerate", a_max, v_max), ("cruise", 0.0, v_max),
                        ("brake", -a_max, v_max)):
        ctx.print(f"  {phase:<11} a = {a:+.1f} m/s^2, v = {v:.1f} m/s: F = "
                  f"{float(drive.force(acceleration=a, velocity=v)):7.1f} N")

    if ctx.plots_dir is not None:
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(1, 3, figsize=(12, 3.5), sharex=True)
        for j, ax in enumerate(axes):
            for label, value in terms.items():
                ax.plot(t, value[:, j], label=label)
            ax.plot(t, tau[:, j], "k", lw=2, label="tau")
            ax.set_title(f"joint {j + 1}")
            ax.set_xlabel("t (s)")
        axes[0].set_ylabel("torque (N m)")
        axes[0].legend(fontsize=8)
        fig.tight_layout()
        ctx.save_figure(fig, "dynamics_torque_terms")
