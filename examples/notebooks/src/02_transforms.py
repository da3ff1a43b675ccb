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
