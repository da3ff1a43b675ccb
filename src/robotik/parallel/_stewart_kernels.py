"""Column kernels of the Stewart platform: leg lengths, Jacobian rows and the Newton-Raphson
forward kinematics, each written once for one pose (Python floats) and a batch (columns).

A pose enters as the nine entries of ``R`` (row-major) and the three of ``p``. The legs
come in *groups* (:meth:`Geometry.groups`): on Python floats six groups of one leg each,
on numpy columns one group holding all six legs along a leading axis. The per-leg
arithmetic is then written once: a pose column of shape (m,) times a leg coordinate of
shape (6, 1) gives all legs of all m items, shape (6, m), in one operation, where six
separate columns per quantity would spend most of the time in numpy's per-call overhead
(small batches) and (m, 1) columns would make numpy's inner loops six items short.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import cast

import numpy as np
from numpy.typing import NDArray

from robotik._columns import FLOAT, Column, Ops
from robotik.rotations._rotation_vector import rotation_vector_kernel

__all__ = [
    "Geometry",
    "StewartForwardResult",
    "distinct_poses",
    "forward_kernel",
    "jacobian_kernel",
    "lengths_kernel",
    "unit_quaternions",
]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
Vector = tuple[Column, Column, Column]
#: One leg group: ``((a_x, a_y, a_z), (b_x, b_y, b_z))``, floats or arrays of shape (6, 1).
Group = tuple[Vector, Vector]
#: What a leg group gives for a pose: ``r = R a``, ``d = p + r - b`` and ``|d|``.
Legs = tuple[Vector, Vector, Column]

#: Largest rotation step of Newton's trust region (rad).
MAX_TURN = 0.5


@dataclass(frozen=True)
class Geometry:
    """The platform's attachment points as the kernels use them (see the module doc)."""

    single: tuple[Group, ...]  # six groups of one leg, float coordinates
    batch: tuple[Group, ...]  # one group of six legs, arrays of shape (6, 1)

    @classmethod
    def of(cls, base: FloatArray, platform: FloatArray) -> Geometry:
        """From the base and platform points, shape (6, 3) each."""
        single = tuple(((float(a[0]), float(a[1]), float(a[2])),
                        (float(b[0]), float(b[1]), float(b[2])))
                       for a, b in zip(platform, base, strict=True))
        a, b = platform.T[:, :, None].copy(), base.T[:, :, None].copy()
        return cls(single, (((a[0], a[1], a[2]), (b[0], b[1], b[2])),))

    def groups(self, ops: Ops) -> tuple[Group, ...]:
        return self.single if ops is FLOAT else self.batch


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


# ------------------------------------------------------------------- groups
def _per_leg(ops: Ops, values: Sequence[Column]) -> list[Column]:
    """One entry per leg from one value per leg group: the six floats, or the six rows of
    the one group's (6, m) array."""
    if ops is FLOAT:
        return list(values)
    return list(cast(FloatArray, values[0]))


def _largest(ops: Ops, values: Sequence[Column]) -> Column:
    """``max_i |v_i|`` over the legs, NaN if any is NaN."""
    if ops is FLOAT:
        v = cast(Sequence[float], values)
        return math.nan if any(x != x for x in v) else max(map(abs, v))
    out: FloatArray = np.max(np.abs(cast(FloatArray, values[0])), axis=0)
    return out


