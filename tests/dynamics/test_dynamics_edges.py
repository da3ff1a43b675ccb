"""Edges of the dynamics: near-singular operational-space inertia, the simulation grid and
divergence, inertia combination input checks, payloads and friction at rest, passivity."""

from __future__ import annotations

import mpmath
import numpy as np
import pinocchio as pin
import pytest
from example_robot_data import load

import robotik.dynamics as dyn
from robotik import models
from robotik.errors import SingularityError
from robotik.interop.pinocchio import to_pinocchio
from robotik.kinematics import Chain
from robotik.robots import SerialRobot

Q0 = np.deg2rad([0, 20, -10, 0, 40, 0])


@pytest.fixture(scope="module")
def ur5():
    return models.ur5().with_friction(0.0, 0.0)


@pytest.fixture(scope="module")
def irb():
    return models.irb1100()


def _spinner(coulomb: float = 0.0, viscous: float = 0.0) -> Chain:
    """One revolute joint about the vertical z: 1 kg at 1 m (inertia 1 kg m^2), no gravity
    torque."""
    return Chain(placements=np.eye(4)[None], axes=[[0, 0, 1]], prismatic=[False],
                 masses=[1.0], coms=[[1.0, 0, 0]], inertias=[np.zeros((3, 3))],
                 coulomb=[coulomb], viscous=[viscous])


# ------------------------------------------------------------------ operational-space inertia
def _lambda_reference(J: np.ndarray, M: np.ndarray) -> np.ndarray:
    """(J M^-1 J^T)^-1 in 60-digit arithmetic from the same float J and M."""
    with mpmath.workdps(60):
        Jm, Mm = mpmath.matrix(J.tolist()), mpmath.matrix(M.tolist())
        L = mpmath.inverse(Jm * mpmath.inverse(Mm) * Jm.T)
        return np.array([[float(L[i, j]) for j in range(6)] for i in range(6)])


@pytest.mark.parametrize("q5", [1e-6, 3e-9])
def test_cartesian_inertia_near_a_wrist_singularity_keeps_its_digits(ur5, q5: float) -> None:
    # UR5 with q5 small: sigma_min / sigma_max of J is 2.4e-7 and 7e-10, above the 1e-10 at
    # which cartesian_dynamics refuses. Forming J M^-1 J^T squares cond(J): Lambda was off
    # by 7e-4 and 0.96 (relative); the QR route is good to about 1e-8.
    q = np.array([0.3, -1.0, 1.2, 0.4, q5, 0.2])
    cd = dyn.cartesian_dynamics(ur5, q, np.zeros(6))
    s = np.linalg.svd(cd.J, compute_uv=False)
    assert 1e-10 < s[-1] / s[0] < 1e-6
    ref = _lambda_reference(cd.J, dyn.mass_matrix(ur5, q))
    assert np.abs(cd.Lambda - ref).max() < 1e-7 * np.abs(ref).max()


def test_cartesian_inertia_at_the_singularity_is_refused(ur5) -> None:
    q = np.array([[0.3, -1.0, 1.2, 0.4, 1.0, 0.2], [0.3, -1.0, 1.2, 0.4, 0.0, 0.2]])
    with pytest.raises(SingularityError, match=r"batch index \(1,\).*smallest singular"):
        dyn.cartesian_dynamics(ur5, q, np.zeros(6))


def test_cartesian_dynamics_matches_pinocchio_and_single_calls(ur5, rng) -> None:
    model, fid = to_pinocchio(ur5)
    data = model.createData()
    q = rng.uniform(-2, 2, (4, 6))
    qd = rng.uniform(-2, 2, (4, 6))
    g = np.array([1.0, -2.0, -9.0])
    model.gravity = pin.Motion(g, np.zeros(3))
    cd = dyn.cartesian_dynamics(ur5, q, qd, gravity=g)
    for k in range(4):
        pin.computeJointJacobians(model, data, q[k])
        pin.framesForwardKinematics(model, data, q[k])
        J = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
        M = pin.crba(model, data, q[k])
        M = np.triu(M) + np.triu(M, 1).T
        A = J @ np.linalg.solve(M, J.T)
        Lam = np.linalg.inv(A)
        G = pin.computeGeneralizedGravity(model, data, q[k])
        np.testing.assert_allclose(cd.Lambda[k], Lam, rtol=0, atol=1e-9 * np.abs(Lam).max())
        np.testing.assert_allclose(cd.p[k], Lam @ J @ np.linalg.solve(M, G), rtol=0,
                                   atol=1e-8)
        one = dyn.cartesian_dynamics(ur5, q[k], qd[k], gravity=g)
        for name in ("Lambda", "mu", "p", "J", "J_dot_qd"):
            a, b = getattr(one, name), getattr(cd, name)[k]
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-12 * max(1.0, np.abs(b).max()))
        # the torques for a TCP acceleration produce it
        x_dd = np.array([0.1, -0.2, 0.3, 0.5, -0.1, 0.2])
        qdd = dyn.forward_dynamics(ur5, q[k], qd[k], one.torques(x_dd), gravity=g)
        np.testing.assert_allclose(one.J @ qdd + one.J_dot_qd, x_dd, rtol=0, atol=1e-10)


