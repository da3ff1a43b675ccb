"""The dynamics column kernels: joint transforms, Newton-Euler, composite bodies, Cholesky.

Each kernel is written once with ``+ - * /`` and the operations object ``ops`` of
:mod:`robotik._columns`: its entries are Python floats for one state (``ops`` =
:data:`~robotik._columns.FLOAT`) or 1-D numpy columns for a batch (:data:`~robotik._columns.ARRAY`,
driven by :func:`~robotik._columns.run_batch`). They work in the chain's canonical joint frames
(:attr:`Chain.canonical <robotik.kinematics.Chain.canonical>`): every joint moves about or along
its own z axis, with the link inertials of :attr:`Chain.canonical_inertials
<robotik.kinematics.Chain.canonical_inertials>` (mass m, first moment h = m c, rotational
inertia I about the joint origin).

Notation (Craig, ch. 6): in frame i, ``w`` angular velocity, ``wd`` angular acceleration,
``vd`` linear acceleration of the frame origin (gravity enters as a base acceleration ``-g``).
The body's Newton-Euler wrench about its origin is

    f = m vd + wd x h + w x (w x h),      n = I wd + w x (I w) + h x vd,

and the backward pass accumulates ``f_i = F_i + R f_{i+1}``,
``n_i = N_i + R n_{i+1} + p x (R f_{i+1})``; the joint torque is ``n_i . z`` (or ``f_i . z``).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import TypeAlias, cast

import numpy as np

from robotik._columns import (
    FLOAT,
    Column,
    GeneratedKernel,
    Ops,
    Traced,
    TracingOps,
    cholesky_substitute,
    trace_kernel,
)
from robotik._columns import cholesky_factor as factor_spd
from robotik.errors import SingularityError
from robotik.kinematics import Chain

__all__ = [
    "JointTransform",
    "cholesky_factor",
    "cholesky_substitute",
    "composite_inertia_matrix",
    "friction",
    "full_matrix",
    "joint_transforms",
    "newton_euler",
    "run_traced",
    "run_traced_columns",
    "traced_dynamics",
]

#: ``(x, y, z) -> R v`` with a constant rotation folded in (``Chain.canonical.rotate``).
Rotation: TypeAlias = Callable[[Column, Column, Column], tuple[Column, Column, Column]]
#: Per joint: ``rotate`` (R'_i v), ``rotate_back`` (R'_i^T v), cos and sin of the joint angle
#: (1 and 0 for a prismatic joint), the joint origin p in the parent frame and whether the
#: joint is prismatic. The rotation from joint frame i to its parent is ``R'_i Rz(theta_i)``.
JointTransform: TypeAlias = tuple[Rotation, Rotation, Column, Column, Column, Column, Column,
                                  bool]

NOT_POSITIVE_DEFINITE = ("mass matrix is not positive definite (does every joint move a mass "
                         "with inertia?)")


def joint_transforms(ops: Ops, chain: Chain, q: Sequence[Column]) -> list[JointTransform]:
    """The parent-to-child transforms of every joint at the joint values ``q`` (n entries).

    The joint angle is ``q_i + offset_i``; a prismatic joint slides its origin along its
    axis, ``p + theta R'_i e_z``.
    """
    frames = chain.canonical
    prismatic: list[bool] = chain.prismatic.tolist()
    offsets: list[float] = chain.offsets.tolist()
    cos, sin = ops.cos, ops.sin
    rotate, back, positions = frames.rotate, frames.rotate_back, frames.positions
    out: list[JointTransform] = []
    # indexed loops: cheaper than zip here (which with strict= parses its keyword per call)
    for i in range(len(offsets)):
        theta = q[i] + offsets[i]
        px, py, pz = positions[i]
        if prismatic[i]:
            r = frames.rotations[i]
            out.append((rotate[i], back[i], 1.0, 0.0, px + r[2] * theta, py + r[5] * theta,
                        pz + r[8] * theta, True))
        else:
            out.append((rotate[i], back[i], cos(theta), sin(theta), px, py, pz, False))
    return out


def newton_euler(chain: Chain, joints: Sequence[JointTransform], qd: Sequence[Column] | None,
                 qdd: Sequence[Column] | None, gravity: tuple[float, float, float],
                 wrench: Sequence[Column] | None) -> list[Column]:
    """Joint torques of the rigid-body dynamics (recursive Newton-Euler, no friction).

    ``gravity`` is given in the base (link 0) frame; ``wrench`` is the wrench
    (fx, fy, fz, nx, ny, nz) the last body exerts on its environment, in the canonical last
    frame about its origin (or None). ``qd``/``qdd`` None mean zero.
    """
    inertials = chain.canonical_inertials
    zero: Column = 0.0
    # the base is at rest, accelerated upwards by -g
    wx: Column = 0.0
    wy: Column = 0.0
    wz: Column = 0.0
    ax: Column = 0.0
    ay: Column = 0.0
    az: Column = 0.0
    vx: Column = -gravity[0]
    vy: Column = -gravity[1]
    vz: Column = -gravity[2]
    moving = False  # whether w is non-zero so far (skips work at the base)
    spinning = False  # whether wd is non-zero so far
    forces: list[tuple[Column, Column, Column, Column, Column, Column]] = []
    masses, moments, inertias = inertials.masses, inertials.first_moments, inertials.inertias
    for i in range(len(joints)):
        _, back, c, s, px, py, pz, pris = joints[i]
        m = masses[i]
        hx, hy, hz = moments[i]
        Ixx, Ixy, Ixz, Iyy, Iyz, Izz = inertias[i]
        # acceleration of the new origin in the parent frame: wd x p + w x (w x p) + vd
        if spinning:
            tx = ay * pz - az * py + vx
            ty = az * px - ax * pz + vy
            tz = ax * py - ay * px + vz
        else:
            tx, ty, tz = vx, vy, vz
        if moving:
            ux = wy * pz - wz * py
            uy = wz * px - wx * pz
            uz = wx * py - wy * px
            tx = tx + wy * uz - wz * uy
            ty = ty + wz * ux - wx * uz
            tz = tz + wx * uy - wy * ux
        # into the new frame: R^T = Rz^T R'^T
        bx, by, vz = back(tx, ty, tz)
        vx = c * bx + s * by
        vy = c * by - s * bx
        if moving:
            bx, by, wz = back(wx, wy, wz)
            wx = c * bx + s * by
            wy = c * by - s * bx
        if spinning:
            bx, by, az = back(ax, ay, az)
            ax = c * bx + s * by
            ay = c * by - s * bx
        if pris:
            if qd is not None and moving:
                # Coriolis term 2 w x (dq z)
                dq = 2.0 * qd[i]
                vx = vx + wy * dq
                vy = vy - wx * dq
            if qdd is not None:
                vz = vz + qdd[i]
        else:
            if qd is not None:
                dq = qd[i]
                if moving:
                    # wd += w_parent' x (dq z)
                    ax = ax + wy * dq
                    ay = ay - wx * dq
                    spinning = True
                wz = wz + dq
                moving = True
            if qdd is not None:
                az = az + qdd[i]
                spinning = True
        # Newton-Euler wrench of body i about its origin
        fx = m * vx
        fy = m * vy
        fz = m * vz
        nx = hy * vz - hz * vy
        ny = hz * vx - hx * vz
        nz = hx * vy - hy * vx
        if spinning:
            fx = fx + ay * hz - az * hy
            fy = fy + az * hx - ax * hz
            fz = fz + ax * hy - ay * hx
            nx = nx + Ixx * ax + Ixy * ay + Ixz * az
            ny = ny + Ixy * ax + Iyy * ay + Iyz * az
            nz = nz + Ixz * ax + Iyz * ay + Izz * az
        if moving:
            ux = wy * hz - wz * hy
            uy = wz * hx - wx * hz
            uz = wx * hy - wy * hx
            fx = fx + wy * uz - wz * uy
            fy = fy + wz * ux - wx * uz
            fz = fz + wx * uy - wy * ux
            lx = Ixx * wx + Ixy * wy + Ixz * wz
            ly = Ixy * wx + Iyy * wy + Iyz * wz
            lz = Ixz * wx + Iyz * wy + Izz * wz
            nx = nx + wy * lz - wz * ly
            ny = ny + wz * lx - wx * lz
            nz = nz + wx * ly - wy * lx
        forces.append((fx, fy, fz, nx, ny, nz))
    # backward pass, from the tip to the base
    n = len(joints)
    if n == 0:
        return []
    tau: list[Column] = [zero] * n
    if wrench is not None:
        fx, fy, fz, nx, ny, nz = wrench
        fx, fy, fz = forces[-1][0] + fx, forces[-1][1] + fy, forces[-1][2] + fz
        nx, ny, nz = forces[-1][3] + nx, forces[-1][4] + ny, forces[-1][5] + nz
    else:
        fx, fy, fz, nx, ny, nz = forces[-1]
    for i in range(n - 1, 0, -1):
        rotate, _, c, s, px, py, pz, pris = joints[i]
        tau[i] = fz if pris else nz
        # to the parent frame: R = R' Rz
        fx, fy, fz = rotate(c * fx - s * fy, s * fx + c * fy, fz)
        mx, my, mz = rotate(c * nx - s * ny, s * nx + c * ny, nz)
        Fx, Fy, Fz, Nx, Ny, Nz = forces[i - 1]
        nx = Nx + (mx + py * fz - pz * fy)
        ny = Ny + (my + pz * fx - px * fz)
        nz = Nz + (mz + px * fy - py * fx)
        fx, fy, fz = Fx + fx, Fy + fy, Fz + fz
    tau[0] = fz if joints[0][7] else nz
    return tau


def composite_inertia_matrix(chain: Chain, joints: Sequence[JointTransform]
                             ) -> list[list[Column]]:
    """The joint-space mass matrix by composite rigid bodies, as lower-triangle rows.

    Row i holds ``M_i0 .. M_ii`` (M is symmetric). Composite inertias (m, h, I about the
    origin) are accumulated from the tip to the base. Column j is the wrench the composite
    body j needs for a unit acceleration of joint j (``[-h_y, h_x, 0; I_xz, I_yz, I_zz]`` for
    a revolute joint), carried down towards the base: ``M_ij = n_i . z`` (or ``f_i . z``) in
    frame i.
    """
    inertials = chain.canonical_inertials
    masses, moments, inertias = inertials.masses, inertials.first_moments, inertials.inertias
    n = len(joints)
    m_c: Column = 0.0
    hx: Column = 0.0
    hy: Column = 0.0
    hz: Column = 0.0
    Ixx: Column = 0.0
    Ixy: Column = 0.0
    Ixz: Column = 0.0
    Iyy: Column = 0.0
    Iyz: Column = 0.0
    Izz: Column = 0.0
    rows: list[list[Column]] = []  # M_jj, M_j(j-1), ..., built from the tip (reversed below)
    # the columns j >= i carried into the current frame i: (row j, f, n)
    columns: list[tuple[list[Column], Column, Column, Column, Column, Column, Column]] = []
    for i in range(n - 1, -1, -1):
        rotate, _, c, s, px, py, pz, pris = joints[i]
        bx, by, bz = moments[i]
        bxx, bxy, bxz, byy, byz, bzz = inertias[i]
        m_c = m_c + masses[i]
        hx, hy, hz = hx + bx, hy + by, hz + bz
        Ixx, Ixy, Ixz = Ixx + bxx, Ixy + bxy, Ixz + bxz
        Iyy, Iyz, Izz = Iyy + byy, Iyz + byz, Izz + bzz
        if pris:
            row = [m_c]
            columns.append((row, 0.0, 0.0, m_c, hy, -hx, 0.0))
        else:
            row = [Izz]
            columns.append((row, -hy, hx, 0.0, Ixz, Iyz, Izz))
        rows.append(row)
        if i == 0:
            break
        # carry the columns into the parent's frame (R = R' Rz, origin at p) and read
        # M_j(i-1) there; Rz is the identity (c = 1, s = 0) for a prismatic joint
        force = joints[i - 1][7]
        more = i > 1  # whether the columns go on to frame i - 2
        carried = []
        for row, fx, fy, fz, nx, ny, nz in columns:
            fx, fy, fz = rotate(c * fx - s * fy, s * fx + c * fy, fz)
            mx, my, mz = rotate(c * nx - s * ny, s * nx + c * ny, nz)
            nz = mz + px * fy - py * fx
            row.append(fz if force else nz)
            if more:
                carried.append((row, fx, fy, fz, mx + py * fz - pz * fy,
                                my + pz * fx - px * fz, nz))
        columns = carried
        # and the composite body: the rotation Rz, then R', then the parallel axis
        # I' = K + m (p.p E - p p^T) + 2 (p.g) E - p g^T - g p^T, h' = g + m p, where
        # g = R h and K = R' J R'^T with J = Rz I Rz^T (R' times the columns, then the rows)
        cc, ss, cs = c * c, s * s, c * s
        g0, g1, g2 = rotate(c * hx - s * hy, s * hx + c * hy, hz)
        Jxy = cs * (Ixx - Iyy) + (cc - ss) * Ixy
        Jxz = c * Ixz - s * Iyz
        Jyz = s * Ixz + c * Iyz
        a0, a1, a2 = rotate(cc * Ixx - 2.0 * cs * Ixy + ss * Iyy, Jxy, Jxz)
        b0, b1, b2 = rotate(Jxy, ss * Ixx + 2.0 * cs * Ixy + cc * Iyy, Jyz)
        d0, d1, d2 = rotate(Jxz, Jyz, Izz)
        hx, hy, hz = g0 + m_c * px, g1 + m_c * py, g2 + m_c * pz
        ex, ey = hx + g0, hy + g1
        Izz = rotate(a2, b2, d2)[2] + px * ex + py * ey
        if more:  # frame 0 needs I_zz only (the rest goes into a column never carried)
            Kxx, Kxy, Kxz = rotate(a0, b0, d0)
            _, Kyy, Kyz = rotate(a1, b1, d1)
            ez = hz + g2
            Ixx = Kxx + py * ey + pz * ez
            Iyy = Kyy + px * ex + pz * ez
            Ixy = Kxy - px * hy - g0 * py
            Ixz = Kxz - px * hz - g0 * pz
            Iyz = Kyz - py * hz - g1 * pz
    rows.reverse()
    for row in rows:
        row.reverse()
    return rows


def full_matrix(lower: Sequence[Sequence[Column]]) -> list[Column]:
    """The n^2 entries (row-major) of the symmetric matrix with the given lower rows."""
    n = len(lower)
    return [lower[i][j] if j <= i else lower[j][i] for i in range(n) for j in range(n)]


def _mass_pivot(ops: Ops, d: Column, s: Column) -> None:
    """The pivot test of :func:`cholesky_factor`: the mass matrix's message."""
    if ops.any(d <= 0.0):
        raise SingularityError(NOT_POSITIVE_DEFINITE)


