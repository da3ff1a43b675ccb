"""Denavit-Hartenberg front ends: the DH transforms and DH tables turned into a joint chain.

Two conventions are supported (radians and metres throughout):

- **modified DH** (Craig; the formula sheet's form), row ``i`` = ``(alpha_{i-1}, a_{i-1},
  theta_i, d_i)`` and ``T_{i-1}_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)``;
- **standard DH** (Denavit-Hartenberg 1955, Spong), row ``i`` = ``(theta_i, d_i, a_i,
  alpha_i)`` and ``T_{i-1}_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)``.

Both build the same general :class:`~robotik.kinematics.Chain` (a fixed placement per joint,
then the joint's motion about / along its local z axis), so forward kinematics, Jacobians and
dynamics exist once.

Joint frames vs DH frames
-------------------------
The chain's *joint frame* i is the frame in which joint i moves (about its z axis).

- Modified DH: joint frame i **is** DH frame i (the sheet's frame i sits on axis i).
  For a revolute joint the placement is ``Rx(alpha_{i-1}) Tx(a_{i-1}) Tz(d_i)`` and the
  motion ``Rz(q_i + theta_i)`` (``Rz`` and ``Tz`` commute); for a prismatic joint the
  placement is ``Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i)`` and the motion
  ``Tz(q_i + d_i)``. The flange is the identity.
- Standard DH: joint i moves about ``z_{i-1}``, so joint frame i is DH frame i-1 *turned by
  the joint*: ``J_i = F_{i-1} Rz(q_i + theta_i)`` (revolute) or
  ``J_i = F_{i-1} Rz(theta_i) Tz(q_i + d_i)`` (prismatic). With the fixed part of row i,
  ``post_i = Tz(d_i) Tx(a_i) Rx(alpha_i)`` (revolute) or ``Tx(a_i) Rx(alpha_i)``
  (prismatic), and ``pre_i = I`` (revolute) or ``Rz(theta_i)`` (prismatic), the placements are
  ``placement_1 = pre_1``, ``placement_i = post_{i-1} pre_i`` and the flange is ``post_n``:
  the flange is DH frame n.

Inertials (mass, centre of mass, inertia about the COM) are given per link in that link's
*DH frame* i, as textbooks and robot vendors publish them. For modified DH this is the joint
frame; for standard DH they are re-expressed in joint frame i with ``post_i``
(``c_J = post_i c_F``, ``I_J = R I_F R^T`` with ``R`` the rotation of ``post_i``). Given
masses without centres of mass, each centre of mass is the origin of DH frame i.
"""

from __future__ import annotations

import html
import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._validation import check_array
from robotik.errors import DegreesWarning
from robotik.kinematics import Chain

__all__ = [
    "DHTable",
    "chain_from_dh",
    "dh_mismatch",
    "dh_modified",
    "dh_standard",
    "parse_joint_types",
    "robot_fields_from_dh",
]

FloatArray = NDArray[np.float64]


