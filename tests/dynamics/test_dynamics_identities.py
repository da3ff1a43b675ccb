"""Laws of the equation of motion: M SPD, M_dot - 2C skew, RNEA = M qdd + C qd + G,
batch = loop, J^T f, Cartesian dynamics round trip, payload and friction models."""

from __future__ import annotations

import math

import numpy as np
import pytest

import robotik.dynamics as dyn
from robotik import models
from robotik.kinematics import jacobian

ROBOTS = {"irb1100": models.irb1100, "ur5": models.ur5, "puma560": models.puma560}


@pytest.fixture(scope="module", params=list(ROBOTS))
def robot(request):
    return ROBOTS[request.param]()


def _states(n, size, rng):
    return (rng.uniform(-np.pi, np.pi, (size, n)), rng.uniform(-2, 2, (size, n)),
            rng.uniform(-2, 2, (size, n)))


def test_mass_matrix_symmetric_positive_definite(robot, rng) -> None:
    q, _, _ = _states(robot.n_joints, 200, rng)
    M = robot.mass_matrix(q)
    np.testing.assert_allclose(M, np.swapaxes(M, -1, -2), atol=1e-12)
    assert np.all(np.linalg.eigvalsh(M)[..., 0] > 0)


def test_rnea_equals_m_qdd_plus_c_qd_plus_g(robot, rng) -> None:
    q, qd, qdd = _states(robot.n_joints, 50, rng)
    M = robot.mass_matrix(q)
    C = robot.coriolis_matrix(q, qd)
    G = robot.gravity_torques(q)
    F = robot.friction_torques(qd)
    lhs = robot.inverse_dynamics(q, qd, qdd)
    rhs = np.einsum("...ij,...j->...i", M, qdd) + np.einsum("...ij,...j->...i", C, qd) + G + F
    np.testing.assert_allclose(lhs, rhs, atol=1e-9)
    np.testing.assert_allclose(robot.velocity_torques(q, qd),
                               np.einsum("...ij,...j->...i", C, qd), atol=1e-9)


def test_mdot_minus_2c_is_skew_and_derivatives_match_finite_differences(robot, rng) -> None:
    q, qd, _ = _states(robot.n_joints, 10, rng)
    dM = dyn.mass_matrix_derivatives(robot, q)
    eps = 1e-6
    for k in range(robot.n_joints):
        e = np.zeros(robot.n_joints)
        e[k] = eps
        fd = (robot.mass_matrix(q + e) - robot.mass_matrix(q - e)) / (2 * eps)
        np.testing.assert_allclose(dM[:, k], fd, atol=1e-7)
    Mdot = np.einsum("...kij,...k->...ij", dM, qd)
    N = Mdot - 2 * robot.coriolis_matrix(q, qd)
    np.testing.assert_allclose(N, -np.swapaxes(N, -1, -2), atol=1e-10)


@pytest.mark.parametrize("shape", [(), (1,), (3, 1, 2)])
def test_batch_equals_loop(shape, rng) -> None:
    robot = models.irb1100()
    n = robot.n_joints
    q = rng.uniform(-2, 2, (*shape, n))
    qd = rng.uniform(-2, 2, (*shape, n))
    qdd = rng.uniform(-2, 2, (*shape, n))
    f = rng.normal(size=(*shape, 6))
    funcs = {
        "inverse_dynamics": lambda *a: robot.inverse_dynamics(*a[:3]),
        "inverse_dynamics_f": lambda *a: robot.inverse_dynamics(*a[:3], f_tcp=a[3]),
        "mass_matrix": lambda *a: robot.mass_matrix(a[0]),
        "coriolis_matrix": lambda *a: robot.coriolis_matrix(a[0], a[1]),
        "gravity_torques": lambda *a: robot.gravity_torques(a[0]),
        "tcp_force_torques": lambda *a: robot.tcp_force_torques(a[0], a[3]),
        "forward_dynamics": lambda *a: robot.forward_dynamics(*a[:3]),
    }
    for name, fn in funcs.items():
        batch = fn(q, qd, qdd, f)
        flat = [fn(*(x.reshape(-1, x.shape[-1])[i] for x in (q, qd, qdd, f)))
                for i in range(int(np.prod(shape)))]
        expected = np.array(flat).reshape(batch.shape)
        np.testing.assert_allclose(batch, expected, atol=1e-12, err_msg=name)
        assert batch.shape[:len(shape)] == shape


