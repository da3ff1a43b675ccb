"""Third review of the symbolic derivations: flags and accelerations that were read
silently, and a general (URDF-like) chain cross-checked against robotik and Pinocchio."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from robotik.dynamics import coriolis_matrix, gravity_torques, inverse_dynamics, mass_matrix
from robotik.kinematics import Chain, forward_kinematics, jacobian
from robotik.models import planar
from robotik.robots import SerialRobot
from robotik.symbolic import (
    jacobian_determinant,
    joint_symbols,
    lagrange_dynamics,
    symbolic_forward_kinematics,
    symbolic_jacobian,
)

GRAVITY = (1.2, -3.0, -9.0)


def _pose(rpy, p):
    (cr, sr), (cp, sp_), (cy, sy) = ((np.cos(a), np.sin(a)) for a in rpy)
    T = np.eye(4)
    T[:3, :3] = (np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
                 @ np.array([[cp, 0, sp_], [0, 1, 0], [-sp_, 0, cp]])
                 @ np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]]))
    T[:3, 3] = p
    return T


def _tilted_rp() -> Chain:
    """R-P chain with tilted joint axes, offsets, base, flange, tool and full inertias."""
    inertia = np.array([[0.03, 0.002, -0.001], [0.002, 0.025, 0.003], [-0.001, 0.003, 0.02]])
    return Chain(placements=[_pose((0.2, -0.3, 0.5), [0.1, 0.0, 0.2]),
                             _pose((-0.4, 0.1, 0.7), [0.3, -0.1, 0.05])],
                 axes=np.array([[0.0, 0.6, 0.8], [1.0, 2.0, -2.0]]) / [[1.0], [3.0]],
                 prismatic=[False, True], offsets=[0.4, 0.15],
                 base=_pose((0.3, 0.2, -0.6), [0.2, 0.1, -0.3]),
                 flange=_pose((0.0, 0.5, 0.0), [0.0, 0.0, 0.1]),
                 tool=_pose((0.1, 0.0, -0.2), [0.02, 0.03, 0.08]),
                 masses=[1.5, 0.8], coms=[[0.05, -0.02, 0.1], [0.0, 0.04, -0.03]],
                 inertias=[inertia, 0.5 * inertia])


@pytest.mark.parametrize(("call", "name", "value"), [
    (lambda r: symbolic_forward_kinematics(r, simplify="no"), "simplify", "'no'"),
    (lambda r: symbolic_forward_kinematics(r, exact="no"), "exact", "'no'"),
    (lambda r: symbolic_jacobian(r, simplify=None), "simplify", "None"),
    (lambda r: jacobian_determinant(r, factor="no"), "factor", "'no'"),
    (lambda r: lagrange_dynamics(r, simplify=0), "simplify", "0"),
])
def test_flags_must_be_bools(call, name, value) -> None:
    # was: simplify="no" simplified and exact="no" kept exact rationals (any non-empty
    # string is truthy); factor="no" fell through to the six-joint check
    with pytest.raises(ValueError, match=f"Expected {name} to be True or False, got {value}"):
        call(planar([1.0]))


@pytest.mark.parametrize("qdd", ["ab", 3.0, [True, 1.0], [float("nan"), 1.0],
                                 [1.0, float("inf")], np.array([[1.0], [2.0]]), [1.0, "x"]],
                         ids=["string", "scalar", "bool", "nan", "inf", "column", "str-entry"])
def test_torques_refuse_bad_accelerations(qdd) -> None:
    # was: "ab" -> the symbols a, b; [1, "x"] -> a symbol x; nan -> a NaN torque;
    # 3.0 -> TypeError 'float' object is not iterable; True -> sympy TypeError
    D = lagrange_dynamics(planar([1.0, 1.0]), gravity=(0.0, -9.81, 0.0))
    with pytest.raises(ValueError, match="Expected qdd"):
        D.torques(qdd)


def test_torques_accept_numbers_arrays_and_expressions() -> None:
    D = lagrange_dynamics(planar([1.0, 1.0]), gravity=(0.0, -9.81, 0.0))
    a = sp.Symbol("a", real=True)
    subs = dict(zip(D.q + D.qd, [0.3, -0.4, 0.5, 0.2], strict=True))
    reference = D.torques([1.5, -2.0]).subs(subs)
    for qdd in (np.array([1.5, -2.0]), (np.float64(1.5), -2), sp.Matrix([1.5, -2.0]),
                [sp.Rational(3, 2), a]):
        tau = D.torques(qdd).subs(subs).subs(a, -2.0)
        assert float((tau - reference).norm()) < 1e-12


def test_tilted_prismatic_chain_matches_numeric_and_pinocchio(rng) -> None:
    import pinocchio as pin  # (a test extra: a missing one must fail, not skip)

    from robotik.interop.pinocchio import to_pinocchio

    chain = _tilted_rp()
    q_s = joint_symbols(2)
    T = sp.lambdify([q_s], symbolic_forward_kinematics(chain, simplify=False))
    J = sp.lambdify([q_s], symbolic_jacobian(chain, simplify=False))
    Jt = sp.lambdify([q_s], symbolic_jacobian(chain, simplify=False, frame="tool"))
    D = lagrange_dynamics(chain, gravity=GRAVITY)
    tau = sp.lambdify([D.q, D.qd, sp.symbols("qdd1:3", real=True)], D.torques())
    fM, fC = sp.lambdify([D.q], D.M), sp.lambdify([D.q, D.qd], D.C)
    fG = sp.lambdify([D.q], D.G)
    model, _ = to_pinocchio(SerialRobot(chain))
    model.gravity.linear = np.array(GRAVITY)
    data = model.createData()
    for q, qd, qdd in zip(rng.uniform(-2, 2, (4, 2)), rng.uniform(-2, 2, (4, 2)),
                          rng.uniform(-2, 2, (4, 2)), strict=True):
        np.testing.assert_allclose(np.array(T(q), dtype=float), forward_kinematics(chain, q),
                                   atol=1e-12)
        np.testing.assert_allclose(np.array(J(q), dtype=float), jacobian(chain, q),
                                   atol=1e-12)
        np.testing.assert_allclose(np.array(Jt(q), dtype=float),
                                   jacobian(chain, q, frame="tool"), atol=1e-12)
        M = np.array(fM(q), dtype=float)
        np.testing.assert_allclose(M, mass_matrix(chain, q), atol=1e-12)
        Mp = pin.crba(model, data, q)  # the upper triangle
        np.testing.assert_allclose(M, np.triu(Mp) + np.triu(Mp, 1).T, atol=1e-12)
        np.testing.assert_allclose(np.array(fC(q, qd), dtype=float),
                                   coriolis_matrix(chain, q, qd), atol=1e-12)
        np.testing.assert_allclose(np.array(fG(q), dtype=float).ravel(),
                                   gravity_torques(chain, q, gravity=GRAVITY), atol=1e-12)
        t = np.array(tau(q, qd, qdd), dtype=float).ravel()
        np.testing.assert_allclose(t, inverse_dynamics(chain, q, qd, qdd, gravity=GRAVITY),
                                   atol=1e-12)
        np.testing.assert_allclose(t, pin.rnea(model, data, q, qd, qdd), atol=1e-12)
