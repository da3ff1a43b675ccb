# ---
# jupyter:
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 10. Motion: trajectories, drive sizing and control
#
# Formula sheet: *Roboterdynamik*, the two uses of the inverse dynamics: "Auslegung von
# Antrieben" (sizing the drives) and "Regelung mit Kompensation der dynamischen Kräfte"
# (control that compensates the dynamic forces). Both need a planned motion first:
# `robotik.trajectories` makes it, `robotik.drives` checks the motors against it and
# `robotik.control` follows it in a simulation.

# %%
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np

from robotik.control import computed_torque, pd, pd_gravity, pid_feedforward, tracking_study
from robotik.drives import Drive, Motor, choose_motors, size_drives
from robotik.models import irb1100
from robotik.trajectories import cubic, quintic, scurve, trapezoidal, via_points

np.set_printoptions(precision=4, suppress=True)

# %% [markdown]
# ## Exercise 10.1: the quintic by hand
#
# A rest-to-rest quintic from $q_0$ to $q_1 = q_0 + h$ in time $T$ is
# $q(t) = q_0 + h(10\sigma^3 - 15\sigma^4 + 6\sigma^5)$ with $\sigma = t/T$. Differentiate
# it: the speed peaks at $\sigma = 1/2$. Compute the peak speed for $h = 1$ rad, $T = 2$ s by
# hand and compare with `quintic`.

# %%
h, T = 1.0, 2.0
sigma = 0.5
v_by_hand = h * (30 * sigma**2 - 60 * sigma**3 + 30 * sigma**4) / T
traj = quintic(0.0, h, T)
q, qd, qdd = traj.sample([0.0, 1.0, 2.0])
print(f"by hand {v_by_hand} rad/s, quintic: {qd[1, 0]} rad/s (15 h / (8 T) = {15 * h / 16})")
np.testing.assert_allclose(qd[1, 0], v_by_hand)

# %% [markdown]
# ## Exercise 10.2: four shapes for the same move
#
# Limits $v_{max} = 1$ rad/s, $a_{max} = 2$ rad/s², $j_{max} = 10$ rad/s³. The trapezoidal
# profile (LSPB) is time-optimal under $v$ and $a$; the S-curve also limits the jerk and
# takes a little longer; cubic and quintic here get the LSPB's time.

# %%
lspb = trapezoidal(0.0, 1.0, v_max=1.0, a_max=2.0)
shapes = {"cubic": cubic(0.0, 1.0, lspb.duration), "quintic": quintic(0.0, 1.0, lspb.duration),
          "LSPB": lspb, "S-curve": scurve(0.0, 1.0, v_max=1.0, a_max=2.0, j_max=10.0)}
fig, axes = plt.subplots(3, 1, figsize=(7, 6), sharex=True)
for name, tr in shapes.items():
    t = np.linspace(0, tr.duration, 1001)
    for ax, y in zip(axes, tr.sample(t), strict=True):
        ax.plot(t, y[:, 0], label=name)
for ax, label in zip(axes, ["q (rad)", "qd (rad/s)", "qdd (rad/s²)"], strict=True):
    ax.set_ylabel(label)
axes[0].legend()
axes[-1].set_xlabel("t (s)")
fig.tight_layout()
for name, tr in shapes.items():
    print(f"{name:8s} T = {tr.duration:.3f} s, peak |qd| = {np.abs(tr.qd).max():.3f} rad/s, "
          f"peak |qdd| = {np.abs(tr.qdd).max():.3f} rad/s², jerk defined: {tr.qddd is not None}")

# %% [markdown]
# **Pitfall.** The usual LSPB formulas $t_b = v/a$, $T = h/v + v/a$ assume the cruise speed
# is reached. For $h = 0.1$ rad with the same limits, $v^2/a = 0.5 > h$: the formula's
# cruise time is negative. `trapezoidal` uses the triangle $T = 2\sqrt{h/a}$ instead.

# %%
h = 0.1
t_cruise_formula = h / 1.0 - 1.0 / 2.0
tri = trapezoidal(0.0, h, v_max=1.0, a_max=2.0)
print(f"formula's cruise time {t_cruise_formula:.2f} s (negative!); robotik: T = "
      f"{tri.duration:.4f} s = 2 sqrt(h/a) = {2 * np.sqrt(h / 2.0):.4f} s, "
      f"peak speed {np.abs(tri.qd).max():.3f} rad/s < v_max")

# %% [markdown]
# **Your turn.** Predict the S-curve's duration for $h = 2$ rad with $v_{max} = 1$,
# $a_{max} = 2$, $j_{max} = 10$: $T = h/v + v/a + a/j$ when the cruise phase exists. Change
# `h_mine` and check your formula.

# %%
h_mine = 2.0
prediction = h_mine / 1.0 + 1.0 / 2.0 + 2.0 / 10.0
print(f"prediction {prediction:.4f} s, scurve: "
      f"{scurve(0.0, h_mine, v_max=1.0, a_max=2.0, j_max=10.0).duration:.4f} s")

# %% [markdown]
# ## Exercise 10.3: several joints and via points
#
# With `sync="time"` every joint starts and stops together (the slowest sets the time); with
# `sync="phase"` the move is a straight line in joint space. `via_points` blends linear
# segments and keeps the limits on every blend.

