"""URDF front end: the serial chain between two links of a URDF file, as a joint chain.

Only the standard library's XML parser is used. Supported joint types: ``revolute``,
``continuous`` (revolute without position limits), ``prismatic`` and ``fixed``. ``floating``
and ``planar`` joints may appear elsewhere in the file (a mobile base, a loose object) but
not on the chain between ``base_link`` and ``tip_link``. ``<visual>`` geometry is kept
for viewers (``SerialRobot.visuals``, see ``robotik.robots._visuals``); collision
geometry, transmissions and Gazebo tags are ignored.

Conventions (URDF specification):

- ``<origin xyz rpy>``: ``T_parent_joint = Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll)``, i.e. the
  rpy angles are *extrinsic* x-y-z (the same as intrinsic z-y'-x'');
- the child link's frame is the joint frame after the joint's motion about / along
  ``<axis xyz>`` (default ``1 0 0``; normalised here);
- ``<inertial>``: mass, and the inertia tensor about the centre of mass in the frame
  ``<origin>`` of the inertial, given in the link frame.

Fixed joints are folded into the placements: a fixed joint between two movable joints goes
into the next placement, fixed joints after the last movable joint (up to ``tip_link``) form
the flange. Links rigidly attached to link i (through fixed joints only, in any branch) are
merged into body i; the fixed base and branches behind other movable joints (e.g. gripper
fingers) are ignored.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from robotik.kinematics._chain import Chain
from robotik.robots._visuals import visuals_from_urdf
from robotik.rotations import matrix_from_euler

__all__ = ["matrix_from_rpy", "robot_fields_from_urdf"]

FloatArray = NDArray[np.float64]
_MOVABLE = ("revolute", "continuous", "prismatic")
_OFF_CHAIN_ONLY = ("floating", "planar")  # valid URDF, allowed outside the chosen chain


def matrix_from_rpy(rpy: tuple[float, float, float]) -> FloatArray:
    """The URDF rotation of ``rpy = (roll, pitch, yaw)``: ``Rz(yaw) Ry(pitch) Rx(roll)``.

    URDF's rpy are extrinsic x-y-z Euler angles, so this is
    ``matrix_from_euler(rpy, "xyz", extrinsic=True)``.

    Examples
    --------
    >>> np.round(matrix_from_rpy((0.0, 0.0, np.pi / 2)), 6) + 0.0
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    return matrix_from_euler(rpy, "xyz", extrinsic=True)


@dataclass
class _Joint:
    name: str
    kind: str
    parent: str
    child: str
    origin: FloatArray
    axis: FloatArray
    lower: float = -math.inf
    upper: float = math.inf
    effort: float = math.inf
    velocity: float = math.inf
    damping: float = 0.0
    friction: float = 0.0


@dataclass
class _Inertial:
    mass: float
    com: FloatArray
    inertia: FloatArray  # about the COM, link axes


@dataclass
class _Tree:
    name: str
    links: dict[str, _Inertial | None] = field(default_factory=dict)
    joints: dict[str, _Joint] = field(default_factory=dict)  # by child link
    children: dict[str, list[_Joint]] = field(default_factory=dict)  # by parent link


def _numbers(text: str | None, count: int, where: str, default: str) -> list[float]:
    raw = default if text is None else text
    parts = raw.split()
    if len(parts) != count:
        raise ValueError(f"Expected {count} numbers in {where}, got {raw!r}")
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise ValueError(f"Malformed number in {where}: {raw!r}") from None
    if not all(math.isfinite(v) for v in values):
        raise ValueError(f"Expected finite numbers in {where}, got {raw!r}")
    return values


def _attr(elem: ET.Element | None, key: str, where: str, default: float, *,
          finite: bool = False) -> float:
    """A numeric attribute: never NaN, and finite when ``finite`` (limits may be inf)."""
    if elem is None or elem.get(key) is None:
        return default
    text = elem.get(key, "")
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f"Malformed number in {where} {key}: {text!r}") from None
    if math.isnan(value) or (finite and math.isinf(value)):
        raise ValueError(f"Expected a finite number in {where} {key}, got {text!r}")
    return value


def _origin(elem: ET.Element | None, where: str) -> FloatArray:
    T = np.eye(4)
    if elem is None:
        return T
    xyz = _numbers(elem.get("xyz"), 3, f"<origin xyz> of {where}", "0 0 0")
    rpy = _numbers(elem.get("rpy"), 3, f"<origin rpy> of {where}", "0 0 0")
    T[:3, :3] = matrix_from_rpy((rpy[0], rpy[1], rpy[2]))
    T[:3, 3] = xyz
    return T


