"""Edges of the parallel robots: workspace boundary, singular poses, whole turns, start poses
that are rotations only within the check's tolerance, and strict argument checks."""

from __future__ import annotations

import math

import numpy as np
import pytest

import robotik.transforms as tf
from robotik.errors import SingularityError, UnreachablePoseError
from robotik.parallel import DeltaRobot, StewartPlatform

ROBOT = DeltaRobot(0.2, 0.05, 0.3, 0.8)
#: A wide base: at theta_i = 120 deg every sphere centre lies r_e from the axis
#: (0.95 + 0.3 cos 120 deg = 0.8), so the two FK branches meet and the forearms are
#: horizontal, coplanar: a direct-kinematics singularity that can be assembled.
WIDE = DeltaRobot(1.0, 0.05, 0.3, 0.8)
FOLD = 2.0 * math.pi / 3.0
STEWART = StewartPlatform.hexagonal(0.5, 0.3, np.deg2rad(20), np.deg2rad(20))


# ------------------------------------------------------------------ Delta
def test_workspace_angle_range_shifted_by_a_turn_gives_the_same_cloud() -> None:
    # angles differ from the IK's (-pi, pi] by a whole turn: the same configurations
    # (before: every sample was dropped, an empty cloud of shape (0, 3))
    lo, hi = np.deg2rad(-40.0), np.deg2rad(80.0)
    plain = ROBOT.workspace(2000, rng=0, angle_range=(lo, hi))
    shifted = ROBOT.workspace(2000, rng=0, angle_range=(lo - 2 * math.pi, hi - 2 * math.pi))
    assert plain.shape == shifted.shape == (2000, 3)
    np.testing.assert_allclose(shifted, plain, rtol=0, atol=1e-12)
    up = ROBOT.workspace(500, rng=1, angle_range=(lo + 4 * math.pi, hi + 4 * math.pi))
    np.testing.assert_allclose(up, ROBOT.workspace(500, rng=1), rtol=0, atol=1e-12)


def test_fold_of_the_wide_delta_is_assembled_and_singular() -> None:
    theta = [FOLD] * 3
    both = WIDE.forward_kinematics(theta, both=True)
    np.testing.assert_allclose(both, [[0.0, 0.0, -0.3 * math.sin(FOLD)]] * 2, rtol=0,
                               atol=1e-12)
    direct, inverse = WIDE.singularity_measures(theta)
    assert direct < 1e-12 and inverse == pytest.approx(0.6495190528383, rel=1e-9)


def test_jacobian_type_two_message_names_index_and_measure() -> None:
    # before: "... type II) singularity: the forearms are coplanar ..." with no index
    with pytest.raises(SingularityError,
                       match=r"singularity: .*expected \|det A\| / r_e\^3 >= 1e-12, got 0"):
        WIDE.jacobian([FOLD] * 3)
    regular = np.array([FOLD + 0.2, FOLD + 0.1, FOLD + 0.15])
    batch = [regular, [FOLD] * 3]
    with pytest.raises(SingularityError,
                       match=r"singularity at index \(1,\): the forearms are coplanar.*got 0"):
        WIDE.jacobian(batch)
    with pytest.raises(SingularityError, match=r"at index \(0, 1\)"):
        WIDE.jacobian([batch])
    # the regular item alone is fine and matches central differences
    J = WIDE.jacobian(regular)
    h = 1e-6
    fd = np.stack([(WIDE.forward_kinematics(regular + h * e)
                    - WIDE.forward_kinematics(regular - h * e)) / (2 * h)
                   for e in np.eye(3)], axis=-1)
    np.testing.assert_allclose(J, fd, rtol=0, atol=1e-8)