def cholesky_factor(ops: Ops, M: Sequence[Sequence[Column]]) -> list[list[Column]]:
    """The Cholesky factor of ``M = L L^T`` from the lower rows of M: the rows of L.

    Row i of either holds entries 0..i: the one factorization
    :func:`robotik._columns.cholesky_factor`, which raises ``SingularityError``
    (:data:`NOT_POSITIVE_DEFINITE`) if a pivot is not positive (M not positive definite),
    for any item of a batch. Solve with :func:`cholesky_substitute`.
    """
    return factor_spd(ops, M, pivot=_mass_pivot)


def friction(ops: Ops, chain: Chain, qd: Sequence[Column],
             direction: Sequence[Column] | None = None) -> list[Column]:
    """Joint friction ``F_i = f_v,i qd_i + f_c,i d_i`` with ``d_i = sign(qd_i)``.

    :func:`~robotik.dynamics.simulate` passes the slip direction ``d`` it keeps fixed over a
    step (stick-slip); everything else uses ``sign(qd)`` (``sign(0) = 0``).
    """
    inertials = chain.canonical_inertials
    if direction is None:
        direction = [ops.sign(v) for v in qd]
    return [fv * v + fc * d for fv, fc, v, d in zip(  # noqa: B905 (hot: strict= costs a parse)
        inertials.viscous, inertials.coulomb, qd, direction)]