def dh_modified(alpha_prev: ArrayLike, a_prev: ArrayLike, theta: ArrayLike,
                d: ArrayLike) -> FloatArray:
    """The modified (Craig) DH transform ``T_{i-1}_i``, batched.

    Parameters
    ----------
    alpha_prev : array_like, shape (...)
        Twist ``alpha_{i-1}`` (rad): angle from ``Z_{i-1}`` to ``Z_i`` about ``X_{i-1}``.
    a_prev : array_like, shape (...)
        Link length ``a_{i-1}`` (m): distance from ``Z_{i-1}`` to ``Z_i`` along ``X_{i-1}``.
    theta : array_like, shape (...)
        Joint angle ``theta_i`` (rad): angle from ``X_{i-1}`` to ``X_i`` about ``Z_i``.
    d : array_like, shape (...)
        Link offset ``d_i`` (m): distance from ``X_{i-1}`` to ``X_i`` along ``Z_i``.
        The four arguments broadcast against each other.

    Returns
    -------
    T : ndarray, shape (..., 4, 4)
        ``T_{i-1}_i``, mapping points in frame i to frame i-1.

    Raises
    ------
    ValueError
        If an argument is not numeric, not finite, or the shapes do not broadcast.

    Notes
    -----
    The formula sheet's transform (chapter Denavit-Hartenberg Parameter):

    .. math::

        T_i = T_{rot}(X, \\alpha_{i-1}) T_{trans}(X, a_{i-1}) T_{rot}(Z, \\theta_i)
              T_{trans}(Z, d_i) =
        \\begin{bmatrix}
        c\\theta_i & -s\\theta_i & 0 & a_{i-1} \\\\
        c\\alpha_{i-1} s\\theta_i & c\\alpha_{i-1} c\\theta_i & -s\\alpha_{i-1}
            & -d_i s\\alpha_{i-1} \\\\
        s\\alpha_{i-1} s\\theta_i & s\\alpha_{i-1} c\\theta_i & c\\alpha_{i-1}
            & d_i c\\alpha_{i-1} \\\\
        0 & 0 & 0 & 1 \\end{bmatrix}

    Erratum: the sheet writes the last factor as :math:`T_{trans}(X, d_i)`; it is
    :math:`T_{trans}(Z, d_i)`. The sheet's printed 4x4 matrix is correct and is what this
    function returns.

    References
    ----------
    J. J. Craig, *Introduction to Robotics*, 3rd ed., section 3.4 (eq. 3.6).

    Examples
    --------
    >>> T = dh_modified(np.pi / 2, 0.1, 0.0, 0.2)
    >>> np.round(T, 4)
    array([[ 1. , -0. ,  0. ,  0.1],
           [ 0. ,  0. , -1. , -0.2],
           [ 0. ,  1. ,  0. ,  0. ],
           [ 0. ,  0. ,  0. ,  1. ]])
    >>> dh_modified(0.0, 0.0, np.zeros(5), 0.0).shape
    (5, 4, 4)
    """
    al, a, th, dd = _broadcast(("alpha_prev", alpha_prev), ("a_prev", a_prev),
                               ("theta", theta), ("d", d))
    ca, sa, ct, st = np.cos(al), np.sin(al), np.cos(th), np.sin(th)
    T = np.zeros((*al.shape, 4, 4))
    T[..., 0, 0], T[..., 0, 1], T[..., 0, 3] = ct, -st, a
    T[..., 1, 0], T[..., 1, 1], T[..., 1, 2], T[..., 1, 3] = ca * st, ca * ct, -sa, -sa * dd
    T[..., 2, 0], T[..., 2, 1], T[..., 2, 2], T[..., 2, 3] = sa * st, sa * ct, ca, ca * dd
    T[..., 3, 3] = 1.0
    return T


