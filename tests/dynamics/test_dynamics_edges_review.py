"""Second review of the dynamics edges: inertia combination input checks, the simulation's
time resolution and controller errors, the Cartesian wrench's batch check, the documented
energy drift and dM recipe, and cross-checks against Pinocchio (UR5 from its URDF, the
7-joint Panda) and against the event-based LinearDrive (stick-slip)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from example_robot_data import load

import robotik.dynamics as dyn
from robotik import models
from robotik.drives import LinearDrive
from robotik.interop.pinocchio import to_pinocchio
from robotik.kinematics import Chain
from robotik.robots import SerialRobot

N = 6


def _spinner() -> Chain:
    """One revolute joint about the vertical z: 1 kg at 1 m, no gravity torque."""
    return Chain(placements=np.eye(4)[None], axes=[[0, 0, 1]], prismatic=[False],
                 masses=[1.0], coms=[[1.0, 0, 0]], inertias=[np.zeros((3, 3))])


def _symmetric(M: np.ndarray) -> np.ndarray:
    """Pinocchio fills the upper triangle of crba and computeMinverse only."""
    return np.triu(M) + np.triu(M, 1).T


@pytest.fixture(scope="module")
def ur5_urdf() -> tuple[SerialRobot, pin.Model]:
    data = load("ur5")
    return SerialRobot.from_urdf(data.urdf, tip_link="tool0"), data.model


# ------------------------------------------------------------------ combining inertias
def test_combine_inertias_refuses_an_asymmetric_inertia_instead_of_averaging_it() -> None:
    # before: averaged with its transpose, I_xy = 0.25 in the result, no error
    bad = np.array([[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    with pytest.raises(ValueError, match=r"symmetric inertia for I1, got .*asymmetry 0\.5"):
        dyn.combine_inertias(1.0, np.zeros(3), bad, 1.0, [1.0, 0, 0], np.zeros((3, 3)))
    with pytest.raises(ValueError, match=r"symmetric inertia for I2"):
        dyn.combine_inertias(1.0, np.zeros(3), np.zeros((3, 3)), 1.0, [1.0, 0, 0], bad)


def test_combine_inertias_refuses_an_inertia_that_is_not_positive_semi_definite() -> None:
    # before: -E accepted, giving the "inertia" diag(-1, -0.33, -0.33) kg m^2
    with pytest.raises(ValueError, match=r"positive \(semi-\)definite inertia for I2, got "
                                         r"principal moments \[-1\.0, -1\.0, -1\.0\]"):
        dyn.combine_inertias(1.0, np.zeros(3), np.zeros((3, 3)), 2.0, [1.0, 0, 0], -np.eye(3))


def test_combine_inertias_accepts_rounding_noise_and_equals_pinocchios_sum(rng) -> None:
    A, B = rng.normal(size=(2, 3, 3)) * 0.1
    I1, I2 = A @ A.T, B @ B.T
    I1[0, 1] += 1e-9  # URDF-style rounding noise passes (tolerance 1e-12 + 1e-6 max|I|)
    c1, c2 = rng.normal(size=(2, 3))
    m, c, inertia = dyn.combine_inertias(1.5, c1, I1, 0.7, c2, I2)
    reference = pin.Inertia(1.5, c1, 0.5 * (I1 + I1.T)) + pin.Inertia(0.7, c2, I2)
    assert m == pytest.approx(reference.mass, rel=1e-15)
    np.testing.assert_allclose(c, reference.lever, rtol=0, atol=1e-15)
    np.testing.assert_allclose(inertia, reference.inertia, rtol=0, atol=1e-12)


def test_payload_inertia_checks_name_the_payload_and_leave_the_triangle_inequality() -> None:
    robot = models.irb1100()
    with pytest.raises(ValueError, match="symmetric inertia for the payload"):
        robot.with_payload(1.0, [0, 0, 0], [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]])
    with pytest.raises(ValueError, match=r"definite inertia for the payload"):
        robot.with_payload(1.0, [0, 0, 0], np.diag([1.0, 1.0, -1.0]))
    # as for a link (documented), the triangle inequality is not enforced: 3 > 1 + 1 passes
    loaded = robot.with_payload(1.0, [0, 0, 0], np.diag([1.0, 1.0, 3.0]))
    assert loaded.chain.masses[-1] == pytest.approx(robot.chain.masses[-1] + 1.0)


# ------------------------------------------------------------------ simulation time grid
@pytest.mark.parametrize(("t_span", "dt"), [
    ((0.0, 1.0), 1e-320),            # before: OverflowError (an infinite step count)
    ((0.0, 1.0), 1e-300),            # before: numpy's "Maximum allowed size exceeded"
    ((1e9, 1e9 + 1e-6), 1e-9),       # before: 955 samples at only 9 distinct times
])
def test_simulation_refuses_a_step_the_times_cannot_resolve(t_span, dt: float) -> None:
    with pytest.raises(ValueError, match=r"Expected dt larger than the floating-point "
                                         r"resolution of the times"):
        dyn.simulate(_spinner(), [0.0], [1.0], 0.0, t_span, dt=dt)


def test_simulation_at_a_large_start_time_keeps_distinct_increasing_times() -> None:
    t0 = 1e9  # the spacing of floats there is 2**-23 s = 1.19e-7 s
    res = dyn.simulate(_spinner(), [0.0], [1.0], 0.0, (t0, t0 + 1e-6), dt=2.4e-7)
    assert np.all(np.diff(res.t) > 0) and res.t[-1] == t0 + 1e-6
    assert res.dt <= 2.4e-7
    np.testing.assert_allclose(res.q[-1], [res.t[-1] - t0], rtol=1e-12)  # qd = 1 rad/s


def test_controller_errors_name_the_time_of_the_call() -> None:
    # before: the message gave no time, so a controller failing mid-run was hard to find
    def controller(t: float, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        return np.array([np.nan if t > 0.0042 else 0.0])

    with pytest.raises(ValueError, match=r"torque\(t, q, qd\) with finite entries, got NaN "
                                         r"\(at t = 0\.0045 s\)"):
        dyn.simulate(_spinner(), [0.0], [1.0], controller, (0.0, 0.01))


def test_rk4_energy_drift_is_the_documented_one_and_fourth_order() -> None:
    robot = models.irb1100().with_friction(0.0, 0.0)
    q0 = np.deg2rad([0, 30, -20, 0, 40, 0])
    drift = {}
    for dt in (2e-3, 1e-3):
        res = robot.simulate(q0, np.zeros(N), 0.0, (0.0, 1.0), dt=dt)
        drift[dt] = np.ptp(res.energy) / abs(res.energy[0])
    assert 1e-9 < drift[1e-3] < 3e-8  # the docstring: 1e-8 to 3e-8 (it said about 1e-9)
    assert 10.0 < drift[2e-3] / drift[1e-3] < 25.0  # O(dt^4): 16 for half the step


def test_simulation_stick_slip_converges_to_the_event_based_linear_drive() -> None:
    """A vertical prismatic axis is the sheet's LinearDrive (exact event switching): the
    fixed-step stick-slip agrees to O(dt), with the same stick phases."""
    m, fv, fc = 2.0, 0.5, 3.0
    axis = Chain(placements=np.eye(4)[None], axes=[[0, 0, 1]], prismatic=[True], masses=[m],
                 coms=[[0, 0, 0]], inertias=[np.zeros((3, 3))], viscous=[fv], coulomb=[fc])
    drive = LinearDrive(mass=m, viscous=fv, coulomb=fc, weight=m * 9.81)

    def force(t: float, x: float, v: float) -> float:
        return m * 9.81 + 6.0 * np.sin(3.0 * t)

    res = dyn.simulate(axis, [0.0], [0.0], lambda t, q, qd: np.array([force(t, 0, 0)]),
                       (0.0, 2.5), dt=1e-3)
    ref = drive.simulate(force, (0.0, 2.5), t_eval=res.t[::10])
    np.testing.assert_allclose(res.q[::10, 0], ref.x, rtol=0, atol=3e-4)  # 1e-4 measured
    np.testing.assert_allclose(res.qd[::10, 0], ref.v, rtol=0, atol=3e-4)  # 1.5e-4
    assert (res.stuck[::10, 0] != ref.stuck).sum() <= 2  # switch samples within one step
    assert res.stuck[:, 0].any() and not res.stuck[:, 0].all()


# ------------------------------------------------------------------ Coriolis and dM/dq
def test_mass_matrix_derivative_recipe_of_the_docstring_holds_for_a_batch(rng) -> None:
    robot = models.ur5()
    q, qd = rng.uniform(-2, 2, (2, 3, N))
    dM = dyn.mass_matrix_derivatives(robot, q)
    M_dot = np.einsum("...kij,...k->...ij", dM, qd)  # the documented recipe
    eps = 1e-6
    numeric = (dyn.mass_matrix(robot, q + eps * qd) - dyn.mass_matrix(robot, q - eps * qd)) / (
        2 * eps)
    np.testing.assert_allclose(M_dot, numeric, rtol=0, atol=1e-7)
    C = dyn.coriolis_matrix(robot, q, qd)
    skew = M_dot - 2 * C
    np.testing.assert_allclose(skew, -np.swapaxes(skew, -1, -2), rtol=0, atol=1e-12)


# ------------------------------------------------------------------ Cartesian dynamics
def test_cartesian_wrench_names_x_dd_when_batches_do_not_broadcast() -> None:
    # before: numpy's einsum message ("operands could not be broadcast ... remapped shapes")
    robot = models.irb1100()
    q = np.deg2rad([[0, 20, -10, 0, 40, 0], [0, 30, -10, 0, 40, 0]])
    cd = robot.cartesian_dynamics(q, np.zeros(N))
    with pytest.raises(ValueError, match=r"Expected x_dd with a batch shape that broadcasts "
                                         r"against the states' \(2,\), got shape \(3, 6\)"):
        cd.torques(np.zeros((3, 6)))
    assert cd.torques(np.zeros((4, 1, 6))).shape == (4, 2, N)  # broadcasting still works
    np.testing.assert_array_equal(cd.wrench(np.zeros(6)), cd.mu + cd.p)


def _pinocchio_cartesian(model: pin.Model, fid: int, q: np.ndarray, qd: np.ndarray):
    """Lambda, mu, p and J from Pinocchio: M^-1 by computeMinverse after aba in the WORLD
    convention (the two-argument form needs it), classical TCP acceleration at qdd = 0."""
    data = model.createData()
    nv = model.nv
    pin.computeJointJacobians(model, data, q)
    pin.framesForwardKinematics(model, data, q)
    J = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
    pin.aba(model, data, q, qd, np.zeros(nv), pin.Convention.WORLD)
    Minv = _symmetric(pin.computeMinverse(model, data))
    Lam = np.linalg.inv(J @ Minv @ J.T)
    G = pin.computeGeneralizedGravity(model, data, q)
    V = pin.nonLinearEffects(model, data, q, qd) - G
    pin.forwardKinematics(model, data, q, qd, np.zeros(nv))
    pin.updateFramePlacements(model, data)
    a = pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED).vector
    return Lam, Lam @ (J @ Minv @ V - a), Lam @ J @ Minv @ G, J


def _assert_equals_pinocchio(cd, model, fid, q, qd) -> None:
    """Lambda, mu, p and J of ``cd`` equal Pinocchio's at (q, qd)."""
    Lam, mu, p, J = _pinocchio_cartesian(model, fid, q, qd)
    np.testing.assert_allclose(cd.J, J, rtol=0, atol=1e-12)
    np.testing.assert_allclose(cd.Lambda, Lam, rtol=1e-8, atol=1e-8 * np.abs(Lam).max())
    np.testing.assert_allclose(cd.mu, mu, rtol=1e-8, atol=1e-8 * np.abs(mu).max())
    np.testing.assert_allclose(cd.p, p, rtol=1e-8, atol=1e-8 * np.abs(p).max())


