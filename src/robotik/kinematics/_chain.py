"""The joint-chain arrays that every kinematics and dynamics kernel works on.

A serial chain of ``n`` joints is described by plain arrays (structure of arrays), so the
kernels in :mod:`robotik.kinematics` and :mod:`robotik.dynamics` never need the
:class:`robotik.robots.SerialRobot` class itself:

- ``placements`` (n, 4, 4): ``T_{i-1}_{Ji}``, the fixed pose of joint i's frame (at zero
  joint motion) in the frame of joint i-1 (joint 0 = the robot's link-0 / base frame).
- ``axes`` (n, 3): unit joint axis in joint i's own frame (``(0, 0, 1)`` for DH).
- ``prismatic`` (n,): True for a prismatic joint, False for a revolute one.
- ``offsets`` (n,): added to the joint value, ``motion_i(q_i + offset_i)``.
- ``flange`` (4, 4): ``T_{Jn}_{flange}``, from the last joint frame to the flange.
- ``base`` (4, 4): ``T_world_{link0}``; ``tool`` (4, 4): ``T_{flange}_{TCP}``.
- inertials, per link i (the body that joint i moves), in joint i's frame:
  ``masses`` (n,), ``coms`` (n, 3), ``inertias`` (n, 3, 3) about the centre of mass.
- friction per joint: ``viscous`` (n,), ``coulomb`` (n,).
- joint limits: ``lower``, ``upper`` (n,) positions (rad or m), ``velocity_limits``,
  ``effort_limits`` (n,) (rad/s or m/s, N m or N); unlimited by default.

The chain is frozen: everything derived from it (the canonical joint frames, generated
kernels, the OPW parameters of the analytic inverse kinematics) is computed from these
arrays on first use and cached on the chain object itself, so a changed robot is a new chain
and nothing derived can go stale.

The pose of joint frame i is ``T_world_Ji = base @ prod_{k<=i} placements[k] @ motion_k``
with ``motion_k`` a rotation about (revolute) or a translation along (prismatic)
``axes[k]`` by ``q_k + offsets[k]``; the TCP is ``T_world_Jn @ flange @ tool``.
"""

from __future__ import annotations

import math
import os
import sys
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any, Protocol, TypeAlias

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._validation import check_array
from robotik.errors import DegreesWarning
from robotik.transforms import check_transform

from ._canonical import CanonicalFrames, CanonicalInertials, canonical_frames, canonical_inertials
from ._kernels import ChainKernels
from ._opw_geometry import OPWGeometry, derive_opw

__all__ = ["Chain", "ChainLike", "as_chain", "batch_shape", "chain_frames", "check_inertials",
           "check_joint_values", "joint_motion", "warn_if_degrees"]

#: Arrays that fix the chain's geometry; a chain that differs from another only in the
#: other arrays (inertials, friction, limits) shares its geometry-derived cached data.
GEOMETRY_FIELDS = ("placements", "axes", "prismatic", "offsets", "flange", "base", "tool")
#: Relative and absolute tolerance (kg m^2) of the inertia checks: values printed to six or
#: seven significant digits in real URDF files (and noise such as 1e-30 off-diagonals) pass,
#: a non-physical inertia (a principal moment below -tol) does not.
INERTIA_RTOL = 1e-6
INERTIA_ATOL = 1e-12
#: revolute position limits with a magnitude between these look like degrees: above two
#: turns (4 pi = 720 deg; real joints reach 2 pi, ABB's axis 6 400 deg, ANYmal 3 pi, Solo
#: 10 rad), below 1e4 (larger ones stand for "unlimited", as example_robot_data's 1e16)
DEGREES_LIMIT_BAND = (4.0 * math.pi * (1.0 + 1e-9), 1e4)
#: the robotik package directory: warnings about a chain's data point at the first caller
#: outside it (the constructors of robots and models call each other)
_PACKAGE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