def test_stretched_arms_boundary_inside_and_outside() -> None:
    # every arm and forearm aligned: the effector joint, at (-0.15, z) from the motor axis
    # in the arm's plane, is r_f + r_e = 1.1 away
    z = -math.sqrt(1.1**2 - 0.15**2)
    theta = ROBOT.inverse_kinematics([0.0, 0.0, z])
    np.testing.assert_allclose(theta, [math.atan2(-z, -0.15)] * 3, rtol=0, atol=1e-7)
    np.testing.assert_allclose(ROBOT.forward_kinematics(theta), [0.0, 0.0, z], atol=1e-12)
    np.testing.assert_allclose(ROBOT.inverse_kinematics([0.0, 0.0, z + 1e-9]), theta,
                               atol=1e-4)
    with pytest.raises(UnreachablePoseError, match="arm 0 cannot reach it"):
        ROBOT.inverse_kinematics([0.0, 0.0, z - 1e-8])
    assert ROBOT.is_singular(theta)  # type I: det B = 0


def test_float32_and_integer_inputs_equal_float64() -> None:
    p32 = np.array([0.05, -0.02, -0.7], dtype=np.float32)
    np.testing.assert_array_equal(ROBOT.inverse_kinematics(p32),
                                  ROBOT.inverse_kinematics(p32.astype(np.float64)))
    np.testing.assert_array_equal(ROBOT.inverse_kinematics(p32[None]),
                                  ROBOT.inverse_kinematics(p32.astype(np.float64)[None]))
    np.testing.assert_array_equal(ROBOT.forward_kinematics(np.zeros(3, dtype=np.int64)),
                                  ROBOT.forward_kinematics([0.0, 0.0, 0.0]))


# ---------------------------------------------------------------- Stewart
def _scaled_home() -> np.ndarray:
    """The home pose with its rotation block scaled by 1 + 4e-10: R^T R - I = 8e-10, a
    rotation within check_transform's tolerance (1e-9), not to rounding."""
    G = STEWART.home_pose().copy()
    G[:3, :3] *= 1.0 + 4e-10
    return G


@pytest.mark.parametrize("batch", ["single", "batch", "mixed"])
def test_fk_from_a_guess_that_is_a_rotation_within_tolerance_is_rigid(batch: str) -> None:
    # before: Newton's multiplicative updates kept the guess's R^T R, so the pose came back
    # with R^T R - I = 8e-10, 4e-10 m off the true pose, its rigid projection 2.5e-11 m off
    # in the legs, while success said 9e-14
    T = tf.trans_z(0.6) @ tf.rot_x(0.1) @ tf.trans_x(0.05)
    L = STEWART.inverse_kinematics(T)
    guess = {"single": _scaled_home(), "batch": _scaled_home(),
             "mixed": np.stack([STEWART.home_pose(), _scaled_home()])}[batch]
    res = STEWART.forward_kinematics(L if batch == "single" else [L, L], T_guess=guess)
    assert np.all(res.success)
    poses = np.reshape(res.T, (-1, 4, 4))
    for pose in poses:
        R = pose[:3, :3]
        np.testing.assert_allclose(R.T @ R, np.eye(3), rtol=0, atol=1e-14)
        np.testing.assert_allclose(pose, T, rtol=0, atol=1e-12)
        np.testing.assert_allclose(STEWART.inverse_kinematics(pose), L, rtol=0, atol=1e-12)


@pytest.mark.parametrize("leg_range", [("0.4", "0.9"), (False, True), (0.4, np.array([0.9])),
                                       ([0.4], [0.9]), None])
def test_leg_range_text_bools_and_arrays_rejected(leg_range: object) -> None:
    # before: ("0.4", "0.9") became (0.4, 0.9) and (False, True) became (0.0, 1.0)
    with pytest.raises(ValueError, match=r"Expected leg_range as two numbers \(l_min, l_max\), "
                                         r"got "):
        StewartPlatform.hexagonal(0.5, 0.3, 0.3, 0.3, leg_range=leg_range)  # type: ignore[arg-type]


def test_leg_range_numbers_of_any_numeric_type() -> None:
    sp = StewartPlatform.hexagonal(0.5, 0.3, 0.3, 0.3, leg_range=(np.float32(0.5), 2))
    assert sp.leg_range == (0.5, 2.0)
    assert StewartPlatform.hexagonal(0.5, 0.3, 0.3, 0.3, leg_range=(0, math.inf)
                                     ).leg_range == (0.0, math.inf)
