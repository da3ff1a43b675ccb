"""Third review of the dynamics edges: the memory of the mechanical energy of a long run
(simulate's last step), and cross-checks the other suites leave out (a P-R-P-R-R-R chain with
unaligned axes, massless links, base, tool and tilted gravity against Pinocchio; the
work-energy balance under time-varying torques; a joint held by stiction while the next one
swings, against the constrained dynamics integrated by scipy)."""

from __future__ import annotations

import tracemalloc

import numpy as np
import pinocchio as pin
from scipy.integrate import simpson, solve_ivp

import robotik.dynamics as dyn
from robotik import models
from robotik.dynamics import _simulate
from robotik.interop.pinocchio import to_pinocchio
from robotik.kinematics import Chain
from robotik.robots import SerialRobot


def _symmetric(M: np.ndarray) -> np.ndarray:
    """Pinocchio fills the upper triangle of crba only."""
    return np.triu(M) + np.triu(M, 1).T


# ------------------------------------------------------------------ energy of a long run
def test_mechanical_energy_of_many_samples_stays_within_tens_of_mb(rng) -> None:
    # before: about 5 kB per 6-joint state at once (535 MB for the 10^5 samples of 100 s
    # at 1 ms, measured 214 MB here), so simulate failed after a long run, computing energy
    robot = models.ur5()
    q, qd = rng.uniform(-2, 2, (2, 40_000, 6))
    tracemalloc.start()
    try:
        energy = dyn.mechanical_energy(robot, q, qd)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 64 * 2**20  # 27 MB measured
    model, _ = to_pinocchio(robot)
    data = model.createData()
    for k in (0, 12_345, 39_999):  # the values are Pinocchio's, in every chunk
        pin.computeAllTerms(model, data, q[k], qd[k])
        expected = (pin.computeKineticEnergy(model, data, q[k], qd[k])
                    + pin.computePotentialEnergy(model, data, q[k]))
        assert abs(energy[k] - expected) < 1e-12 * abs(expected) + 1e-12


def test_mechanical_energy_chunks_give_the_whole_batch_to_the_bit(rng, monkeypatch) -> None:
    robot = models.irb1100()
    q = rng.uniform(-2, 2, (5, 7, 6))
    qd = rng.uniform(-2, 2, (7, 6))  # broadcast against q
    whole = dyn.mechanical_energy(robot, q, qd, gravity=[1.0, -2.0, -9.0])
    monkeypatch.setattr(_simulate, "CHUNK_BYTES", 8 * (32 * 8 + 4 * 36) * 3)  # 3 states
    chunked = dyn.mechanical_energy(robot, q, qd, gravity=[1.0, -2.0, -9.0])
    assert chunked.shape == (5, 7)
    np.testing.assert_array_equal(chunked, whole)
    for i, j in ((0, 0), (4, 6), (2, 3)):
        assert dyn.mechanical_energy(robot, q[i, j], qd[j], gravity=[1.0, -2.0, -9.0]) == (
            whole[i, j])


# ------------------------------------------------------------------ cross-checks
def _mixed_chain(rng: np.random.Generator) -> SerialRobot:
    """P-R-P-R-R-R with random unaligned axes and placements, offsets, massless links 2 and
    4 (no inertia either), a rotated base, a flange and a tool."""
    n = 6
    placements = np.tile(np.eye(4), (n, 1, 1))
    for T in placements:
        T[:3, :3], T[:3, 3] = pin.exp3(rng.normal(size=3)), rng.normal(size=3) * 0.3
    axes = rng.normal(size=(n, 3))
    axes /= np.linalg.norm(axes, axis=1)[:, None]
    A = rng.normal(size=(n, 3, 3)) * 0.1
    inertias = A @ np.swapaxes(A, -1, -2)
    inertias[[1, 3]] = 0.0
    base, tool, flange = np.eye(4), np.eye(4), np.eye(4)
    base[:3, :3], base[:3, 3] = pin.exp3(rng.normal(size=3)), [0.1, 0.2, 0.3]
    tool[:3, :3], tool[:3, 3] = pin.exp3(rng.normal(size=3)), [0.1, 0.0, 0.2]
    flange[:3, 3] = [0.0, 0.05, 0.1]
    return SerialRobot(Chain(
        placements=placements, axes=axes, prismatic=[True, False, True, False, False, False],
        offsets=rng.normal(size=n), masses=[1.0, 0.0, 2.0, 0.0, 1.5, 0.5],
        coms=rng.normal(size=(n, 3)) * 0.1, inertias=inertias, base=base, tool=tool,
        flange=flange))


