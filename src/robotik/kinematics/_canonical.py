"""Canonical joint frames: every joint moves about or along its own z axis (computed once).

A joint chain may have any unit joint axis (URDF). The kernels (forward kinematics,
Jacobians, the Newton-Euler recursion) are simplest when every joint rotates about or slides
along z, so each joint frame i is turned by a constant rotation ``A_i`` with
``A_i e_z = axes[i]`` (the identity for a ``+z`` axis, as in DH). With
``T_{i-1}_i = P_i Rot(axis_i, x_i)`` and ``Rot(axis, x) = A Rz(x) A^T``, the canonical frame
``i' = i A_i`` obeys

.. math::

    T_{(i-1)'}{}_{i'} = (A_{i-1}^T P_i A_i)\\, M_z(x_i),

a constant placement ``P'_i`` followed by a rotation about (or translation along) z. The TCP
is ``T_{n'}_{TCP} = A_n^T \\, flange \\, tool``. Inertials are rotated into the same frames
once (``com' = A^T com``, ``I' = A^T I A``) and taken about the joint origin.

This preprocessing is written once, here; the chain keeps its result as cached properties
(:attr:`Chain.canonical <robotik.kinematics.Chain.canonical>` and
:attr:`Chain.canonical_inertials <robotik.kinematics.Chain.canonical_inertials>`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, cast

import numpy as np
from numpy.typing import NDArray

from robotik._columns import Column, Emitter, compile_kernel

if TYPE_CHECKING:
    from ._chain import Chain

__all__ = ["CanonicalFrames", "CanonicalInertials", "alignment", "canonical_frames",
           "canonical_inertials"]

FloatArray = NDArray[np.float64]
#: ``(x, y, z) -> R v`` with a constant rotation R folded in (generated straight-line code).
Rotation = Callable[[Column, Column, Column], tuple[Column, Column, Column]]


def alignment(axis: FloatArray) -> FloatArray:
    """A constant rotation A (3x3) with ``A e_z = axis``; exactly the identity for ``+z``.

    The rotation about ``e_z x axis`` by the angle between them (Rodrigues' formula); the
    exact half turn ``diag(1, -1, -1)`` for ``-z``.

    Examples
    --------
    >>> alignment(np.array([1.0, 0.0, 0.0])) @ [0.0, 0.0, 1.0]
    array([1., 0., 0.])
    """
    z = np.array([0.0, 0.0, 1.0])
    if np.allclose(axis, z, atol=1e-15, rtol=0.0):
        return np.eye(3)
    if np.allclose(axis, -z, atol=1e-15, rtol=0.0):
        return np.diag([1.0, -1.0, -1.0])
    w = np.cross(z, axis)
    s, c = float(np.linalg.norm(w)), float(axis[2])
    k = w / s
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    A: FloatArray = np.eye(3) + s * K + (1.0 - c) * (K @ K)
    return A


def _rotation_kernel(R: FloatArray, name: str) -> Rotation:
    """Generated ``(x, y, z) -> R (x, y, z)`` with R's zero and unit entries folded away."""
    em = Emitter()
    out = em.rotate(R, ["x", "y", "z"])
    return cast(Rotation, compile_kernel(name, ["x", "y", "z"], em.lines, out))


@dataclass(frozen=True, eq=False)
class CanonicalFrames:
    """The chain's geometry in canonical joint frames (see the module docstring).

    Attributes
    ----------
    align : ndarray, shape (n, 3, 3)
        ``A_i`` with ``A_i e_z = axes[i]``.
    placements : ndarray, shape (n, 4, 4)
        ``P'_i = A_{i-1}^T P_i A_i`` (``A_{-1} = I``).
    tail : ndarray, shape (4, 4)
        ``T_{n'}_{TCP} = A_n^T flange tool`` (``flange tool`` for a chain without joints).
    rotations, positions : tuples of n tuples of floats
        The rotation (9 entries, row-major) and translation (3) of each ``P'_i``, as floats
        for the kernels.
    rotate, rotate_back : tuples of n functions
        Generated ``v -> R'_i v`` and ``v -> R'_i^T v`` with the constant entries folded in
        (DH and URDF placements are mostly zeros and ones, so most products drop out).
    """

    align: FloatArray
    placements: FloatArray
    tail: FloatArray
    rotations: tuple[tuple[float, ...], ...]
    positions: tuple[tuple[float, float, float], ...]
    rotate: tuple[Rotation, ...]
    rotate_back: tuple[Rotation, ...]


@dataclass(frozen=True, eq=False)
class CanonicalInertials:
    """Link inertials in the canonical joint frames, as floats for the kernels.

    Attributes
    ----------
    masses : tuple of n floats
        Link masses m_i (kg).
    first_moments : tuple of n (hx, hy, hz)
        ``h_i = m_i com'_i`` (kg m).
    inertias : tuple of n (Ixx, Ixy, Ixz, Iyy, Iyz, Izz)
        Rotational inertia about the joint origin (parallel-axis theorem), kg m^2.
    viscous, coulomb : tuple of n floats
        Joint friction coefficients.
    has_friction : bool
        Whether any friction coefficient is nonzero.
    """

    masses: tuple[float, ...]
    first_moments: tuple[tuple[float, float, float], ...]
    inertias: tuple[tuple[float, float, float, float, float, float], ...]
    viscous: tuple[float, ...]
    coulomb: tuple[float, ...]
    has_friction: bool

    @cached_property
    def key(self) -> InertialsKey:
        """All the values as one dictionary key whose hash is computed once (the key of the
        dynamics kernels traced with these inertials folded in)."""
        return InertialsKey((self.masses, self.first_moments, self.inertias, self.viscous,
                             self.coulomb))


class InertialsKey:
    """A tuple of values as a dictionary key: hashed once, compared by value (quickly when
    it is the same object, the usual case of a chain looking up its own kernels)."""

    __slots__ = ("_hash", "values")

    def __init__(self, values: tuple[object, ...]) -> None:
        self.values = values
        self._hash = hash(values)

    def __hash__(self) -> int:
        return self._hash

    def __eq__(self, other: object) -> bool:
        return self is other or (isinstance(other, InertialsKey) and self._hash == other._hash
                                 and self.values == other.values)


def canonical_frames(chain: Chain) -> CanonicalFrames:
    """The canonical frames of ``chain`` (use the cached ``chain.canonical``)."""
    n = chain.n_joints
    align = np.array([alignment(chain.axes[i]) for i in range(n)]).reshape(n, 3, 3)
    placements = np.empty((n, 4, 4))
    prev = np.eye(3)
    for i in range(n):
        P = np.array(chain.placements[i])
        out = np.eye(4)
        out[:3, :3] = prev.T @ P[:3, :3] @ align[i]
        out[:3, 3] = prev.T @ P[:3, 3]
        placements[i] = out
        prev = align[i]
    last = np.eye(4)
    last[:3, :3] = prev.T
    tail = last @ chain.flange @ chain.tool
    rotations = tuple(tuple(float(v) for v in P[:3, :3].ravel()) for P in placements)
    positions = tuple((float(P[0, 3]), float(P[1, 3]), float(P[2, 3])) for P in placements)
    for a in (align, placements, tail):
        a.setflags(write=False)
    return CanonicalFrames(
        align=align, placements=placements, tail=tail, rotations=rotations,
        positions=positions,
        rotate=tuple(_rotation_kernel(P[:3, :3], f"rotate_{i + 1}")
                     for i, P in enumerate(placements)),
        rotate_back=tuple(_rotation_kernel(P[:3, :3].T, f"rotate_back_{i + 1}")
                          for i, P in enumerate(placements)),
    )


def canonical_inertials(chain: Chain) -> CanonicalInertials:
    """The inertials of ``chain`` in its canonical frames (use ``chain.canonical_inertials``)."""
    align = chain.canonical.align
    masses, moments, inertias = [], [], []
    for i in range(chain.n_joints):
        A = align[i]
        m = float(chain.masses[i])
        com = A.T @ chain.coms[i]
        Ic = A.T @ chain.inertias[i] @ A
        # about the joint origin (parallel-axis theorem)
        Io = Ic + m * (float(com @ com) * np.eye(3) - np.outer(com, com))
        h = m * com
        masses.append(m)
        moments.append((float(h[0]), float(h[1]), float(h[2])))
        inertias.append((float(Io[0, 0]), float(Io[0, 1]), float(Io[0, 2]), float(Io[1, 1]),
                         float(Io[1, 2]), float(Io[2, 2])))
    viscous = tuple(float(v) for v in chain.viscous)
    coulomb = tuple(float(v) for v in chain.coulomb)
    return CanonicalInertials(
        masses=tuple(masses), first_moments=tuple(moments), inertias=tuple(inertias),
        viscous=viscous, coulomb=coulomb, has_friction=any(viscous) or any(coulomb))