def test_batch_broadcasts_single_velocity(rng) -> None:
    robot = models.ur5()
    q = rng.uniform(-2, 2, (4, 6))
    qd = rng.uniform(-2, 2, 6)
    out = robot.inverse_dynamics(q, qd, np.zeros(6))
    np.testing.assert_allclose(out[2], robot.inverse_dynamics(q[2], qd, np.zeros(6)))


def test_tcp_force_torques_is_jacobian_transpose(robot, rng) -> None:
    q, _, _ = _states(robot.n_joints, 20, rng)
    f = rng.normal(size=(20, 6))
    J = jacobian(robot.chain, q, frame="world")
    np.testing.assert_allclose(robot.tcp_force_torques(q, f),
                               np.einsum("...ji,...j->...i", J, f), atol=1e-10)
    # and it is exactly the f_tcp part of inverse dynamics
    qd = np.zeros_like(q)
    np.testing.assert_allclose(
        robot.inverse_dynamics(q, qd, qd, f_tcp=f) - robot.inverse_dynamics(q, qd, qd),
        robot.tcp_force_torques(q, f), atol=1e-10)


def test_friction_torques_law() -> None:
    robot = models.irb1100()
    qd = np.array([[-1.0, 0.0, 2.0, 0.5, -0.5, 0.0]])
    c = robot.chain
    np.testing.assert_allclose(robot.friction_torques(qd), c.viscous * qd + c.coulomb *
                               np.sign(qd))
    assert np.all(c.viscous > 0) and np.all(c.coulomb > 0)  # the IRB 1100 carries friction


def test_forward_dynamics_inverts_inverse_dynamics(robot, rng) -> None:
    q, qd, qdd = _states(robot.n_joints, 30, rng)
    f = rng.normal(size=(30, 6))
    tau = robot.inverse_dynamics(q, qd, qdd, f_tcp=f)
    np.testing.assert_allclose(robot.forward_dynamics(q, qd, tau, f_tcp=f), qdd, atol=1e-8)


def test_cartesian_dynamics_round_trip(rng) -> None:
    robot = models.irb1100()
    q = np.deg2rad([[10, 20, -10, 30, 40, 50], [-40, 10, -30, -20, 60, 10]])
    qd = rng.normal(size=(2, 6))
    cd = robot.cartesian_dynamics(q, qd)
    xdd = rng.normal(size=(2, 6))
    tau = cd.torques(xdd)
    qdd = robot.forward_dynamics(q, qd, tau)
    J = robot.jacobian(q)
    np.testing.assert_allclose(np.einsum("...ij,...j->...i", J, qdd) + cd.J_dot_qd, xdd,
                               atol=1e-9)
    # Lambda = (J M^-1 J^T)^-1
    M = robot.mass_matrix(q)
    A = J @ np.linalg.solve(M, np.swapaxes(J, -1, -2))
    np.testing.assert_allclose(cd.Lambda @ A, np.broadcast_to(np.eye(6), A.shape), atol=1e-8)
    # J_dot qd by finite differences of the Jacobian along qd
    eps = 1e-6
    Jd = (robot.jacobian(q + eps * qd) - robot.jacobian(q - eps * qd)) / (2 * eps)
    np.testing.assert_allclose(np.einsum("...ij,...j->...i", Jd, qd), cd.J_dot_qd, atol=1e-7)
    # at rest only gravity remains: p = Lambda J M^-1 G, mu = 0
    rest = robot.cartesian_dynamics(q[0], np.zeros(6))
    np.testing.assert_allclose(rest.mu, 0.0, atol=1e-12)
    np.testing.assert_allclose(rest.J.T @ rest.p, robot.gravity_torques(q[0]), atol=1e-9)


def test_cartesian_dynamics_singular_raises() -> None:
    from robotik.errors import SingularityError

    robot = models.irb1100()
    with pytest.raises(SingularityError, match="singular"):
        robot.cartesian_dynamics(np.deg2rad([0, 20, -10, 0, 0, 0]), np.zeros(6))  # q5 = 0
    two_link = dyn.with_payload(robot.chain.replace(
        placements=robot.chain.placements[:2], axes=robot.chain.axes[:2],
        prismatic=robot.chain.prismatic[:2], offsets=robot.chain.offsets[:2],
        masses=robot.chain.masses[:2], coms=robot.chain.coms[:2],
        inertias=robot.chain.inertias[:2], viscous=[0, 0], coulomb=[0, 0],
        lower=robot.lower[:2], upper=robot.upper[:2], velocity_limits=robot.velocity_limits[:2],
        effort_limits=robot.effort_limits[:2]), 1.0)
    with pytest.raises(SingularityError, match="fewer than 6 joints"):
        dyn.cartesian_dynamics(two_link, [0.1, 0.2], [0.0, 0.0])