FloatArray = NDArray[np.float64]


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=a.dtype, copy=True)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False, init=False)
class Chain:
    """Arrays of a serial joint chain (see the module docstring for the meaning).

    All arrays are checked, copied and made read-only, so a chain is immutable. Derived data
    (the canonical frames, generated kernels, the OPW parameters) is computed on first use
    and cached on the chain; :meth:`replace` makes a new chain.

    Parameters
    ----------
    placements : array_like, shape (n, 4, 4)
        ``T_{i-1}_{Ji}``: rigid transforms (orthonormal rotation, bottom row (0, 0, 0, 1)).
    axes : array_like, shape (n, 3)
        Unit joint axes in the joint frames (norm within 1e-9 of 1).
    prismatic : array_like of bool, shape (n,)
        True for a prismatic joint (booleans or 0/1).
    offsets : array_like, shape (n,), optional
        Joint offsets (zeros by default).
    flange, base, tool : array_like, shape (4, 4), optional
        Rigid transforms; identity by default.
    masses, coms, inertias : array_like, shapes (n,), (n, 3), (n, 3, 3), optional
        Link inertials in the joint frames (zeros by default): mass (kg), centre of mass (m),
        inertia about the centre of mass (kg m^2); checked by :func:`check_inertials`.
    viscous, coulomb : array_like, shape (n,), optional
        Joint friction coefficients (zeros by default), >= 0.
    lower, upper : array_like, shape (n,), optional
        Joint position limits (rad or m), ``lower <= upper``, ``lower < inf`` and
        ``upper > -inf``; unlimited (``-inf``/``inf``) by default.
    velocity_limits, effort_limits : array_like, shape (n,), optional
        Joint speed (rad/s or m/s) and effort (N m or N) limits, >= 0; ``inf`` by default.
    names : sequence of str, optional
        Joint names, used only in error messages (a robot passes its joint names).

    Raises
    ------
    ValueError
        Naming the argument, for wrong shapes, NaN or inf, non-unit axes, joint types other
        than booleans or 0/1, transforms that are not rigid, limits with NaN or
        ``lower > upper``, a lower limit of ``+inf`` or an upper limit of ``-inf`` (no joint
        value would lie within them), negative speed or effort limits, or inertials that are
        not physical (naming the link, see :func:`check_inertials`).

    Warns
    -----
    DegreesWarning
        If a finite position limit of a revolute joint has a magnitude above 4 pi (two
        turns, 720 deg) and below 1e4 (:data:`DEGREES_LIMIT_BAND`): a limit in degrees by
        mistake (``upper=170`` would be 27 turns). Real joints stay below: 2 pi (UR), 400 deg
        (ABB axis 6), 3 pi (ANYmal), 10 rad (Solo); a magnitude of 1e4 or more stands for
        "unlimited" (example_robot_data writes 1e16). The limits are kept as given: a joint
        that truly turns further may ignore the warning. A chain derived from a checked one
        (:meth:`replace`, a copy, a pickle) warns only about limits that changed.

    Examples
    --------
    >>> import numpy as np
    >>> c = Chain(placements=np.tile(np.eye(4), (2, 1, 1)), axes=[[0, 0, 1], [0, 0, 1]],
    ...           prismatic=[False, False])
    >>> c.n_joints, c.upper.tolist()
    (2, [inf, inf])
    >>> Chain(placements=[np.eye(4)], axes=[[0, 0, 1]], prismatic=["P"])
    Traceback (most recent call last):
    ...
    ValueError: Expected prismatic with booleans (or 0/1), got ['P']
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     c = Chain(placements=[np.eye(4)], axes=[[0, 0, 1]], prismatic=[False],
    ...               lower=[-170], upper=[170], names=["elbow"])
    >>> print(w[0].message)  # doctest: +ELLIPSIS
    lower of joint 1 (elbow) = -170, upper of joint 1 (elbow) = 170: looks like degrees ...
    """

    placements: FloatArray
    axes: FloatArray
    prismatic: NDArray[np.bool_]
    offsets: FloatArray
    flange: FloatArray
    base: FloatArray
    tool: FloatArray
    masses: FloatArray
    coms: FloatArray
    inertias: FloatArray
    viscous: FloatArray
    coulomb: FloatArray
    lower: FloatArray
    upper: FloatArray
    velocity_limits: FloatArray
    effort_limits: FloatArray

    def __init__(
        self,
        placements: ArrayLike,
        axes: ArrayLike,
        prismatic: ArrayLike,
        offsets: ArrayLike | None = None,
        flange: ArrayLike | None = None,
        base: ArrayLike | None = None,
        tool: ArrayLike | None = None,
        masses: ArrayLike | None = None,
        coms: ArrayLike | None = None,
        inertias: ArrayLike | None = None,
        viscous: ArrayLike | None = None,
        coulomb: ArrayLike | None = None,
        lower: ArrayLike | None = None,
        upper: ArrayLike | None = None,
        velocity_limits: ArrayLike | None = None,
        effort_limits: ArrayLike | None = None,
        *,
        names: Sequence[str] | None = None,
        _checked: Mapping[str, ArrayLike] | None = None,
    ) -> None:
        # _checked (internal; replace and unpickling): the arrays of a chain already checked;
        # only position limits that differ from its warn as degrees
        placements_a = check_array(placements, "placements", (None, 4, 4), batch=False)
        check_transform(placements_a, name="placements")
        n = placements_a.shape[0]
        axes_a = check_array(axes, "axes", (n, 3), batch=False)
        norms = np.linalg.norm(axes_a, axis=1)
        if np.any(np.abs(norms - 1.0) > 1e-9):
            i = int(np.argmax(np.abs(norms - 1.0)))
            raise ValueError(f"Expected unit joint axes, got axes[{i}] with norm {norms[i]}")
        prismatic_a = np.asarray(prismatic)
        if prismatic_a.shape != (n,):
            raise ValueError(
                f"Expected prismatic with shape ({n},), got shape {prismatic_a.shape}")
        kind = prismatic_a.dtype.kind
        if kind != "b" and not (kind in "iuf" and np.all((prismatic_a == 0) | (prismatic_a == 1))):
            raise ValueError(
                f"Expected prismatic with booleans (or 0/1), got {prismatic_a.tolist()}")
        labels = _joint_labels(n, names)

        def array(value: ArrayLike | None, name: str, tail: tuple[int, ...]) -> FloatArray:
            if value is None:
                return np.zeros(tail)
            return check_array(value, name, tail, batch=False)

        def transform(value: ArrayLike | None, name: str) -> FloatArray:
            if value is None:
                return np.eye(4)
            return check_transform(check_array(value, name, (4, 4), batch=False), name=name)

        values = {
            "placements": placements_a,
            "axes": axes_a / norms[:, None],
            "prismatic": prismatic_a.astype(bool),
            "offsets": array(offsets, "offsets", (n,)),
            "flange": transform(flange, "flange"),
            "base": transform(base, "base"),
            "tool": transform(tool, "tool"),
            "masses": array(masses, "masses", (n,)),
            "coms": array(coms, "coms", (n, 3)),
            "inertias": array(inertias, "inertias", (n, 3, 3)),
            "viscous": array(viscous, "viscous", (n,)),
            "coulomb": array(coulomb, "coulomb", (n,)),
            **_check_limits(n, labels, lower=lower, upper=upper,
                            velocity_limits=velocity_limits, effort_limits=effort_limits),
        }
        _check_inertial_arrays(values, labels)
        for key, value in values.items():
            object.__setattr__(self, key, _readonly(value))
        _warn_if_degree_limits(values, labels, _checked)

    @cached_property
    def n_joints(self) -> int:
        """Number of joints n."""
        return int(self.placements.shape[0])

    # ------------------------------------------------------------ derived data (cached)
    @cached_property
    def canonical(self) -> CanonicalFrames:
        """The geometry in canonical joint frames (each joint moves about or along z)."""
        return canonical_frames(self)

    @cached_property
    def canonical_inertials(self) -> CanonicalInertials:
        """The link inertials and friction in the canonical joint frames, as floats."""
        return canonical_inertials(self)

    @cached_property
    def opw(self) -> OPWGeometry | None:
        """The OPW description of the chain (parameters of the analytic inverse kinematics
        and the fixed frames relating it to the chain), None if the chain is not OPW-shaped.

        Derived from the geometry on first use and checked: the OPW forward kinematics must
        reproduce the chain's within 1e-9 (see :mod:`robotik.kinematics._opw_geometry`).
        """
        return derive_opw(self)

    @cached_property
    def ranges(self) -> JointRanges:
        """The joint limits as floats, with the joints grouped by how iterative solvers keep
        them in range (see :class:`JointRanges`)."""
        return JointRanges.of(self)

    @cached_property
    def _zero_in_range(self) -> FloatArray:
        """The joint values nearest zero within the limits (zero where it is in range), a
        read-only (n,) array: the default reference of the analytic IK's ``2 pi`` copies."""
        out = np.clip(np.zeros(self.n_joints), self.lower, self.upper)
        out.setflags(write=False)
        return out

    @cached_property
    def radian_bounds(self) -> tuple[float, ...]:
        """Per joint, the magnitude above which a joint value looks like degrees.

        ``max(2 pi, |lower|, |upper|)`` over the finite limits of a revolute joint (a value
        within the joint's range is never suspicious), ``inf`` for a prismatic joint.
        """
        bounds = []
        for i in range(self.n_joints):
            if self.prismatic[i]:
                bounds.append(math.inf)
                continue
            limits = [abs(float(v)) for v in (self.lower[i], self.upper[i]) if math.isfinite(v)]
            bounds.append(max([2.0 * math.pi, *limits]))
        return tuple(bounds)

    @cached_property
    def kernels(self) -> ChainKernels:
        """The generated forward-kinematics and Jacobian kernels (each built on first use)."""
        return ChainKernels(self)

    def replace(self, *, names: Sequence[str] | None = None, **changes: ArrayLike) -> Chain:
        """A new chain with some arrays replaced (the chain itself is immutable).

        Everything derived is recomputed for the new chain, except that data derived from
        the geometry alone (the :data:`GEOMETRY_FIELDS`) is shared when none of those
        arrays changes (e.g. a new payload or friction).

        Examples
        --------
        >>> c = Chain(placements=[np.eye(4)], axes=[[0, 0, 1]], prismatic=[False])
        >>> c.replace(masses=[2.0]).masses.tolist()
        [2.0]
        >>> c.replace(mass=[2.0])
        Traceback (most recent call last):
        ...
        TypeError: Chain has no array 'mass'; its arrays are placements, axes, prismatic, \
offsets, flange, base, tool, masses, coms, inertias, viscous, coulomb, lower, upper, \
velocity_limits, effort_limits
        """
        fields = tuple(self.__dataclass_fields__)
        unknown = [k for k in changes if k not in fields]
        if unknown:
            raise TypeError(f"Chain has no array {unknown[0]!r}; its arrays are "
                            f"{', '.join(fields)}")
        values: dict[str, Any] = {k: getattr(self, k) for k in fields}
        checked = dict(values)
        values.update(changes)
        new = Chain(**values, names=names, _checked=checked)
        if not any(k in GEOMETRY_FIELDS for k in changes):
            cache = vars(self)
            cache.setdefault("kernels", ChainKernels(self))  # built lazily, shared by both
            for key in GEOMETRY_CACHE:
                if key in cache:
                    vars(new)[key] = cache[key]
        return new

    def __reduce__(self) -> tuple[Any, tuple[Any, ...]]:
        # pickle and deepcopy through __init__, so copies are checked and read-only too (and
        # the cached derived data is recomputed, not copied)
        return (_restore, (tuple(getattr(self, k) for k in self.__dataclass_fields__),))


