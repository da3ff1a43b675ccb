"""The worked example of irb1100.md: one TCP pose of the IRB 1100-4/0.58, eight configurations.

Prints the 8 analytic solutions with ABB confdata, checks each against forward kinematics,
then solves the same pose numerically and plans a straight line that keeps one configuration.
"""

import numpy as np

from robotik.errors import SingularityError
from robotik.kinematics import cartesian_path, solve_ik
from robotik.models import irb1100

robot = irb1100("0.58")
q = np.deg2rad([20, 10, -30, 40, 50, 60])
T = robot.forward_kinematics(q)
print(f"{robot.name}: TCP at {np.round(T[:3, 3] * 1000, 1)} mm")

solutions = robot.inverse_kinematics(T)
print(solutions)
print()
print("cfx  confdata            position error   |R - R_target| (Frobenius)")
for k in np.flatnonzero(solutions.valid):
    F = robot.forward_kinematics(solutions.q[k])
    dp = np.linalg.norm(F[:3, 3] - T[:3, 3])
    dr = np.linalg.norm(F[:3, :3] - T[:3, :3])
    print(f"{k:3d}  {solutions.confdata[k].tolist()!s:18s}  {dp:.1e} m        {dr:.1e}")

# all 2 pi copies inside the ranges of axes 1, 4, 6 (+-230, +-230, +-400 deg)
every = robot.inverse_kinematics(T, all_turns=True)
print(f"\nwith all turns: {every.n_valid} joint vectors within the ranges reach this pose")

# numeric IK from a start near configuration 0 finds the same joint angles
result = solve_ik(robot, T, np.deg2rad([0, 0, 0, 0, 30, 0]))
print(f"\nsolve_ik: {result.message}")
print("  q =", np.round(np.rad2deg(result.q), 3), "deg")

# a straight line 10 cm down keeps configuration 0 ...
T_goal = T.copy()
T_goal[2, 3] -= 0.10
path = cartesian_path(robot, T, T_goal, 21)
print(f"\ncartesian_path: {path.message}")
# ... a line to the pose of the flipped wrist passes close to q5 = 0 (q4 and q6 turn half a
# turn in a short piece): 41 steps are too coarse, 401 follow it in the same configuration
flipped = robot.forward_kinematics(np.deg2rad([20, 10, -30, 40, -50, 60]))
try:
    cartesian_path(robot, T, flipped, 41)
except SingularityError as err:
    print(f"cartesian_path to the flipped wrist: {err}")
close = cartesian_path(robot, T, flipped, 401)
print(f"with 401 steps: {close.message}")
# ... and a line through q5 = 0 needs a configuration change, whatever the steps
T_a = robot.forward_kinematics(np.deg2rad([0, 10, -20, 0, 40, 0]))
T_b = robot.forward_kinematics(np.deg2rad([0, 10, -20, 0, -40, 0]))
try:
    cartesian_path(robot, T_a, T_b, 401)
except SingularityError as err:
    print(f"cartesian_path through q5 = 0: {err}")
