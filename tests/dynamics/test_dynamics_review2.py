"""Third look at the dynamics edges: cholesky_solve's symmetry check, and cross-checks against
Pinocchio the other suites leave out (the SCARA's prismatic joint under gravity in other
directions, a payload with its own inertia on a tilted Panda with fext, velocities of
1e3 rad/s, float32 and int inputs on the single and the batch path, the simulation against an
independent RK4 on pin.aba, M at singular configurations)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from example_robot_data import load

import robotik.dynamics as dyn
from robotik import models
from robotik.interop.pinocchio import to_pinocchio
from robotik.robots import SerialRobot


def _symmetric(M: np.ndarray) -> np.ndarray:
    """Pinocchio fills the upper triangle of crba only."""
    return np.triu(M) + np.triu(M, 1).T


def _rotation(rng: np.random.Generator) -> np.ndarray:
    return pin.exp3(rng.normal(size=3))


def _fext(model: pin.Model, data: pin.Data, fid: int, q: np.ndarray, f: np.ndarray) -> list:
    """rnea's fext for a wrench f = [force; moment] the tool exerts (world-aligned, at the
    TCP): -f on the TCP's joint, moved to its frame (fext is per joint, local, about its
    origin)."""
    pin.framesForwardKinematics(model, data, q)
    p_tcp = data.oMf[fid].translation
    on_tool = pin.Force(-f[:3], -f[3:] + np.cross(p_tcp, -f[:3]))  # world, at the origin
    joint = model.frames[fid].parentJoint
    fext = [pin.Force.Zero() for _ in range(model.njoints)]
    fext[joint] = data.oMi[joint].actInv(on_tool)
    return fext


# ------------------------------------------------------------------ cholesky_solve
def test_cholesky_solve_refuses_an_asymmetric_matrix_instead_of_reading_its_lower_half() -> None:
    # before: the upper triangle was ignored, so this returned [0.5, 0.3333] (the solution
    # for [[4, 0], [0, 3]]) where M x = b has the solution [0.3333, 0.3333], without a word
    M = np.array([[4.0, 2.0], [0.0, 3.0]])
    with pytest.raises(ValueError, match=r"Expected M to be symmetric \(to a relative 1e-09\), "
                                         r"got max \|M_ij - M_ji\| = 2 with max \|M_ij\| = 4: "
                                         r"the Cholesky factorization reads only the lower"):
        dyn.cholesky_solve(M, [2.0, 1.0])
    stack = np.stack([np.eye(2), np.eye(2), M.T])  # one bad item of a batch: named
    with pytest.raises(ValueError, match=r"= 2 with max \|M_ij\| = 4 at index \(2,\)"):
        dyn.cholesky_solve(stack, [2.0, 1.0])


def test_cholesky_solve_accepts_rounding_asymmetry_and_a_mass_matrix(rng) -> None:
    A = rng.normal(size=(4, 5, 5))
    M = A @ np.swapaxes(A, -1, -2) + np.eye(5)
    M[:, 0, 1] *= 1.0 + 1e-13  # what a computed product J M^-1 J^T may carry
    b = rng.normal(size=5)
    x = dyn.cholesky_solve(M, b)
    np.testing.assert_allclose(np.einsum("...ij,...j->...i", np.tril(M) + np.swapaxes(
        np.tril(M, -1), -1, -2), x), np.broadcast_to(b, (4, 5)), rtol=0, atol=1e-10)
    robot = models.ur5()
    q = rng.uniform(-2, 2, 6)
    M_q = robot.mass_matrix(q)  # symmetric by construction: never refused
    np.testing.assert_allclose(dyn.cholesky_solve(M_q, np.ones(6)),
                               np.linalg.solve(M_q, np.ones(6)), rtol=1e-12)


# ------------------------------------------------------------------ prismatic joints, gravity
@pytest.mark.parametrize("gravity", [(0.0, 0.0, -9.81), (0.0, 0.0, 0.0), (3.0, -2.0, 1.0),
                                     (9.81, 0.0, 0.0)])
def test_scara_with_its_prismatic_joint_equals_pinocchio_in_any_gravity(gravity, rng) -> None:
    robot = models.scara().with_friction(0.0, 0.0)
    assert robot.chain.prismatic.tolist() == [False, False, True, False]
    model, fid = to_pinocchio(robot)
    model.gravity.linear = np.array(gravity)
    data = model.createData()
    q, qd, qdd = rng.uniform(-1, 1, (3, 4, 4))
    f = rng.normal(size=6) * [10, 10, 10, 1, 1, 1]
    tau = dyn.inverse_dynamics(robot, q, qd, qdd, gravity=gravity)
    tau_f = dyn.inverse_dynamics(robot, q, qd, qdd, f_tcp=f, gravity=gravity)
    M, C = dyn.mass_matrix(robot, q), dyn.coriolis_matrix(robot, q, qd)
    G = dyn.gravity_torques(robot, q, gravity=gravity)
    qdd_fd = dyn.forward_dynamics(robot, q, qd, qdd, gravity=gravity)  # qdd as torques
    for k in range(4):
        np.testing.assert_allclose(tau[k], pin.rnea(model, data, q[k], qd[k], qdd[k]),
                                   rtol=0, atol=1e-12)
        expected = pin.rnea(model, data, q[k], qd[k], qdd[k], _fext(model, data, fid, q[k], f))
        np.testing.assert_allclose(tau_f[k], expected, rtol=0, atol=1e-12)
        np.testing.assert_allclose(M[k], _symmetric(pin.crba(model, data, q[k])), rtol=0,
                                   atol=1e-12)
        np.testing.assert_allclose(C[k], pin.computeCoriolisMatrix(model, data, q[k], qd[k]),
                                   rtol=0, atol=1e-12)
        np.testing.assert_allclose(G[k], pin.computeGeneralizedGravity(model, data, q[k]),
                                   rtol=0, atol=1e-12)
        np.testing.assert_allclose(qdd_fd[k], pin.aba(model, data, q[k], qd[k], qdd[k]),
                                   rtol=1e-12, atol=1e-12)
        # the single-state (traced) path gives the batch's values
        np.testing.assert_allclose(dyn.forward_dynamics(robot, q[k], qd[k], qdd[k],
                                                        gravity=gravity), qdd_fd[k],
                                   rtol=1e-13, atol=1e-13)
    M_dot = np.einsum("...kij,...k->...ij", dyn.mass_matrix_derivatives(robot, q), qd)
    N = M_dot - 2.0 * C
    np.testing.assert_allclose(N, -np.swapaxes(N, -1, -2), rtol=0, atol=1e-14)


# ------------------------------------------------------------------ payload with inertia
def test_payload_with_inertia_on_a_tilted_panda_with_a_tool_equals_pinocchio(rng) -> None:
    """A payload with its own inertia and COM offset behind a rotated tool, on a robot whose
    base is tilted against a gravity that is not vertical: every term and fext as Pinocchio
    with the payload appended to the last body."""
    robot = SerialRobot.from_urdf(load("panda").urdf, tip_link="panda_link8").with_friction(
        0.0, 0.0)
    base, tool = np.eye(4), np.eye(4)
    base[:3, :3], base[:3, 3] = _rotation(rng), [0.3, -0.2, 0.8]
    tool[:3, :3], tool[:3, 3] = _rotation(rng), [0.02, 0.01, 0.15]
    robot = robot.with_base(base).with_tool(tool)
    A = rng.normal(size=(3, 3))
    mass, com, inertia = 1.7, np.array([0.03, -0.02, 0.07]), 0.01 * A @ A.T
    loaded = robot.with_payload(mass, com, inertia)
    model, fid = to_pinocchio(robot)
    frame = model.frames[fid]
    model.appendBodyToJoint(frame.parentJoint, pin.Inertia(mass, com, inertia), frame.placement)
    g = np.array([1.0, 2.0, -9.0])
    model.gravity.linear = g
    data = model.createData()
    q, qd, qdd = rng.uniform(-2, 2, (3, 3, 7))
    f = rng.normal(size=(3, 6)) * [10, 10, 10, 1, 1, 1]
    tau = dyn.inverse_dynamics(loaded, q, qd, qdd, f_tcp=f, gravity=g)
    energy = dyn.mechanical_energy(loaded, q, qd, gravity=g)
    for k in range(3):
        fext = _fext(model, data, fid, q[k], f[k])
        expected = pin.rnea(model, data, q[k], qd[k], qdd[k], fext)
        np.testing.assert_allclose(tau[k], expected, rtol=0, atol=1e-11)
        np.testing.assert_allclose(dyn.forward_dynamics(loaded, q[k], qd[k], expected, f_tcp=f[k],
                                                        gravity=g), qdd[k], rtol=0, atol=1e-10)
        np.testing.assert_allclose(dyn.mass_matrix(loaded, q[k]),
                                   _symmetric(pin.crba(model, data, q[k])), rtol=0, atol=1e-12)
        np.testing.assert_allclose(dyn.gravity_torques(loaded, q[k], gravity=g),
                                   pin.computeGeneralizedGravity(model, data, q[k]), rtol=0,
                                   atol=1e-12)
        np.testing.assert_allclose(energy[k], pin.computeMechanicalEnergy(model, data, q[k],
                                                                          qd[k]), rtol=1e-13)


# ------------------------------------------------------------------ extreme velocities
@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_forward_dynamics_at_1e3_rad_per_s_keeps_its_relative_accuracy(name: str, rng) -> None:
    """Centrifugal terms of ~1e6 times the inertias cancel nothing they should not: the
    accelerations agree with pin.aba to 1e-12 relative on both paths."""
    if name == "panda":
        robot = SerialRobot.from_urdf(load("panda").urdf, tip_link="panda_link8")
    else:
        robot = SerialRobot.from_urdf(load("ur5").urdf, tip_link="tool0")
    model, _ = to_pinocchio(robot.with_friction(0.0, 0.0))
    robot = robot.with_friction(0.0, 0.0)
    data = model.createData()
    n = robot.n_joints
    q = rng.uniform(-2, 2, (3, n))
    qd = rng.choice([-1.0, 1.0], (3, n)) * rng.uniform(500.0, 1000.0, (3, n))
    tau = rng.uniform(-50, 50, (3, n))
    batch = dyn.forward_dynamics(robot, q, qd, tau)
    for k in range(3):
        expected = pin.aba(model, data, q[k], qd[k], tau[k])
        scale = np.abs(expected).max()
        assert scale > 1e5  # the velocity terms dominate
        np.testing.assert_allclose(batch[k], expected, rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(dyn.forward_dynamics(robot, q[k], qd[k], tau[k]), expected,
                                   rtol=0, atol=1e-12 * scale)
        rnea = pin.rnea(model, data, q[k], qd[k], tau[k])
        np.testing.assert_allclose(dyn.inverse_dynamics(robot, q[k], qd[k], tau[k]), rnea,
                                   rtol=0, atol=1e-13 * np.abs(rnea).max())


# ------------------------------------------------------------------ input dtypes, broadcasting
@pytest.mark.parametrize("dtype", [np.float32, np.int64])
def test_float32_and_int_inputs_give_the_float64_results_on_both_paths(dtype, rng) -> None:
    robot = models.ur5().with_friction(0.3, 0.5)
    q = rng.uniform(-3, 3, (4, 6)).astype(dtype)
    qd = rng.uniform(-3, 3, 6).astype(dtype)  # one velocity broadcast against four q
    tau = rng.uniform(-3, 3, (4, 6)).astype(dtype)
    exact = [a.astype(np.float64) for a in (q, qd, tau)]
    for fn in (dyn.inverse_dynamics, dyn.forward_dynamics):
        out = fn(robot, q, qd, tau)
        assert out.dtype == np.float64 and out.shape == (4, 6)
        np.testing.assert_array_equal(out, fn(robot, *exact))
        for k in range(4):  # the single-state path, the same numbers to rounding
            np.testing.assert_allclose(fn(robot, q[k], qd, tau[k]), out[k], rtol=1e-13,
                                       atol=1e-13)
            np.testing.assert_allclose(fn(robot, q[k].tolist(), qd.tolist(), tau[k].tolist()),
                                       out[k], rtol=1e-13, atol=1e-13)
    np.testing.assert_array_equal(dyn.mass_matrix(robot, q), dyn.mass_matrix(robot, exact[0]))
    np.testing.assert_array_equal(dyn.coriolis_matrix(robot, q, qd),
                                  dyn.coriolis_matrix(robot, exact[0], exact[1]))
    g32 = np.array([0.0, 0.0, -9.81], dtype=np.float32)
    np.testing.assert_array_equal(dyn.gravity_torques(robot, q, gravity=g32),
                                  dyn.gravity_torques(robot, q, gravity=g32.astype(float)))


def test_friction_at_exactly_zero_velocity_on_both_paths_and_its_sign() -> None:
    """sign(0) = 0 for +0.0 and -0.0 alike; the friction torque the drives must add has the
    sign of the velocity (inverse dynamics adds it, forward dynamics subtracts it)."""
    robot = models.ur5().with_friction([0.5] * 6, [1.0] * 6)
    q = np.full(6, 0.3)
    qd = np.array([0.0, -0.0, 1e-300, -1e-300, 2.0, -2.0])
    expected = np.array([0.0, 0.0, 1.0, -1.0, 2.0, -2.0])  # f_v qd + f_c sign(qd)
    np.testing.assert_array_equal(dyn.friction_torques(robot, qd) + 0.0, expected)
    np.testing.assert_array_equal(dyn.friction_torques(robot, qd[None]) + 0.0, expected[None])
    frictionless = robot.with_friction(0.0, 0.0)
    qdd = np.linspace(-1, 1, 6)
    for batch in ((), (2,)):
        args = [np.broadcast_to(x, (*batch, 6)) for x in (q, qd, qdd)]
        added = dyn.inverse_dynamics(robot, *args) - dyn.inverse_dynamics(frictionless, *args)
        np.testing.assert_allclose(added, np.broadcast_to(expected, (*batch, 6)), rtol=0,
                                   atol=1e-12)
        tau = dyn.inverse_dynamics(robot, *args)
        np.testing.assert_allclose(dyn.forward_dynamics(robot, args[0], args[1], tau), args[2],
                                   rtol=0, atol=1e-10)


# ------------------------------------------------------------------ mass matrix, simulation
@pytest.mark.parametrize("q", [np.zeros(6), [0.0, -np.pi / 2, 0.0, -np.pi / 2, 0.0, 0.0],
                               [0.3, -1.0, 1.2, 0.4, 0.0, 0.7], [0.0, 0.0, np.pi, 0.0, 0.0, 0.0]])
def test_mass_matrix_stays_positive_definite_at_singular_configurations(q) -> None:
    """Stretched arm, the home pose, a wrist singularity (q5 = 0), the folded elbow: J loses
    rank, M does not; it equals Pinocchio's and the Cholesky solve of forward dynamics runs."""
    robot = SerialRobot.from_urdf(load("ur5").urdf, tip_link="tool0")
    model = load("ur5").model
    M = dyn.mass_matrix(robot, q)
    np.testing.assert_allclose(M, _symmetric(pin.crba(model, model.createData(),
                                                      np.asarray(q, float))), rtol=0, atol=1e-12)
    assert np.linalg.eigvalsh(M)[0] > 1e-3
    assert np.isfinite(dyn.forward_dynamics(robot, q, np.zeros(6), np.zeros(6))).all()


