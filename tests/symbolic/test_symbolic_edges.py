"""Edge cases of the symbolic derivations, cross-checked against the numeric kernels."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from robotik.dynamics import coriolis_matrix, gravity_torques, mass_matrix
from robotik.kinematics import forward_kinematics, jacobian
from robotik.models import planar, puma560
from robotik.robots import SerialRobot
from robotik.symbolic import (
    jacobian_determinant,
    joint_symbols,
    lagrange_dynamics,
    symbolic_forward_kinematics,
    symbolic_jacobian,
)


def _value(M, symbols, values):
    return np.array(M.subs(dict(zip(symbols, values, strict=True))).evalf(), dtype=float)


def _transform(angle_x, angle_z, p):
    cx, sx, cz, sz = np.cos(angle_x), np.sin(angle_x), np.cos(angle_z), np.sin(angle_z)
    T = np.eye(4)
    T[:3, :3] = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]]) @ np.array(
        [[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    T[:3, 3] = p
    return T


def _rpr_robot():
    """Modified DH RPR with offsets on all joints, a turned base and a tool."""
    rows = [[0, 0, 0.3, 0.2], [-np.pi / 2, 0.25, -np.pi / 2, 0.15], [np.pi / 2, 0.1, 0.4, 0.05]]
    inertias = [np.diag([0.01, 0.02, 0.015]), np.diag([0.03, 0.01, 0.02]),
                np.diag([0.01, 0.01, 0.012])]
    return SerialRobot.from_modified_dh(
        rows, joint_types="RPR", masses=[1.5, 2.0, 0.7],
        coms=[[0.1, 0.02, -0.03], [0.05, 0.0, 0.1], [0.0, 0.03, 0.02]], inertias=inertias,
        base=_transform(0.4, 0.3, [0.1, -0.2, 0.3]),
        tool=_transform(0.2, -0.7, [0.05, 0.02, 0.13]))


def test_constants_stay_exact_decimals():
    # was: 0.4318 -> 54116956037952111668959660849*pi**14/1143...e36 (off by 7e-13) and
    # 123456.789 -> a pi**31 fraction off by 1e-6
    r = SerialRobot.from_modified_dh([[0, 0.4318, 0, 0.15005]],
                                     base=_transform(0, 0, [123456.789, 0, 0]))
    T = symbolic_forward_kinematics(r, exact=True)
    assert not T.has(sp.pi)
    assert T[0, 3] == sp.Rational("123456.789") + sp.Rational("0.4318")
    assert T[2, 3] == sp.Rational("0.15005")
    q = joint_symbols(1)
    assert _value(T, q, [0.0])[0, 3] == pytest.approx(forward_kinematics(r, [0.0])[0, 3],
                                                      abs=1e-9)


def test_puma_forward_kinematics_has_plain_lengths():
    T = symbolic_forward_kinematics(puma560(), simplify=False, exact=True)
    assert not T.has(sp.pi)
    assert sp.Rational("0.4318") in T.atoms(sp.Rational)


def test_offsets_prismatic_base_tool_match_numeric():
    r = _rpr_robot()
    q = joint_symbols(3)
    T = symbolic_forward_kinematics(r, simplify=False)
    J = symbolic_jacobian(r, simplify=False)
    for qv in ([0.3, 0.12, -0.8], [-1.9, -0.4, 2.5]):
        np.testing.assert_allclose(_value(T, q, qv), forward_kinematics(r, qv), atol=1e-12)
        np.testing.assert_allclose(_value(J, q, qv), jacobian(r, qv), atol=1e-12)


def test_lagrange_offsets_prismatic_base_match_numeric():
    r = _rpr_robot()
    g = (0.3, -2.0, -9.81)
    D = lagrange_dynamics(r, gravity=g, simplify=False)
    qv, qdv = [0.3, 0.12, -0.8], [0.7, -0.5, 1.1]
    subs = D.q + D.qd
    np.testing.assert_allclose(_value(D.M, subs, qv + qdv), mass_matrix(r, qv), atol=1e-12)
    np.testing.assert_allclose(_value(D.C, subs, qv + qdv), coriolis_matrix(r, qv, qdv),
                               atol=1e-12)
    np.testing.assert_allclose(_value(D.G, subs, qv + qdv).ravel(),
                               gravity_torques(r, qv, gravity=g), atol=1e-12)


def test_massless_link_keeps_its_rotor_inertia():
    # was: M[0, 0] = 0.47297 (the 0.35 kg m^2 of the massless link 1 left out), numeric 0.82297
    r = SerialRobot.from_modified_dh(
        [[0, 0, 0, 0], [0, 0.5, 0, 0]], masses=[0.0, 1.0], coms=[[0, 0, 0], [0.2, 0, 0]],
        inertias=[np.diag([0.0, 0.0, 0.35]), np.diag([0.01, 0.02, 0.03])])
    D = lagrange_dynamics(r, gravity=(0.0, 0.0, -9.81))
    qv = [0.3, 0.7]
    M = _value(D.M, D.q, qv)
    np.testing.assert_allclose(M, mass_matrix(r, qv), atol=1e-12)
    assert M[0, 0] == pytest.approx(0.35 + 0.47296843745689770)


def test_determinant_sign_with_antiparallel_axes_2_and_3():
    # alpha_2 = pi turns z3 against z2: the factors gave +0.05224, det J is -0.05224
    rows = [[0, 0, 0, 0], [-np.pi / 2, 0.1, 0, 0], [np.pi, 0.4, 0, 0],
            [-np.pi / 2, 0.05, 0, 0.35], [np.pi / 2, 0, 0, 0], [-np.pi / 2, 0, 0, 0]]
    r = SerialRobot.from_modified_dh(rows)
    d = jacobian_determinant(r)
    q = joint_symbols(6)
    for qv in ([0.3, 0.5, -0.8, 0.4, 0.9, -0.2], [-1.2, 2.0, 0.7, -2.5, -0.6, 1.4]):
        value = float(d.determinant.subs(dict(zip(q, qv, strict=True))))
        assert value == pytest.approx(np.linalg.det(jacobian(r, qv)), abs=1e-12)
    assert abs(float(d.determinant.subs(dict(zip(q, [0.3, 0.5, -0.8, 0.4, 0.9, -0.2],
                                                 strict=True)))) + 0.052240853057996604) < 1e-12


def test_puma_determinant_matches_numeric():
    r = puma560()
    d = jacobian_determinant(r)
    q = joint_symbols(6)
    qv = [0.4, -0.9, 1.3, 0.2, -1.1, 0.6]
    value = float(d.determinant.subs(dict(zip(q, qv, strict=True))))
    assert value == pytest.approx(np.linalg.det(jacobian(r, qv)), abs=1e-12)


@pytest.mark.parametrize(("gravity", "match"), [
    ((0.0, -9.81), r"Expected gravity with shape \(3,\), got shape \(2,\)"),
    ((0.0, 0.0, float("nan")), r"Expected gravity with finite entries, got NaN"),
])
def test_gravity_is_validated(gravity, match):
    # was: sympy ShapeError from deep inside (2-vector), or nan in G
    with pytest.raises(ValueError, match=match):
        lagrange_dynamics(planar([1.0]), gravity=gravity)