def test_a_mixed_prismatic_chain_with_massless_links_equals_pinocchio(rng) -> None:
    robot = _mixed_chain(rng)
    model, fid = to_pinocchio(robot)
    data = model.createData()
    g = np.array([3.0, 1.0, -9.0])
    model.gravity = pin.Motion(g, np.zeros(3))
    for _ in range(4):
        q, qd, qdd = rng.uniform(-1, 1, (3, 6))
        f = rng.normal(size=6)
        np.testing.assert_allclose(dyn.mass_matrix(robot, q), _symmetric(pin.crba(model, data, q)),
                                   rtol=0, atol=1e-13)
        np.testing.assert_allclose(dyn.coriolis_matrix(robot, q, qd),
                                   pin.computeCoriolisMatrix(model, data, q, qd), rtol=0,
                                   atol=1e-13)
        J = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)
        tau = pin.rnea(model, data, q, qd, qdd) + J.T @ f  # f: what the tool exerts
        np.testing.assert_allclose(dyn.inverse_dynamics(robot, q, qd, qdd, f_tcp=f, gravity=g),
                                   tau, rtol=0, atol=1e-12)
        np.testing.assert_allclose(dyn.forward_dynamics(robot, q, qd, tau, f_tcp=f, gravity=g),
                                   qdd, rtol=0, atol=1e-11)
        pin.computeAllTerms(model, data, q, qd)
        expected = (pin.computeKineticEnergy(model, data, q, qd)
                    + pin.computePotentialEnergy(model, data, q))
        assert abs(dyn.mechanical_energy(robot, q, qd, gravity=g) - expected) < 1e-12
        pin.forwardKinematics(model, data, q, qd, np.zeros(6))
        pin.updateFramePlacements(model, data)
        cd = dyn.cartesian_dynamics(robot, q, qd, gravity=g)
        np.testing.assert_allclose(cd.J_dot_qd, pin.getFrameClassicalAcceleration(
            model, data, fid, pin.LOCAL_WORLD_ALIGNED).vector, rtol=0, atol=1e-13)
        x_dd = rng.normal(size=6)
        a = dyn.forward_dynamics(robot, q, qd, cd.torques(x_dd), gravity=g)
        np.testing.assert_allclose(cd.J @ a + cd.J_dot_qd, x_dd, rtol=0, atol=1e-8)  # cond(J)


def test_simulated_energy_change_equals_the_work_of_time_varying_torques() -> None:
    base = np.eye(4)
    base[:3, :3], base[:3, 3] = pin.exp3(np.array([0.4, -0.7, 0.2])), [0.3, -0.2, 0.8]
    for robot in (models.scara(), models.ur5()):  # the SCARA's joint 3 is prismatic
        robot = robot.with_base(base).with_friction(0.0, 0.0)
        n = robot.n_joints
        rates = np.arange(1.0, n + 1)
        res = dyn.simulate(robot, np.full(n, 0.1), np.zeros(n),
                           lambda t, q, qd, w=rates: 2.0 * np.sin(w * t), (0.0, 0.5),
                           dt=5e-4, gravity=[1.0, 2.0, -9.0])
        work = simpson(np.einsum("ki,ki->k", res.tau, res.qd), x=res.t)
        change = res.energy[-1] - res.energy[0]
        assert abs(change - work) < 1e-9 * max(1.0, abs(work))  # 1.5e-10 J measured


def test_a_joint_held_by_stiction_leaves_the_next_one_a_pendulum_on_a_fixed_base() -> None:
    vertical = np.eye(4)
    vertical[:3, :3] = [[1, 0, 0], [0, 0, -1], [0, 1, 0]]  # the arm's plane is vertical
    arm = models.planar([1.0, 0.7]).with_base(vertical)
    res = dyn.simulate(arm.with_friction(0.0, [200.0, 0.0]), [0.3, 0.5], [0.0, 0.0], 0.0,
                       (0.0, 2.0), dt=1e-3)
    assert res.stuck[:, 0].all() and np.all(res.q[:, 0] == 0.3)  # exactly at rest
    free = arm.with_friction(0.0, 0.0)

    def locked(t: float, y: np.ndarray) -> list[float]:
        q, qd = np.array([0.3, y[0]]), np.array([0.0, y[1]])
        h = dyn.inverse_dynamics(free, q, qd, np.zeros(2))
        return [y[1], -h[1] / dyn.mass_matrix(free, q)[1, 1]]

    ref = solve_ivp(locked, (0.0, 2.0), [0.5, 0.0], rtol=1e-12, atol=1e-12,
                    t_eval=res.t[::100])
    np.testing.assert_allclose(res.q[::100, 1], ref.y[0], rtol=0, atol=1e-9)  # 4e-11
    np.testing.assert_allclose(res.qd[::100, 1], ref.y[1], rtol=0, atol=1e-9)  # 1e-10
    need = dyn.inverse_dynamics(free, res.q, res.qd, res.qdd)[:, 0]  # what friction holds
    assert 30.0 < np.abs(need).max() < 200.0  # 39 N m: held, and not trivially
