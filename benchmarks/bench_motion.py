"""Motion: trajectory sampling, drive sizing and a controller in the simulation loop.

- sampling 10^6 points of a 6-axis quintic and of a 6-axis S-curve (q, qd, qdd) against the
  Robotics Toolbox's ``jtraj`` on the same points (target: at least 5x its throughput); the
  Toolbox is optional: without it the rows report the peer as not installed;
- ``size_drives`` of a 10^4-sample UR5 trajectory (batched inverse dynamics, target
  <= 50 ms) against a Python loop over ``pin.rnea`` plus the same reflection (target 5x);
- ``simulate`` of the IRB 1100 under a computed-torque controller, 1 s at 1 kHz (target:
  real-time factor >= 5, i.e. <= 0.2 s) against a plain Python RK4 loop of ``pin.aba`` with
  the same controller (target 1x).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from benchmarks._harness import Case
from robotik.control import computed_torque
from robotik.drives import Drive, Motor, size_drives
from robotik.dynamics import simulate
from robotik.interop.pinocchio import to_pinocchio
from robotik.models import irb1100, ur5
from robotik.trajectories import quintic, scurve

try:  # optional peer: heavy, not a dependency of robotik
    import roboticstoolbox as rtb
except ImportError:  # pragma: no cover - depends on the machine
    rtb = None


def _jtraj_case(name: str, ours, q0, q1, t) -> Case:
    if rtb is None:
        return Case(name, ours, None, "RTB jtraj (not installed)", target=5.0, per=t.size,
                    note="pip install roboticstoolbox-python to compare")
    return Case(name, ours, lambda: rtb.jtraj(q0, q1, t), "RTB jtraj", target=5.0,
                per=t.size)


def make_cases(quick: bool) -> list[Case]:
    m = 100_000 if quick else 1_000_000
    q0, q1 = np.zeros(6), np.deg2rad([90, -60, 90, -30, 60, 120])
    quint = quintic(q0, q1, 2.0)
    t_q = np.linspace(0.0, 2.0, m)
    curve = scurve(q0, q1, v_max=2.0, a_max=8.0, j_max=80.0)
    t_s = np.linspace(0.0, curve.duration, m)

    # drive sizing: 10^4 samples of a UR5 move
    robot = ur5()
    move = quintic(q0, q1, 10.0).resample(1e-3)  # 10 001 samples
    drives = [Drive(Motor(5.0, 15.0, 600.0, 3e-4), 100.0, 0.85)] * 6
    model, _ = to_pinocchio(robot.with_friction(0.0, 0.0))
    data = model.createData()
    Q, QD, QDD = (np.array(x) for x in (move.q, move.qd, move.qdd))
    viscous, coulomb = robot.chain.viscous, robot.chain.coulomb
    ratio, eta, J = 100.0, 0.85, 3e-4

    def pin_loop_sizing() -> np.ndarray:
        out = np.empty((Q.shape[0], 6))
        for k in range(Q.shape[0]):
            tau = pin.rnea(model, data, Q[k], QD[k], QDD[k])
            tau = tau + viscous * QD[k] + coulomb * np.sign(QD[k])
            gear = np.where(tau * QD[k] >= 0, tau / (ratio * eta), tau * eta / ratio)
            out[k] = J * ratio * QDD[k] + gear
        return np.sqrt(np.mean(out**2, axis=0))

    # computed torque in the loop: the IRB 1100 without friction (pin.aba has none)
    irb = irb1100().with_friction(0.0, 0.0)
    span = 0.2 if quick else 1.0
    ref = quintic(np.zeros(6), np.deg2rad([40, 30, -30, 20, 30, 45]), span)
    ctrl = computed_torque(irb, ref, kp=400.0, kd=40.0)
    pmodel, _ = to_pinocchio(irb)
    pdata = pmodel.createData()
    steps, h = round(span / 1e-3), 1e-3

    def pin_aba_loop() -> np.ndarray:
        q, v = np.zeros(6), np.zeros(6)
        for k in range(steps):
            t = k * h

            def f(s: float, x: np.ndarray, y: np.ndarray) -> np.ndarray:
                return pin.aba(pmodel, pdata, x, y, ctrl(s, x, y))

            a1 = f(t, q, v)
            q2, v2 = q + 0.5 * h * v, v + 0.5 * h * a1
            a2 = f(t + 0.5 * h, q2, v2)
            q3, v3 = q + 0.5 * h * v2, v + 0.5 * h * a2
            a3 = f(t + 0.5 * h, q3, v3)
            q4, v4 = q + h * v3, v + h * a3
            a4 = f(t + h, q4, v4)
            q = q + h / 6 * (v + 2 * v2 + 2 * v3 + v4)
            v = v + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
        return q

    return [
        _jtraj_case("quintic sample, 6 axes", lambda: quint.sample(t_q), q0, q1, t_q),
        _jtraj_case("S-curve sample, 6 axes", lambda: curve.sample(t_s), q0, q1, t_s),
        Case("size_drives UR5, 10^4 samples", lambda: size_drives(robot, move, drives),
             pin_loop_sizing, "pin.rnea loop", target=5.0, max_seconds=0.05),
        Case(f"simulate computed torque IRB 1100, {span:g} s", lambda: simulate(
            irb, np.zeros(6), np.zeros(6), ctrl, (0.0, span)), pin_aba_loop,
             "pin.aba RK4 loop", target=1.0, max_seconds=span / 5,
             note="RK4 at 1 kHz; max_seconds is a real-time factor of 5"),
    ]
