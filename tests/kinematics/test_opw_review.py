"""Review of the OPW inverse kinematics at its edges: confdata of singular solutions, merging.

At a singular pose two configurations meet and one of the three factors of det J
(``r``, ``sin(theta3 + psi3)``, ``sin theta5``) is zero; the joint angles the closed form
returns leave it at rounding level (~1e-16) of either sign. The label of every valid
solution (its slot, cfx) must still equal ``confdata_from_joints`` of its joint angles, so
that a configuration can be selected by the confdata computed from joint angles.

Arms: the IRB 1100 and PUMA 560 of ``robotik.models`` (``b != 0``, offsets on axes 1, 2, 3,
6) and, as chains built here from their OPW parameters (ROS-Industrial
``opw_parameters_*.yaml``), arms with a large elbow offset ``psi3`` (IRB 6640), mirrored
joint directions (KUKA KR 16) and offsets with signs (FANUC LR Mate 200iD). Every solution is
also checked against the forward kinematics of Pinocchio (the robot models through
``robotik.interop``) or of the chain, to 1e-10.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from test_ik_opw_robots import ROBOTS as PUBLISHED

from robotik.interop.pinocchio import to_pinocchio
from robotik.kinematics import (
    Chain,
    OPWParameters,
    confdata_from_joints,
    opw_forward,
    opw_inverse,
    opw_singularity_factors,
)
from robotik.models import irb1100, puma560
from robotik.robots import SerialRobot

HALF_PI = math.pi / 2
#: three of the published parameter sets (one per manufacturer; KUKA's signs, FANUC's
#: offset of joint 6)
PARAMS = {name: PUBLISHED[name] for name in
          ("ABB IRB 6640-235/2.55", "KUKA KR 16-2", "FANUC LR Mate 200iD")}
KINDS = ("wrist", "wrist at pi", "elbow stretched", "elbow folded", "shoulder")
#: on the singularity and within rounding of it (rad, or m for the shoulder)
DISTANCES = (0.0, 1e-16, -1e-16, 1e-15, -1e-15, 1e-13, -1e-13)


def _trans(x: float = 0.0, y: float = 0.0, z: float = 0.0) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = x, y, z
    return T


def _opw_robot(name: str) -> SerialRobot:
    """The paper's joint chain (zero = arm straight up) of ``PARAMS[name]``."""
    p = PARAMS[name]
    y, z = [0, 1.0, 0], [0, 0, 1.0]
    placements = np.array([np.eye(4), _trans(x=p.a1, z=p.c1), _trans(y=p.b, z=p.c2),
                           _trans(x=p.a2, z=p.c3), np.eye(4), np.eye(4)])
    axes = np.array([z, y, y, z, y, z]) * np.array(p.signs, dtype=float)[:, None]
    # theta = s q - o: a rotation by theta about a is one by q - s o about s a
    chain = Chain(placements=placements, axes=axes, prismatic=[False] * 6,
                  offsets=-np.array(p.signs) * np.array(p.offsets), flange=_trans(z=p.c4))
    return SerialRobot(chain=chain, name=name)


def _robot(name: str) -> SerialRobot:
    models = {"IRB 1100": irb1100, "PUMA 560": puma560}
    return models[name]() if name in models else _opw_robot(name)


ROBOTS = ("IRB 1100", "PUMA 560", *PARAMS)


def _singular_q(p: OPWParameters, kind: str, d: float, q: np.ndarray) -> np.ndarray:
    """The joint angles ``q`` with one changed to put them at distance ``d`` (rad, or m
    for the shoulder) from a singularity."""
    t = np.array(p.signs) * q - np.array(p.offsets)  # model angles theta
    k, psi3 = math.hypot(p.a2, p.c3), math.atan2(p.a2, p.c3)
    if kind == "wrist":
        t[4] = d
    elif kind == "wrist at pi":
        t[4] = math.pi - d
    elif kind == "elbow stretched":
        t[2] = d - psi3
    elif kind == "elbow folded":
        t[2] = math.pi - d - psi3
    else:  # shoulder: r = a1 + A sin t2 + B cos t2 = d (the forearm reaches back to axis 1)
        A, B = p.c2 + k * math.cos(t[2] + psi3), k * math.sin(t[2] + psi3)
        if abs(d - p.a1) >= math.hypot(A, B):
            t[2] = math.pi / 3 - psi3
            A, B = p.c2 + k * math.cos(t[2] + psi3), k * math.sin(t[2] + psi3)
        t[1] = math.asin((d - p.a1) / math.hypot(A, B)) - math.atan2(B, A)
    return np.array(p.signs) * (t + np.array(p.offsets))


