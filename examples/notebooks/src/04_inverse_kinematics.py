# ---
# jupyter:
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 4. Inverse kinematics: the 8 configurations of the IRB 1100
#
# Formula sheet: *Rückwärtskinematik* $\vec\theta = f^{-1}(\vec x)$: "gibt meistens mehrere
# Lösungen, beim ABB IRB1100 gibt es 8 Konfigurationen", and Cartesian moves must keep one
# configuration from start to end, because a configuration change passes a singularity.

# %%
# %matplotlib inline
import numpy as np

import robotik.plotting as rplt
from robotik.errors import SingularityError
from robotik.kinematics import cartesian_path, solve_ik
from robotik.models import irb1100, planar
from robotik.testing import (
    assert_ik_solutions_equal,
    assert_joint_angles_close,
    assert_transform_close,
)
from robotik.transforms import trans_z

np.set_printoptions(precision=4, suppress=True)

# %% [markdown]
# ## Exercise 4.1: a planar 2R arm by hand
#
# Links $l_1 = 0.4$ m, $l_2 = 0.3$ m. From the law of cosines
# $\cos\theta_2 = (x^2 + y^2 - l_1^2 - l_2^2)/(2 l_1 l_2)$: two solutions (elbow up, elbow
# down), $\theta_1 = \operatorname{atan2}(y, x) - \operatorname{atan2}(l_2 s_2, l_1 + l_2 c_2)$.

# %%
l1, l2 = 0.4, 0.3
x, y = 0.45, 0.3
c2 = (x**2 + y**2 - l1**2 - l2**2) / (2 * l1 * l2)
solutions = []
for s2 in (np.sqrt(1 - c2**2), -np.sqrt(1 - c2**2)):
    t2 = np.arctan2(s2, c2)
    t1 = np.arctan2(y, x) - np.arctan2(l2 * s2, l1 + l2 * c2)
    solutions.append([t1, t2])
solutions = np.array(solutions)
np.rad2deg(solutions)

# %% [markdown]
# **Check yourself:** both reach the point (the numeric IK, `solve_ik` with `position_only`,
# finds one of them from each start).

# %%
arm = planar([l1, l2])
for q in solutions:
    np.testing.assert_allclose(arm.forward_kinematics(q)[:2, 3], (x, y), atol=1e-12)
T_target = arm.forward_kinematics(solutions[0])
found = [solve_ik(arm, T_target, q0, position_only=True).q for q0 in ([1.0, 1.0], [0.0, -1.0])]
assert_ik_solutions_equal(found, solutions, atol=1e-6)
print("both configurations found")

# %% [markdown]
# ## Exercise 4.2: the 8 configurations of one IRB 1100 pose
#
# The worked example of the course's IRB 1100 reference (also in the docs page *Inverse
# kinematics*): q = (20, 10, -30, 40, 50, 60) deg.
# `cfx` = 4 [wrist centre behind axis 1] + 2 [behind the lower arm] + [q5 < 0];
# confdata = [cf1, cf4, cf6, cfx] with cf = floor(q / 90 deg).

# %%
robot = irb1100("0.58")
q_ref = np.deg2rad([20, 10, -30, 40, 50, 60])
T = robot.forward_kinematics(q_ref)
sols = robot.inverse_kinematics(T)
print(sols)

# %% [markdown]
# **Worked step: the wrist flip by hand.** Turning axis 4 by 180°, mirroring axis 5 and
# turning axis 6 by 180° brings the tool back to the same pose: from one solution
# $(q_1, q_2, q_3, q_4, q_5, q_6)$ you get a second one
# $(q_1, q_2, q_3, q_4 + 180°, -q_5, q_6 + 180°)$. That doubles 4 arm solutions
# (shoulder front/back, elbow up/down) to 8.

# %%
q_flip = q_ref + np.deg2rad([0, 0, 0, 180, 0, 180])
q_flip[4] = -q_ref[4]
assert_transform_close(robot.forward_kinematics(q_flip), T, atol_position=1e-9)
print("wrist flip", np.rad2deg(q_flip).round(1), "deg reaches the same pose")
assert_joint_angles_close(q_flip, sols.q[1])      # 220 = -140 and 240 = -120 (mod 360 deg)
print("= solution cfx 1 (angles modulo 360 deg)")

# %% [markdown]
# **Check yourself:** every solution reproduces the pose, and the confdata are ABB's.

# %%
for q in sols:
    assert_transform_close(robot.forward_kinematics(q), T, atol_position=1e-9)
expected = [[0, 0, 0, 0], [0, 0, 1, 2], [-2, -2, 1, 4], [-2, -2, 0, 6],
            [0, -2, -2, 1], [0, -2, -1, 3], [-2, 0, -1, 5], [-2, 0, -2, 7]]
got = {tuple(int(v) for v in c) for c in np.asarray(sols.confdata)}
assert got == {tuple(c) for c in expected}
print("8 solutions, confdata as in the reference")

# %%
rplt.plot_configurations(robot, sols);

# %% [markdown]
# ## Exercise 4.3: a straight line keeps its configuration
#
# Move the TCP 10 cm down in configuration cfx 0; then try a move whose end needs the
# flipped wrist: the path must cross the wrist singularity and is refused.

# %%
path = cartesian_path(robot, T, trans_z(-0.10) @ T, 21, cfx=0)
print("solved", len(path.q), "steps, max joint step",
      np.rad2deg(np.abs(np.diff(path.q, axis=0)).max()).round(2), "deg")

# %%
T_flip = robot.forward_kinematics(np.deg2rad([20, 10, -30, 40, -50, 60]))
try:
    cartesian_path(robot, T, T_flip, 41, cfx=0)
except SingularityError as err:
    print("refused:", err)
