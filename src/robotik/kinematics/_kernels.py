"""Generated straight-line kernels of one chain: forward kinematics, frames, Jacobians.

For a chain, forward kinematics and the Jacobian are a fixed sequence of products of
constant matrices (the canonical placements ``P'_i`` of :mod:`robotik.kinematics._canonical`)
with rotations about (or translations along) z by the joint values. This module writes that
sequence out once per chain with :class:`robotik._columns.Emitter`, folding the constants:
zero entries drop out and unit entries cost no product (DH and URDF placements are mostly
zeros and ones). Each generated function ``kernel(q, sin, cos)`` uses only ``+ - *`` and the
``sin``/``cos`` it is given, so the same code runs on Python floats (one configuration, with
:func:`math.sin`) and on numpy columns (a batch, with :func:`numpy.sin`, driven chunk by
chunk by :func:`robotik._columns.run_batch`).

The kernels are per-chain compiled data: :attr:`Chain.kernels <robotik.kinematics.Chain>`
holds a :class:`ChainKernels` that generates each one on first use and keeps it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, cast

import numpy as np
from numpy.typing import NDArray

from robotik._columns import (
    TRACED_OPS,
    Column,
    Emitter,
    Entry,
    GeneratedKernel,
    Ops,
    Traced,
    TracingOps,
    clean,
    compile_kernel,
    format_entry,
)

if TYPE_CHECKING:
    from ._chain import Chain, ChainLike

__all__ = ["TRACED_OPS", "ChainKernels", "Kernel", "Traced", "TracingOps", "damped_solve_kernel",
           "kernel_source"]

FloatArray = NDArray[np.float64]
Function = Callable[[Column], Column]
#: ``kernel(q, sin, cos)``: q is a sequence of n joint entries (floats or columns).
Kernel = Callable[[Sequence[Column], Function, Function], tuple[Column, ...]]

_ARGS = ("q", "sin", "cos")
_BOTTOM: tuple[Entry, ...] = (0.0, 0.0, 0.0, 1.0)


def _constant(T: FloatArray) -> list[Entry]:
    """The 12 entries of the 3x4 block of a constant transform, folded."""
    return [clean(float(T[i, j])) for i in range(3) for j in range(4)]


def _times_constant(em: Emitter, T: list[Entry], P: FloatArray) -> list[Entry]:
    """``T @ P`` for 12 row-major 3x4 entries ``T`` and a constant 4x4 ``P``."""
    out: list[Entry] = []
    for i in range(3):
        row = T[4 * i: 4 * i + 4]
        for j in range(4):
            terms: list[tuple[float, Entry, Entry]] = [
                (1.0, row[k], clean(float(P[k, j]))) for k in range(3)]
            if j == 3:
                terms.append((1.0, row[3], 1.0))
            out.append(em.combine(terms))
    return out


def _joint_motion(em: Emitter, T: list[Entry], i: int, offset: float,
                  prismatic: bool) -> list[Entry]:
    """``T @ Tz(x)`` or ``T @ Rz(x)`` with ``x = q[i] + offset``."""
    T = list(T)
    off = clean(offset)
    x = em.new(f"q[{i}] + {off!r}") if off else em.new(f"q[{i}]")
    if prismatic:
        for r in range(3):
            T[4 * r + 3] = em.combine([(1.0, T[4 * r + 2], x), (1.0, T[4 * r + 3], 1.0)])
        return T
    c, s = em.new(f"cos({x})"), em.new(f"sin({x})")
    for r in range(3):
        a, b = T[4 * r], T[4 * r + 1]
        T[4 * r] = em.combine([(1.0, a, c), (1.0, b, s)])
        T[4 * r + 1] = em.combine([(1.0, b, c), (-1.0, a, s)])
    return T


class _Walk:
    """The canonical frames of a chain as generated entries (shared by every kernel).

    ``before[i]`` is the canonical frame of joint i before its motion (its z column is the
    joint axis, its origin a point of it), ``after[i]`` after the motion; ``tcp`` the TCP.
    """

    def __init__(self, chain: Chain, upto: int) -> None:
        em = self.em = Emitter()
        can = chain.canonical
        T = _constant(chain.base)
        self.base = T
        self.before: list[list[Entry]] = []
        self.after: list[list[Entry]] = []
        for i in range(upto):
            B = _times_constant(em, T, can.placements[i])
            T = _joint_motion(em, B, i, float(chain.offsets[i]), bool(chain.prismatic[i]))
            self.before.append(B)
            self.after.append(T)
        self.chain = chain
        self.upto = upto
        self._tcp: list[Entry] | None = None

    @property
    def tcp(self) -> list[Entry]:
        if self._tcp is None:
            last = self.after[-1] if self.after else self.base
            self._tcp = _times_constant(self.em, last, self.chain.canonical.tail)
        return self._tcp

    def frame(self, i: int) -> list[Entry]:
        """Joint frame i (1..n) in its own (not canonical) orientation: ``after @ A_i^T``."""
        A = self.chain.canonical.align[i - 1]
        if np.array_equal(A, np.eye(3)):
            return self.after[i - 1]
        back = np.eye(4)
        back[:3, :3] = A.T
        return _times_constant(self.em, self.after[i - 1], back)

    def target(self, link: int | None) -> list[Entry]:
        """The 3x4 entries of the TCP (``None``) or of joint frame ``link`` (0 = base)."""
        if link is None:
            return self.tcp
        return self.base if link == 0 else self.frame(link)


def _cross(em: Emitter, a: Sequence[Entry], b: Sequence[Entry]) -> list[Entry]:
    return [em.combine([(1.0, a[1], b[2]), (-1.0, a[2], b[1])]),
            em.combine([(1.0, a[2], b[0]), (-1.0, a[0], b[2])]),
            em.combine([(1.0, a[0], b[1]), (-1.0, a[1], b[0])])]


def _axis_origin(F: list[Entry]) -> tuple[list[Entry], list[Entry]]:
    """The z column and the origin of 3x4 entries."""
    return [F[2], F[6], F[10]], [F[3], F[7], F[11]]


def _jacobian_rows(walk: _Walk, link: int | None, frame: str) -> list[Entry]:
    """The 6 x k Jacobian entries (row-major) of the target, world- or target-aligned, for
    the k joints that move it (the others' columns are zero)."""
    em, chain = walk.em, walk.chain
    target = walk.target(link)
    p = [target[3], target[7], target[11]]
    columns: list[list[Entry]] = []
    for i in range(walk.upto):
        z, o = _axis_origin(walk.before[i])
        if chain.prismatic[i]:
            columns.append([*z, 0.0, 0.0, 0.0])
        else:
            lever = [em.combine([(1.0, p[k], 1.0), (-1.0, o[k], 1.0)]) for k in range(3)]
            columns.append([*_cross(em, z, lever), *z])
    if frame == "tool":  # R^T applied to both halves
        R = [target[4 * r + c] for r in range(3) for c in range(3)]
        columns = [[em.combine([(1.0, R[3 * m + k], col[h + m]) for m in range(3)])
                    for h in (0, 3) for k in range(3)] for col in columns]
    return [columns[j][r] for r in range(6) for j in range(walk.upto)]


def damped_solve_kernel(m: int, n: int, corrected: bool = False) -> GeneratedKernel:
    """``solve(J, e, lam)`` -> the n entries of ``dq = (J^T J + lam I)^-1 J^T e`` and the
    decrease of ``|e|^2`` the linear model predicts for the step, ``dq^T (J^T e + lam dq)``.

    ``J`` holds the m x n entries row-major, ``e`` m entries, ``lam > 0`` the damping. With
    ``corrected`` (m = 6) the kernel is ``solve(J, M, e, lam)`` and uses the Jacobian whose
    rows 3..5 are ``M @ J[3:6]`` (M: 9 entries, row-major 3x3). The normal equations are
    solved by an unrolled LDL^T (Cholesky without square roots, stable for the symmetric
    positive definite ``J^T J + lam I``): straight-line code for one target on floats (no
    numpy call). A batch stacks the same equations for LAPACK instead
    (``robotik.kinematics._numeric_ik._solve_stacked``): on columns the kernel would cost
    one numpy call per operation.
    """
    em = Emitter()
    J: list[Entry] = [em.new(f"J[{k}]") for k in range(m * n)]
    args: tuple[str, ...] = ("J", "e", "lam")
    if corrected:
        M = [em.new(f"M[{k}]") for k in range(9)]
        J[3 * n:] = [em.combine([(1.0, M[3 * i + k], J[(3 + k) * n + j]) for k in range(3)])
                     for i in range(3) for j in range(n)]
        args = ("J", "M", "e", "lam")
    e = [em.new(f"e[{r}]") for r in range(m)]
    A = [[em.combine([(1.0, J[r * n + i], J[r * n + j]) for r in range(m)]
                     + ([(1.0, "lam", 1.0)] if i == j else []))
          for j in range(i + 1)] for i in range(n)]  # lower triangle A[i][j], j <= i
    g = [em.combine([(1.0, J[r * n + i], e[r]) for r in range(m)]) for i in range(n)]
    L: list[list[Entry]] = [[0.0] * n for _ in range(n)]
    LD: list[list[Entry]] = [[0.0] * n for _ in range(n)]  # L[i][k] * D[k]
    inv_d: list[Entry] = []
    for j in range(n):
        d = em.combine([(1.0, A[j][j], 1.0)] + [(-1.0, L[j][k], LD[j][k]) for k in range(j)])
        inv_d.append(em.new(f"1.0 / {format_entry(d)}"))
        for i in range(j + 1, n):
            LD[i][j] = em.combine([(1.0, A[i][j], 1.0)]
                                  + [(-1.0, L[i][k], LD[j][k]) for k in range(j)])
            L[i][j] = em.combine([(1.0, LD[i][j], inv_d[j])])
    y: list[Entry] = []
    for i in range(n):  # L y = g
        y.append(em.combine([(1.0, g[i], 1.0)] + [(-1.0, L[i][k], y[k]) for k in range(i)]))
    x: list[Entry] = [0.0] * n
    for i in reversed(range(n)):  # D L^T x = y
        x[i] = em.combine([(1.0, y[i], inv_d[i])]
                          + [(-1.0, L[k][i], x[k]) for k in range(i + 1, n)])
    # the decrease of |e|^2 the linear model predicts: x^T (g + lam x)
    predicted = em.combine([(1.0, x[i], em.combine([(1.0, g[i], 1.0), (1.0, "lam", x[i])]))
                            for i in range(n)])
    return compile_kernel(f"damped_solve_{m}x{n}", args, em.lines, [*x, predicted])


class ChainKernels:
    """The generated kernels of one chain, each built on first use and kept.

    A chain made by :meth:`Chain.replace` with the same geometry shares this object, so
    copies that differ only in inertials, friction or limits reuse the code.

    Every kernel is called as ``kernel(q, sin, cos)`` with ``q`` the n joint values (floats,
    with :func:`math.sin`/:func:`math.cos`, or columns, with the numpy functions).
    """

    def __init__(self, chain: Chain) -> None:
        self._chain = chain
        self._built: dict[tuple[object, ...], GeneratedKernel] = {}

    def _get(self, key: tuple[object, ...], build: Callable[[], GeneratedKernel]) -> Kernel:
        return cast(Kernel, self.cached(key, build))

    def cached(self, key: tuple[object, ...], build: Callable[[], GeneratedKernel]
               ) -> GeneratedKernel:
        """A kernel another module generates for this chain (e.g. the traced forward
        dynamics), built by ``build()`` on first use of ``key`` and kept. The key must hold
        everything beyond the geometry that the kernel folds in (inertials, gravity)."""
        fn = self._built.get(key)
        if fn is None:
            fn = self._built[key] = build()
        return fn

    def _compile(self, name: str, walk: _Walk, result: Sequence[Entry]) -> GeneratedKernel:
        return compile_kernel(name, _ARGS, walk.em.lines, result)

    @property
    def forward(self) -> Kernel:
        """``T_world_TCP``: 16 entries (row-major 4x4)."""
        def build() -> GeneratedKernel:
            walk = _Walk(self._chain, self._chain.n_joints)
            return self._compile("forward_kinematics", walk, [*walk.tcp, *_BOTTOM])
        return self._get(("forward",), build)

    @property
    def frames(self) -> Kernel:
        """Base, joint frames 1..n and TCP: (n + 2) x 16 entries."""
        def build() -> GeneratedKernel:
            n = self._chain.n_joints
            walk = _Walk(self._chain, n)
            frames = [walk.base, *(walk.frame(i) for i in range(1, n + 1)), walk.tcp]
            return self._compile("link_frames", walk,
                                 [e for F in frames for e in (*F, *_BOTTOM)])
        return self._get(("frames",), build)

    def jacobian(self, frame: str, link: int | None) -> Kernel:
        """The geometric Jacobian entries in ``frame`` of ``link``: 6 x k (row-major) for the
        k = n (TCP) or k = link joints that move the target."""
        def build() -> GeneratedKernel:
            walk = _Walk(self._chain, self._chain.n_joints if link is None else link)
            return self._compile("jacobian", walk, _jacobian_rows(walk, link, frame))
        return self._get(("jacobian", frame, link), build)

    def geometry(self, link: int | None) -> Kernel:
        """For the k joints moving the target: axes (3k), origins (3k), then the target's
        position (3) and rotation (9, row-major)."""
        def build() -> GeneratedKernel:
            walk = _Walk(self._chain, self._chain.n_joints if link is None else link)
            return self._compile("geometry", walk, self._geometry_entries(walk, link))
        return self._get(("geometry", link), build)

    def jacobian_derivative(self, frame: str, link: int | None,
                            formula: Callable[[Sequence[Column], Sequence[Column]],
                                              list[Column]]) -> GeneratedKernel:
        """``kernel(q, qd, sin, cos)`` -> the 6 x n entries of ``J_dot``: ``formula(g, qd)``
        (on the entries ``g`` of :meth:`geometry`) traced into straight-line code."""
        def build() -> GeneratedKernel:
            walk = _Walk(self._chain, self._chain.n_joints if link is None else link)
            em = walk.em
            g = [Traced(em, e) for e in self._geometry_entries(walk, link)]
            qd = [Traced(em, em.new(f"qd[{i}]")) for i in range(self._chain.n_joints)]
            out = formula(cast(list[Column], g), cast(list[Column], qd))
            return compile_kernel("jacobian_derivative", ("q", "qd", "sin", "cos"), em.lines,
                                  [Traced._of(e) for e in out])

        return self.cached(("jacobian_derivative", frame, link), build)

    @staticmethod
    def _geometry_entries(walk: _Walk, link: int | None) -> list[Entry]:
        parts = [_axis_origin(B) for B in walk.before]
        target = walk.target(link)
        R = [target[4 * r + c] for r in range(3) for c in range(3)]
        return [*(e for z, _ in parts for e in z), *(e for _, o in parts for e in o),
                target[3], target[7], target[11], *R]

    def residual(self, position_only: bool,
                 rotation: Callable[[Ops, Sequence[Column]], Sequence[Column]]
                 ) -> GeneratedKernel:
        """``residual(q, t, sin, cos, atan2, sqrt0, where)`` for numeric IK, against the 12
        entries ``t`` of a target pose (row-major 3x4): the position error ``p* - p`` (3
        entries); unless ``position_only`` the rotation error ``E = R* R^T`` (9 entries,
        row-major) and ``rotation(ops, E)`` traced; then the world Jacobian (6 x n, or its
        3 x n position rows). One straight-line function sharing the frames."""
        def build() -> GeneratedKernel:
            walk = _Walk(self._chain, self._chain.n_joints)
            em, tcp = walk.em, walk.tcp
            t = [em.new(f"t[{k}]") for k in range(12)]
            result = [em.combine([(1.0, t[k], 1.0), (-1.0, tcp[k], 1.0)]) for k in (3, 7, 11)]
            rows = _jacobian_rows(walk, None, "world")
            if position_only:
                rows = rows[: 3 * self._chain.n_joints]
            else:  # entry (i, j) of R* R^T: row i of R* . row j of R
                E = [em.combine([(1.0, t[4 * i + k], tcp[4 * j + k]) for k in range(3)])
                     for i in range(3) for j in range(3)]
                traced = rotation(cast(Ops, TracingOps(em)),
                                  cast(list[Column], [Traced(em, e) for e in E]))
                result += [*E, *(Traced._of(x) for x in traced)]
            return compile_kernel("residual", ("q", "t", *TRACED_OPS), em.lines,
                                  [*result, *rows])

        return self.cached(("residual", position_only), build)

    def pose_error_pair(self, shared: int) -> GeneratedKernel:
        """``pose_error_pair(q, sin, cos, t)`` -> ``(|p_a - p*|^2, |R_a - R*|_F^2, |p_b -
        p*|^2, |R_b - R*|_F^2)``: the check that two joint vectors ``a`` and ``b`` reproduce a
        pose, given by its 12 target entries ``t`` (row-major 3x4).

        ``a`` and ``b`` share their first ``shared`` joints (the two wrist branches of one
        arm solution share the arm joints), which are walked once: ``q`` holds those, then
        the other joints of ``a``, then those of ``b`` (``2 n - shared`` entries).
        """
        def build() -> GeneratedKernel:
            chain, n = self._chain, self._chain.n_joints
            can = chain.canonical
            walk = _Walk(chain, shared)
            em = walk.em
            t = [em.new(f"t[{k}]") for k in range(12)]
            start = walk.after[-1] if walk.after else walk.base
            result: list[Entry] = []
            for branch in range(2):
                T = start
                for i in range(shared, n):
                    B = _times_constant(em, T, can.placements[i])
                    T = _joint_motion(em, B, i + branch * (n - shared),
                                      float(chain.offsets[i]), bool(chain.prismatic[i]))
                tcp = _times_constant(em, T, can.tail)
                d = [em.combine([(1.0, f, 1.0), (-1.0, g, 1.0)])
                     for f, g in zip(tcp, t, strict=True)]
                result.append(em.combine([(1.0, d[k], d[k]) for k in (3, 7, 11)]))
                result.append(em.combine([(1.0, d[k], d[k])
                                          for k in (0, 1, 2, 4, 5, 6, 8, 9, 10)]))
            return compile_kernel("pose_error_pair", (*_ARGS, "t"), em.lines, result)

        return self.cached(("pose_error_pair", shared), build)

    def damped_solve(self, m: int, corrected: bool = False) -> GeneratedKernel:
        """:func:`damped_solve_kernel` for m residual rows and this chain's n joints."""
        return self.cached(("damped_solve", m, corrected),
                           lambda: damped_solve_kernel(m, self._chain.n_joints, corrected))

    def source(self, kernel: Kernel) -> str:
        """The Python source of one of these kernels."""
        return str(cast(GeneratedKernel, kernel).source)


def kernel_source(chain: ChainLike, frame: str = "world", link: int | None = None) -> str:
    """The generated Python source of a chain's Jacobian kernel (for reading and teaching).

    Parameters
    ----------
    chain : Chain or SerialRobot
        The joint chain.
    frame : {"world", "tool"}
        As in :func:`robotik.kinematics.jacobian`.
    link : int, optional
        As in :func:`robotik.kinematics.jacobian` (None: the TCP).

    Returns
    -------
    str
        ``def jacobian(q, sin, cos): ...``: straight-line code with the chain's constant
        placements folded in (a value used once is written into the expression that uses
        it); it returns the 6 x k entries row by row (k = n for the TCP,
        k = link for a joint frame).

    Raises
    ------
    ValueError
        For an unknown ``frame`` or a ``link`` out of range.

    Examples
    --------
    >>> from robotik.models import planar
    >>> print(kernel_source(planar([1.0, 0.5])))
    def jacobian(q, sin, cos):
        v0 = q[0]
        v1 = cos(v0)
        v2 = sin(v0)
        v3 = q[1]
        v4 = cos(v3)
        v5 = sin(v3)
        v10 = 0.5 * (v1 * v4 - v2 * v5) + v1
        v11 = 0.5 * (v2 * v4 + v1 * v5) + v2
        return (-v11, -(v11 - v2), v10, (v10 - v1), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, )
    <BLANKLINE>
    """
    from ._chain import as_chain
    from ._jacobian import _check_link, check_frame

    ch = as_chain(chain)
    kernel = ch.kernels.jacobian(check_frame(frame), _check_link(link, ch.n_joints))
    return ch.kernels.source(kernel)