def dh_standard(theta: ArrayLike, d: ArrayLike, a: ArrayLike, alpha: ArrayLike) -> FloatArray:
    """The standard DH transform ``T_{i-1}_i = Rz(theta) Tz(d) Tx(a) Rx(alpha)``, batched.

    Parameters
    ----------
    theta : array_like, shape (...)
        Joint angle ``theta_i`` (rad) about ``Z_{i-1}``.
    d : array_like, shape (...)
        Offset ``d_i`` (m) along ``Z_{i-1}``.
    a : array_like, shape (...)
        Link length ``a_i`` (m) along ``X_i``.
    alpha : array_like, shape (...)
        Twist ``alpha_i`` (rad) about ``X_i``. The arguments broadcast.

    Returns
    -------
    T : ndarray, shape (..., 4, 4)
        ``T_{i-1}_i``.

    Raises
    ------
    ValueError
        If an argument is not numeric, not finite, or the shapes do not broadcast.

    Notes
    -----
    .. math::

        T_{i-1,i} = \\begin{bmatrix}
        c\\theta_i & -s\\theta_i c\\alpha_i & s\\theta_i s\\alpha_i & a_i c\\theta_i \\\\
        s\\theta_i & c\\theta_i c\\alpha_i & -c\\theta_i s\\alpha_i & a_i s\\theta_i \\\\
        0 & s\\alpha_i & c\\alpha_i & d_i \\\\
        0 & 0 & 0 & 1 \\end{bmatrix}

    References
    ----------
    M. W. Spong, S. Hutchinson, M. Vidyasagar, *Robot Modeling and Control*, section 3.2.

    Examples
    --------
    >>> T = dh_standard(np.pi / 2, 0.3, 0.1, 0.0)
    >>> np.round(T[:3, 3], 4)
    array([0. , 0.1, 0.3])
    """
    th, dd, a_, al = _broadcast(("theta", theta), ("d", d), ("a", a), ("alpha", alpha))
    ca, sa, ct, st = np.cos(al), np.sin(al), np.cos(th), np.sin(th)
    T = np.zeros((*th.shape, 4, 4))
    T[..., 0, 0], T[..., 0, 1], T[..., 0, 2], T[..., 0, 3] = ct, -st * ca, st * sa, a_ * ct
    T[..., 1, 0], T[..., 1, 1], T[..., 1, 2], T[..., 1, 3] = st, ct * ca, -ct * sa, a_ * st
    T[..., 2, 1], T[..., 2, 2], T[..., 2, 3] = sa, ca, dd
    T[..., 3, 3] = 1.0
    return T


def _broadcast(*named: tuple[str, ArrayLike]) -> list[FloatArray]:
    arrays = [check_array(value, name) for name, value in named]
    try:
        return list(np.broadcast_arrays(*arrays))
    except ValueError as exc:
        shapes = ", ".join(f"{n} {a.shape}" for (n, _), a in zip(named, arrays, strict=True))
        raise ValueError(f"Expected DH parameters that broadcast, got shapes {shapes}") from exc


# ----------------------------------------------------------------------------- DH tables
_COLUMNS = {
    "modified": ("alpha_{i-1}", "a_{i-1}", "theta_i", "d_i"),
    "standard": ("theta_i", "d_i", "a_i", "alpha_i"),
}
_ANGLE_COLUMNS = {"modified": (0, 2), "standard": (0, 3)}


@dataclass(frozen=True, eq=False)
class DHTable:
    """A DH table as given by the user (for ``repr`` and teaching; the chain does the work).

    Attributes
    ----------
    convention : {"modified", "standard"}
        Which DH convention the rows follow.
    rows : ndarray, shape (n, 4)
        ``(alpha_{i-1}, a_{i-1}, theta_i, d_i)`` (modified) or ``(theta_i, d_i, a_i, alpha_i)``
        (standard); angles in rad, lengths in m. ``theta_i`` (revolute) or ``d_i``
        (prismatic) is the joint's offset.
    joint_types : str
        ``"R"`` or ``"P"`` per joint.

    Examples
    --------
    >>> t = DHTable("modified", [[0, 0, 0, 0.3], [np.pi / 2, 0, 0, 0]], "RR")
    >>> print(t.format())
     i  alpha_{i-1} [deg]  a_{i-1} [m]  theta_i [deg]  d_i [m]  joint
     1                  0            0             q1      0.3  R
     2                 90            0             q2        0  R
    """

    convention: str
    rows: FloatArray
    joint_types: str

    def __post_init__(self) -> None:
        if self.convention not in _COLUMNS:
            raise ValueError(
                f"Expected convention 'modified' or 'standard', got {self.convention!r}")
        rows = check_array(self.rows, "rows", (None, 4), batch=False, what="DH table")
        rows = rows.copy()
        rows.setflags(write=False)
        object.__setattr__(self, "rows", rows)
        object.__setattr__(self, "joint_types", parse_joint_types(self.joint_types, len(rows)))

    @property
    def n_joints(self) -> int:
        """Number of rows (joints)."""
        return int(self.rows.shape[0])

    def _cells(self) -> tuple[list[str], list[list[str]]]:
        names = _COLUMNS[self.convention]
        angles = _ANGLE_COLUMNS[self.convention]
        header = ["i", *(f"{c} [{'deg' if k in angles else 'm'}]" for k, c in enumerate(names)),
                  "joint"]
        theta_col, d_col = (2, 3) if self.convention == "modified" else (0, 1)
        body = []
        for i, (row, jt) in enumerate(zip(self.rows, self.joint_types, strict=True)):
            cells = [str(i + 1)]
            for k, value in enumerate(row):
                shown = float(np.rad2deg(value)) if k in angles else float(value)
                text = f"{shown:.6g}" if abs(shown) > 1e-12 else "0"
                if (k == theta_col and jt == "R") or (k == d_col and jt == "P"):
                    sign = "-" if text.startswith("-") else "+"
                    text = f"q{i + 1}" if text == "0" else f"q{i + 1} {sign} {text.lstrip('-')}"
                cells.append(text)
            cells.append(jt)
            body.append(cells)
        return header, body

    def format(self) -> str:
        """The table as aligned plain text (angles in degrees)."""
        header, body = self._cells()
        widths = [max(len(r[k]) for r in [header, *body]) for k in range(len(header))]
        lines = []
        for r in [header, *body]:
            cells = [c.rjust(w) for c, w in zip(r[:-1], widths, strict=False)]
            lines.append(" " + "  ".join([*cells, r[-1]]).rstrip())
        return "\n".join(lines)

    def to_html(self) -> str:
        """The table as an HTML ``<table>`` (angles in degrees)."""
        header, body = self._cells()
        head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
        rows = "".join("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in r) + "</tr>"
                       for r in body)
        return (f"<table><caption>{self.convention} DH</caption>"
                f"<thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table>")


