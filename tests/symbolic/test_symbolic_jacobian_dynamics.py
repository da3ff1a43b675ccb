"""symbolic_jacobian, jacobian_determinant and lagrange_dynamics against the numeric kernels."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from robotik.drives import LinearDrive
from robotik.kinematics import opw_singularity_factors
from robotik.models import irb1100, planar, puma560
from robotik.robots import SerialRobot
from robotik.symbolic import (
    jacobian_determinant,
    joint_symbols,
    lagrange_dynamics,
    symbolic_jacobian,
)

INERTIA = np.array([[0.02, 0.001, -0.002], [0.001, 0.03, 0.0015], [-0.002, 0.0015, 0.025]])


def spatial_3dof() -> SerialRobot:
    """A small spatial DH chain with full inertials (off-diagonal inertia, offset COMs)."""
    rows = [[0.0, 0.0, 0.3, 0.2], [np.pi / 2, 0.1, -0.4, 0.0], [0.0, 0.35, 0.2, 0.05]]
    return SerialRobot.from_modified_dh(rows, masses=[3.0, 2.0, 1.2],
                                        coms=[[0.01, 0.02, -0.05], [0.15, 0.0, 0.01],
                                              [0.1, -0.01, 0.0]],
                                        inertias=[INERTIA, 0.8 * INERTIA, 0.5 * INERTIA])


def spatial_2dof() -> SerialRobot:
    """Two joints with crossed axes and full inertials (fast enough for sympy in CI)."""
    rows = [[0.0, 0.0, 0.3, 0.2], [np.pi / 2, 0.1, -0.4, 0.05]]
    return SerialRobot.from_modified_dh(rows, masses=[3.0, 2.0],
                                        coms=[[0.01, 0.02, -0.05], [0.15, 0.0, 0.01]],
                                        inertias=[INERTIA, 0.8 * INERTIA])


@pytest.mark.parametrize("factory", [lambda: planar([0.4, 0.3, 0.2]), spatial_3dof],
                         ids=["planar3", "spatial3"])
def test_jacobian_matches_the_numeric_one(factory, rng) -> None:
    robot = factory()
    J = symbolic_jacobian(robot, simplify=False)
    f = sp.lambdify([joint_symbols(robot.n_joints)], J, "numpy")
    for q in rng.uniform(-3, 3, (5, robot.n_joints)):
        np.testing.assert_allclose(np.array(f(q), dtype=float), robot.jacobian(q), atol=1e-12)


def test_planar_jacobian_is_the_sheets_partial_derivatives() -> None:
    J = symbolic_jacobian(planar([1.0, 1.0]))
    q1, q2 = joint_symbols(2)
    assert sp.simplify(J[0, 0] - (-sp.sin(q1) - sp.sin(q1 + q2))) == 0
    assert sp.simplify(J[1, 1] - sp.cos(q1 + q2)) == 0
    assert list(J[5, :]) == [1, 1]


def test_irb1100_determinant_factorises_into_shoulder_elbow_wrist(rng) -> None:
    robot = irb1100()
    d = jacobian_determinant(robot, simplify=False)
    q = joint_symbols(6)
    det = sp.lambdify([q], d.determinant)
    factors = {k: sp.lambdify([q], v) for k, v in d.factors.items()}
    ratios = []
    for qq in rng.uniform(-3, 3, (6, 6)):
        assert det(qq) == pytest.approx(np.linalg.det(robot.jacobian(qq)), rel=1e-9, abs=1e-14)
        r, s3, s5 = opw_singularity_factors(robot.opw_parameters, qq)
        ratios.append([factors["shoulder"](qq) / r, factors["elbow"](qq) / s3,
                       factors["wrist"](qq) / s5])
    # each factor is robotik's singularity measure times a constant: same zeros
    ratios = np.array(ratios)
    np.testing.assert_allclose(ratios, np.broadcast_to(ratios[0], ratios.shape), rtol=1e-9)


def test_simplified_factors_read_as_in_the_notes() -> None:
    d = jacobian_determinant(irb1100())
    q = joint_symbols(6)
    assert d.factors["wrist"] == -sp.sin(q[4])
    assert d.factors["elbow"].free_symbols == {q[2]}
    assert d.factors["shoulder"].free_symbols == {q[1], q[2]}
    assert r"\text{wrist}" in d.latex() and r"\text{shoulder}" in d.latex()


def test_determinant_needs_an_opw_arm() -> None:
    with pytest.raises(ValueError, match="six revolute joints"):
        jacobian_determinant(planar([1.0, 1.0]))
    bent = SerialRobot.from_modified_dh(
        [[0, 0, 0, 0.3], [np.pi / 2, 0.1, 0, 0], [0.3, 0.4, 0, 0], [np.pi / 2, 0, 0, 0.3],
         [np.pi / 2, 0, 0, 0], [np.pi / 2, 0, 0, 0]])
    with pytest.raises(ValueError, match="parallel axes 2 and 3"):
        jacobian_determinant(bent)


@pytest.mark.parametrize(("factory", "simplify"), [
    (lambda: planar([0.5, 0.3], masses=[2.0, 1.5]), True),
    (lambda: planar([0.4, 0.3, 0.2], masses=[2.0, 1.5, 1.0]), False),
    (spatial_2dof, False),
], ids=["planar2", "planar3", "spatial2"])
def test_lagrange_matches_the_numeric_dynamics(factory, simplify, rng) -> None:
    robot = factory()
    gravity = (0.0, -9.81, 0.0) if robot.name.startswith("planar") else (0.0, 0.0, -9.81)
    dyn = lagrange_dynamics(robot, gravity=gravity, simplify=simplify)
    n = robot.n_joints
    assert dyn.M.shape == (n, n) and dyn.C.shape == (n, n) and dyn.G.shape == (n, 1)
    fM = sp.lambdify([dyn.q], dyn.M)
    fC = sp.lambdify([dyn.q, dyn.qd], dyn.C)
    fG = sp.lambdify([dyn.q], dyn.G)
    for q, qd in zip(rng.uniform(-3, 3, (4, n)), rng.uniform(-2, 2, (4, n)), strict=True):
        np.testing.assert_allclose(np.array(fM(q), dtype=float), robot.mass_matrix(q),
                                   atol=1e-12)
        np.testing.assert_allclose(np.array(fC(q, qd), dtype=float),
                                   robot.coriolis_matrix(q, qd), atol=1e-12)
        np.testing.assert_allclose(np.array(fG(q), dtype=float).ravel(),
                                   robot.gravity_torques(q, gravity=gravity), atol=1e-12)
        qdd = rng.uniform(-1, 1, n)
        tau = sp.lambdify([dyn.q, dyn.qd], dyn.torques(tuple(qdd)))(q, qd)
        np.testing.assert_allclose(np.array(tau, dtype=float).ravel(),
                                   robot.inverse_dynamics(q, qd, qdd, gravity=gravity),
                                   atol=1e-10)


def test_mdot_minus_2c_is_skew(rng) -> None:
    dyn = lagrange_dynamics(planar([0.5, 0.3], masses=[2.0, 1.5]), simplify=False)
    Mdot = sum((dyn.M.diff(qi) * qdi for qi, qdi in zip(dyn.q, dyn.qd, strict=True)),
               sp.zeros(2, 2))
    N = sp.lambdify([dyn.q, dyn.qd], Mdot - 2 * dyn.C)
    A = np.array(N(rng.uniform(-3, 3, 2), rng.uniform(-2, 2, 2)), dtype=float)
    np.testing.assert_allclose(A, -A.T, atol=1e-12)


def test_linear_drive_and_latex() -> None:
    dyn = lagrange_dynamics(LinearDrive(mass=10.0, viscous=2.0, coulomb=5.0, weight=98.1))
    assert dyn.M == sp.Matrix([[10]]) and dyn.C == sp.zeros(1, 1)
    assert float(dyn.G[0]) == pytest.approx(98.1)
    text = dyn.latex()
    assert text.startswith("M = ") and "G = " in text


def test_rejects_what_is_not_a_robot() -> None:
    with pytest.raises(TypeError, match="Expected a SerialRobot or Chain, got str"):
        lagrange_dynamics("ur5")


def test_puma_jacobian_shape() -> None:
    J = symbolic_jacobian(puma560(), simplify=False)
    assert J.shape == (6, 6)
