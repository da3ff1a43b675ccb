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
# Move the TCP 10 cm down in configuration cfx 0. Then move to the pose of the flipped
# wrist (q5 = -50 deg): in cfx 0 that pose has q5 = +50 deg with q4 and q6 turned by half a
# turn, so the line needs no configuration change, but it passes close to q5 = 0, where q4
# and q6 turn fast. With 41 steps the joints jump and the path is refused ("without
# crossing it"); with 401 steps it succeeds. A line that really crosses q5 = 0 (here: q5
# from 40 to -40 deg in the plane of the arm) is refused with any number of steps.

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
close = cartesian_path(robot, T, T_flip, 401, cfx=0)
print("401 steps:", close.success, "ends at", np.rad2deg(close.q[-1]).round(1), "deg,",
      "smallest |sin q5|", close.factors[:, 0].min().round(4))

# %%
T_a = robot.forward_kinematics(np.deg2rad([0, 10, -20, 0, 40, 0]))
T_b = robot.forward_kinematics(np.deg2rad([0, 10, -20, 0, -40, 0]))
for steps in (41, 401):
    across = cartesian_path(robot, T_a, T_b, steps, on_failure="report")
    print(steps, "steps:", across.success, across.singularity, "cfx after:", across.cfx_after)

# %% [markdown]
# ## Exercise 4.4: the closed form of the IRB 1100, step by step (OPW)
#
# The IRB 1100 is an *ortho-parallel* arm with a *spherical wrist*: axes 2 and 3 are
# parallel, and axes 4, 5, 6 meet in one point, the wrist centre. That splits the problem
# (Pieper): the first three joints place the wrist centre, the last three orient the tool.
# robotik's analytic solver follows Brandstötter, Angerer and Hofbaur (2014), with seven
# lengths (`robot.opw_parameters`): $c_1$ base height, $c_2$ lower arm, $c_3$ upper arm,
# $c_4$ wrist to flange, $a_1$, $a_2$, $b$ small offsets. The OPW angles $\theta_i$ map to
# the robot's joints by $q_i = \text{sign}_i (\theta_i + \text{offset}_i)$.

# %%
p = robot.opw_parameters
print(p)
R_target, p_target = T[:3, :3], T[:3, 3]

# %% [markdown]
# **Step 1: the wrist centre.** It lies $c_4$ behind the flange along the tool's $z$ axis:
# $\vec c = \vec p - c_4\, R\, \vec e_z$.

# %%
c = p_target - p.c4 * R_target[:, 2]
print("wrist centre", c.round(4), "m")

# %% [markdown]
# **Step 2: axis 1** turns the arm's plane towards the wrist centre, facing it (front) or
# turned away by 180° (back): $\theta_1 = \operatorname{atan2}(c_y, c_x) -
# \operatorname{atan2}(b, n_{x1} + a_1)$ or that $+ \pi$ with the second atan2 added, where
# $n_{x1} = \sqrt{c_x^2 + c_y^2 - b^2} - a_1$ is the wrist centre's distance from axis 2 in
# the arm's plane.

# %%
n_x1 = np.sqrt(c[0] ** 2 + c[1] ** 2 - p.b**2) - p.a1
theta1_front = np.arctan2(c[1], c[0]) - np.arctan2(p.b, n_x1 + p.a1)
theta1_back = np.arctan2(c[1], c[0]) + np.arctan2(p.b, n_x1 + p.a1) - np.pi
print("theta1 front / back:", np.rad2deg([theta1_front, theta1_back]).round(3), "deg")

# %% [markdown]
# **Step 3: the elbow, by the law of cosines.** In the arm's plane the lower arm ($c_2$)
# and the upper arm to the wrist centre ($k = \sqrt{a_2^2 + c_3^2}$) form a triangle with
# the distance $s_1 = \sqrt{n_{x1}^2 + (c_z - c_1)^2}$ from axis 2 to the wrist centre:
#
# $$\theta_3 = \pm\arccos\frac{s_1^2 - c_2^2 - k^2}{2 c_2 k} - \operatorname{atan2}(a_2, c_3),
# \qquad
# \theta_2 = \mp\arccos\frac{s_1^2 + c_2^2 - k^2}{2 s_1 c_2} + \operatorname{atan2}(n_{x1},
# c_z - c_1).$$
#
# The two signs are elbow up and elbow down; with the back shoulder ($s_2$, with
# $n_{x1} + 2a_1$ instead of $n_{x1}$) that makes four arm solutions. When $s_1 = c_2 + k$
# the arccos is 0 for both signs: the stretched arm (Strecklage), where the two elbow
# solutions meet; beyond it no solution exists.

