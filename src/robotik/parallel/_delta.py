"""The Delta robot (Clavel): three rotary actuators, three parallelogram forearms.

Frame and geometry (used by every method and by ``robotik.plotting``):

- The base frame has its origin at the centre of the base triangle, ``z`` up; the base
  plane is ``z = 0`` and the effector works below it (``z < 0``).
- Actuator ``i`` (i = 0, 1, 2) sits at the azimuth ``phi_i = 0, 120, 240`` degrees about
  ``z``: its radial unit vector is ``u_i = (cos phi_i, sin phi_i, 0)``, the base joint
  (motor axis) is at ``base_radius * u_i``, and the motor axis points along the tangent
  ``t_i = (-sin phi_i, cos phi_i, 0)``.
- The upper arm (length ``upper_arm``) turns about ``t_i`` by the actuator angle
  ``theta_i``; ``theta_i = 0`` is horizontal and pointing outwards, and **positive angles
  turn the arm downwards** (right-hand rule about ``t_i``). The elbow is at
  ``E_i = (base_radius + upper_arm cos theta_i) u_i - upper_arm sin theta_i e_z``.
- The forearm (parallelogram, length ``forearm``) joins the elbow to the effector joint
  ``P_i = p + effector_radius * u_i``, where ``p`` is the centre of the effector
  triangle, the position these functions compute. The parallelograms keep the effector
  parallel to the base, so ``p`` is the whole pose.

The classic tutorial (M. Zavatsky, "Delta robot kinematics", Trossen Robotics forum) uses
triangle sides instead of radii (``f = 2 sqrt(3) base_radius``, ``e = 2 sqrt(3)
effector_radius``, ``rf = upper_arm``, ``re = forearm``) and puts its first arm on the
``-y`` axis; robotik's first arm is on ``+x``: rotate by +90 degrees about ``z`` to
compare.

Every computation is a column kernel (:mod:`robotik._columns`): written once, it runs on
Python floats for one pose and on numpy columns for a batch.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Literal, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._columns import (
    FLOAT,
    BoolColumn,
    Column,
    Ops,
    run_batch,
    run_batch_flagged,
    single,
)
from robotik._validation import check_array, check_count, check_flag, check_scalar, rng_from
from robotik.errors import SingularityError, UnreachablePoseError

__all__ = ["DeltaRobot"]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
Elbow = Literal["out", "in"]

#: Azimuths of the three actuators about z (rad).
_AZIMUTHS = (0.0, 2.0 * math.pi / 3.0, 4.0 * math.pi / 3.0)
_COS = tuple(math.cos(phi) for phi in _AZIMUTHS)
_SIN = tuple(math.sin(phi) for phi in _AZIMUTHS)
_C1, _C2, _S1, _S2 = _COS[1], _COS[2], _SIN[1], _SIN[2]  # arm 0: cos 1, sin 0
ACTUATOR_ANGLES: FloatArray = np.array(_AZIMUTHS)
#: Radial unit vectors u_i and motor axes t_i of the actuators, rows i = 0, 1, 2.
_RADIAL: FloatArray = np.array([[c, s, 0.0] for c, s in zip(_COS, _SIN, strict=True)])
_TANGENT: FloatArray = np.array([[-s, c, 0.0] for c, s in zip(_COS, _SIN, strict=True)])
ACTUATOR_ANGLES.setflags(write=False)
_RADIAL.setflags(write=False)
_TANGENT.setflags(write=False)

#: Normalised |n|^2 below which the forearm triangle counts as degenerate in FK.
_DEGENERATE = 1e-14
#: Relative rounding allowance at the workspace boundary (stretched arm, h = 0 in FK).
_EDGE = 1e-12
_EDGE1 = 1.0 + _EDGE
#: Default tolerance of the final checks, relative to max(1, robot size) (see ``tol``).
TOL = 1e-9
#: Widest actuator-angle interval :meth:`DeltaRobot.workspace` takes: one full turn (rad),
#: with a relative allowance for the rounding of ``(lo, lo + 2 pi)`` or ``np.radians((0,
#: 360))``. A wider interval only repeats configurations (angles a whole turn apart are
#: the same), so it is refused: it is almost surely in degrees.
_FULL_TURN = 2.0 * math.pi * (1.0 + 1e-9)



@dataclass(frozen=True, slots=True)
class _Geometry:
    """The robot's dimensions as the float constants the kernels use."""

    offset: float  # effector_radius - base_radius (IK: radial offset of the effector joint)
    d0: float  # base_radius - effector_radius (FK: radial position of the sphere centres)
    rf: float
    mrf: float  # -rf
    half_inv_rf: float  # 1 / (2 rf)
    re: float
    re2: float  # re^2
    kk_offset: float  # rf^2 - re^2 + offset^2
    two_offset: float  # 2 offset
    degenerate: float  # |n|^2 below which the sphere centres count as collinear
    tol: float  # absolute tolerance unit: max(1, robot size) (m)


# ------------------------------------------------------------------------ kernels
def _sphere_centres(ops: Ops, g: _Geometry, theta: Sequence[Column]
                    ) -> tuple[list[Column], list[Column], list[tuple[Column, Column, Column]]]:
    """cos, sin of the actuator angles and the sphere centres ``C_i = E_i - r u_i`` (arm 0
    lies on the x axis: its centre has y = 0)."""
    t0, t1, t2 = theta
    cos, sin, d0, rf, mrf = ops.cos, ops.sin, g.d0, g.rf, g.mrf
    c = [cos(t0), cos(t1), cos(t2)]
    s = [sin(t0), sin(t1), sin(t2)]
    r1, r2 = d0 + rf * c[1], d0 + rf * c[2]
    centres = [(d0 + rf * c[0], 0.0, mrf * s[0]), (r1 * _C1, r1 * _S1, mrf * s[1]),
               (r2 * _C2, r2 * _S2, mrf * s[2])]
    return c, s, centres