def _parse_inertial(link: ET.Element, name: str) -> _Inertial | None:
    inertial = link.find("inertial")
    if inertial is None:
        return None
    where = f"<inertial> of link {name!r}"
    mass = _attr(inertial.find("mass"), "value", where + " <mass>", 0.0, finite=True)
    if mass < 0:
        raise ValueError(f"Expected a mass >= 0 in {where}, got {mass}")
    T = _origin(inertial.find("origin"), f"the inertial of link {name!r}")
    el = inertial.find("inertia")
    k = {key: _attr(el, key, where + " <inertia>", 0.0, finite=True)
         for key in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
    inertia = np.array([[k["ixx"], k["ixy"], k["ixz"]], [k["ixy"], k["iyy"], k["iyz"]],
                        [k["ixz"], k["iyz"], k["izz"]]])
    R = T[:3, :3]
    return _Inertial(mass, T[:3, 3].copy(), R @ inertia @ R.T)


def _parse_joint(elem: ET.Element) -> _Joint:
    name = elem.get("name", "")
    kind = elem.get("type", "")
    where = f"joint {name!r}"
    if kind not in (*_MOVABLE, "fixed", *_OFF_CHAIN_ONLY):
        raise ValueError(f"Unsupported joint type {kind!r} of {where}; expected revolute, "
                         "continuous, prismatic or fixed")
    parent, child = elem.find("parent"), elem.find("child")
    if parent is None or child is None or not parent.get("link") or not child.get("link"):
        raise ValueError(f"Expected <parent link> and <child link> in {where}")
    axis_elem = elem.find("axis")
    axis_text = axis_elem.get("xyz") if axis_elem is not None else None
    axis = np.array(_numbers(axis_text, 3, f"<axis xyz> of {where}", "1 0 0"), dtype=float)
    norm = float(np.linalg.norm(axis))
    if kind in _MOVABLE and norm < 1e-12:
        raise ValueError(f"Expected a non-zero <axis xyz> of {where}")
    joint = _Joint(name, kind, parent.get("link", ""), child.get("link", ""),
                   _origin(elem.find("origin"), where), axis / (norm or 1.0))
    limit, dynamics = elem.find("limit"), elem.find("dynamics")
    if kind != "continuous":
        joint.lower = _attr(limit, "lower", f"<limit> of {where}", -math.inf)
        joint.upper = _attr(limit, "upper", f"<limit> of {where}", math.inf)
    joint.effort = _attr(limit, "effort", f"<limit> of {where}", math.inf)
    joint.velocity = _attr(limit, "velocity", f"<limit> of {where}", math.inf)
    joint.damping = _attr(dynamics, "damping", f"<dynamics> of {where}", 0.0, finite=True)
    joint.friction = _attr(dynamics, "friction", f"<dynamics> of {where}", 0.0, finite=True)
    return joint


def _read_root(source: str | os.PathLike[str]) -> ET.Element:
    text = os.fspath(source)
    try:
        if text.lstrip().startswith("<"):
            root = ET.fromstring(text)
        else:
            path = Path(text)
            if not path.is_file():
                raise ValueError(f"Expected a URDF file or XML text, got no file {text!r}")
            root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise ValueError(f"Malformed URDF XML: {exc}") from None
    if root.tag != "robot":
        raise ValueError(f"Expected a URDF <robot> element, got <{root.tag}>")
    return root


def _parse(source: str | os.PathLike[str]) -> _Tree:
    root = _read_root(source)
    tree = _Tree(name=root.get("name", "robot"))
    for link in root.findall("link"):
        name = link.get("name")
        if not name:
            raise ValueError("Expected every <link> to have a name")
        tree.links[name] = _parse_inertial(link, name)
    for elem in root.findall("joint"):
        joint = _parse_joint(elem)
        for role, link_name in (("parent", joint.parent), ("child", joint.child)):
            if link_name not in tree.links:
                raise ValueError(f"Joint {joint.name!r} refers to a missing {role} link "
                                 f"{link_name!r}")
        if joint.child in tree.joints:
            raise ValueError(f"URDF is not a tree: link {joint.child!r} is the child of joints "
                             f"{tree.joints[joint.child].name!r} and {joint.name!r}")
        tree.joints[joint.child] = joint
        tree.children.setdefault(joint.parent, []).append(joint)
    return tree


def _movable_below(tree: _Tree, link: str) -> list[list[_Joint]]:
    """All joint paths from ``link`` to the leaves below it."""
    kids = tree.children.get(link, [])
    if not kids:
        return [[]]
    return [[j, *rest] for j in kids for rest in _movable_below(tree, j.child)]


def _find_path(tree: _Tree, base: str, tip: str | None) -> tuple[list[_Joint], str]:
    if tip is not None:
        path: list[_Joint] = []
        link = tip
        while link != base:
            if link not in tree.joints or len(path) > len(tree.joints):  # root, or a cycle
                raise ValueError(f"URDF has no serial chain from base_link {base!r} to "
                                 f"tip_link {tip!r}: {tip!r} is not below {base!r}")
            joint = tree.joints[link]
            path.append(joint)
            link = joint.parent
        return path[::-1], tip
    # no tip: the branch with the most movable joints, if that is unique
    paths = _movable_below(tree, base)
    movable = [[j for j in p if j.kind in _MOVABLE] for p in paths]
    most = max(len(m) for m in movable)
    best = {tuple(j.name for j in m) for m in movable if len(m) == most}
    if most == 0:
        raise ValueError(f"URDF has no movable joint below base_link {base!r}")
    if len(best) > 1:
        names = sorted(" -> ".join(b) for b in best)
        raise ValueError(f"URDF is not a serial chain below base_link {base!r}: it branches "
                         f"into {names}; choose the chain with tip_link")
    for p, m in zip(paths, movable, strict=True):
        if len(m) == most:
            last = p.index(m[-1])
            return p[: last + 1], p[last].child
    raise AssertionError("unreachable")  # pragma: no cover


def _body_links(tree: _Tree, link: str, T: FloatArray) -> list[tuple[str, FloatArray]]:
    """``link`` and every link rigidly attached to it, with ``T_link_<that link>``."""
    out = [(link, T)]
    for joint in tree.children.get(link, []):
        if joint.kind == "fixed":
            out.extend(_body_links(tree, joint.child, T @ joint.origin))
    return out


def _merge(parts: list[tuple[_Inertial, FloatArray]]) -> tuple[float, FloatArray, FloatArray]:
    """Mass, COM and inertia about the COM of rigidly joined parts (parallel-axis theorem)."""
    mass = sum(p.mass for p, _ in parts)
    if mass <= 0:
        return 0.0, np.zeros(3), np.zeros((3, 3))
    coms = [T[:3, :3] @ p.com + T[:3, 3] for p, T in parts]
    com = np.sum([p.mass * c for (p, _), c in zip(parts, coms, strict=True)], axis=0) / mass
    inertia = np.zeros((3, 3))
    for (p, T), c in zip(parts, coms, strict=True):
        R = T[:3, :3]
        r = c - com
        inertia += R @ p.inertia @ R.T + p.mass * (float(r @ r) * np.eye(3) - np.outer(r, r))
    return float(mass), com, inertia


def robot_fields_from_urdf(source: str | os.PathLike[str], *, base_link: str | None = None,
                           tip_link: str | None = None) -> dict[str, Any]:
    """The :class:`~robotik.robots.SerialRobot` fields of a URDF chain (constructor helper)."""
    tree = _parse(source)
    roots = [name for name in tree.links if name not in tree.joints]
    if base_link is None:
        if len(roots) != 1:
            raise ValueError(f"URDF has {len(roots)} root links {roots}; choose base_link")
        base_link = roots[0]
    for role, name in (("base_link", base_link), ("tip_link", tip_link)):
        if name is not None and name not in tree.links:
            raise ValueError(f"URDF {tree.name!r} has no link {name!r} ({role})")
    path, tip = _find_path(tree, base_link, tip_link)
    for joint in path:
        if joint.kind in _OFF_CHAIN_ONLY:
            raise ValueError(f"Unsupported joint type {joint.kind!r} of joint {joint.name!r} "
                             f"between {base_link!r} and {tip!r}; expected revolute, "
                             "continuous, prismatic or fixed (choose a base_link below it)")
    movable = [j for j in path if j.kind in _MOVABLE]
    if not movable:
        raise ValueError(f"URDF has no movable joint between {base_link!r} and {tip!r}")
    placements, pending = [], np.eye(4)
    for joint in path:
        pending = pending @ joint.origin
        if joint.kind in _MOVABLE:
            placements.append(pending)
            pending = np.eye(4)
    flange = pending
    masses, coms, inertias = [], [], []
    for joint in movable:
        # body i: the child link of joint i and everything fixed to it (fixed joints only,
        # so the walk stops at the next movable joint)
        parts = [(inertial, T) for name, T in _body_links(tree, joint.child, np.eye(4))
                 if (inertial := tree.links[name]) is not None]
        m, c, inertia = _merge(parts)
        masses.append(m)
        coms.append(c)
        inertias.append(inertia)
    chain = Chain(placements=np.array(placements), axes=np.array([j.axis for j in movable]),
                  prismatic=np.array([j.kind == "prismatic" for j in movable]), flange=flange,
                  masses=np.array(masses), coms=np.array(coms), inertias=np.array(inertias),
                  viscous=np.array([j.damping for j in movable]),
                  coulomb=np.array([j.friction for j in movable]),
                  names=[j.child for j in movable])  # messages name the URDF links
    bodies = [_body_links(tree, name, np.eye(4)) for name in (base_link,
                                                                *(j.child for j in movable))]
    visuals = visuals_from_urdf(source, _read_root(source), bodies, _origin)
    return {"chain": chain, "name": tree.name, "joint_names": tuple(j.name for j in movable),
            "lower": np.array([j.lower for j in movable]),
            "upper": np.array([j.upper for j in movable]),
            "velocity_limits": np.array([j.velocity for j in movable]),
            "effort_limits": np.array([j.effort for j in movable]), "visuals": visuals}
