"""The constants the dynamics kernels run on.

The kernels in this subpackage work in *canonical joint frames*: for every joint the
frame is turned (by a fixed rotation ``A_i`` with ``A_i e_z = axes[i]``) so that the joint
moves about or along its own z axis. With ``T_{i-1}_{i} = P_i Rot(axis_i, theta_i)`` and
``Rot(axis, theta) = A Rz(theta) A^T``, the canonical frame ``i' = i A_i`` obeys

.. math::

    T_{(i-1)'}{}_{i'} = (A_{i-1}^T P_i A_i)\\, R_z(\\theta_i),

so only a constant placement and an elementary z rotation remain. Inertials are rotated into
the same frames once (``com' = A^T com``, ``I' = A^T I A``) and stored as Python floats, so
one kernel runs on Python floats for a single state (fast) and on numpy columns for a batch.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from robotik.kinematics import Chain, check_inertials
from robotik.kinematics._chain import as_chain
from robotik.kinematics._forward import _alignment

FloatArray = NDArray[np.float64]

__all__ = ["DynamicsModel", "as_chain", "check_inertials", "dynamics_model"]


_EPS = 1e-15


def _rotation_function(R: FloatArray) -> Callable[[Any, Any, Any], tuple[Any, Any, Any]]:
    """A generated ``lambda x, y, z: R @ (x, y, z)`` with the constant entries inlined."""
    names = ("x", "y", "z")
    rows = []
    for r in range(3):
        terms = []
        for k in range(3):
            c = float(R[r, k])
            # rounding noise such as cos(pi/2) = 6e-17 of DH angles counts as exact
            # (as in the forward-kinematics code generator): |change| <= 1e-15
            if abs(c) <= _EPS:
                continue
            if abs(c - 1.0) <= _EPS:
                c = 1.0
            elif abs(c + 1.0) <= _EPS:
                c = -1.0
            terms.append(names[k] if c == 1.0 else f"-{names[k]}" if c == -1.0
                         else f"{c!r} * {names[k]}")
        rows.append(" + ".join(terms) if terms else "0.0")
    source = f"lambda x, y, z: ({rows[0]}, {rows[1]}, {rows[2]})"
    return eval(source, {"__builtins__": {}})  # type: ignore[no-any-return]


@dataclass(frozen=True, eq=False)
class DynamicsModel:
    """Per-joint constants in canonical frames (floats), prepared once per chain.

    ``joints[i]`` = (prismatic, offset, R' (9, row-major), p' (3), r'_z = R'[:, 2] (3),
    mass, h = m com' (3), I about the origin (xx, xy, xz, yy, yz, zz), viscous, coulomb).
    ``rotate[i]`` and ``rotate_back[i]`` are generated functions ``(x, y, z) -> R' v`` and
    ``-> R'^T v`` with R''s entries inlined and exact zeros (and unit factors) skipped: DH and
    URDF placements are mostly zeros and ones, so this saves most of the operations, both on
    floats and on batch columns. Entries within 1e-15 of 0 or +-1 (rounding noise of DH
    angles such as cos(pi/2)) are taken as exact.
    ``tcp`` is ``T_{n'}_{TCP}`` (4, 4), ``base`` the base transform ``T_world_link0``
    (4, 4) and ``align`` the stack of ``A_i`` (n, 3, 3).
    """

    n: int
    joints: tuple[tuple[Any, ...], ...]
    tcp: FloatArray
    base: FloatArray
    align: FloatArray
    has_friction: bool
    rotate: tuple[Callable[[Any, Any, Any], tuple[Any, Any, Any]], ...] = ()
    rotate_back: tuple[Callable[[Any, Any, Any], tuple[Any, Any, Any]], ...] = ()


_CACHE: weakref.WeakKeyDictionary[Chain, DynamicsModel] = weakref.WeakKeyDictionary()


def dynamics_model(chain: Chain) -> DynamicsModel:
    """The (cached) :class:`DynamicsModel` of ``chain``; validates the inertials once."""
    model = _CACHE.get(chain)
    if model is not None:
        return model
    n = chain.n_joints
    # the same canonical frames as the kinematics kernels (identity for +z axes)
    align = np.array([_alignment(chain.axes[i])[:3, :3] for i in range(n)]).reshape(n, 3, 3)
    joints = []
    prev = np.eye(3)
    for i in range(n):
        A = align[i]
        P = chain.placements[i]
        R = prev.T @ P[:3, :3] @ A
        p = prev.T @ P[:3, 3]
        m = float(chain.masses[i])
        com = A.T @ chain.coms[i]
        Ic = A.T @ chain.inertias[i] @ A
        # inertia about the joint origin (parallel-axis theorem)
        Io = Ic + m * (float(com @ com) * np.eye(3) - np.outer(com, com))
        h = m * com
        joints.append((
            bool(chain.prismatic[i]), float(chain.offsets[i]),
            tuple(float(v) for v in R.ravel()), tuple(float(v) for v in p),
            tuple(float(v) for v in R[:, 2]), m, tuple(float(v) for v in h),
            (float(Io[0, 0]), float(Io[0, 1]), float(Io[0, 2]), float(Io[1, 1]),
             float(Io[1, 2]), float(Io[2, 2])),
            float(chain.viscous[i]), float(chain.coulomb[i]),
        ))
        prev = A
    tcp = np.eye(4)
    tcp[:3, :3] = prev.T
    tcp = tcp @ chain.flange @ chain.tool
    model = DynamicsModel(
        n=n, joints=tuple(joints), tcp=tcp, base=np.array(chain.base), align=align,
        has_friction=bool(np.any(chain.coulomb > 0) or np.any(chain.viscous > 0)),
        rotate=tuple(_rotation_function(np.array(j[2]).reshape(3, 3)) for j in joints),
        rotate_back=tuple(_rotation_function(np.array(j[2]).reshape(3, 3).T) for j in joints),
    )
    _CACHE[chain] = model
    return model
