"""Controllers in the loop: exact computed torque, what compensation buys, saturation."""

from __future__ import annotations

import numpy as np
import pytest

from robotik.control import (
    computed_torque,
    pd,
    pd_gravity,
    pid_feedforward,
    tracking_study,
)
from robotik.drives import LinearDrive
from robotik.dynamics import SimulationResult, simulate
from robotik.models import irb1100
from robotik.trajectories import quintic

ROBOT = irb1100()  # with viscous and Coulomb friction: the simulation handles stiction
# the main axes move, the wrist rests (held by stiction: the light wrist axes have PD gains
# below their Coulomb level per radian, so they would not follow a PD reference at all)
# the main axes move, the wrist rests (held by stiction: the light wrist axes have PD gains
# below their Coulomb level per radian, so they would hardly follow a PD reference)
REF = quintic(np.zeros(6), np.deg2rad([40, 30, -30, 0, 0, 0]), 0.5)
MD = np.diag(ROBOT.mass_matrix(np.zeros(6)))  # PD gains per joint for w = 20 rad/s
KP, KD = 400.0 * MD, 40.0 * MD


def test_computed_torque_with_the_exact_model_tracks_to_a_microradian() -> None:
    ref = quintic(np.zeros(6), np.deg2rad([40, 30, -30, 20, 30, 45]), 1.0)  # every joint
    ctrl = computed_torque(ROBOT, ref, kp=400.0, kd=40.0)
    sim = ROBOT.simulate(ref.q[0], ref.qd[0], ctrl)  # t_span from the reference
    assert isinstance(sim, SimulationResult)
    assert sim.t[-1] == pytest.approx(ref.duration)
    error = ref.sample(sim.t)[0] - sim.q
    assert np.abs(error).max() <= 1e-6, np.abs(error).max()


def test_compensation_reduces_the_pd_error_by_the_stated_factors() -> None:
    wrong = ROBOT.with_payload(1.0)  # the controller's model: a payload that is not there
    study = tracking_study(ROBOT, REF, {
        "PD": pd(REF, KP, KD),
        "PD + G": pd_gravity(ROBOT, REF, KP, KD),
        "PID + FF": pid_feedforward(ROBOT, REF, KP, 4.0 * KP, KD),
        "CT": computed_torque(ROBOT, REF, kp=400.0, kd=40.0),
        "CT, wrong payload": computed_torque(ROBOT, REF, kp=400.0, kd=40.0, model=wrong),
    }, t_end=1.0, dt=2e-3)  # the move, then 0.5 s at rest (where plain PD sags)
    rms = {name: float(np.sqrt(np.mean(r.rms_error[:3] ** 2)))  # the main axes
           for name, r in study.results.items()}
    factor = {name: rms["PD"] / value for name, value in rms.items()}
    # measured: PD 69 mrad RMS; gravity compensation x3, feed-forward and computed torque
    # x2e4 with the exact model, computed torque x17 with 1 kg of payload the robot does
    # not carry (which also pulls the light wrist axis 5 off by 0.2 rad)
    print({name: round(f, 1) for name, f in factor.items()})
    assert factor["PD + G"] > 2.5, factor
    assert factor["PID + FF"] > 1e4, factor
    assert factor["CT"] > 1e4, factor
    assert 10 < factor["CT, wrong payload"] < factor["CT"], factor
    assert "CT, wrong payload" in study.table()


def test_saturation_from_the_drive_data_is_honoured() -> None:
    limit = np.array([2.0, 10.0, 4.0, 0.5, 0.5, 0.2])  # too weak for this fast move
    ctrl = computed_torque(ROBOT, REF, kp=400.0, kd=40.0, tau_max=limit)
    study = tracking_study(ROBOT, REF, {"saturated": ctrl,
                                        "free": computed_torque(ROBOT, REF, 400.0, 40.0)},
                           dt=2e-3)
    sat = study.results["saturated"]
    assert np.all(np.abs(sat.simulation.tau) <= limit * (1 + 1e-12))
    assert 0.05 < sat.saturated <= 1.0
    assert sat.rms > 100 * study.results["free"].rms
    with pytest.raises(ValueError, match="tau_max > 0"):
        pd(REF, 1.0, 1.0, tau_max=[1.0, 0.0, 1, 1, 1, 1])


