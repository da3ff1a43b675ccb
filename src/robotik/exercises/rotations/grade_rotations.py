"""Grading tests of the rotations exercises (the expected answers come from robotik)."""

from __future__ import annotations

from types import ModuleType
from typing import Any

import numpy as np

import robotik.rotations as rot
from robotik._testing import answer_array
from robotik.exercises._grading import check_one_answer
from robotik.testing import (
    assert_array_close,
    assert_euler_equivalent,
    assert_quaternion_close,
    assert_rotation_close,
)


def test_ex1_rotation_from_axes(student: ModuleType, variant: dict[str, Any]) -> None:
    for angles in variant["euler_zyz"]:
        R = rot.matrix_from_euler(angles, "ZYZ", extrinsic=False)
        answer = student.rotation_from_axes(R[:, 0], R[:, 1], R[:, 2])
        check_one_answer(answer, "the answer of rotation_from_axes", (3, 3))
        assert_rotation_close(answer, R, atol=1e-9)


def test_ex2_zyz_from_matrix(student: ModuleType, variant: dict[str, Any]) -> None:
    for angles in variant["euler_zyz"]:
        R = rot.matrix_from_euler(angles, "ZYZ", extrinsic=False)
        answer = student.zyz_from_matrix(R)
        check_one_answer(answer, "the answer of zyz_from_matrix", (3,))
        assert_euler_equivalent(answer, angles, "ZYZ", extrinsic=False, atol=1e-9)


def test_ex2_zyz_at_gimbal_lock(student: ModuleType, variant: dict[str, Any]) -> None:
    alpha, gamma = variant["gimbal_lock_alpha_gamma"]
    for beta in (0.0, np.pi):
        angles = np.array([alpha, beta, gamma])
        R = rot.matrix_from_euler(angles, "ZYZ", extrinsic=False)
        answer = answer_array(student.zyz_from_matrix(R), "the answer of zyz_from_matrix",
                              "(3,)")
        check_one_answer(answer, "the answer of zyz_from_matrix", (3,))
        if answer.shape == (3,) and not np.all(np.isfinite(answer)):
            raise AssertionError(
                f"at gimbal lock (beta = {np.rad2deg(beta):.0f} deg) the answer is "
                f"{answer.tolist()}: sin(beta) = 0 and the sheet's formula divides by it. "
                "Only alpha + gamma (beta = 0) or alpha - gamma (beta = 180 deg) is "
                "determined: choose gamma = 0 and take alpha = atan2(-r12, r22), which "
                "holds at both (atan2(r21, r11) only at beta = 0)")
        # R = Rz(alpha - gamma) Ry(pi) at beta = pi: r11 = -cos, r21 = -sin of alpha - gamma
        from_first_column = [np.arctan2(R[1, 0], R[0, 0]), beta, 0.0]
        assert_euler_equivalent(
            answer, angles, "ZYZ", extrinsic=False, atol=1e-9,
            mistakes={"at beta = 180 deg, R = Rz(alpha - gamma) Ry(180 deg) has r11 = "
                      "-cos(alpha - gamma) and r21 = -sin(alpha - gamma), so alpha = "
                      "atan2(r21, r11) is off by 180 deg; alpha = atan2(-r12, r22) holds at "
                      "beta = 0 and at beta = 180 deg": from_first_column})


def test_ex3_rotate_about_axis(student: ModuleType, variant: dict[str, Any]) -> None:
    w, theta, r = (np.asarray(variant["axis"]), float(variant["angle"]),
                   np.asarray(variant["point"]))
    unit = w / np.linalg.norm(w)
    R = rot.matrix_from_axis_angle(unit, theta)
    S = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    wrong_unnormalised = (np.outer(w, w) + np.cos(theta) * (np.eye(3) - np.outer(w, w))
                          + np.sin(theta) * S) @ r
    # the sheet prints S_w = [[0, -wx, wy], [wx, 0, -wz], [-wy, wz, 0]] (ERRATA.md)
    u = unit
    S_sheet = np.array([[0, -u[0], u[1]], [u[0], 0, -u[2]], [-u[1], u[2], 0]])
    wrong_sheet_skew = (np.outer(u, u) + np.cos(theta) * (np.eye(3) - np.outer(u, u))
                        + np.sin(theta) * S_sheet) @ r
    assert_array_close(
        student.rotate_about_axis(w, theta, r), R @ r, name="rotated vector", unit="m",
        atol=1e-9,
        mistakes={
            "rotated by -theta: the sign of the sin term (the skew matrix S_w) or R^T":
                R.T @ r,
            "theta used as degrees (np.deg2rad applied to an angle in rad)":
                rot.matrix_from_axis_angle(unit, np.deg2rad(theta)) @ r,
            "the axis was not normalised to unit length first": wrong_unnormalised,
            "the skew matrix as the sheet prints it, [[0, -wx, wy], [wx, 0, -wz], "
            "[-wy, wz, 0]], is mistyped: S_w = [[0, -wz, wy], [wz, 0, -wx], [-wy, wx, 0]], so "
            "that S_w r = w x r": wrong_sheet_skew,
        })


def test_ex4_quaternion_from_matrix(student: ModuleType, variant: dict[str, Any]) -> None:
    w = np.asarray(variant["axis"]) / np.linalg.norm(variant["axis"])
    for angle in (float(variant["angle"]), np.pi / 2, np.pi - 1e-9, np.pi):
        R = rot.matrix_from_axis_angle(w, angle)
        with np.errstate(divide="ignore", invalid="ignore"):
            q = student.quaternion_from_matrix(R)
        check_one_answer(q, "the answer of quaternion_from_matrix", (4,))
        expected = rot.quaternion_from_axis_angle(w, angle)
        assert_quaternion_close(
            q, expected, atol=1e-8,
            mistakes={"the inverse rotation (E1, E2, E3 with the wrong sign): E1 = (r32 - r23) "
                      "/ (4 E0), not (r23 - r32) / (4 E0), or the quaternion of R^T":
                      expected * [1.0, -1.0, -1.0, -1.0]})