# %%
k = np.hypot(p.a2, p.c3)
s1 = np.hypot(n_x1, c[2] - p.c1)
elbow = np.arccos((s1**2 - p.c2**2 - k**2) / (2 * p.c2 * k))
shoulder = np.arccos((s1**2 + p.c2**2 - k**2) / (2 * s1 * p.c2))
theta2 = -shoulder + np.arctan2(n_x1, c[2] - p.c1)
theta3 = elbow - np.arctan2(p.a2, p.c3)
arm = np.array([theta1_front, theta2, theta3])
q_arm = np.array(p.signs[:3]) * (arm + np.array(p.offsets[:3]))
print("q1..q3 =", np.rad2deg(q_arm).round(3), "deg")
assert_joint_angles_close(q_arm, sols.q[0][:3])

# %% [markdown]
# **Step 4: the wrist.** With the arm fixed, the wrist's rotation is
# ${}^3R_6 = ({}^0R_3)^T\,{}^0R_6$, and axes 4, 5, 6 form Z-Y-Z-like Euler angles of it: the
# entry $m = ({}^0R_6 \vec e_z) \cdot (\text{axis 4's direction})$ gives
# $\theta_5 = \pm\arccos m$, then $\theta_4$ and $\theta_6$ follow by atan2 (the paper's
# eq. 12). The two signs of $\theta_5$ are the wrist flip, and at $\sin\theta_5 = 0$ only
# $\theta_4 + \theta_6$ is determined: the wrist singularity, just like gimbal lock.

# %%
s1_, c1_ = np.sin(arm[0]), np.cos(arm[0])
s23, c23 = np.sin(arm[1] + arm[2]), np.cos(arm[1] + arm[2])
Rt = R_target
m = Rt[0, 2] * s23 * c1_ + Rt[1, 2] * s23 * s1_ + Rt[2, 2] * c23
theta4 = np.arctan2(Rt[1, 2] * c1_ - Rt[0, 2] * s1_,
                    Rt[0, 2] * c23 * c1_ + Rt[1, 2] * c23 * s1_ - Rt[2, 2] * s23)
theta5 = np.arctan2(np.sqrt(1 - m * m), m)
theta6 = np.arctan2(Rt[0, 1] * s23 * c1_ + Rt[1, 1] * s23 * s1_ + Rt[2, 1] * c23,
                    -Rt[0, 0] * s23 * c1_ - Rt[1, 0] * s23 * s1_ - Rt[2, 0] * c23)
q_wrist = np.array(p.signs[3:]) * (np.array([theta4, theta5, theta6]) + np.array(p.offsets[3:]))
q_by_hand = np.concatenate([q_arm, q_wrist])
print("q by hand =", np.rad2deg(q_by_hand).round(3), "deg")
assert_joint_angles_close(q_by_hand, q_ref)
assert_transform_close(robot.forward_kinematics(q_by_hand), T, atol_position=1e-9)
print("the four steps reproduce solution cfx 0 and the pose")

# %% [markdown]
# ### Your turn
#
# 1. Compute the **elbow-down** arm solution: take the other signs in step 3 and check that
#    it equals the solution with label `'front, elbow down, no flip'` (`sols.labels`).
# 2. Move the target 0.30 m further out along the base x axis. What does step 3 say (look
#    at the argument of the arccos)? What does `robot.inverse_kinematics` return then?

# %%
q_arm_elbow_down = None   # your turn: q1..q3 in rad, shape (3,)

# %%
if q_arm_elbow_down is None:
    print("your turn: fill in q_arm_elbow_down above, then run this cell")
else:
    slot = sols.labels.index("front, elbow down, no flip")
    assert_joint_angles_close(q_arm_elbow_down, sols.q[slot][:3], atol=1e-9)
    print("correct: that is slot", slot)
