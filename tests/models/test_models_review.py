"""The robot library against published numbers, and models that share no mutable state."""

from __future__ import annotations

import numpy as np
import pytest

from robotik.models import irb1100, irb1100_dh_rows, puma560, ur3, ur5, ur10

# Corke, Robotics Toolbox for MATLAB, models/mdl_puma560.m: gear ratios G and motor
# inertias Jm (the drive data robotik's puma560 leaves out)
PUMA_G = np.array([-62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686])
PUMA_JM = np.array([200e-6, 200e-6, 200e-6, 33e-6, 33e-6, 33e-6])
PUMA_QN = np.array([0.0, np.pi / 4, np.pi, 0.0, np.pi / 4, 0.0])


def test_puma560_gravity_torques_at_qn_match_the_robotics_toolbox():
    # P. Corke, Robotics, Vision and Control (2011), sec. 9.2: p560.gravload(qn) =
    # [0, 31.6399, 6.0351, 0, 0.0283, 0] N m
    np.testing.assert_allclose(puma560().gravity_torques(PUMA_QN),
                               [0.0, 31.6399, 6.0351, 0.0, 0.0283, 0.0], atol=5e-5)


def test_puma560_mass_matrix_is_the_toolbox_one_without_the_motor_inertia():
    # the docstring: Corke's p560.inertia(qn) adds G_i^2 Jm_i to the diagonal; RVC (2011)
    # prints its diagonal as 3.6594, 4.4137, 0.9378, 0.1925, 0.1713, 0.1941 and the
    # first row as 3.6594, -0.4044, 0.1006, -0.0025, 0, 0
    M = puma560().mass_matrix(PUMA_QN)
    armature = PUMA_G**2 * PUMA_JM
    np.testing.assert_allclose(armature, [0.784, 2.325, 0.577, 0.191, 0.171, 0.194],
                               atol=5e-4)
    np.testing.assert_allclose(np.diag(M) + armature,
                               [3.6594, 4.4137, 0.9378, 0.1925, 0.1713, 0.1941], atol=1e-4)
    np.testing.assert_allclose(M[0, 1:], [-0.4044, 0.1006, -0.0025, 0.0, 0.0], atol=1e-4)


# Universal Robots, "DH parameters for calculations of kinematics and dynamics": centres of
# mass in the standard DH frame i (as robotik's models store them, re-expressed)
UR_COMS = {
    "UR3": [(0, -0.02, 0), (0.13, 0, 0.1157), (0.05, 0, 0.0238), (0, 0, 0.01), (0, 0, 0.01),
            (0, 0, -0.02)],
    "UR5": [(0, -0.02561, 0.00193), (0.2125, 0, 0.11336), (0.15, 0, 0.0265),
            (0, -0.0018, 0.01634), (0, 0.0018, 0.01634), (0, 0, -0.001159)],
    "UR10": [(0.021, 0, 0.027), (0.38, 0, 0.158), (0.24, 0, 0.068), (0, 0.007, 0.018),
             (0, 0.007, 0.018), (0, 0, -0.026)],
}


@pytest.mark.parametrize("factory", [ur3, ur5, ur10])
def test_ur_published_centres_of_mass_in_the_dh_frames(factory, rng):
    robot = factory()
    rows = robot.dh.rows
    published = np.array(UR_COMS[robot.name])
    for q in rng.uniform(-3, 3, (3, 6)):
        F = robot.link_frames(q)
        T = np.eye(4)
        for i in range(6):  # standard DH frame i, written out: Rz Tz Tx Rx
            theta, d, a, alpha = rows[i, 0] + q[i], rows[i, 1], rows[i, 2], rows[i, 3]
            ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
            T = T @ np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st],
                              [0, sa, ca, d], [0, 0, 0, 1.0]])
            stored = F[i + 1, :3, :3] @ robot.chain.coms[i] + F[i + 1, :3, 3]
            np.testing.assert_allclose(stored, T[:3, :3] @ published[i] + T[:3, 3],
                                       atol=1e-14)


def test_ur3_limits_are_the_urdfs_as_documented():
    # the docstring: example-robot-data's UR3 URDF carries the UR10's speeds and efforts
    r = ur3()
    np.testing.assert_array_equal(r.effort_limits, ur10().effort_limits)
    np.testing.assert_array_equal(r.effort_limits, [330, 330, 150, 54, 54, 54])
    assert "56, 56, 28, 12, 12, 12 N m" in (ur3.__doc__ or "")
    published = r.replace(effort_limits=[56, 56, 28, 12, 12, 12],
                          velocity_limits=np.deg2rad([180, 180, 180, 360, 360, 360]))
    np.testing.assert_array_equal(published.effort_limits, [56, 56, 28, 12, 12, 12])
    np.testing.assert_array_equal(published.chain.masses, r.chain.masses)


@pytest.mark.parametrize("factory", [irb1100, ur5, puma560])
def test_models_share_no_mutable_arrays(factory):
    a, b = factory(), factory()
    for key in a.chain.__dataclass_fields__:
        x, y = getattr(a.chain, key), getattr(b.chain, key)
        assert not x.flags.writeable, key
        assert not np.shares_memory(x, y), key
    assert not a.dh.rows.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        a.chain.masses[0] = 99.0


def test_editing_the_dh_rows_returned_changes_no_robot():
    rows = irb1100_dh_rows("0.58")
    rows[:] = 0.0
    assert irb1100_dh_rows("0.58")[0, 3] == 0.327
    np.testing.assert_allclose(irb1100().forward_kinematics(np.zeros(6))[:3, 3] * 1000,
                               [364, 0, 617], atol=1e-12)
