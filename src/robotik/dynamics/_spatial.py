"""World-frame spatial quantities (Featherstone's notation, rows [v; w]), batched.

Used by the Christoffel-symbol Coriolis matrix and by Cartesian dynamics, where explicit
6x6 matrices read like the textbook formulas. Twists are taken at the world origin:
``S_j = [p_j x z_j; z_j]`` for a revolute joint (axis z_j through p_j), ``[z_j; 0]`` for a
prismatic one.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from robotik.kinematics import Chain, chain_frames
from robotik.rotations import skew

__all__ = ["crf", "crm", "world_axes_and_inertias"]

FloatArray = NDArray[np.float64]


def crm(V: FloatArray) -> FloatArray:
    """Motion cross product matrix: ``crm(V) U = V x U`` for twists [v; w], (..., 6, 6)."""
    out = np.zeros((*V.shape[:-1], 6, 6))
    sw = skew(V[..., 3:])
    out[..., :3, :3] = sw
    out[..., :3, 3:] = skew(V[..., :3])
    out[..., 3:, 3:] = sw
    return out


def crf(V: FloatArray) -> FloatArray:
    """Force cross product matrix ``crf(V) = -crm(V)^T`` (for wrenches [f; n])."""
    return -np.swapaxes(crm(V), -1, -2)


def world_axes_and_inertias(chain: Chain, q: FloatArray) -> tuple[FloatArray, FloatArray,
                                                                   FloatArray]:
    """Joint twists S (..., n, 6), link spatial inertias (..., n, 6, 6) and the TCP pose.

    Both at the world origin in world coordinates. Returns ``(S, inertias, T_world_tcp)``.
    """
    frames = chain_frames(chain, q)
    n = chain.n_joints
    R = frames[..., 1:n + 1, :3, :3]
    p = frames[..., 1:n + 1, :3, 3]
    z = np.einsum("...ij,...j->...i", R, chain.axes)
    S = np.where(chain.prismatic[:, None], np.concatenate([z, np.zeros_like(z)], -1),
                 np.concatenate([np.cross(p, z), z], -1))
    c = np.einsum("...ij,...j->...i", R, chain.coms) + p
    Ic = R @ chain.inertias @ np.swapaxes(R, -1, -2)
    m = chain.masses[:, None, None]
    sc = skew(c)
    inertia = np.zeros((*S.shape, 6))
    inertia[..., :3, :3] = m * np.eye(3)
    inertia[..., :3, 3:] = -m * sc
    inertia[..., 3:, :3] = m * sc
    inertia[..., 3:, 3:] = Ic - m * (sc @ sc)
    return S, inertia, frames[..., n + 1, :, :]
