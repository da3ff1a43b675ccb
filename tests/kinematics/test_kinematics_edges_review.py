"""Second review of the kinematics edges: Cartesian paths in a forced configuration and
with coarse steps, resolved-rate durations, gimbal lock of the analytic Jacobian, and the
closed form at exact boundary poses (stretched elbow, q5 = 0, wrist centre on axis 1)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from robotik.errors import GimbalLockWarning, SingularityError
from robotik.kinematics import (
    analytic_jacobian,
    cartesian_path,
    confdata_from_joints,
    forward_kinematics,
    jacobian,
    opw_inverse,
    opw_singularity_factors,
    resolved_rate,
    singularities,
)
from robotik.models import irb1100
from robotik.rotations import euler_from_matrix, euler_rate_matrix


@pytest.fixture(scope="module")
def robot():
    return irb1100()


def _stretched_q3(robot) -> float:
    p = robot.opw_parameters
    return float(-np.pi / 2 - np.arctan2(p.a2, p.c3))  # -88.09 deg (reference table)


# ------------------------------------------------------------------ cartesian_path, cfx
@pytest.mark.parametrize("q4_deg", [100.0, -100.0])
@pytest.mark.parametrize("cfx", [1, 6])
def test_forced_cfx_starts_from_its_own_in_range_solution(robot, q4_deg, cfx):
    # q4 = 100 deg in cfx 0: cfx 1 and 6 have q4 = -80 deg (in range) or 280 deg (beyond
    # 230 deg). The path used to start from the copy nearest cfx 0's q4, exactly half a turn
    # away, and failed at step 0: "joint 4 leaves its range at step 0 (280.0 deg)".
    q = np.deg2rad([100.0, 10.0, -20.0, q4_deg, 40.0, 30.0])
    T0 = robot.forward_kinematics(q)
    T1 = T0.copy()
    T1[2, 3] += 0.01
    sols = robot.inverse_kinematics(T0)
    assert sols.valid[cfx]
    path = cartesian_path(robot, T0, T1, 5, cfx=cfx)
    assert path.success and path.cfx == cfx
    np.testing.assert_allclose(path.q[0], sols.q[cfx], atol=1e-9)
    assert abs(np.rad2deg(path.q[0, 3])) < 90.0  # -80 deg (cfx 1), -84.6 deg (cfx 6), or +
    assert np.all(robot.within_limits(path.q))
    assert np.all(confdata_from_joints(robot.opw_parameters, path.q)[:, 3] == cfx)
    np.testing.assert_allclose(robot.forward_kinematics(path.q), path.T, atol=1e-9)


# ------------------------------------------------------------------ cartesian_path, jumps
def test_coarse_steps_far_from_singularities_are_not_a_singularity(robot):
    # q1 0 -> 60 deg in 3 steps: 0.52 rad per step with every factor >= 0.49. This used to
    # raise SingularityError "passing close to the shoulder singularity" (singularity =
    # "shoulder") although the line is nowhere near axis 1.
    T0 = robot.forward_kinematics(np.deg2rad([0, 10, -20, 0, 40, 0]))
    T1 = robot.forward_kinematics(np.deg2rad([60, 10, -20, 0, 40, 0]))
    path = cartesian_path(robot, T0, T1, 3, on_failure="report")
    assert not path.success and path.step == 1
    assert path.singularity is None and path.cfx_after is None
    assert "too coarse" in path.message and path.factors.min() > 0.4
    with pytest.raises(ValueError, match=r"move by 0\.524 rad from step 0 to step 1 of 3 .* "
                                         r"away from every singularity"):
        cartesian_path(robot, T0, T1, 3)
    fine = cartesian_path(robot, T0, T1, 11)  # more steps: the same line succeeds
    assert fine.success
    np.testing.assert_allclose(np.rad2deg(fine.q[-1]), [60, 10, -20, 0, 40, 0], atol=1e-9)


@pytest.mark.parametrize("n_steps", [2, 3])
def test_a_crossing_between_coarse_samples_is_still_named(robot, n_steps):
    # q5 = 20 deg -> -20 deg: both samples have |sin q5| = 0.34, but the line crosses q5 = 0
    # between them (found by the bisection)
    T0 = robot.forward_kinematics(np.deg2rad([0, 10, -20, 0, 20, 0]))
    T1 = robot.forward_kinematics(np.deg2rad([0, 10, -20, 0, -20, 0]))
    path = cartesian_path(robot, T0, T1, n_steps, on_failure="report")
    assert not path.success and path.singularity == "wrist" and path.cfx_after == 1
    with pytest.raises(SingularityError, match="jumps across the wrist singularity"):
        cartesian_path(robot, T0, T1, n_steps)


# ------------------------------------------------------------------ resolved_rate, t and dt
def test_resolved_rate_refuses_a_step_longer_than_the_duration(robot):
    q0 = np.deg2rad([0, 10, -20, 0, 40, 0])
    twist = lambda t, q: np.array([0.1, 0.0, 0.0, 0.0, 0.0, 0.0])  # noqa: E731
    # t = 0.01 s with dt = 1 s used to integrate one step of 1 s (100 times t): the TCP
    # moved 0.1 m instead of 1 mm
    with pytest.raises(ValueError, match=r"Expected dt <= t, got dt = 1 s > t = 0\.01 s"):
        resolved_rate(robot, q0, twist, t=0.01, dt=1.0)
    one = resolved_rate(robot, q0, twist, t=0.01, dt=0.01)
    assert one.t.tolist() == [0.0, 0.01] and one.iterations == 1
    moved = robot.forward_kinematics(one.q[-1])[:3, 3] - robot.forward_kinematics(q0)[:3, 3]
    np.testing.assert_allclose(moved, [1e-3, 0.0, 0.0], atol=1e-5)
    # t not a multiple of dt: round(t / dt) steps, the last sample within dt / 2 of t
    res = resolved_rate(robot, q0, twist, t=1.0, dt=0.3)
    np.testing.assert_allclose(res.t, [0.0, 0.3, 0.6, 0.9])


# ------------------------------------------------------------------ analytic Jacobian
def test_analytic_jacobian_refuses_what_euler_from_matrix_calls_a_lock(robot):
    # intrinsic XYZ is locked at q = 0 (R = Ry(90 deg)); q5 = 1e-14 leaves |cos b| = 1e-14,
    # where euler_from_matrix sets the third angle to 0 (a = 1.2 instead of -2.44). With
    # tol = 0 the old floor of 1e-15 let it through: rates of 9e13 for angles that jump.
    q = np.array([0.0, 0.0, 0.0, 0.7, 1e-14, 0.5])
    with pytest.warns(GimbalLockWarning):
        euler_from_matrix(forward_kinematics(robot, q)[:3, :3], "XYZ", extrinsic=False)
    with pytest.raises(SingularityError, match="at gimbal lock"):
        analytic_jacobian(robot, q, "XYZ", extrinsic=False, tol=0.0)
    # 100 times further from the lock the angles are continuous and the rates are answered
    q[4] = 1e-12
    Ja = analytic_jacobian(robot, q, "XYZ", extrinsic=False, tol=0.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error", GimbalLockWarning)
        phi = euler_from_matrix(forward_kinematics(robot, q)[:3, :3], "XYZ", extrinsic=False)
    E = euler_rate_matrix(phi, "XYZ", extrinsic=False)
    J = jacobian(robot, q)
    np.testing.assert_allclose(E @ Ja[3:], J[3:], atol=1e-3)  # rows of about 7.6e11
    np.testing.assert_array_equal(Ja[:3], J[:3])


# ------------------------------------------------------------------ closed form at boundaries
def test_opw_at_the_exactly_stretched_elbow(robot):
    q = np.array([0.2, 0.3, _stretched_q3(robot), 0.4, 0.5, 0.6])
    assert abs(float(opw_singularity_factors(robot.opw_parameters, q)[1])) < 1e-15
    assert [s.kind for s in singularities(robot, q)] == ["elbow"]
    sols = robot.inverse_kinematics(robot.forward_kinematics(q))
    # elbow up and down coincide: one solution per shoulder and wrist, the others merged
    assert sols.valid.tolist() == [True, True, False, False, True, True, False, False]
    assert sols.status[2:4].tolist() == ["merged"] * 2
    assert sols.duplicate_of[[2, 3, 6, 7]].tolist() == [0, 1, 4, 5]
    assert sols.elbow_singular[sols.valid].all()
    np.testing.assert_allclose(sols.best, q, atol=1e-12)
    assert np.nanmax(sols.error) < 1e-14


def test_opw_at_q5_zero_keeps_q4_of_q_near_and_the_sum(robot):
    q = np.array([0.2, 0.3, -0.5, 0.4, 0.0, 0.6])
    T = robot.forward_kinematics(q)
    sols = robot.inverse_kinematics(T, q_near=[0.2, 0.3, -0.5, 1.0, 0.0, 0.0])
    assert sols.valid[0] and not sols.valid[1] and sols.duplicate_of[1] == 0
    np.testing.assert_allclose(sols.q[0], [0.2, 0.3, -0.5, 1.0, 0.0, 0.0], atol=1e-12)
    assert abs(sols.q[0, 3] + sols.q[0, 5] - 1.0) < 1e-12  # q4 + q6 of the pose
    raw = opw_inverse(robot.opw_parameters, T, q_near=[0, 0, 0, 1.0, 0, 0])
    np.testing.assert_allclose(raw[0], raw[1], atol=1e-15)  # the two wrist slots coincide
    batch = opw_inverse(robot.opw_parameters, np.stack([T, T]), q_near=[0, 0, 0, 1.0, 0, 0])
    np.testing.assert_allclose(batch[1], raw, atol=1e-15)


def test_opw_with_the_wrist_centre_on_axis_1_keeps_q1_of_q_near(robot):
    # q2 with r = 0 for q3 = -60 deg (as in test_kinematics_edges)
    q = np.array([0.7, np.deg2rad(-14.543651323143724), -np.pi / 3, 0.4, 0.5, 0.6])
    assert abs(float(opw_singularity_factors(robot.opw_parameters, q)[0])) < 1e-12
    T = robot.forward_kinematics(q)
    sols = robot.inverse_kinematics(T, q_near=[0.7, 0, 0, 0, 0, 0])
    # front and back shoulder coincide on axis 1 (q1 is free): the back slots are merged
    assert sols.valid.tolist() == [True] * 4 + [False] * 4
    assert sols.duplicate_of[4:].tolist() == [0, 1, 2, 3]
    assert sols.shoulder_singular[:4].all()
    np.testing.assert_allclose(sols.best, q, atol=1e-9)
    np.testing.assert_allclose(sols.q[:4, 0], 0.7, atol=1e-12)


@pytest.mark.parametrize("kind", ["wrist", "elbow", "shoulder"])
def test_singularity_flags_of_all_8_configurations_agree_with_singularities(robot, kind):
    # near a singular set: the IK flags of every slot equal the closed-form classification;
    # the elbow and shoulder factors are shared by all configurations (|sin(theta3 + psi3)|
    # and |r| depend on the wrist centre only), the wrist factor by each wrist pair
    q = np.deg2rad([20.0, 10.0, -30.0, 40.0, 50.0, 60.0])
    if kind == "wrist":
        q[4] = 1e-9
    elif kind == "elbow":
        q[2] = _stretched_q3(robot) + 1e-9
    else:
        q[1], q[2] = np.deg2rad(-14.543651323143724), -np.pi / 3
    sols = robot.inverse_kinematics(robot.forward_kinematics(q), within_limits=False)
    flags = {"wrist": sols.wrist_singular, "elbow": sols.elbow_singular,
             "shoulder": sols.shoulder_singular}[kind]
    for k in range(8):
        if not sols.valid[k]:
            continue
        found = [s.kind for s in singularities(robot, sols.q[k], tol=1e-6)]
        assert (kind in found) == bool(flags[k]), (k, found)
    wrist_pair = np.flatnonzero(sols.valid) < 2
    expected = wrist_pair if kind == "wrist" else np.ones(wrist_pair.shape, dtype=bool)
    assert flags[sols.valid].tolist() == expected.tolist()


def test_all_turns_refuses_limits_with_millions_of_copy_combinations() -> None:
    """Limits in degrees gave 4.2e10 copy combinations per configuration: the process ran out
    of memory. Real multi-turn ranges still list every copy."""
    robot = irb1100()
    T = robot.forward_kinematics(np.full(6, 0.3))
    sols = robot.inverse_kinematics(T, all_turns=True)
    assert sols.q.shape == (96, 6)  # 8 configurations x 12 copy combinations
    assert np.isfinite(sols.q[sols.valid]).all()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # (the limits look like degrees: they are)
        in_degrees = robot.replace(lower=np.degrees(robot.lower), upper=np.degrees(robot.upper))
    with pytest.raises(ValueError, match=r"at most 4096 combinations .* got 4\.248e\+10"):
        in_degrees.inverse_kinematics(T, all_turns=True)
