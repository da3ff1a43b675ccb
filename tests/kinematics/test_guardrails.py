"""Guardrails for students: degrees passed as radians, IK results that explain themselves,
gimbal locks that are named, and "valid" that is always verified."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from robotik.errors import DegreesWarning, SingularityError
from robotik.kinematics import (
    analytic_jacobian,
    forward_kinematics,
    jacobian,
    jacobian_derivative,
    link_frames,
    solve_ik,
)
from robotik.models import irb1100, planar, scara

WORKED_DEG = [20, 10, -30, 40, 50, 60]


# ------------------------------------------------------------------ degrees
@pytest.mark.parametrize("call", [
    lambda r, q: forward_kinematics(r, q),
    lambda r, q: link_frames(r, q),
    lambda r, q: jacobian(r, q),
    lambda r, q: jacobian_derivative(r, q, np.zeros(6)),
    lambda r, q: r.forward_kinematics(q),
    lambda r, q: r.check_q(q),
    lambda r, q: solve_ik(r, np.eye(4), q, max_iterations=1),
    lambda r, q: r.inverse_kinematics(r.forward_kinematics(np.zeros(6)), q_near=q),
], ids=["fk", "frames", "jacobian", "jacobian_derivative", "robot.fk", "check_q", "solve_ik",
        "q_near"])
@pytest.mark.parametrize("batch", [False, True])
def test_degrees_warn_with_the_fix(call, batch: bool) -> None:
    robot = irb1100()
    q = np.array(WORKED_DEG, dtype=float)  # degrees where radians belong
    if batch:
        q = np.stack([np.zeros(6), q])
    with pytest.warns(DegreesWarning, match=r"joint 1 = 20, joint 2 = 10, joint 3 = -?30 looks "
                                            r"like degrees \(larger than 2 pi = 6\.283\); "
                                            r"robotik uses radians: pass np\.radians\("):
        call(robot, q)


def test_radians_do_not_warn() -> None:
    robot = irb1100()
    with warnings.catch_warnings():
        warnings.simplefilter("error", DegreesWarning)
        robot.forward_kinematics(np.deg2rad(WORKED_DEG))
        robot.forward_kinematics(np.full((3, 6), 2.0 * np.pi))  # exactly one turn
        # axis 6 of the IRB 1100 turns +-400 deg: 6.9 rad is within its range
        robot.forward_kinematics([0.0, 0.0, 0.0, 0.0, 0.0, 6.9])
        # a prismatic joint's values are metres, whatever their size
        scara().forward_kinematics([0.0, 0.0, 12.0, 0.0])
        planar([1.0]).forward_kinematics([6.0])


def test_degrees_warning_names_only_the_suspicious_joints() -> None:
    with pytest.warns(DegreesWarning, match=r"^q: joint 2 = 90 looks like") as record:
        planar([1.0, 1.0]).forward_kinematics([0.5, 90.0])
    assert len(record) == 1 and issubclass(record[0].category, UserWarning)


# ------------------------------------------------------------------ IK results explain
def test_ik_solutions_say_which_are_outside_the_limits() -> None:
    robot = irb1100()
    # leaning far forward: four of the eight configurations need q2 or q3 beyond range
    T = robot.forward_kinematics(np.deg2rad([0, 100, -30, 0, 110, 0]))
    loose = robot.inverse_kinematics(T, within_limits=False)
    inside = loose.within_limits
    assert loose.valid.all() and inside.tolist() == [True, True, False, False, False, False,
                                                      True, True]
    text = repr(loose)
    assert text.splitlines()[0] == ("IKSolutions(IRB 1100-4/0.58: 8 of 8 slots valid): 8 "
                                    "solutions, 4 within the joint limits, outside: slots "
                                    "2, 3, 4, 5")
    assert text.splitlines()[1].split() == ["slot", "cfx", "confdata", "shoulder", "elbow",
                                            "wrist", "limits", "error", "q", "(deg)"]
    for k, row in enumerate(text.splitlines()[2:]):
        assert row.split()[0] == str(k)
        assert ("within" if inside[k] else "outside") in row
        assert f"{loose.error[k]:.1e}" in row
    assert np.all(loose.error < 1e-12)
    # within the limits (the default): the same four are solutions, but not valid
    sols = robot.inverse_kinematics(T)
    assert np.array_equal(sols.valid, inside) and sols.n_solutions == 8
    assert np.all(sols.status[~inside] == "outside joint ranges")
    head = repr(sols).splitlines()[0]
    assert head == ("IKSolutions(IRB 1100-4/0.58: 4 of 8 slots valid): 8 solutions, 4 within "
                    "the joint limits, outside: slots 2, 3, 4, 5")
    assert np.isnan(sols.q[~inside]).all()


def test_slots_without_a_solution_have_nan_joints_and_no_confdata() -> None:
    robot = irb1100()
    far = np.eye(4)
    far[0, 3] = 2.0
    sols = robot.inverse_kinematics(far)
    assert not sols.valid.any() and np.isnan(sols.q).all() and np.isnan(sols.error).all()
    assert sols.confdata.mask[..., :3].all() and not sols.confdata.mask[..., 3].any()
    assert sols.confdata.tolist()[3] == [None, None, None, 3]
    assert repr(sols).splitlines()[2].split()[:7] == ["0", "0", "[", "-,", "-,", "-,", "0]"]
    valid = robot.inverse_kinematics(robot.forward_kinematics(np.deg2rad(WORKED_DEG)))
    assert valid.confdata.tolist()[4] == [-2, -2, 1, 4]  # plain ints where there is one


def test_ik_result_reprs() -> None:
    robot = irb1100()
    T = robot.forward_kinematics(np.deg2rad(WORKED_DEG))
    one = solve_ik(robot, T, np.deg2rad([10, 0, -20, 30, 40, 50]))
    assert repr(one).startswith(f"IKResult(solved: residual {one.residual:.3g} after "
                                f"{one.iterations} iterations, q within the joint limits; q = [")
    far = np.eye(4)
    far[0, 3] = 3.0
    batch = solve_ik(robot, np.stack([T, far, T]), np.deg2rad([10, 0, -20, 30, 40, 50]))
    lines = repr(batch).splitlines()
    assert lines[0] == ("IKResult(batch shape (3,): 2 of 3 targets solved, 3 within the joint "
                        "limits)")
    assert lines[1].split() == ["target", "solved", "within", "limits", "residual",
                                "iterations"]
    assert lines[3].split()[:3] == ["1", "no", "yes"]


# ------------------------------------------------------------------ valid is verified
def test_analytic_ik_checks_every_branch_by_forward_kinematics() -> None:
    robot = irb1100()
    T = robot.forward_kinematics(np.deg2rad(WORKED_DEG))
    sols = robot.inverse_kinematics(T)
    assert sols.valid.all() and np.all(sols.error <= 1e-12)
    F = robot.forward_kinematics(sols.q)
    assert np.abs(F - T).max() <= 1e-12
    # a tolerance no branch can meet: nothing is valid, and the status says why
    picky = robot.inverse_kinematics(T, tol=1e-300)
    assert not picky.valid.any() and np.all(picky.status == "inaccurate")
    batch = robot.inverse_kinematics(np.stack([T, T]), tol=1e-300)
    assert not batch.valid.any()
    np.testing.assert_allclose(batch.error[0], sols.error, atol=1e-15)


def test_numeric_ik_success_means_the_pose_is_reproduced(rng: np.random.Generator) -> None:
    robot = irb1100()
    q = rng.uniform(robot.lower, robot.upper, (40, 6))
    T = robot.forward_kinematics(q)
    res = solve_ik(robot, T, q + rng.uniform(-0.2, 0.2, q.shape))
    assert res.success.mean() > 0.9
    err = np.abs(robot.forward_kinematics(res.q) - T).max(axis=(-1, -2))
    assert np.all(err[res.success] < 1e-10)
    assert np.all(res.within_limits)


# ------------------------------------------------------------------ gimbal lock
@pytest.mark.parametrize("tol", [1e-9, 0.0])
def test_gimbal_lock_is_named_never_answered(tol: float) -> None:
    robot = irb1100()  # at q = 0 the flange is R = Ry(90 deg): X-Y-Z locked
    with pytest.raises(SingularityError, match=r"'XYZ' \(intrinsic\) at gimbal lock: middle "
                                               r"angle 1\.5708 rad.*use the geometric "
                                               r"jacobian\(\) or another Euler sequence"):
        analytic_jacobian(robot, np.zeros(6), "XYZ", extrinsic=False, tol=tol)
    with pytest.raises(SingularityError, match=r"at gimbal lock \(configuration \(1,\)\)"):
        analytic_jacobian(robot, np.stack([np.deg2rad(WORKED_DEG), np.zeros(6)]), "XYZ",
                          extrinsic=False, tol=tol)
