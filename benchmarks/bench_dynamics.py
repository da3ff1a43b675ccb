"""Dynamics: robotik's column kernels next to Pinocchio (same UR5 model via to_pinocchio).

- batched ``inverse_dynamics`` (RNEA) of 10^5 UR5 states against a Python loop over
  ``pin.rnea`` (target: at least as fast);
- batched ``mass_matrix`` (CRBA) of 10^5 states against a loop over ``pin.crba`` (target 1x);
- a single ``inverse_dynamics`` call including validation (target <= 60 us), next to one
  ``pin.rnea`` call for scale;
- batched ``forward_dynamics`` against a loop over ``pin.aba`` (no target, for information);
- a single ``forward_dynamics`` call next to one ``pin.aba`` call (no target, for
  information);
- a single ``robot.forward_dynamics(q, qd, tau)`` call on the UR5 ``SerialRobot`` read from
  example-robot-data's URDF (tip ``tool0``), as a user calls it, random q, qd, tau, next to
  robotik's own single ``robot.inverse_dynamics`` call on the same robot (target: at most
  twice its time, ratio >= 0.5; Pinocchio's ``aba`` costs about 1.8x its ``rnea``), with
  the scaling of a batched call over 100, 1,000 and 10,000 states;
- ``simulate`` of the IRB 1100 with viscous and Coulomb friction for 1 simulated second
  (target <= 1 s of compute; the Robotics Toolbox needs about 150 s for a Puma 560).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from benchmarks._harness import Case
from robotik.dynamics import forward_dynamics, inverse_dynamics, mass_matrix, simulate
from robotik.interop.pinocchio import to_pinocchio
from robotik.models import irb1100, ur5


def make_cases(quick: bool) -> list[Case]:
    robot = ur5().with_friction(0.0, 0.0)
    chain = robot.chain
    model, _ = to_pinocchio(robot)
    data = model.createData()
    n = 10_000 if quick else 100_000
    rng = np.random.default_rng(0)
    Q = rng.uniform(-np.pi, np.pi, (n, 6))
    QD = rng.uniform(-2, 2, (n, 6))
    QDD = rng.uniform(-2, 2, (n, 6))
    out = np.empty((n, 6))
    out_m = np.empty((n, 6, 6))

    def pin_rnea_loop() -> np.ndarray:
        for k in range(n):
            out[k] = pin.rnea(model, data, Q[k], QD[k], QDD[k])
        return out

    def pin_crba_loop() -> np.ndarray:
        for k in range(n):
            out_m[k] = pin.crba(model, data, Q[k])
        return out_m

    def pin_aba_loop() -> np.ndarray:
        for k in range(n):
            out[k] = pin.aba(model, data, Q[k], QD[k], QDD[k])
        return out

    q1, qd1, qdd1 = Q[0], QD[0], QDD[0]

    from example_robot_data import load

    from robotik.robots import SerialRobot

    urdf_ur5 = SerialRobot.from_urdf(load("ur5").urdf, tip_link="tool0")
    q_u, qd_u, tau_u = (rng.uniform(-np.pi, np.pi, 6), rng.uniform(-2, 2, 6),
                        rng.uniform(-20, 20, 6))

    def fd_states(size: int):
        Qs, QDs, TAUs = Q[:size], QD[:size], QDD[:size] * 10.0
        return lambda: urdf_ur5.forward_dynamics(Qs, QDs, TAUs)

    irb = irb1100()
    q0 = np.deg2rad([0, 30, -20, 0, 40, 0])
    return [
        Case("inverse_dynamics batch UR5", lambda: inverse_dynamics(chain, Q, QD, QDD),
             pin_rnea_loop, "pin.rnea loop", target=1.0, per=n),
        Case("mass_matrix batch UR5", lambda: mass_matrix(chain, Q), pin_crba_loop,
             "pin.crba loop", target=1.0, per=n),
        Case("inverse_dynamics single", lambda: inverse_dynamics(chain, q1, qd1, qdd1),
             lambda: pin.rnea(model, data, q1, qd1, qdd1), "pin.rnea one call",
             max_seconds=60e-6),
        Case("forward_dynamics batch UR5", lambda: forward_dynamics(chain, Q, QD, QDD),
             pin_aba_loop, "pin.aba loop", per=n, note="information only"),
        Case("forward_dynamics single", lambda: forward_dynamics(chain, q1, qd1, qdd1),
             lambda: pin.aba(model, data, q1, qd1, qdd1), "pin.aba one call",
             note="information only"),
        Case("robot.forward_dynamics single, UR5 SerialRobot (URDF)",
             lambda: urdf_ur5.forward_dynamics(q_u, qd_u, tau_u),
             lambda: urdf_ur5.inverse_dynamics(q_u, qd_u, tau_u),
             "robotik robot.inverse_dynamics one call", target=0.5,
             note="target: at most 2x robotik's own inverse dynamics",
             scaling=fd_states, sizes=(100, 1_000, 10_000), size_unit="states"),
        Case("simulate IRB 1100 + friction, 1 s", lambda: simulate(
            irb, q0, np.zeros(6), 0.0, (0.0, 1.0)), None, "", max_seconds=1.0,
            note="RK4 at 1 ms with stick-slip Coulomb friction"),
    ]