def _restore(arrays: tuple[Any, ...]) -> Chain:
    """Unpickle (or deep-copy) a chain: checked again, no second degrees warning."""
    values = dict(zip(Chain.__dataclass_fields__, arrays, strict=True))
    return Chain(**values, _checked=values)


#: Cached properties of a chain that depend on its :data:`GEOMETRY_FIELDS` only.
GEOMETRY_CACHE = ("canonical", "kernels", "opw")


@dataclass(frozen=True)
class JointRanges:
    """The joint limits of a chain as floats, and the joints grouped by their range.

    Attributes
    ----------
    lower, upper : tuple of n floats
        Position limits (rad or m), ``-inf``/``inf`` where unlimited.
    wrap : tuple of int
        Joints with finite limits spanning at least a full turn (revolute): a value outside
        the range is brought back by whole turns.
    clip : tuple of int
        The other joints with a finite limit: a value outside is clipped.
    free : tuple of int
        Revolute joints without limits (any value; one turn is the same pose).
    """

    lower: tuple[float, ...]
    upper: tuple[float, ...]
    wrap: tuple[int, ...]
    clip: tuple[int, ...]
    free: tuple[int, ...]

    @staticmethod
    def of(chain: Chain) -> JointRanges:
        lower, upper = chain.lower.tolist(), chain.upper.tolist()
        prismatic = chain.prismatic.tolist()
        wrap, clip, free = [], [], []
        for i in range(chain.n_joints):
            lo, hi = lower[i], upper[i]
            if lo == -math.inf and hi == math.inf:
                if not prismatic[i]:
                    free.append(i)
            elif math.isfinite(lo) and math.isfinite(hi) and hi - lo >= 2.0 * math.pi:
                wrap.append(i)
            else:
                clip.append(i)
        return JointRanges(lower=tuple(lower), upper=tuple(upper), wrap=tuple(wrap),
                           clip=tuple(clip), free=tuple(free))