def test_cartesian_dynamics_of_the_urdf_ur5_equals_pinocchio(ur5_urdf, rng) -> None:
    robot, model = ur5_urdf
    fid = model.getFrameId("tool0")
    for _ in range(4):
        q, qd = rng.uniform(-2, 2, (2, N))
        cd = dyn.cartesian_dynamics(robot, q, qd)
        _assert_equals_pinocchio(cd, model, fid, q, qd)


def test_cartesian_dynamics_of_a_redundant_arm_equals_pinocchio(rng) -> None:
    """The 7-joint Panda: Lambda = (J M^-1 J^T)^-1 with a 6 x 7 Jacobian; its torques give
    the requested TCP acceleration exactly."""
    robot = SerialRobot.from_urdf(load("panda").urdf, tip_link="panda_link8").with_friction(
        0.0, 0.0)
    model, fid = to_pinocchio(robot)
    for _ in range(3):
        q, qd = rng.uniform(-1, 1, (2, 7))
        cd = dyn.cartesian_dynamics(robot, q, qd)
        _assert_equals_pinocchio(cd, model, fid, q, qd)
        x_dd = rng.normal(size=6)
        qdd = dyn.forward_dynamics(robot, q, qd, cd.torques(x_dd))
        np.testing.assert_allclose(cd.J @ qdd + cd.J_dot_qd, x_dd, rtol=0, atol=1e-10)


