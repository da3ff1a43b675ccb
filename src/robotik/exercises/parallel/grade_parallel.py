"""Grading tests of the parallel-robot exercises (the expected answers come from robotik)."""

from __future__ import annotations

from types import ModuleType
from typing import Any

import numpy as np

from robotik._testing import answer_array
from robotik.parallel import DeltaRobot
from robotik.testing import assert_array_close, assert_joint_angles_close


def _robot(variant: dict[str, Any]) -> DeltaRobot:
    return DeltaRobot(*variant["dimensions"])


def _roots(robot: DeltaRobot, p: np.ndarray) -> np.ndarray:
    """Both roots theta = psi +- arccos(k / rho) of each arm, shape (2, 3)."""
    phi = robot.actuator_angles
    u = np.column_stack([np.cos(phi), np.sin(phi), np.zeros(3)])
    t = np.column_stack([-np.sin(phi), np.cos(phi), np.zeros(3)])
    d = p + (robot.effector_radius - robot.base_radius) * u
    a, b, c = np.sum(d * u, axis=1), np.sum(d * t, axis=1), d[:, 2]
    k = (a**2 + b**2 + c**2 + robot.upper_arm**2 - robot.forearm**2) / (2 * robot.upper_arm)
    spread = np.arccos(np.clip(k / np.hypot(a, c), -1.0, 1.0))
    return np.stack([np.arctan2(-c, a) + spread, np.arctan2(-c, a) - spread])


def test_ex1_delta_elbows(student: ModuleType, variant: dict[str, Any]) -> None:
    robot = _robot(variant)
    for theta in np.asarray(variant["theta"]):
        expected = robot.elbows(theta)
        flipped = robot.elbows(-theta)
        assert_array_close(
            student.delta_elbows(robot, theta), expected, name="elbows", unit="m", atol=1e-12,
            mistakes={"positive angles turn the arm down: E_z = -r_f sin(theta)": flipped,
                      "one column per arm instead of one row per arm": expected.T})


def test_ex2_delta_ik(student: ModuleType, variant: dict[str, Any]) -> None:
    robot = _robot(variant)
    for theta in np.asarray(variant["theta"]):
        p = robot.forward_kinematics(theta)
        expected = robot.inverse_kinematics(p)
        roots = _roots(robot, p)
        other = np.where(np.isclose(np.cos(roots[0] - expected), 1.0), roots[1], roots[0])
        got = answer_array(student.delta_ik(robot, p), "the answer of delta_ik", "(3,)")
        if got.shape != (3,):
            raise AssertionError(f"delta_ik should return the three actuator angles, shape "
                                 f"(3,), got shape {got.shape}")
        assert_joint_angles_close(
            got, expected, atol=1e-8,
            mistakes={"the elbow-in root: of psi +- arccos(k / rho) take the one with the "
                      "larger cos(theta) (elbow out)": other,
                      "the sign convention: positive angles turn the arm down": -expected})


def test_ex3_unreachable_goal(student: ModuleType, variant: dict[str, Any]) -> None:
    robot = _robot(variant)
    p_in = robot.forward_kinematics(np.asarray(variant["theta"])[0])
    reach = robot.upper_arm + robot.forearm
    cases = [(p_in, "inside the workspace"),
             (np.array([0.0, 0.0, -1.2 * reach]), "below the stretched arms"),
             (np.array([2.0 * reach, 0.0, -0.3]), "far outside to the side"),
             (p_in * [1.0, 1.0, -1.0], "above the base (the mirror image of a reachable pose)")]
    for p, where in cases:
        expected = bool(robot.reachable(p))
        got = student.delta_reachable(robot, p)
        if bool(got) != expected:
            raise AssertionError(
                f"p = {np.round(p, 4).tolist()} m ({where}) is "
                f"{'reachable' if expected else 'out of reach'}, but delta_reachable returned "
                f"{got!r}: the effector hangs below the base (z < 0), and an arm reaches p "
                f"iff |k| <= rho (a real arccos(k / rho))")
