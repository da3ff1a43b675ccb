"""Tour chapter "ik": the 8 configurations of one IRB 1100 pose, numeric IK, and a Cartesian
line that must stop at the wrist singularity (the sheet's Rueckwaertskinematik)."""

from __future__ import annotations

from typing import Any

import numpy as np

from robotik.errors import SingularityError
from robotik.kinematics import cartesian_path, solve_ik
from robotik.models import irb1100


def run(ctx: Any) -> None:
    """Print the inverse-kinematics chapter."""
    robot = irb1100("0.58")
    q = np.deg2rad([20.0, 10.0, -30.0, 40.0, 50.0, 60.0])
    T = robot.forward_kinematics(q)
    ctx.heading("Inverse kinematics: one pose of the IRB 1100, eight configurations")
    ctx.print("'gibt meistens mehrere Loesungen, beim ABB IRB1100 gibt es 8 Konfigurationen'")
    ctx.print(f"TCP pose T = T_base_tool0 from q = {np.rad2deg(q).round(1).tolist()} deg:")
    for row in np.round(T, 4) + 0.0:
        ctx.print("    " + " ".join(f"{v:>8.4f}" for v in row))
    ctx.print("robot.inverse_kinematics(T):")
    sols = robot.inverse_kinematics(T)
    ctx.print(sols)
    errors = [np.abs(robot.forward_kinematics(x) - T).max() for x in sols]
    ctx.print(f"  every solution reproduces the pose: max |FK(q) - T| = {max(errors):.0e}")
    ctx.print("  cfx = 4 [wrist centre behind axis 1] + 2 [behind the lower arm] + [q5 < 0];")
    ctx.print("  cf1, cf4, cf6 = floor(q / 90 deg) of axes 1, 4, 6 (ABB confdata)")
    every = robot.inverse_kinematics(T, all_turns=True)
    ctx.print(f"  axes 1, 4, 6 turn beyond +-180 deg: with all 2 pi copies, {every.n_valid} "
              "joint vectors reach the pose")

    ctx.print()
    ctx.print("Wrist singularity (q5 = 0): only q4 + q6 is determined, q4 is kept at q_near")
    q_sing = np.deg2rad([20.0, 10.0, -30.0, 40.0, 0.0, 60.0])
    wrist = robot.inverse_kinematics(robot.forward_kinematics(q_sing),
                                     q_near=np.deg2rad([0, 0, 0, 75, 0, 0]))
    k = int(wrist.best_index)
    ctx.print(f"  q_near[3] = 75 deg -> q4 = {np.rad2deg(wrist.q[k, 3]):.1f} deg, "
              f"q6 = {np.rad2deg(wrist.q[k, 5]):.1f} deg (q4 + q6 = 100 deg); "
              f"{wrist.n_valid} of 8 slots valid (slot 1 merges into slot 0), flagged "
              f"singular: {bool(wrist.wrist_singular[k])}")

    ctx.print()
    ctx.print("Numeric IK for any chain: solve_ik (Levenberg-Marquardt, joint limits)")
    res = solve_ik(robot, T, np.deg2rad([0, 0, 0, 0, 30, 0]))
    ctx.print(f"  from q0 = [0, 0, 0, 0, 30, 0] deg: {res.message}")
    ctx.print(f"  q = {np.round(np.rad2deg(res.q), 3).tolist()} deg")

    ctx.print()
    ctx.print("Cartesian straight lines keep one configuration ('Anfangs- und Endlage")
    ctx.print("dieselbe Konfiguration, da beim Wechsel ... singulaere Lagen auftreten'):")
    T_down = T.copy()
    T_down[2, 3] -= 0.10
    ctx.print(f"  10 cm down: {cartesian_path(robot, T, T_down, 21).message}")
    flipped = robot.forward_kinematics(np.deg2rad([20.0, 10.0, -30.0, 40.0, -50.0, 60.0]))
    try:
        cartesian_path(robot, T, flipped, 41)
    except SingularityError as err:
        ctx.print(f"  to the flipped wrist (q5 = -50 deg): SingularityError: {err}")
    if ctx.plots_dir is not None:
        from robotik.plotting import plot_configurations

        art = plot_configurations(robot, sols, ncols=4)
        ctx.save_figure(art.figure, "ik_configurations")
