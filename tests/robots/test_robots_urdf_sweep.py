"""Every URDF that example-robot-data ships: each chain robotik is asked for either loads and
matches Pinocchio's forward kinematics, or is refused with an error that names the file and
the reason; nothing is read half."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from example_robot_data.robots_loader import getModelPath

from robotik.robots import SerialRobot

ROBOTS = Path(getModelPath("ur_description/urdf/ur5_robot.urdf"))
URDFS = sorted(ROBOTS.rglob("*.urdf"))
#: the reasons robotik gives for refusing a chain (each message also names the file)
REFUSALS = re.compile("|".join([
    r"is not a serial chain below base_link",       # a tree: pick the chain with tip_link
    r"has no movable joint",
    r"URDF element <mimic> of joint '[^']+' \(it follows joint '[^']+'\)",
    r"Unsupported joint type '(floating|planar)' of joint '[^']+' between",
    r"refers to a missing (child|parent) link",
    r"URDF has no <link>",
    r"URDF element <\w+> in .* is not one robotik reads",
    r"for link \d+ \([^)]+\)",                      # a non-physical inertial, by link
]))
MOVABLE = ("revolute", "continuous", "prismatic")
#: chains asked for per file besides the default one (spread over the leaves: a humanoid with
#: hands has dozens; the cap keeps the sweep at a few seconds)
MAX_CHAINS = 8


def test_example_robot_data_ships_many_urdfs() -> None:
    assert len(URDFS) >= 70


def leaf_chains(path: Path) -> list[str]:
    """Leaf links whose path from the root has a movable joint (each a chain to ask for)."""
    root = ET.parse(path).getroot()
    joints = {j.find("child").get("link"): j for j in root.findall("joint")
              if j.find("child") is not None and j.find("parent") is not None}
    parents = {j.find("parent").get("link") for j in joints.values()}
    leaves = []
    for leaf in (link.get("name") for link in root.findall("link")):
        if leaf in parents:
            continue
        link, seen, movable = leaf, set(), False
        while link in joints and link not in seen:  # up to the root (or a cycle)
            seen.add(link)
            movable |= joints[link].get("type") in MOVABLE
            link = joints[link].find("parent").get("link")
        if movable:
            leaves.append(leaf)
    return sorted(leaves)


def check_refusal(exc: ValueError, path: Path) -> None:
    message = str(exc)
    assert str(path) in message, message
    assert REFUSALS.search(message), message


def check_against_pinocchio(robot: SerialRobot, model: pin.Model, tip: str | None,
                            rng: np.random.Generator) -> None:
    data = model.createData()
    ids = [model.getJointId(name) for name in robot.joint_names]
    assert all(i < model.njoints for i in ids), robot.joint_names
    lower = np.where(np.isfinite(robot.lower), robot.lower, -np.pi)
    upper = np.where(np.isfinite(robot.upper), robot.upper, np.pi)
    qs = rng.uniform(lower, upper, (5, robot.n_joints))
    frames = robot.link_frames(qs)  # base, joints 1..n, tcp
    tcp = robot.forward_kinematics(qs)
    for q, F, T in zip(qs, frames, tcp, strict=True):
        qp = pin.neutral(model)
        for i, value in zip(ids, q, strict=True):
            joint = model.joints[i]
            if joint.nq == 2:  # a continuous joint: Pinocchio's q is (cos q, sin q)
                qp[joint.idx_q : joint.idx_q + 2] = np.cos(value), np.sin(value)
            else:
                qp[joint.idx_q] = value
        pin.framesForwardKinematics(model, data, qp)  # base_link is the root: oMi = T_base_i
        np.testing.assert_allclose(F[1:-1], [data.oMi[i].homogeneous for i in ids], atol=1e-10)
        if tip is not None:
            np.testing.assert_allclose(T, data.oMf[model.getFrameId(tip)].homogeneous,
                                       atol=1e-10)


@pytest.mark.parametrize("path", URDFS, ids=lambda p: p.relative_to(ROBOTS).as_posix())
def test_every_chain_loads_and_matches_pinocchio_or_is_refused_by_name(path: Path,
                                                                        rng) -> None:
    try:
        model = pin.buildModelFromUrdf(str(path))
    except (RuntimeError, ValueError):
        model = None  # Pinocchio cannot read it either; robotik must refuse it by name
    leaves = leaf_chains(path)
    for tip in [None, *leaves[:: max(1, len(leaves) // MAX_CHAINS)]]:
        try:
            robot = SerialRobot.from_urdf(path, tip_link=tip)
        except ValueError as exc:
            check_refusal(exc, path)
            continue
        assert model is not None, f"robotik read {path} that Pinocchio refuses"
        check_against_pinocchio(robot, model, tip, rng)
