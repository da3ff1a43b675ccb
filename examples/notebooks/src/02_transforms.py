# ---
# jupyter:
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 2. Homogeneous transforms
#
# Formula sheet: *Rotation und Translation*, *homogene Transformation*:
# $\begin{bmatrix}\vec o_R \\ 1\end{bmatrix} = T \begin{bmatrix}\vec r \\ 1\end{bmatrix}$ with
# $T = \begin{bmatrix} R & \vec o_P \\ 0^T & 1\end{bmatrix}$.
#
# `T_a_b` maps points in frame b to frame a, so subscripts cancel: `T_a_c = T_a_b @ T_b_c`.

# %%
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np

import robotik.plotting as rplt
import robotik.rotations as rot
import robotik.transforms as tf
from robotik.testing import assert_transform_close

np.set_printoptions(precision=4, suppress=True)

# %% [markdown]
# ## Exercise 2.1: a point in two frames
#
# Frame 1 lies at $\vec o_P = (1, 2, 0)$ m in frame 0, turned by 90 deg about z. A point has
# coordinates $\vec r = (0.5, 0, 0)$ m in frame 1. Compute $\vec o_R = \vec o_P + R \vec r$.

# %%
T_0_1 = tf.transform_from(rot.rot_z(np.pi / 2), [1.0, 2.0, 0.0])
r = np.array([0.5, 0.0, 0.0])
o_R = T_0_1[:3, 3] + T_0_1[:3, :3] @ r
print("o_P + R r =", o_R, "m;  T [r; 1] =", tf.apply_transform(T_0_1, r), "m")

# %% [markdown]
# ## Exercise 2.2: chains and inverses
#
# A camera frame c sits 0.3 m above frame 1, looking down (turned by 180 deg about x).
# Compute `T_0_c` and its inverse; the inverse uses $R^T$ and $-R^T \vec o_P$, never a
# general matrix inverse.

# %%
T_1_c = tf.trans_z(0.3) @ tf.rot_x(np.pi)
T_0_c = T_0_1 @ T_1_c
T_c_0 = tf.invert_transform(T_0_c)
print(T_0_c)
assert_transform_close(T_c_0 @ T_0_c, np.eye(4))
print("check: T_c_0 @ T_0_c = I")

# %% [markdown]
# **Worked solution for the inverse.** With $R = R_z(90°) R_x(180°)$ and
# $\vec o_P = (1, 2, 0.3)$ m, ${}^cT_0 = \begin{bmatrix} R^T & -R^T\vec o_P \\ 0^T & 1
# \end{bmatrix}$. **Check yourself:** build it by hand and compare; then the origin of
# frame 0 seen from the camera is the translation column $-R^T \vec o_P$.

# %%
R_0c, o_0c = T_0_c[:3, :3], T_0_c[:3, 3]
T_c_0_by_hand = np.eye(4)
T_c_0_by_hand[:3, :3] = R_0c.T
T_c_0_by_hand[:3, 3] = -R_0c.T @ o_0c
assert_transform_close(T_c_0, T_c_0_by_hand)
p_c = tf.apply_transform(T_c_0, [0.0, 0.0, 0.0])
np.testing.assert_allclose(p_c, -R_0c.T @ o_0c, atol=1e-12)
print("origin of frame 0 in camera coordinates:", p_c, "m")

# %%
ax = plt.figure().add_subplot(projection="3d")
rplt.plot_frame(np.eye(4), ax=ax, length=0.5, label="0")
rplt.plot_frame(T_0_1, ax=ax, length=0.5, label="1")
rplt.plot_frame(T_0_c, ax=ax, length=0.3, label="c")
rplt.set_axes_equal(ax)
ax.set_title("frames 0, 1 and camera c");

