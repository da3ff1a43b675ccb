"""Grading tests of the dynamics exercises (the expected answers come from robotik)."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from types import ModuleType
from typing import Any

import numpy as np

from robotik._testing import answer_array
from robotik.drives import LinearDrive
from robotik.models import planar
from robotik.testing import assert_array_close


def _drive(variant: dict[str, Any]) -> LinearDrive:
    return LinearDrive(mass=variant["mass"], viscous=variant["viscous"],
                       coulomb=variant["coulomb"], weight=variant["weight"])


def _drives(variant: dict[str, Any]) -> list[tuple[LinearDrive, str]]:
    """The variant's drive, and where its weight is 0 (a horizontal axis) the same drive
    mounted vertically too (weight = m * 9.81 N), with a prefix for the message.

    With g = 0, an answer that drops g or gets its sign wrong gives the right numbers.
    """
    drive = _drive(variant)
    drives = [(drive, "")]
    if drive.weight == 0.0:
        weight = round(9.81 * drive.mass, 2)
        drives.append((LinearDrive(mass=drive.mass, viscous=drive.viscous,
                                   coulomb=drive.coulomb, weight=weight),
                       f"with the drive mounted vertically (weight g = {weight:g} N): "))
    return drives


@contextmanager
def _graded(prefix: str) -> Iterator[None]:
    """A failure inside gets ``prefix`` (which drive was graded) before its message."""
    try:
        yield
    except AssertionError as err:
        if not prefix:
            raise
        raise AssertionError(f"{prefix}{err}") from None


def _scalar(answer: Any, name: str) -> float:
    """The student's scalar answer as a float; a clear failure for None, text, arrays, NaN."""
    arr = answer_array(answer, f"the answer of {name}", "() (a float)")
    if arr.ndim:
        raise AssertionError(f"{name} should return a number (float), got {answer!r}")
    if not np.isfinite(arr):
        raise AssertionError(f"{name} returned {float(arr)}: expected a finite number")
    return float(arr)


def test_ex1_drive_force(student: ModuleType, variant: dict[str, Any]) -> None:
    a, v = np.asarray(variant["a"]), np.asarray(variant["v"])
    for drive, prefix in _drives(variant):
        m, fv, fc, g = drive.mass, drive.viscous, drive.coulomb, drive.weight
        with _graded(prefix):
            assert_array_close(
                student.drive_force(m, fv, fc, g, a, v), drive.force(acceleration=a, velocity=v),
                name="F", unit="N", atol=1e-9,
                mistakes={"the sign of the friction: it opposes the motion, + f_v v + f_c "
                          "sign(v)": m * a - fv * v - fc * np.sign(v) + g,
                          "f_c v instead of f_c sign(v): Coulomb friction does not grow with "
                          "speed": m * a + fv * v + fc * v + g,
                          "the sign of the weight g (a load force to be overcome: + g)":
                          m * a + fv * v + fc * np.sign(v) - g,
                          "the weight g is missing (a load force to be overcome: + g)":
                          m * a + fv * v + fc * np.sign(v)})


def test_ex2_drive_acceleration_moving(student: ModuleType, variant: dict[str, Any]) -> None:
    for drive, prefix in _drives(variant):
        for a, v in zip(variant["a"], variant["v"], strict=True):
            if v == 0.0:
                continue
            F = float(drive.force(acceleration=a, velocity=v))
            got = _scalar(student.drive_acceleration(drive.mass, drive.viscous, drive.coulomb,
                                                     drive.weight, F, v), "drive_acceleration")
            with _graded(prefix):
                assert_array_close(got, np.asarray(drive.acceleration(force=F, velocity=v)),
                                   name="a", unit="m/s^2", atol=1e-9)


def test_ex2_coulomb_friction_at_rest(student: ModuleType, variant: dict[str, Any]) -> None:
    for drive, prefix in _drives(variant):
        with _graded(prefix):
            _check_at_rest(student, drive)


def _check_at_rest(student: ModuleType, drive: LinearDrive) -> None:
    m, fv, fc, g = drive.mass, drive.viscous, drive.coulomb, drive.weight
    for net in (0.5 * fc, -0.9 * fc, 1.5 * fc + 1.0, -2.0 * fc - 1.0):
        F = g + net
        # just after break-away the drive moves in the direction of F - g
        expected = 0.0 if abs(net) <= fc else float(
            drive.acceleration(force=F, velocity=1e-300 * np.sign(net)))
        got = _scalar(student.drive_acceleration(m, fv, fc, g, F, 0.0), "drive_acceleration")
        naive = (F - g) / m
        if abs(got - expected) > 1e-9:
            if abs(net) <= fc and abs(got - naive) < 1e-9:
                raise AssertionError(
                    f"at v = 0 with F - g = {net:.3g} N and f_c = {fc:.3g} N the drive sticks "
                    f"(|F - g| <= f_c), so a = 0, not {got:.4g} m/s^2: sign(0) = 0 drops the "
                    "static friction, which can hold any force up to f_c")
            raise AssertionError(
                f"at v = 0 with F - g = {net:.3g} N and f_c = {fc:.3g} N: a = {got:.4g} m/s^2, "
                f"expected {expected:.4g} m/s^2 (it breaks away when |F - g| > f_c, and "
                "friction then opposes the direction of F - g)")


def test_ex3_gravity_torques_2r(student: ModuleType, variant: dict[str, Any]) -> None:
    (l1, l2), (m1, m2), q = variant["lengths"], variant["masses"], np.asarray(variant["q"])
    robot = planar([l1, l2], masses=[m1, m2])
    expected = robot.gravity_torques(q, gravity=[0.0, -9.81, 0.0])
    c1, c12 = np.cos(q[0]), np.cos(q.sum())
    g = 9.81
    assert_array_close(
        student.gravity_torques_2r(q, l1, l2, m1, m2), expected, name="G", unit="N m",
        atol=1e-9,
        mistakes={"point masses at the link ends; the links are uniform rods (centre of mass "
                  "in the middle)": g * np.array([(m1 + m2) * l1 * c1 + m2 * l2 * c12,
                                                  m2 * l2 * c12]),
                  "the sign: G = +dV/dq with V = m g y (torque the motors must supply)":
                  -expected,
                  "cos(q2) instead of cos(q1 + q2): link 2's angle is measured from link 1":
                  g * np.array([(m1 / 2 + m2) * l1 * c1 + m2 * l2 * np.cos(q[1]) / 2,
                                m2 * l2 * np.cos(q[1]) / 2])})
