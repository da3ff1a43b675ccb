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


def _arm_terms(robot: DeltaRobot, p: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """a, c and k of each arm (the task's derivation), shape (..., 3) for p of (..., 3)."""
    phi = robot.actuator_angles
    u = np.column_stack([np.cos(phi), np.sin(phi), np.zeros(3)])
    t = np.column_stack([-np.sin(phi), np.cos(phi), np.zeros(3)])
    d = np.asarray(p)[..., None, :] + (robot.effector_radius - robot.base_radius) * u
    a, b, c = np.sum(d * u, axis=-1), np.sum(d * t, axis=-1), d[..., 2]
    k = (a**2 + b**2 + c**2 + robot.upper_arm**2 - robot.forearm**2) / (2 * robot.upper_arm)
    return a, c, k


def _roots(robot: DeltaRobot, p: np.ndarray) -> np.ndarray:
    """Both roots theta = psi +- arccos(k / rho) of each arm, shape (2, 3)."""
    a, c, k = _arm_terms(robot, p)
    spread = np.arccos(np.clip(k / np.hypot(a, c), -1.0, 1.0))
    return np.stack([np.arctan2(-c, a) + spread, np.arctan2(-c, a) - spread])


def _partly_reachable(robot: DeltaRobot, p_in: np.ndarray) -> list[tuple[np.ndarray, str]]:
    """Two points below the base that some arm cannot reach.

    One where k > rho for an arm (too far for it, while arm 0 reaches it) and one where
    k < -rho for an arm (too close: the forearm is too long to fold up to it), each with a
    clear margin (|k| / rho beyond 1.1 or within 0.9), the nearest such point to ``p_in``
    on a grid in the plane y = 0. An answer that asks only arm 0, any arm, or k <= rho
    instead of |k| <= rho, says True there.
    """
    reach = robot.upper_arm + robot.forearm
    x, z = np.meshgrid(np.linspace(-1.5 * reach, 1.5 * reach, 151),
                       -np.linspace(0.005, 1.2 * reach, 121))
    pts = np.column_stack([x.ravel(), np.zeros(x.size), z.ravel()])
    a, c, k = _arm_terms(robot, pts)
    ratio = k / np.hypot(a, c)
    inside = np.abs(ratio) <= 0.9
    # arm 0 reaches it (asking arm 0 alone is the likely slip), another arm does not
    too_far = (np.all(inside | (ratio >= 1.1), axis=1) & inside[:, 0]
               & np.any(ratio >= 1.1, axis=1))
    too_close = np.any(ratio <= -1.1, axis=1) & np.all(ratio <= 0.9, axis=1)
    cases = []
    for mask, what in ((too_far, "too far for arm {bad} (k > rho), not for arm 0"),
                       (too_close, "too close under the base for arm {bad} (k < -rho)")):
        if not np.any(mask):
            continue
        i = int(np.flatnonzero(mask)[np.argmin(np.linalg.norm(pts[mask] - p_in, axis=1))])
        bad = int(np.flatnonzero(np.abs(ratio[i]) > 1.0)[0])
        cases.append((pts[i], what.format(bad=bad)))
    return cases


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
             (p_in * [1.0, 1.0, -1.0], "above the base (the mirror image of a reachable pose)"),
             *_partly_reachable(robot, p_in)]
    for p, where in cases:
        expected = bool(robot.reachable(p))
        got = student.delta_reachable(robot, p)
        if bool(got) != expected:
            raise AssertionError(
                f"p = {np.round(p, 4).tolist()} m ({where}) is "
                f"{'reachable' if expected else 'out of reach'}, but delta_reachable returned "
                f"{got!r}: the effector hangs below the base (z < 0), and an arm reaches p "
                f"iff |k| <= rho (a real arccos(k / rho)); all three arms must reach it")
