"""The ``<visual>`` geometry of a URDF chain, kept on the robot for viewers.

Kinematics and dynamics never look at it. Each :class:`LinkVisual` names the body it is
rigidly attached to (0: the base link, ``i``: the child link of movable joint ``i``, with
the links fixed to it) and its pose in that body's joint frame, so a viewer places it with
``robot.link_frames(q)[body] @ visual.origin``. Mesh file names are kept as written
(``package://...``, relative or absolute paths, ``file://`` URIs) together with the URDF's
directory; resolving and loading them is the viewer's job (no file is opened here).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["LinkVisual", "visuals_from_urdf"]

FloatArray = NDArray[np.float64]


def _ro(a: Any) -> FloatArray:
    arr = np.array(a, dtype=np.float64, copy=True)
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True)
class LinkVisual:
    """One ``<visual>`` element of a URDF link.

    Attributes
    ----------
    body : int
        The body it moves with: 0 for the base link (and links fixed to it), ``i`` for the
        child link of movable joint ``i`` (and links fixed to it), i.e. the index into
        ``robot.link_frames(q)``.
    link : str
        The URDF link it belongs to.
    origin : ndarray, shape (4, 4)
        ``T_body_visual``: the visual's ``<origin>`` in the body's joint frame.
    geometry : {"mesh", "box", "cylinder", "sphere"}
    filename : str
        The mesh file as written in the URDF (``""`` for the primitives).
    size : ndarray
        Mesh: ``scale`` (3,); box: edge lengths (3,); cylinder: ``(radius, length)`` (its
        axis is z); sphere: ``(radius,)``; all in m.
    rgba : ndarray, shape (4,), or None
        The ``<material><color rgba>`` (inline or by name), None if the URDF gives none.
    urdf_dir : str
        Directory of the URDF file that relative mesh paths start from ("" for XML text).
    """

    body: int
    link: str
    origin: FloatArray = field(repr=False)
    geometry: str
    filename: str = ""
    size: FloatArray = field(default_factory=lambda: _ro(np.ones(3)))
    rgba: FloatArray | None = None
    urdf_dir: str = ""


def _floats(text: str | None, count: int, default: str) -> list[float]:
    parts = (default if text is None else text).split()
    if len(parts) != count:
        raise ValueError(f"Expected {count} numbers in a URDF <visual>, got {text!r}")
    try:
        return [float(p) for p in parts]
    except ValueError:
        raise ValueError(f"Malformed number in a URDF <visual>: {text!r}") from None


def _colours(root: Any) -> dict[str, FloatArray]:
    named = {}
    for material in root.findall("material"):
        colour = material.find("color")
        if material.get("name") and colour is not None:
            named[material.get("name", "")] = _ro(_floats(colour.get("rgba"), 4, "1 1 1 1"))
    return named


def _visual(elem: Any, body: int, link: str, T_body_link: FloatArray, urdf_dir: str,
            named: dict[str, FloatArray], origin_of: Any) -> LinkVisual | None:
    geometry = elem.find("geometry")
    if geometry is None or len(geometry) == 0:
        return None
    shape = geometry[0]
    origin = _ro(T_body_link @ origin_of(elem.find("origin"), f"a visual of link {link!r}"))
    rgba = None
    material = elem.find("material")
    if material is not None:
        colour = material.find("color")
        if colour is not None:
            rgba = _ro(_floats(colour.get("rgba"), 4, "1 1 1 1"))
        else:
            rgba = named.get(material.get("name", ""))
    if shape.tag == "mesh":
        size = _ro(_floats(shape.get("scale"), 3, "1 1 1"))
        return LinkVisual(body, link, origin, "mesh", shape.get("filename", ""), size, rgba,
                          urdf_dir)
    if shape.tag == "box":
        size = _ro(_floats(shape.get("size"), 3, "0 0 0"))
    elif shape.tag == "cylinder":
        size = _ro([float(shape.get("radius", "0")), float(shape.get("length", "0"))])
    elif shape.tag == "sphere":
        size = _ro([float(shape.get("radius", "0"))])
    else:
        return None  # unknown geometry: nothing to draw
    return LinkVisual(body, link, origin, shape.tag, "", size, rgba, urdf_dir)


def visuals_from_urdf(source: str | os.PathLike[str], root: Any, bodies: list[Any],
                      origin_of: Any) -> tuple[LinkVisual, ...]:
    """The visuals of the chain's bodies.

    Parameters
    ----------
    source : str or path-like
        The URDF file or XML text (for the directory of relative mesh paths).
    root : xml.etree.ElementTree.Element
        The parsed ``<robot>``.
    bodies : list of list of (str, ndarray)
        Per body (0: base, then one per movable joint) the links rigidly attached to it
        with ``T_body_link``.
    origin_of : callable
        The URDF ``<origin>`` parser, ``origin_of(elem, where) -> T``.
    """
    text = os.fspath(source)
    urdf_dir = "" if text.lstrip().startswith("<") else str(Path(text).resolve().parent)
    links = {link.get("name"): link for link in root.findall("link")}
    named = _colours(root)
    out = []
    for body, parts in enumerate(bodies):
        for name, T in parts:
            for elem in links[name].findall("visual"):
                visual = _visual(elem, body, name, T, urdf_dir, named, origin_of)
                if visual is not None:
                    out.append(visual)
    return tuple(out)