def test_simulation_equals_an_independent_rk4_on_pinocchios_aba(rng) -> None:
    """A Puma on a tilted base, gravity not vertical, under a damping controller: simulate's
    RK4 (controller at every stage) and the same scheme written out on pin.aba agree to
    rounding; without torque the energy stays constant to 1e-12 over 0.2 s at 0.1 ms."""
    base = np.eye(4)
    base[:3, :3] = pin.exp3(np.array([0.4, -0.7, 0.2]))
    robot = models.puma560().with_friction(0.0, 0.0).with_base(base)
    model, _ = to_pinocchio(robot)
    g = np.array([1.0, -2.0, -9.0])
    model.gravity.linear = g
    data = model.createData()
    q0 = np.array([0.1, -0.5, 0.3, 0.2, 0.4, -0.1])
    v0 = np.array([1.0, -1.0, 0.5, 2.0, -1.0, 1.0])

    def controller(t: float, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        return -0.01 * qd + np.sin(t)

    res = dyn.simulate(robot, q0, v0, controller, (0.0, 0.05), dt=1e-3, gravity=g)
    h, q, v, t = 1e-3, q0.copy(), v0.copy(), 0.0

    def accel(t: float, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        return pin.aba(model, data, q, v, controller(t, q, v))

    for k in range(50):
        k1 = accel(t, q, v)
        v2 = v + h / 2 * k1
        k2 = accel(t + h / 2, q + h / 2 * v, v2)
        v3 = v + h / 2 * k2
        k3 = accel(t + h / 2, q + h / 2 * v2, v3)
        v4 = v + h * k3
        k4 = accel(t + h, q + h * v3, v4)
        q, v = q + h / 6 * (v + 2 * v2 + 2 * v3 + v4), v + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        t += h
        np.testing.assert_allclose(res.q[k + 1], q, rtol=0, atol=1e-12)
        np.testing.assert_allclose(res.qd[k + 1], v, rtol=0, atol=1e-10)
    free = dyn.simulate(robot, q0, v0, 0.0, (0.0, 0.2), dt=1e-4, gravity=g)
    assert np.ptp(free.energy) < 1e-12 * np.abs(free.energy).max()
    scara = dyn.simulate(models.scara().with_friction(0.0, 0.0), [0.1, 0.2, 0.1, 0.3],
                         [1.0, -1.0, 0.5, 2.0], 0.0, (0.0, 0.2), dt=1e-4)  # prismatic z
    assert np.ptp(scara.energy) < 1e-12 * np.abs(scara.energy).max()


def test_a_payload_on_a_chain_without_joints_is_refused_by_name() -> None:
    # (it raised an IndexError from masses[-1])
    from robotik.kinematics import Chain

    empty = Chain(placements=np.zeros((0, 4, 4)), axes=np.zeros((0, 3)), prismatic=[])
    for model in (empty, SerialRobot(empty)):
        with pytest.raises(ValueError, match="at least one joint: the payload is merged"):
            dyn.with_payload(model, 1.0)
    with pytest.raises(ValueError, match="at least one joint"):
        SerialRobot(empty).with_payload(1.0)
