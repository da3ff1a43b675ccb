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

# %% [markdown]
# ## Exercise 3.3: the sheet's DH matrix, derived
#
# The sheet writes one modified DH step as four elementary transforms,
# $T_i = T_{rot}(X, \alpha_{i-1})\,T_{trans}(X, a_{i-1})\,T_{rot}(Z, \theta_i)\,
# T_{trans}(Z, d_i)$, and then the product. Multiply it out with sympy and compare entry by
# entry with the sheet (and with robotik's numeric transform).

# %%
import sympy as sym

alpha, a, theta, d = sym.symbols("alpha a theta d", real=True)


def rot_x_sym(t):
    return sym.Matrix([[1, 0, 0, 0], [0, sym.cos(t), -sym.sin(t), 0],
                       [0, sym.sin(t), sym.cos(t), 0], [0, 0, 0, 1]])


def rot_z_sym(t):
    return sym.Matrix([[sym.cos(t), -sym.sin(t), 0, 0], [sym.sin(t), sym.cos(t), 0, 0],
                       [0, 0, 1, 0], [0, 0, 0, 1]])


def trans_sym(x, y, z):
    return sym.Matrix([[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]])


T_dh = rot_x_sym(alpha) * trans_sym(a, 0, 0) * rot_z_sym(theta) * trans_sym(0, 0, d)
T_dh

# %% [markdown]
# Row 2 reads $(\cos\alpha \sin\theta,\ \cos\alpha\cos\theta,\ -\sin\alpha,\ -d\sin\alpha)$,
# the sheet's second row. **Check yourself** numerically against a one-joint robot:

# %%
values = {alpha: 0.4, a: 0.25, theta: -0.7, d: 0.12}
one_row = SerialRobot.from_modified_dh([[0.4, 0.25, -0.7, 0.12]])
assert_transform_close(np.array(T_dh.subs(values), dtype=float),
                       one_row.forward_kinematics([0.0]))
print("sympy product = robotik's DH transform")

# %% [markdown]
# ## Exercise 3.4: modified and standard DH describe the same arm differently
#
# Standard (distal) DH puts frame i at the *end* of link i and multiplies
# $R_z(\theta_i) T_z(d_i) T_x(a_i) R_x(\alpha_i)$; modified (proximal, the sheet's) puts it
# at the joint. The planar 2R arm in both: the rows differ, the tool pose does not.

# %%
l1_, l2_ = 0.4, 0.3
modified = SerialRobot.from_modified_dh([[0, 0, 0, 0], [0, l1_, 0, 0]],
                                        tool=tf.trans_x(l2_))
standard = SerialRobot.from_standard_dh([[0, 0, l1_, 0], [0, 0, l2_, 0]])
q_test = np.deg2rad([35.0, -60.0])
assert_transform_close(modified.forward_kinematics(q_test), standard.forward_kinematics(q_test))
print("modified rows + tool = standard rows: same tool pose")

# %% [markdown]
# The modified table needs the tool transform for the last link: DH does not describe base
# and tool frames (one of the drawbacks the sheet lists), so robotik keeps them as
# `robot.with_base(T)` and `robot.with_tool(T)`.

# %% [markdown]
# ## Exercise 3.5: the closed form of the forward kinematics
#
# For the planar 3R arm, `robotik.symbolic` multiplies the chain symbolically; the sums of
# angles collapse as on the sheet ($c_{12} = \cos(q_1 + q_2)$).

# %%
from robotik.symbolic import symbolic_forward_kinematics

T_sym = symbolic_forward_kinematics(planar([0.4, 0.3, 0.2]))
T_sym[:2, 3]

# %%
fig = plt.figure()
ax = fig.add_subplot(projection="3d")
rplt.plot_robot(modified, q_test, ax=ax, frames=True)
ax.set_title("the planar 2R arm at q = (35, -60) deg, modified DH frames");

# %% [markdown]
# ### Your turn
#
# A SCARA-like arm: joint 1 about the vertical axis, link 1 of 0.35 m, joint 2 parallel
# to joint 1, link 2 of 0.25 m, then a prismatic joint 3 along $-z$ (the quill). Write its
# modified DH rows `(alpha, a, theta, d)` (all revolute except joint 3, whose $d_3$ is the
# joint value) and build it with
# `SerialRobot.from_modified_dh(rows, joint_types="RRP")`. Check: at $q = (0, 0, 0.1)$
# the tool is at $(0.6, 0, -0.1)$ m with the tool axis pointing down.

# %%
scara_rows = None   # your turn: a (3, 4) table; hint: alpha_2 = pi turns z down

# %%
if scara_rows is None:
    print("your turn: fill in scara_rows above, then run this cell")
else:
    my_scara = SerialRobot.from_modified_dh(scara_rows, joint_types="RRP")
    T_check = my_scara.forward_kinematics([0.0, 0.0, 0.1])
    np.testing.assert_allclose(T_check[:3, 3], [0.6, 0.0, -0.1], atol=1e-9)
    np.testing.assert_allclose(T_check[:3, 2], [0.0, 0.0, -1.0], atol=1e-9)
    print("correct")