# ------------------------------------------------------------------------ kernels
def legs(ops: Ops, geometry: Geometry, R: Sequence[Column], p: Sequence[Column]
         ) -> list[Legs]:
    """``r_i = R a_i``, the leg vectors ``d_i = p + r_i - b_i`` and their lengths, per leg
    group."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = R
    px, py, pz = p
    out: list[Legs] = []
    for (ax, ay, az), (bx, by, bz) in geometry.groups(ops):
        rx = r00 * ax + r01 * ay + r02 * az
        ry = r10 * ax + r11 * ay + r12 * az
        rz = r20 * ax + r21 * ay + r22 * az
        dx, dy, dz = rx + px - bx, ry + py - by, rz + pz - bz
        out.append(((rx, ry, rz), (dx, dy, dz), ops.sqrt(dx * dx + dy * dy + dz * dz)))
    return out


def _rows(ops: Ops, groups: Sequence[Legs]) -> list[list[Column]]:
    """The Jacobian rows ``[u_i, r_i x u_i]`` per leg group, ``u_i = d_i / |d_i|`` (``u =
    0`` for a leg of length 0)."""
    out = []
    for (rx, ry, rz), (dx, dy, dz), n in groups:
        safe = n + (n <= 0.0)  # n >= 0: 1 where a leg has length 0
        ux, uy, uz = dx / safe, dy / safe, dz / safe
        out.append([ux, uy, uz, ry * uz - rz * uy, rz * ux - rx * uz, rx * uy - ry * ux])
    return out


def _pose(ops: Ops, T: Sequence[Column]) -> tuple[list[Column], list[Column]]:
    """R (9) and p (3) of the 16 row-major entries of T."""
    return [T[0], T[1], T[2], T[4], T[5], T[6], T[8], T[9], T[10]], [T[3], T[7], T[11]]


def lengths_kernel(ops: Ops, geometry: Geometry, T: Sequence[Column]) -> list[Column]:
    """:meth:`StewartPlatform.inverse_kinematics`: the six leg lengths of the pose ``T``
    (16 entries, row-major)."""
    return _per_leg(ops, [n for _, _, n in legs(ops, geometry, *_pose(ops, T))])


def jacobian_kernel(ops: Ops, geometry: Geometry, T: Sequence[Column]) -> list[Column]:
    """:meth:`StewartPlatform.jacobian` of the 16 entries of ``T``: its 36 entries
    (row-major) and the shortest leg length."""
    groups = legs(ops, geometry, *_pose(ops, T))
    lengths = _per_leg(ops, [n for _, _, n in groups])
    shortest = lengths[0]
    for n in lengths[1:]:
        shortest = ops.minimum(shortest, n)
    rows = _rows(ops, groups)
    if ops is FLOAT:
        return [*(e for row in rows for e in row), shortest]
    cols = [cast(FloatArray, e) for e in rows[0]]  # (6, m): entry j of every leg's row
    return [*(c[i] for i in range(6) for c in cols), shortest]


Solver = Callable[[list[list[Column]], list[Column]], list[Column]]


def _solver(ops: Ops) -> Solver:
    """The Newton step ``J delta = rhs`` from the rows of :func:`_rows` and the right-hand
    side per leg group: LAPACK's LU solve for one item, numpy's batched solve for columns;
    a singular ``J`` gets the least-squares step (pseudo-inverse)."""
    if ops is FLOAT:
        # dgesv directly: np.linalg.solve's overhead is several times the work for one
        # small system. Imported here, so that importing robotik.parallel does not load
        # scipy.linalg (a few hundred ms).
        from scipy.linalg.lapack import dgesv

        def solve_one(rows: list[list[Column]], rhs: list[Column]) -> list[Column]:
            _, _, x, info = dgesv(rows, rhs)
            if info != 0:
                x = np.linalg.pinv(np.array(rows, dtype=np.float64)) @ np.array(rhs)
            step: list[Column] = x.tolist()
            return step

        return solve_one
    return _solve_columns


def _solve_columns(rows: list[list[Column]], rhs: list[Column]) -> list[Column]:
    A = np.stack(rows[0], axis=-1).transpose(1, 0, 2)  # (m, 6 legs, 6 entries)
    b = cast(FloatArray, rhs[0]).T[..., None]  # (m, 6, 1)
    try:
        x = np.linalg.solve(A, b)
    except np.linalg.LinAlgError:
        x = np.linalg.pinv(A) @ b
    return list(np.ascontiguousarray(x[..., 0].T))  # six columns (m,)


def _turn(ops: Ops, w: Sequence[Column], R: Sequence[Column]) -> list[Column]:
    """``exp([w]x) R`` (nine entries, row-major), ``exp`` by the kernel of
    :func:`robotik.rotations.matrix_from_rotation_vector`."""
    e0, e1, e2, e3, e4, e5, e6, e7, e8 = rotation_vector_kernel(ops, *w)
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
    residual of that pose, the largest error of its leg lengths (its inverse kinematics,
    by the same leg kernel as :meth:`StewartPlatform.inverse_kinematics`).

    The rotation is updated multiplicatively, ``R <- exp([dphi]x) R``. Steps are shortened
    to at most ``max(reach, max_i L_i) / 2`` in position and :data:`MAX_TURN` in rotation
    (a trust region that matters only far from a solution). An item stops when its
    residual is at most ``tol * max(1, max_i L_i)``; every update of the pose is followed
    by the leg lengths of the new pose, so the residual returned is always that of the
    pose returned (the final check). On columns, converged items get a zero step, and the
    working set is compacted once fewer than half of its items are still active, so a
    typical batch runs without fancy indexing.
    """
    lengths: list[Column] = list(L) if ops is FLOAT else [np.stack(L)]  # per leg group
    longest = _largest(ops, lengths)  # the lengths are > 0
    thresh = tol * ops.maximum(longest, 1.0)
    max_step = 0.5 * ops.maximum(longest, reach)
    R, p = _pose(ops, T)
    steps: Column = 0.0 * longest
    groups = legs(ops, geometry, R, p)
    res = _largest(ops, [n - li for (_, _, n), li in zip(groups, lengths, strict=True)])
    work: _WorkingSet | None = None
    solve = _solver(ops)
    for _ in range(n_iter):
        active = (res > thresh) & (res < math.inf)
        if not ops.any(active):
            break
        if ops is FLOAT:  # one item, active here
            rhs = [li - n for (_, _, n), li in zip(groups, lengths, strict=True)]
            steps = steps + 1.0
        else:
            if np.count_nonzero(active) < 0.5 * np.size(active):
                work = _WorkingSet.start(np.size(active)) if work is None else work
                R, p, lengths, (thresh, max_step, steps) = work.compact(
                    np.asarray(active), R, p, [steps, res], lengths, [thresh, max_step])
                groups = legs(ops, geometry, R, p)
                active = True
            # converged items get a zero step
            rhs = [ops.where(active, li - n, 0.0) for (_, _, n), li in zip(groups, lengths,
                                                                          strict=True)]
            steps = steps + ops.where(active, 1.0, 0.0)
        dx, dy, dz, wx, wy, wz = solve(_rows(ops, groups), rhs)
        size = ops.maximum(ops.sqrt(dx * dx + dy * dy + dz * dz) / max_step,
                           ops.sqrt(wx * wx + wy * wy + wz * wz) / MAX_TURN)
        shrink = 1.0 / ops.maximum(size, 1.0)
        p = [p[0] + dx * shrink, p[1] + dy * shrink, p[2] + dz * shrink]
        R = _turn(ops, (wx * shrink, wy * shrink, wz * shrink), R)
        groups = legs(ops, geometry, R, p)
        res = _largest(ops, [n - li for (_, _, n), li in zip(groups, lengths, strict=True)])
    if work is not None:
        return work.finish([*R, *p, steps, res])
    return [*R, *p, steps, res]


