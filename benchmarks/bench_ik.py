"""Inverse kinematics: OPW closed form (batch and one pose) and numeric IK next to Pinocchio.

- ``opw_inverse`` on 10^5 poses, all 8 solutions each: target <= 3 us per pose (no library
  with an analytic OPW solver is installed, so this case has an absolute target only).
- One pose through ``robot.inverse_kinematics`` (limits, turns, confdata, flags, the
  forward-kinematics check of every branch): target <= 100 us.
- Numeric IK, the workload of the performance issue: the UR5 of example-robot-data
  (``SerialRobot.from_urdf``, tip ``tool0``), 50 random poses, each start within 0.3 rad per
  joint of a solution, tolerance 1e-10. ``solve_ik`` one target at a time (target >= 1x) and
  all 50 in one call (target >= 2x), next to the damped least-squares loop of Pinocchio's
  documentation (FK + ``log6`` + ``Jlog6`` + frame Jacobian per step) on the same targets
  and starts, one target after another. Both rows also time 5, 50 and 500 targets and fit
  the exponent of the cost.
"""

from __future__ import annotations

import numpy as np

from benchmarks._harness import Case


def _pinocchio_dls(model, data, frame, target, q0, eps=1e-10, iterations=100, damp=1e-12):
    import pinocchio as pin

    q = q0.copy()
    for _ in range(iterations):
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacement(model, data, frame)
        iMd = data.oMf[frame].actInv(target)
        err = pin.log(iMd).vector
        if np.linalg.norm(err) < eps:
            return q, True
        J = pin.computeFrameJacobian(model, data, q, frame)
        J = -pin.Jlog6(iMd.inverse()) @ J
        v = -J.T @ np.linalg.solve(J @ J.T + damp * np.eye(6), err)
        q = pin.integrate(model, q, v)
    return q, False


def ur5_workload(count: int, seed: int = 0):
    """The issue's workload: the UR5 robot, ``count`` target poses and their starts."""
    from example_robot_data import load

    from robotik.robots import SerialRobot

    loaded = load("ur5")
    robot = SerialRobot.from_urdf(loaded.urdf, tip_link="tool0")
    rng = np.random.default_rng(seed)
    q_true = rng.uniform(-np.pi, np.pi, (count, 6))
    q_start = q_true + rng.uniform(-0.3, 0.3, (count, 6))
    return loaded, robot, robot.forward_kinematics(q_true), q_start


def make_cases(quick: bool) -> list[Case]:
    import pinocchio as pin

    from robotik.kinematics import opw_inverse, solve_ik
    from robotik.models import irb1100

    rng = np.random.default_rng(0)
    robot = irb1100()
    n = 10_000 if quick else 100_000
    T_batch = robot.forward_kinematics(rng.uniform(robot.lower, robot.upper, (n, 6)))
    T_one = robot.forward_kinematics(np.deg2rad([20, 10, -30, 40, 50, 60]))
    params = robot.opw_parameters

    workloads = {m: ur5_workload(m) for m in (5, 50, 500)}
    loaded, ur5, targets, q_start = workloads[50]
    model, data = loaded.model, loaded.model.createData()
    frame = model.getFrameId("tool0")

    def se3(T: np.ndarray) -> pin.SE3:
        return pin.SE3(T[:3, :3], T[:3, 3])

    def robotik_loop(targets: np.ndarray, q_start: np.ndarray) -> None:
        for T, q0 in zip(targets, q_start, strict=True):
            solve_ik(ur5, T, q0, tol=1e-10)

    def robotik_batch(targets: np.ndarray, q_start: np.ndarray) -> None:
        solve_ik(ur5, targets, q_start, tol=1e-10)

    def pinocchio_loop(targets_se3: list[pin.SE3], q_start: np.ndarray) -> None:
        for T, q0 in zip(targets_se3, q_start, strict=True):
            _pinocchio_dls(model, data, frame, T, q0)

    targets_se3 = [se3(T) for T in targets]
    by_size = {m: (w[2], w[3]) for m, w in workloads.items()}

    def scaled_loop(m: int):
        T, q0 = by_size[m]
        return lambda: robotik_loop(T, q0)

    def scaled_batch(m: int):
        T, q0 = by_size[m]
        return lambda: robotik_batch(T, q0)

    one = [solve_ik(ur5, T, q0, tol=1e-10) for T, q0 in zip(targets, q_start, strict=True)]
    batch = solve_ik(ur5, targets, q_start, tol=1e-10)
    ok_p = np.mean([_pinocchio_dls(model, data, frame, T, q0)[1]
                    for T, q0 in zip(targets_se3, q_start, strict=True)])
    worst = max(float(np.abs(ur5.forward_kinematics(batch.q) - targets).max()),
                max(float(np.abs(ur5.forward_kinematics(r.q) - T).max())
                    for r, T in zip(one, targets, strict=True)))
    note = (f"solved: robotik {np.mean([r.success for r in one]):.0%} one by one, "
            f"{np.mean(batch.success):.0%} batched, pinocchio {ok_p:.0%}; "
            f"max |FK(q) - T| {worst:.1e}; mean iterations robotik "
            f"{np.mean(batch.iterations):.1f}")
    sizes = (5, 50, 500)
    return [
        Case(f"opw_inverse, {n} poses x 8 solutions", robotik=lambda: opw_inverse(params, T_batch),
             max_seconds=3e-6, per=n, note="no analytic OPW solver installed as reference"),
        Case("robot.inverse_kinematics, one pose", robotik=lambda: robot.inverse_kinematics(T_one),
             max_seconds=100e-6, note="limits, 2 pi copies, confdata, singularity flags"),
        Case("solve_ik UR5, 50 targets one by one",
             robotik=lambda: robotik_loop(targets, q_start),
             reference=lambda: pinocchio_loop(targets_se3, q_start),
             reference_name="pinocchio DLS loop",
             target=1.0, per=50, note=note, scaling=scaled_loop, sizes=sizes,
             size_unit="targets"),
        Case("solve_ik UR5, 50 targets batched",
             robotik=lambda: robotik_batch(targets, q_start),
             reference=lambda: pinocchio_loop(targets_se3, q_start),
             reference_name="pinocchio DLS loop",
             target=2.0, per=50, note=note, scaling=scaled_batch, sizes=sizes,
             size_unit="targets"),
    ]
