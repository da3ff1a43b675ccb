"""Singularities of OPW arms with a lateral offset (b != 0) and of arms judged on a task.

1. The closed-form factors of det J hold for every OPW arm, b = 0 or not: det J equals
   -(prod signs) c2 kappa r sin(theta3 + psi3) sin(theta5) on thousands of random
   configurations of every OPW arm (the library's, eight published parameter sets and random
   ones with b != 0 and mixed signs), and each factor's zero set is where sigma_min(J) = 0.
   The PUMA 560 (b = 0.15005 m) used to get only a generic "rank" record.
2. ``task=`` runs the rank test on the task Jacobian: the stretched planar 2R arm is singular
   for its position task (det J_xy = l1 l2 sin q2), which the 6 x 2 Jacobian never shows.
   The teach pendant judges planar arms on their planar task.

Jacobians are cross-checked with Pinocchio (the PUMA through ``to_pinocchio``, a 2R URDF
parsed by Pinocchio itself, example-robot-data's UR5).
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from test_ik_opw_robots import ROBOTS
from test_jacobian_helpers import chain_from_pinocchio, load_model

import robotik.interop.pinocchio
from robotik.kinematics import (
    Chain,
    OPWParameters,
    jacobian,
    opw_singularity_factors,
    singular_values,
    singularities,
)
from robotik.models import irb1100, planar, puma560, scara, ur5
from robotik.plotting import teach_model
from robotik.robots import SerialRobot

HALF_PI = math.pi / 2

#: published OPW parameter sets (test_ik_opw_robots' data), b != 0 for the Staubli TX40
PUBLISHED = {name: ROBOTS[full] for name, full in (
    ("IRB 2400-10", "ABB IRB 2400-10"), ("KUKA KR 6 R700 sixx", "KUKA KR 6 R700 sixx"),
    ("FANUC LR Mate 200iD", "FANUC LR Mate 200iD"), ("Staubli TX40", "Staubli TX40"))}


def _translation(x: float, y: float, z: float) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = x, y, z
    return T


def chain_from_opw(p: OPWParameters) -> Chain:
    """A Chain with the joints of the OPW model (arm straight up at theta = 0: axes z, y, y,
    z, y, z; theta_i = signs_i q_i - offsets_i), built independently of robotik's OPW code."""
    steps = [(0, 0, 0), (p.a1, 0, p.c1), (0, p.b, p.c2), (p.a2, 0, p.c3), (0, 0, 0),
             (0, 0, 0)]
    unit = {"z": (0.0, 0.0, 1.0), "y": (0.0, 1.0, 0.0)}
    axes = [np.multiply(s, unit[a]) for s, a in zip(p.signs, "zyyzyz", strict=True)]
    # a rotation by q + offset about s e is one by s q + s offset about e: offset = -s o
    offsets = [-s * o for s, o in zip(p.signs, p.offsets, strict=True)]
    return Chain(placements=[_translation(*st) for st in steps], axes=axes,
                 prismatic=[False] * 6, offsets=offsets, flange=_translation(0, 0, p.c4))


def random_opw(rng: np.random.Generator) -> OPWParameters:
    """Random OPW geometry with a lateral offset, nonzero a1, a2, c4 and mixed signs."""
    return OPWParameters(
        a1=rng.uniform(-0.2, 0.3), a2=rng.uniform(-0.2, 0.2),
        b=rng.choice([-1.0, 1.0]) * rng.uniform(0.05, 0.3), c1=rng.uniform(0.0, 0.8),
        c2=rng.uniform(0.2, 1.0), c3=rng.uniform(0.1, 1.0), c4=rng.uniform(0.0, 0.2),
        offsets=tuple(rng.uniform(-np.pi, np.pi, 6)),
        signs=tuple(int(s) for s in rng.choice([-1, 1], 6)))


def opw_arms() -> dict[str, Chain]:
    rng = np.random.default_rng(20140501)
    arms = {"irb1100 0.58": irb1100().chain, "irb1100 0.475": irb1100("0.475").chain,
            "puma560": puma560().chain}
    arms.update({name: chain_from_opw(p) for name, p in PUBLISHED.items()})
    arms.update({f"random b != 0 #{k}": chain_from_opw(random_opw(rng)) for k in range(6)})
    return arms


