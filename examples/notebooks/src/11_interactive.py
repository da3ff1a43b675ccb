# ---
# jupyter:
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 11. Interactive exploration: teach pendant and browser viewer
#
# Move the arm and watch the numbers. `robotik.plotting.teach` puts the arm, one slider per
# joint and a live read-out into a matplotlib figure; `robotik.viewer` shows the same in
# the browser, with real meshes, a drag handle on the TCP that solves the inverse
# kinematics, and trajectory playback.
#
# **Interactive sliders in Jupyter** need the ipympl backend: `pip install ipympl`, then
# run `%matplotlib widget` instead of the `%matplotlib inline` below. With the inline
# backend (as when this notebook runs in CI) the figures are still pictures, and the cells
# drive the sliders from code, exactly as a grader does.

# %%
# %matplotlib inline
import matplotlib.pyplot as plt
import numpy as np

from robotik.kinematics import analytic_inverse_kinematics
from robotik.models import irb1100
from robotik.parallel import DeltaRobot
from robotik.plotting import teach

np.set_printoptions(precision=3, suppress=True)
robot = irb1100()

# %% [markdown]
# ## 11.1 The teach pendant
#
# Sliders in degrees, `pendant.q` in radians. The read-out shows the TCP position (mm),
# its orientation as Z-Y-Z Euler angles (the course's convention), ABB's confdata
# `[cf1, cf4, cf6, cfx]`, the manipulability and the nearest singularity.

# %%
pendant = teach(robot, np.deg2rad([20, 25, -15, 30, 50, 0]))
print(pendant.text.get_text())

# %% [markdown]
# Drag joint 5 (here: set it from code) towards 0: the wrist singularity, axes 4 and 6
# collinear. The arm turns red once `|sin q5| < 0.05`.

# %%
for q5 in (30.0, 10.0, 2.0, 0.0):
    pendant.sliders[4].set_val(q5)
    s = pendant.readout["singularity"]
    print(f"q5 = {q5:5.1f} deg: {s['kind']:8s} measure {s['measure']:.3f} near={s['near']}")

# %% [markdown]
# **Your turn:** find joint values where the *elbow* singularity is the nearest one (the arm
# stretched). Change `q_mine` and run the cell until the read-out says `elbow`.

# %%
q_mine = np.deg2rad([0, 30, -60, 0, 45, 0])  # change me
pendant.q = q_mine
print(pendant.readout["singularity"])

# %% [markdown]
# ## 11.2 Eight solutions, one pose
#
# *next IK solution* cycles through every branch of the analytic IK of the current TCP
# pose. The TCP does not move; the confdata's `cfx` runs through 0..7.

# %%
pendant.q = np.deg2rad([20, 25, -15, 30, 50, 0])
T = robot.forward_kinematics(pendant.q)
for _ in range(8):
    pendant.next_solution()
    cd = pendant.readout["confdata"]
    inside = bool(pendant.readout["within_limits"].all())
    print("cfx", cd[3], np.rad2deg(pendant.q).round(1), "within limits" if inside else
          "outside the joint ranges (red slider)")
np.testing.assert_allclose(robot.forward_kinematics(pendant.q), T, atol=1e-9)

# %% [markdown]
# **Check yourself:** the same eight come out of `analytic_inverse_kinematics`.

# %%
sols = analytic_inverse_kinematics(robot, T, within_limits=False)
print(sols.confdata[sols.valid])

# %% [markdown]
# ## 11.3 A parallel robot: sliders on the effector
#
# For the Delta robot the sliders move the effector; each leg follows from its own
# closed-form IK equation. Lower the effector until the arms cannot reach: the legs turn red.

# %%
delta_pendant = teach(DeltaRobot(0.2, 0.05, 0.3, 0.8))
for z in (-700.0, -900.0, -1090.0):
    delta_pendant.sliders[2].set_val(z)
    r = delta_pendant.readout
    print(f"z = {z:.0f} mm: reachable={r['reachable']}, actuators {r['actuators_deg']} deg")
plt.close("all")

# %% [markdown]
# ## 11.4 The browser viewer
#
# `view(robot)` starts a server on 127.0.0.1 and prints its URL; as the last expression of
# a cell the viewer shows inline (an iframe to that URL, served by this kernel). Everything
# the page needs comes with the installed package: no internet. Setting `v.q` moves the
# robot in every open page; `v.play(q, t)` plays a joint trajectory with a TCP trail.

# %%
from robotik.viewer import view

v = view(robot, np.deg2rad([20, 25, -15, 30, 50, 0]))
v

# %%
t = np.linspace(0.0, 1.0, 31)
q_path = np.deg2rad([20, 25, -15, 30, 50, 0]) + np.outer(t, np.deg2rad([-60, 10, 20, 0, -30, 90]))
v.play(q_path, t, speed=4.0)  # waits until played (wait=False returns at once)
print("final pose reached:", np.allclose(v.q, q_path[-1]))
print(v.readout["position_mm"].round(1), "mm")

# %% [markdown]
# **Your turn:** play a motion that passes through the wrist singularity (joint 5 through
# 0) and read the read-out's `singularity` at the end. In the page, drag the gizmo on the TCP
# and watch the transparent ghosts: the other IK solutions of the pose you drag to.

# %%
q_through = np.deg2rad([0, 20, -10, 0, 30, 0]) + np.outer(t, np.deg2rad([0, 0, 0, 0, -60, 0]))
v.play(q_through, t, speed=4.0)
print(v.readout["singularity"])
v.close()

# %% [markdown]
# ## 11.5 A URDF robot with meshes, and a mobile-robot scene
#
# A robot read from a URDF keeps its `<visual>` meshes; the viewer finds `package://`
# meshes next to the URDF (here example-robot-data's UR5). The mobile-robot scene shows an
# occupancy grid with the RRT tree, the planned path and the vehicle.

# %%
from pathlib import Path

from example_robot_data.robots_loader import ROBOTS, getModelPath

from robotik.mobile import RRT, load_map
from robotik.robots import SerialRobot
from robotik.viewer import MapScene

loader = ROBOTS["ur5"]
urdf = Path(getModelPath(loader.path)) / loader.path / loader.urdf_subpath / loader.urdf_filename
ur5 = SerialRobot.from_urdf(str(urdf), tip_link="tool0")
print(len(ur5.visuals), "visual meshes, e.g.", ur5.visuals[1].filename)
with view(ur5, np.deg2rad([0, -70, 90, -110, -90, 0])) as v_ur5:
    print(v_ur5.readout["singularity"])

# %%
grid = load_map("maze")
rrt = RRT(grid, None, step=1.0, max_iterations=3000, goal_tolerance=0.5,
          rng=np.random.default_rng(2), goal_bias=0.1)
path = rrt.plan([1.0, 1.0, 0.0], [19.0, 13.0, 0.0])
heading = np.arctan2(*np.diff(path.points, axis=0).T[::-1])
poses = np.column_stack([path.points, np.append(heading, heading[-1])])
with view(MapScene(grid, tree=rrt, path=path, poses=poses)) as v_map:
    v_map.play(poses, np.linspace(0.0, 1.0, len(poses)), speed=4.0)
    print("vehicle at", v_map.q.round(2))
