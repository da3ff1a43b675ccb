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
