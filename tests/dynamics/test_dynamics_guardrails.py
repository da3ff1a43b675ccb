"""Guardrails of the public dynamics functions: empty batches, batches of one, clear errors,
and derived robots (payload, friction) that carry no stale data."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pinocchio as pin
import pytest

import robotik.dynamics as dyn
from robotik import models
from robotik.interop.pinocchio import to_pinocchio
from robotik.kinematics import Chain

ROBOT = models.irb1100()
N = ROBOT.n_joints
Q0 = np.deg2rad([10, 20, -30, 40, 50, 60])

# every batched public function of robotik.dynamics, called with states of batch shape B
# (q, qd, x of shape B + (n,), f of shape B + (6,)); the result's shape after the batch
CALLS: dict[str, tuple[Callable[..., object], tuple[int, ...]]] = {
    "inverse_dynamics": (lambda q, qd, x, f: dyn.inverse_dynamics(ROBOT, q, qd, x), (N,)),
    "inverse_dynamics f_tcp": (
        lambda q, qd, x, f: dyn.inverse_dynamics(ROBOT, q, qd, x, f_tcp=f), (N,)),
    "mass_matrix": (lambda q, qd, x, f: dyn.mass_matrix(ROBOT, q), (N, N)),
    "coriolis_matrix": (lambda q, qd, x, f: dyn.coriolis_matrix(ROBOT, q, qd), (N, N)),
    "mass_matrix_derivatives": (
        lambda q, qd, x, f: dyn.mass_matrix_derivatives(ROBOT, q), (N, N, N)),
    "velocity_torques": (lambda q, qd, x, f: dyn.velocity_torques(ROBOT, q, qd), (N,)),
    "gravity_torques": (lambda q, qd, x, f: dyn.gravity_torques(ROBOT, q), (N,)),
    "friction_torques": (lambda q, qd, x, f: dyn.friction_torques(ROBOT, qd), (N,)),
    "tcp_force_torques": (lambda q, qd, x, f: dyn.tcp_force_torques(ROBOT, q, f), (N,)),
    "forward_dynamics": (lambda q, qd, x, f: dyn.forward_dynamics(ROBOT, q, qd, x), (N,)),
    "forward_dynamics f_tcp": (
        lambda q, qd, x, f: dyn.forward_dynamics(ROBOT, q, qd, x, f_tcp=f), (N,)),
    "jacobian_derivative_times_velocity": (
        lambda q, qd, x, f: dyn.jacobian_derivative_times_velocity(ROBOT, q, qd), (6,)),
    "mechanical_energy": (lambda q, qd, x, f: dyn.mechanical_energy(ROBOT, q, qd), ()),
    "cartesian_dynamics Lambda": (
        lambda q, qd, x, f: dyn.cartesian_dynamics(ROBOT, q, qd).Lambda, (6, 6)),
    "cartesian_dynamics mu": (lambda q, qd, x, f: dyn.cartesian_dynamics(ROBOT, q, qd).mu, (6,)),
    "cholesky_solve": (
        lambda q, qd, x, f: dyn.cholesky_solve(dyn.mass_matrix(ROBOT, q), x), (N,)),
}


def _states(batch: tuple[int, ...], rng: np.random.Generator) -> tuple[np.ndarray, ...]:
    q = Q0 + rng.uniform(-0.3, 0.3, (*batch, N))
    return q, rng.uniform(-1, 1, (*batch, N)), rng.uniform(-1, 1, (*batch, N)), \
        rng.normal(size=(*batch, 6))


@pytest.mark.parametrize("name", list(CALLS))
def test_empty_batch_gives_empty_result_of_the_right_shape(name: str, rng) -> None:
    fn, item = CALLS[name]
    for batch in [(0,), (2, 0)]:
        out = np.asarray(fn(*_states(batch, rng)))
        assert out.shape == (*batch, *item)


@pytest.mark.parametrize("name", list(CALLS))
def test_batch_of_one_equals_the_single_call(name: str, rng) -> None:
    fn, item = CALLS[name]
    q, qd, x, f = _states((1,), rng)
    one = np.asarray(fn(q, qd, x, f))
    single = np.asarray(fn(q[0], qd[0], x[0], f[0]))
    assert one.shape == (1, *item) and single.shape == item
    # the same kernel on floats and on columns: equal up to rounding of the last bits
    np.testing.assert_allclose(one[0], single, rtol=1e-12, atol=1e-12)


def test_wrong_shapes_name_the_argument_the_expected_and_the_actual_value() -> None:
    q = np.zeros(N)
    with pytest.raises(ValueError, match=r"Expected f_tcp \(wrench \[force; moment\] in N and "
                                         r"N m\) with shape \(\.\.\., 6\), got shape \(3,\)"):
        dyn.inverse_dynamics(ROBOT, q, q, q, f_tcp=[0.0, 0.0, 1.0])
    with pytest.raises(ValueError, match=r"Expected f_tcp .* got shape \(6, 1\)"):
        dyn.tcp_force_torques(ROBOT, q, np.zeros((6, 1)))
    with pytest.raises(ValueError, match=r"Expected gravity with shape \(3,\): the vector "
                                         r"\(gx, gy, gz\) in world coordinates \(m/s\^2\), such "
                                         r"as \(0, 0, -9\.81\); got -9\.81 with shape \(\)"):
        dyn.gravity_torques(ROBOT, q, gravity=-9.81)
    with pytest.raises(ValueError, match=r"Expected gravity with finite entries, got NaN"):
        dyn.inverse_dynamics(ROBOT, q, q, q, gravity=[0.0, 0.0, np.nan])
    with pytest.raises(ValueError, match=r"Expected gravity with shape \(3,\).* got \[0, 0, "
                                         r"-9\.81, 0\] with shape \(4,\)"):
        dyn.forward_dynamics(ROBOT, q, q, q, gravity=[0, 0, -9.81, 0])
    with pytest.raises(ValueError, match=r"Expected qdd \(joint values\) with shape \(\.\.\., "
                                         r"6\), got shape \(5,\)"):
        dyn.inverse_dynamics(ROBOT, q, q, np.zeros(5))
    with pytest.raises(ValueError, match=r"Expected q \(joint values\) with shape \(\.\.\., 6\), "
                                         r"got shape \(\)"):
        dyn.mass_matrix(ROBOT, 0.0)


# ----------------------------------------------------------------- derived robots


def test_payload_friction_payload_equals_the_direct_construction(rng) -> None:
    robot = models.ur5()
    c = robot.chain
    A = rng.normal(size=(3, 3)) * 0.02
    I1, I2 = A @ A.T, np.diag([0.01, 0.02, 0.005])
    com1, com2 = np.array([0.0, 0.02, 0.05]), np.array([0.01, 0.0, 0.1])
    viscous, coulomb = np.full(N, 0.4), np.linspace(0.5, 1.0, N)
    derived = robot.with_payload(1.5, com1, I1).with_friction(viscous, coulomb).with_payload(
        0.7, com2, I2)
    # by hand: both payloads merged into the last link (parallel-axis theorem)
    T = c.flange @ c.tool
    R, t = T[:3, :3], T[:3, 3]
    parts = [(c.masses[-1], c.coms[-1], c.inertias[-1]), (1.5, R @ com1 + t, R @ I1 @ R.T),
             (0.7, R @ com2 + t, R @ I2 @ R.T)]
    m = sum(p[0] for p in parts)
    com = sum(p[0] * p[1] for p in parts) / m
    inertia = sum(p[2] + p[0] * ((p[1] - com) @ (p[1] - com) * np.eye(3)
                                 - np.outer(p[1] - com, p[1] - com)) for p in parts)
    masses, coms, inertias = c.masses.copy(), c.coms.copy(), c.inertias.copy()
    masses[-1], coms[-1], inertias[-1] = m, com, inertia
    direct = Chain(c.placements, c.axes, c.prismatic, c.offsets, c.flange, c.base, c.tool,
                   masses, coms, inertias, viscous, coulomb, c.lower, c.upper,
                   c.velocity_limits, c.effort_limits)
    for key in direct.__dataclass_fields__:
        np.testing.assert_allclose(getattr(derived.chain, key), getattr(direct, key),
                                   rtol=1e-13, atol=1e-15, err_msg=key)
    # and the derived chain's dynamics are the directly built chain's (nothing stale)
    q, qd, qdd = rng.uniform(-2, 2, (3, 5, N))
    np.testing.assert_allclose(derived.inverse_dynamics(q, qd, qdd),
                               dyn.inverse_dynamics(direct, q, qd, qdd), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(derived.forward_dynamics(q, qd, qdd),
                               dyn.forward_dynamics(direct, q, qd, qdd), rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(derived.friction_torques(qd),
                               viscous * qd + coulomb * np.sign(qd), rtol=0, atol=1e-15)


def test_derived_chains_share_the_geometry_and_recompute_the_inertials() -> None:
    robot = models.irb1100()
    frames = robot.chain.canonical
    loaded = robot.with_payload(3.0, [0, 0, 0.05])
    assert loaded.chain.canonical is frames  # the geometry did not change: shared
    assert loaded.chain.canonical_inertials.masses[-1] == pytest.approx(
        robot.chain.canonical_inertials.masses[-1] + 3.0, rel=1e-15)
    frictionless = loaded.with_friction(0.0, 0.0)
    assert loaded.chain.canonical_inertials.has_friction
    assert not frictionless.chain.canonical_inertials.has_friction
    assert frictionless.chain.canonical_inertials.masses == loaded.chain.canonical_inertials.masses


def test_derived_robot_dynamics_equal_pinocchio_on_the_same_modified_model(rng) -> None:
    """Two payloads and friction on the UR5, against Pinocchio's model with the same two
    bodies appended to the last joint (Pinocchio's rnea has no friction: it is added)."""
    robot = models.ur5().with_friction(0.0, 0.0)
    model, fid = to_pinocchio(robot)
    tcp = model.frames[fid].placement
    payloads = [(2.0, np.array([0.0, 0.03, 0.08]), np.diag([0.004, 0.003, 0.002])),
                (0.5, np.array([0.05, 0.0, 0.02]), np.diag([0.001, 0.001, 0.0005]))]
    derived = robot
    for mass, com, inertia in payloads:
        derived = derived.with_payload(mass, com, inertia)
        model.appendBodyToJoint(model.njoints - 1, pin.Inertia(mass, com, inertia), tcp)
    viscous, coulomb = np.linspace(0.1, 0.6, N), np.linspace(1.0, 0.2, N)
    derived = derived.with_friction(viscous, coulomb)
    data = model.createData()
    q, qd, qdd = (rng.uniform(-np.pi, np.pi, (20, N)), rng.uniform(-2, 2, (20, N)),
                  rng.uniform(-2, 2, (20, N)))
    tau = derived.inverse_dynamics(q, qd, qdd)
    friction = viscous * qd + coulomb * np.sign(qd)
    for k in range(20):
        expected = pin.rnea(model, data, q[k], qd[k], qdd[k])
        np.testing.assert_allclose(tau[k] - friction[k], expected, rtol=0, atol=1e-9)
        np.testing.assert_allclose(derived.forward_dynamics(q[k], qd[k], expected + friction[k]),
                                   pin.aba(model, data, q[k], qd[k], expected), rtol=0,
                                   atol=1e-9)


# ----------------------------------------------------------------- traced single call
def test_single_forward_dynamics_is_the_traced_formulas(rng) -> None:
    """One state runs the forward-dynamics formulas traced into straight-line code for the
    chain. Same arithmetic as running the formulas on floats, except that the chain's
    constants are folded (zeros and ones drop out, a 6e-17 from cos(pi/2) is a zero): equal
    to rounding, for robots with and without friction and for any gravity."""
    import example_robot_data as erd

    from robotik._columns import FLOAT
    from robotik.dynamics._batch import base_gravity
    from robotik.dynamics._forward import _accelerations
    from robotik.robots import SerialRobot

    ur5 = SerialRobot.from_urdf(erd.load("ur5").urdf, tip_link="tool0")
    for robot in (ROBOT, ur5, models.ur5().with_friction(np.full(6, 0.3), np.full(6, 0.8))):
        n = robot.n_joints
        for gravity in ((0.0, 0.0, -9.81), (1.0, -2.0, -9.0), (0.0, 0.0, 0.0)):
            g = base_gravity(robot.chain, gravity)
            for q, qd, tau in rng.uniform(-2, 2, (4, 3, n)):
                one = robot.forward_dynamics(q, qd, tau, gravity=gravity)
                direct = _accelerations(FLOAT, robot.chain, q.tolist(), qd.tolist(),
                                        tau.tolist(), g, None)
                np.testing.assert_allclose(one, direct, rtol=1e-13, atol=1e-11)


def test_batched_forward_dynamics_is_the_traced_formulas_on_columns(rng) -> None:
    """A batch runs the same traced kernel on the columns of each chunk: it equals the
    formulas run on columns to rounding, across chunk boundaries, with friction and
    broadcast torques."""
    from robotik._columns import run_batch
    from robotik.dynamics._batch import base_gravity
    from robotik.dynamics._forward import _accelerations

    robot = models.ur5().with_friction(np.full(6, 0.3), np.full(6, 0.8))
    g = base_gravity(robot.chain, (0.0, 0.0, -9.81))
    q, qd = rng.uniform(-2, 2, (2, 20000, 6))
    tau = rng.uniform(-5, 5, 6)
    batch = robot.forward_dynamics(q, qd, tau)
    direct = run_batch(lambda ops, a, b, c: _accelerations(ops, robot.chain, a, b, c, g, None),
                       [q, qd, tau], (20000,), 6)
    np.testing.assert_allclose(batch, direct, rtol=1e-12, atol=1e-10)
    np.testing.assert_allclose(batch[12345], robot.forward_dynamics(q[12345], qd[12345], tau),
                               rtol=1e-13, atol=1e-11)


def test_single_forward_dynamics_of_a_derived_robot_uses_its_own_inertials(rng) -> None:
    """Derived robots share the geometry's kernels; the traced forward dynamics folds the
    inertials and friction in, so each derived robot must get its own (no stale kernel)."""
    robot = models.irb1100()
    q, qd, tau = Q0, rng.uniform(-1, 1, N), rng.uniform(-5, 5, N)
    plain = robot.forward_dynamics(q, qd, tau)
    for derived in (robot.with_payload(3.0, [0, 0, 0.05]),
                    robot.with_friction(np.full(N, 2.0), np.full(N, 1.0)),
                    robot.with_payload(3.0, [0, 0, 0.05]).with_payload(1.0)):
        assert derived.chain.kernels is robot.chain.kernels  # shared geometry code
        one = derived.forward_dynamics(q, qd, tau)
        np.testing.assert_allclose(one, derived.forward_dynamics(q[None], qd[None],
                                                                 tau[None])[0],
                                   rtol=1e-12, atol=1e-12)
        assert np.abs(one - plain).max() > 1e-3
    np.testing.assert_array_equal(robot.forward_dynamics(q, qd, tau), plain)


def test_simulation_terms_are_the_traced_formulas(rng) -> None:
    """The integrator's M and h (friction in a given slip direction) come from the formulas
    traced per chain; they equal the formulas run on floats (to rounding) and follow a derived
    robot's inertials and friction."""
    from robotik._columns import FLOAT
    from robotik.dynamics._simulate import _Dynamics, _terms

    robot = models.irb1100()
    for r in (robot, robot.with_payload(2.0, [0, 0, 0.1]),
              robot.with_friction(np.full(N, 1.5), np.full(N, 0.7))):
        dyn_ = _Dynamics(r.chain, (0.0, 0.0, -9.81))
        for q, qd, d in rng.uniform(-2, 2, (3, 3, N)):
            d = np.sign(d)
            rows, h = dyn_.terms(q.tolist(), qd.tolist(), d.tolist())
            direct = _terms(FLOAT, r.chain, q.tolist(), qd.tolist(), d.tolist(), dyn_.g)
            k = N * (N + 1) // 2
            np.testing.assert_allclose([x for row in rows for x in row], direct[:k],
                                       rtol=1e-13, atol=1e-12)
            np.testing.assert_allclose(h, direct[k:], rtol=1e-13, atol=1e-11)
            np.testing.assert_allclose(h, dyn.inverse_dynamics(r, q, qd, np.zeros(N))
                                       - r.chain.viscous * qd - r.chain.coulomb * np.sign(qd)
                                       + r.chain.viscous * qd + r.chain.coulomb * d,
                                       rtol=1e-10, atol=1e-10)
