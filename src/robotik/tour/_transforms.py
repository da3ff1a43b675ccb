"""Tour chapter "transforms": a chain of homogeneous transforms, a point, and the inverse."""

from __future__ import annotations

from typing import Any

import numpy as np

import robotik.transforms as tf


def _matrix_lines(M: np.ndarray, indent: str = "    ") -> list[str]:
    M = np.round(M, 4) + 0.0
    return [indent + " ".join(f"{v:>8.4f}" for v in row) for row in M]


def run(ctx: Any) -> None:
    """Print the homogeneous-transform chapter."""
    ctx.heading("Homogeneous transforms: T_a_b maps points in frame b to frame a")
    ctx.print("A chain (subscripts cancel: T_0_3 = T_0_1 T_1_2 T_2_3):")
    T_0_1 = tf.trans_z(0.4) @ tf.rot_z(np.deg2rad(30.0))
    T_1_2 = tf.trans_x(0.3) @ tf.rot_y(np.deg2rad(-45.0))
    T_2_3 = tf.trans_z(0.1)
    ctx.print("  T_0_1 = T_trans(Z, 0.4) T_rot(Z, 30 deg)")
    ctx.print("  T_1_2 = T_trans(X, 0.3) T_rot(Y, -45 deg)")
    ctx.print("  T_2_3 = T_trans(Z, 0.1)")
    T_0_3 = tf.compose(T_0_1, T_1_2, T_2_3)
    ctx.print("  T_0_3 =")
    for line in _matrix_lines(T_0_3):
        ctx.print(line)
    p_3 = np.array([0.0, 0.0, 0.05])
    p_0 = tf.apply_transform(T_0_3, p_3)
    ctx.print(f"  point p_3 = {p_3} in frame 3 is p_0 = {np.round(p_0, 4) + 0} in frame 0")

    ctx.print()
    ctx.print("The inverse uses R^T, never a general matrix inverse:")
    ctx.print("  T_3_0 = [[R^T, -R^T p], [0, 1]] =")
    T_3_0 = tf.invert_transform(T_0_3)
    for line in _matrix_lines(T_3_0):
        ctx.print(line)
    back = tf.apply_transform(T_3_0, p_0)
    err = np.abs(T_0_3 @ T_3_0 - np.eye(4)).max()
    ctx.print(f"  T_3_0 maps p_0 back to {np.round(back, 4) + 0}")
    ctx.print(f"  max |T_0_3 T_3_0 - I| = {err:.1e}")
    if ctx.plots_dir is not None:
        from robotik.plotting import plot_frame

        frames = np.stack([np.eye(4), T_0_1, T_0_1 @ T_1_2, T_0_3])
        art = plot_frame(frames, length=0.1, label=["0", "1", "2", "3"])
        ax = art.x.axes
        ax.plot(*tf.translation_of(frames).T, color="0.5", linestyle="--", linewidth=1)
        ax.scatter(*p_0, color="k", s=30)
        ax.text(*(p_0 + 0.02), "p", color="k")
        ax.set_title("T_0_3 = T_0_1 T_1_2 T_2_3 and the point p_0 = T_0_3 p_3")
        ctx.save_figure(ax.figure, "transforms_chain")