def test_cartesian_dynamics_batch_equals_loop(rng) -> None:
    robot = models.irb1100()
    q = rng.uniform(-1.0, 1.0, (3, 6)) + np.deg2rad([0, 0, -30, 0, 40, 0])
    qd = rng.normal(size=(3, 6))
    batch = robot.cartesian_dynamics(q, qd)
    for k in range(3):
        single = robot.cartesian_dynamics(q[k], qd[k])
        for name in ("Lambda", "mu", "p", "J", "J_dot_qd"):
            np.testing.assert_allclose(getattr(batch, name)[k], getattr(single, name),
                                       rtol=1e-10, atol=1e-10, err_msg=name)


def _singular_configurations() -> dict[str, np.ndarray]:
    """IRB 1100 configurations exactly on the wrist, elbow and shoulder singular sets."""
    p = models.irb1100().opw_parameters
    kappa, psi3 = math.hypot(p.a2, p.c3), math.atan2(p.a2, p.c3)
    q2 = 0.3
    shoulder_q3 = math.asin(-(p.a1 + p.c2 * math.sin(q2)) / kappa) - q2 - psi3 - np.pi / 2
    return {
        "wrist": np.array([0.1, 0.2, 0.3, 0.4, 0.0, 0.5]),
        "elbow": np.array([0.1, 0.2, -np.pi / 2 - psi3, 0.4, 0.7, 0.5]),
        "shoulder": np.array([0.1, q2, shoulder_q3, 0.4, 0.7, 0.5]),
    }


@pytest.mark.parametrize("kind", ["wrist", "elbow", "shoulder"])
def test_cartesian_dynamics_raises_on_every_singular_set(kind: str) -> None:
    """Exactly on a singular set J M^-1 J^T may still pass a Cholesky factorization by
    rounding (with a Lambda of 1e13); the singular values of J catch it."""
    from robotik.errors import SingularityError

    robot = models.irb1100()
    q = _singular_configurations()[kind]
    assert [s.kind for s in robot.singularities(q)] == [kind]
    with pytest.raises(SingularityError, match=r"Jacobian is singular \(smallest singular "
                                               r"value .*: a singular configuration"):
        robot.cartesian_dynamics(q, np.full(6, 0.3))
    batch = np.stack([q + 0.2, q])
    with pytest.raises(SingularityError, match=r"at batch index \(1,\)"):
        robot.cartesian_dynamics(batch, np.zeros(6))


def test_payload_adds_its_weight_and_inertia(rng) -> None:
    robot = models.irb1100()
    com = np.array([0.01, -0.02, 0.05])
    A = rng.normal(size=(3, 3)) * 0.01
    inertia = A @ A.T
    loaded = robot.with_payload(4.0, com, inertia)
    q = rng.uniform(-2, 2, (10, 6))
    # gravity: the tool holds the payload up, i.e. pushes with m g on it at its COM
    T = robot.forward_kinematics(q)
    p_world = np.einsum("...ij,j->...i", T[..., :3, :3], com)
    force = np.broadcast_to([0.0, 0.0, 4.0 * 9.81], (10, 3))
    wrench = np.concatenate([force, np.cross(p_world, force)], -1)
    np.testing.assert_allclose(loaded.gravity_torques(q),
                               robot.gravity_torques(q) + robot.tcp_force_torques(q, wrench),
                               atol=1e-9)
    assert robot.chain.masses[-1] == models.irb1100().chain.masses[-1]  # unchanged


def test_payload_matches_pinocchio_appended_body(rng) -> None:
    import pinocchio as pin

    from robotik.interop.pinocchio import to_pinocchio

    robot = models.ur5().with_friction(0.0, 0.0)
    com = np.array([0.0, 0.03, 0.08])
    A = rng.normal(size=(3, 3)) * 0.05
    model, fid = to_pinocchio(robot)
    tcp = model.frames[fid].placement
    model.appendBodyToJoint(model.njoints - 1, pin.Inertia(2.5, com, A @ A.T), tcp)
    data = model.createData()
    loaded = robot.with_payload(2.5, com, A @ A.T)
    q, qd, qdd = _states(6, 20, rng)
    tau = loaded.inverse_dynamics(q, qd, qdd)
    for k in range(20):
        np.testing.assert_allclose(tau[k], pin.rnea(model, data, q[k], qd[k], qdd[k]),
                                   atol=1e-9)
