"""The serial robot model: an immutable joint chain plus names, limits and metadata.

The numerical work is done by the kernels in :mod:`robotik.kinematics` and
:mod:`robotik.dynamics`, which operate on the robot's :class:`~robotik.kinematics.Chain`;
the methods here only delegate to them.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik import kinematics
from robotik._validation import check_array, check_scalar
from robotik.kinematics import Chain, OPWParameters
from robotik.kinematics._chain import DEGREES_LIMIT_BAND  # noqa: F401 (kept importable here)

from . import _describe, _dh, _urdf
from ._dh import DHTable
from ._urdf import LinkVisual

if TYPE_CHECKING:
    from robotik.dynamics import CartesianDynamics, SimulationResult

__all__ = ["SerialRobot"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False, repr=False, init=False)
class SerialRobot:
    """A serial robot arm: joint chain, limits, names and (optionally) its DH table.

    Build one with :meth:`from_modified_dh`, :meth:`from_standard_dh` or :meth:`from_urdf`,
    or take one from :mod:`robotik.models`. The model is data: no method mutates it, and
    ``with_*`` methods return new robots.

    Parameters
    ----------
    chain : Chain
        The kinematic and inertial arrays (placements, axes, inertias, friction, base, tool).
    name : str
        Robot name.
    joint_names : sequence of str, optional
        One distinct name per joint; ``joint1``, ``joint2``, ... by default.
    lower, upper : array_like, shape (n,), optional
        Joint position limits (rad or m), ``lower <= upper``, ``lower < inf`` and
        ``upper > -inf``; unlimited (``-inf``/``inf``) by default.
    velocity_limits, effort_limits : array_like, shape (n,), optional
        Joint speed (rad/s or m/s) and effort (N m or N) limits, ``>= 0``; ``inf`` by
        default.
    dh : DHTable, optional
        The DH table the robot was built from (shown by ``repr``): it must describe the
        chain's joint geometry (placements, z axes, joint types, offsets, flange, within
        1e-12; base, tool, inertials and limits are not part of it).
    opw_parameters : OPWParameters, optional
        Not needed: the parameters of the analytic OPW inverse kinematics are derived from
        the chain (``chain.opw``). A value given is checked against the derived one.
    visuals : sequence of LinkVisual, optional
        Visual geometry (meshes, boxes, ...) of the bodies, as read from a URDF; plain data
        for viewers, not used by any computation.

    Attributes
    ----------
    lower, upper, velocity_limits, effort_limits : ndarray, shape (n,)
        The limits as read-only float64 arrays (stored on the chain).
    joint_names : tuple of str
        One name per joint.
    opw_parameters : OPWParameters or None
        The chain's OPW parameters (derived from its geometry), None if it is not
        OPW-shaped.

    Raises
    ------
    ValueError
        Naming the argument (and joint or link), for limits of the wrong shape or with NaN,
        ``lower > upper``, a lower limit of ``+inf`` or an upper limit of ``-inf`` (no joint
        value would lie within them), negative speed or effort limits, a wrong number of,
        repeated or empty joint names, link inertials that are not physical (negative mass
        or friction, an inertia that is not symmetric positive semi-definite; see
        :func:`robotik.kinematics.check_inertials`), or ``dh`` or ``opw_parameters`` that
        do not describe the chain.
    TypeError
        If ``name`` or a joint name is not a str.

    Warns
    -----
    DegreesWarning
        If a given finite position limit of a revolute joint (``lower``, ``upper``, also
        from :meth:`from_modified_dh`, :meth:`from_standard_dh` and :meth:`from_urdf`) has a
        magnitude above 4 pi (two turns, 720 deg) and below 1e4: a limit in degrees by
        mistake (``upper=170`` would be 27 turns). Real joints stay below: 2 pi (UR), 400 deg
        (ABB axis 6), 3 pi (ANYmal), 10 rad (Solo); a magnitude of 1e4 or more stands for
        "unlimited" (example_robot_data writes 1e16). The limits are kept as given: a joint
        that truly turns further may ignore the warning.

    Examples
    --------
    >>> from robotik.kinematics import Chain
    >>> c = Chain(placements=[np.eye(4)], axes=[[0, 0, 1]], prismatic=[False])
    >>> SerialRobot(c, name="1R", lower=[-1.0], upper=[1.0]).joint_names
    ('joint1',)
    >>> SerialRobot(c.replace(masses=[-2.0], names=["hand"]), joint_names=["hand"])
    Traceback (most recent call last):
    ...
    ValueError: Expected a non-negative mass for link 1 (hand), got -2.0
    """

    chain: Chain
    name: str
    joint_names: tuple[str, ...]
    dh: DHTable | None
    visuals: tuple[LinkVisual, ...]

    def __init__(self, chain: Chain, name: str = "robot", joint_names: Sequence[str] = (),
                 lower: ArrayLike | None = None, upper: ArrayLike | None = None,
                 velocity_limits: ArrayLike | None = None,
                 effort_limits: ArrayLike | None = None, dh: DHTable | None = None,
                 opw_parameters: OPWParameters | None = None,
                 visuals: Sequence[LinkVisual] = ()) -> None:
        if not isinstance(chain, Chain):
            raise TypeError(f"Expected chain to be a Chain, got {type(chain).__name__}")
        n = chain.n_joints
        if not isinstance(name, str):
            raise TypeError(f"Expected name to be a str, got {type(name).__name__} {name!r}")
        names = _joint_names(joint_names, n)
        if dh is not None and dh.n_joints != n:
            raise ValueError(f"Expected dh with {n} rows, got {dh.n_joints}")
        if dh is not None and (wrong := _dh.dh_mismatch(dh, chain)) is not None:
            # a table that does not describe the chain would be shown by repr as the robot's
            raise ValueError(
                f"Expected dh to describe the chain's joint geometry, got a {dh.convention} DH "
                f"table that differs in {wrong}; build the robot with from_modified_dh or "
                f"from_standard_dh, or pass dh=None")
        # the limits live on the chain (the kernels read them there); given ones replace the
        # chain's, and the chain's checks run again with the joint names in the messages
        # (limits that look like degrees warn, once: only those the chain did not have)
        limits = {key: value for key, value in (
            ("lower", lower), ("upper", upper), ("velocity_limits", velocity_limits),
            ("effort_limits", effort_limits)) if value is not None}
        chain = chain.replace(names=names, **limits)
        if opw_parameters is not None:
            _check_opw_parameters(chain, opw_parameters, name)
        visuals = tuple(visuals)
        if any(not isinstance(v, LinkVisual) or not 0 <= v.body <= n for v in visuals):
            raise ValueError(f"Expected visuals as LinkVisual entries with body in 0..{n}")
        attributes = {"chain": chain, "name": name, "joint_names": names, "dh": dh,
                      "visuals": visuals}
        for key, item in attributes.items():
            object.__setattr__(self, key, item)

    def __reduce__(self) -> tuple[type[SerialRobot], tuple[Any, ...]]:
        # pickle and deepcopy through __init__, so copies are checked and read-only too
        return (type(self), (self.chain, self.name, self.joint_names, None, None, None, None,
                             self.dh, None, self.visuals))

    @property
    def opw_parameters(self) -> OPWParameters | None:
        """The OPW parameters of the analytic IK, derived from the chain (None if the chain
        is not OPW-shaped); see :attr:`robotik.kinematics.Chain.opw`."""
        geometry = self.chain.opw
        return None if geometry is None else geometry.parameters

    @property
    def lower(self) -> FloatArray:
        """Lower joint position limits (rad or m), shape (n,); ``-inf`` where unlimited."""
        return self.chain.lower

    @property
    def upper(self) -> FloatArray:
        """Upper joint position limits (rad or m), shape (n,); ``inf`` where unlimited."""
        return self.chain.upper

    @property
    def velocity_limits(self) -> FloatArray:
        """Joint speed limits (rad/s or m/s), shape (n,); ``inf`` where unlimited."""
        return self.chain.velocity_limits

    @property
    def effort_limits(self) -> FloatArray:
        """Joint effort limits (N m or N), shape (n,); ``inf`` where unlimited."""
        return self.chain.effort_limits

    # ------------------------------------------------------------------ basic properties
    @property
    def n_joints(self) -> int:
        """Number of joints n."""
        return self.chain.n_joints

    @property
    def base(self) -> FloatArray:
        """``T_world_link0``, shape (4, 4)."""
        return self.chain.base

    @property
    def tool(self) -> FloatArray:
        """``T_flange_TCP``, shape (4, 4)."""
        return self.chain.tool

    @property
    def flange(self) -> FloatArray:
        """``T_Jn_flange``: last joint frame to flange, shape (4, 4)."""
        return self.chain.flange

    def replace(self, **changes: Any) -> SerialRobot:
        """A copy with some fields replaced (``chain``, ``name``, ``joint_names``, limits,
        ``dh``, ``opw_parameters``); everything is checked again.

        A new ``chain`` brings its own limits unless limits are given too; everything derived
        from the chain (OPW parameters, generated kernels, combined inertias) lives on it,
        so nothing of the old robot carries over. The DH table is kept while the new chain
        has the same joint geometry (placements, axes, joint types, offsets, flange; base,
        tool, inertials, friction and limits may differ), else it is dropped (``dh=None``)
        unless a new one is given.
        ``visuals`` stay with their bodies while the number of joints stays (else they are
        dropped).
        """
        fields = ("chain", "name", "joint_names", "lower", "upper", "velocity_limits",
                  "effort_limits", "dh", "opw_parameters", "visuals")
        unknown = [k for k in changes if k not in fields]
        if unknown:
            raise TypeError(f"SerialRobot has no field {unknown[0]!r}; its fields are "
                            f"{', '.join(fields)}")
        values: dict[str, Any] = {"chain": self.chain, "name": self.name,
                                  "joint_names": self.joint_names, "dh": self.dh}
        if "chain" in changes and not _same_dh_geometry(self.chain, changes["chain"]):
            values["dh"] = None  # the DH table no longer describes the new chain
        if changes.get("chain", self.chain).n_joints == self.n_joints:
            values["visuals"] = self.visuals
        values.update(changes)
        return type(self)(**values)

    def with_chain(self, **chain_changes: ArrayLike) -> SerialRobot:
        """A copy whose chain has some arrays replaced (e.g. ``tool=T``)."""
        return self.replace(chain=self.chain.replace(names=self.joint_names, **chain_changes))

    def with_tool(self, tool: ArrayLike) -> SerialRobot:
        """A copy with another tool transform ``T_flange_TCP`` (a rigid 4x4 transform).

        Examples
        --------
        >>> r = SerialRobot.from_modified_dh([[0, 0, 0, 0], [0, 0.5, 0, 0]])
        >>> T = np.eye(4); T[0, 3] = 0.1    # TCP 0.1 m along the flange's x axis
        >>> np.round(r.with_tool(T).forward_kinematics([0.0, 0.0])[:3, 3], 6)
        array([0.6, 0. , 0. ])
        """
        return self.with_chain(tool=tool)

    def with_base(self, base: ArrayLike) -> SerialRobot:
        """A copy with another base transform ``T_world_link0``."""
        return self.with_chain(base=base)

    def check_q(self, q: ArrayLike, name: str = "q") -> FloatArray:
        """Validate joint values of shape (..., n); warns if revolute values look like
        degrees (:class:`~robotik.errors.DegreesWarning`)."""
        qa = check_array(q, name, (self.n_joints,), what="joint values")
        kinematics.warn_if_degrees(self.chain, qa, name)
        return qa

    def within_limits(self, q: ArrayLike, *, tol: float = 0.0) -> NDArray[np.bool_]:
        """Whether every joint value lies within ``[lower - tol, upper + tol]``.

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint values (rad or m).
        tol : float
            Slack (>= 0) added to both ends of every range (rad or m).

        Returns
        -------
        inside : ndarray of bool, shape (...)
            One answer per configuration (a numpy bool for a single q).

        Raises
        ------
        ValueError
            If q does not have shape (..., n) or is not finite, or tol is negative or not
            finite (NaN, inf).

        Examples
        --------
        >>> from robotik.models import irb1100
        >>> r = irb1100()                     # axis 3 ranges over -205..55 deg
        >>> r.within_limits(np.deg2rad([[0, 0, 50, 0, 0, 0], [0, 0, 60, 0, 0, 0]]))
        array([ True, False])
        """
        qa = self.check_q(q)
        tol = check_scalar(tol, "tol", nonnegative=True)
        inside: NDArray[np.bool_] = np.all((qa >= self.lower - tol) & (qa <= self.upper + tol),
                                           axis=-1)
        return inside

    # ------------------------------------------------------------- constructors
    @classmethod
    def from_modified_dh(
        cls, rows: ArrayLike, *, joint_types: str | Sequence[str] | None = None,
        name: str = "robot", joint_names: Sequence[str] = (), lower: ArrayLike | None = None,
        upper: ArrayLike | None = None, velocity_limits: ArrayLike | None = None,
        effort_limits: ArrayLike | None = None, base: ArrayLike | None = None,
        tool: ArrayLike | None = None, masses: ArrayLike | None = None,
        coms: ArrayLike | None = None, inertias: ArrayLike | None = None,
        viscous: ArrayLike | None = None, coulomb: ArrayLike | None = None,
        opw_parameters: OPWParameters | None = None,
    ) -> SerialRobot:
        """A robot from a modified (Craig) DH table, the formula sheet's convention.

        Parameters
        ----------
        rows : array_like, shape (n, 4)
            Rows ``(alpha_{i-1}, a_{i-1}, theta_i, d_i)`` in the sheet's order (rad, m), with
            ``T_{i-1}_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)``. For a revolute
            joint ``theta_i`` is the joint's offset (angle at q_i = 0), for a prismatic joint
            ``d_i`` is.
        joint_types : str or sequence of str, optional
            ``"R"`` (revolute) or ``"P"`` (prismatic) per joint; all revolute by default.
        name, joint_names : str, sequence of str
            Robot name and one name per joint.
        lower, upper, velocity_limits, effort_limits : array_like, shape (n,), optional
            Joint position limits (rad or m), speed and effort limits; unlimited by default.
        base, tool : array_like, shape (4, 4), optional
            ``T_world_link0`` and ``T_flange_TCP``; DH provides neither (identity default).
        masses, coms, inertias : array_like, shapes (n,), (n, 3), (n, 3, 3), optional
            Link inertials in DH frame i (= joint frame i for modified DH): mass (kg), centre
            of mass (m) and inertia tensor about the centre of mass (kg m^2).
        viscous, coulomb : array_like, shape (n,), optional
            Joint friction coefficients.
        opw_parameters : OPWParameters, optional
            Not needed (derived from the chain); a value given is checked against it.

        Returns
        -------
        SerialRobot
            Joint frame i is DH frame i; the flange is DH frame n.

        Raises
        ------
        ValueError
            For rows not of shape (n, 4), wrong joint types or inconsistent array shapes.

        Warns
        -----
        DegreesWarning
            If an angle column holds a value larger than 2 pi (degrees given by mistake), or
            a revolute joint's ``lower``/``upper`` looks like degrees (see
            :class:`SerialRobot`).

        Examples
        --------
        >>> r = SerialRobot.from_modified_dh([[0, 0, 0, 0], [0, 0.5, 0, 0]], name="2R")
        >>> np.round(r.forward_kinematics([np.pi / 2, 0])[:3, 3], 6)
        array([0. , 0.5, 0. ])
        """
        return cls(**_dh.robot_fields_from_dh(
            "modified", rows, joint_types=joint_types, name=name, joint_names=joint_names,
            lower=lower, upper=upper, velocity_limits=velocity_limits,
            effort_limits=effort_limits, base=base, tool=tool, masses=masses, coms=coms,
            inertias=inertias, viscous=viscous, coulomb=coulomb, opw_parameters=opw_parameters))

    @classmethod
    def from_standard_dh(
        cls, rows: ArrayLike, *, joint_types: str | Sequence[str] | None = None,
        name: str = "robot", joint_names: Sequence[str] = (), lower: ArrayLike | None = None,
        upper: ArrayLike | None = None, velocity_limits: ArrayLike | None = None,
        effort_limits: ArrayLike | None = None, base: ArrayLike | None = None,
        tool: ArrayLike | None = None, masses: ArrayLike | None = None,
        coms: ArrayLike | None = None, inertias: ArrayLike | None = None,
        viscous: ArrayLike | None = None, coulomb: ArrayLike | None = None,
        opw_parameters: OPWParameters | None = None,
    ) -> SerialRobot:
        """A robot from a standard (distal) DH table.

        Parameters
        ----------
        rows : array_like, shape (n, 4)
            Rows ``(theta_i, d_i, a_i, alpha_i)`` (rad, m) with
            ``T_{i-1}_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)``; ``theta_i`` (revolute)
            or ``d_i`` (prismatic) is the joint's offset.
        joint_types, name, joint_names, lower, upper, velocity_limits, effort_limits
            As in :meth:`from_modified_dh`.
        base, tool : array_like, shape (4, 4), optional
            ``T_world_{DH frame 0}`` and ``T_{DH frame n}_TCP``.
        masses, coms, inertias : array_like, optional
            Link inertials in DH frame i (as UR and most vendors publish them); they are
            re-expressed in joint frame i (= DH frame i-1 turned by joint i). Without
            ``coms``, each centre of mass is the origin of DH frame i.
        viscous, coulomb, opw_parameters
            As in :meth:`from_modified_dh`.

        Returns
        -------
        SerialRobot
            Joint frame i is DH frame i-1 turned by joint i; the flange is DH frame n.

        Raises
        ------
        ValueError
            For rows not of shape (n, 4), wrong joint types or inconsistent array shapes.

        Warns
        -----
        DegreesWarning
            If an angle column holds a value larger than 2 pi (degrees given by mistake), or
            a revolute joint's ``lower``/``upper`` looks like degrees (see
            :class:`SerialRobot`).

        Examples
        --------
        >>> r = SerialRobot.from_standard_dh([[0, 0, 0.5, 0], [0, 0, 0.3, 0]])
        >>> np.round(r.forward_kinematics([0, np.pi / 2])[:3, 3], 6)
        array([0.5, 0.3, 0. ])
        """
        return cls(**_dh.robot_fields_from_dh(
            "standard", rows, joint_types=joint_types, name=name, joint_names=joint_names,
            lower=lower, upper=upper, velocity_limits=velocity_limits,
            effort_limits=effort_limits, base=base, tool=tool, masses=masses, coms=coms,
            inertias=inertias, viscous=viscous, coulomb=coulomb, opw_parameters=opw_parameters))

    @classmethod
    def from_urdf(cls, path_or_xml: str | os.PathLike[str], *, base_link: str | None = None,
                  tip_link: str | None = None) -> SerialRobot:
        """A robot from the serial chain between two links of a URDF file.

        Parameters
        ----------
        path_or_xml : str or path-like
            A URDF file, or the URDF's XML text (a string starting with ``<``, after
            whitespace or a byte-order mark).
        base_link : str, optional
            The link whose frame becomes the robot's link-0 frame (base = identity). By
            default the URDF's root link.
        tip_link : str, optional
            The last link; the fixed joints between the last movable joint and it form the
            flange. By default the child link of the last movable joint of the only branch
            with the most movable joints.

        Returns
        -------
        SerialRobot
            Joint frame i is the child-link frame of movable joint i (URDF convention),
            with the URDF's axes (any unit vector), limits, ``<dynamics>`` damping (viscous)
            and friction (Coulomb), and each link's inertial (plus those of the links it
            carries: links fixed to it, and branches behind joints off the chain, such as
            gripper fingers, locked at 0) re-expressed in joint frame i. The ``tool`` is the
            identity.

        Raises
        ------
        ValueError
            For malformed XML or numbers, a missing link, unsupported joint types, a
            ``<limit>`` with ``lower="inf"`` or ``upper="-inf"``, a ``<mimic>`` joint on the
            chain (or carrying mass behind it and following a chain joint), or no serial
            chain between ``base_link`` and ``tip_link`` (the message names the link or
            joint).

        Warns
        -----
        DegreesWarning
            If a revolute joint's ``<limit>`` looks like degrees (see :class:`SerialRobot`):
            URDF limits are in radians.

        Notes
        -----
        URDF's ``rpy`` is extrinsic x-y-z: ``R = Rz(yaw) Ry(pitch) Rx(roll)``; a
        ``continuous`` joint is a revolute joint without position limits. See
        :mod:`robotik.robots._urdf` for the details.

        Examples
        --------
        >>> xml = '''<robot name="arm">
        ...   <link name="base"/> <link name="l1"/> <link name="tip"/>
        ...   <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
        ...     <origin xyz="0 0 0.5"/><axis xyz="0 0 1"/>
        ...     <limit lower="-1" upper="1" effort="10" velocity="2"/></joint>
        ...   <joint name="flange" type="fixed"><parent link="l1"/><child link="tip"/>
        ...     <origin xyz="0.3 0 0"/></joint>
        ... </robot>'''
        >>> r = SerialRobot.from_urdf(xml, tip_link="tip")
        >>> r.joint_names, np.round(r.forward_kinematics([np.pi / 2])[:3, 3], 6)
        (('j1',), array([0. , 0.3, 0.5]))
        """
        return cls(**_urdf.robot_fields_from_urdf(path_or_xml, base_link=base_link,
                                                  tip_link=tip_link))

    # ------------------------------------------------------------ forward kinematics
    def forward_kinematics(self, q: ArrayLike) -> FloatArray:
        """The TCP pose ``T_world_TCP`` for joint values q.

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint values (rad or m). Values outside the limits are allowed (this is
            geometry); :meth:`within_limits` tells.

        Returns
        -------
        T_world_tcp : ndarray, shape (..., 4, 4)
            ``base @ (joint transforms) @ flange @ tool``; see
            :func:`robotik.kinematics.forward_kinematics`.

        Raises
        ------
        ValueError
            If q does not have shape (..., n) or is not finite.

        Examples
        --------
        >>> r = SerialRobot.from_modified_dh([[0, 0, 0, 0], [0, 0.5, 0, 0]])
        >>> r.forward_kinematics(np.zeros((10, 2))).shape
        (10, 4, 4)
        """
        return kinematics.forward_kinematics(self.chain, q)

    def link_frames(self, q: ArrayLike) -> FloatArray:
        """World poses of the base, joint frames 1..n and the TCP.

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint values (rad or m).

        Returns
        -------
        frames : ndarray, shape (..., n + 2, 4, 4)
            Index 0: ``T_world_link0`` (base); 1..n: ``T_world_Ji``, the frame in which
            joint i moves (for modified DH: DH frame i); n + 1: ``T_world_TCP``. See
            :func:`robotik.kinematics.link_frames`.

        Raises
        ------
        ValueError
            If q does not have shape (..., n) or is not finite.

        Examples
        --------
        >>> r = SerialRobot.from_modified_dh([[0, 0, 0, 0], [0, 0.5, 0, 0]])
        >>> r.link_frames([0.0, 0.0]).shape
        (4, 4, 4)
        """
        return kinematics.link_frames(self.chain, q)

    # ------------------------------------------------------------ velocity kinematics
    def jacobian(self, q: ArrayLike, *, frame: Literal["world", "tool"] = "world",
                 link: int | None = None) -> FloatArray:
        """Geometric Jacobian ``[J_v; J_w]`` of the TCP (or joint frame ``link``), (..., 6, n).

        ``frame="world"``: base-aligned (Pinocchio's LOCAL_WORLD_ALIGNED); ``"tool"``: in the
        TCP frame (LOCAL). See :func:`robotik.kinematics.jacobian`.

        Examples
        --------
        >>> r = SerialRobot.from_modified_dh([[0, 0, 0, 0], [0, 0.5, 0, 0]])
        >>> r.jacobian(np.zeros((10, 2))).shape
        (10, 6, 2)
        """
        return kinematics.jacobian(self.chain, q, frame=frame, link=link)

    def singularities(self, q: ArrayLike, *, tol: float = 1e-6,
                      method: Literal["auto", "rank"] = "auto", task: Any = None
                      ) -> list[kinematics.Singularity]:
        """The singularities at one configuration (empty list if regular).

        OPW arms report ``"wrist"``, ``"elbow"``, ``"shoulder"``; others ``"rank"``.
        ``method`` and ``task`` (the tool motions the arm is judged on, e.g. ``(0, 1)``
        for a planar 2R arm) are those of :func:`robotik.kinematics.singularities`.

        Examples
        --------
        >>> r = SerialRobot.from_modified_dh([[0, 0, 0, 0], [0, 0.5, 0, 0]])
        >>> r.singularities([0.0, 1.0])
        []

        Stretched, the planar 2R arm cannot move its tip along the arm (x here), although
        its full 6 x 2 Jacobian keeps rank 2:

        >>> tool = np.eye(4); tool[0, 3] = 0.4  # the tip 0.4 m beyond joint 2
        >>> arm = SerialRobot.from_modified_dh([[0, 0, 0, 0], [0, 0.5, 0, 0]], tool=tool)
        >>> arm.singularities([0.0, 0.0])
        []
        >>> [(s.kind, s.rank) for s in arm.singularities([0.0, 0.0], task=(0, 1))]
        [('rank', 1)]
        """
        return kinematics.singularities(self.chain, q, tol=tol, method=method, task=task)

    def manipulability(self, q: ArrayLike) -> FloatArray | float:
        """Yoshikawa's ``sqrt(det(J J^T))`` of the TCP Jacobian, shape (...).

        See :func:`robotik.kinematics.manipulability`.

        Examples
        --------
        >>> r = SerialRobot.from_modified_dh([[0, 0, 0, 0], [0, 0.5, 0, 0]])
        >>> r.manipulability(np.zeros((3, 2))).shape
        (3,)
        """
        return kinematics.manipulability(kinematics.jacobian(self.chain, q))

    def analytic_jacobian(self, q: ArrayLike, seq: str, *, extrinsic: bool,
                          tol: float = 1e-9) -> FloatArray:
        """Analytic Jacobian: rows ``[x, y, z, Euler-angle rates]_dot`` of the TCP, (..., 6, n).

        See :func:`robotik.kinematics.analytic_jacobian` (raises ``SingularityError`` at a
        gimbal lock of the chosen sequence).

        Examples
        --------
        >>> r = SerialRobot.from_modified_dh([[0, 0, 0, 0], [np.pi / 2, 0.5, 0, 0]])
        >>> r.analytic_jacobian([0.1, 0.2], "ZYX", extrinsic=False).shape
        (6, 2)
        """
        return kinematics.analytic_jacobian(self.chain, q, seq, extrinsic=extrinsic, tol=tol)

    def jacobian_derivative(self, q: ArrayLike, qd: ArrayLike, *,
                            frame: Literal["world", "tool"] = "world",
                            link: int | None = None) -> FloatArray:
        """Time derivative ``J_dot`` of the geometric Jacobian along ``qd``, (..., 6, n).

        ``J_dot @ qd`` is the bias term of ``x_dd = J qdd + J_dot qd``. See
        :func:`robotik.kinematics.jacobian_derivative`.

        Examples
        --------
        >>> r = SerialRobot.from_modified_dh([[0, 0, 0, 0], [0, 0.5, 0, 0]])
        >>> r.jacobian_derivative([0.0, 0.0], [1.0, 0.0]).shape
        (6, 2)
        """
        return kinematics.jacobian_derivative(self.chain, q, qd, frame=frame, link=link)

    def manipulability_ellipsoid(self, q: ArrayLike, *,
                                 part: Literal["linear", "angular"] = "linear",
                                 frame: Literal["world", "tool"] = "world"
                                 ) -> kinematics.ManipulabilityEllipsoid:
        """Velocity and force manipulability ellipsoids of the TCP at one configuration.

        See :func:`robotik.kinematics.manipulability_ellipsoid`; draw it with
        ``robotik.plotting.plot_ellipsoid``.

        Examples
        --------
        >>> r = SerialRobot.from_modified_dh([[0, 0, 0, 0], [0, 0.5, 0, 0]])
        >>> e = r.manipulability_ellipsoid([0.0, 1.0])
        >>> e.velocity_radii.shape
        (3,)
        """
        return kinematics.manipulability_ellipsoid(self.chain, q, part=part, frame=frame)

    # ------------------------------------------------------------ inverse kinematics
    def inverse_kinematics(self, T: ArrayLike, *, q_near: ArrayLike | None = None,
                           within_limits: bool = True, all_turns: bool = False,
                           strict: bool = False, singular_tol: float = 1e-6,
                           tol: float = 1e-9) -> kinematics.IKSolutions:
        """All analytic IK solutions (the 8 OPW configurations) of TCP poses ``T`` (..., 4, 4).

        Needs an OPW-shaped chain (``opw_parameters`` not None; else ValueError: use
        :func:`robotik.kinematics.solve_ik`).
        Returns an :class:`~robotik.kinematics.IKSolutions`; see
        :func:`robotik.kinematics.analytic_inverse_kinematics` for the arguments.

        Examples
        --------
        >>> from robotik.models import irb1100
        >>> r = irb1100()
        >>> r.inverse_kinematics(r.forward_kinematics(np.zeros(6))).q.shape
        (8, 6)
        """
        return kinematics.analytic_inverse_kinematics(
            self, T, q_near=q_near, within_limits=within_limits, all_turns=all_turns,
            strict=strict, singular_tol=singular_tol, tol=tol)

    # --- dynamics (robotik.dynamics) ---
    def inverse_dynamics(self, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, *,
                         f_tcp: ArrayLike | None = None,
                         gravity: ArrayLike = (0.0, 0.0, -9.81)) -> FloatArray:
        """Joint torques ``M qdd + V qd + F + G + J^T f`` (RNEA plus friction), (..., n).

        ``f_tcp`` (..., 6): the wrench [force; moment] the tool exerts on the environment,
        world-aligned at the TCP. See :func:`robotik.dynamics.inverse_dynamics`.

        Examples
        --------
        >>> r = SerialRobot.from_modified_dh([[0, 0, 0, 0]], masses=[1.0], coms=[[0.5, 0, 0]],
        ...                                  inertias=[np.zeros((3, 3))])
        >>> r.inverse_dynamics([0.0], [0.0], [2.0])  # m r^2 qdd
        array([0.5])
        """
        from robotik.dynamics import inverse_dynamics

        return inverse_dynamics(self.chain, q, qd, qdd, f_tcp=f_tcp, gravity=gravity)

    def mass_matrix(self, q: ArrayLike) -> FloatArray:
        """Joint-space mass matrix ``M(q)``, (..., n, n).

        See :func:`robotik.dynamics.mass_matrix`.
        """
        from robotik.dynamics import mass_matrix

        return mass_matrix(self.chain, q)

    def coriolis_matrix(self, q: ArrayLike, qd: ArrayLike) -> FloatArray:
        """Christoffel Coriolis matrix ``C(q, qd)`` (``M_dot - 2C`` skew), (..., n, n).

        See :func:`robotik.dynamics.coriolis_matrix`.
        """
        from robotik.dynamics import coriolis_matrix

        return coriolis_matrix(self.chain, q, qd)

    def velocity_torques(self, q: ArrayLike, qd: ArrayLike) -> FloatArray:
        """``V(q, qd) qd = C qd``, (..., n). See :func:`robotik.dynamics.velocity_torques`."""
        from robotik.dynamics import velocity_torques

        return velocity_torques(self.chain, q, qd)

    def gravity_torques(self, q: ArrayLike, *,
                        gravity: ArrayLike = (0.0, 0.0, -9.81)) -> FloatArray:
        """Gravity torques ``G(q)``, (..., n). See :func:`robotik.dynamics.gravity_torques`."""
        from robotik.dynamics import gravity_torques

        return gravity_torques(self.chain, q, gravity=gravity)

    def friction_torques(self, qd: ArrayLike) -> FloatArray:
        """Friction ``f_v qd + f_c sign(qd)``, (..., n).

        See :func:`robotik.dynamics.friction_torques`.
        """
        from robotik.dynamics import friction_torques

        return friction_torques(self.chain, qd)

    def tcp_force_torques(self, q: ArrayLike, f_tcp: ArrayLike) -> FloatArray:
        """``J(q)^T f`` for the TCP wrench f, (..., n).

        See :func:`robotik.dynamics.tcp_force_torques`.
        """
        from robotik.dynamics import tcp_force_torques

        return tcp_force_torques(self.chain, q, f_tcp)

    def forward_dynamics(self, q: ArrayLike, qd: ArrayLike, tau: ArrayLike, *,
                         f_tcp: ArrayLike | None = None,
                         gravity: ArrayLike = (0.0, 0.0, -9.81)) -> FloatArray:
        """Joint accelerations for given torques (Cholesky solve), (..., n).

        See :func:`robotik.dynamics.forward_dynamics`.
        """
        from robotik.dynamics import forward_dynamics

        return forward_dynamics(self.chain, q, qd, tau, f_tcp=f_tcp, gravity=gravity)

    def simulate(self, q0: ArrayLike, qd0: ArrayLike,
                 torque: ArrayLike | Callable[[float, FloatArray, FloatArray], ArrayLike] | Any,
                 t_span: tuple[float, float] | None = None, *, dt: float | None = None,
                 method: str = "rk4", gravity: ArrayLike = (0.0, 0.0, -9.81)
                 ) -> SimulationResult:
        """Simulate under drive torques (constant, sampled or ``torque(t, q, qd)``).

        Returns a :class:`robotik.dynamics.SimulationResult` (t, q, qd, qdd, tau, energy,
        stuck); ``t_span`` defaults to a controller's reference trajectory. See
        :func:`robotik.dynamics.simulate`.
        """
        from robotik.dynamics import simulate

        return simulate(self.chain, q0, qd0, torque, t_span, dt=dt, method=method,
                        gravity=gravity)

    def cartesian_dynamics(self, q: ArrayLike, qd: ArrayLike, *,
                           gravity: ArrayLike = (0.0, 0.0, -9.81)) -> CartesianDynamics:
        """Operational-space terms ``Lambda, mu, p`` with ``f = Lambda x_dd + mu + p``.

        See :func:`robotik.dynamics.cartesian_dynamics`; ``.torques(x_dd)`` gives joint
        torques for a desired TCP acceleration.
        """
        from robotik.dynamics import cartesian_dynamics

        return cartesian_dynamics(self.chain, q, qd, gravity=gravity)

    def with_friction(self, viscous: ArrayLike, coulomb: ArrayLike) -> SerialRobot:
        """A copy with other joint friction coefficients.

        See :func:`robotik.dynamics.with_friction`.
        """
        from robotik.dynamics import with_friction

        return self.replace(chain=with_friction(self.chain, viscous, coulomb))

    def with_payload(self, mass: float, com: ArrayLike = (0.0, 0.0, 0.0),
                     inertia: ArrayLike | None = None) -> SerialRobot:
        """A copy with a payload rigidly attached at the TCP (com, inertia in the TCP frame).

        See :func:`robotik.dynamics.with_payload`.
        """
        from robotik.dynamics import with_payload

        return self.replace(chain=with_payload(self.chain, mass, com, inertia))

    # ------------------------------------------------------------------------ display
    def __repr__(self) -> str:
        return _describe.robot_repr(self)

    def _repr_html_(self) -> str:
        return _describe.robot_html(self)


def _joint_names(joint_names: Sequence[str], n: int) -> tuple[str, ...]:
    """``n`` distinct, non-empty joint names as plain str (``joint1``, ... by default)."""
    if isinstance(joint_names, str):
        raise TypeError(f"Expected joint_names as a sequence of str, got {joint_names!r}")
    names = tuple(joint_names)
    if not names:
        return tuple(f"joint{i + 1}" for i in range(n))
    if len(names) != n:
        raise ValueError(f"Expected joint_names with {n} entries, got {len(names)}")
    for i, s in enumerate(names):
        if not isinstance(s, str):
            raise TypeError(f"Expected joint_names as str, got {type(s).__name__} {s!r} for "
                            f"joint {i + 1}")
        if not s:
            raise ValueError(f"Expected non-empty joint_names, got '' for joint {i + 1}")
    names = tuple(str(s) for s in names)  # plain str, also for numpy's str_
    repeated = sorted({s for s in names if names.count(s) > 1})
    if repeated:
        raise ValueError(f"Expected distinct joint_names, got {repeated} more than once")
    return names


def _same_dh_geometry(old: Chain, new: object) -> bool:
    """Whether ``new`` is a chain with the joint geometry that ``old``'s DH table describes."""
    if not isinstance(new, Chain) or new.n_joints != old.n_joints:
        return False
    return all(np.array_equal(getattr(old, key), getattr(new, key))
               for key in ("placements", "axes", "prismatic", "offsets", "flange"))


def _check_opw_parameters(chain: Chain, given: object, name: str) -> None:
    """Raise unless ``given`` are the OPW parameters derived from ``chain``."""
    if not isinstance(given, OPWParameters):
        raise TypeError(f"Expected opw_parameters to be OPWParameters or None, got "
                        f"{type(given).__name__}")
    if chain.n_joints != 6:
        raise ValueError(f"Expected a 6-joint robot for OPW parameters, got {chain.n_joints} "
                         f"joints in {name!r}: drop opw_parameters")
    geometry = chain.opw
    if geometry is None:
        raise ValueError(
            f"opw_parameters given for {name!r}, but its chain is not OPW-shaped (6 revolute "
            "joints, axes 2 and 3 parallel and perpendicular to axis 1, a spherical wrist): "
            "it has no analytic inverse kinematics; drop opw_parameters")
    derived = geometry.parameters
    lengths = ("a1", "a2", "b", "c1", "c2", "c3", "c4")
    same = (all(abs(getattr(given, k) - getattr(derived, k)) <= 1e-9 for k in lengths)
            and given.signs == derived.signs
            and all(abs(math.remainder(a - b, 2.0 * math.pi)) <= 1e-9
                    for a, b in zip(given.offsets, derived.offsets, strict=True)))
    if not same:
        raise ValueError(
            f"Expected opw_parameters that describe the chain of {name!r}, got {given}; the "
            f"chain's geometry gives {derived} (the same arm may have other, equivalent "
            "descriptions; robotik uses this one). Drop opw_parameters: robot.opw_parameters "
            "is derived from the chain")
