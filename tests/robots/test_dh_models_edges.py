"""Edge cases of the DH front ends and the shipped models: defaults, bad input, derived
robots, and the model data against independent references (hand DH products, the
example-robot-data URDFs through Pinocchio, ``shared/reference/irb1100.md``)."""

from __future__ import annotations

import warnings

import example_robot_data as erd
import numpy as np
import pinocchio as pin
import pytest

from robotik.errors import DegreesWarning
from robotik.models import irb1100, irb1100_dh_rows, planar, puma560, scara, ur3, ur5, ur10
from robotik.robots import SerialRobot, dh_modified, dh_standard


def _rot_z(t: float) -> np.ndarray:
    T = np.eye(4)
    T[:2, :2] = [[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]]
    return T


def _hand_frames(rows, types, q, convention):
    """World poses of DH frames 1..n: the plain product of the DH transforms."""
    T, frames = np.eye(4), []
    for row, kind, qi in zip(np.asarray(rows, float), types, q, strict=True):
        row = row.copy()
        if convention == "standard":
            row[0 if kind == "R" else 1] += qi
            T = T @ dh_standard(*row)
        else:
            row[2 if kind == "R" else 3] += qi
            T = T @ dh_modified(*row)
        frames.append(T)
    return frames


def _hand_mass_matrix_and_gravity(rows, types, q, convention, masses, coms, inertias,
                                  g=(0.0, 0.0, -9.81)):
    """M = sum m Jv^T Jv + Jw^T R I R^T Jw and G = -sum m Jv^T g, Jacobians of each link's
    centre of mass (given in DH frame i) by central differences of the hand DH product."""
    n, h = len(q), 1e-6
    frames = _hand_frames(rows, types, q, convention)
    M, G = np.zeros((n, n)), np.zeros(n)
    for i in range(n):
        Jv, Jw = np.zeros((3, n)), np.zeros((3, n))
        for k in range(n):
            dq = np.zeros(n)
            dq[k] = h
            Fp = _hand_frames(rows, types, q + dq, convention)[i]
            Fm = _hand_frames(rows, types, q - dq, convention)[i]
            c = np.append(coms[i], 1.0)
            Jv[:, k] = ((Fp @ c) - (Fm @ c))[:3] / (2 * h)
            W = (Fp[:3, :3] - Fm[:3, :3]) / (2 * h) @ frames[i][:3, :3].T
            Jw[:, k] = W[2, 1], W[0, 2], W[1, 0]
        R = frames[i][:3, :3]
        M += masses[i] * Jv.T @ Jv + Jw.T @ R @ inertias[i] @ R.T @ Jw
        G -= masses[i] * Jv.T @ np.asarray(g)
    return M, G


# ------------------------------------------------------------------ fixed bugs
def test_standard_dh_masses_without_coms_sit_at_dh_frame_origins():
    # planar 2R, standard DH: DH frame i is at the tip of link i, so point masses given
    # without coms hang at the link tips (the old code put them on the joint axes: G = 0)
    l1, l2, m1, m2, g = 1.0, 0.5, 2.0, 3.0, 9.81
    robot = SerialRobot.from_standard_dh([[0, 0, l1, 0], [0, 0, l2, 0]], masses=[m1, m2])
    q = np.array([0.3, -0.7])
    c1, c12 = np.cos(q[0]), np.cos(q.sum())
    expected = [(m1 * l1 * c1 + m2 * (l1 * c1 + l2 * c12)) * g, m2 * l2 * c12 * g]
    np.testing.assert_allclose(robot.gravity_torques(q, gravity=(0, -g, 0)), expected,
                               rtol=1e-12)
    np.testing.assert_allclose(robot.chain.coms, [[l1, 0, 0], [l2, 0, 0]], atol=1e-15)
    # M at q2 = 0: m1 l1^2 + m2 (l1 + l2)^2 on the diagonal
    M = robot.mass_matrix([0.0, 0.0])
    assert M[0, 0] == pytest.approx(m1 * l1**2 + m2 * (l1 + l2) ** 2, rel=1e-12)
    # the same as coms = 0 given explicitly; modified DH keeps its (joint-frame) origin
    explicit = SerialRobot.from_standard_dh([[0, 0, l1, 0], [0, 0, l2, 0]], masses=[m1, m2],
                                            coms=np.zeros((2, 3)))
    np.testing.assert_allclose(explicit.chain.coms, robot.chain.coms, atol=1e-15)
    modified = SerialRobot.from_modified_dh([[0, 0, 0, 0], [0, l1, 0, 0]], masses=[m1, m2])
    np.testing.assert_allclose(modified.gravity_torques(q, gravity=(0, -g, 0)),
                               [m2 * l1 * c1 * g, 0.0], atol=1e-12)