# %%
q0, q1 = np.zeros(3), np.array([1.0, -0.3, 0.6])
for sync in ("time", "phase", "none"):
    tr = scurve(q0, q1, v_max=[1.0, 0.5, 1.0], a_max=3.0, j_max=30.0, sync=sync)
    print(f"sync={sync!r:8s} T = {tr.duration:.3f} s")
path = via_points([[0.0, 0.0], [1.0, 0.2], [1.2, 1.0], [0.2, 1.2]], v_max=1.0, a_max=4.0)
qs = path.sample(np.linspace(0, path.duration, 500))[0]
plt.figure(figsize=(4, 4))
plt.plot(qs[:, 0], qs[:, 1], label="via_points")
plt.plot([0, 1, 1.2, 0.2], [0, 0.2, 1.0, 1.2], "ko--", lw=0.5, label="via points")
plt.axis("equal")
plt.legend();

# %% [markdown]
# ## Exercise 10.4: size the drives of the IRB 1100
#
# A fast S-curve move with a 4 kg payload. Every axis gets the same 100 W motor behind a
# 1:100 gear (efficiency 0.8). Which axis fails, and why?

# %%
robot = irb1100()
move = scurve(np.deg2rad([-60, -20, 20, 0, 30, 0]), np.deg2rad([60, 40, -40, 90, 60, 90]),
              v_max=0.8 * robot.velocity_limits, a_max=20.0, j_max=200.0)
motor = Motor(rated_torque=0.32, peak_torque=0.95, max_speed=630.0, rotor_inertia=2e-5,
              envelope=([0, 350, 630], [0.95, 0.95, 0.45]), name="100 W")
report = size_drives(robot, move, [Drive(motor, 100.0, 0.8)] * 6, payload=4.0)
print(report)
report.plot(joints=[0, 1, 2]);

# %% [markdown]
# Axis 2 carries the arm and the payload against gravity the whole time: its RMS (thermal)
# torque, not its peak, decides. **Your turn:** give axis 2 a bigger motor or another gear
# ratio (`gear_2`) until it passes, or let `choose_motors` pick from a catalogue.

# %%
gear_2 = 100.0
drives = [Drive(motor, 100.0, 0.8)] * 6
drives[1] = Drive(motor, gear_2, 0.8)
print(size_drives(robot, move, drives, payload=4.0).table())
catalogue = [motor, Motor(0.64, 1.9, 630.0, 4e-5, name="200 W"),
             Motor(1.3, 3.8, 630.0, 1.2e-4, name="400 W")]
chosen = choose_motors(robot, move, catalogue, gear_ratio=100.0, efficiency=0.8, payload=4.0)
print([d.motor.name for d in chosen.drives])

# %% [markdown]
# ## Exercise 10.5: control with compensation
#
# The same reference under PD, PD with gravity compensation, PID with feed-forward of the
# inverse dynamics and computed torque; the last one also with a model that believes in a
# 1 kg payload that is not there. PD gains in N m/rad are scaled with the inertia each joint
# sees (the diagonal of M), computed torque's gains are accelerations ($\omega^2$,
# $2\omega$). The wrist rests, the main axes move.

# %%
ref = quintic(np.zeros(6), np.deg2rad([40, 30, -30, 0, 0, 0]), 0.5)
Md = np.diag(robot.mass_matrix(np.zeros(6)))
kp, kd = 400.0 * Md, 40.0 * Md
study = tracking_study(robot, ref, {
    "PD": pd(ref, kp, kd),
    "PD + G": pd_gravity(robot, ref, kp, kd),
    "PID + FF": pid_feedforward(robot, ref, kp, 4.0 * kp, kd),
    "computed torque": computed_torque(robot, ref, kp=400.0, kd=40.0),
    "CT, model +1 kg": computed_torque(robot, ref, kp=400.0, kd=40.0,
                                       model=robot.with_payload(1.0)),
}, t_end=1.0, dt=2e-3)
print(study)
study.plot(joints=[0, 1, 2]);

# %% [markdown]
# The wrong model looks worse than PD in the total: on the main axes computed torque still
# gains a factor of about 17 (see `r["CT, model +1 kg"].rms_error`), but the phantom payload's
# weight pulls the light wrist axis 5 off by 0.2 rad. Its PD-like feedback gain
# $M_{55} K_p$ is tiny, so a small model error there is a large angle.
#
# **Check yourself:** computed torque with the exact model tracks to micro-radians, and the
# compensation beats PD by orders of magnitude.

# %%
r = study.results
assert r["computed torque"].rms < 1e-4 * r["PD"].rms
print(f"PD / computed torque: x{r['PD'].rms / r['computed torque'].rms:.0f}")

# %% [markdown]
# **Your turn.** Saturate the drives: `tau_max` clips the controller's torque to what the
# motors deliver at the joint (`Drive.peak_joint_torque`). How much does computed torque
# lose when axis 2 can give only 25 N m (holding the arm takes about 21 N m)? Try 15 N m.

# %%
limits = np.array([d.peak_joint_torque for d in drives])
limits[1] = 25.0
saturated = tracking_study(robot, ref, {
    "CT, saturated": computed_torque(robot, ref, kp=400.0, kd=40.0, tau_max=limits)},
    t_end=1.0, dt=2e-3)
print(saturated)