def _joint_labels(n: int, names: Sequence[str] | None) -> list[str]:
    """``"joint 2"`` or ``"joint 2 (elbow)"`` per joint, for error messages."""
    labels = [f"joint {i + 1}" for i in range(n)]
    if names is not None:
        labels = [f"{lab} ({name})" for lab, name in zip(labels, list(names)[:n], strict=False)
                  ] + labels[len(names):]
    return labels


def _check_limits(n: int, labels: list[str], **limits: ArrayLike | None) -> dict[str, FloatArray]:
    out = {}
    fills = {"lower": -np.inf, "upper": np.inf, "velocity_limits": np.inf,
             "effort_limits": np.inf}
    for key, value in limits.items():
        arr = np.full(n, fills[key]) if value is None else check_array(
            value, key, (n,), batch=False, finite=False)
        if np.any(np.isnan(arr)):
            i = int(np.argmax(np.isnan(arr)))
            raise ValueError(f"Expected {key} without NaN, got NaN for {labels[i]}")
        out[key] = arr
    lo, hi = out["lower"], out["upper"]
    if np.any(lo > hi):
        i = int(np.argmax(lo > hi))
        raise ValueError(f"Expected lower <= upper, got {labels[i]}: {lo[i]} > {hi[i]}")
    for key in ("velocity_limits", "effort_limits"):
        if np.any(out[key] < 0):
            i = int(np.argmax(out[key] < 0))
            raise ValueError(f"Expected {key} >= 0, got {labels[i]}: {out[key][i]}")
    for key, empty in (("lower", np.inf), ("upper", -np.inf)):
        if np.any(out[key] == empty):
            i = int(np.argmax(out[key] == empty))
            raise ValueError(
                f"Expected {key} {'< inf' if key == 'lower' else '> -inf'}, got {labels[i]}: "
                f"{out[key][i]} (no joint value would lie within the limits); an unlimited "
                f"joint has lower = -inf and upper = inf")
    return out


