"""Every batched public function of robotik.parallel: an empty batch gives empty arrays of
the right shape, and a batch of one equals the single call."""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import robotik.transforms as tf
from robotik.parallel import DeltaRobot, StewartForwardResult, StewartPlatform

DELTA = DeltaRobot(0.2, 0.05, 0.3, 0.8)
STEWART = StewartPlatform.hexagonal(0.5, 0.3, np.deg2rad(20.0), np.deg2rad(20.0),
                                    leg_range=(0.45, 0.85))
THETA = np.deg2rad([20.0, 30.0, 40.0])
P = DELTA.forward_kinematics(THETA)
T = tf.trans_z(0.6) @ tf.rot_x(0.1) @ tf.trans_x(0.05)
LENGTHS = STEWART.inverse_kinematics(T)
WRENCH = np.array([10.0, -20.0, 600.0, 1.0, 2.0, 3.0])


def fk_pose(lengths: np.ndarray, **kwargs: Any) -> tuple[np.ndarray, ...]:
    res = STEWART.forward_kinematics(lengths, **kwargs)
    assert isinstance(res, StewartForwardResult)
    return res.T, np.asarray(res.success), np.asarray(res.iterations), np.asarray(res.residual)


# name: (function of one argument, the single argument, the shapes of one item's outputs)
CASES: dict[str, tuple[Callable[[np.ndarray], Any], np.ndarray, list[tuple[int, ...]]]] = {
    "DeltaRobot.elbows": (DELTA.elbows, THETA, [(3, 3)]),
    "DeltaRobot.effector_joints": (DELTA.effector_joints, P, [(3, 3)]),
    "DeltaRobot.reachable": (DELTA.reachable, P, [()]),
    "DeltaRobot.inverse_kinematics": (DELTA.inverse_kinematics, P, [(3,)]),
    "DeltaRobot.inverse_kinematics elbow in": (
        lambda p: DELTA.inverse_kinematics(p, elbow="in", strict=False), P, [(3,)]),
    "DeltaRobot.forward_kinematics": (DELTA.forward_kinematics, THETA, [(3,)]),
    "DeltaRobot.forward_kinematics both": (
        lambda t: DELTA.forward_kinematics(t, both=True), THETA, [(2, 3)]),
    "DeltaRobot.jacobian_factors": (DELTA.jacobian_factors, THETA, [(3, 3), (3, 3)]),
    "DeltaRobot.singularity_measures": (DELTA.singularity_measures, THETA, [(), ()]),
    "DeltaRobot.is_singular": (DELTA.is_singular, THETA, [()]),
    "DeltaRobot.jacobian": (DELTA.jacobian, THETA, [(3, 3)]),
    "StewartPlatform.attachment_points": (STEWART.attachment_points, T, [(6, 3)]),
    "StewartPlatform.leg_vectors": (STEWART.leg_vectors, T, [(6, 3)]),
    "StewartPlatform.leg_segments": (STEWART.leg_segments, T, [(6, 2, 3)]),
    "StewartPlatform.within_range": (STEWART.within_range, LENGTHS, [()]),
    "StewartPlatform.inverse_kinematics": (STEWART.inverse_kinematics, T, [(6,)]),
    "StewartPlatform.jacobian": (STEWART.jacobian, T, [(6, 6)]),
    "StewartPlatform.condition_number": (STEWART.condition_number, T, [()]),
    "StewartPlatform.actuator_forces": (
        lambda t: STEWART.actuator_forces(t, WRENCH), T, [(6,)]),
    "StewartPlatform.actuator_forces wrench batch": (
        lambda w: STEWART.actuator_forces(T, w), WRENCH, [(6,)]),
    "StewartPlatform.forward_kinematics": (fk_pose, LENGTHS, [(4, 4), (), (), ()]),
    "StewartPlatform.forward_kinematics guess batch": (
        lambda g: fk_pose(LENGTHS, T_guess=g), T, [(4, 4), (), (), ()]),
}
#: Public methods that take no batch (constructors, samplers, one length vector).
NOT_BATCHED = {"DeltaRobot.workspace", "StewartPlatform.all_solutions",
               "StewartPlatform.home_pose", "StewartPlatform.hexagonal"}


def outputs(result: Any) -> list[np.ndarray]:
    return [np.asarray(r) for r in (result if isinstance(result, tuple) else (result,))]


def test_every_public_method_is_covered() -> None:
    methods = {f"{cls.__name__}.{name}" for cls in (DeltaRobot, StewartPlatform)
               for name, member in inspect.getmembers(cls)
               if not name.startswith("_") and callable(member)}
    covered = {name.split(" ")[0] for name in CASES}
    assert methods == covered | NOT_BATCHED


@pytest.mark.parametrize("name", sorted(CASES))
@pytest.mark.parametrize("batch", [(0,), (2, 0), (0, 3)])
def test_empty_batch_gives_empty_arrays(name: str, batch: tuple[int, ...]) -> None:
    fn, item, shapes = CASES[name]
    got = outputs(fn(np.zeros((*batch, *item.shape))))
    assert [g.shape for g in got] == [(*batch, *s) for s in shapes]
    for g in got:
        assert g.dtype in (np.float64, np.bool_, np.int64), name


@pytest.mark.parametrize("name", sorted(CASES))
def test_batch_of_one_equals_the_single_call(name: str) -> None:
    """The same kernel on Python floats (one item) and numpy columns (a batch): equal to
    the last bits in which math and numpy may round sin, cos, atan2 and sqrt apart."""
    fn, item, shapes = CASES[name]
    one = outputs(fn(item))
    batch = outputs(fn(item[None]))
    assert [o.shape for o in one] == shapes
    assert [b.shape for b in batch] == [(1, *s) for s in shapes]
    for o, b in zip(one, batch, strict=True):
        if o.dtype == np.bool_ or o.dtype.kind == "i":
            np.testing.assert_array_equal(b[0], o)
        else:
            np.testing.assert_allclose(b[0], o, rtol=1e-14, atol=1e-15)
