# ---
# jupyter:
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 3. Denavit-Hartenberg parameters and forward kinematics
#
# Formula sheet: *Denavit-Hartenberg Parameter*, *Vorwärtskinematik* $\vec x = f(\vec\theta)$.
#
# robotik's default is the sheet's (modified, Craig) convention:
# $T_i = R_x(\alpha_{i-1})\,T_x(a_{i-1})\,R_z(\theta_i)\,T_z(d_i)$.
# (ERRATA: the sheet's product ends in $T_{trans}(X, d_i)$; it must be $T_{trans}(Z, d_i)$.
# The printed 4x4 matrix is right.)

# %%
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np

import robotik.plotting as rplt
import robotik.transforms as tf
from robotik.models import irb1100, planar
from robotik.robots import SerialRobot, dh_modified
from robotik.testing import assert_transform_close

np.set_printoptions(precision=4, suppress=True)

# %% [markdown]
# ## Exercise 3.1: one DH transform
#
# Write out $T_i$ for $\alpha_{i-1} = -90°$, $a_{i-1} = 0.01$ m, $\theta_i = 30°$,
# $d_i = 0.3$ m with the sheet's 4x4 matrix and compare with `dh_modified`. (If you build it
# as a product instead, the last factor is $T_{trans}(Z, d_i)$, not the sheet's
# $T_{trans}(X, d_i)$: see the ERRATA note above.)

# %%
alpha, a, theta, d = np.deg2rad(-90.0), 0.01, np.deg2rad(30.0), 0.3
ca, sa, ct, st = np.cos(alpha), np.sin(alpha), np.cos(theta), np.sin(theta)
T_sheet = np.array([[ct, -st, 0.0, a],
                    [ca * st, ca * ct, -sa, -d * sa],
                    [sa * st, sa * ct, ca, d * ca],
                    [0.0, 0.0, 0.0, 1.0]])
assert_transform_close(dh_modified(alpha, a, theta, d), T_sheet)
T_product = tf.rot_x(alpha) @ tf.trans_x(a) @ tf.rot_z(theta) @ tf.trans_z(d)
assert_transform_close(T_product, T_sheet)
print(T_sheet)

# %% [markdown]
# ## Exercise 3.2: a planar 2R arm from its DH table
#
# Links 0.4 m and 0.3 m; both joints about z. Rows $(\alpha_{i-1}, a_{i-1}, \theta_i, d_i)$;
# the last link is the tool, a fixed transform $T_x(0.3)$ (DH has no tool frame, so it is
# explicit).

# %%
from robotik.transforms import trans_x

arm = SerialRobot.from_modified_dh([(0, 0, 0, 0), (0, 0.4, 0, 0)], tool=trans_x(0.3),
                                   name="my 2R arm")
q = np.deg2rad([30.0, 45.0])
T = arm.forward_kinematics(q)
x = 0.4 * np.cos(q[0]) + 0.3 * np.cos(q.sum())
y = 0.4 * np.sin(q[0]) + 0.3 * np.sin(q.sum())
print("forward_kinematics:", T[:3, 3], "m")
print(f"by hand:            x = {x:.4f} m, y = {y:.4f} m")
np.testing.assert_allclose(T[:2, 3], (x, y), atol=1e-12)

# %% [markdown]
# **Check yourself** against the library's planar arm:

# %%
assert_transform_close(arm.forward_kinematics(q), planar([0.4, 0.3]).forward_kinematics(q))
print("same pose")

# %% [markdown]
# ## The IRB 1100: DH table and home pose
#
# The flange at $q = 0$ lies at (364, 0, 617) mm for the 0.58 variant, tool z along base +x.

# %%
robot = irb1100("0.58")
robot

# %%
T_home = robot.forward_kinematics(np.zeros(6))
print(np.round(T_home, 4))
assert_transform_close(T_home,
                       np.array([[0, 0, 1, 0.364], [0, 1, 0, 0], [-1, 0, 0, 0.617],
                                 [0, 0, 0, 1.0]]), atol_position=1e-9)

# %%
q = np.deg2rad([20, 10, -30, 40, 50, 60])
ax = plt.figure().add_subplot(projection="3d")
rplt.plot_robot(robot, q, ax=ax, frames=True)
ax.set_title("IRB 1100 at q = (20, 10, -30, 40, 50, 60) deg");

# %% [markdown]
# ## Batches
#
# Forward kinematics of 10 000 configurations in one call:

# %%
rng = np.random.default_rng(1)
qs = rng.uniform(robot.lower, robot.upper, size=(10_000, 6))
print(robot.forward_kinematics(qs).shape, robot.link_frames(qs).shape)