# ------------------------------------------------------------------ the term split vs Pinocchio
def test_term_split_and_tcp_wrench_of_the_urdf_ur5_equal_pinocchio(ur5_urdf, rng) -> None:
    """rnea = M qdd + C qd + G (crba, computeCoriolisMatrix, computeGeneralizedGravity), and
    the TCP wrench the tool exerts as rnea's fext on the last joint: -f moved to the joint
    frame (fext is per joint, in its local frame, about its origin)."""
    robot, model = ur5_urdf
    data = model.createData()
    fid = model.getFrameId("tool0")
    nj = model.njoints - 1
    for _ in range(4):
        q, qd, qdd = rng.uniform(-2, 2, (3, N))
        f = rng.normal(size=6) * [10, 10, 10, 1, 1, 1]
        M = _symmetric(pin.crba(model, data, q))
        C = pin.computeCoriolisMatrix(model, data, q, qd)
        G = pin.computeGeneralizedGravity(model, data, q)
        np.testing.assert_allclose(dyn.mass_matrix(robot, q), M, rtol=0, atol=1e-12)
        np.testing.assert_allclose(dyn.coriolis_matrix(robot, q, qd), C, rtol=0, atol=1e-12)
        np.testing.assert_allclose(dyn.velocity_torques(robot, q, qd), C @ qd, rtol=0,
                                   atol=1e-12)
        np.testing.assert_allclose(dyn.gravity_torques(robot, q), G, rtol=0, atol=1e-12)
        pin.framesForwardKinematics(model, data, q)
        p_tcp = data.oMf[fid].translation
        on_tool = pin.Force(-f[:3], -f[3:] + np.cross(p_tcp, -f[:3]))  # world, at the origin
        fext = [pin.Force.Zero() for _ in range(model.njoints)]
        fext[nj] = data.oMi[nj].actInv(on_tool)
        expected = pin.rnea(model, data, q, qd, qdd, fext)
        np.testing.assert_allclose(dyn.inverse_dynamics(robot, q, qd, qdd, f_tcp=f), expected,
                                   rtol=0, atol=1e-10)
        np.testing.assert_allclose(dyn.tcp_force_torques(robot, q, f),
                                   pin.computeFrameJacobian(model, data, q, fid,
                                                            pin.LOCAL_WORLD_ALIGNED).T @ f,
                                   rtol=0, atol=1e-12)
        np.testing.assert_allclose(dyn.forward_dynamics(robot, q, qd, expected, f_tcp=f), qdd,
                                   rtol=0, atol=1e-9)