@dataclass
class _WorkingSet:
    """The items of a chunk that Newton still iterates (column mode only): ``index`` says
    where they are in the chunk, ``final`` holds the results of the others: R, p, steps
    and residual (rows 9 + 3 + 1 + 1, one column per item)."""

    index: NDArray[np.intp]
    final: FloatArray

    @classmethod
    def start(cls, size: int) -> _WorkingSet:
        return cls(np.arange(size), np.empty((14, size)))

    def compact(self, active: BoolArray, R: list[Column], p: list[Column],
                results: list[Column], lengths: list[Column], extra: list[Column]
                ) -> tuple[list[Column], list[Column], list[Column], list[Column]]:
        """Store the results (R, p, ``results`` = steps, residual) of the converged items
        and keep the active ones: R, p, the lengths and ``extra`` = thresh, max_step
        (returned with the steps appended)."""
        state = np.concatenate([np.array([*R, *p, *results]), cast(FloatArray, lengths[0]),
                                np.array(extra)])  # rows 0-13 results, 14-19 L, 20-21
        self.final[:, self.index[~active]] = state[:14, ~active]
        self.index = self.index[active]
        kept = state[:, active]
        rows: list[Column] = list(kept)
        return rows[0:9], rows[9:12], [kept[14:20]], [rows[20], rows[21], rows[12]]

    def finish(self, results: list[Column]) -> list[Column]:
        """The results of the whole chunk: the working set's written into ``final``."""
        self.final[:, self.index] = np.array(results)
        out: list[Column] = list(self.final)
        return out


# ------------------------------------------------------------------ helpers
def unit_quaternions(gen: np.random.Generator, n: int) -> FloatArray:
    """``n`` uniformly random unit quaternions (normalised Gaussian 4-vectors)."""
    q = gen.normal(size=(n, 4))
    out: FloatArray = q / np.linalg.norm(q, axis=1, keepdims=True)
    return out


def distinct_poses(poses: FloatArray, atol: float = 1e-6, length: float = 1.0
                   ) -> FloatArray:
    """Merge poses equal within ``atol`` in the rotation entries and ``atol * length`` in
    the position; sort by height."""
    kept: list[FloatArray] = []
    scale = np.ones((4, 4))
    scale[:3, 3] = 1.0 / length  # positions in units of ``length``
    for T in poses[np.argsort(-poses[:, 2, 3], kind="stable")]:
        if not any(np.max(np.abs(T - K) * scale) <= atol for K in kept):
            kept.append(T)
    return np.array(kept).reshape(-1, 4, 4)