def _intersect(ops: Ops, g: _Geometry, centres: Sequence[tuple[Column, Column, Column]],
               tol: float, both: bool, *, check: bool = True
               ) -> tuple[list[Column], BoolColumn, BoolColumn, BoolColumn]:
    """The three-sphere intersection: below (x, y, z) and above (x, y, z) if ``both``;
    whether it is valid, whether the centres are not collinear and whether the spheres
    meet.

    Valid means the spheres meet in two points (or one: ``h^2`` may be below 0 by
    rounding) and, unless ``check`` is False, the final check: each returned point ``p``
    lies on all three spheres. On the first, ``|p - C1|^2 = r_e^2``, it lies by
    construction (``h`` is computed from it, which leaves only rounding); the check is
    that the differences ``|p - C2|^2 - |p - C1|^2 = |a|^2 - 2 a.(p - C1)`` and the same
    for ``C3`` vanish, their root sum of squares at most ``2 r_e tol`` (so ``| |p - C_i|
    - r_e | <= tol`` to first order). It fails where the circumcentre is inaccurate, close
    to collinear centres.
    """
    (x1, _, z1), (x2, y2, z2), (x3, y3, z3) = centres  # y1 = 0
    ax, ay, az = x2 - x1, y2, z2 - z1
    bx, by, bz = x3 - x1, y3, z3 - z1
    nx, ny, nz = ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx
    nn = nx * nx + ny * ny + nz * nz
    aa = ax * ax + ay * ay + az * az
    bb = bx * bx + by * by + bz * bz
    # 2 |n|^2 (O - C1) = |b|^2 n x a + |a|^2 b x n (the circumcentre O; this form keeps
    # the forearm lengths to a few ulp, unlike solving the 2x2 Gram system for O)
    ox = bb * (ny * az - nz * ay) + aa * (by * nz - bz * ny)
    oy = bb * (nz * ax - nx * az) + aa * (bz * nx - bx * nz)
    oz = bb * (nx * ay - ny * ax) + aa * (bx * ny - by * nx)
    regular = nn > g.degenerate
    w = 0.5 / ops.where(regular, nn, 1.0)
    ox, oy, oz = ox * w, oy * w, oz * w
    re2 = g.re2
    h2 = re2 - (ox * ox + oy * oy + oz * oz)
    meets = regular & (h2 >= -_EDGE * re2)
    h = ops.sqrt0(h2 * w * 2.0)  # along n (not unit): sqrt(h2) / |n|
    h = ops.where(nz > 0.0, -h, h)  # so that +h n points down (-z)
    valid = meets
    bound = 4.0 * re2 * tol * tol
    out: list[Column] = []
    for hs in ((h, -h) if both else (h,)):
        qx, qy, qz = ox + hs * nx, oy + hs * ny, oz + hs * nz  # p - C1
        out += [x1 + qx, qy, z1 + qz]
        if check:
            d2 = aa - 2.0 * (qx * ax + qy * ay + qz * az)
            d3 = bb - 2.0 * (qx * bx + qy * by + qz * bz)
            valid = valid & (d2 * d2 + d3 * d3 <= bound)
    return out, valid, regular, meets


def _forward_kernel(ops: Ops, g: _Geometry, theta: Sequence[Column], tol: float,
                    both: bool, *, check: bool = True, reasons: bool = False) -> list[Column]:
    """:meth:`DeltaRobot.forward_kinematics`: below (3), above (3, if ``both``), valid
    (and the reasons), see :func:`_intersect`."""
    out, valid, regular, meets = _intersect(ops, g, _sphere_centres(ops, g, theta)[2], tol,
                                            both, check=check)
    out.append(ops.where(valid, 1.0, 0.0))
    if reasons:
        out += [ops.where(regular, 1.0, 0.0), ops.where(meets, 1.0, 0.0)]
    return out


def _inverse_kernel(ops: Ops, g: _Geometry, p: Sequence[Column], elbow_out: bool,
                    tol: float, reasons: bool = False) -> list[Column]:
    """:meth:`DeltaRobot.inverse_kinematics`: theta (3) and whether it is valid (1.0 or
    0.0; theta is meaningful only where valid), with ``reasons`` also whether ``p`` is
    below the base and whether arm 0, 1, 2 reaches it (with a relative rounding allowance
    of :data:`_EDGE`).

    Valid means: ``p`` is below the base, and the final check, the forward kinematics of
    the angles gives ``p`` back within ``tol``. An arm that cannot reach ``p`` gets the
    angle pointing at it (the root of the arm equation clipped to 0), whose forward
    kinematics misses ``p``, so that the check fails there too.
    """
    x, y, z = p
    sqrt0, atan2, offset, scale = ops.sqrt0, ops.atan2, g.offset, g.half_inv_rf
    zz, mz = z * z, -z
    # Arm i moves in its vertical plane through u_i: with u = p . u_i, the effector joint
    # relative to the motor axis is radial a = u + offset, vertical z, and
    # k = (a^2 + b^2 + z^2 + rf^2 - re^2) / (2 rf) = (|p|^2 + offset^2 + rf^2 - re^2
    #   + 2 offset u) / (2 rf), the arm equation a cos(t) - z sin(t) = k.
    base = x * x + y * y + zz + g.kk_offset
    theta: list[Column] = []
    reach: list[BoolColumn] = []
    for u in (x, x * _C1 + y * _S1, x * _C2 + y * _S2):  # arm 0 is on the x axis
        a = u + offset
        k = (base + g.two_offset * u) * scale
        rho2, k2 = a * a + zz, k * k
        root = sqrt0(rho2 - k2)  # 0 at the workspace boundary (and outside)
        ar, zr = a * root, z * root
        # the root with the larger cos(theta) (for z < 0), or the other one
        theta.append(atan2(mz * k - ar, a * k - zr) if elbow_out else
                     atan2(ar + mz * k, a * k + zr))
        if reasons:  # (k2 infinite: |p| overflowed, p is far out of reach)
            reach.append((k2 <= rho2 * _EDGE1) & (k2 < math.inf))
    back, regular, _, _ = _intersect(ops, g, _sphere_centres(ops, g, theta)[2], tol, False,
                                     check=False)
    dx, dy, dz = back[0] - x, back[1] - y, back[2] - z
    valid = (z < 0.0) & regular & (dx * dx + dy * dy + dz * dz <= tol * tol)
    out = [*theta, ops.where(valid, 1.0, 0.0)]
    if reasons:
        out += [ops.where(flag, 1.0, 0.0) for flag in (z < 0.0, *reach)]
    return out


