"""Tour chapter "dh": the IRB 1100's DH tables (modified and standard), the sheet's DH
transform with its erratum, and forward kinematics at the home pose and one more pose."""

from __future__ import annotations

from typing import Any

import numpy as np

from robotik.models import irb1100, irb1100_dh_rows
from robotik.robots import SerialRobot, dh_modified


def _table(robot: SerialRobot) -> str:
    """The DH table the robot was built from (the full description if it has none)."""
    return robot.dh.format() if robot.dh is not None else repr(robot)


def _pose_lines(T: np.ndarray, indent: str = "    ") -> list[str]:
    """The whole 4x4 transform (translation in m), then the position in mm."""
    M = np.round(T, 4) + 0.0  # no "-0.0000"
    p = np.round(T[:3, 3] * 1000, 1) + 0.0
    lines = [indent + " ".join(f"{v:>8.4f}" for v in row) for row in M]
    lines.append(indent + f"position (mm): ({p[0]:.1f}, {p[1]:.1f}, {p[2]:.1f})")
    return lines


def run(ctx: Any) -> None:
    """Print the DH chapter."""
    robot = irb1100("0.58")
    ctx.heading("Denavit-Hartenberg: the IRB 1100-4/0.58 (modified DH, the sheet's form)")
    ctx.print("T_i = Rot(X, alpha_{i-1}) Trans(X, a_{i-1}) Rot(Z, theta_i) Trans(Z, d_i)")
    ctx.print("(erratum: the sheet writes the last factor as Trans(X, d_i); its 4x4 matrix")
    ctx.print(" is right, and Trans(Z, d_i) is what that matrix is.)")
    ctx.print(_table(robot))

    standard = SerialRobot.from_standard_dh(irb1100_dh_rows("0.58", "standard"))
    ctx.print()
    ctx.print("The same arm in standard DH, T_i = Rot(Z, theta_i) Trans(Z, d_i) Trans(X, a_i) "
              "Rot(X, alpha_i):")
    ctx.print(_table(standard))

    ctx.print()
    ctx.print("Home pose q = 0: upper arm vertical, forearm along +x; T_base_tool0 =")
    T0 = robot.forward_kinematics(np.zeros(6))
    for line in _pose_lines(T0):
        ctx.print(line)
    rows = irb1100_dh_rows("0.58", "modified")
    T = np.eye(4)
    for alpha_prev, a_prev, theta, d in rows:
        T = T @ dh_modified(alpha_prev, a_prev, theta, d)
    ctx.print(f"  product of the six dh_modified matrices: max |difference| = "
              f"{np.abs(T - T0).max():.0e}")

    ctx.print()
    ctx.print("Joint frame origins at q = 0 (mm): where the sheet's frames sit on the axes")
    F = robot.link_frames(np.zeros(6))
    for i in range(1, 7):
        p = np.round(F[i, :3, 3] * 1000, 1) + 0.0
        z = np.round(F[i, :3, 2], 3) + 0.0
        ctx.print(f"  frame {i}: origin ({p[0]:6.1f}, {p[1]:6.1f}, {p[2]:6.1f})  "
                  f"z axis ({z[0]:.0f}, {z[1]:.0f}, {z[2]:.0f})")
    ctx.print("  frames 4, 5 (and the wrist centre) coincide: a spherical wrist")

    q = np.deg2rad([20.0, 10.0, -30.0, 40.0, 50.0, 60.0])
    ctx.print()
    ctx.print("q = (20, 10, -30, 40, 50, 60) deg: T_base_tool0 =")
    Tq = robot.forward_kinematics(q)
    for line in _pose_lines(Tq):
        ctx.print(line)
    diff = np.abs(standard.forward_kinematics(q) - Tq).max()
    ctx.print(f"  standard DH gives the same flange pose: max |difference| = {diff:.0e}")
    Q = np.random.default_rng(0).uniform(robot.lower, robot.upper, (100_000, 6))
    ctx.print(f"  batched: {Q.shape[0]} configurations in one call -> "
              f"{robot.forward_kinematics(Q).shape}")

    if ctx.plots_dir is not None:
        import matplotlib.pyplot as plt

        from robotik.plotting import plot_robot

        fig = plt.figure(figsize=(9, 4.5))
        for k, (qq, title) in enumerate(((np.zeros(6), "home pose q = 0"),
                                         (q, "q = (20, 10, -30, 40, 50, 60) deg"))):
            ax = fig.add_subplot(1, 2, k + 1, projection="3d")
            plot_robot(robot, qq, ax=ax, frames=True)
            ax.set_title(title)
        ctx.save_figure(fig, "dh_irb1100")
