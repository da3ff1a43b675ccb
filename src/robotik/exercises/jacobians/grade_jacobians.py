"""Grading tests of the Jacobian exercises (the expected answers come from robotik)."""

from __future__ import annotations

from types import ModuleType
from typing import Any

import numpy as np

from robotik.models import irb1100, planar
from robotik.testing import assert_array_close


def test_ex1_planar_jacobian(student: ModuleType, variant: dict[str, Any]) -> None:
    (l1, l2), q = variant["lengths"], np.asarray(variant["q_planar"])
    expected = planar([l1, l2]).jacobian(q)[:2, :]
    s1, c1, s12, c12 = np.sin(q[0]), np.cos(q[0]), np.sin(q.sum()), np.cos(q.sum())
    assert_array_close(
        student.planar_jacobian(q, l1, l2), expected, name="J", atol=1e-12,
        mistakes={"d/dq1 of the second link misses the chain rule: l2 cos(q1 + q2) depends "
                  "on q1 too": [[-l1 * s1, -l2 * s12], [l1 * c1, l2 * c12]],
                  "x and y rows swapped": expected[::-1]})


def test_ex2_tool_velocity(student: ModuleType, variant: dict[str, Any]) -> None:
    robot = irb1100()
    q, qd = np.asarray(variant["q"]), np.asarray(variant["qd"])
    J = robot.jacobian(q)
    expected = J @ qd
    assert_array_close(
        student.tool_velocity(robot, q, qd), expected, name="[v; w]", atol=1e-12,
        mistakes={"[w; v]: robotik and the sheet put the linear velocity first":
                  np.concatenate([expected[3:], expected[:3]]),
                  "the Jacobian in the tool frame (frame='tool'); the task asks for the base "
                  "frame": robot.jacobian(q, frame="tool") @ qd,
                  "J^T qd instead of J qd": J.T @ qd})


def test_ex3_wrist_singular(student: ModuleType, variant: dict[str, Any]) -> None:
    robot = irb1100()
    q = np.asarray(variant["q"], dtype=float)
    # 1e-3 rad and 180 deg - 1e-3 rad: near the lock but not in it (tolerance 1e-6 rad)
    for q5 in (0.0, np.pi, 1e-9, 0.3, -1.2, np.pi / 2, 1e-3, np.pi - 1e-3):
        qq = q.copy()
        qq[4] = q5
        expected = any(s.kind == "wrist" for s in robot.singularities(qq))
        got = student.wrist_singular(qq)
        if bool(got) != expected:
            if expected:
                raise AssertionError(
                    f"at q5 = {np.rad2deg(q5):.3g} deg the wrist is singular: axes 4 and 6 "
                    "are aligned (2 Drehachsen fluchten), only q4 + q6 is determined and the "
                    f"Jacobian's rank drops; wrist_singular returned {got!r}")
            raise AssertionError(
                f"at q5 = {np.rad2deg(q5):.3g} deg the wrist is not singular (sin q5 = "
                f"{np.sin(q5):.3g}, the tolerance is 1e-6 rad); wrist_singular returned "
                f"{got!r}. A test on det(J) alone cannot tell the wrist from the elbow or "
                "shoulder singularity")