def _random_q(rng: np.random.Generator) -> np.ndarray:
    q = rng.uniform(-2.5, 2.5, 6)
    q[4] = rng.uniform(0.3, 2.5) * rng.choice([-1.0, 1.0])
    return q


def _pinocchio_fk(robot: SerialRobot, q: np.ndarray) -> np.ndarray:
    model, tcp = to_pinocchio(robot)
    data = model.createData()
    out = np.empty((len(q), 4, 4))
    for i, qi in enumerate(q):
        pin.framesForwardKinematics(model, data, qi)
        out[i] = data.oMf[tcp].homogeneous
    return out


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("name", ROBOTS)
def test_confdata_of_every_solution_is_that_of_its_joint_angles(name: str, kind: str) -> None:
    # found in review: at the stretched arm of the IRB 6640 every solution was labelled
    # "in front of the lower arm" (cfx 0) while confdata_from_joints of its q said cfx 2
    # (sin(theta3 + psi3) = -8e-17); at q5 = 0 and with the wrist centre on axis 1 the same
    # with the wrist (q5 = -1e-13 in slot 0) and shoulder bits
    robot = _robot(name)
    p = robot.opw_parameters
    rng = np.random.default_rng(11)
    independent = _pinocchio_fk if name in ("IRB 1100", "PUMA 560") else (
        lambda r, q: r.forward_kinematics(q))
    poses, singles = [], []
    for d in DISTANCES:
        for _ in range(3):
            q = _singular_q(p, kind, d, _random_q(rng))
            T = robot.forward_kinematics(q)
            sols = robot.inverse_kinematics(T, within_limits=False)
            assert sols.valid.any()
            q_ok = sols.q[sols.valid]
            np.testing.assert_array_equal(
                confdata_from_joints(p, q_ok), np.asarray(sols.confdata)[sols.valid],
                err_msg=f"{name}, {kind}, d={d:g}: slots {np.flatnonzero(sols.valid)}")
            assert np.abs(independent(robot, q_ok) - T).max() <= 1e-10, (name, kind, d)
            poses.append(T)
            singles.append(sols)
    # the batch (numpy columns) agrees with the single poses (float columns)
    batch = robot.inverse_kinematics(np.array(poses), within_limits=False)
    np.testing.assert_array_equal(batch.valid, [s.valid for s in singles])
    np.testing.assert_array_equal(batch.confdata_values[batch.valid],
                                  np.concatenate([s.confdata_values[s.valid] for s in singles]))
    np.testing.assert_array_equal(confdata_from_joints(p, batch.q[batch.valid]),
                                  batch.confdata_values[batch.valid])
    np.testing.assert_allclose(batch.q[batch.valid],
                               np.concatenate([s.q[s.valid] for s in singles]),
                               rtol=0.0, atol=1e-12)


def test_wrist_singular_rows_carry_the_sign_of_their_label() -> None:
    # at |sin q5| < 1e-12 only q4 + q6 is fixed and q4 = q_near[3]; q5 came out with the
    # sign of the pose's rounding in both rows: q5 = -1e-13 in row 0 (cfx 0 says q5 >= 0)
    robot = irb1100()
    p = robot.opw_parameters
    for q5 in (-1e-13, -1e-15, 1e-13, math.pi - 1e-13, -math.pi + 1e-13):
        q = np.array([0.3, 0.2, -0.4, 0.5, q5, 0.6])
        T = opw_forward(p, q)
        sols = opw_inverse(p, T, q_near=q)[:2]  # the arm configuration of q (cfx 0 and 1)
        s5 = np.asarray(opw_singularity_factors(p, sols)[2])
        assert s5[0] >= 0.0 and s5[1] <= 0.0 and abs(s5[0]) < 1e-12, (q5, s5)
        np.testing.assert_allclose(sols[:, 3], 0.5, rtol=0.0, atol=1e-15)  # q4 = q_near[3]
        np.testing.assert_allclose(opw_forward(p, sols), np.broadcast_to(T, (2, 4, 4)),
                                   rtol=0.0, atol=1e-11)
        assert int(confdata_from_joints(p, sols[0])[3]) == 0


@pytest.mark.parametrize(("singular_tol", "flagged"), [(1e-6, True), (1e-13, False),
                                                      (1e-20, False)])
