"""Column kernels of the Stewart platform: leg lengths, Jacobian rows and the Newton-Raphson
forward kinematics, each written once for one pose (Python floats) and a batch (columns).

``geometry`` is the pair (base points, platform points) as tuples of six (x, y, z) float
triples; a pose enters as the nine entries of ``R`` (row-major) and the three of ``p``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import cast

import numpy as np
from numpy.typing import NDArray

from robotik._columns import ARRAY, FLOAT, Column, Ops
from robotik.rotations import matrix_from_rotation_vector

__all__ = [
    "Geometry",
    "StewartForwardResult",
    "distinct_poses",
    "forward_kernel",
    "jacobian_kernel",
    "leg_kernel",
    "lengths_kernel",
    "residual_kernel",
    "unit_quaternions",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
Triple = tuple[float, float, float]
Geometry = tuple[tuple[Triple, ...], tuple[Triple, ...]]
Vector = tuple[Column, Column, Column]

#: Largest rotation step of Newton's trust region (rad).
MAX_TURN = 0.5


@dataclass(frozen=True)
class StewartForwardResult:
    """Outcome of :meth:`StewartPlatform.forward_kinematics`.

    Attributes
    ----------
    T : ndarray, shape (..., 4, 4)
        The pose ``T_base_platform`` reached (the last iterate where not converged).
    success : bool or ndarray of bool, shape (...)
        Whether the leg lengths of ``T`` (its inverse kinematics) reproduce the given
        lengths within the tolerance.
    iterations : int or ndarray of int, shape (...)
        Newton steps taken.
    residual : float or ndarray, shape (...)
        Largest leg-length error :math:`\\max_i |\\,|d_i| - l_i|` (m) at ``T``.
    message : str
        A one-line summary.
    """

    T: FloatArray
    success: bool | BoolArray
    iterations: int | NDArray[np.int64]
    residual: float | FloatArray
    message: str


# ------------------------------------------------------------------------ kernels
def leg_kernel(ops: Ops, geometry: Geometry, R: Sequence[Column], p: Sequence[Column]
               ) -> tuple[list[Vector], list[Vector], list[Column]]:
    """``r_i = R a_i``, the leg vectors ``d_i = p + r_i - b_i`` and their lengths."""
    base, platform = geometry
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = R
    px, py, pz = p
    rs: list[Vector] = []
    ds: list[Vector] = []
    ns: list[Column] = []
    for (ax, ay, az), (bx, by, bz) in zip(platform, base, strict=True):
        rx = r00 * ax + r01 * ay + r02 * az
        ry = r10 * ax + r11 * ay + r12 * az
        rz = r20 * ax + r21 * ay + r22 * az
        dx, dy, dz = rx + px - bx, ry + py - by, rz + pz - bz
        rs.append((rx, ry, rz))
        ds.append((dx, dy, dz))
        ns.append(ops.sqrt(dx * dx + dy * dy + dz * dz))
    return rs, ds, ns


def _rows(ops: Ops, r: Sequence[Vector], d: Sequence[Vector], n: Sequence[Column]
          ) -> list[Column]:
    """The Jacobian rows ``[u_i, r_i x u_i]`` (36 entries, row-major), ``u_i = d_i / |d_i|``
    (``u = 0`` for a leg of length 0)."""
    out: list[Column] = []
    for (rx, ry, rz), (dx, dy, dz), ni in zip(r, d, n, strict=True):
        safe = ops.where(ni > 0.0, ni, 1.0)
        ux, uy, uz = dx / safe, dy / safe, dz / safe
        out += [ux, uy, uz, ry * uz - rz * uy, rz * ux - rx * uz, rx * uy - ry * ux]
    return out


def jacobian_kernel(ops: Ops, geometry: Geometry, T: Sequence[Column]) -> list[Column]:
    """:meth:`StewartPlatform.jacobian` of the 16 entries of ``T``: 36 entries and the
    shortest leg length."""
    r, d, n = leg_kernel(ops, geometry, _rotation(T), _translation(T))
    shortest = ops.minimum(ops.minimum(ops.minimum(n[0], n[1]), ops.minimum(n[2], n[3])),
                           ops.minimum(n[4], n[5]))
    return [*_rows(ops, r, d, n), shortest]


def _rotation(T: Sequence[Column]) -> list[Column]:
    """The nine entries of R among the 16 of T (row-major)."""
    return [T[0], T[1], T[2], T[4], T[5], T[6], T[8], T[9], T[10]]


def _translation(T: Sequence[Column]) -> list[Column]:
    """The three entries of p among the 16 of T."""
    return [T[3], T[7], T[11]]


def lengths_kernel(ops: Ops, geometry: Geometry, T: Sequence[Column]) -> list[Column]:
    """:meth:`StewartPlatform.inverse_kinematics`: the six leg lengths of the pose ``T``
    (16 entries, row-major)."""
    return leg_kernel(ops, geometry, _rotation(T), _translation(T))[2]


def _largest(ops: Ops, f: Sequence[Column]) -> Column:
    """``max_i |f_i|``, NaN if any is NaN."""
    out = ops.abs(f[0])
    for fi in f[1:]:
        out = ops.maximum(out, ops.abs(fi))
    return out


Solver = Callable[[list[Column], list[Column]], list[Column]]


def _solver(ops: Ops) -> Solver:
    """The Newton step ``J delta = rhs`` for the 36 row-major entries of ``J``: LAPACK's LU
    solve for one item, numpy's batched solve for columns; a singular ``J`` gets the
    least-squares step (pseudo-inverse)."""
    if ops is FLOAT:
        # dgesv directly: np.linalg.solve's overhead is several times the work for one
        # small system. Imported here, so that importing robotik.parallel does not load
        # scipy.linalg (a few hundred ms).
        from scipy.linalg.lapack import dgesv

        def solve_one(J: list[Column], rhs: list[Column]) -> list[Column]:
            A = [J[0:6], J[6:12], J[12:18], J[18:24], J[24:30], J[30:36]]
            _, _, x, info = dgesv(A, rhs)
            if info != 0:
                x = np.linalg.pinv(np.array(A, dtype=np.float64)) @ np.array(rhs)
            step: list[Column] = x.tolist()
            return step

        return solve_one
    return _solve_columns


def _solve_columns(J: list[Column], rhs: list[Column]) -> list[Column]:
    A = np.stack(J, axis=-1).reshape(-1, 6, 6)
    b = np.stack(rhs, axis=-1)[..., None]
    try:
        x = np.linalg.solve(A, b)[..., 0]
    except np.linalg.LinAlgError:
        x = (np.linalg.pinv(A) @ b)[..., 0]
    return list(np.ascontiguousarray(x.T))


def _turn(ops: Ops, w: Sequence[Column], R: Sequence[Column]) -> list[Column]:
    """``exp([w]x) R`` (nine entries, row-major)."""
    if ops is FLOAT:
        e = matrix_from_rotation_vector(cast(list[float], w)).ravel().tolist()
    else:
        E = matrix_from_rotation_vector(np.stack(w, axis=-1))
        e = list(np.ascontiguousarray(E.reshape(-1, 9).T))
    e0, e1, e2, e3, e4, e5, e6, e7, e8 = e
    r0, r1, r2, r3, r4, r5, r6, r7, r8 = R
    return [e0 * r0 + e1 * r3 + e2 * r6, e0 * r1 + e1 * r4 + e2 * r7,
            e0 * r2 + e1 * r5 + e2 * r8, e3 * r0 + e4 * r3 + e5 * r6,
            e3 * r1 + e4 * r4 + e5 * r7, e3 * r2 + e4 * r5 + e5 * r8,
            e6 * r0 + e7 * r3 + e8 * r6, e6 * r1 + e7 * r4 + e8 * r7,
            e6 * r2 + e7 * r5 + e8 * r8]


def forward_kernel(ops: Ops, geometry: Geometry, L: Sequence[Column], T: Sequence[Column],
                   tol: float, n_iter: int, reach: float) -> list[Column]:
    """Newton-Raphson on the legs ``|p + R a_i - b_i| = L_i`` from the pose ``T`` (16
    entries): ``R`` (9) and ``p`` (3) of the last iterate, the number of steps, and the
    final check, the largest leg-length error of that pose (its inverse kinematics).

    The rotation is updated multiplicatively, ``R <- exp([dphi]x) R``. Steps are shortened
    to at most ``max(reach, max_i L_i) / 2`` in position and :data:`MAX_TURN` in rotation
    (a trust region that matters only far from a solution). An item stops when its
    residual is at most ``tol * max(1, max_i L_i)``. On columns, converged items get a
    zero step, and the working set is compacted once fewer than half of its items are
    still active, so a typical batch runs without fancy indexing.
    """
    longest = L[0]
    for li in L[1:]:
        longest = ops.maximum(longest, li)
    thresh = tol * ops.maximum(longest, 1.0)
    max_step = 0.5 * ops.maximum(longest, reach)
    R, p = _rotation(T), _translation(T)
    steps: Column = 0.0 * longest
    r, d, n = leg_kernel(ops, geometry, R, p)
    res = _largest(ops, [ni - li for ni, li in zip(n, L, strict=True)])
    work: _WorkingSet | None = None
    solve = _solver(ops)
    for _ in range(n_iter):
        active = (res > thresh) & (res < math.inf)
        if not ops.any(active):
            break
        if ops is ARRAY and np.count_nonzero(active) < 0.5 * np.size(active):
            work = _WorkingSet.start(np.size(active)) if work is None else work
            R, p, L, (thresh, max_step, steps) = work.compact(
                np.asarray(active), R, p, L, [thresh, max_step, steps])
            r, d, n = leg_kernel(ops, geometry, R, p)
            active = True
        f = [ni - li for ni, li in zip(n, L, strict=True)]
        dx, dy, dz, wx, wy, wz = solve(_rows(ops, r, d, n),
                                       [ops.where(active, -fi, 0.0) for fi in f])
        size = ops.maximum(ops.sqrt(dx * dx + dy * dy + dz * dz) / max_step,
                           ops.sqrt(wx * wx + wy * wy + wz * wz) / MAX_TURN)
        shrink = 1.0 / ops.maximum(size, 1.0)
        p = [p[0] + dx * shrink, p[1] + dy * shrink, p[2] + dz * shrink]
        R = _turn(ops, (wx * shrink, wy * shrink, wz * shrink), R)
        steps = steps + ops.where(active, 1.0, 0.0)
        r, d, n = leg_kernel(ops, geometry, R, p)
        res = _largest(ops, [ni - li for ni, li in zip(n, L, strict=True)])
    if work is not None:
        R, p, L, steps = work.finish(R, p, L, steps)
    return [*R, *p, steps, residual_kernel(ops, geometry, L, R, p)]


@dataclass
class _WorkingSet:
    """The items of a chunk that Newton still iterates (column mode only): ``index`` says
    where they are in the chunk, ``final`` holds R, p, L and the steps of the others."""

    index: NDArray[np.intp]
    final: FloatArray

    @classmethod
    def start(cls, size: int) -> _WorkingSet:
        return cls(np.arange(size), np.empty((19, size)))

    def compact(self, active: BoolArray, R: list[Column], p: list[Column],
                L: Sequence[Column], extra: list[Column]
                ) -> tuple[list[Column], list[Column], list[Column], list[Column]]:
        """Store the converged items and keep the active ones (rows 0-18 of the state are
        R, p, L, steps; ``extra`` = thresh, max_step, steps)."""
        state = np.array([*R, *p, *L, *extra])
        self.final[:, self.index[~active]] = state[[*range(18), 20]][:, ~active]
        self.index = self.index[active]
        rows: list[Column] = list(state[:, active])
        return rows[0:9], rows[9:12], rows[12:18], rows[18:21]

    def finish(self, R: list[Column], p: list[Column], L: Sequence[Column], steps: Column
               ) -> tuple[list[Column], list[Column], list[Column], Column]:
        """The whole chunk again: the working set's items written into ``final``."""
        self.final[:, self.index] = np.array([*R, *p, *L, steps])
        rows: list[Column] = list(self.final)
        return rows[0:9], rows[9:12], rows[12:18], rows[18]


def residual_kernel(ops: Ops, geometry: Geometry, L: Sequence[Column], R: Sequence[Column],
                    p: Sequence[Column]) -> Column:
    """The final check: ``max_i | |d_i| - L_i |``, the leg lengths of the pose (R, p) (its
    inverse kinematics) against the given ones."""
    _, _, n = leg_kernel(ops, geometry, R, p)
    return _largest(ops, [ni - li for ni, li in zip(n, L, strict=True)])


# ------------------------------------------------------------------ helpers
def unit_quaternions(gen: np.random.Generator, n: int) -> FloatArray:
    """``n`` uniformly random unit quaternions (normalised Gaussian 4-vectors)."""
    q = gen.normal(size=(n, 4))
    out: FloatArray = q / np.linalg.norm(q, axis=1, keepdims=True)
    return out


def distinct_poses(poses: FloatArray, atol: float = 1e-6) -> FloatArray:
    """Merge poses equal within ``atol`` (position and rotation entries); sort by height."""
    kept: list[FloatArray] = []
    for T in poses[np.argsort(-poses[:, 2, 3], kind="stable")]:
        if not any(np.max(np.abs(T - K)) <= atol for K in kept):
            kept.append(T)
    return np.array(kept).reshape(-1, 4, 4)
