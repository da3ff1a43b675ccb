"""Tour chapter "rotations": elementary rotations, Z-Y-Z Euler angles, gimbal lock,
axis-angle and quaternions, with the formula sheet's example numbers."""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np

import robotik.rotations as rot
from robotik.errors import GimbalLockWarning


def _matrix_lines(M: np.ndarray, indent: str = "    ") -> list[str]:
    M = np.round(M, 4) + 0.0  # no "-0.0000"
    return [indent + " ".join(f"{v:>8.4f}" for v in row) for row in M]


def _deg(x: Any) -> str:
    return "(" + ", ".join(f"{v:.2f}" for v in np.degrees(np.atleast_1d(x))) + ") deg"


def run(ctx: Any) -> None:
    """Print the rotation chapter."""
    ctx.heading("Rotations: 0R1 maps coordinates in frame 1 to frame 0 (v_0 = 0R1 v_1)")
    ctx.print("Elementary rotation R(Z, 30 deg):")
    for line in _matrix_lines(rot.rot_z(np.deg2rad(30.0))):
        ctx.print(line)
    R = rot.matrix_from_axes([0, 1, 0], [-1, 0, 0], [0, 0, 1])
    ctx.print("R from frame axes (x1 = y0, y1 = -x0, z1 = z0),")
    ctx.print("entry (i, j) = axis_j(frame 1) . axis_i(frame 0):")
    for line in _matrix_lines(R):
        ctx.print(line)

    ctx.print()
    ctx.print("Z-Y-Z Euler angles (intrinsic, the sheet's form R = R(Z,a) R(Y,b) R(Z,g)):")
    angles = np.deg2rad([30.0, 45.0, 60.0])
    R = rot.matrix_from_euler(angles, "Z-Y-Z", extrinsic=False)
    ctx.print(f"  (a, b, g) = {_deg(angles)} gives")
    for line in _matrix_lines(R):
        ctx.print(line)
    back = rot.euler_from_matrix(R, "ZYZ", extrinsic=False)
    ctx.print(f"  and back: {_deg(back)}  (b = atan2(sqrt(r31^2 + r32^2), r33), no division)")
    R2 = rot.matrix_from_euler(np.deg2rad([300.0, 45.0, 200.0]), "ZYZ", extrinsic=False)
    back2 = rot.euler_from_matrix(R2, "ZYZ", extrinsic=False)
    ctx.print(f"  sheet's range 0..360 deg: (300, 45, 200) deg comes back as {_deg(back2)};")
    ctx.print(f"  add 360 deg to negative a, g: {_deg(np.mod(back2, 2 * np.pi))}")

    ctx.print()
    ctx.print("Gimbal lock: b = 0 makes R = R(Z, a + g); only the sum a + g is determined.")
    R = rot.matrix_from_euler(np.deg2rad([30.0, 0.0, 60.0]), "ZYZ", extrinsic=False)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", GimbalLockWarning)
        locked = rot.euler_from_matrix(R, "ZYZ", extrinsic=False)
    ctx.print(f"  (30, 0, 60) deg -> {_deg(locked)}; warning: "
              f"{caught[0].category.__name__ if caught else 'none'}")
    err = np.abs(rot.matrix_from_euler(locked, "ZYZ", extrinsic=False) - R).max()
    ctx.print(f"  the third angle is set to 0, the first carries a + g; max |R' - R| = {err:.1e}")
    near = rot.matrix_from_euler([0.5, 1e-9, 0.7], "ZYZ", extrinsic=False)
    e = rot.euler_from_matrix(near, "ZYZ", extrinsic=False)
    err = np.abs(rot.matrix_from_euler(e, "ZYZ", extrinsic=False) - near).max()
    ctx.print(f"  next to the lock (b = 1e-9 rad) no warning, and R is reproduced to {err:.1e}")

    ctx.print()
    ctx.print("Axis-angle (Drehwinkel und Drehvektor): R = I + sin(t) S(k) + (1 - cos t) S(k)^2")
    k = np.array([1.0, 1.0, 1.0]) / np.sqrt(3.0)
    R = rot.matrix_from_axis_angle(k, np.deg2rad(120.0))
    x_new = np.round(R[:, 0], 4) + 0
    ctx.print(f"  120 deg about (1, 1, 1)/sqrt(3) permutes the axes: x -> {x_new}")
    for theta in (0.0, np.pi - 1e-9, np.pi):
        axis, angle = rot.axis_angle_from_matrix(rot.matrix_from_axis_angle(k, theta))
        ctx.print(f"  angle {theta:.10f} -> axis {np.round(axis, 6) + 0}, "
                  f"angle {float(angle):.10f}")
    ctx.print("  (at angle 0 any axis is right: the default (0, 0, 1); near pi the sheet's")
    ctx.print("   1/(2 sin t) formula loses accuracy, robotik uses the symmetric part of R)")

    ctx.print()
    ctx.print("Quaternions (E0, E1, E2, E3) = (w, x, y, z), Shepperd's method, E0 >= 0:")
    for label, R in [("R(Z, 90 deg)", rot.rot_z(np.pi / 2)), ("R(X, 180 deg)", rot.rot_x(np.pi))]:
        q = rot.quaternion_from_matrix(R)
        ctx.print(f"  {label:<14} -> q = {np.round(q, 4) + 0}")
    p = rot.quaternion_from_axis_angle([0, 0, 1], np.pi / 2)
    q = rot.quaternion_from_axis_angle([1, 0, 0], np.pi / 2)
    pq = rot.quaternion_multiply(p, q)
    same = np.allclose(rot.matrix_from_quaternion(pq),
                       rot.matrix_from_quaternion(p) @ rot.matrix_from_quaternion(q))
    ctx.print(f"  p * q = {np.round(pq, 4) + 0}; R(p q) == R(p) R(q): {same}")
    half = rot.quaternion_slerp([1.0, 0.0, 0.0, 0.0], p, 0.5)
    _, angle = rot.axis_angle_from_quaternion(half)
    ctx.print(f"  slerp halfway from identity to R(Z, 90 deg): angle {np.degrees(angle):.1f} deg")
    if ctx.plots_dir is not None:
        _zyz_figure(ctx)


def _zyz_figure(ctx: Any) -> None:
    """The intrinsic Z-Y-Z turns (30, 45, 60) deg one by one, each about the moved axes."""
    import matplotlib.pyplot as plt

    from robotik.plotting import plot_rotation

    a, b, g = np.deg2rad([30.0, 45.0, 60.0])
    steps = [("R(Z, 30 deg)", rot.rot_z(a)),
             ("R(Z, 30) R(Y, 45): about the new y", rot.rot_z(a) @ rot.rot_y(b)),
             ("R(Z, 30) R(Y, 45) R(Z, 60): the newest z",
              rot.matrix_from_euler([a, b, g], "ZYZ", extrinsic=False))]
    fig = plt.figure(figsize=(12, 4.2))
    before = np.eye(3)
    for k, (title, R) in enumerate(steps):
        ax = fig.add_subplot(1, 3, k + 1, projection="3d")
        plot_rotation(before, ax=ax, alpha=0.3)
        plot_rotation(R, ax=ax, linewidth=3.0)
        for set_lim in (ax.set_xlim, ax.set_ylim, ax.set_zlim):
            set_lim(-1.0, 1.0)
        ax.view_init(elev=20, azim=-25)
        ax.set_title(title, fontsize=10)
        before = R
    fig.suptitle("Z-Y-Z Euler angles, intrinsic (faint: the frame before each turn)")
    ctx.save_figure(fig, "rotations_zyz")