def test_cartesian_dynamics_names_a_mass_matrix_that_is_not_positive_definite() -> None:
    massless = Chain(placements=np.tile(np.eye(4), (6, 1, 1)), axes=np.tile([0, 0, 1.0], (6, 1)),
                     prismatic=[False] * 6)
    with pytest.raises(SingularityError, match="mass matrix is not positive definite"):
        dyn.cartesian_dynamics(massless, np.zeros(6), np.zeros(6))
    empty = dyn.cartesian_dynamics(models.ur5(), np.zeros((0, 6)), np.zeros((0, 6)))
    assert empty.Lambda.shape == (0, 6, 6) and empty.p.shape == (0, 6)


# ------------------------------------------------------------------ simulation time grid
@pytest.mark.parametrize(("span", "dt", "steps"), [
    (0.0014, 1e-3, 2),   # round(1.4) = 1 made the step 1.4 ms
    (0.0105, 1e-3, 11),  # round(10.5) = 10 made it 1.05 ms
    (0.0025, 1e-3, 3),   # round(2.5) = 2: 1.25 ms
    (1.1, 0.1, 11),      # 1.1 / 0.1 = 11.000000000000002: still 11
    (0.3, 0.1, 3),       # 0.3 / 0.1 = 2.9999999999999996: still 3
    (0.7, 0.01, 70),     # 70 steps as before, but t0 + 70 h was 0.7000000000000001
    (0.0004, 1e-3, 1),
])
def test_simulation_step_never_exceeds_dt_and_ends_at_t1(span: float, dt: float,
                                                         steps: int) -> None:
    c = _spinner()
    traj = dyn.simulate(c, [0.0], [1.0], 0.0, (0.0, span), dt=dt)
    assert len(traj.t) == steps + 1
    assert traj.dt == pytest.approx(span / steps, rel=1e-15)
    assert traj.dt <= dt * (1 + 1e-12)
    assert traj.t[-1] == span  # t0 + N h was 0.010500000000000002 for span 0.0105
    np.testing.assert_allclose(traj.q[:, 0], traj.t, rtol=0, atol=1e-15)  # q = t (spinning)


def test_sampled_torques_follow_the_grid() -> None:
    c = _spinner()
    # 11 samples of 0.955 ms over 10.5 ms (the grid needs shape (12, 1))
    tau = np.ones((12, 1))
    traj = dyn.simulate(c, [0.0], [0.0], tau, (0.0, 0.0105), dt=1e-3)
    np.testing.assert_allclose(traj.q[-1], [0.5 * 0.0105 ** 2], rtol=1e-12)
    with pytest.raises(ValueError, match=r"\(12, 1\), got shape \(11, 1\)"):
        dyn.simulate(c, [0.0], [0.0], np.ones((11, 1)), (0.0, 0.0105), dt=1e-3)


def test_simulation_that_diverges_names_the_step(irb) -> None:
    # 0.1 s steps blow the IRB 1100 up: the energy computation then failed with
    # "Expected q with finite entries, got NaN" (an argument the caller never passed)
    with pytest.raises(ValueError, match=r"Expected dt small enough .* got dt = 0\.1 s"):
        dyn.simulate(irb, Q0, np.ones(6), 0.0, (0.0, 5.0), dt=0.1)


    def stiff(t, q, qd):  # a PD law with gains far too high for 20 ms steps
        with np.errstate(over="ignore", invalid="ignore"):
            return -1e6 * q - 1e3 * qd

    # the state grows until the controller's torque overflows: that is what is named
    with pytest.raises(ValueError, match=r"torque\(t, q, qd\) with finite entries, got inf"):
        dyn.simulate(_spinner(), [0.1], [0.0], stiff, (0.0, 10.0), dt=0.02)