def parse_joint_types(joint_types: str | Sequence[str] | None, n: int) -> str:
    """Normalise joint types to a string of ``"R"``/``"P"`` of length ``n``.

    ``joint_types`` is a string (``"RRPR"``, any case) or a sequence of one-letter strings
    (``["R", "R", "P", "R"]``); ``None`` means all revolute.

    Raises
    ------
    ValueError
        Unless there are exactly ``n`` letters R or P (one per joint).

    Examples
    --------
    >>> parse_joint_types("rrpr", 4)
    'RRPR'
    >>> parse_joint_types(None, 2)
    'RR'
    """
    if joint_types is None:
        return "R" * n
    items = (list(joint_types) if isinstance(joint_types, str | Sequence | np.ndarray)
             else None)
    if items is None or any(not isinstance(t, str) or len(t) != 1 for t in items):
        raise ValueError(
            f"Expected joint_types as a string of {n} letters R (revolute) or P (prismatic), "
            f"or a sequence of {n} such letters, got {joint_types!r}")
    text = "".join(items).upper()
    if len(text) != n or any(t not in "RP" for t in text):
        raise ValueError(
            f"Expected joint_types with {n} letters R (revolute) or P (prismatic), "
            f"got {joint_types!r}")
    return text


# ----------------------------------------------------------------------------- chains
def chain_from_dh(
    table: DHTable,
    *,
    base: ArrayLike | None = None,
    tool: ArrayLike | None = None,
    masses: ArrayLike | None = None,
    coms: ArrayLike | None = None,
    inertias: ArrayLike | None = None,
    viscous: ArrayLike | None = None,
    coulomb: ArrayLike | None = None,
    **limits_and_names: Any,
) -> Chain:
    """Build the general joint chain of a DH table (see the module docstring).

    ``limits_and_names``: the joint limits (``lower``, ``upper``, ``velocity_limits``,
    ``effort_limits``) and the joint ``names`` for messages, passed on to
    :class:`~robotik.kinematics.Chain`.

    Parameters
    ----------
    table : DHTable
        The rows, their convention and the joint types.
    base, tool : array_like, shape (4, 4), optional
        ``T_world_link0`` and ``T_flange_TCP`` (identity by default; DH has neither).
    masses : array_like, shape (n,), optional
        Link masses in kg.
    coms : array_like, shape (n, 3), optional
        Centre of mass of link i in DH frame i (m); the origin of DH frame i by default.
    inertias : array_like, shape (n, 3, 3), optional
        Inertia tensor of link i about its centre of mass, axes of DH frame i (kg m^2).
    viscous, coulomb : array_like, shape (n,), optional
        Joint friction coefficients (N m s/rad and N m, or N s/m and N).

    Returns
    -------
    Chain
        Placements, z axes, joint types, offsets, flange and the inertials in joint frames.

    Examples
    --------
    >>> t = DHTable("standard", [[0, 0, 0.5, 0], [0, 0, 0.3, 0]], "RR")
    >>> c = chain_from_dh(t)
    >>> np.round(c.flange[:3, 3], 3)   # DH frame 2 seen from joint frame 2
    array([0.3, 0. , 0. ])
    """
    n = table.n_joints
    placements, prismatic, offsets, flange, post = _dh_geometry(table)
    coms_a = None if coms is None else check_array(coms, "coms", (n, 3), batch=False)
    if coms_a is None and masses is not None:
        # no coms: each link's centre of mass is the origin of its DH frame i, which for
        # standard DH is not the joint frame's origin (it is moved there with post_i below)
        coms_a = np.zeros((n, 3))
    inertias_a = None if inertias is None else check_array(
        inertias, "inertias", (n, 3, 3), batch=False)
    if coms_a is not None:
        coms_a = np.einsum("nij,nj->ni", post[:, :3, :3], coms_a) + post[:, :3, 3]
    if inertias_a is not None:
        R = post[:, :3, :3]
        inertias_a = R @ inertias_a @ np.swapaxes(R, -1, -2)
    # Chain converts and checks the array_like arguments (None = its default), naming the
    # joint or link in its messages
    arrays: dict[str, Any] = {
        "placements": placements, "axes": np.tile([0.0, 0.0, 1.0], (n, 1)),
        "prismatic": prismatic, "offsets": offsets, "flange": flange, "base": base,
        "tool": tool, "masses": masses, "coms": coms_a, "inertias": inertias_a,
        "viscous": viscous, "coulomb": coulomb, **limits_and_names}
    return Chain(**arrays)