def test_coinciding_branches_are_merged_whatever_the_flag_tolerance(
        singular_tol: float, flagged: bool) -> None:
    # found in review: with singular_tol=1e-13 the wrist pose q5 = 5e-13 gave 8 valid
    # solutions, slots 0 and 1 the same one (8.8e-13 rad apart), not merged
    robot = irb1100()
    T = robot.forward_kinematics([0.3, 0.2, -0.4, 0.5, 5e-13, 0.6])
    sols = robot.inverse_kinematics(T, singular_tol=singular_tol)
    assert sols.n_valid == 7
    assert sols.status[1] == "merged" and sols.duplicate_of[1] == 0
    assert bool(sols.wrist_singular[0]) == flagged


def _quadrant_margin(q: np.ndarray) -> float:
    """Distance (rad) of q1, q4, q6 from the nearest multiple of 90 deg (a cf boundary)."""
    x = q[[0, 3, 5]] / HALF_PI
    return float(np.min(np.abs(x - np.round(x)))) * HALF_PI


@given(u=st.lists(st.floats(-1.0, 1.0), min_size=6, max_size=6),
       kind=st.sampled_from(("none", "wrist", "elbow stretched", "shoulder")),
       robot_name=st.sampled_from(("IRB 1100", "PUMA 560")))
def test_property_select_the_configuration_by_its_confdata(u: list[float], kind: str,
                                                           robot_name: str) -> None:
    # ABB's way: the confdata [cf1, cf4, cf6, cfx] of the joint angles a pose was taught
    # with picks exactly one of all the in-range solutions (all_turns), and it is that pose
    # (the folded elbow and q5 = 180 deg lie outside both arms' joint ranges)
    robot = _robot(robot_name)
    p = robot.opw_parameters
    lo, hi = robot.lower, robot.upper
    q = lo + (np.array(u) + 1.0) / 2.0 * (hi - lo)
    if kind != "none":
        q = _singular_q(p, kind, 0.0, q)
        q = q + 2.0 * np.pi * np.round((np.clip(q, lo, hi) - q) / (2.0 * np.pi))
        assume(bool(np.all((q >= lo) & (q <= hi))))
    assume(_quadrant_margin(q) > 1e-6)  # cf of a joint within rounding of 90 deg k: a tie
    T = robot.forward_kinematics(q)
    sols = robot.inverse_kinematics(T, q_near=q, all_turns=True)
    conf = confdata_from_joints(p, q)
    hit = np.flatnonzero(sols.valid & np.all(np.asarray(sols.confdata) == conf, axis=-1))
    assert hit.size == 1, (conf, np.asarray(sols.confdata)[sols.valid])
    q_hit = sols.q[hit[0]]
    assert np.abs(robot.forward_kinematics(q_hit) - T).max() <= 1e-10
    np.testing.assert_array_equal(confdata_from_joints(p, sols.q[sols.valid]),
                                  np.asarray(sols.confdata)[sols.valid])
    if kind == "none" and not sols.singular[hit[0]]:
        np.testing.assert_allclose(q_hit, q, atol=1e-8)


def test_lateral_offset_shoulder_singularity_is_one_configuration() -> None:
    # found in review (PUMA 560, b = 0.15 m): with the wrist centre on the cylinder of
    # radius b about axis 1, c_x^2 + c_y^2 - b^2 rounds to +-1e-17 m^2; rounded below 0 the
    # front and back shoulder merged, rounded above 0 its sqrt (3e-9 m) parted them by 2e-7
    # rad: 8 solutions instead of 4, and q4 = 170 deg (its upper limit) of the pose's own
    # configuration came back 1e-7 rad beyond the limit, so that slot was dropped
    robot = puma560()
    p = robot.opw_parameters
    rng = np.random.default_rng(5)
    lo, hi = robot.lower, robot.upper
    for _ in range(40):
        q = _singular_q(p, "shoulder", 0.0, rng.uniform(lo, hi))
        q[3] = hi[3]  # at its limit
        T = robot.forward_kinematics(q)
        sols = robot.inverse_kinematics(T, q_near=q, within_limits=False)
        assert sols.n_valid == 4 and np.all(sols.duplicate_of[4:] == np.arange(4)), sols
        c = int(confdata_from_joints(p, q)[3])
        np.testing.assert_allclose(sols.q[c], q, rtol=0.0, atol=1e-9)
        assert robot.inverse_kinematics(T, q_near=q).valid[c] == bool(
            np.all((q >= lo) & (q <= hi)))
        # (wrapped: joint 6 of the other configurations, copies near q, may exceed 2 pi)
        q_wrapped = np.angle(np.exp(1j * sols.q[sols.valid]))
        assert np.abs(robot.forward_kinematics(q_wrapped) - T).max() <= 1e-12
