# ---
# jupyter:
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 7. Parallel robots: Delta robot and Stewart-Gough platform
#
# Formula sheet: *Parallelroboter*. For parallel robots the roles swap: the inverse
# kinematics is easy and closed-form, the forward kinematics is in general not symbolic.

# %%
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np

import robotik.plotting as rplt
import robotik.rotations as rot
import robotik.transforms as tf
from robotik.parallel import DeltaRobot, StewartPlatform
from robotik.testing import assert_joint_angles_close, assert_transform_close

np.set_printoptions(precision=4, suppress=True)

# %% [markdown]
# ## Exercise 7.1: Delta robot, inverse and forward kinematics
#
# Three rotary actuators at 0, 120, 240 deg; base radius 0.2 m, effector radius 0.05 m,
# upper arms 0.3 m, forearms 0.8 m. For an effector position p each arm's angle follows from
# one equation in its own plane (closed form). The forward kinematics intersects three
# spheres (still closed form for the Delta).

# %%
delta = DeltaRobot(base_radius=0.2, effector_radius=0.05, upper_arm=0.3, forearm=0.8)
p = np.array([0.05, -0.1, -0.75])
theta = delta.inverse_kinematics(p)
print("actuator angles", np.rad2deg(theta), "deg")
print("back to p      ", delta.forward_kinematics(theta))

# %% [markdown]
# **Check yourself:** each forearm keeps its length.

# %%
elbows = delta.elbows(theta)
joints = delta.effector_joints(p)
np.testing.assert_allclose(np.linalg.norm(joints - elbows, axis=-1), 0.8, atol=1e-12)
print("forearm lengths", np.linalg.norm(joints - elbows, axis=-1), "m")
assert_joint_angles_close(delta.inverse_kinematics(delta.forward_kinematics(theta)), theta,
                          atol=1e-9)
print("IK(FK(theta)) = theta")

# %%
ax = plt.figure().add_subplot(projection="3d")
rplt.plot_parallel(delta, p, ax=ax)
cloud = delta.workspace(2000, np.random.default_rng(0))
ax.scatter(*cloud.T, s=2, alpha=0.4, color="tab:purple", label="reachable effector positions")
ax.legend(loc="upper left", fontsize="small")
ax.set_title("Delta robot at p = (0.05, -0.1, -0.75) m and its workspace");

# %% [markdown]
# ## Exercise 7.2: Stewart platform, inverse kinematics in one line
#
# Leg $i$ runs from base point $b_i$ to platform point $a_i$:
# $l_i = \lVert \vec p + R\,\vec a_i - \vec b_i \rVert$.

# %%
sp = StewartPlatform.hexagonal(0.5, 0.3, np.deg2rad(20.0), np.deg2rad(20.0))
T = tf.transform_from(rot.matrix_from_euler(np.deg2rad([5.0, -3.0, 10.0]), "xyz",
                                            extrinsic=True), [0.02, -0.01, 0.6])
lengths = sp.inverse_kinematics(T)
by_hand = np.linalg.norm(T[:3, 3] + sp.platform_points @ T[:3, :3].T - sp.base_points, axis=1)
print("leg lengths", lengths, "m")
np.testing.assert_allclose(lengths, by_hand)

# %% [markdown]
# ## Exercise 7.3: forward kinematics by Newton-Raphson
#
# Six equations $l_i(\vec p, R) = l_i^*$ in six unknowns, solved numerically from a guess.

# %%
result = sp.forward_kinematics(lengths, T_guess=tf.trans_z(0.55))
print(f"converged: {result.success}, {result.iterations} iterations, "
      f"residual {result.residual:.1e} m")
assert_transform_close(result.T, T, atol_position=1e-9)

# %% [markdown]
# The same lengths admit several poses (assembly modes); up to 40 in general. Each pose
# has a mirror image reflected through the base plane (negative height): mathematically a
# solution, physically the platform hanging below the base.

# %%
modes = sp.all_solutions(lengths, 300, np.random.default_rng(1))
print(len(modes), "assembly modes found; heights", np.round(modes[:, 2, 3], 3))

# %%
ax = plt.figure().add_subplot(projection="3d")
rplt.plot_parallel(sp, T, ax=ax)
ax.set_title("Stewart platform: base (black), legs (grey), platform (orange)");