def _factors_kernel(ops: Ops, g: _Geometry, theta: Sequence[Column], tol: float
                    ) -> list[Column]:
    """:meth:`DeltaRobot.jacobian_factors`: A (9, rows s_i), the diagonal of B (3), and
    whether the forward kinematics is valid."""
    c, s, centres = _sphere_centres(ops, g, theta)
    (px, py, pz), valid, _, _ = _intersect(ops, g, centres, tol, False)
    rows: list[Column] = []
    diagonal: list[Column] = []
    for i, (qx, qy, qz) in enumerate(centres):
        sx, sy, sz = px - qx, py - qy, pz - qz  # s_i = P_i - E_i = p - C_i
        rows += [sx, sy, sz]
        # s_i . dE_i/dtheta_i = -rf (sin(theta_i) s_i . u_i + cos(theta_i) s_iz)
        diagonal.append(g.mrf * (s[i] * (sx * _COS[i] + sy * _SIN[i]) + c[i] * sz))
    return [*rows, *diagonal, ops.where(valid, 1.0, 0.0)]


def _jacobian_kernel(ops: Ops, g: _Geometry, theta: Sequence[Column], tol: float
                     ) -> list[Column]:
    """:meth:`DeltaRobot.jacobian`: J = A^-1 B (9, row-major), det A, and whether the
    forward kinematics is valid.

    Column j of A^-1 is (a_k x a_l) / det A with (j, k, l) cyclic and a_i the rows of A,
    so column j of J is that vector times B_jj.
    """
    f = _factors_kernel(ops, g, theta, tol)
    a = (f[0:3], f[3:6], f[6:9])
    cols = []
    for j in range(3):
        (ux, uy, uz), (vx, vy, vz) = a[(j + 1) % 3], a[(j + 2) % 3]
        cols.append((uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx))
    det = a[0][0] * cols[0][0] + a[0][1] * cols[0][1] + a[0][2] * cols[0][2]
    inv = 1.0 / ops.where(det != 0.0, det, 1.0)
    scale = [f[9] * inv, f[10] * inv, f[11] * inv]
    J = [cols[j][r] * scale[j] for r in range(3) for j in range(3)]
    return [*J, det, f[12]]


# ------------------------------------------------------------------ messages
def _type_two(where: str, direct: float) -> str:
    """The message of :meth:`DeltaRobot.jacobian` at a direct-kinematics singularity."""
    return (f"Delta at a direct-kinematics (type II) singularity{where}: the forearms are "
            f"coplanar, the effector velocity is not determined by the actuator rates "
            f"(expected |det A| / r_e^3 >= 1e-12, got {direct:.3g})")


def _angle_interval(angle_range: object) -> tuple[float, float]:
    """``angle_range`` of :meth:`DeltaRobot.workspace` as ``(lo, hi)``: two finite floats
    with ``lo < hi`` at most one full turn apart (radians; see :data:`_FULL_TURN`).

    Examples
    --------
    >>> _angle_interval((-np.pi, np.pi))
    (-3.141592653589793, 3.141592653589793)
    """
    try:
        lo_raw, hi_raw = cast(tuple[object, object], angle_range)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"Expected angle_range as (low, high), got {angle_range!r}"
                         ) from exc
    lo = check_scalar(lo_raw, "angle_range[0]")
    hi = check_scalar(hi_raw, "angle_range[1]")
    if not hi > lo:
        raise ValueError(f"Expected angle_range with low < high, got ({lo}, {hi})")
    if hi - lo > _FULL_TURN:
        raise ValueError(
            f"Expected angle_range at most one full turn wide (high - low <= 2 pi rad), got "
            f"({lo!r}, {hi!r}), {hi - lo:.9g} rad wide: angles are in radians (if these "
            f"are degrees, pass angle_range=np.radians(({lo:g}, {hi:g})))")
    return lo, hi


def _where(batch: tuple[int, ...], index: tuple[int, ...]) -> str:
    return f" at index {index}" if batch else ""


def _ik_error(g: _Geometry, p: Sequence[float], elbow: str, tol: float, where: str
              ) -> UnreachablePoseError:
    """Why the inverse kinematics of ``p`` (one item) is not valid."""
    *_, below, reach0, reach1, reach2 = _inverse_kernel(FLOAT, g, p, elbow == "out", tol,
                                                        reasons=True)
    if not below:
        return UnreachablePoseError(
            f"Position{where} is outside the Delta workspace: expected p below the base "
            f"plane (z < 0, the effector works under the base), got z = {p[2]!r}")
    for arm, reaches in enumerate((reach0, reach1, reach2)):
        if not reaches:
            return UnreachablePoseError(
                f"Position{where} is outside the Delta workspace: arm {arm} cannot reach it "
                f"(the forearm sphere misses the arm's circle)")
    return UnreachablePoseError(
        f"Position{where} is outside the Delta workspace in the elbow-{elbow} mode: the "
        f"forward kinematics of the solved angles misses p by more than {tol:.3g} m (p is "
        f"in the other assembly mode, above the plane of the forearm spheres' centres, the "
        f"elbows moved inwards by effector_radius, or at a direct-kinematics singularity)")


def _fk_error(g: _Geometry, theta: Sequence[float], where: str, tol: float
              ) -> SingularityError | UnreachablePoseError:
    """Why the forward kinematics of ``theta`` (one item) is not valid."""
    *_, regular, meets = _forward_kernel(FLOAT, g, theta, tol, False, reasons=True)
    if not regular:
        return SingularityError(
            f"Actuator angles{where} put the three forearm spheres' centres on one line: "
            f"the effector position is not unique")
    if not meets:
        return UnreachablePoseError(
            f"Actuator angles{where} cannot be assembled: the three forearm spheres have no "
            f"common point")
    return SingularityError(
        f"Actuator angles{where} are too close to a direct-kinematics (type II) "
        f"singularity: the closed form reproduces the forearm lengths only to more than "
        f"{tol:.3g} m")


def _masked(values: FloatArray, valid: FloatArray, strict: bool) -> FloatArray:
    """``values`` (C-contiguous, a copy if it is not), NaN in the rows that are not valid (a
    strict caller has raised for those already)."""
    if strict:
        return np.ascontiguousarray(values)
    out: FloatArray = np.where((valid != 0.0)[..., None], values, np.nan)
    return out


def _first_invalid(valid: FloatArray | BoolArray) -> tuple[int, ...] | None:
    """The index of the first item whose validity flag (1.0 or 0.0) is not set."""
    if valid.all():
        return None
    return tuple(int(i) for i in np.argwhere(valid == 0.0)[0])