def test_pid_integral_removes_a_wrong_weight_on_the_linear_drive() -> None:
    # no Coulomb friction here: with stiction an integrator hunts (stick-slip limit cycle)
    drive = LinearDrive(mass=5.0, viscous=20.0, coulomb=0.0, weight=5.0 * 9.81)
    model = LinearDrive(mass=5.0, viscous=20.0, coulomb=0.0, weight=4.0 * 9.81)  # 1 kg off
    ref = quintic(0.0, 0.1, 0.5)
    t = np.linspace(0.0, 2.0, 201)
    end = {}
    for ki in (0.0, 1e4):
        ctrl = pid_feedforward(drive, ref, 2000.0, ki, 100.0, model=model)
        res = drive.simulate(ctrl, (0.0, 2.0), t_eval=t, rtol=1e-8, atol=1e-10)
        end[ki] = abs(res.x[-1] - 0.1)
    # P alone settles at the weight error over kp: 9.81 N / 2000 N/m = 4.9 mm; the
    # integral pulls the slide to the target
    assert end[0.0] == pytest.approx(9.81 / 2000.0, rel=1e-3)
    assert end[1e4] < 0.01 * end[0.0]


def test_controller_arguments_are_checked() -> None:
    with pytest.raises(TypeError, match="trajectory to be a JointTrajectory"):
        pd(np.zeros((10, 6)), 1.0, 1.0)
    with pytest.raises(ValueError, match=r"kp as a scalar, shape \(6,\) or \(6, 6\)"):
        pd(REF, np.ones(5), 1.0)
    with pytest.raises(ValueError, match="robot model with 1 joints"):
        computed_torque(ROBOT, quintic(0.0, 1.0, 1.0), 1.0, 1.0)
    with pytest.raises(ValueError, match=r"q and qd with shape \(6,\)"):
        pd(REF, 1.0, 1.0)(0.0, np.zeros(5), np.zeros(6))
    with pytest.raises(TypeError, match="a JointTrajectory \\(a motion\\)"):
        simulate(ROBOT, np.zeros(6), np.zeros(6), REF, (0.0, 1.0))
    with pytest.raises(ValueError, match="only a controller with a reference"):
        simulate(ROBOT, np.zeros(6), np.zeros(6), 0.0)
    assert "computed torque: 6 joints" in repr(computed_torque(ROBOT, REF, 1.0, 1.0))


def test_full_and_diagonal_gains_give_the_law_and_a_new_gain_takes_effect() -> None:
    """Diagonal gains act entry by entry, full ones as matrices: both are K e (the same
    numbers for a diagonal K); gains are read-only arrays, and assigning one is used."""
    rng = np.random.default_rng(3)
    q, qd = rng.uniform(-0.5, 0.5, (2, 6))
    t = 0.2
    q_ref, qd_ref, _ = REF.sample(t)
    full = rng.uniform(-1.0, 1.0, (6, 6)) + np.diag(np.full(6, 50.0))
    diag = np.diag(np.arange(1.0, 7.0))
    for kp, kd in ((full, 2.0 * full), (diag, 3.0 * diag)):
        ctrl = pd(REF, kp, kd)
        np.testing.assert_allclose(ctrl(t, q, qd), kp @ (q_ref - q) + kd @ (qd_ref - qd),
                                   rtol=1e-14, atol=1e-12)
    ctrl = pd(REF, diag, diag)
    np.testing.assert_array_equal(ctrl(t, q, qd), diag @ (q_ref - q) + diag @ (qd_ref - qd))
    with pytest.raises(ValueError, match="read-only"):
        ctrl.kp[0, 0] = 1.0
    ctrl.kp = full  # a full matrix now: the matrix product
    np.testing.assert_allclose(ctrl(t, q, qd), full @ (q_ref - q) + diag @ (qd_ref - qd),
                               rtol=1e-14, atol=1e-12)
    ctrl.kd = 0.0
    np.testing.assert_allclose(ctrl(t, q, qd), full @ (q_ref - q), rtol=1e-14, atol=1e-12)
    with pytest.raises(ValueError, match=r"kd as a scalar, shape \(6,\)"):
        ctrl.kd = np.ones(4)