@pytest.mark.parametrize("build, rows, match", [
    (SerialRobot.from_modified_dh, [[0, 0, 0, 0.3], [90, 0, 0, 0]],
     r"alpha_\{i-1\} = 90 in row 2 looks like degrees"),
    (SerialRobot.from_standard_dh, [[180, 0.1, 0, 0], [0, 0, 0.2, -90]],
     r"theta_i = 180 in row 1, alpha_i = -90 in row 2 looks like degrees"),
])
def test_dh_angles_given_in_degrees_warn(build, rows, match):
    with pytest.warns(DegreesWarning, match=match) as record:
        build(rows)
    assert record[0].filename == __file__  # points at the caller, not into robotik


def test_dh_lengths_columns_and_radian_tables_do_not_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error", DegreesWarning)
        SerialRobot.from_modified_dh([[0, 10.0, np.pi, 50.0]])  # large lengths: not angles
        SerialRobot.from_standard_dh([[-2 * np.pi, 0, 0, 2 * np.pi]])
        for robot in (irb1100(), irb1100("0.475"), puma560(), scara(), planar([1, 2]),
                      ur3(), ur5(), ur10()):
            assert robot.n_joints >= 2


@pytest.mark.parametrize("build", [SerialRobot.from_modified_dh,
                                   SerialRobot.from_standard_dh])
def test_joint_names_as_one_string_are_rejected(build):
    # the old code split "ab" into the joint names ('a', 'b')
    with pytest.raises(TypeError, match="Expected joint_names as a sequence of str, got 'ab'"):
        build([[0, 0, 0, 0], [0, 0, 0, 0]], joint_names="ab")
    assert build([[0, 0, 0, 0]] * 2, joint_names=("a", "b")).joint_names == ("a", "b")


def test_joint_types_must_be_one_letter_per_joint():
    rows = [[0, 0, 0, 0]] * 3
    # the old code joined ["RR", "P"] into "RRP"
    with pytest.raises(ValueError, match=r"Expected joint_types as a string of 3 letters.*"
                                         r"got \['RR', 'P'\]"):
        SerialRobot.from_modified_dh(rows, joint_types=["RR", "P"])
    # the old code crashed with TypeError: 'int' object is not iterable
    with pytest.raises(ValueError, match=r"Expected joint_types .* got 3$"):
        SerialRobot.from_modified_dh(rows, joint_types=3)
    with pytest.raises(ValueError, match=r"got \[False, True, False\]"):
        SerialRobot.from_standard_dh(rows, joint_types=[False, True, False])
    with pytest.raises(ValueError, match=r"3 letters R .* got 'RRX'"):
        SerialRobot.from_standard_dh(rows, joint_types="RRX")
    for types in ("rpr", ["r", "P", "R"], np.array(["R", "P", "R"]), ("R", "P", "R")):
        robot = SerialRobot.from_standard_dh(rows, joint_types=types)
        assert robot.chain.prismatic.tolist() == [False, True, False]
        assert robot.dh.joint_types == "RPR"


def test_a_new_joint_geometry_drops_the_dh_table():
    robot = irb1100()
    assert robot.dh is not None
    moved = robot.with_chain(offsets=np.zeros(6))  # theta_2, theta_6 offsets gone
    assert moved.dh is None  # the old code kept the table (q2 - 90, q6 + 180) in repr
    assert "DH table" not in repr(moved)
    other = robot.replace(chain=planar([1.0] * 6).chain)
    assert other.dh is None
    # base, tool, payload, friction and limits leave the DH geometry alone
    T = np.eye(4)
    T[2, 3] = 0.1
    for derived in (robot.with_tool(T), robot.with_base(T), robot.with_payload(2.0),
                    robot.with_friction(np.zeros(6), np.zeros(6)),
                    robot.replace(upper=np.ones(6)), robot.with_chain(masses=np.ones(6))):
        assert derived.dh is robot.dh
    given = robot.replace(chain=planar([1.0] * 6).chain, dh=planar([1.0] * 6).dh)
    assert given.dh.convention == "standard"