@dataclass(frozen=True)
class DeltaRobot:
    """A three-arm Delta robot with rotary actuators (dimensions in metres).

    Parameters
    ----------
    base_radius : float
        Distance from the base centre to each motor axis (> 0).
    effector_radius : float
        Distance from the effector centre to each forearm joint (>= 0).
    upper_arm : float
        Length of each actuated upper arm (> 0).
    forearm : float
        Length of each parallelogram forearm (> 0).
    elbow : {"out", "in"}, keyword-only
        The assembly mode of the arms, the root of each arm's equation that
        :meth:`inverse_kinematics` returns. ``"out"`` (default) is the configuration Delta
        robots are built and run in: each elbow lies farther from the central axis than
        the other root's (larger :math:`\\cos\\theta_i`, the arms hang outwards and down,
        as in Clavel's design and the tutorial). ``"in"`` is the other root: the upper
        arm folds back under the base, usually through the other arms; it is there to
        show the second solution of the arm equation.

    Raises
    ------
    ValueError
        A dimension that is not a finite number of the right sign, an unknown ``elbow``,
        or arms too short for any position: ``upper_arm + forearm <= |base_radius -
        effector_radius|``: no position would be reachable (an empty workspace).

    Notes
    -----
    The frame, the actuator placement at 0, 120 and 240 degrees and the angle sign
    (positive = arm turns downwards) are described in the module docstring of
    ``robotik.parallel._delta`` and on the docs page *Parallel robots*. Geometry for
    plotting: :attr:`base_joints`, :meth:`elbows`, :meth:`effector_joints`.

    The robot's working mode is ``elbow`` together with the effector centre below the
    plane of the three forearm spheres' centres :math:`C_i = E_i - r\\,u_i` (the elbows
    moved inwards by the effector radius :math:`r`; the plane of the elbows themselves only
    if :math:`r = 0`), the default branch of :meth:`forward_kinematics`: a position is
    :meth:`reachable` if and only if :meth:`inverse_kinematics` finds angles in this mode
    whose forward kinematics gives the position back within ``tol``.

    References
    ----------
    R. Clavel, "DELTA, a fast robot with parallel geometry", Proc. 18th Int. Symposium
    on Industrial Robots, 1988. M. Zavatsky, "Delta robot kinematics", Trossen
    Robotics forum tutorial (IK and FK in the triangle-side notation).

    Examples
    --------
    >>> from robotik.parallel import DeltaRobot
    >>> robot = DeltaRobot(0.2, 0.05, 0.3, 0.8)
    >>> p = robot.forward_kinematics(np.deg2rad([20.0, 30.0, 40.0]))
    >>> np.degrees(robot.inverse_kinematics(p)).round(9)
    array([20., 30., 40.])

    The two elbow modes at the same position: elbow out (default), each elbow 0.498 m
    from the axis; elbow in, the upper arms folded back past the axis, 0.087 m on the
    other side:

    >>> p = [0.0, 0.0, -0.7]
    >>> inward = DeltaRobot(0.2, 0.05, 0.3, 0.8, elbow="in")
    >>> np.degrees(robot.inverse_kinematics(p)).round(2)
    array([7.09, 7.09, 7.09])
    >>> np.degrees(inward.inverse_kinematics(p)).round(2)
    array([-162.9, -162.9, -162.9])
    >>> (robot.elbows(robot.inverse_kinematics(p))[0].round(3) + 0.0,
    ...  inward.elbows(inward.inverse_kinematics(p))[0].round(3) + 0.0)
    (array([ 0.498,  0.   , -0.037]), array([-0.087,  0.   ,  0.088]))
    """

    base_radius: float
    effector_radius: float
    upper_arm: float
    forearm: float
    elbow: Elbow = field(default="out", kw_only=True)

    def __post_init__(self) -> None:
        for name in ("base_radius", "upper_arm", "forearm"):
            object.__setattr__(self, name, check_scalar(getattr(self, name), name,
                                                        positive=True))
        object.__setattr__(self, "effector_radius",
                           check_scalar(self.effector_radius, "effector_radius",
                                        nonnegative=True))
        if self.elbow not in ("out", "in"):
            raise ValueError(f"Expected elbow 'out' or 'in', got {self.elbow!r}")
        offset = abs(self.base_radius - self.effector_radius)
        if not self.upper_arm + self.forearm > offset:
            # |p - d u_i| <= r_f + r_e for all three arms (d = that offset) needs p within
            # r_f + r_e of all three points d u_i, whose circumcentre is d from each
            raise ValueError(
                f"Expected upper_arm + forearm > |base_radius - effector_radius| (else no "
                f"position is reachable: every forearm joint would be farther than "
                f"upper_arm + forearm from its motor axis), got {self.upper_arm!r} + "
                f"{self.forearm!r} <= {offset!r}")

    @cached_property
    def _geometry(self) -> _Geometry:
        rf, re = self.upper_arm, self.forearm
        size = self.base_radius + rf + re
        offset = self.effector_radius - self.base_radius
        return _Geometry(offset, -offset, rf, -rf, 0.5 / rf, re, re * re,
                         rf * rf - re * re + offset * offset, 2.0 * offset,
                         _DEGENERATE * size**4, max(1.0, size))

    def _tolerance(self, tol: float) -> float:
        """The absolute tolerance (m) of the final checks for the relative ``tol``."""
        if not (type(tol) is float and 0.0 < tol < math.inf):  # else a clean float already
            tol = check_scalar(tol, "tol", positive=True)
        return tol * self._geometry.tol

    # ----------------------------------------------------------------- geometry
    @property
    def actuator_angles(self) -> FloatArray:
        """Azimuths ``phi_i`` of the actuators about ``z``: 0, 120, 240 degrees (rad)."""
        return ACTUATOR_ANGLES

    @property
    def base_joints(self) -> FloatArray:
        """Positions of the three motor axes in the base frame, shape (3, 3) (row i = arm i)."""
        out: FloatArray = self.base_radius * _RADIAL
        return out

    @property
    def actuator_axes(self) -> FloatArray:
        """Unit motor axes ``t_i = (-sin phi_i, cos phi_i, 0)``, shape (3, 3)."""
        out: FloatArray = _TANGENT.copy()
        return out

    def elbows(self, theta: ArrayLike) -> FloatArray:
        """Elbow positions (upper-arm ends) for actuator angles ``theta``.

        Parameters
        ----------
        theta : array_like, shape (..., 3)
            Actuator angles (rad; positive = arm turns downwards).

        Returns
        -------
        ndarray, shape (..., 3, 3)
            ``[..., i, :]`` is the elbow of arm ``i`` in the base frame.

        Raises
        ------
        ValueError
            Wrong shape or NaN/inf in ``theta``.

        Examples
        --------
        >>> DeltaRobot(0.2, 0.05, 0.3, 0.8).elbows([0.0, 0.0, np.pi / 2])[2].round(12) + 0.0
        array([-0.1   , -0.1732, -0.3   ])
        """
        th = check_array(theta, "theta", (3,))
        out: FloatArray = (self.base_radius + self.upper_arm * np.cos(th))[..., None] * _RADIAL
        out[..., 2] = -self.upper_arm * np.sin(th)
        return out

    def effector_joints(self, p: ArrayLike) -> FloatArray:
        """Positions of the three forearm joints on the effector at position ``p``.

        Parameters
        ----------
        p : array_like, shape (..., 3)
            Effector centre in the base frame.

        Returns
        -------
        ndarray, shape (..., 3, 3)
            ``[..., i, :] = p + effector_radius * u_i``.

        Raises
        ------
        ValueError
            Wrong shape or NaN/inf in ``p``.

        Examples
        --------
        >>> DeltaRobot(0.2, 0.05, 0.3, 0.8).effector_joints([0.0, 0.0, -0.7]).round(4)
        array([[ 0.05  ,  0.    , -0.7   ],
               [-0.025 ,  0.0433, -0.7   ],
               [-0.025 , -0.0433, -0.7   ]])
        """
        pa = check_array(p, "p", (3,))
        out: FloatArray = pa[..., None, :] + self.effector_radius * _RADIAL
        return out

    # ------------------------------------------------------- inverse kinematics
    def _elbow_sign(self, elbow: str | None) -> tuple[float, str]:
        mode = self.elbow if elbow is None else elbow
        if mode not in ("out", "in"):
            raise ValueError(f"Expected elbow 'out', 'in' or None (the robot's mode), got "
                             f"{elbow!r}")
        return (1.0 if mode == "out" else -1.0), mode

    def _inverse(self, p: ArrayLike, elbow: str | None, tol: float
                 ) -> tuple[list[Column] | FloatArray, list[float] | FloatArray, str, float]:
        """The IK kernel's output (see :func:`_inverse_kernel`) and the checked ``p``, for
        one position (Python floats) or a batch (arrays of shape (..., 4) and (..., 3))."""
        mode = self.elbow if elbow is None else elbow
        if mode not in ("out", "in"):
            raise ValueError(f"Expected elbow 'out', 'in' or None (the robot's mode), got "
                             f"{elbow!r}")
        g = self._geometry
        tol_abs = (tol * g.tol if type(tol) is float and 0.0 < tol < math.inf
                   else self._tolerance(tol))
        out_mode = mode == "out"
        values = single(p, (3,))
        if values is not None:
            return _inverse_kernel(FLOAT, g, values, out_mode, tol_abs), values, mode, tol_abs
        pa = check_array(p, "p", (3,))
        out = run_batch(lambda ops, c: _inverse_kernel(ops, g, c, out_mode, tol_abs), [pa],
                        pa.shape[:-1], 4)
        return out, pa, mode, tol_abs

    def reachable(self, p: ArrayLike, *, elbow: Elbow | None = None,
                  tol: float = TOL) -> np.bool_ | BoolArray:
        """Whether each position is reachable: exactly where :meth:`inverse_kinematics`
        succeeds.

        Parameters
        ----------
        p : array_like, shape (..., 3)
            Effector positions in the base frame (m).
        elbow : {"out", "in"} or None
            Elbow mode (default: the robot's :attr:`elbow`).
        tol : float
            As in :meth:`inverse_kinematics`.

        Returns
        -------
        numpy.bool_ or ndarray of bool, shape (...)
            True where ``p`` lies below the base plane and the forward kinematics of the
            solved angles gives ``p`` back within the tolerance (so every arm reaches
            ``p``).

        Raises
        ------
        ValueError
            Wrong shape or NaN/inf in ``p``, a bad ``elbow`` or ``tol``.

        Examples
        --------
        >>> robot = DeltaRobot(0.2, 0.05, 0.3, 0.8)
        >>> robot.reachable([[0.0, 0.0, -0.7], [0.0, 0.0, -2.0], [0.0, 0.0, 0.5]])
        array([ True, False, False])
        """
        out, _, _, _ = self._inverse(p, elbow, tol)
        if isinstance(out, list):
            return np.bool_(out[3])
        return np.asarray(out[..., 3] != 0.0)

    def inverse_kinematics(self, p: ArrayLike, *, strict: bool = True,
                           elbow: Elbow | None = None, tol: float = TOL) -> FloatArray:
        """Actuator angles that put the effector centre at ``p`` (closed form).

        Parameters
        ----------
        p : array_like, shape (..., 3)
            Effector positions in the base frame (m); the workspace lies below the base.
        strict : bool
            If True (default), raise :class:`~robotik.errors.UnreachablePoseError` when any
            position is not reachable; if False, return NaN rows there (the mask of
            valid rows is ``~np.isnan(theta[..., 0])``, the same as :meth:`reachable`).
        elbow : {"out", "in"} or None
            Which root of each arm's equation (default: the robot's :attr:`elbow`).
        tol : float
            Tolerance of the final check, relative: a row is valid only if the forward
            kinematics of its angles gives ``p`` back, ``|FK(theta) - p| <= tol * max(1,
            L)`` (Euclidean distance) with ``L`` = base_radius + upper_arm + forearm (m).

        Returns
        -------
        ndarray, shape (..., 3)
            ``theta`` in (-pi, pi] (rad; positive = arm turns downwards).

        Raises
        ------
        UnreachablePoseError
            ``strict`` and a position out of reach: an arm cannot reach it, it is not
            below the base plane (``z >= 0``), or the forward kinematics does not give it
            back (it belongs to the other assembly mode, the effector above the plane of
            the forearm spheres' centres, see :meth:`forward_kinematics`, or lies at a
            direct-kinematics singularity). The message says which.
        ValueError
            Wrong shape or NaN/inf in ``p``, a bad ``elbow`` or ``tol``, or
            ``strict`` not True or False.

        Notes
        -----
        Arm ``i`` moves in its vertical plane through ``u_i``. With the effector joint
        relative to the motor axis written in that plane, radial ``a``, tangential ``b``,
        vertical ``c``, and the elbow at ``(r_f \\cos\\theta, 0, -r_f \\sin\\theta)``, the
        forearm length ``r_e`` gives one equation per arm:

        .. math:: (a - r_f\\cos\\theta)^2 + b^2 + (c + r_f\\sin\\theta)^2 = r_e^2
                  \\;\\Leftrightarrow\\; a\\cos\\theta - c\\sin\\theta = k, \\quad
                  k = \\frac{a^2 + b^2 + c^2 + r_f^2 - r_e^2}{2 r_f}

        so :math:`\\theta = \\psi \\pm \\arccos(k/\\rho)` with :math:`\\rho = \\sqrt{a^2 +
        c^2}`, :math:`\\psi = \\operatorname{atan2}(-c, a)`; a solution exists iff
        :math:`|k| \\le \\rho`. Of the two roots (the tangent half-angle quadratic of the
        tutorial) the **elbow-out** one has its elbow farther from the central axis
        (larger :math:`\\cos\\theta`), as in the tutorial; ``elbow="in"`` takes the
        other. They are evaluated without an arccos, from :math:`s = \\sqrt{\\rho^2 -
        k^2}`: :math:`\\theta = \\operatorname{atan2}(-c k \\mp a s, a k \\mp c s)`, upper
        signs elbow out (:math:`\\psi - \\alpha` for :math:`c < 0`). This is the sheet's
        point about parallel robots: the inverse kinematics is easy and closed-form.

        References
        ----------
        J.-P. Merlet, *Parallel Robots*, 2nd ed., Springer, 2006 (inverse kinematics).

        Examples
        --------
        >>> robot = DeltaRobot(0.2, 0.05, 0.3, 0.8)
        >>> np.degrees(robot.inverse_kinematics([0.0, 0.0, -0.7])).round(4)
        array([7.0862, 7.0862, 7.0862])
        >>> robot.inverse_kinematics([0.0, 0.0, -2.0], strict=False)
        array([nan, nan, nan])
        """
        if type(strict) is not bool:
            strict = check_flag(strict, "strict")
        out, pa, mode, tol_abs = self._inverse(p, elbow, tol)
        if isinstance(out, list):
            if out[3]:
                return np.array(out[:3])
            if strict:
                raise _ik_error(self._geometry, cast(list[float], pa), mode, tol_abs, "")
            return np.full(3, np.nan)
        valid = out[..., 3]
        bad = _first_invalid(valid) if strict else None
        if bad is not None:
            raise _ik_error(self._geometry, np.asarray(pa)[bad].tolist(), mode, tol_abs,
                            _where(valid.shape, bad))
        return _masked(out[..., :3], valid, strict)

    # ------------------------------------------------------- forward kinematics
    def _run(self, theta: ArrayLike, kernel: Callable[[Ops, Sequence[Column]], list[Column]],
             n_out: int) -> tuple[list[Column] | FloatArray, tuple[int, ...] | None]:
        """A kernel on one angle triple (floats, batch None) or a batch (array of shape
        (*batch, n_out)); the last entry is the validity flag. Strict: invalid angles
        raise (see :meth:`forward_kinematics`)."""
        values = single(theta, (3,))
        if values is not None:
            out = kernel(FLOAT, values)
            if not out[-1]:
                raise _fk_error(self._geometry, values, "", self._tolerance(TOL))
            return out, None
        th = check_array(theta, "theta", (3,))
        arr = run_batch(kernel, [th], th.shape[:-1], n_out)
        bad = _first_invalid(arr[..., -1])
        if bad is not None:
            raise _fk_error(self._geometry, th[bad].tolist(), _where(th.shape[:-1], bad),
                            self._tolerance(TOL))
        return arr, th.shape[:-1]

    def forward_kinematics(self, theta: ArrayLike, *, both: bool = False,
                           strict: bool = True, tol: float = TOL) -> FloatArray:
        """Effector position from the actuator angles (closed-form three-sphere intersection).

        Parameters
        ----------
        theta : array_like, shape (..., 3)
            Actuator angles (rad; positive = arm turns downwards).
        both : bool
            If False (default), return the physically meaningful assembly mode, the
            intersection point below the plane of the three sphere centres (the effector
            hangs below the arms); if True, return both, ``[..., 0, :]`` below and
            ``[..., 1, :]`` above.
        strict : bool
            If True (default), raise where there is no valid position; if False, return
            NaN there.
        tol : float
            Tolerance of the final check, relative: a position is valid only if it
            reproduces all three forearm lengths, ``| |P_i - E_i| - r_e | <= tol * max(1,
            L)`` with ``L`` = base_radius + upper_arm + forearm (m).

        Returns
        -------
        ndarray, shape (..., 3), or (..., 2, 3) with ``both``

        Raises
        ------
        UnreachablePoseError
            ``strict`` and the three forearm spheres have no common point (the angles
            cannot be assembled).
        SingularityError
            ``strict`` and the three sphere centres are collinear (no unique solution), or
            so close to a direct-kinematics singularity that the final check fails.
        ValueError
            Wrong shape or NaN/inf in ``theta``, a bad ``tol``, or ``both`` or ``strict``
            not True or False.

        Notes
        -----
        The effector centre :math:`p` lies at distance :math:`r_e` from each sphere centre
        :math:`C_i = E_i - r\\,u_i` (the elbow moved inwards by the effector radius). Three
        spheres of equal radius meet on the line through the circumcentre :math:`O` of the
        triangle :math:`C_1 C_2 C_3`, normal to its plane (:math:`n = (C_2 - C_1) \\times
        (C_3 - C_1)`):

        .. math:: p = O \\pm \\sqrt{r_e^2 - |O - C_1|^2}\\; \\frac{n}{|n|}, \\qquad
                  O = C_1 + \\frac{|b|^2\\, n \\times a + |a|^2\\, b \\times n}{2 |n|^2}

        with :math:`a = C_2 - C_1`, :math:`b = C_3 - C_1`. This closed form is special to
        the Delta (three translational DOF); in general the forward kinematics of a
        parallel robot is not symbolic (the sheet's Parallelroboter section) and is solved
        numerically, as for the Stewart platform.

        Examples
        --------
        >>> robot = DeltaRobot(0.2, 0.05, 0.3, 0.8)
        >>> robot.forward_kinematics([0.0, 0.0, 0.0]).round(6) + 0.0
        array([ 0.    ,  0.    , -0.6614])
        >>> robot.forward_kinematics([0.0, 0.0, 0.0], both=True)[:, 2].round(4)
        array([-0.6614,  0.6614])
        """
        if type(both) is not bool or type(strict) is not bool:  # ("no" would read as True)
            both, strict = check_flag(both, "both"), check_flag(strict, "strict")
        g = self._geometry
        tol_abs = (tol * g.tol if type(tol) is float and 0.0 < tol < math.inf
                   else self._tolerance(tol))
        values = single(theta, (3,))
        if values is not None:  # one triple on Python floats
            out = _forward_kernel(FLOAT, g, values, tol_abs, both)
            if out[-1]:
                return np.array(out[:6]).reshape(2, 3) if both else np.array(out[:3])
            if strict:
                raise _fk_error(g, values, "", tol_abs)
            return np.full((2, 3) if both else 3, np.nan)
        th = check_array(theta, "theta", (3,))
        batch, n = th.shape[:-1], 6 if both else 3
        arr, flags = run_batch_flagged(
            lambda ops, c: _forward_kernel(ops, g, c, tol_abs, both), [th], batch, n, 1)
        valid = flags[..., 0]
        bad = _first_invalid(valid) if strict else None
        if bad is not None:
            raise _fk_error(g, th[bad].tolist(), _where(batch, bad), tol_abs)
        result = _masked(arr, valid, strict)
        return result.reshape(*batch, 2, 3) if both else result

    # ---------------------------------------------------------------- velocities
    def jacobian_factors(self, theta: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """The two constraint Jacobians ``A`` and ``B`` with ``A p_dot = B theta_dot``.

        Parameters
        ----------
        theta : array_like, shape (..., 3)
            Actuator angles (rad); the effector position is the default branch of
            :meth:`forward_kinematics`.

        Returns
        -------
        A : ndarray, shape (..., 3, 3)
            Direct-kinematics Jacobian: row ``i`` is the forearm vector
            :math:`s_i = P_i - E_i` (elbow to effector joint).
        B : ndarray, shape (..., 3, 3)
            Inverse-kinematics Jacobian, diagonal: :math:`B_{ii} = s_i \\cdot
            \\partial E_i / \\partial \\theta_i`.

        Raises
        ------
        UnreachablePoseError, SingularityError
            As :meth:`forward_kinematics`.
        ValueError
            Wrong shape or NaN/inf in ``theta``.

        Notes
        -----
        Differentiating the forearm constraints :math:`|s_i|^2 = r_e^2` in time gives

        .. math:: s_i^T \\dot p = s_i^T \\frac{\\partial E_i}{\\partial\\theta_i}
                  \\dot\\theta_i \\;\\Rightarrow\\; A\\,\\dot p = B\\,\\dot\\theta, \\qquad
                  \\frac{\\partial E_i}{\\partial\\theta_i} = -r_f(\\sin\\theta_i\\,u_i +
                  \\cos\\theta_i\\,e_z)

        (Gosselin and Angeles 1990). :math:`\\det A = 0` is a *direct-kinematics* (type II,
        parallel) singularity: the forearms are coplanar, the effector gains a freedom and
        the forward kinematics branches meet. :math:`\\det B = 0` is an
        *inverse-kinematics* (type I, serial) singularity: an upper arm and its forearm are
        aligned (stretched or folded) and the effector loses a freedom.

        References
        ----------
        C. Gosselin and J. Angeles, "Singularity analysis of closed-loop kinematic chains",
        IEEE Trans. Robotics and Automation 6(3), 1990.

        Examples
        --------
        >>> A, B = DeltaRobot(0.2, 0.05, 0.3, 0.8).jacobian_factors(np.deg2rad([20, 30, 40]))
        >>> np.linalg.norm(A, axis=-1).round(12), np.diag(B).round(4)   # |s_i| = r_e
        (array([0.8, 0.8, 0.8]), array([0.2386, 0.2374, 0.2391]))
        """
        g, tol = self._geometry, self._tolerance(TOL)
        f, batch = self._run(theta, lambda ops, c: _factors_kernel(ops, g, c, tol), 13)
        if batch is None:
            A = np.array(f[:9]).reshape(3, 3)
            B = np.zeros((3, 3))
            B[0, 0], B[1, 1], B[2, 2] = f[9:12]
            return A, B
        arr = cast(FloatArray, f)
        return (np.ascontiguousarray(arr[..., :9]).reshape(*batch, 3, 3),
                arr[..., 9:12, None] * np.eye(3))

    def singularity_measures(self, theta: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Normalised determinants of the two Jacobian factors (0 = singular, 1 = best).

        Parameters
        ----------
        theta : array_like, shape (..., 3)
            Actuator angles (rad).

        Returns
        -------
        direct : ndarray, shape (...)
            :math:`|\\det A| / r_e^3` (type II: forearms coplanar when 0).
        inverse : ndarray, shape (...)
            :math:`|\\det B| / (r_e r_f)^3` (type I: an arm stretched or folded when 0).

        Raises
        ------
        UnreachablePoseError, SingularityError
            As :meth:`forward_kinematics`.
        ValueError
            Wrong shape or NaN/inf in ``theta``.

        Examples
        --------
        >>> robot = DeltaRobot(0.2, 0.05, 0.3, 0.8)
        >>> direct, inverse = robot.singularity_measures(np.deg2rad([30.0, 30.0, 30.0]))
        >>> bool(direct > 0.1 and inverse > 0.1)
        True
        """
        g, tol = self._geometry, self._tolerance(TOL)
        out, _ = self._run(theta, lambda ops, c: _factors_kernel(ops, g, c, tol), 13)
        f = np.asarray(out)
        s = f[..., :9]
        # det A = s_0 . (s_1 x s_2); B is diagonal: its determinant is the diagonal's product
        det = (s[..., 0] * (s[..., 4] * s[..., 8] - s[..., 5] * s[..., 7])
               + s[..., 1] * (s[..., 5] * s[..., 6] - s[..., 3] * s[..., 8])
               + s[..., 2] * (s[..., 3] * s[..., 7] - s[..., 4] * s[..., 6]))
        inverse = np.abs(f[..., 9] * f[..., 10] * f[..., 11])
        return (np.abs(det) / self.forearm**3,
                inverse / (self.forearm * self.upper_arm) ** 3)

    def is_singular(self, theta: ArrayLike, *, tol: float = 1e-6) -> np.bool_ | BoolArray:
        """Whether either normalised determinant of :meth:`singularity_measures` is < ``tol``.

        Parameters
        ----------
        theta : array_like, shape (..., 3)
            Actuator angles (rad).
        tol : float
            Threshold on the normalised determinants (dimensionless, > 0).

        Returns
        -------
        numpy.bool_ or ndarray of bool, shape (...)

        Raises
        ------
        UnreachablePoseError, SingularityError
            As :meth:`forward_kinematics`.
        ValueError
            Wrong shape or NaN/inf in ``theta``, or ``tol`` not > 0.

        Examples
        --------
        >>> robot = DeltaRobot(0.2, 0.05, 0.3, 0.8)
        >>> stretched = -np.sqrt(1.1**2 - 0.15**2)   # every arm and forearm aligned
        >>> robot.is_singular(robot.inverse_kinematics([[0, 0, -0.7], [0, 0, stretched]]))
        array([False,  True])
        """
        tol = check_scalar(tol, "tol", positive=True)
        direct, inverse = self.singularity_measures(theta)
        return (direct < tol) | (inverse < tol)

    def jacobian(self, theta: ArrayLike) -> FloatArray:
        """Effector velocity from actuator rates: ``p_dot = J(theta) @ theta_dot``.

        Parameters
        ----------
        theta : array_like, shape (..., 3)
            Actuator angles (rad).

        Returns
        -------
        ndarray, shape (..., 3, 3)
            :math:`J = A^{-1} B` (m/rad); the inverse relation is :math:`\\dot\\theta =
            B^{-1} A\\,\\dot p`.

        Raises
        ------
        SingularityError
            At a direct-kinematics (type II) singularity, :math:`|\\det A| / r_e^3 <
            10^{-12}`. At an inverse-kinematics singularity :math:`J` exists but is rank
            deficient; check :meth:`singularity_measures`.
        UnreachablePoseError
            The angles cannot be assembled.
        ValueError
            Wrong shape or NaN/inf in ``theta``.

        Notes
        -----
        See :meth:`jacobian_factors` for :math:`A\\,\\dot p = B\\,\\dot\\theta`. With the
        rows :math:`a_i` of :math:`A`, column :math:`j` of :math:`A^{-1}` is
        :math:`a_k \\times a_l / \\det A` (:math:`(j, k, l)` cyclic, :math:`\\det A = a_0
        \\cdot (a_1 \\times a_2)`), so column :math:`j` of :math:`J` is that vector times
        :math:`B_{jj}`: no general linear solve is needed for the 3x3 system.

        Examples
        --------
        >>> robot = DeltaRobot(0.2, 0.05, 0.3, 0.8)
        >>> th = np.deg2rad([20.0, 30.0, 40.0])
        >>> dth = np.array([1e-7, -2e-7, 3e-7])
        >>> fd = robot.forward_kinematics(th + dth) - robot.forward_kinematics(th)
        >>> bool(np.allclose(robot.jacobian(th) @ dth, fd, atol=1e-12))
        True
        """
        g, tol = self._geometry, self._tolerance(TOL)
        out, batch = self._run(theta, lambda ops, c: _jacobian_kernel(ops, g, c, tol), 11)
        cube = self.forearm**3
        if batch is None:
            direct = abs(cast(list[float], out)[9]) / cube
            if direct < 1e-12:
                raise SingularityError(_type_two("", direct))
            return np.array(out[:9]).reshape(3, 3)
        arr = cast(FloatArray, out)
        measure = np.abs(arr[..., 9]) / cube
        bad = _first_invalid(measure >= 1e-12)
        if bad is not None:
            raise SingularityError(_type_two(_where(batch, bad), float(measure[bad])))
        return np.ascontiguousarray(arr[..., :9]).reshape(*batch, 3, 3)

    # ----------------------------------------------------------------- workspace
    def workspace(self, samples: int = 20000, rng: np.random.Generator | int | None = None,
                  *, angle_range: tuple[float, float] = (-math.radians(40.0),
                                                         math.radians(80.0))) -> FloatArray:
        """A point cloud of reachable effector positions (sampled actuator angles).

        Parameters
        ----------
        samples : int
            Number of actuator-angle triples, each angle drawn uniformly from
            ``angle_range``.
        rng : numpy.random.Generator, int or None
            Random source (seed or Generator; None = fresh).
        angle_range : (float, float)
            Limits ``(low, high)`` of each actuator angle (rad, ``low < high``, at most one
            full turn wide: ``high - low <= 2 pi``); the default -40..80 degrees is
            typical for industrial Delta robots, ``(-np.pi, np.pi)`` samples every angle.
            The interval may lie anywhere: angles that differ by whole turns are the same
            configuration. For the same reason a wider interval would only repeat
            configurations, so it is refused: it is almost surely in degrees (write
            ``np.radians((-40, 80))``).

        Returns
        -------
        ndarray, shape (m, 3)
            The effector positions (default branch of :meth:`forward_kinematics`) of the
            ``m <= samples`` triples that are the robot's own configuration there: the
            position is :meth:`reachable` and :meth:`inverse_kinematics` (the robot's
            elbow mode) gives the sampled angles back. Triples that cannot be assembled,
            or that put an arm in the other elbow mode, are dropped.

        Raises
        ------
        ValueError
            ``samples`` not a count >= 1, or a bad ``angle_range``: not two finite
            numbers with ``low < high``, or wider than one full turn (``high - low > 2
            pi``, e.g. degrees by mistake).

        Examples
        --------
        >>> robot = DeltaRobot(0.2, 0.05, 0.3, 0.8)
        >>> cloud = robot.workspace(1000, rng=0)
        >>> cloud.shape[1], bool(np.all(cloud[:, 2] < 0)), bool(robot.reachable(cloud).all())
        (3, True, True)

        Angles are in radians; an interval in degrees is refused:

        >>> robot.workspace(1000, rng=0, angle_range=(-40, 80))
        Traceback (most recent call last):
        ...
        ValueError: Expected angle_range at most one full turn wide (high - low <= 2 pi
        rad), got (-40.0, 80.0), 120 rad wide: angles are in radians (if these are
        degrees, pass angle_range=np.radians((-40, 80)))
        """
        n = check_count(samples, "samples", minimum=1)
        lo, hi = _angle_interval(angle_range)
        gen = rng_from(rng)
        th = gen.uniform(lo, hi, size=(n, 3))
        p = self.forward_kinematics(th, strict=False)
        assembled = ~np.isnan(p[:, 0])
        p, th = p[assembled], th[assembled]
        back = self.inverse_kinematics(p, strict=False)
        # the robot's own configuration: the same angles come back (NaN where unreachable),
        # up to whole turns (IK returns angles in (-pi, pi], angle_range may lie elsewhere)
        turns = np.remainder(back - th + math.pi, 2.0 * math.pi) - math.pi
        same = np.all(np.abs(turns) <= 1e-6, axis=-1)
        return np.ascontiguousarray(p[same])
