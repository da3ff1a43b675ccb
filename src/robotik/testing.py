"""Assertion helpers for graded exercises and reference solutions.

Each helper raises :class:`AssertionError` with a message in the course's terms (angle
errors in degrees, position errors in millimetres, which joint, which solution), so a
student can act on it. They accept anything array-like and work in a plain ``pytest`` test::

    from robotik.testing import assert_rotation_close

    def test_exercise_1():
        R = student_solution()
        assert_rotation_close(R, expected, atol=1e-6)

Tolerances are keyword arguments in SI units (radians, metres); the messages print them
in degrees and millimetres too. When an answer is wrong, the helpers also look for the
typical mistakes (a transposed matrix, degrees for radians, a column vector, the other Euler
convention) and name the likely one; a grader can add its own candidates with
``mistakes={"what went wrong": wrong_answer}``.

Examples
--------
>>> import numpy as np
>>> import robotik.rotations as rot
>>> assert_rotation_close(rot.rot_z(0.5), rot.rot_z(0.5 + 1e-12))
>>> assert_rotation_close(rot.rot_z(0.5), rot.rot_z(0.6))
Traceback (most recent call last):
...
AssertionError: rotations differ by 5.73 deg (angle of R_expected^T R), allowed 5.73e-07 deg
"""

from robotik._testing import (
    assert_array_close,
    assert_estimate_consistent,
    assert_euler_equivalent,
    assert_ik_solutions_equal,
    assert_joint_angles_close,
    assert_path_valid,
    assert_quaternion_close,
    assert_rotation_close,
    assert_transform_close,
)

__all__ = [
    "assert_array_close",
    "assert_estimate_consistent",
    "assert_euler_equivalent",
    "assert_ik_solutions_equal",
    "assert_joint_angles_close",
    "assert_path_valid",
    "assert_quaternion_close",
    "assert_rotation_close",
    "assert_transform_close",
]