ARMS = opw_arms()
B_NONZERO = [name for name, chain in ARMS.items()
             if chain.opw is not None and chain.opw.parameters.b != 0.0]


def closed_form_det(p: OPWParameters, q: np.ndarray) -> np.ndarray:
    r, s3, s5 = opw_singularity_factors(p, q)
    return -float(np.prod(p.signs)) * p.c2 * math.hypot(p.a2, p.c3) * r * s3 * s5


def test_the_library_and_random_arms_with_b_nonzero_are_opw_shaped() -> None:
    assert puma560().opw_parameters.b == pytest.approx(0.15005)
    assert len(B_NONZERO) == 8  # the PUMA, the TX40 and six random arms
    for chain in ARMS.values():
        assert chain.opw is not None


# --------------------------------------------------------------------- 1. det J, b != 0
@pytest.mark.parametrize("name", sorted(ARMS))
def test_det_jacobian_is_the_product_of_the_three_factors(name: str,
                                                          rng: np.random.Generator) -> None:
    chain = ARMS[name]
    p = chain.opw.parameters
    q = rng.uniform(-np.pi, np.pi, (3000, 6))
    det = np.linalg.det(jacobian(chain, q))
    scale = np.abs(det).max()
    np.testing.assert_allclose(det, closed_form_det(p, q), rtol=0, atol=1e-12 * scale)
    # neither a tool nor a base (nor the frame of the Jacobian) changes det J
    moved = chain.replace(tool=_translation(0.03, -0.05, 0.1), base=_translation(1, 2, 3))
    det_tool = np.linalg.det(jacobian(moved, q[:200], frame="tool"))
    np.testing.assert_allclose(det_tool, det[:200], rtol=0, atol=1e-12 * scale)


def test_puma_shoulder_factor_is_the_textbook_expression(rng: np.random.Generator) -> None:
    """PUMA 560 (standard DH, Corke's angles): r = -(a2 c2 + a3 c23 - d4 s23), and |r| is
    the wrist centre's distance from axis 1 less the offset: sqrt(cx^2 + cy^2 - b^2)."""
    robot = puma560()
    q = rng.uniform(-np.pi, np.pi, (2000, 6))
    r = opw_singularity_factors(robot.opw_parameters, q)[0]
    a2, a3, d4 = 0.4318, 0.0203, 0.4318
    c2, c23, s23 = np.cos(q[:, 1]), np.cos(q[:, 1] + q[:, 2]), np.sin(q[:, 1] + q[:, 2])
    np.testing.assert_allclose(r, -(a2 * c2 + a3 * c23 - d4 * s23), rtol=0, atol=1e-15)
    C = robot.forward_kinematics(q)[:, :3, 3]  # d6 = 0: the flange is the wrist centre
    rho = np.sqrt(C[:, 0] ** 2 + C[:, 1] ** 2 - 0.15005**2)
    np.testing.assert_allclose(np.abs(r), rho, rtol=0, atol=1e-12)


def pinocchio_jacobian(robot: SerialRobot, q: np.ndarray) -> np.ndarray:
    model, fid = robotik.interop.pinocchio.to_pinocchio(robot)
    data = model.createData()
    return np.stack([pin.computeFrameJacobian(model, data, qi, fid, pin.LOCAL_WORLD_ALIGNED)
                     for qi in q])


def test_puma_det_with_pinocchio_jacobians(rng: np.random.Generator) -> None:
    robot = puma560()
    q = rng.uniform(-np.pi, np.pi, (300, 6))
    J_pin = pinocchio_jacobian(robot, q)
    np.testing.assert_allclose(jacobian(robot, q), J_pin, rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(J_pin), closed_form_det(robot.opw_parameters, q),
                               rtol=0, atol=1e-14)


