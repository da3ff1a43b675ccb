# ---
# jupyter:
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 6. Dynamics
#
# Formula sheet: *Roboterdynamik*. The linear drive
# $F = m a + f_v v + f_c \operatorname{sign}(v) + g$ and the multibody equation
# $\vec\tau = M(\vec\theta)\ddot{\vec\theta} + V(\vec\theta, \dot{\vec\theta})\dot{\vec\theta}
# + F(\dot{\vec\theta}) + G(\vec\theta) + J(\vec\theta)^T \vec f$
# (ERRATA: the TCP force enters through $J^T$).

# %%
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np

from robotik.drives import LinearDrive
from robotik.models import irb1100
from robotik.testing import assert_joint_angles_close

np.set_printoptions(precision=4, suppress=True)

# %% [markdown]
# ## Exercise 6.1: inverse dynamics of a linear drive
#
# $m = 2$ kg, $f_v = 5$ N s/m, $f_c = 3$ N, no weight. Which force accelerates the carriage
# at 1.5 m/s² while it moves at 0.4 m/s?

# %%
drive = LinearDrive(mass=2.0, viscous=5.0, coulomb=3.0)
F = 2.0 * 1.5 + 5.0 * 0.4 + 3.0 * np.sign(0.4)
print(f"by hand F = {F} N, drive.force = {drive.force(acceleration=1.5, velocity=0.4)} N")

# %% [markdown]
# **Check yourself:** direct dynamics gives back the acceleration.

# %%
np.testing.assert_allclose(drive.acceleration(force=F, velocity=0.4), 1.5)
print("a =", drive.acceleration(force=F, velocity=0.4), "m/s^2")

# %% [markdown]
# ## Exercise 6.2: simulate from rest
#
# A constant force of 10 N from rest: the velocity approaches
# $(F - f_c)/f_v = 1.4$ m/s with time constant $m/f_v = 0.4$ s. Below $f_c$ the drive does not
# move at all (static friction).

# %%
run = drive.simulate(10.0, (0.0, 2.0))
v_exact = (10.0 - 3.0) / 5.0 * (1.0 - np.exp(-5.0 * run.t / 2.0))
print(f"max error {np.max(np.abs(run.v - v_exact)):.1e} m/s")
held = drive.simulate(2.5, (0.0, 1.0))
print("force 2.5 N < f_c: moved", np.max(np.abs(held.x)), "m")
plt.plot(run.t, run.v, label="simulated")
plt.plot(run.t, v_exact, "--", label="exact")
plt.xlabel("t [s]")
plt.ylabel("v [m/s]")
plt.title("linear drive, F = 10 N from rest")
plt.legend();

# %% [markdown]
# ## Exercise 6.3: the terms of the multibody equation for the IRB 1100
#
# Gravity torques at home, the mass matrix, and the whole right-hand side for one state.

# %%
robot = irb1100("0.58")
q = np.deg2rad([0.0, 30.0, -20.0, 0.0, 45.0, 0.0])
qd = np.array([0.5, -0.3, 0.4, 0.0, 0.2, 0.0])
qdd = np.array([1.0, 0.5, -0.5, 0.0, 0.0, 0.0])
M = robot.mass_matrix(q)
V = robot.velocity_torques(q, qd)
G = robot.gravity_torques(q)
Fr = robot.friction_torques(qd)
tau = robot.inverse_dynamics(q, qd, qdd)
print("G   =", G, "N m")
print("tau =", tau, "N m")

# %% [markdown]
# **Check yourself:** the sum of the terms equals recursive Newton-Euler.

# %%
np.testing.assert_allclose(M @ qdd + V + Fr + G, tau, atol=1e-10)
print("tau = M qdd + V qd + F + G")

# %% [markdown]
# ## Exercise 6.4: a force at the TCP
#
# The arm stands still and the tool presses down on a table with 20 N, i.e. it exerts
# $\vec f = (0, 0, -20\,\mathrm N, 0, 0, 0)$ on the environment. **ERRATA:** the sheet writes
# the term as $JX(\vec\theta)\,\vec f$; dimensionally it must be $J(\vec\theta)^T \vec f$
# (a $6 \times n$ Jacobian maps joint rates to a twist, its transpose maps a wrench to joint
# torques; $J\vec f$ does not even have the right shape for a non-square $J$).

