"""Numeric IK (solve_ik): convergence, honest success, limits, batches, solve rates.

The UR5 and the Panda come from example-robot-data through ``SerialRobot.from_urdf``; the
UR5's solutions are cross-checked with Pinocchio's forward kinematics of the same URDF.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pinocchio as pin
import pytest
from example_robot_data import load

from robotik.kinematics import IKResult, _numeric_ik, solve_ik
from robotik.models import irb1100, planar
from robotik.robots import SerialRobot


@pytest.fixture(scope="module")
def ur5() -> SerialRobot:
    return SerialRobot.from_urdf(load("ur5").urdf, tip_link="tool0")


@pytest.fixture(scope="module")
def panda() -> SerialRobot:
    return SerialRobot.from_urdf(load("panda").urdf, base_link="panda_link0",
                                 tip_link="panda_link8")


def _errors(robot: SerialRobot, q: np.ndarray, T: np.ndarray) -> tuple[float, float]:
    F = robot.forward_kinematics(q)
    dp = np.linalg.norm(F[..., :3, 3] - T[..., :3, 3], axis=-1)
    R = np.swapaxes(F[..., :3, :3], -1, -2) @ T[..., :3, :3]
    w = np.stack([R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0],
                  R[..., 1, 0] - R[..., 0, 1]], -1)
    dr = np.arcsin(np.clip(np.linalg.norm(w, axis=-1) / 2, 0, 1))  # accurate when small
    return float(np.max(dp)), float(np.max(dr))


def test_converges_from_a_nearby_start() -> None:
    robot = irb1100()
    q = np.deg2rad([20, 10, -30, 40, 50, 60])
    T = robot.forward_kinematics(q)
    for method in ("lm", "dls"):
        res = solve_ik(robot, T, q + 0.1, method=method)
        assert isinstance(res, IKResult)
        assert res.success is True and res.residual < 1e-10 and res.iterations >= 1
        assert "converged" in res.message and res.attempts == 1
        dp, dr = _errors(robot, res.q, T)
        assert dp < 1e-10 and dr < 1e-10
        np.testing.assert_allclose(res.q, q, atol=1e-8)  # the same branch as the start


@pytest.mark.parametrize("name", ["ur5", "panda"])
def test_solve_rate_from_random_starts(name: str, request: pytest.FixtureRequest) -> None:
    # >= 99 % of 1000 random reachable poses with restarts=5 (counted, not timed)
    robot = request.getfixturevalue(name)
    rng = np.random.default_rng(4)
    n = 1000
    q_true = rng.uniform(robot.lower, robot.upper, (n, robot.n_joints))
    T = robot.forward_kinematics(q_true)
    q0 = rng.uniform(robot.lower, robot.upper, (n, robot.n_joints))
    res = solve_ik(robot, T, q0, restarts=5, rng=rng)
    rate = np.count_nonzero(res.success) / n
    ok = res.success
    assert np.all(robot.within_limits(res.q))  # also where not successful
    dp, dr = _errors(robot, res.q[ok], T[ok])
    assert dp < 1e-9 and dr < 1e-9
    # measured (seed 4): UR5 100 %, Panda 99.9 % (the Panda's tight limits, q4 in
    # [-176, -4] deg and q6 in [-1, 215] deg, leave local minima at the limits; the
    # multi-start restarts get out of them)
    assert rate >= 0.99, f"{name}: solve rate {rate:.3f}"


def test_ur5_solutions_match_pinocchio(ur5: SerialRobot, rng: np.random.Generator) -> None:
    data_robot = load("ur5")
    model = data_robot.model
    data = model.createData()
    frame = model.getFrameId("tool0")
    q_true = rng.uniform(-np.pi, np.pi, (20, 6))
    T = ur5.forward_kinematics(q_true)
    res = solve_ik(ur5, T, np.zeros(6), restarts=5, rng=rng)
    assert np.count_nonzero(res.success) >= 18
    for q, target in zip(res.q[res.success], T[res.success], strict=True):
        pin.framesForwardKinematics(model, data, q)
        M = data.oMf[frame].homogeneous
        np.testing.assert_allclose(M, target, atol=1e-9)


def test_unreachable_target_never_succeeds(ur5: SerialRobot, rng: np.random.Generator) -> None:
    T = np.tile(np.eye(4), (5, 1, 1))
    T[:, :3, 3] = [[2.0, 0, 0], [0, 3.0, 0], [0, 0, 1.5], [1.2, 1.2, 0], [0, 0, -1.5]]
    res = solve_ik(ur5, T, np.zeros(6), restarts=2, rng=rng, max_iterations=50)
    assert not np.any(res.success)
    assert np.all(res.residual > 0.1)
    assert np.all(res.attempts == 3)
    assert np.all(res.iterations <= 3 * 50 + 2 * 5)  # 5 probe iterations per restart
    single = solve_ik(ur5, T[0], np.zeros(6))
    assert single.success is False and "did not converge" in single.message
    assert not bool(single)


def test_joint_limits_are_respected() -> None:
    robot = irb1100()
    # the target needs q2 = 100 deg, but the range is cut to [-20, 20] deg
    tight = robot.replace(lower=np.where(np.arange(6) == 1, np.deg2rad(-20), robot.lower),
                          upper=np.where(np.arange(6) == 1, np.deg2rad(20), robot.upper))
    T = robot.forward_kinematics(np.deg2rad([0, 100, -100, 0, 30, 0]))
    res = solve_ik(tight, T, np.zeros(6), restarts=3, rng=np.random.default_rng(0))
    assert np.all(tight.within_limits(res.q))
    # the analytic IK says whether a solution within these limits exists at all
    exists = tight.inverse_kinematics(T).valid.any()
    assert res.success == bool(exists)


def test_redundant_panda_and_position_only(panda: SerialRobot,
                                           rng: np.random.Generator) -> None:
    q = rng.uniform(panda.lower, panda.upper, (50, 7)) * 0.8
    T = panda.forward_kinematics(q)
    res = solve_ik(panda, T, np.clip(q + 0.2, panda.lower, panda.upper))
    assert np.mean(res.success) > 0.9
    pos = solve_ik(panda, T, np.zeros(7) + (panda.lower + panda.upper) / 2,
                   position_only=True, restarts=2, rng=rng)
    ok = pos.success
    assert np.mean(ok) > 0.95
    F = panda.forward_kinematics(pos.q[ok])
    np.testing.assert_allclose(F[:, :3, 3], T[ok, :3, 3], atol=1e-9)


def test_planar_arm_position_only(rng: np.random.Generator) -> None:
    robot = planar([0.5, 0.4, 0.3])
    q = rng.uniform(-np.pi, np.pi, (100, 3))
    T = robot.forward_kinematics(q)
    res = solve_ik(robot, T, np.zeros(3), position_only=True, restarts=3, rng=rng)
    assert np.all(res.success)
    F = robot.forward_kinematics(res.q)
    np.testing.assert_allclose(F[:, :3, 3], T[:, :3, 3], atol=1e-9)
    # a point beyond the 1.2 m reach is never a success
    far = np.eye(4)
    far[0, 3] = 1.5
    assert solve_ik(robot, far, np.zeros(3), position_only=True).success is False


@pytest.mark.parametrize("shape", [(), (1,), (3, 1, 2)])
def test_batch_equals_loop(shape: tuple[int, ...], rng: np.random.Generator) -> None:
    robot = irb1100()
    q = rng.uniform(-1.0, 1.0, (*shape, 6))
    T = robot.forward_kinematics(q)
    q0 = q + rng.uniform(-0.2, 0.2, q.shape)
    res = solve_ik(robot, T, q0)
    assert np.shape(res.q) == (*shape, 6) and np.shape(res.success) == shape
    for idx in np.ndindex(shape):
        single = solve_ik(robot, T[idx], q0[idx])
        np.testing.assert_allclose(res.q[idx], single.q, atol=1e-9)
        assert bool(np.asarray(res.success)[idx]) == single.success


def test_large_batch_hands_its_last_targets_to_the_float_path(ur5: SerialRobot,
                                                              rng: np.random.Generator
                                                              ) -> None:
    # more targets than the batch iterates on as columns: the first iterations run on
    # numpy columns, the last targets (constant Jacobian entries among them) continue on
    # floats from the columns' state; each must end where a target alone ends
    q_true = rng.uniform(-np.pi, np.pi, (60, 6))
    T = ur5.forward_kinematics(q_true)
    q0 = q_true + rng.uniform(-0.3, 0.3, q_true.shape)
    batch = solve_ik(ur5, T, q0, tol=1e-10)
    assert batch.success.all() and batch.iterations.max() > batch.iterations.min()
    for i in range(60):
        one = solve_ik(ur5, T[i], q0[i], tol=1e-10)
        assert one.success
        assert one.iterations == batch.iterations[i]
        np.testing.assert_allclose(ur5.forward_kinematics(batch.q[i]), T[i], atol=1e-9)
        np.testing.assert_allclose(batch.q[i], one.q, atol=1e-8)


def test_invalid_arguments() -> None:
    robot = irb1100()
    T = np.eye(4)
    with pytest.raises(ValueError, match="method"):
        solve_ik(robot, T, np.zeros(6), method="newton")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="tol"):
        solve_ik(robot, T, np.zeros(6), tol=0.0)
    with pytest.raises(ValueError, match="max_iterations"):
        solve_ik(robot, T, np.zeros(6), max_iterations=0)
    with pytest.raises(ValueError, match="restarts"):
        solve_ik(robot, T, np.zeros(6), restarts=-1)
    with pytest.raises(ValueError, match=r"Expected q0 \(joint values\) with shape"):
        solve_ik(robot, T, np.zeros(5))
    with pytest.raises(ValueError, match="rotation matrix"):
        solve_ik(robot, np.diag([1.0, 1.0, -1.0, 1.0]), np.zeros(6))
    with pytest.raises(ValueError, match="SerialRobot or Chain"):
        solve_ik("robot", T, np.zeros(6))


def test_invalid_counts_and_batches_name_the_argument() -> None:
    robot = irb1100()
    T = np.eye(4)
    for bad in (2.5, "10", True, np.nan):
        with pytest.raises(ValueError, match="max_iterations to be an integer >= 1"):
            solve_ik(robot, T, np.zeros(6), max_iterations=bad)
        with pytest.raises(ValueError, match="restarts to be an integer >= 0"):
            solve_ik(robot, T, np.zeros(6), restarts=bad)
    with pytest.raises(ValueError, match=r"T_target \(\.\.\., 4, 4\) and q0 .* broadcastable"):
        solve_ik(robot, np.tile(T, (3, 1, 1)), np.zeros((2, 6)))


@pytest.mark.parametrize("few", [None, 0])
def test_single_target_path_equals_the_batch_path(few: int | None, rng: np.random.Generator,
                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    # one target runs on Python floats, a batch on arrays: the same iterations. Starts with
    # the orientation error near pi (the robust rotation vector), joints held at a limit,
    # and an unlimited chain and a full-turn joint (wrapped, not clipped). A batch this
    # small is handed to the float path at once; with few=0 it iterates on columns to the
    # end (the stacked solve of the steps, held joints and position_only included)
    if few is not None:
        monkeypatch.setattr(_numeric_ik, "_FEW", few)
    robot = irb1100()
    q_true = np.deg2rad([[20, 10, -30, 40, 50, 60], [0, 30, -60, 0, 10, 170],
                         [-100, 20, -10, 200, 60, -350]])
    T = robot.forward_kinematics(q_true)
    starts = np.stack([q_true[0] + np.deg2rad([0, 0, 0, 0, 0, 178]),
                       np.deg2rad([0, 113, 55, 0, 0, 0]),  # q2, q3 at their upper limits
                       q_true[2] + rng.uniform(-0.5, 0.5, 6)])
    # (dls from the limits wraps q6 and takes a long, rounding-sensitive way: lm only there)
    for target in (robot, robot.chain):
        for method, cases in (("lm", (0, 1, 2)), ("dls", (0, 2))):
            batch = solve_ik(target, T, starts, method=method)
            for i in cases:
                one = solve_ik(target, T[i], starts[i], method=method)
                assert one.iterations == batch.iterations[i]
                assert one.success == batch.success[i]
                np.testing.assert_allclose(one.q, batch.q[i], atol=1e-9)
                np.testing.assert_allclose(one.residual, batch.residual[i], rtol=1e-6,
                                           atol=1e-12)
    planar_arm = planar([0.5, 0.4, 0.3])
    Tp = planar_arm.forward_kinematics(np.array([[0.3, 0.6, -0.2], [2.0, -1.0, 0.5]]))
    batch = solve_ik(planar_arm, Tp, np.zeros(3), position_only=True)
    for i in range(2):
        one = solve_ik(planar_arm, Tp[i], np.zeros(3), position_only=True)
        assert one.iterations == batch.iterations[i]
        np.testing.assert_allclose(one.q, batch.q[i], atol=1e-9)


def test_nearly_singular_solution_converges_quadratically(ur5: SerialRobot) -> None:
    # target 34 of the benchmark's UR5 workload: its solution has q5 = -1.7e-4 (the wrist
    # almost stretched, smallest singular value of J about 1e-5). A damping that only adapts
    # to the gain ratio stalled at |e| ~ 7e-7 and crept to 1e-10 in 55 iterations; damping
    # with mu |e| lets the steps become Gauss-Newton steps: 10 iterations
    rng = np.random.default_rng(0)
    q_true = rng.uniform(-np.pi, np.pi, (50, 6))
    q_start = q_true + rng.uniform(-0.3, 0.3, (50, 6))
    T = ur5.forward_kinematics(q_true[34])
    res = solve_ik(ur5, T, q_start[34], tol=1e-10)
    assert res.success and res.iterations <= 15
    assert abs(res.q[4]) < 1e-3  # the nearly singular solution itself
    assert max(_errors(ur5, res.q, T)) < 1e-10
    batch = solve_ik(ur5, ur5.forward_kinematics(q_true), q_start, tol=1e-10)
    assert batch.success.all() and batch.iterations.max() <= 15


def test_result_fields_of_the_fast_constructor_equal_the_dataclass() -> None:
    fields = dict(q=np.array([0.1, 0.2]), success=True, iterations=4, residual=1e-12,
                  message="converged", attempts=1, within_limits=True)
    fast, slow = IKResult._of(**fields), IKResult(**fields)
    assert repr(fast) == repr(slow)
    for name in fields:
        assert getattr(fast, name) is getattr(slow, name)
    with pytest.raises(AttributeError):
        fast.q = np.zeros(2)  # type: ignore[misc]


@pytest.mark.parametrize("position_only", [False, True])
def test_stacked_step_equals_the_generated_kernel(position_only: bool,
                                                  rng: np.random.Generator) -> None:
    # a batch solves the damped normal equations of its steps as one (k, n, n) stack, one
    # target the generated LDL^T on floats: the same step and predicted decrease. Constant
    # (float) Jacobian entries, as the kernels return for a fixed axis, are broadcast
    from robotik._columns import ARRAY, FLOAT
    from robotik.kinematics._chain import as_chain

    chain = as_chain(irb1100())
    s = _numeric_ik._Settings(chain, "lm", position_only, 100, 1e-10, 0.0)
    k, m, n = 7, (3 if position_only else 6), 6
    J = [rng.normal(size=k) for _ in range(m * n)]
    J[5], J[n + 4] = 0.0, 1.0
    M = [] if position_only else [np.eye(3).ravel()[i] + 0.1 * rng.normal(size=k)
                                  for i in range(9)]
    e = [rng.normal(size=k) for _ in range(m)]
    table = _numeric_ik._table
    state = _numeric_ik._Targets(q=rng.uniform(-1.0, 1.0, (n, k)), target=[],
                                 e=table(e, k), cost=rng.uniform(0.1, 2.0, k), J=table(J, k),
                                 M=table(M, k), lam=rng.uniform(1e-3, 1.0, k),
                                 nu=np.full(k, 2.0))
    stacked = _numeric_ik._step(ARRAY, s, state)
    assert len(stacked) == n + 1
    def at(t: int) -> Callable[[object], float]:
        return lambda c: float(c[t]) if isinstance(c, np.ndarray) else float(c)  # type: ignore[arg-type]

    for t in range(k):
        entry = at(t)
        one = _numeric_ik._Targets(q=[entry(c) for c in state.q], target=[],
                                   e=[entry(c) for c in e], cost=entry(state.cost),
                                   J=[entry(c) for c in J], M=[entry(c) for c in M],
                                   lam=entry(state.lam), nu=2.0)
        floats = _numeric_ik._step(FLOAT, s, one)
        np.testing.assert_allclose([c[t] for c in stacked], floats, rtol=1e-10, atol=1e-12)
        # and both solve (J'^T J' + lam |e| I) dq = J'^T e, J' with the corrected rows
        Jt = np.array([entry(c) for c in J]).reshape(m, n)
        if not position_only:
            Jt[3:] = np.array([entry(c) for c in M]).reshape(3, 3) @ Jt[3:]
        lam = max(entry(state.lam) * np.sqrt(entry(state.cost)), 1e-12)
        g = Jt.T @ np.array([entry(c) for c in e])
        dq = np.linalg.solve(Jt.T @ Jt + lam * np.eye(n), g)
        np.testing.assert_allclose(floats[:n], dq, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(floats[n], dq @ (g + lam * dq), rtol=1e-9)