def on_zero_set(p: OPWParameters, kind: str, rng: np.random.Generator) -> np.ndarray:
    """Robot joint angles with one factor exactly zero (model angles theta -> q)."""
    kappa, psi3 = math.hypot(p.a2, p.c3), math.atan2(p.a2, p.c3)
    while True:
        theta = rng.uniform(-np.pi, np.pi, 6)
        theta[4] = rng.choice([-1.0, 1.0]) * rng.uniform(0.3, 2.8)
        theta[2] = rng.uniform(0.3, 2.8) - psi3
        if kind == "wrist":
            theta[4] = rng.choice([0.0, np.pi])
        elif kind == "elbow":
            theta[2] = -psi3 + rng.choice([0.0, np.pi])
        else:  # r = a1 + c2 sin t2 + kappa sin(t2 + t3 + psi3) = 0
            x = -(p.a1 + p.c2 * math.sin(theta[1])) / kappa
            if abs(x) > 0.95:
                continue
            phi = rng.choice([math.asin(x), math.pi - math.asin(x)])
            theta[2] = phi - theta[1] - psi3
            if abs(math.sin(theta[2] + psi3)) < 0.1:
                continue
        q = (theta + np.asarray(p.offsets)) * np.asarray(p.signs)
        return np.remainder(q + np.pi, 2 * np.pi) - np.pi


@pytest.mark.parametrize("kind", ["wrist", "elbow", "shoulder"])
@pytest.mark.parametrize("name", B_NONZERO)
def test_each_factor_vanishes_exactly_where_the_jacobian_loses_rank(
        name: str, kind: str, rng: np.random.Generator) -> None:
    chain = ARMS[name]
    p = chain.opw.parameters
    for _ in range(25):
        q = on_zero_set(p, kind, rng)
        s = singular_values(jacobian(chain, q))
        assert s[-1] / s[0] < 1e-12, (q, s)
        found = {f.kind: f.measure for f in singularities(chain, q)}
        assert kind in found, (q, found)
        # others only where their factor vanishes too (the TX40 folded: c2 = kappa, a1 = 0
        # puts the wrist centre on axis 2, so r = 0 as well)
        assert max(found.values()) <= 1e-12, (q, found)
        generic = singularities(chain, q, method="rank")
        assert [g.kind for g in generic] == ["rank"] and generic[0].rank == 5
        # 1e-4 rad off the zero set: regular, and the measure grows in proportion
        offs = []
        for j in {"wrist": [4], "elbow": [2], "shoulder": [1, 2]}[kind]:
            q_off = q.copy()
            q_off[j] += 1e-4
            offs.append(q_off)
        r_of = [abs(float(opw_singularity_factors(p, x)[0])) for x in offs]
        q_off = offs[int(np.argmax(r_of))] if kind == "shoulder" else offs[0]
        assert singularities(chain, q_off) == []
        near = [f for f in singularities(chain, q_off, tol=1e-2) if f.kind == kind]
        assert len(near) == 1 and 1e-6 < near[0].measure < 1e-3


@pytest.mark.parametrize("name", B_NONZERO)
def test_regular_configurations_are_regular_by_both_tests(name: str,
                                                          rng: np.random.Generator) -> None:
    chain = ARMS[name]
    p = chain.opw.parameters
    q = rng.uniform(-np.pi, np.pi, (200, 6))
    r, s3, s5 = opw_singularity_factors(p, q)
    reach = abs(p.a1) + p.c2 + math.hypot(p.a2, p.c3)
    regular = (np.abs(s5) > 1e-3) & (np.abs(s3) > 1e-3) & (np.abs(r) > 1e-3 * reach)
    assert regular.mean() > 0.9
    for qi in q[regular]:
        assert singularities(chain, qi) == []
        assert singularities(chain, qi, method="rank") == []