def _dh_geometry(table: DHTable) -> tuple[FloatArray, NDArray[np.bool_], FloatArray,
                                           FloatArray, FloatArray]:
    """The joint geometry of a DH table: placements, prismatic flags, offsets, flange, and
    ``post`` (DH frame i in joint frame i, shape (n, 4, 4); see the module docstring)."""
    n = table.n_joints
    prismatic = np.array([t == "P" for t in table.joint_types], dtype=bool)
    zeros = np.zeros(n)
    if table.convention == "modified":
        alpha_prev, a_prev, theta, d = table.rows.T
        # the joint's own parameter (theta_i or d_i) becomes its offset, the rest is fixed
        placements = dh_modified(alpha_prev, a_prev, np.where(prismatic, theta, 0.0),
                                 np.where(prismatic, 0.0, d))
        post = np.broadcast_to(np.eye(4), (n, 4, 4))
        flange = np.eye(4)
    else:
        theta, d, a, alpha = table.rows.T
        post = dh_standard(zeros, np.where(prismatic, 0.0, d), a, alpha)
        pre = dh_standard(np.where(prismatic, theta, 0.0), zeros, zeros, zeros)
        placements = pre.copy()
        placements[1:] = post[:-1] @ pre[1:]
        flange = post[-1] if n else np.eye(4)
    return placements, prismatic, np.where(prismatic, d, theta), flange, post


