# ---
# jupyter:
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 1. Rotations: elementary rotations, Euler angles, axis-angle, quaternions
#
# Formula sheet: *Rotation eines kartesischen Koordinatensystems*, *Eulerwinkel*,
# *Drehwinkel und Drehvektor*, *Quaternionen*.
#
# Conventions: radians; active rotations, ${}^0\vec r = {}^0R\,\vec r$ maps coordinates in
# frame 1 to frame 0; quaternions scalar first $(E_0, E_1, E_2, E_3) = (w, x, y, z)$.

# %%
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np

import robotik.plotting as rplt
import robotik.rotations as rot
from robotik.testing import assert_euler_equivalent, assert_quaternion_close, assert_rotation_close

np.set_printoptions(precision=4, suppress=True)

# %% [markdown]
# ## Exercise 1.1: R from the axes of frame 1
#
# Frame 1 has its x axis along $(0, 1, 0)$, its y axis along $(-1, 0, 0)$ and its z axis
# along $(0, 0, 1)$ of frame 0. Compute ${}^0R$ with the sheet's dot-product formula
# (entry $(i, j)$ = axis $j$ of frame 1 dotted with axis $i$ of frame 0).
#
# **Worked solution.** The columns of ${}^0R$ are the axes of frame 1 in frame 0:

# %%
x1, y1, z1 = np.array([0.0, 1.0, 0.0]), np.array([-1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])
frame0 = np.eye(3)                                    # x0, y0, z0 as rows
R_by_hand = np.array([[a1 @ a0 for a1 in (x1, y1, z1)] for a0 in frame0])
R = rot.matrix_from_axes(x1, y1, z1)
print(R_by_hand)
assert_rotation_close(R, R_by_hand)

# %% [markdown]
# Row $i$ = axis $i$ of frame 0, column $j$ = axis $j$ of frame 1: the columns of ${}^0R$ are
# the axes of frame 1 in frame 0 (`matrix_from_axes` builds the same matrix). It is a
# rotation by 90 deg about z. **Check yourself:**

# %%
assert_rotation_close(R, rot.rot_z(np.pi / 2))
print("correct: 0R = Rz(90 deg)")

# %%
ax = plt.figure().add_subplot(projection="3d")
rplt.plot_rotation(np.eye(3), ax=ax, label="0")
rplt.plot_rotation(R, ax=ax, length=0.7, label="1")
ax.set_title("frame 0 (long axes) and frame 1 = Rz(90 deg) (short axes)\n"
             "x red, y green, z blue");

# %% [markdown]
# ## Exercise 1.2: Z-Y-Z Euler angles
#
# Build ${}^0R = R_z(\alpha) R_y(\beta) R_z(\gamma)$ for
# $\alpha = 30°, \beta = 45°, \gamma = 60°$, then recover the angles from the matrix with
# the sheet's formulas $\beta = \arccos r_{33}$, $\alpha = \operatorname{atan2}(r_{23}, r_{13})$,
# $\gamma = \operatorname{atan2}(r_{32}, -r_{31})$.

# %%
angles = np.deg2rad([30.0, 45.0, 60.0])
R = rot.rot_z(angles[0]) @ rot.rot_y(angles[1]) @ rot.rot_z(angles[2])
beta = np.arccos(R[2, 2])
alpha = np.arctan2(R[1, 2], R[0, 2])
gamma = np.arctan2(R[2, 1], -R[2, 0])
np.rad2deg([alpha, beta, gamma])

# %% [markdown]
# (The sheet writes $\operatorname{atan2}(r_{23}/\sin\beta, r_{13}/\sin\beta)$; for
# $0 < \beta < \pi$ the common positive factor cancels, so dividing is unnecessary, and at
# $\sin\beta = 0$ it is impossible: see Exercise 1.3.)
#
# robotik does the same for all 12 sequences, intrinsic and extrinsic (`extrinsic` is a
# required keyword, so the convention is always visible):

# %%
print(np.rad2deg(rot.euler_from_matrix(R, "Z-Y-Z", extrinsic=False)))
assert_rotation_close(rot.matrix_from_euler(angles, "ZYZ", extrinsic=False), R)

# %% [markdown]
# **Check yourself:** your angles from the sheet's formulas describe the same rotation.

# %%
assert_euler_equivalent([alpha, beta, gamma], angles, "ZYZ", extrinsic=False)
print("correct: (alpha, beta, gamma) = (30, 45, 60) deg")