def test_puma_reports_the_closed_form_kinds_not_rank() -> None:
    """Before: every PUMA singularity was one anonymous "rank" record."""
    robot = puma560()
    p = robot.opw_parameters
    q = np.array([0.1, 0.2, 0.3, 0.4, 0.0, 0.2])
    found = singularities(robot, q)
    assert [s.kind for s in found] == ["wrist"] and found[0].measure == 0.0
    assert robot.singularities(q)[0].kind == "wrist"
    # arm stretched (theta3 = -psi3) and wrist centre on the offset line (r = 0): q2 with
    # a2 c2 + a3 c23 - d4 s23 = 0 for the stretched elbow
    # (theta3 = q3 + 90 deg, theta2 = q2 - 90 deg; with theta3 = -psi3, r = (c2 + kappa)
    # sin(theta2) = 0 at q2 = 90 deg: the arm stretched straight up beside axis 1)
    q3 = -math.atan2(p.a2, p.c3) - HALF_PI
    q = np.array([0.3, HALF_PI, q3, 0.2, 0.7, 0.1])
    kinds = sorted(s.kind for s in singularities(robot, q))
    assert kinds == ["elbow", "shoulder"], singularities(robot, q)
    shoulder = next(s for s in singularities(robot, q) if s.kind == "shoulder")
    assert "lateral offset b = 0.15 m" in shoulder.description
    assert "along axis 2" in shoulder.description
    # the wrist centre is not on axis 1: it is |b| away from it
    C = robot.forward_kinematics(q)[:3, 3]
    assert math.hypot(C[0], C[1]) == pytest.approx(p.b, abs=1e-12)


def test_b_zero_records_are_unchanged() -> None:
    """The IRB 1100 (b = 0) keeps its records and texts exactly."""
    robot = irb1100()
    q = np.zeros(6)
    q[2] = -HALF_PI - math.atan2(robot.opw_parameters.a2, robot.opw_parameters.c3)
    found = {s.kind: s for s in singularities(robot, q)}
    assert sorted(found) == ["elbow", "shoulder", "wrist"]
    assert found["shoulder"].description == (
        f"shoulder singularity: the wrist centre lies on axis 1 (r = "
        f"{float(opw_singularity_factors(robot.opw_parameters, q)[0]):.3g} m); q1 does not "
        "move the wrist centre")
    assert found["wrist"].measure == 0.0 and found["elbow"].measure < 1e-15
    assert found["shoulder"].rank is None and found["shoulder"].twist is None


# --------------------------------------------------------------------- 2. task Jacobians
def two_link(l1: float = 1.0, l2: float = 0.5) -> SerialRobot:
    return planar([l1, l2])


def test_stretched_2r_arm_is_singular_for_its_position_task() -> None:
    arm = two_link()
    q = np.array([0.3, 0.0])
    assert singularities(arm, q) == []  # the full 6 x 2 Jacobian keeps rank 2
    for task in [(0, 1), "position", [1, 0], np.array([0, 1, 2])]:
        found = singularities(arm, q, task=task)
        assert [(s.kind, s.rank) for s in found] == [("rank", 1)], task
        s = found[0]
        assert s.measure < 1e-15
        assert s.description.startswith("task rank 1 of 2")
        # the lost direction is along the arm (radial), in world coordinates
        np.testing.assert_allclose(np.abs(s.twist), [math.cos(0.3), math.sin(0.3), 0, 0, 0, 0],
                                   atol=1e-12)
        J = jacobian(arm, q)
        np.testing.assert_allclose(J[:3] @ s.direction, 0.0, atol=1e-12)
        np.testing.assert_allclose(s.twist @ J, 0.0, atol=1e-12)
        np.testing.assert_allclose(np.abs(s.direction), np.array([0.5, 1.5]) / math.hypot(
            0.5, 1.5), atol=1e-12)  # (l2, -(l1 + l2)) normalised


def test_2r_position_task_is_the_textbook_determinant(rng: np.random.Generator) -> None:
    arm = two_link(0.7, 0.4)
    for q in rng.uniform(-np.pi, np.pi, (100, 2)):
        Jxy = jacobian(arm, q)[:2]
        assert np.linalg.det(Jxy) == pytest.approx(0.7 * 0.4 * math.sin(q[1]), abs=1e-14)
        s = np.linalg.svd(Jxy, compute_uv=False)
        found = singularities(arm, q, task=(0, 1), tol=1.0)  # tol 1: always a record
        assert found[0].measure == pytest.approx(s[1] / s[0], abs=1e-14)
        if abs(math.sin(q[1])) > 1e-3:
            assert singularities(arm, q, task=(0, 1)) == []