def dh_mismatch(table: DHTable, chain: Chain, atol: float = 1e-12) -> str | None:
    """What of ``chain``'s joint geometry ``table`` does not describe, or None if it does.

    Compared: placements, axes (z), joint types, offsets and flange (base, tool, inertials,
    friction and limits are not part of a DH table), entry by entry within ``atol``.

    Examples
    --------
    >>> t = DHTable("modified", [[0, 0, 0, 0.3]], "R")
    >>> dh_mismatch(t, chain_from_dh(t)) is None
    True
    >>> dh_mismatch(DHTable("modified", [[0, 0, 0, 0.5]], "R"), chain_from_dh(t))
    'placements (by up to 0.2)'
    """
    if table.n_joints != chain.n_joints:
        return f"the number of joints ({table.n_joints} rows for {chain.n_joints} joints)"
    placements, prismatic, offsets, flange, _ = _dh_geometry(table)
    expected = {"prismatic": prismatic, "placements": placements,
                "axes": np.tile([0.0, 0.0, 1.0], (table.n_joints, 1)), "offsets": offsets,
                "flange": flange}
    for key, value in expected.items():
        actual = getattr(chain, key)
        if key == "prismatic":
            if not np.array_equal(actual, value):
                kinds = "".join("P" if p else "R" for p in actual)
                return f"the joint types ({table.joint_types} for {kinds})"
            continue
        diff = float(np.max(np.abs(actual - value), initial=0.0))
        if diff > atol:
            return f"{key} (by up to {diff:.3g})"
    return None


def robot_fields_from_dh(
    convention: str,
    rows: ArrayLike,
    *,
    joint_types: str | Sequence[str] | None = None,
    name: str = "robot",
    joint_names: Sequence[str] = (),
    lower: ArrayLike | None = None,
    upper: ArrayLike | None = None,
    velocity_limits: ArrayLike | None = None,
    effort_limits: ArrayLike | None = None,
    base: ArrayLike | None = None,
    tool: ArrayLike | None = None,
    masses: ArrayLike | None = None,
    coms: ArrayLike | None = None,
    inertias: ArrayLike | None = None,
    viscous: ArrayLike | None = None,
    coulomb: ArrayLike | None = None,
    opw_parameters: object = None,
) -> dict[str, Any]:
    """The :class:`~robotik.robots.SerialRobot` fields of a DH table (constructor helper)."""
    if isinstance(joint_names, str):
        raise TypeError(f"Expected joint_names as a sequence of str, got {joint_names!r}")
    table_rows = check_array(rows, "rows", (None, 4), batch=False, what="DH table")
    table = DHTable(convention, table_rows, parse_joint_types(joint_types, len(table_rows)))
    _warn_if_degrees(table)
    names = tuple(joint_names) or tuple(f"joint{i + 1}" for i in range(table.n_joints))
    chain = chain_from_dh(table, base=base, tool=tool, masses=masses, coms=coms,
                          inertias=inertias, viscous=viscous, coulomb=coulomb, lower=lower,
                          upper=upper, velocity_limits=velocity_limits,
                          effort_limits=effort_limits, names=names)
    # the position limits are on the chain already (it checked them: a limit in degrees warns
    # there); given to SerialRobot too, the same values do not warn again
    return {"chain": chain, "name": name, "joint_names": tuple(joint_names), "dh": table,
            "lower": lower, "upper": upper, "opw_parameters": opw_parameters}


def _warn_if_degrees(table: DHTable) -> None:
    """Warn (:class:`~robotik.errors.DegreesWarning`) if an angle column of the table holds
    a value larger than 2 pi: a DH angle (twist or offset) given in degrees by mistake.

    The warning points at the caller of ``SerialRobot.from_modified_dh`` /
    ``from_standard_dh``.
    """
    names = _COLUMNS[table.convention]
    big = [(i, k) for k in _ANGLE_COLUMNS[table.convention]
           for i in range(table.n_joints) if abs(float(table.rows[i, k])) > 2.0 * math.pi]
    if not big:
        return
    what = ", ".join(f"{names[k]} = {table.rows[i, k]:.4g} in row {i + 1}"
                     for i, k in sorted(big)[:3])
    warnings.warn(f"rows: {what} looks like degrees (larger than 2 pi = 6.283); DH angles "
                  f"are in radians: pass np.radians of the angle columns", DegreesWarning,
                  stacklevel=4)