# %% [markdown]
# **ERRATA, Z-X-Z product.** If you copy the sheet's expanded $R_z(\alpha) R_x(\beta)
# R_z(\gamma)$, two entries are misprinted: entry (2,3) is $-c\alpha\, s\beta$ (the sheet
# drops the $c$: "$-\alpha s\beta$") and entry (1,2) is $-c\alpha s\gamma - s\alpha c\beta
# c\gamma$ (the sheet has "$-\alpha s\gamma - s\alpha s\beta c\gamma$"). The corrected
# matrix:

# %%
a_, b_, g_ = angles
ca, sa, cb, sb, cg, sg = (np.cos(a_), np.sin(a_), np.cos(b_), np.sin(b_), np.cos(g_),
                          np.sin(g_))
R_zxz = np.array([[ca * cg - sa * cb * sg, -ca * sg - sa * cb * cg, sa * sb],
                  [sa * cg + ca * cb * sg, -sa * sg + ca * cb * cg, -ca * sb],
                  [sb * sg, sb * cg, cb]])
assert_rotation_close(R_zxz, rot.rot_z(a_) @ rot.rot_x(b_) @ rot.rot_z(g_))
print("corrected Z-X-Z matrix = Rz(alpha) Rx(beta) Rz(gamma)")

# %% [markdown]
# **Angle ranges.** The sheet fixes $0° \le \alpha < 360°$, $0° \le \beta < 180°$,
# $0° \le \gamma < 360°$; robotik returns $\alpha, \gamma \in (-180°, 180°]$. Add 360° to
# a negative angle to get the sheet's answer; both describe the same rotation:

# %%
a_robotik = rot.euler_from_matrix(rot.matrix_from_euler(np.deg2rad([300.0, 45.0, 200.0]), "ZYZ",
                                                        extrinsic=False), "ZYZ", extrinsic=False)
a_sheet = np.mod(a_robotik, 2 * np.pi)
print("robotik", np.rad2deg(a_robotik).round(6), "-> sheet", np.rad2deg(a_sheet).round(6))
assert_euler_equivalent(a_robotik, a_sheet, "ZYZ", extrinsic=False)

# %% [markdown]
# ## Exercise 1.3: gimbal lock
#
# At $\beta = 0$ the sheet's formulas divide by $\sin\beta = 0$ (see ERRATA): only
# $\alpha + \gamma$ is determined. robotik sets $\gamma = 0$ and warns.

# %%
import warnings

R_lock = rot.matrix_from_euler(np.deg2rad([20.0, 0.0, 50.0]), "ZYZ", extrinsic=False)
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    a = rot.euler_from_matrix(R_lock, "ZYZ", extrinsic=False)
print(np.rad2deg(a), [w.category.__name__ for w in caught])

# %% [markdown]
# Different numbers, same rotation. **Check yourself:**

# %%
assert_euler_equivalent(a, np.deg2rad([20.0, 0.0, 50.0]), "ZYZ", extrinsic=False)
print("equivalent: alpha + gamma = 70 deg")

# %% [markdown]
# ## Exercise 1.4: axis-angle and quaternions
#
# **ERRATA, skew matrix.** The sheet prints
# $S_{\hat w} = [[0, -w_x, w_y], [w_x, 0, -w_z], [-w_y, w_z, 0]]$; with that matrix
# $\hat w\hat w^T + \cos\theta(E_3 - \hat w\hat w^T) + \sin\theta S_{\hat w}$ is *not* a
# rotation. The cross-product matrix, $S_{\hat w}\vec r = \hat w \times \vec r$, is
# $[[0, -w_z, w_y], [w_z, 0, -w_x], [-w_y, w_x, 0]]$ (`rot.skew`):

# %%
def rodrigues(w, theta, S):
    ww = np.outer(w, w)
    return ww + np.cos(theta) * (np.eye(3) - ww) + np.sin(theta) * S


w_demo = np.array([0.0, 0.6, 0.8])
wx, wy, wz = w_demo
S_sheet = np.array([[0, -wx, wy], [wx, 0, -wz], [-wy, wz, 0]])
S_right = np.array([[0, -wz, wy], [wz, 0, -wx], [-wy, wx, 0]])
np.testing.assert_allclose(S_right @ [1.0, 2.0, 3.0], np.cross(w_demo, [1.0, 2.0, 3.0]))
R_sheet = rodrigues(w_demo, 0.5, S_sheet)
print("sheet's S: det =", round(np.linalg.det(R_sheet), 4), " R^T R = I?",
      bool(np.allclose(R_sheet.T @ R_sheet, np.eye(3))))
assert_rotation_close(rodrigues(w_demo, 0.5, S_right), rot.matrix_from_axis_angle(w_demo, 0.5))
print("corrected S: R = matrix_from_axis_angle(w, theta)")