def _degree_like_limits(values: Mapping[str, Any]) -> dict[tuple[str, int], float]:
    """The revolute position limits (by ``(key, joint index)``) whose magnitude lies in
    :data:`DEGREES_LIMIT_BAND`, from the arrays ``lower``, ``upper``, ``prismatic``."""
    low, high = DEGREES_LIMIT_BAND
    prismatic = np.asarray(values["prismatic"]).tolist()
    return {(key, i): v for key in ("lower", "upper")
            for i, v in enumerate(np.asarray(values[key], dtype=float).tolist())
            if not prismatic[i] and low < abs(v) < high}


def _warn_if_degree_limits(values: Mapping[str, Any], labels: list[str],
                           checked: Mapping[str, ArrayLike] | None) -> None:
    """Warn (:class:`~robotik.errors.DegreesWarning`, at the caller outside robotik) for
    checked revolute limits that look like degrees, except those already in ``checked``
    (the same value of the same revolute joint of a chain checked before)."""
    suspicious = _degree_like_limits(values)
    if suspicious and checked is not None and np.shape(checked["prismatic"]) == (len(labels),):
        known = _degree_like_limits(checked)  # a chain of as many joints, checked before
        suspicious = {k: v for k, v in suspicious.items() if known.get(k) != v}
    if not suspicious:
        return
    what = [f"{key} of {labels[i]} = {v:.4g}" for (key, i), v in suspicious.items()]
    more = f" and {len(what) - 3} more" if len(what) > 3 else ""
    _warn_at_caller(
        f"{', '.join(what[:3])}{more}: looks like degrees (more than two turns, 4 pi = "
        f"12.57 rad); revolute joint limits are in radians (in URDF too): pass np.radians of "
        f"the limits. A joint that truly turns that far may ignore this DegreesWarning",
        DegreesWarning)


