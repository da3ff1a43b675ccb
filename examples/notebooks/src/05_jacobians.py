# ---
# jupyter:
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 5. Velocities: Jacobians and singularities
#
# Formula sheet: *Geschwindigkeiten*. $\dot{\vec x} = J(\vec\theta)\,\dot{\vec\theta}$ with
# $J = [J_v; J_\omega]$; column $i$ of $J_\omega$ is the axis of joint $i$ in base coordinates.
#
# ERRATA: with $J_\omega$ = joint axes, the lower rows give the angular velocity
# $\vec\omega$, *not* the Euler-angle rates $\dot\alpha, \dot\beta, \dot\gamma$; those need the
# analytic Jacobian $J_a = \operatorname{blockdiag}(I, E(\varphi)^{-1})\,J$.
# And "falls Jacobi ... u. invertierbar ist" means *not* invertible: a singular configuration.

# %%
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np

from robotik.kinematics import (
    analytic_jacobian,
    joint_velocities,
    manipulability,
    numeric_jacobian,
    singularities,
)
from robotik.models import irb1100, planar
from robotik.testing import assert_transform_close

np.set_printoptions(precision=4, suppress=True)

# %% [markdown]
# ## Exercise 5.1: the Jacobian of a planar 2R arm
#
# For $x = l_1 c_1 + l_2 c_{12}$, $y = l_1 s_1 + l_2 s_{12}$ write $J_v$ by differentiating
# and compare with `robot.jacobian` (rows $\dot x, \dot y$).

# %%
l1, l2 = 0.4, 0.3
arm = planar([l1, l2])
q = np.deg2rad([30.0, 60.0])
s1, c1 = np.sin(q[0]), np.cos(q[0])
s12, c12 = np.sin(q.sum()), np.cos(q.sum())
Jv = np.array([[-l1 * s1 - l2 * s12, -l2 * s12],
               [l1 * c1 + l2 * c12, l2 * c12]])
J = arm.jacobian(q)
print("J_v by hand:\n", Jv)
print("robot.jacobian(q)[:2]:\n", J[:2])

# %% [markdown]
# **Check yourself:** the analytic rows, and the angular rows are the joint axes (both z).

# %%
np.testing.assert_allclose(J[:2], Jv, atol=1e-12)
np.testing.assert_allclose(J[3:], [[0, 0], [0, 0], [1, 1]], atol=1e-12)
print("J_v by hand = robot.jacobian(q)[:2]; J_w columns = joint axes")

# %% [markdown]
# ## Exercise 5.2: finite differences
#
# Any Jacobian can be checked column by column with central differences of the tool position:

# %%
robot = irb1100("0.58")
q = np.deg2rad([20, 10, -30, 40, 50, 60])
J_num = numeric_jacobian(lambda qq: robot.forward_kinematics(qq)[..., :3, 3], q)
np.testing.assert_allclose(robot.jacobian(q)[:3], J_num, atol=1e-6)
print("J_v agrees with finite differences")

# %% [markdown]
# **Inverse direction** (sheet: $\dot{\vec\theta} = J^{-1}\dot{\vec x}$): which joint speeds
# move the tool at 0.1 m/s along base x without turning it? Solve $J\dot{\vec\theta} =
# (0.1, 0, 0, 0, 0, 0)$ (a solve, not an explicit inverse).
#
# **Check yourself:** run the joints at these speeds for $\Delta t = 1$ ms; the tool must
# have moved 0.1 mm along x, to first order, with the same orientation.

# %%
xdot = np.array([0.1, 0.0, 0.0, 0.0, 0.0, 0.0])
qdot = np.linalg.solve(robot.jacobian(q), xdot)
print("joint speeds", qdot, "rad/s")
dt = 1e-3
T_now = robot.forward_kinematics(q)
T_expected = T_now.copy()
T_expected[:3, 3] += xdot[:3] * dt
assert_transform_close(robot.forward_kinematics(q + qdot * dt), T_expected,
                       atol_position=1e-6, atol_angle=1e-5)
print("the tool moved 0.1 mm along x (within 1 um), orientation unchanged")

# %% [markdown]
# ## Exercise 5.3: analytic Jacobian (Euler-angle rates)
#
# The ERRATA case: the sheet's $\dot\alpha, \dot\beta, \dot\gamma$ rows are *not* the joint
# axes. Column $i$ of the lower rows of $J_a$ gives the Z-Y-Z rates
# $(\dot\alpha, \dot\beta, \dot\gamma)$ per unit speed of joint $i$; compare with the
# joint axes $J_\omega$ = `robot.jacobian(q)[3:]`.