# %% [markdown]
# Now the exercise:
# Rotate by $\theta = 120°$ about $\hat w = (1, 1, 1)/\sqrt 3$. Compute the quaternion with
# $E_0 = \cos(\theta/2)$, $E_i = w_i \sin(\theta/2)$ and compare with the matrix route.

# %%
w = np.ones(3) / np.sqrt(3.0)
theta = np.deg2rad(120.0)
E = np.concatenate([[np.cos(theta / 2)], w * np.sin(theta / 2)])
R = rot.matrix_from_axis_angle(w, theta)
print("E =", E)
print("R =\n", R)

# %%
assert_quaternion_close(rot.quaternion_from_matrix(R), E)
axis, angle = rot.axis_angle_from_matrix(R)
print("axis", axis, "angle", round(float(np.rad2deg(angle)), 6), "deg")

# %% [markdown]
# The sheet's $\theta = \arccos((\mathrm{tr} R - 1)/2)$,
# $\hat w = (r_{32} - r_{23}, r_{13} - r_{31}, r_{21} - r_{12}) / (2\sin\theta)$ works here
# ($\sin 120° \ne 0$). ERRATA: at $\theta = 0$ every axis is right and the formula divides
# 0 by 0; near $\theta = 180°$ the differences vanish and the axis is lost in rounding.
# `axis_angle_from_matrix` uses the symmetric part of $R$ there.

# %%
theta_sheet = np.arccos((np.trace(R) - 1) / 2)
w_sheet = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / (
    2 * np.sin(theta_sheet))
np.testing.assert_allclose(w_sheet, axis, atol=1e-12)
np.testing.assert_allclose(theta_sheet, angle, atol=1e-12)
print("sheet formula agrees at 120 deg")

# %% [markdown]
# Near 180 deg the sheet's $E_1 = (r_{32} - r_{23}) / (4 E_0)$ divides by $E_0 \to 0$;
# `quaternion_from_matrix` uses Shepperd's method and stays exact:

# %%
R180 = rot.matrix_from_axis_angle([0.0, 0.6, 0.8], np.pi)
E0 = 0.5 * np.sqrt(max(1.0 + np.trace(R180), 0.0))
print(f"sheet: E0 = {E0:.2e}, so E1 = (r32 - r23) / (4 E0) divides by (almost) zero")
q180 = rot.quaternion_from_matrix(R180)
print("Shepperd:", q180)
assert_quaternion_close(q180, [0.0, 0.0, 0.6, 0.8])

# %% [markdown]
# ## Batches
#
# Every function takes a batch: 1000 random rotations at once.

# %%
rng = np.random.default_rng(0)
angles = rng.uniform(-np.pi, np.pi, size=(1000, 3))
Rs = rot.matrix_from_euler(angles, "xyz", extrinsic=True)
q = rot.quaternion_from_matrix(Rs)
print(Rs.shape, q.shape, bool(np.allclose(rot.matrix_from_quaternion(q), Rs)))

# %% [markdown]
# ## Your turn
#
# 1. A frame is turned by the **extrinsic** X-Y-Z angles (fixed axes) 10°, 20°, 30°. Give
#    the **intrinsic** Z-Y-Z angles of the same rotation (in rad). Hint: build R first, then
#    invert the sheet's Z-Y-Z formula; `assert_euler_equivalent` compares rotations, so any
#    valid triple passes, and if you mix up the conventions its message says which.
# 2. Give the quaternion $(E_0, E_1, E_2, E_3)$ of a half turn (180°) about the axis
#    $(1, 1, 0)/\sqrt 2$. Why can't the sheet's formula $E_1 = (r_{32} - r_{23})/(4E_0)$ give
#    it?

# %%
R_task = rot.matrix_from_euler(np.deg2rad([10.0, 20.0, 30.0]), "XYZ", extrinsic=True)
zyz_answer = None          # your turn: (alpha, beta, gamma) in rad
quaternion_answer = None   # your turn: (E0, E1, E2, E3)

# %%
if zyz_answer is None or quaternion_answer is None:
    print("your turn: fill in zyz_answer and quaternion_answer above, then run this cell")
else:
    assert_euler_equivalent(zyz_answer, rot.euler_from_matrix(R_task, "ZYZ", extrinsic=False),
                            "ZYZ", extrinsic=False, atol=1e-9)
    assert_quaternion_close(quaternion_answer,
                            rot.quaternion_from_axis_angle([1.0, 1.0, 0.0], np.pi))
    print("correct")