def test_planar_3r_and_4r_with_the_planar_task(rng: np.random.Generator) -> None:
    arm3, arm4 = planar([1.0, 0.8, 0.5]), planar([1.0, 0.8, 0.5, 0.3])
    q4 = rng.uniform(-np.pi, np.pi, 4)
    q4[1:] = np.where(np.abs(np.sin(q4[1:])) < 0.2, 0.5, q4[1:])
    # the full 6 x 4 Jacobian of a planar 4R arm has rank 3 < 4 everywhere
    assert [s.rank for s in singularities(arm4, q4)] == [3]
    assert singularities(arm4, q4, task=(0, 1, 5)) == []
    found = singularities(arm4, [0.4, 0.0, 0.0, 0.0], task=(0, 1, 5))
    assert [s.rank for s in found] == [2]
    # 3R: det J_(x, y, phi) = l1 l2 sin q2 (q3 turns the tool only), as the full J says
    for q in rng.uniform(-np.pi, np.pi, (50, 3)):
        J = jacobian(arm3, q)
        assert np.linalg.det(J[[0, 1, 5]]) == pytest.approx(0.8 * math.sin(q[1]), abs=1e-14)
        np.testing.assert_allclose(singular_values(J[[0, 1, 5]]), singular_values(J),
                                   atol=1e-14)
    assert [s.rank for s in singularities(arm3, [0.4, 0.0, 0.7], task=(0, 1, 5))] == [2]
    assert singularities(arm3, [0.4, 0.6, 0.0], task=(0, 1, 5)) == []
    # the position task of a 3R arm (3 x 3 with a zero row) is always rank deficient
    assert [s.rank for s in singularities(arm3, [0.4, 0.3, 0.7], task="position")] == [2]


def test_task_matrix_in_a_tilted_plane(rng: np.random.Generator) -> None:
    """A 2R arm in the world's y-z plane: the task directions as rows of S (m, 6)."""
    Ry = np.array([[0.0, 0, 1, 0], [0, 1, 0, 0], [-1, 0, 0, 0], [0, 0, 0, 1]])
    arm, tilted = two_link(), two_link().with_base(Ry)
    S = np.zeros((2, 6))
    S[0, 2], S[1, 1] = -1.0, 1.0  # world -z and y: the arm's plane
    for q in [*rng.uniform(-np.pi, np.pi, (5, 2)), np.array([0.2, 0.0])]:
        ref = singularities(arm, q, task=(0, 1), tol=1.0)[0]
        got = singularities(tilted, q, task=S, tol=1.0)[0]
        assert got.measure == pytest.approx(ref.measure, abs=1e-14)
        assert got.rank == ref.rank
    # at the stretched arm: the twist lies in the plane and is orthogonal to every column
    assert got.measure < 1e-15 and abs(got.twist[0]) < 1e-15
    np.testing.assert_allclose(got.twist @ jacobian(tilted, q), 0.0, atol=1e-12)
    # the rows (0, 1) are x (the plane's normal: always 0) and y: rank <= 1 at every q
    assert [s.rank for s in singularities(tilted, [0.2, 0.8], task=(0, 1))] == [1]


def test_position_task_of_a_6r_arm_ignores_the_wrist() -> None:
    robot = puma560()  # the flange is the wrist centre: J_v = [J11, 0]
    p = robot.opw_parameters
    q_wrist = np.array([0.1, 0.2, 0.3, 0.4, 0.0, 0.2])
    assert singularities(robot, q_wrist, task="position") == []
    q_elbow = q_wrist.copy()
    q_elbow[2], q_elbow[4] = -math.atan2(p.a2, p.c3) - HALF_PI, 0.6
    found = singularities(robot, q_elbow, task="position")
    assert [(s.kind, s.rank) for s in found] == [("rank", 2)]
    # the record's twist is a linear velocity the wrist centre cannot have
    np.testing.assert_allclose(found[0].twist[3:], 0.0)
    np.testing.assert_allclose(found[0].twist[:3] @ jacobian(robot, q_elbow)[:3], 0.0,
                               atol=1e-12)


