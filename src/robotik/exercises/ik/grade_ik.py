"""Grading tests of the IK exercises (the expected answers come from robotik)."""

from __future__ import annotations

from types import ModuleType
from typing import Any

import numpy as np

from robotik.models import irb1100, planar
from robotik.testing import assert_ik_solutions_equal, assert_joint_angles_close


def _tip(q: np.ndarray, lengths: list[float]) -> np.ndarray:
    return np.asarray(planar(lengths).forward_kinematics(q)[..., :2, 3])


def _expected(x: float, y: float, l1: float, l2: float) -> np.ndarray:
    """Both solutions from the law of cosines, each checked with robotik's forward kinematics."""
    c2 = np.clip((x * x + y * y - l1 * l1 - l2 * l2) / (2 * l1 * l2), -1.0, 1.0)
    rows = []
    for q2 in (np.arccos(c2), -np.arccos(c2)):
        q1 = np.arctan2(y, x) - np.arctan2(l2 * np.sin(q2), l1 + l2 * np.cos(q2))
        rows.append([q1, q2])
    sols = np.array(rows)
    assert np.allclose(_tip(sols, [l1, l2]), [x, y], atol=1e-12)
    return sols


def test_ex1_both_elbow_configurations(student: ModuleType, variant: dict[str, Any]) -> None:
    (l1, l2), (x, y) = variant["lengths"], variant["goal"]
    got = np.asarray(student.planar_ik(x, y, l1, l2), dtype=float)
    if got.ndim == 1:
        raise AssertionError(f"planar_ik returned one solution of shape {got.shape}; return "
                             "all solutions as an array of shape (k, 2), one row each")
    assert_ik_solutions_equal(got, _expected(x, y, l1, l2), atol=1e-9,
                              labels=["q2 > 0", "q2 < 0: the other elbow configuration"])


def test_ex2_unreachable_goal(student: ModuleType, variant: dict[str, Any]) -> None:
    l1, l2 = variant["lengths"]
    for r, where in ((1.05 * (l1 + l2), "farther than l1 + l2"),
                     (0.5 * abs(l1 - l2), "closer than |l1 - l2|")):
        got = np.asarray(student.planar_ik(r, 0.0, l1, l2), dtype=float).reshape(-1, 2)
        got = got[~np.any(np.isnan(got), axis=1)]
        if len(got):
            miss = 1e3 * np.max(np.linalg.norm(_tip(got, [l1, l2]) - [r, 0.0], axis=-1))
            raise AssertionError(
                f"the goal ({r:.4g}, 0) m is out of reach ({where}), but planar_ik returned "
                f"{len(got)} solution(s) whose tip misses it by {miss:.3g} mm: return an "
                "empty array of shape (0, 2) (clipping cos q2 to [-1, 1] hides the problem)")


def test_ex2_stretched_arm(student: ModuleType, variant: dict[str, Any]) -> None:
    l1, l2 = variant["lengths"]
    got = np.asarray(student.planar_ik(0.0, l1 + l2, l1, l2), dtype=float).reshape(-1, 2)
    got = got[~np.any(np.isnan(got), axis=1)]
    if len(got) == 2 and np.allclose(got[0], got[1], atol=1e-6):
        raise AssertionError("at the stretched arm (Strecklage, q2 = 0) both configurations "
                             "are the same pose: return it once, not twice")
    assert_ik_solutions_equal(got, [[np.pi / 2, 0.0]], atol=1e-6,
                              labels=["stretched arm, q2 = 0"])


def test_ex3_same_configuration(student: ModuleType, variant: dict[str, Any]) -> None:
    robot = irb1100()
    q_now = np.asarray(variant["q_current"])
    q_goal = q_now + np.asarray(variant["step"])
    T_target = robot.forward_kinematics(q_goal)
    own = robot.inverse_kinematics(robot.forward_kinematics(q_now))
    slot = int(np.nanargmin(np.abs((own.q - q_now + np.pi) % (2 * np.pi) - np.pi).max(axis=1)))
    target = robot.inverse_kinematics(T_target)
    got = np.asarray(student.same_configuration(robot, T_target, q_now), dtype=float)
    labels = target.labels
    mistakes = {f"this is the solution '{labels[k]}', but the robot stands in "
                f"'{labels[slot]}': a configuration change on the way passes a singularity":
                target.q[k] for k in range(len(labels)) if k != slot and target.valid[k]}
    assert_joint_angles_close(got, target.q[slot], atol=1e-6, mistakes=mistakes)