def test_simulation_passes_on_a_controller_error_for_a_finite_state() -> None:
    def broken(t, q, qd):
        if t > 0.0:
            raise ValueError("controller: no reference after t = 0")
        return np.zeros(1)

    with pytest.raises(ValueError, match="controller: no reference"):
        dyn.simulate(_spinner(), [0.0], [1.0], broken, (0.0, 0.01))


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"t_span": (0.0, 0.0)}, r"t1 > t0"),
    ({"t_span": (0.0, 1.0), "dt": -1e-3}, r"dt > 0, got -0.001"),
    ({"t_span": (0.0, 1.0), "dt": 0.0}, r"dt > 0, got 0.0"),
])
def test_simulation_refuses_empty_spans_and_bad_steps(kwargs, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        dyn.simulate(_spinner(), [0.0], [1.0], 0.0, **kwargs)


@pytest.mark.parametrize(("value", "match"), [
    (np.full(1, np.nan), "torque\\(t, q, qd\\) with finite entries"),
    (np.zeros(2), r"torque\(t, q, qd\) with shape \(1,\), got shape \(2,\)"),
    (None, r"torque\(t, q, qd\) with shape \(1,\)"),
])
def test_controller_output_errors_name_the_controller(value, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        dyn.simulate(_spinner(), [0.0], [1.0], lambda t, q, qd: value, (0.0, 0.01))


# ------------------------------------------------------------------ stiction and energy
@pytest.mark.parametrize(("tau", "q_end"), [(1.999, 0.0), (2.0, 0.0), (-2.0, 0.0),
                                            (2.001, 0.5 * 0.001 * 0.1 ** 2),
                                            (-3.0, -0.5 * 1.0 * 0.1 ** 2)])
def test_joint_at_rest_sticks_below_and_breaks_loose_above_coulomb(tau: float,
                                                                   q_end: float) -> None:
    traj = dyn.simulate(_spinner(coulomb=2.0), [0.0], [0.0], tau, (0.0, 0.1), dt=0.01)
    np.testing.assert_allclose(traj.q[-1], [q_end], rtol=1e-9, atol=0)
    assert traj.stuck[:, 0].all() == (abs(tau) <= 2.0)


def test_coulomb_friction_at_rest_is_zero_outside_simulate() -> None:
    c = _spinner(coulomb=2.0, viscous=0.5)
    assert dyn.inverse_dynamics(c, [0.0], [0.0], [1.0]).tolist() == [1.0]  # sign(0) = 0
    assert dyn.inverse_dynamics(c, [0.0], [-0.0], [1.0]).tolist() == [1.0]
    assert dyn.friction_torques(c, [[-1.0], [0.0], [1e-300]]).tolist() == [[-2.5], [0.0], [2.0]]
    assert dyn.forward_dynamics(c, [0.0], [0.0], [1.0]).tolist() == [1.0]  # no stiction here


def test_sliding_joint_stops_where_coulomb_friction_stops_it() -> None:
    # qd0 = 1, deceleration 2: at rest after 0.5 s at q = 0.25, then stuck
    traj = dyn.simulate(_spinner(coulomb=2.0), [0.0], [1.0], 0.0, (0.0, 1.0), dt=0.01)
    np.testing.assert_allclose(traj.q[-1], [0.25], rtol=1e-12)
    assert traj.qd[-1].tolist() == [0.0] and traj.stuck[traj.t > 0.5, 0].all()


def test_energy_conserved_without_friction_and_decreasing_with_viscous(irb) -> None:
    robot = irb.with_friction(0.0, 0.0)
    base = np.eye(4)
    base[:3, :3] = pin.exp3(np.array([0.7, 0.0, 0.3]))
    robot = robot.with_base(base)
    g = np.array([1.0, -2.0, -9.0])
    traj = robot.simulate(Q0, np.ones(6), 0.0, (0.0, 0.3), gravity=g)
    assert np.ptp(traj.energy) < 1e-9 * np.abs(traj.energy).max()
    viscous = dyn.simulate(robot.with_friction(0.5, 0.0), Q0, np.ones(6), 0.0, (0.0, 0.3),
                           gravity=g)
    assert np.all(np.diff(viscous.energy) < 0.0)


def test_passivity_and_gravity_as_the_gradient_of_the_potential(rng) -> None:
    base = np.eye(4)
    base[:3, :3] = pin.exp3(np.array([0.4, -0.7, 0.2]))
    base[:3, 3] = [0.3, -0.2, 0.8]
    g = np.array([1.5, -2.0, -9.0])
    for robot in (models.ur5().with_base(base), models.puma560().with_base(base)):
        q, qd = rng.uniform(-2, 2, 6), rng.uniform(-2, 2, 6)
        M_dot = np.einsum("kij,k->ij", dyn.mass_matrix_derivatives(robot, q), qd)
        N = M_dot - 2.0 * dyn.coriolis_matrix(robot, q, qd)
        assert np.abs(N + N.T).max() < 1e-12
        e = 1e-6
        U = [dyn.mechanical_energy(robot, q + s * e * np.eye(6), np.zeros(6), gravity=g)
             for s in (1.0, -1.0)]
        np.testing.assert_allclose((U[0] - U[1]) / (2 * e),
                                   dyn.gravity_torques(robot, q, gravity=g), atol=1e-7)


# ------------------------------------------------------------------ inertias and payloads
def test_combine_inertias_checks_its_inputs() -> None:
    z = np.zeros((3, 3))
    # lists work like arrays (they raised TypeError: can't multiply sequence by float)
    m, c, I = dyn.combine_inertias(1.0, [0, 0, 0], z.tolist(), 1.0, [2, 0, 0], z)
    assert (m, c.tolist(), np.diag(I).tolist()) == (2.0, [1.0, 0.0, 0.0], [0.0, 2.0, 2.0])
    # a negative mass made the total 0 and the result (0, origin, 0) silently
    with pytest.raises(ValueError, match=r"Expected m2 >= 0, got -1.0"):
        dyn.combine_inertias(1.0, np.zeros(3), z, -1.0, np.array([2.0, 0, 0]), z)
    with pytest.raises(ValueError, match=r"Expected m1 to be finite, got nan"):
        dyn.combine_inertias(np.nan, np.zeros(3), z, 1.0, np.zeros(3), z)
    with pytest.raises(ValueError, match=r"Expected c1 with shape \(3,\), got shape \(2,\)"):
        dyn.combine_inertias(1.0, np.zeros(2), z, 1.0, np.zeros(3), z)
    with pytest.raises(ValueError, match=r"Expected I2 with finite entries"):
        dyn.combine_inertias(1.0, np.zeros(3), z, 1.0, np.zeros(3), np.full((3, 3), np.inf))


def test_payload_goes_to_the_tcp_with_a_rotated_tool_like_pinocchio(rng) -> None:
    data = load("ur3_limited")
    robot = SerialRobot.from_urdf(data.urdf, tip_link="tool0")
    tool = np.eye(4)
    tool[:3, :3] = pin.exp3(np.array([0.3, -0.8, 0.5]))
    tool[:3, 3] = [0.01, -0.02, 0.12]
    robot = robot.with_tool(tool)
    A = rng.normal(size=(3, 3))
    mass, com, inertia = 2.5, np.array([0.03, -0.01, 0.05]), 0.01 * A @ A.T
    loaded = robot.with_payload(mass, com, inertia)
    # Pinocchio: the payload body on the last joint, placed at flange (tool0) @ tool
    model = pin.Model(data.model)
    n = model.njoints - 1
    placement = model.frames[model.getFrameId("tool0")].placement * pin.SE3(tool)
    model.appendBodyToJoint(n, pin.Inertia(mass, com, inertia), placement)
    pdata = model.createData()
    q, qd, qdd = (rng.uniform(-3, 3, (5, 6)) for _ in range(3))
    tau = loaded.inverse_dynamics(q, qd, qdd)
    for k in range(5):
        np.testing.assert_allclose(tau[k], pin.rnea(model, pdata, q[k], qd[k], qdd[k]),
                                   rtol=0, atol=1e-9)
    # a massless point payload changes nothing; the original robot is unchanged
    same = dyn.with_payload(robot, 0.0, [0.1, 0.2, 0.3])
    np.testing.assert_array_equal(same.inertias, robot.chain.inertias)
    np.testing.assert_array_equal(same.coms, robot.chain.coms)
    assert float(loaded.chain.masses[-1] - robot.chain.masses[-1]) == pytest.approx(mass)
    with pytest.raises(ValueError, match="mass"):
        dyn.with_payload(robot, -1.0)
