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

# %% [markdown]
# ## Exercise 7.4: the Delta robot's inverse kinematics, derived step by step
#
# For parallel robots the sheet turns the serial picture around: the inverse kinematics is
# the easy direction. Each arm alone sees the effector position, so three independent
# equations with one unknown each. robotik's frame: origin at the base centre, $z$ up; arm
# $i$ at the azimuth $\varphi_i = 0°, 120°, 240°$ with the radial unit vector $\vec u_i$,
# the motor axis along the tangent $\vec t_i$ at $R\,\vec u_i$; positive angles turn the arm
# down.

# %%
delta = DeltaRobot(0.2, 0.05, 0.3, 0.8)
theta_ref = np.deg2rad([20.0, 30.0, 40.0])
p_eff = delta.forward_kinematics(theta_ref)
R_b, r_e, r_f, l_f = delta.base_radius, delta.effector_radius, delta.upper_arm, delta.forearm
print("effector at", p_eff.round(4), "m")

# %% [markdown]
# **Step 1: the effector joint in the arm's own coordinates.** The forearm of arm $i$ ends
# at $P_i = \vec p + r\,\vec u_i$. Relative to the motor axis, $\vec d = P_i - R\,\vec u_i$,
# with the components $a = \vec d\cdot\vec u_i$ (outwards), $b = \vec d\cdot\vec t_i$
# (along the motor axis) and $c = d_z$ (up).

# %%
phi = delta.actuator_angles
u = np.column_stack([np.cos(phi), np.sin(phi), np.zeros(3)])
t = np.column_stack([-np.sin(phi), np.cos(phi), np.zeros(3)])
dvec = p_eff + r_e * u - R_b * u
a_, b_, c_ = np.sum(dvec * u, axis=1), np.sum(dvec * t, axis=1), dvec[:, 2]
print("a =", a_.round(4), " b =", b_.round(4), " c =", c_.round(4))

# %% [markdown]
# **Step 2: one equation per arm.** The elbow is at $(r_f\cos\theta, 0, -r_f\sin\theta)$ in
# these coordinates, and the forearm has the length $r_e$:
# $(a - r_f\cos\theta)^2 + b^2 + (c + r_f\sin\theta)^2 = r_e^2$. Expanding, the squares of
# $\cos$ and $\sin$ add up to 1 and what is left is linear in them:
#
# $$a\cos\theta - c\sin\theta = k, \qquad k = \frac{a^2 + b^2 + c^2 + r_f^2 - r_e^2}{2 r_f}.$$

# %%
k = (a_**2 + b_**2 + c_**2 + r_f**2 - l_f**2) / (2 * r_f)
print("k =", k.round(4))

# %% [markdown]
# **Step 3: solve $a\cos\theta - c\sin\theta = k$.** Write the left side as one cosine:
# with $\rho = \sqrt{a^2 + c^2}$ and $\psi = \operatorname{atan2}(-c, a)$ it is
# $\rho\cos(\theta - \psi)$, so
#
# $$\theta = \psi \pm \arccos(k / \rho).$$
#
# A real solution exists only if $|k| \le \rho$: that is the arm's reach, and the three
# inequalities together are the workspace. Of the two roots, the elbow points outwards for
# the one with the larger $\cos\theta$ (robotik's and the classic tutorial's choice).

# %%
rho, psi = np.hypot(a_, c_), np.arctan2(-c_, a_)
roots = np.stack([psi + np.arccos(k / rho), psi - np.arccos(k / rho)])
theta_by_hand = roots[np.argmax(np.cos(roots), axis=0), np.arange(3)]
print("theta by hand =", np.rad2deg(theta_by_hand).round(6), "deg")
assert_joint_angles_close(theta_by_hand, theta_ref)
assert_joint_angles_close(theta_by_hand, delta.inverse_kinematics(p_eff))
print("= robotik's inverse kinematics, = the angles we started from")

# %% [markdown]
# **Step 4: the workspace from the same inequality.** Scan a vertical slice $y = 0$ and
# mark the points where all three arms satisfy $|k| \le \rho$ (`delta.reachable`).

# %%
xs, zs = np.meshgrid(np.linspace(-0.9, 0.9, 121), np.linspace(-1.2, 0.0, 81))
points = np.stack([xs, np.zeros_like(xs), zs], axis=-1)
inside = delta.reachable(points)
fig, ax = plt.subplots()
ax.contourf(xs, zs, inside, levels=[0.5, 1.5], colors=["tab:blue"], alpha=0.4)
ax.plot(p_eff[0], p_eff[2], "k+", ms=10, label="the effector above")
ax.set_xlabel("x (m)")
ax.set_ylabel("z (m)")
ax.set_aspect("equal")
ax.legend(loc="lower right")
ax.set_title("Delta workspace, slice y = 0: where |k| <= rho for all arms");

# %% [markdown]
# ### Your turn
#
# Take the point 0.1 m below the lowest reachable point on the central axis (find it from
# `inside` above, or by bisection on `delta.reachable`). Compute $k$ and $\rho$ of its three
# arms by the steps above and say which inequality fails; then check what
# `delta.inverse_kinematics(p, strict=False)` returns there.

# %%
k_below, rho_below = None, None   # your turn: arrays of shape (3,)

# %%
z_low = zs[:, 60][inside[:, 60]].min()          # lowest reachable z at x = 0
p_below = np.array([0.0, 0.0, z_low - 0.1])
if k_below is None or rho_below is None:
    print("your turn: fill in k_below and rho_below above, then run this cell")
else:
    assert np.all(np.abs(np.asarray(k_below)) > np.asarray(rho_below)), "all arms out of reach"
    print("correct: |k| > rho, the arccos has no real solution")
print("inverse_kinematics(strict=False):", delta.inverse_kinematics(p_below, strict=False))