# %%
Ja = analytic_jacobian(robot, q, "ZYZ", extrinsic=False)
print("Euler-angle rows of J_a:\n", Ja[3:].round(3))
print("joint axes J_w:\n", robot.jacobian(q)[3:].round(3))

# %% [markdown]
# ## Exercise 5.4: singularities of the IRB 1100
#
# The 6x6 Jacobian is singular when the wrist axes 4 and 6 align (q5 = 0), when the arm is
# stretched (Strecklage) and when the wrist centre lies on axis 1.

# %%
p = robot.opw_parameters
q3_stretched = -np.pi / 2 - np.arctan2(p.a2, p.c3)     # -88.09 deg (IRB 1100 reference)
print(f"stretched at q3 = {np.rad2deg(q3_stretched):.2f} deg")
for name, qs in {"regular": q,
                 "wrist (q5 = 0)": np.deg2rad([20, 10, -30, 40, 0, 60]),
                 "stretched elbow": np.r_[q[:2], q3_stretched, q[3:]]}.items():
    found = singularities(robot, qs)
    print(f"{name:16s} det J = {np.linalg.det(robot.jacobian(qs)): .2e}   ",
          [s.kind for s in found])

# %% [markdown]
# ## Exercise 5.5: joint speeds near the stretched position
#
# Move the tool at 0.1 m/s along x and compute $\dot\theta = J^{-1}\dot x$ while the elbow
# approaches the stretched position. Damped least squares (`method="dls"`) bounds the speeds.

# %%
import warnings

q3s = np.deg2rad(np.linspace(-60.0, -87.5, 80))
twist = np.array([0.1, 0.0, 0.0, 0.0, 0.0, 0.0])
speeds, speeds_dls, mu = [], [], []
for q3 in q3s:
    qq = np.deg2rad([0.0, 20.0, 0.0, 0.0, 30.0, 0.0])
    qq[2] = q3
    Jq = robot.jacobian(qq)
    speeds.append(np.abs(joint_velocities(Jq, twist, method="inverse")).max())
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        speeds_dls.append(np.abs(joint_velocities(Jq, twist, method="dls", damping=0.02)).max())
    mu.append(manipulability(Jq))
fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 3.5))
a1.semilogy(np.rad2deg(q3s), speeds, label="inverse")
a1.semilogy(np.rad2deg(q3s), speeds_dls, label="dls")
a1.set_xlabel("q3 [deg]")
a1.set_ylabel("max |joint speed| [rad/s]")
a1.legend()
a1.set_title("tool at 0.1 m/s along x")
a2.plot(np.rad2deg(q3s), mu)
a2.set_xlabel("q3 [deg]")
a2.set_ylabel("manipulability sqrt(det(J J^T))")
a2.set_title(f"falls to 0 towards the stretched arm (q3 = {np.rad2deg(q3_stretched):.1f} deg)")
fig.tight_layout();

# %% [markdown]
# **Check yourself:** the exact inverse blows up, damped least squares stays bounded.

# %%
assert speeds[-1] > 10 * speeds[0] and max(speeds_dls) < 5.0
print(f"inverse: {speeds[0]:.2f} -> {speeds[-1]:.1f} rad/s; dls max {max(speeds_dls):.2f} rad/s")

# %% [markdown]
# ## Exercise 5.6: the determinant in closed form
#
# `robotik.symbolic.jacobian_determinant` writes $\det J$ of the IRB 1100 as a product of
# three factors, one per singularity of the sheet: the wrist centre on axis 1 (shoulder),
# the stretched elbow (Strecklage) and axes 4 and 6 aligned (Handwurzelsingularität,
# "2 Drehachsen fluchten").

# %%
from IPython.display import Math, display

from robotik.kinematics import singular_values
from robotik.symbolic import jacobian_determinant

det_factors = jacobian_determinant(irb1100("0.58"))
display(Math(det_factors.latex()))

# %% [markdown]
# ### Your turn
#
# 1. At which value of $q_3$ is the IRB 1100's elbow stretched? Solve the elbow factor
#    above for $q_3$ (it has the form $A \sin q_3 + B \cos q_3$).
# 2. Check your answer: at that $q_3$ the smallest singular value of the Jacobian
#    (`singular_values(robot.jacobian(q))`) drops to zero, whatever the other joints are.

# %%
q3_stretched = None   # your turn: in rad

# %%
if q3_stretched is None:
    print("your turn: fill in q3_stretched above, then run this cell")
else:
    q_test = np.array([0.3, 0.2, q3_stretched, 0.4, 0.9, 0.1])
    smallest = singular_values(irb1100("0.58").jacobian(q_test))[-1]
    assert smallest < 1e-9, f"smallest singular value {smallest:.3g}: not stretched"
    print("correct: the Jacobian loses rank at q3 =", np.rad2deg(q3_stretched).round(3), "deg")