def _warn_at_caller(message: str, category: type[Warning]) -> None:
    """``warnings.warn`` pointing at the first caller outside the robotik package (robot
    and model constructors call each other, so a fixed stacklevel would point into them)."""
    level, frame = 2, sys._getframe(1)  # the caller of this function is at stacklevel 2
    while (os.path.abspath(frame.f_code.co_filename).startswith(_PACKAGE + os.sep)
           and frame.f_back is not None):
        level, frame = level + 1, frame.f_back
    warnings.warn(message, category, stacklevel=level)


def _check_inertial_arrays(values: dict[str, Any], labels: list[str]) -> None:
    """The checks of :func:`check_inertials` on the arrays of a chain being built."""
    link_labels = [lab.replace("joint", "link", 1) for lab in labels]
    for i, label in enumerate(link_labels):
        m = float(values["masses"][i])
        if m < 0:
            raise ValueError(f"Expected a non-negative mass for {label}, got {m}")
        inertia = np.asarray(values["inertias"][i])
        tol = INERTIA_ATOL + INERTIA_RTOL * float(np.abs(inertia).max())
        asym = float(np.abs(inertia - inertia.T).max())
        if asym > tol:
            raise ValueError(
                f"Expected a symmetric inertia for {label}, got {inertia.tolist()} "
                f"(asymmetry {asym:.3g} kg m^2 > tolerance {tol:.3g} kg m^2)")
        eig = np.linalg.eigvalsh(0.5 * (inertia + inertia.T))
        if eig[0] < -tol:
            raise ValueError(
                f"Expected a positive (semi-)definite inertia for {label}, got principal "
                f"moments {eig.tolist()} kg m^2 (below -{tol:.3g} kg m^2: not physical)")
        for key in ("viscous", "coulomb"):
            value = float(values[key][i])
            if value < 0:
                raise ValueError(f"Expected a non-negative {key} friction for "
                                 f"{labels[i]}, got {value}")