@pytest.mark.parametrize("task", ["pos", "orientation", (), (0, 0), (6,), (-1, 2), [0.0, 1.0],
                                  (True, False), np.ones((2, 6)), np.zeros((2, 5)),
                                  np.eye(7)[:, :6], [[1, 0], [0]], 3])
def test_bad_task_is_refused(task: object) -> None:
    with pytest.raises(ValueError, match="Expected task"):
        singularities(two_link(), [0.1, 0.2], task=task)


def test_task_with_nan_rows_is_refused() -> None:
    S = np.zeros((1, 6))
    S[0, 0] = np.nan
    with pytest.raises(ValueError, match="Expected task"):
        singularities(two_link(), [0.1, 0.2], task=S)
    with pytest.raises(ValueError, match="orthonormal"):
        singularities(two_link(), [0.1, 0.2], task=[[1, 1, 0, 0, 0, 0]])


def test_task_none_keeps_the_old_behaviour() -> None:
    robot = ur5()
    q = np.array([0.3, -1.0, 0.0, 0.4, 0.9, 0.7])  # elbow stretched
    old = [(s.kind, s.rank, s.measure, s.description) for s in singularities(robot, q)]
    assert [(s.kind, s.rank, s.measure, s.description)
            for s in singularities(robot, q, task=None)] == old
    assert singularities(robot, q)[0].description.startswith("rank 5 of 6")


# --------------------------------------------------------------------- Pinocchio
URDF_2R = """<robot name="two_link">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.7 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="tip_joint" type="fixed"><parent link="l2"/><child link="tip"/>
    <origin xyz="0.4 0 0"/></joint>
</robot>"""


def test_2r_urdf_task_jacobian_against_pinocchio(rng: np.random.Generator) -> None:
    model = pin.buildModelFromXML(URDF_2R)
    data = model.createData()
    fid = model.getFrameId("tip")
    robot = SerialRobot.from_urdf(URDF_2R, tip_link="tip")
    for q in [*rng.uniform(-3, 3, (20, 2)), np.array([0.3, 0.0])]:
        J_pin = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)
        np.testing.assert_allclose(jacobian(robot, q), J_pin, rtol=0, atol=1e-12)
        assert np.linalg.det(J_pin[:2]) == pytest.approx(0.28 * math.sin(q[1]), abs=1e-14)
        s = np.linalg.svd(J_pin[:2], compute_uv=False)
        found = singularities(robot, q, task=(0, 1), tol=1.0)[0]
        assert found.measure == pytest.approx(s[1] / s[0], abs=1e-14)
    assert [s.rank for s in singularities(robot, [0.3, 0.0], task=(0, 1))] == [1]
    assert singularities(robot, [0.3, 0.0]) == []


def test_ur5_from_example_robot_data_task_rows_against_pinocchio(
        rng: np.random.Generator) -> None:
    model = load_model("ur5")
    data = model.createData()
    chain, _, fid = chain_from_pinocchio(model, "tool0")
    for q in rng.uniform(-np.pi, np.pi, (10, 6)):
        J_pin = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)
        for task, rows in (("position", [0, 1, 2]), ((3, 4, 5), [3, 4, 5]),
                           ((0, 2, 4), [0, 2, 4])):
            s = np.linalg.svd(J_pin[rows], compute_uv=False)
            found = singularities(chain, q, task=task, tol=1.0)[0]
            assert found.measure == pytest.approx(s[-1] / s[0], rel=1e-9, abs=1e-14)
            np.testing.assert_allclose(found.twist @ J_pin, (s[-1] * found.direction),
                                       atol=1e-10)


