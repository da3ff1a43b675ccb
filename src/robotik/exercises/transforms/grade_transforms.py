"""Grading tests of the transforms exercises (the expected answers come from robotik)."""

from __future__ import annotations

from types import ModuleType
from typing import Any

import numpy as np

import robotik.rotations as rot
import robotik.transforms as tf
from robotik.exercises._grading import check_one_answer
from robotik.testing import assert_array_close, assert_transform_close


def _poses(variant: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    T_0_1 = tf.transform_from(rot.matrix_from_euler(variant["euler_0_1"], "ZYX",
                                                    extrinsic=False), variant["p_0_1"])
    T_1_2 = tf.transform_from(rot.matrix_from_euler(variant["euler_1_2"], "ZYX",
                                                    extrinsic=False), variant["p_1_2"])
    return T_0_1, T_1_2


def test_ex1_transform_from(student: ModuleType, variant: dict[str, Any]) -> None:
    T_0_1, _ = _poses(variant)
    R, p = T_0_1[:3, :3], T_0_1[:3, 3]
    answer = student.transform_from(R, p)
    check_one_answer(answer, "the answer of transform_from", (4, 4))
    assert_transform_close(
        answer, T_0_1,
        mistakes={"R^T in the rotation block (the inverse rotation)": tf.transform_from(R.T, p)})


def test_ex2_invert_transform(student: ModuleType, variant: dict[str, Any]) -> None:
    for T in _poses(variant):
        R, p = T[:3, :3], T[:3, 3]
        answer = student.invert_transform(T)
        check_one_answer(answer, "the answer of invert_transform", (4, 4))
        assert_transform_close(
            answer, tf.invert_transform(T),
            mistakes={"translation -p instead of -R^T p (p is written in the other frame)":
                      tf.transform_from(R.T, -p),
                      "only the rotation was inverted: the translation must become -R^T p":
                      tf.transform_from(R.T, p)})


def test_ex3_point_in_frame_0(student: ModuleType, variant: dict[str, Any]) -> None:
    T_0_1, T_1_2 = _poses(variant)
    r_2 = np.asarray(variant["r_2"])
    expected = tf.apply_transform(T_0_1 @ T_1_2, r_2)
    assert_array_close(
        student.point_in_frame_0(T_0_1, T_1_2, r_2), expected, name="r_0", unit="m",
        atol=1e-12,
        mistakes={"the product in the wrong order: T_1_2 T_0_1 (subscripts must cancel)":
                  tf.apply_transform(T_1_2 @ T_0_1, r_2),
                  "only the rotations were applied (the translations are missing)":
                  T_0_1[:3, :3] @ T_1_2[:3, :3] @ r_2,
                  "T_0_1 and T_1_2 inverted (frame 0 to frame 2 instead of 2 to 0)":
                  tf.apply_transform(tf.invert_transform(T_0_1 @ T_1_2), r_2)})