def check_inertials(chain: Chain, names: Sequence[str] | None = None) -> None:
    """Check the inertial and friction parameters of a chain, naming the offending link.

    A :class:`Chain` runs this check when it is built, so every chain already passes it;
    call it to re-check with joint ``names`` in the messages.

    Masses and friction coefficients must be non-negative, each inertia (about the centre of
    mass) symmetric and positive semi-definite within ``1e-12 kg m^2 + 1e-6 max|I|`` (a
    point mass has a zero inertia; rounding noise of real URDF files passes). The triangle
    inequality of principal moments is not enforced: textbook data such as the Puma 560's
    link 1 (only Izz given) violate it and are still useful.

    Parameters
    ----------
    chain : Chain
        The chain to check.
    names : sequence of str, optional
        Joint names used in the messages.

    Raises
    ------
    ValueError
        Naming the link and the violated property (for an inertia that is not positive
        semi-definite, its principal moments).

    Examples
    --------
    >>> import numpy as np
    >>> bad = np.array([[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    >>> Chain(placements=np.eye(4)[None], axes=[[0, 0, 1]], prismatic=[False],
    ...       inertias=[bad], names=["wrist"])
    Traceback (most recent call last):
    ...
    ValueError: Expected a positive (semi-)definite inertia for link 1 (wrist), got principal \
moments [-1.0, 1.0, 3.0] kg m^2 (below -2e-06 kg m^2: not physical)
    """
    values = {k: getattr(chain, k) for k in ("masses", "inertias", "viscous", "coulomb")}
    _check_inertial_arrays(values, _joint_labels(chain.n_joints, names))


class HasChain(Protocol):
    """Anything that carries a :class:`Chain` (a :class:`robotik.robots.SerialRobot`)."""

    @property
    def chain(self) -> Chain:
        """The joint chain."""


#: What the kernels accept: a chain, or an object with a ``.chain`` (a robot).
ChainLike: TypeAlias = "Chain | HasChain"


def as_chain(obj: ChainLike, name: str | None = None) -> Chain:
    """The :class:`Chain` of ``obj``: a chain itself, or anything with a ``.chain`` (a robot).

    The kernels take either, without importing :mod:`robotik.robots`.

    Raises
    ------
    ValueError
        If ``obj`` is neither (naming the argument ``name`` when given).

    Examples
    --------
    >>> as_chain("arm", "robot")
    Traceback (most recent call last):
    ...
    ValueError: Expected robot to be a SerialRobot or Chain, got str
    """
    if isinstance(obj, Chain):
        return obj
    chain = getattr(obj, "chain", None)
    if isinstance(chain, Chain):
        return chain
    if name is not None:
        raise ValueError(f"Expected {name} to be a SerialRobot or Chain, got "
                         f"{type(obj).__name__}")
    raise ValueError(f"Expected a SerialRobot or a Chain, got {type(obj).__name__}")


def check_joint_values(q: ArrayLike, n: int, name: str = "q") -> FloatArray:
    """Check joint values of shape (..., n) and return them as float64.

    Examples
    --------
    >>> check_joint_values([0.1, 0.2], 3)
    Traceback (most recent call last):
    ...
    ValueError: Expected q (joint values) with shape (..., 3), got shape (2,)
    """
    return check_array(q, name, (n,), what="joint values")


def batch_shape(T: FloatArray, q: FloatArray, names: tuple[str, str]) -> tuple[int, ...]:
    """The broadcast batch shape of poses ``T`` (..., 4, 4) and joint values ``q`` (..., n),
    or a ValueError naming both arguments."""
    try:
        return np.broadcast_shapes(T.shape[:-2], q.shape[:-1])
    except ValueError:
        raise ValueError(
            f"Expected {names[0]} (..., 4, 4) and {names[1]} (..., n) with broadcastable batch "
            f"shapes, got {T.shape} and {q.shape}") from None