# ------------------------------------------------------------------ cross-checks
_ROWS = np.array([[0.3, 0.2, -0.4, 0.7], [-1.1, 0.15, 0.25, 0.9], [0.8, -0.3, 0.35, -0.5],
                  [0.2, 0.4, -0.2, 1.2]])


@pytest.mark.parametrize("convention", ["modified", "standard"])
@pytest.mark.parametrize("types", ["RRRR", "PRPR", "RPRP"])
def test_dh_dynamics_equal_a_hand_energy_model(convention, types, rng):
    # offsets in both theta and d, prismatic joints, inertials in DH frame i
    masses = np.array([1.5, 0.8, 1.2, 0.6])
    coms = np.array([[0.1, -0.05, 0.2], [0.0, 0.12, -0.08], [-0.15, 0.03, 0.0],
                     [0.02, 0.0, 0.07]])
    A = rng.normal(size=(4, 3, 3))
    inertias = 0.05 * A @ np.swapaxes(A, -1, -2)
    build = (SerialRobot.from_modified_dh if convention == "modified"
             else SerialRobot.from_standard_dh)
    robot = build(_ROWS, joint_types=types, masses=masses, coms=coms, inertias=inertias)
    q = np.array([0.4, -0.3, 0.2, 0.6])
    M, G = _hand_mass_matrix_and_gravity(_ROWS, types, q, convention, masses, coms, inertias)
    np.testing.assert_allclose(robot.mass_matrix(q), M, atol=1e-8)
    np.testing.assert_allclose(robot.gravity_torques(q), G, atol=1e-7)
    np.testing.assert_allclose(robot.forward_kinematics(q),
                               _hand_frames(_ROWS, types, q, convention)[-1], atol=1e-14)


@pytest.mark.parametrize("robot, types, convention", [
    (irb1100(), "RRRRRR", "modified"), (irb1100("0.475"), "RRRRRR", "modified"),
    (puma560(), "RRRRRR", "standard"), (scara(), "RRPR", "standard"),
    (planar([0.4, 0.3, 0.2]), "RRR", "standard"),
    (ur3(), "RRRRRR", "standard"), (ur5(), "RRRRRR", "standard"),
    (ur10(), "RRRRRR", "standard"),
], ids=lambda v: getattr(v, "name", None))
def test_model_kinematics_equal_the_hand_dh_product(robot, types, convention, rng):
    q = rng.uniform(-1.5, 1.5, (4, robot.n_joints))
    for qk in q:
        np.testing.assert_allclose(robot.forward_kinematics(qk),
                                   _hand_frames(robot.dh.rows, types, qk, convention)[-1],
                                   atol=1e-14)


def test_irb1100_numbers_are_those_of_the_reference_file():
    # shared/reference/irb1100.md: geometry (mm), ranges and speeds (deg)
    for variant, L2, L3, flange in (("0.58", 0.280, 0.300, (0.364, 0, 0.617)),
                                    ("0.475", 0.225, 0.250, (0.314, 0, 0.562))):
        robot = irb1100(variant)
        h = np.pi / 2
        np.testing.assert_array_equal(robot.dh.rows, [
            [0, 0, 0, 0.327], [-h, 0, -h, 0], [0, L2, 0, 0], [-h, 0.010, 0, L3],
            [h, 0, 0, 0], [-h, 0, np.pi, 0.064]])
        np.testing.assert_array_equal(irb1100_dh_rows(variant, "standard"), [
            [0, 0.327, 0, -h], [-h, 0, L2, 0], [0, 0, 0.010, -h], [0, L3, 0, h],
            [0, 0, 0, -h], [np.pi, 0.064, 0, 0]])
        T = robot.forward_kinematics(np.zeros(6))
        np.testing.assert_allclose(T[:3, 3], flange, atol=1e-15)
        np.testing.assert_allclose(T[:3, :3], [[0, 0, 1], [0, 1, 0], [-1, 0, 0]], atol=1e-15)
        np.testing.assert_allclose(np.rad2deg(robot.lower), [-230, -115, -205, -230, -125, -400])
        np.testing.assert_allclose(np.rad2deg(robot.upper), [230, 113, 55, 230, 120, 400])
        np.testing.assert_allclose(np.rad2deg(robot.velocity_limits),
                                   [460, 360, 280, 560, 420, 750])
        # positive axis directions at home: +z, +y, +y, +x, +y, +x
        axes = robot.link_frames(np.zeros(6))[1:7, :3, 2]
        np.testing.assert_allclose(axes, [[0, 0, 1], [0, 1, 0], [0, 1, 0], [1, 0, 0],
                                          [0, 1, 0], [1, 0, 0]], atol=1e-15)
        p = robot.opw_parameters
        assert (p.a1, p.a2, p.b, p.c1, p.c2, p.c3, p.c4) == pytest.approx(
            (0, -0.010, 0, 0.327, L2, L3, 0.064), abs=1e-15)
        # elbow singularity at q3 = -90 deg - atan2(a2, c3)
        q3 = np.deg2rad(-90) - np.arctan2(-0.010, L3)
        J = robot.jacobian([0.3, 0.2, q3, 0.1, 0.5, 0.2])
        assert abs(np.linalg.det(J)) < 1e-15
        assert robot.chain.masses.sum() == pytest.approx(16.0)