# --------------------------------------------------------------------- teach pendant
def test_pendant_shows_the_stretched_2r_arm_as_singular() -> None:
    """Before: measure sigma_min / sigma_max of the 6 x 2 Jacobian, 0.3 at q = (0, 0)."""
    model = teach_model(two_link())
    r = model.readout([0.0, 0.0])["singularity"]
    assert r["kind"] == "rank" and r["measure"] < 1e-15 and r["near"]
    q = np.array([0.3, 1.1])
    expected = singularities(two_link(), q, tol=1.0, task=(0, 1))[0].measure
    assert model.readout(q)["singularity"]["measure"] == pytest.approx(expected, abs=1e-15)
    assert not model.readout(q)["singularity"]["near"]


def test_pendant_planar_4r_is_not_always_singular() -> None:
    """Before: the 6 x 4 Jacobian has rank 3 everywhere: measure 0, "near", at every q."""
    arm = planar([1.0, 0.8, 0.5, 0.3])
    model = teach_model(arm)
    q = np.array([0.4, 0.9, -0.7, 0.5])
    r = model.readout(q)["singularity"]
    assert r["measure"] == pytest.approx(
        singularities(arm, q, tol=1.0, task=(0, 1, 5))[0].measure, abs=1e-15)
    assert r["measure"] > 0.05 and not r["near"]
    assert model.readout([0.4, 0.0, 0.0, 0.0])["singularity"]["measure"] < 1e-15


def test_pendant_planar_task_in_a_tilted_plane_and_with_a_prismatic_joint() -> None:
    Rx = np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])
    model = teach_model(two_link().with_base(Rx))  # plane normal along world -y
    assert model.readout([0.2, 0.0])["singularity"]["measure"] < 1e-15
    assert model.readout([0.2, 0.8])["singularity"]["measure"] == pytest.approx(
        teach_model(two_link()).readout([0.2, 0.8])["singularity"]["measure"], abs=1e-14)
    # a polar RP arm (slide along the radius, perpendicular to axis 1): planar, singular
    # at zero radius (the TCP on axis 1), sigma2 / sigma1 = radius / 1 elsewhere
    rp = Chain(placements=[np.eye(4), np.eye(4)], axes=[[0, 0, 1], [1, 0, 0]],
               prismatic=[False, True])
    assert teach_model(rp).readout([0.4, 0.0])["singularity"]["measure"] < 1e-15
    assert teach_model(rp).readout([0.4, 0.5])["singularity"]["measure"] == pytest.approx(0.5)
    assert singularities(rp, [0.4, 0.0]) == []  # the full 6 x 2 Jacobian: rank 2


def test_pendant_keeps_the_full_jacobian_for_non_planar_arms(rng: np.random.Generator) -> None:
    for robot in (scara(), ur5(), planar([1.0, 0.8, 0.5])):
        model = teach_model(robot)
        for q in rng.uniform(-1.0, 1.0, (3, robot.n_joints)):
            found = min(singularities(robot, q, tol=1.0), key=lambda s: s.measure)
            r = model.readout(q)["singularity"]
            assert r["kind"] == found.kind
            assert r["measure"] == pytest.approx(found.measure, abs=1e-14)


def test_pendant_names_the_puma_singularities() -> None:
    """Before: "rank" for every PUMA configuration."""
    model = teach_model(puma560())
    r = model.readout(np.deg2rad([10, 20, -30, 40, 0, 60]))["singularity"]
    assert r == {"kind": "wrist", "measure": 0.0, "near": True}
    r = model.readout(np.deg2rad([10, 20, -30, 40, 30, 60]))["singularity"]
    assert r["kind"] in ("wrist", "elbow", "shoulder") and r["measure"] > 0.05


def test_robot_method_passes_task_and_method_through() -> None:
    """``SerialRobot.singularities`` takes the function's ``task`` and ``method``."""
    from robotik.models import planar, puma560

    arm = planar([0.5, 0.4])
    assert arm.singularities([0.3, 0.0]) == []
    assert [(s.kind, s.rank) for s in arm.singularities([0.3, 0.0], task=(0, 1))] == [
        ("rank", 1)]
    puma = puma560()
    q = np.zeros(6)  # q5 = 0: the wrist
    assert "wrist" in [s.kind for s in puma.singularities(q)]
    assert [s.kind for s in puma.singularities(q, method="rank")] == ["rank"]
