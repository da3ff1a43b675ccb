"""What a teach pendant shows, without any drawing: coordinates, limits and read-outs.

:func:`teach_model` turns a serial arm, a Delta robot or a Stewart platform into a
:class:`TeachModel`: the slider coordinates (names, display units, ranges, home), the limit
check that colours a slider red, the read-out of the TCP / platform pose and the IK cycling
of the "next IK solution" button, and :func:`format_readout` the read-out's text.
:func:`robotik.plotting.teach` (matplotlib) and :mod:`robotik.viewer` (browser) both show
exactly this, so the two cannot disagree. It lives outside both packages and imports no
drawing library, so that the viewer does not load matplotlib.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._validation import check_array
from robotik.errors import UnreachablePoseError
from robotik.kinematics import (
    Chain,
    analytic_inverse_kinematics,
    confdata_from_joints,
    forward_kinematics,
    jacobian,
    manipulability,
    singularities,
)
from robotik.rotations import matrix_from_euler
from robotik.rotations._euler import euler_and_lock

__all__ = ["EULER_EXTRINSIC", "EULER_SEQ", "NEAR_SINGULARITY", "TeachModel", "format_readout",
           "teach_model"]

FloatArray = NDArray[np.float64]

#: the course's Euler convention for orientations in the read-out: intrinsic Z-Y-Z
EULER_SEQ = "ZYZ"
EULER_EXTRINSIC = False
#: a singularity measure (dimensionless, 0 on the singular set) below this counts as "near"
NEAR_SINGULARITY = 0.05
#: the platform sliders' rotation convention (no gimbal lock at the home pose)
_RPY_SEQ = "xyz"
#: (rad, as |sin|) joint axes this close to parallel / perpendicular make an arm planar
_PLANAR_TOL = 1e-9

Readout = dict[str, Any]


@dataclass(frozen=True, eq=False)
class TeachModel:
    """The slider coordinates of a robot and what a teach pendant reads out for them.

    Build one with :func:`teach_model`. Coordinates ``x`` are in SI units (rad, m); the
    sliders show them in display units (``x * scale``: degrees, millimetres).

    Attributes
    ----------
    kind : {"serial", "delta", "stewart"}
        Serial arm: ``x`` are the joint values q. Delta robot: ``x = (x, y, z)``, the
        effector position in the base frame (m). Stewart platform: ``x = (x, y, z, roll,
        pitch, yaw)``, the platform pose with ``R = Rz(yaw) Ry(pitch) Rx(roll)`` (extrinsic
        x-y-z, free of gimbal lock at the home pose).
    robot : object
        The robot.
    names : tuple of str
        One slider label per coordinate.
    units : tuple of str
        Display unit per coordinate ("deg" or "mm").
    scale : ndarray, shape (k,)
        Display value per SI value (``180 / pi`` or ``1000``).
    lower, upper : ndarray, shape (k,)
        Slider ranges (SI): the joint limits (unlimited revolute joints: +-180 deg; an
        open end one such span past a finite other end beyond it), or a
        box around the parallel robot's workspace (Delta: the bounds each arm's reach sets
        on x and y, ``-(upper_arm + forearm) <= z <= 0``).
    limits : tuple of ndarray
        ``(lower, upper)`` limits a value must respect (inf where unlimited); outside them
        its slider turns red.
    home : ndarray, shape (k,)
        The home coordinates (the teach pendant's "home" button).
    zero : ndarray, shape (k,)
        All joints zero; for a parallel robot the centred pose at the home height.
    """

    kind: str
    robot: Any
    names: tuple[str, ...]
    units: tuple[str, ...]
    scale: FloatArray
    lower: FloatArray
    upper: FloatArray
    limits: tuple[FloatArray, FloatArray]
    home: FloatArray
    zero: FloatArray
    _readout: Callable[[FloatArray], Readout] = field(repr=False)
    _pose: Callable[[FloatArray], FloatArray] = field(repr=False)

    @property
    def n(self) -> int:
        """Number of coordinates (sliders)."""
        return len(self.names)

    @property
    def has_ik_cycle(self) -> bool:
        """Whether "next IK solution" works: a serial arm with analytic (OPW) IK (a
        SerialRobot or a bare Chain whose ``opw`` geometry is known)."""
        return self.kind == "serial" and _chain(self.robot).opw is not None

    def check(self, x: ArrayLike) -> FloatArray:
        """``x`` as a float array of shape (k,); ``ValueError`` naming the length otherwise."""
        return check_array(x, "q", (self.n,), batch=False, what="teach coordinates")

    def within_limits(self, x: ArrayLike) -> NDArray[np.bool_]:
        """Per coordinate: inside ``limits`` (tolerance 1e-9), shape (k,)."""
        xa = self.check(x)
        lo, hi = self.limits
        return np.asarray((xa >= lo - 1e-9) & (xa <= hi + 1e-9), dtype=bool)

    def readout(self, x: ArrayLike) -> Readout:
        """What the pendant shows for coordinates ``x`` (see :func:`teach_model`)."""
        return self._readout(self.check(x))

    def pose(self, x: ArrayLike) -> FloatArray:
        """The TCP (effector, platform) pose ``T_base_TCP`` of coordinates ``x``, (4, 4)."""
        return self._pose(self.check(x))

    def ik_solutions(self, q: ArrayLike) -> Any:
        """All eight analytic IK branches of the pose ``FK(q)`` (joint limits not applied).

        ``analytic_inverse_kinematics(robot, FK(q), q_near=centre, within_limits=False)``
        with ``centre`` the middle of the slider ranges, so every joint angle is the
        ``2 pi`` copy nearest the middle of its range (inside it when one copy is), and
        cycling does not drift by full turns. Slots outside the joint ranges are kept
        (their sliders turn red).

        Raises
        ------
        ValueError
            If the robot has no analytic inverse kinematics (no OPW parameters).
        """
        if not self.has_ik_cycle:
            raise ValueError("Expected a serial robot with opw_parameters for the IK cycling, "
                             f"got {type(self.robot).__name__} without analytic inverse "
                             "kinematics")
        qa = self.check(q)
        T = forward_kinematics(_chain(self.robot), qa)
        centre = 0.5 * (self.lower + self.upper)
        return analytic_inverse_kinematics(self.robot, T, q_near=centre, within_limits=False)

    def next_solution(self, q: ArrayLike) -> FloatArray:
        """The next IK configuration of the same TCP pose (cyclic in ABB's cfx 0..7).

        Takes the IK solutions of ``FK(q)`` (:meth:`ik_solutions`) and returns the valid
        slot after the one matching ``q`` (modulo full turns); pressing it repeatedly visits
        every solution and comes back to ``q`` (up to multiples of ``2 pi``). At a wrist or
        shoulder singularity the IK returns one representative of a continuum (``q4 = 0``,
        ``q1 = 0``): then the cycle starts after the nearest slot and comes back to that
        representative, not to ``q``.

        Raises
        ------
        ValueError
            If the robot has no analytic inverse kinematics.
        """
        qa = self.check(q)
        sols = self.ik_solutions(qa)
        valid = np.flatnonzero(np.asarray(sols.valid, dtype=bool))
        if valid.size == 0:
            return qa
        turns = np.angle(np.exp(1j * (sols.q - qa)))  # differences modulo 2 pi
        dist = np.linalg.norm(np.where(np.isfinite(sols.q), turns, np.inf), axis=-1)
        current = int(np.argmin(dist))
        later = valid[valid > current]
        k = int(later[0]) if later.size else int(valid[0])
        return np.asarray(sols.q[k], dtype=float)


# ----------------------------------------------------------------------------- helpers
def _chain(robot: Any) -> Chain:
    if isinstance(robot, Chain):
        return robot
    chain = getattr(robot, "chain", None)
    if isinstance(chain, Chain):
        return chain
    raise ValueError("Expected a SerialRobot, a Chain, a DeltaRobot or a StewartPlatform, got "
                     f"{type(robot).__name__}")


def _euler_deg(R: FloatArray) -> tuple[FloatArray, bool]:
    """Course Euler angles (deg) and whether R is at gimbal lock (then alpha carries all)."""
    # the lock comes back as a flag: catching the warning is not thread-safe (the viewer's
    # play thread and the main thread both make read-outs)
    angles, locked = euler_and_lock(R, EULER_SEQ, extrinsic=EULER_EXTRINSIC)
    return np.rad2deg(angles), locked


def _nearest(kinds: dict[str, float]) -> dict[str, Any]:
    kind = min(kinds, key=lambda k: kinds[k])
    measure = float(kinds[kind])
    return {"kind": kind, "measure": measure, "near": bool(measure < NEAR_SINGULARITY)}


def _pose_readout(T: FloatArray) -> Readout:
    euler, locked = _euler_deg(T[:3, :3])
    return {"position_mm": 1000.0 * T[:3, 3], "euler_deg": euler, "gimbal_lock": locked}


# ------------------------------------------------------------------------- serial arms
def _planar_task(chain: Chain) -> FloatArray | None:
    """Task directions S (m, 6) of a planar arm (see :func:`teach_model`), else None.

    Planar: at least one revolute joint, all revolute axes parallel to one unit normal n,
    all prismatic axes perpendicular to it (then the TCP moves in planes normal to n and
    turns about n only, at every configuration). S holds two orthonormal in-plane linear
    directions, and for 3 joints or more the rotation about n.
    """
    n = chain.n_joints
    prismatic = np.asarray(chain.prismatic, dtype=bool)
    if prismatic.all():
        return None
    J = jacobian(chain, np.zeros(n))  # world frame: a revolute column's w is its axis
    w = J[3:, ~prismatic]
    normal = w[:, 0] / np.linalg.norm(w[:, 0])
    if np.abs(np.cross(normal, w.T)).max() > _PLANAR_TOL:
        return None
    if prismatic.any() and np.abs(normal @ J[:3, prismatic]).max() > _PLANAR_TOL:
        return None
    e1 = np.eye(3)[int(np.argmin(np.abs(normal)))]
    e1 = e1 - (e1 @ normal) * normal
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(normal, e1)
    rows = [np.r_[e1, 0.0, 0.0, 0.0], np.r_[e2, 0.0, 0.0, 0.0]]
    if n >= 3:
        rows.append(np.r_[0.0, 0.0, 0.0, normal])
    return np.array(rows)


def _serial_model(robot: Any, q: ArrayLike | None) -> TeachModel:
    chain = _chain(robot)
    n = chain.n_joints
    prismatic = np.asarray(chain.prismatic, dtype=bool)
    lo = np.asarray(getattr(robot, "lower", np.full(n, -np.inf)), dtype=float)
    hi = np.asarray(getattr(robot, "upper", np.full(n, np.inf)), dtype=float)
    reach = float(np.linalg.norm(chain.placements[:, :3, 3], axis=1).sum()
                  + np.linalg.norm(chain.flange[:3, 3]) + np.linalg.norm(chain.tool[:3, 3]))
    span = np.where(prismatic, max(reach, 0.1), math.pi)
    # an open end: +-span, or one span beyond a finite other end that lies past it (a joint
    # limited to q <= -4 rad alone would get the inverted range -pi..-4 otherwise)
    lower = np.where(np.isfinite(lo), lo, np.minimum(-span, hi - span))
    upper = np.where(np.isfinite(hi), hi, np.maximum(span, lo + span))
    names = tuple(getattr(robot, "joint_names", ()) or (f"q{i + 1}" for i in range(n)))
    zero = np.clip(np.zeros(n), lower, upper)
    home = zero if q is None else check_array(q, "q", (n,), batch=False, what="joint values")
    opw = None if chain.opw is None else chain.opw.parameters  # a bare Chain has them too
    task = _planar_task(chain)  # None (the full Jacobian) unless the arm is planar

    def readout(x: FloatArray) -> Readout:
        out = _pose_readout(np.asarray(forward_kinematics(chain, x), dtype=float))
        out["confdata"] = (tuple(int(c) for c in confdata_from_joints(opw, x))
                           if opw is not None else None)
        J = jacobian(chain, x)  # world frame, as the planar task directions
        # a planar arm: of its task Jacobian, as the singularity (the 6 x 2 Jacobian of a
        # stretched 2R arm keeps w > 0, the 6 x 4 one of a 4R arm has w = 0 everywhere)
        out["manipulability"] = float(manipulability(J if task is None else task @ J))
        # tol 1: every kind with its measure
        found = singularities(robot, x, tol=1.0, task=task)
        out["singularity"] = _nearest({s.kind: s.measure for s in found})
        out["within_limits"] = (x >= lo - 1e-9) & (x <= hi + 1e-9)
        return out

    return TeachModel("serial", robot, names,
                      tuple("mm" if p else "deg" for p in prismatic),
                      np.where(prismatic, 1000.0, 180.0 / math.pi), lower, upper, (lo, hi),
                      np.array(home, dtype=float), zero, readout,
                      lambda x: np.asarray(forward_kinematics(chain, x), dtype=float))


# ---------------------------------------------------------------------- parallel robots
def _delta_home(robot: Any) -> FloatArray:
    """The effector position with all actuators at 0, or, where the arms cannot be
    assembled there (forearms too short to reach the effector with the upper arms
    horizontal), at the smallest equal angle below the base that brings each elbow within
    0.9 forearm lengths of its effector joint (horizontally)."""
    try:
        return np.asarray(robot.forward_kinematics(np.zeros(3)), dtype=float)
    except UnreachablePoseError:
        pass
    a, f = float(robot.upper_arm), float(robot.forearm)
    offset = float(robot.base_radius - robot.effector_radius)  # elbow radius minus a cos(t)
    t = math.acos(min(max((0.9 * f - offset) / a, -1.0), 1.0))
    return np.asarray(robot.forward_kinematics(np.full(3, t)), dtype=float)


def _delta_box(robot: Any) -> tuple[FloatArray, FloatArray]:
    """Slider ranges: the smallest box the arm equations allow (it holds the workspace).

    Effector joint ``i`` lies within a forearm length ``f`` of elbow ``i``, so the effector
    centre lies within ``f`` of ``(r_b - r_e + a cos theta_i) u_i - a sin theta_i e_z``.
    Along a direction ``d`` (``k_i = u_i . d``) arm ``i`` allows at most ``f + (r_b - r_e)
    k_i + a |k_i|``; every arm must allow it. Vertically ``-(a + f) <= z <= 0``.
    """
    a, f = float(robot.upper_arm), float(robot.forearm)
    offset = float(robot.base_radius - robot.effector_radius)
    u = np.column_stack([np.cos(robot.actuator_angles), np.sin(robot.actuator_angles)])

    def bound(d: FloatArray) -> float:
        k = u @ d
        return f + float(np.min(offset * k + a * np.abs(k)))

    ex, ey = np.array([1.0, 0.0]), np.array([0.0, 1.0])
    return (np.array([-bound(-ex), -bound(-ey), -(a + f)]),
            np.array([bound(ex), bound(ey), 0.0]))


def _delta_model(robot: Any, x: ArrayLike | None) -> TeachModel:
    p_home = _delta_home(robot)
    home = p_home if x is None else check_array(x, "q", (3,), batch=False,
                                                what="effector position")
    lower, upper = _delta_box(robot)

    def readout(p: FloatArray) -> Readout:
        T = np.eye(4)
        T[:3, 3] = p
        out = _pose_readout(T)
        theta = np.asarray(robot.inverse_kinematics(p, strict=False), dtype=float)
        ok = bool(np.all(np.isfinite(theta)))
        out["confdata"] = None
        out["actuators_deg"] = np.rad2deg(theta)
        out["reachable"] = ok
        if ok:
            direct, inverse = (float(m) for m in robot.singularity_measures(theta))
            out["singularity"] = _nearest({"direct (type II)": direct,
                                           "inverse (type I)": inverse})
            out["manipulability"] = (float(manipulability(robot.jacobian(theta)))
                                     if direct >= 1e-12 else 0.0)
        else:
            out["singularity"] = {"kind": "unreachable", "measure": math.nan, "near": True}
            out["manipulability"] = math.nan
        out["within_limits"] = np.full(3, ok)
        return out

    inf = np.full(3, np.inf)
    return TeachModel("delta", robot, ("x", "y", "z"), ("mm",) * 3, np.full(3, 1000.0),
                      lower, upper, (-inf, inf), np.array(home, dtype=float),
                      np.array([0.0, 0.0, p_home[2]]), readout, _translation)


def _translation(p: FloatArray) -> FloatArray:
    T = np.eye(4)
    T[:3, 3] = p
    return T


def stewart_pose(x: ArrayLike) -> FloatArray:
    """The platform pose ``T_base_platform`` of Stewart coordinates (x, y, z, roll, pitch,
    yaw): ``R = Rz(yaw) Ry(pitch) Rx(roll)`` (extrinsic x-y-z), shape (4, 4)."""
    xa = check_array(x, "q", (6,), batch=False, what="platform pose coordinates")
    T = np.eye(4)
    T[:3, :3] = matrix_from_euler(xa[3:], _RPY_SEQ, extrinsic=True)
    T[:3, 3] = xa[:3]
    return T


def _stewart_model(robot: Any, x: ArrayLike | None) -> TeachModel:
    h = float(robot.home_pose()[2, 3])
    size = float(robot.characteristic_length)
    home = (np.array([0.0, 0.0, h, 0.0, 0.0, 0.0]) if x is None
            else check_array(x, "q", (6,), batch=False, what="platform pose coordinates"))
    angle = math.radians(30.0)
    lower = np.array([-size, -size, max(h - size, 0.0), -angle, -angle, -angle])
    upper = np.array([size, size, h + size, angle, angle, angle])

    def readout(xv: FloatArray) -> Readout:
        T = stewart_pose(xv)
        out = _pose_readout(T)
        lengths = np.asarray(robot.inverse_kinematics(T, strict=False), dtype=float)
        lo, hi = robot.leg_range
        legs_ok = (lengths >= lo) & (lengths <= hi)
        out["confdata"] = None
        out["actuators_mm"] = 1000.0 * lengths
        out["legs_ok"] = legs_ok
        out["reachable"] = bool(np.all(legs_ok))
        kappa = float(robot.condition_number(T))
        out["manipulability"] = None
        out["singularity"] = _nearest({"platform (type II)": 1.0 / kappa})
        out["within_limits"] = np.full(6, bool(np.all(legs_ok)))
        return out

    inf = np.full(6, np.inf)
    return TeachModel("stewart", robot, ("x", "y", "z", "roll", "pitch", "yaw"),
                      ("mm",) * 3 + ("deg",) * 3,
                      np.array([1000.0] * 3 + [180.0 / math.pi] * 3), lower, upper,
                      (-inf, inf), np.array(home, dtype=float),  # a copy: not the caller's
                      np.array([0.0, 0.0, h, 0.0, 0.0, 0.0]), readout, stewart_pose)


def teach_model(robot: Any, q: ArrayLike | None = None) -> TeachModel:
    """The teach-pendant model of a robot: slider coordinates, limits and read-outs.

    Parameters
    ----------
    robot : SerialRobot, Chain, DeltaRobot or StewartPlatform
        A serial arm (recognised by its chain), a Delta robot (by its ``elbows`` method) or
        a Stewart platform (by ``base_points`` and ``platform_points``).
    q : array_like, optional
        The home coordinates: joint values (n,) of a serial arm (default: zeros, clipped
        into the limits), the effector position (3,) of a Delta robot (default: all
        actuators at 0; where the arms cannot be assembled so, all at the smallest equal
        angle below the base where they can), ``(x, y, z, roll, pitch, yaw)`` of a Stewart
        platform (default: its ``home_pose()``).

    Returns
    -------
    TeachModel
        Its :meth:`~TeachModel.readout` returns a dict with

        - ``position_mm`` (3,): TCP (effector, platform origin) position in mm, base frame;
        - ``euler_deg`` (3,): its orientation as the course's intrinsic Z-Y-Z Euler angles
          in degrees (``euler_from_matrix(R, "ZYZ", extrinsic=False)``), with
          ``gimbal_lock`` True where only alpha + gamma is determined;
        - ``confdata``: ``(cf1, cf4, cf6, cfx)`` (ABB, :func:`~robotik.kinematics.
          confdata_from_joints`) for an arm with OPW parameters, else None;
        - ``manipulability``: Yoshikawa's ``sqrt(det(J J^T))`` of the world Jacobian (a
          planar arm: of its task Jacobian ``S J``, see the notes; Delta: of ``p_dot = J
          theta_dot``; Stewart: None, see the singularity);
        - ``singularity``: the nearest singularity, a dict with ``kind``, ``measure`` (0 on
          the singular set) and ``near`` (``measure < NEAR_SINGULARITY``);
        - ``within_limits`` (k,): per slider, whether it is inside its limits;
        - parallel robots also ``reachable`` and the actuators (``actuators_deg`` of a
          Delta, ``actuators_mm`` and ``legs_ok`` of a Stewart platform).

    Raises
    ------
    ValueError
        For an unknown robot type or ``q`` of the wrong shape.

    Notes
    -----
    The nearest singularity of a serial arm is the smallest ``measure`` of
    ``singularities(robot, q, tol=1.0)``: for an OPW arm (any lateral offset ``b``, e.g. the
    PUMA 560) the closed-form factors of

    .. math:: \\det J = \\mp c_2 \\, \\kappa \\, r \\, \\sin(\\theta_3 + \\psi_3) \\, \\sin\\theta_5

    (wrist ``|sin theta5|``, elbow ``|sin(theta3 + psi3)|``, shoulder ``|r| / reach``),
    otherwise ``sigma_min / sigma_max`` of the Jacobian (kind ``"rank"``). A planar arm (at
    least one revolute joint, all revolute axes parallel to a normal ``n``, all prismatic
    axes perpendicular to it) is judged on its planar task instead,
    ``singularities(robot, q, tol=1.0, task=S)`` with ``S`` (world coordinates) two
    orthonormal in-plane linear directions, plus the rotation about ``n`` for three joints
    or more: a 2R arm on its TCP position (singular when stretched, ``det J_xy = l1 l2 sin
    q2``, which the full 6 x 2 Jacobian never shows, its angular row keeping rank 2), a 3R
    arm on ``(x, y, phi)`` (the full Jacobian gives the same singular values), a 4R arm on
    ``(x, y, phi)`` too (its full 6 x 4 Jacobian has rank 3 < 4 everywhere). The
    manipulability of a planar arm is that of the same task Jacobian ``S J`` (2R: ``l1 l2
    |sin q2|``, 0 when stretched). Delta robot:
    the normalised determinants of its two Jacobian factors (type I and II). Stewart
    platform: ``1 / kappa``, the inverse condition number of its dimensionless Jacobian.

    Examples
    --------
    >>> from robotik.models import irb1100
    >>> model = teach_model(irb1100())
    >>> model.names[:2], model.units[0]
    (('axis1', 'axis2'), 'deg')
    >>> r = model.readout(np.deg2rad([0, 0, 0, 0, 30, 0]))
    >>> r["confdata"], r["singularity"]["kind"]
    ((0, 0, 0, 0), 'wrist')
    >>> round(r["singularity"]["measure"], 6)          # |sin 30 deg|
    0.5

    A planar 2R arm is singular when stretched:

    >>> from robotik.models import planar
    >>> arm = teach_model(planar([1.0, 0.5]))
    >>> s = arm.readout([0.3, 0.0])["singularity"]
    >>> s["kind"], abs(round(s["measure"], 12)), s["near"]
    ('rank', 0.0, True)
    >>> round(arm.readout([0.3, np.pi / 2])["singularity"]["measure"], 4)  # sigma2 / sigma1
    0.382
    >>> round(arm.readout([0.3, np.pi / 2])["manipulability"], 12)  # l1 l2 |sin q2|
    0.5
    """
    if callable(getattr(robot, "elbows", None)):
        return _delta_model(robot, q)
    if hasattr(robot, "base_points") and hasattr(robot, "platform_points"):
        return _stewart_model(robot, q)
    return _serial_model(robot, q)


# ---------------------------------------------------------------------- the read-out as text
class _Field(NamedTuple):
    """A value in a read-out line: its text and the columns it owns (right-aligned numbers,
    left-aligned words)."""

    text: str
    width: int
    right: bool
    lead: int = 0  # spaces before a non-empty text (in the string; on screen, a shift)


_Line = list["str | _Field"]


def _number(text: str, width: int) -> _Field:
    """A right-aligned number; a longer one widens its field (the labels move once)."""
    return _Field(text, max(width, len(text)), True)


def _word(text: str, width: int, lead: int = 0) -> _Field:
    """A left-aligned word (``lead`` spaces before it when it is not empty)."""
    return _Field(text, max(width, lead + len(text)), False, lead)


def _readout_lines(readout: dict[str, Any]) -> list[_Line]:
    """The read-out's lines: label texts and value fields (one definition for the string of
    :func:`format_readout` and for the figure, whose labels stay still while values change)."""
    p = np.round(readout["position_mm"], 1) + 0.0  # (+ 0.0: no "-0.0")
    e = np.round(readout["euler_deg"], 1) + 0.0
    lines: list[_Line] = [
        ["TCP  x ", _number(f"{p[0]:.1f}", 8), "  y ", _number(f"{p[1]:.1f}", 8),
         "  z ", _number(f"{p[2]:.1f}", 8), " mm"],
        ["ZYZ  alpha ", _number(f"{e[0]:.1f}", 6), "  beta ", _number(f"{e[1]:.1f}", 6),
         "  gamma ", _number(f"{e[2]:.1f}", 6), " deg",
         _word("(gimbal lock)" if readout.get("gimbal_lock") else "", 15, lead=2)]]
    cd = readout.get("confdata")
    if cd is not None:
        lines.append(["confdata [cf1, cf4, cf6, cfx] = [",
                      _word(", ".join(str(c) for c in cd) + "]", 16)])
    for key, label, unit, fmt, width, gap in (("actuators_deg", "actuators ", " deg", ".1f", 6,
                                               "  "),
                                              ("actuators_mm", "legs ", " mm", ".0f", 5, " ")):
        if key in readout:
            values = np.round(np.asarray(readout[key], dtype=float), 1 if fmt == ".1f" else 0)
            line: _Line = [label]
            for k, a in enumerate((values + 0.0).tolist()):
                line += [gap] if k else []
                line.append(_number(f"{a:{fmt}}", width))
            lines.append([*line, unit])
    if "reachable" in readout:  # (an empty line while reachable: not in the string)
        lines.append([_word("" if readout["reachable"] else "UNREACHABLE", 11)])
    w = readout.get("manipulability")
    if w is not None:
        lines.append(["manipulability w = ", _word(f"{w:.4g}", 10)])
    s = readout["singularity"]
    lines.append(["nearest singularity: ",
                  _word(f"{s['kind']} (measure {s['measure']:.3g})"
                        + ("  NEAR" if s["near"] else ""), 40)])
    return lines


def _joined(line: _Line) -> str:
    return "".join(part if isinstance(part, str) else " " * part.lead * bool(part.text)
                   + part.text for part in line)


def format_readout(readout: dict[str, Any]) -> str:
    """The read-out as the few lines of text a teach pendant shows.

    Examples
    --------
    >>> from robotik.models import irb1100
    >>> from robotik.plotting import teach_model
    >>> r = teach_model(irb1100()).readout(np.deg2rad([0, 0, 0, 0, 30, 0]))
    >>> print(format_readout(r))                       # doctest: +NORMALIZE_WHITESPACE
    TCP  x 355.4  y 0.0  z 585.0 mm
    ZYZ  alpha 0.0  beta 120.0  gamma 0.0 deg
    confdata [cf1, cf4, cf6, cfx] = [0, 0, 0, 0]
    manipulability w = 0.0126
    nearest singularity: wrist (measure 0.5)
    """
    return "\n".join(text for text in map(_joined, _readout_lines(readout)) if text)
