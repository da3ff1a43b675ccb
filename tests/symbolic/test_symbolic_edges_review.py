"""Second review of the symbolic derivations: offsets in Lagrange, tool-frame Jacobian,
exact degrees, joint counts, the linear drive's gravity; cross-checked against robotik's
numeric kernels and Pinocchio."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from robotik.drives import LinearDrive
from robotik.models import irb1100, planar, puma560, scara, ur5
from robotik.robots import SerialRobot
from robotik.symbolic import (
    joint_symbols,
    joint_velocity_symbols,
    lagrange_dynamics,
    symbolic_forward_kinematics,
    symbolic_jacobian,
)

INERTIA = np.array([[0.02, 0.001, -0.002], [0.001, 0.03, 0.0015], [-0.002, 0.0015, 0.025]])
GRAVITY = (0.3, -1.0, -9.81)


def _spatial_3r(offsets=(0.3, -0.4, 0.2)) -> SerialRobot:
    """Modified DH 3R with joint offsets, crossed axes and full inertials."""
    rows = [[0.0, 0.0, offsets[0], 0.2], [np.pi / 2, 0.1, offsets[1], 0.0],
            [0.0, 0.35, offsets[2], 0.05]]
    return SerialRobot.from_modified_dh(
        rows, masses=[3.0, 2.0, 1.2],
        coms=[[0.01, 0.02, -0.05], [0.15, 0.0, 0.01], [0.1, -0.01, 0.0]],
        inertias=[INERTIA, 0.8 * INERTIA, 0.5 * INERTIA])


def _standard_rpr() -> SerialRobot:
    """Standard DH R-P-R (theta, d, a, alpha) with twists, offsets and full inertials."""
    rows = [[0.3, 0.2, 0.1, np.pi / 2], [-0.2, 0.1, 0.4, 0.0], [0.1, 0.05, 0.3, -np.pi / 2]]
    return SerialRobot.from_standard_dh(
        rows, joint_types="RPR", masses=[3.0, 2.0, 1.2],
        coms=[[0.01, 0.02, -0.05], [0.15, 0.0, 0.01], [0.1, -0.01, 0.0]],
        inertias=[INERTIA, 0.8 * INERTIA, 0.5 * INERTIA])


@pytest.fixture(scope="module")
def spatial_dynamics():
    robot = _spatial_3r()
    return robot, lagrange_dynamics(robot, gravity=GRAVITY)


def test_lagrange_with_offsets_is_simplified(spatial_dynamics) -> None:
    # was: (trigsimp on the expanded products, 205 s) M[0, 0] a sum of 60 products such as
    # 0.0367*sin(q1 + 0.3)**2 + 0.0367*cos(q1 + 0.3)**2: q1 did not cancel, and C[0, 1]
    # showed q1 as well; M of an arm does not depend on q1 (rotation about the vertical)
    _, D = spatial_dynamics
    q1 = D.q[0]
    assert not any(e.has(q1) for e in (*D.M, *D.C))  # G has: gravity is not along z1
    assert len(sp.Add.make_args(D.M[0, 0])) == 12
    assert sp.Add.make_args(D.M[1, 2]) == sp.Add.make_args(
        sp.Float("0.0042") * sp.sin(D.q[2] + sp.Float("0.2"))
        + sp.Float("0.042") * sp.cos(D.q[2] + sp.Float("0.2")) + sp.Float("0.02462"))


def test_lagrange_with_offsets_matches_numeric_and_pinocchio(spatial_dynamics, rng) -> None:
    import pinocchio as pin  # (a test extra: a missing one must fail, not skip)

    from robotik.interop.pinocchio import to_pinocchio

    for robot, D in (spatial_dynamics,
                     (_standard_rpr(), lagrange_dynamics(_standard_rpr(), gravity=GRAVITY))):
        model, _ = to_pinocchio(robot)
        model.gravity.linear = np.array(GRAVITY)
        data = model.createData()
        fM = sp.lambdify([D.q], D.M)
        fC = sp.lambdify([D.q, D.qd], D.C)
        fG = sp.lambdify([D.q], D.G)
        states = [*rng.uniform(-3, 3, (4, 3)), np.zeros(3), np.full(3, np.pi / 2),
                  np.full(3, -np.pi / 2), -robot.chain.offsets]
        for q in states:
            qd = rng.uniform(-2, 2, 3)
            M = np.array(fM(q), dtype=float)
            C = np.array(fC(q, qd), dtype=float)
            G = np.array(fG(q), dtype=float).ravel()
            Mp = pin.crba(model, data, q)
            Mp = np.triu(Mp) + np.triu(Mp, 1).T
            np.testing.assert_allclose(M, robot.mass_matrix(q), atol=1e-12)
            np.testing.assert_allclose(M, Mp, atol=1e-12)
            np.testing.assert_allclose(C, robot.coriolis_matrix(q, qd), atol=1e-12)
            np.testing.assert_allclose(C, pin.computeCoriolisMatrix(model, data, q, qd),
                                       atol=1e-12)
            np.testing.assert_allclose(G, robot.gravity_torques(q, gravity=GRAVITY),
                                       atol=1e-12)
            np.testing.assert_allclose(G, pin.computeGeneralizedGravity(model, data, q),
                                       atol=1e-12)


def test_lagrange_planar_forms_unchanged() -> None:
    D = lagrange_dynamics(planar([0.5, 0.4], masses=[3.0, 2.0]), gravity=(0.0, -9.81, 0.0))
    assert str(D.M[0, 0]) == "0.4*cos(q2) + 0.856666666666667"
    assert str(D.M[1, 1]) == "0.106666666666667"
    assert str(D.G[1]) == "3.924*cos(q1 + q2)"
    assert D.C[1, 1] == 0


def test_torques_take_numpy_accelerations_and_check_length() -> None:
    # was: sympify of np.float64 fails on the declared floor sympy 1.12 with numpy 2, and a
    # wrong length raised sympy's ShapeError
    D = lagrange_dynamics(planar([1.0]), gravity=(0.0, -10.0, 0.0))
    q1 = D.q[0]
    tau = D.torques(np.array([3.0]))
    assert float(tau[0] - 5 * sp.cos(q1)) == 1.0
    assert D.torques((np.float64(1.5),)) == D.torques((1.5,))
    with pytest.raises(ValueError, match="Expected qdd with 1 entries, got 2"):
        D.torques([1.0, 2.0])


@pytest.mark.parametrize("factory", [irb1100, ur5, puma560, scara, _standard_rpr,
                                     _spatial_3r],
                         ids=["irb1100", "ur5", "puma560", "scara", "std_rpr", "spatial3"])
def test_tool_frame_jacobian_matches_numeric(factory, rng) -> None:
    robot = factory()
    n = robot.n_joints
    J = sp.lambdify([joint_symbols(n)], symbolic_jacobian(robot, simplify=False,
                                                          frame="tool"))
    for q in rng.uniform(-3, 3, (5, n)):
        np.testing.assert_allclose(np.array(J(q), dtype=float),
                                   robot.jacobian(q, frame="tool"), atol=1e-12)


def test_tool_frame_jacobian_simplified() -> None:
    # the tool-frame Jacobian with offsets, prismatic joint and standard DH, simplified
    robot = _standard_rpr()
    J = symbolic_jacobian(robot, frame="tool")
    f = sp.lambdify([joint_symbols(3)], J)
    for q in ([0.3, 0.12, -0.8], [-1.9, -0.4, 2.5], [0.0, 0.0, 0.0]):
        np.testing.assert_allclose(np.array(f(q), dtype=float),
                                   robot.jacobian(q, frame="tool"), atol=1e-12)
    J2 = symbolic_jacobian(planar([1.0, 1.0]), frame="tool")
    q1, q2 = joint_symbols(2)
    assert not J2.has(q1)
    assert list(J2[:2, 0]) == [sp.sin(q2), sp.cos(q2) + 1]


def test_jacobian_frame_is_validated() -> None:
    with pytest.raises(ValueError, match="Expected frame 'world' or 'tool', got 'local'"):
        symbolic_jacobian(planar([1.0]), frame="local")


def test_whole_degree_offsets_stay_exact() -> None:
    # was: np.deg2rad(35) -> 6108652381980153/10000000000000000 (not 7*pi/36), so
    # exact=True gave sin(q1 + 6108652381980153/10000000000000000)
    rows = [[0.0, 0.0, np.deg2rad(35.0), 0.0], [np.deg2rad(-1.0), 0.25, np.deg2rad(0.5), 0.0]]
    robot = SerialRobot.from_modified_dh(rows)
    q1, q2 = joint_symbols(2)
    T = symbolic_forward_kinematics(robot, simplify=False, exact=True)
    assert T.has(q1 + 7 * sp.pi / 36)
    assert T.has(q2 + sp.pi / 360)
    f = sp.lambdify([(q1, q2)], T)
    for q in ([0.3, -0.7], [2.0, 1.1]):
        np.testing.assert_allclose(np.array(f(q), dtype=float), robot.forward_kinematics(q),
                                   atol=1e-12)


def test_ninety_degrees_is_half_pi() -> None:
    # standard DH (theta, d, a, alpha) = (90 deg, 0.1, 0.2, 90 deg)
    robot = SerialRobot.from_standard_dh([[np.deg2rad(90.0), 0.1, 0.2, np.deg2rad(90.0)]])
    T = symbolic_forward_kinematics(robot, exact=True)
    q1 = joint_symbols(1)[0]
    assert not T.atoms(sp.Float)
    assert T[0, 3] == -sp.sin(q1) / 5 and T[2, 3] == sp.Rational(1, 10)
    assert T[2, 1] == 1 and T[2, 2] == 0  # cos(pi/2) is 0, not 6.1e-17


@pytest.mark.parametrize("n", [2.0, 2.5, True, "3"])
def test_joint_counts_must_be_integers(n) -> None:
    # was: joint_symbols(2.5) -> (q1.5, q2.5), joint_symbols(2.0) -> (q1.0, q2.0),
    # joint_symbols(True) -> (q1,)
    with pytest.raises(ValueError, match="Expected an integer number of joints n >= 1"):
        joint_symbols(n)
    with pytest.raises(ValueError, match="Expected an integer number of joints n >= 1"):
        joint_velocity_symbols(n)


def test_joint_counts_accept_numpy_integers() -> None:
    assert joint_symbols(np.int64(2)) == joint_symbols(2)
    assert joint_velocity_symbols(np.int32(1)) == (sp.Symbol("qd1", real=True),)
    with pytest.raises(ValueError, match="Expected at least one joint, got n = 0"):
        joint_symbols(0)


def test_linear_drive_refuses_gravity() -> None:
    # was: gravity silently ignored (G = weight = 0 for a drive on the Moon's gravity)
    drive = LinearDrive(mass=8.0, viscous=3.0, coulomb=6.0, weight=78.48)
    with pytest.raises(ValueError, match=r"Expected no gravity for a LinearDrive .*"
                                         r"weight = 78\.48 N\), got gravity = "
                                         r"\[0\.0, 0\.0, -1\.62\]"):
        lagrange_dynamics(drive, gravity=(0.0, 0.0, -1.62))
    with pytest.raises(ValueError, match="Expected gravity with finite entries"):
        lagrange_dynamics(drive, gravity=(0.0, 0.0, float("nan")))
    D = lagrange_dynamics(drive)
    assert float(D.G[0]) == pytest.approx(78.48)
    assert float(lagrange_dynamics(drive, gravity=(0.0, 0.0, -9.81)).M[0, 0]) == 8.0


def test_lambdified_terms_batch_over_columns(spatial_dynamics, rng) -> None:
    # lambdify of a matrix with constant entries does not broadcast; a loop of single
    # calls equals the numeric batch
    robot, D = spatial_dynamics
    fM = sp.lambdify([D.q], D.M)
    Q = rng.uniform(-3, 3, (6, 3))
    M = np.stack([np.array(fM(q), dtype=float) for q in Q])
    assert M.shape == (6, 3, 3)
    np.testing.assert_allclose(M, robot.mass_matrix(Q), atol=1e-12)