# %% [markdown]
# ## Exercise 2.3: a robot cell, frame by frame
#
# A robot stands on a pedestal: its base frame b is 0.5 m above the world frame w and turned
# by 30 deg about z. Its flange f is at `T_b_f` (given by the forward kinematics), a gripper
# adds a tool frame t 0.15 m along the flange's z. A workpiece p lies on a table at
# `T_w_p`. Where is the workpiece seen from the tool, `T_t_p`? Write the chain so that the
# subscripts cancel:
# $${}^tT_p = ({}^wT_b\,{}^bT_f\,{}^fT_t)^{-1}\;{}^wT_p .$$

# %%
T_w_b = tf.trans_z(0.5) @ tf.rot_z(np.deg2rad(30.0))
T_b_f = tf.transform_from(rot.matrix_from_euler([0.0, np.pi, 0.0], "ZYX", extrinsic=False),
                          [0.6, 0.1, 0.2])
T_f_t = tf.trans_z(0.15)
T_w_p = tf.transform_from(rot.rot_z(np.deg2rad(-45.0)), [0.7, 0.4, 0.55])

T_w_t = T_w_b @ T_b_f @ T_f_t
T_t_p = tf.invert_transform(T_w_t) @ T_w_p
print("workpiece in the tool frame:\n", T_t_p)

# %% [markdown]
# **Worked step: why the order matters.** `T_a_b @ T_b_c` applies the right factor first to
# a point given in frame c. Swapping two factors is a different motion: a rotation *after*
# a translation (left factor) turns the translated point about the old origin, a rotation
# *before* it (right factor) turns it about the new one. The sheet's *Verkettung von
# Transformationen* is a product of matrices, and matrix products do not commute.

# %%
A, B = tf.trans_x(1.0), tf.rot_z(np.pi / 2)
print("A @ B moves the origin to", tf.apply_transform(A @ B, [0.0, 0.0, 0.0]),
      "; B @ A moves it to", tf.apply_transform(B @ A, [0.0, 0.0, 0.0]))
assert not np.allclose(A @ B, B @ A)

# %% [markdown]
# **Worked step: moving and fixed axes.** Multiplying a pose by a rotation on the *right*
# turns it about its own (moving) axis; on the *left*, about the axis of the reference frame
# (fixed). The same rule gives intrinsic versus extrinsic Euler angles in chapter 1.

# %%
T = tf.transform_from(rot.rot_x(np.pi / 2), [1.0, 0.0, 0.0])
about_own_z = T @ tf.rot_z(np.pi / 2)       # the frame's own z axis (= world -y here)
about_world_z = tf.rot_z(np.pi / 2) @ T     # the world's z axis: the origin moves too
print("own z keeps the origin:", tf.translation_of(about_own_z),
      "; world z moves it to:", tf.translation_of(about_world_z).round(12))

# %%
ax = plt.figure().add_subplot(projection="3d")
for name, pose in (("w", np.eye(4)), ("b", T_w_b), ("t", T_w_t), ("p", T_w_p)):
    rplt.plot_frame(pose, ax=ax, length=0.2, label=name)
rplt.set_axes_equal(ax)
ax.set_title("world w, robot base b, tool t and workpiece p");

# %% [markdown]
# ### Your turn
#
# The gripper has to approach the workpiece from 0.1 m *above* it, along the workpiece's own
# z axis, with its z axis pointing down (turned by 180 deg about the workpiece's x axis).
# Compute the tool pose `T_w_approach` in the world frame (hint: start from `T_w_p` and
# multiply on the right, in the workpiece's frame), then the flange pose `T_b_f_approach`
# the robot has to reach (remove the tool and the base).

# %%
T_w_approach = None     # your turn: replace None by the 4x4 pose
T_b_f_approach = None   # your turn

# %%
expected_approach = T_w_p @ tf.trans_z(0.1) @ tf.rot_x(np.pi)
if T_w_approach is None or T_b_f_approach is None:
    print("your turn: fill in T_w_approach and T_b_f_approach above, then run this cell")
else:
    assert_transform_close(T_w_approach, expected_approach)
    assert_transform_close(T_b_f_approach, tf.invert_transform(T_w_b) @ expected_approach
                           @ tf.invert_transform(T_f_t))
    print("correct")