def warn_if_degrees(chain: Chain, q: list[float] | FloatArray, name: str = "q") -> None:
    """Warn (:class:`~robotik.errors.DegreesWarning`) if revolute joint values look like degrees.

    A revolute value counts as suspicious when its magnitude exceeds 2 pi and the joint's
    range (:attr:`Chain.radian_bounds`). ``q`` is one configuration as Python floats (the
    fast single-call path: one ``max`` over n floats) or checked joint values (..., n).

    Examples
    --------
    >>> import warnings
    >>> c = Chain(placements=np.tile(np.eye(4), (2, 1, 1)), axes=[[0, 0, 1]] * 2,
    ...           prismatic=[False, True])
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     warn_if_degrees(c, [90.0, 20.0])
    >>> print(w[0].message)  # doctest: +NORMALIZE_WHITESPACE
    q: joint 1 = 90 looks like degrees (larger than 2 pi = 6.283); robotik uses radians:
    pass np.radians(q)
    """
    bounds = chain.radian_bounds
    if isinstance(q, list):
        if not q or max(map(abs, q)) <= 2.0 * math.pi:
            return
        big = [(i, v) for i, (v, b) in enumerate(zip(q, bounds, strict=True)) if abs(v) > b]
    else:
        if q.size == 0 or (float(q.max()) <= 2.0 * math.pi and float(q.min()) >= -2.0 * math.pi):
            return
        worst = np.abs(q.reshape(-1, chain.n_joints)).max(axis=0)
        big = [(i, float(v)) for i, (v, b) in enumerate(zip(worst.tolist(), bounds,
                                                            strict=True)) if v > b]
    if not big:
        return
    what = ", ".join(f"joint {i + 1} = {v:.4g}" for i, v in big[:3])
    warnings.warn(f"{name}: {what} looks like degrees (larger than 2 pi = 6.283); robotik "
                  f"uses radians: pass np.radians({name})", DegreesWarning, stacklevel=4)


def joint_motion(chain: Chain, q: FloatArray) -> FloatArray:
    """The joint motion transforms ``motion_i(q_i + offset_i)``, shape (..., n, 4, 4)."""
    theta = q + chain.offsets
    axes = chain.axes
    shape = (*theta.shape, 4, 4)
    M = np.zeros(shape)
    M[..., 3, 3] = 1.0
    # revolute: Rodrigues' formula R = I + sin S(w) + (1 - cos) S(w)^2
    s = np.where(chain.prismatic, 0.0, np.sin(theta))[..., None, None]
    vers = np.where(chain.prismatic, 0.0, 1.0 - np.cos(theta))[..., None, None]
    wx, wy, wz = axes[:, 0], axes[:, 1], axes[:, 2]
    zero = np.zeros_like(wx)
    S = np.stack(
        [np.stack([zero, -wz, wy], -1), np.stack([wz, zero, -wx], -1),
         np.stack([-wy, wx, zero], -1)], -2
    )
    M[..., :3, :3] = np.eye(3) + s * S + vers * (S @ S)
    d = np.where(chain.prismatic, theta, 0.0)
    M[..., :3, 3] = d[..., None] * axes
    return M


def chain_frames(chain: Chain, q: ArrayLike) -> FloatArray:
    """World poses of base, every joint frame and the TCP (reference implementation).

    Plain batched 4x4 matrix products, written as the formula reads; the fast generated
    kernels of :func:`robotik.kinematics.link_frames` must agree with it (the tests check).

    Parameters
    ----------
    chain : Chain
        The joint chain.
    q : array_like, shape (..., n)
        Joint values (rad or m).

    Returns
    -------
    frames : ndarray, shape (..., n + 2, 4, 4)
        Base, joint frames 1..n and TCP, as :func:`robotik.kinematics.link_frames`.

    Raises
    ------
    ValueError
        If q does not have shape (..., n) or is not finite.

    Examples
    --------
    >>> P = np.eye(4); P[0, 3] = 1.0
    >>> c = Chain(placements=[np.eye(4), P], axes=[[0, 0, 1]] * 2, prismatic=[False, True])
    >>> F = chain_frames(c, [np.pi / 2, 0.25])   # joint 2 slides 0.25 m along its z axis
    >>> F.shape, np.round(F[-1, :3, 3], 6)
    ((4, 4, 4), array([0.  , 1.  , 0.25]))
    """
    n = chain.n_joints
    qa = check_joint_values(q, n)
    local = chain.placements @ joint_motion(chain, qa)  # (..., n, 4, 4)
    out = np.empty((*qa.shape[:-1], n + 2, 4, 4))
    T = np.broadcast_to(chain.base, (*qa.shape[:-1], 4, 4))
    out[..., 0, :, :] = T
    for i in range(n):
        T = T @ local[..., i, :, :]
        out[..., i + 1, :, :] = T
    out[..., n + 1, :, :] = T @ chain.flange @ chain.tool
    return out