# ------------------------------------------------------------------ traced single-state kernels
class _DynamicsTracer(TracingOps):
    """:class:`TracingOps` for the dynamics formulas. Their one branch on values, the Cholesky
    pivot check ``any(d <= 0)`` right before ``sqrt(d)``, is emitted as ``sqrt_pd(d)``, which
    raises :class:`SingularityError` itself; ``sign`` (Coulomb friction) is a call."""

    def any(self, cond: object) -> bool:
        return False  # (the check is in sqrt_pd, which the next call emits)

    def sqrt(self, x: object) -> Traced:
        return self._call("sqrt_pd", x)

    def sign(self, x: object) -> Traced:
        return self._call("sign", x)


def _sqrt_pd(x: float) -> float:
    if x <= 0.0:
        raise SingularityError(NOT_POSITIVE_DEFINITE)
    return math.sqrt(x)


def traced_dynamics(name: str, chain: Chain, gravity: tuple[float, float, float],
                    inputs: Sequence[str], formula: Callable[..., Sequence[Column]],
                    variant: tuple[object, ...] = ()) -> GeneratedKernel:
    """A dynamics formula traced for one chain and gravity into straight-line code (the
    chain's constants folded in), kept on :attr:`Chain.kernels`; run it with
    :func:`run_traced`.

    ``formula(ops, *inputs)`` gets n entries per input name. The key of the kept kernel holds
    the name, ``variant`` (what else selects the formula), the gravity and the inertials and
    friction the trace folds in: chains that share the geometry share the kernels' store, so
    a derived robot (another payload or friction) gets its own kernel, never a stale one.
    """
    key = (name, variant, gravity, chain.canonical_inertials.key)

    def build() -> GeneratedKernel:
        return trace_kernel(name, inputs, chain.n_joints, formula,
                            ("sin", "cos", "sqrt_pd", "sign"), _DynamicsTracer)

    return chain.kernels.cached(key, build)


def _sqrt_pd_columns(x: Column) -> Column:
    if np.any(x <= 0.0):
        raise SingularityError(NOT_POSITIVE_DEFINITE)
    return np.sqrt(x)


def run_traced(kernel: GeneratedKernel, *inputs: Sequence[float]) -> tuple[float, ...]:
    """Run a kernel of :func:`traced_dynamics` on one state (lists of floats)."""
    return cast(tuple[float, ...], kernel(*inputs, math.sin, math.cos, _sqrt_pd, FLOAT.sign))


def run_traced_columns(kernel: GeneratedKernel, *inputs: Sequence[Column]) -> list[Column]:
    """Run a kernel of :func:`traced_dynamics` on numpy columns (a chunk of a batch)."""
    return list(kernel(*inputs, np.sin, np.cos, _sqrt_pd_columns, np.sign))