# %%
f = np.array([0.0, 0.0, -20.0, 0.0, 0.0, 0.0])
tau_static = G + robot.jacobian(q).T @ f
print("G + J^T f =", tau_static, "N m")
np.testing.assert_allclose(robot.inverse_dynamics(q, np.zeros(6), np.zeros(6), f_tcp=f),
                           tau_static, atol=1e-10)
print("= inverse_dynamics(q, 0, 0, f_tcp=f)")

# %% [markdown]
# **Check yourself (direct dynamics):** with $\vec\tau = \vec G(\vec\theta)$ from rest,
# $\ddot{\vec\theta} = M^{-1}(\vec\tau - V\dot{\vec\theta} - F - G) = 0$: gravity
# compensation holds the arm where it is.

# %%
hold = robot.simulate(q, np.zeros(6), G, (0.0, 0.5), dt=1e-3)
assert_joint_angles_close(hold.q[-1], q, atol=1e-6)
print("after 0.5 s with tau = G: q unchanged (within 1e-6 rad)")

# %% [markdown]
# ## Direct dynamics: let the arm fall
#
# No drive torque, friction on: the arm swings down; friction drains the energy, so the
# swing dies out. (The simulation has no joint limits or end stops, so q2 swings past the
# real arm's range: read it as a pendulum.)

# %%
traj = robot.simulate(q, np.zeros(6), np.zeros(6), (0.0, 1.0), dt=1e-3)
fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 3.5))
a1.plot(traj.t, np.rad2deg(traj.q[:, 1:3]))
a1.set_xlabel("t [s]")
a1.set_ylabel("q [deg]")
a1.legend(["q2", "q3"])
a1.set_title("free fall from q, no drive torque")
a2.plot(traj.t, traj.energy)
a2.set_xlabel("t [s]")
a2.set_ylabel("kinetic + potential energy [J]")
a2.set_title("friction removes energy")
fig.tight_layout();

# %% [markdown]
# ## Exercise 6.5: the equations of motion of a 2R arm by Lagrange
#
# `robotik.symbolic.lagrange_dynamics` derives $M(q)$, $C(q, \dot q)$ (from the Christoffel
# symbols of $M$) and $G(q)$ of the sheet's multibody equation
# $\tau = M\ddot\theta + V\dot\theta + G$ for a planar arm in a vertical plane, links as
# uniform rods; the numbers are the same as `robot.mass_matrix`, `coriolis_matrix` and
# `gravity_torques`.

# %%
from IPython.display import Math, display

from robotik.models import planar
from robotik.symbolic import lagrange_dynamics

arm2 = planar([0.5, 0.4], masses=[3.0, 2.0])
dyn = lagrange_dynamics(arm2, gravity=(0.0, -9.81, 0.0))
display(Math(dyn.latex()))

# %% [markdown]
# **Check yourself:** $M$ is the same as robotik's numeric mass matrix, and $M_{11}$ is
# largest with the arm stretched ($q_2 = 0$): the whole arm turns about joint 1.

# %%
import sympy as sym

f_M = sym.lambdify([dyn.q], dyn.M)
q_check = np.array([0.4, -0.8])
np.testing.assert_allclose(np.array(f_M(q_check), dtype=float), arm2.mass_matrix(q_check),
                           atol=1e-12)
print("M(q) symbolic = numeric at q =", q_check)

# %% [markdown]
# ### Your turn
#
# A linear drive (mass 8 kg, viscous friction 3 N s/m, Coulomb friction 6 N) stands still
# ($v = 0$) on a horizontal guide. Which constant force does it need to *start* moving,
# and what is its acceleration right after break-away if you push with 10 N? (The sheet's
# $f_c \operatorname{sign}(v)$ is 0 at $v = 0$; static friction is not.)

# %%
break_away_force = None   # your turn: N
acceleration_10N = None   # your turn: m/s^2, just after break-away

# %%
if break_away_force is None or acceleration_10N is None:
    print("your turn: fill in break_away_force and acceleration_10N above, then run this cell")
else:
    drive8 = LinearDrive(mass=8.0, viscous=3.0, coulomb=6.0)
    np.testing.assert_allclose(break_away_force, drive8.coulomb)
    np.testing.assert_allclose(acceleration_10N, drive8.acceleration(force=10.0,
                                                                     velocity=1e-300))
    print("correct")