@pytest.mark.parametrize("build, name", [(ur5, "ur5"), (ur3, "ur3_limited"), (ur10, "ur10")])
def test_ur_models_equal_the_example_robot_data_urdf(build, name, rng):
    # UR's published DH tables (d, a; alpha = (90, 0, 0, 90, -90, 0) deg)
    published = {"ur5": ((0.089159, 0, 0, 0.10915, 0.09465, 0.0823),
                         (0, -0.425, -0.39225, 0, 0, 0)),
                 "ur3_limited": ((0.1519, 0, 0, 0.11235, 0.08535, 0.0819),
                                 (0, -0.24365, -0.21325, 0, 0, 0)),
                 "ur10": ((0.1273, 0, 0, 0.163941, 0.1157, 0.0922),
                          (0, -0.612, -0.5723, 0, 0, 0))}[name]
    robot = build("urdf")
    np.testing.assert_array_equal(robot.dh.rows[:, 1], published[0])
    np.testing.assert_array_equal(robot.dh.rows[:, 2], published[1])
    np.testing.assert_allclose(np.rad2deg(robot.dh.rows[:, 3]), [90, 0, 0, 90, -90, 0])
    model = erd.load(name).model
    data = model.createData()
    tool0 = model.getFrameId("tool0")
    in_urdf_base = robot.with_base(_rot_z(np.pi))  # base_link = DH base turned by pi about z
    for _ in range(4):
        q, qd, qdd = rng.uniform(-2, 2, (3, 6))
        pin.framesForwardKinematics(model, data, q)
        np.testing.assert_allclose(in_urdf_base.forward_kinematics(q),
                                   data.oMf[tool0].homogeneous, atol=1e-10)
        np.testing.assert_allclose(robot.inverse_dynamics(q, qd, qdd),
                                   pin.rnea(model, data, q, qd, qdd), atol=1e-8)
    np.testing.assert_allclose(robot.lower, model.lowerPositionLimit)
    np.testing.assert_allclose(robot.upper, model.upperPositionLimit)
    np.testing.assert_allclose(robot.velocity_limits, model.velocityLimit)
    np.testing.assert_allclose(robot.effort_limits, model.effortLimit)
    np.testing.assert_allclose(robot.chain.masses.sum(),  # inertias[0]: fixed base
                               sum(i.mass for i in model.inertias[1:]), rtol=1e-12)


def test_derived_robots_keep_names_limits_and_payload():
    robot = irb1100()
    T = np.eye(4)
    T[0, 3] = 0.2
    derived = robot.with_payload(2.0, [0, 0, 0.1]).with_tool(T).with_base(_rot_z(0.5))
    assert derived.name == robot.name and derived.joint_names == robot.joint_names
    np.testing.assert_array_equal(derived.lower, robot.lower)
    np.testing.assert_array_equal(derived.velocity_limits, robot.velocity_limits)
    assert derived.chain.masses[-1] == pytest.approx(robot.chain.masses[-1] + 2.0)
    np.testing.assert_array_equal(derived.chain.viscous, robot.chain.viscous)
    q = np.deg2rad([20, 10, -30, 40, 50, 60])
    # with_base and with_tool replace (not compose): world = base @ flange-pose @ tool
    np.testing.assert_allclose(derived.forward_kinematics(q),
                               _rot_z(0.5) @ robot.forward_kinematics(q) @ T, atol=1e-14)
