"""Edge cases of robotik.control and robotik.drives found in a review.

One file for both packages; it sits under control, which imports drives, not the other way
round.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from robotik.control import pd_gravity, pid_feedforward
from robotik.drives import Drive, LinearDrive, Motor, choose_motors, size_drives
from robotik.dynamics import simulate
from robotik.models import irb1100, planar
from robotik.trajectories import quintic, trapezoidal

AXIS = LinearDrive(mass=1.0, viscous=0.5, coulomb=0.0, weight=5.0)
LIGHT = LinearDrive(mass=1.0, viscous=0.5, coulomb=0.0, weight=0.0)  # the weight unknown
HEAVY = LinearDrive(mass=2.0, viscous=0.0, coulomb=0.0, weight=20.0)
DRIVE = Drive(Motor(1.0, 3.0, 1000.0, rotor_inertia=1e-4), gear_ratio=100.0, efficiency=0.5)

# ------------------------------------------------------------------------------ control
def test_a_call_one_ulp_earlier_rewinds_the_integral_instead_of_clearing_it() -> None:
    # kp = kd = 0, ki = 1, reference q = 0 -> 1 over 1 s, the slide held at 0
    ref = quintic(0.0, 1.0, 1.0)
    ctrl = pid_feedforward(LIGHT, ref, 0.0, 1.0, 0.0)
    ff = float(LIGHT.force(acceleration=ref.sample(0.5)[2][0], velocity=ref.sample(0.5)[1][0]))
    ctrl(0.0, 0.0, 0.0)
    assert float(ctrl(0.5, 0.0, 0.0)) == pytest.approx(ff + 0.5 * 0.5)  # e(0.5) dt
    # robotik.dynamics.simulate's next step starts at t0 + (k + 1) h, which can be one ulp
    # below the last stage's t + h: the integral must not drop to zero there
    t = float(np.nextafter(0.5, 0.0))
    assert float(ctrl(t, 0.0, 0.0)) == pytest.approx(ff + 0.5 * 0.5, rel=1e-12)
    # a new run from the start time starts from zero
    assert float(ctrl(0.0, 0.0, 0.0)) == pytest.approx(0.0)


def test_pid_integral_in_simulate_equals_the_integral_of_the_recorded_error() -> None:
    robot = planar([0.5, 0.4])
    ref = quintic([0.0, 0.0], [0.5, -0.3], 1.0)
    model = robot.with_payload(1.0)  # a wrong model: a steady error for the integral
    kp, ki, kd = 50.0, 30.0, 10.0
    ctrl = pid_feedforward(robot, ref, kp, ki, kd, model=model)
    sim = simulate(robot, [0.0, 0.0], [0.0, 0.0], ctrl, (0.0, 1.5), dt=1e-3)
    q_ref, qd_ref, qdd_ref = ref.sample(sim.t)
    e, ed = q_ref - sim.q, qd_ref - sim.qd
    integral = (sim.tau - model.inverse_dynamics(q_ref, qd_ref, qdd_ref) - kp * e
                - kd * ed) / ki
    trapezoid = np.concatenate([np.zeros((1, 2)), np.cumsum(
        0.5 * (e[1:] + e[:-1]) * np.diff(sim.t)[:, None], axis=0)])
    # (was: cleared at 27 steps of this run, ending at [0.0047, 0.0019] vs [0.0027, 0.0012])
    assert np.abs(integral - trapezoid).max() < 2e-5  # (rectangle rule: O(h))
    assert integral[-1] == pytest.approx([0.002696, 0.001183], abs=2e-6)


def test_pid_on_the_adaptive_linear_drive_simulation_equals_the_exact_integral() -> None:
    ref = quintic(0.0, 0.2, 1.0)
    kp, ki, kd = 100.0, 200.0, 20.0
    t = np.linspace(0.0, 4.0, 201)
    ctrl = pid_feedforward(AXIS, ref, kp, ki, kd, model=LIGHT)
    res = AXIS.simulate(ctrl, (0.0, 4.0), t_eval=t)

    def closed_loop(s: float, y: list[float]) -> list[float]:  # the integral as a state
        x, v, integral = y
        qr, vr, ar = ref.sample(s)
        e = qr[0] - x
        force = float(LIGHT.force(acceleration=ar[0], velocity=vr[0])) + kp * e + ki * \
            integral + kd * (vr[0] - v)
        return [v, float(AXIS.acceleration(force=force, velocity=v)), e]

    exact = solve_ivp(closed_loop, (0.0, 4.0), [0.0, 0.0, 0.0], t_eval=t, rtol=1e-10,
                      atol=1e-12, max_step=1e-3)
    # (was: the retried steps of RK45 cleared the integral 240 times; x ended at 0.168)
    assert res.x[-1] == pytest.approx(0.2, abs=1e-5)
    assert np.abs(res.x - exact.y[0]).max() < 2e-3


def test_a_robot_with_another_number_of_joints_is_rejected_when_a_model_is_given() -> None:
    ref = quintic([0.0, 0.0], [1.0, 2.0], 1.0)
    with pytest.raises(ValueError, match=r"robot model with 2 joints .* as robot, got "
                                         "SerialRobot with 6 joints"):
        pd_gravity(irb1100(), ref, 1.0, 1.0, model=planar([0.5, 0.4]))
    with pytest.raises(ValueError, match="as model, got SerialRobot with 6 joints"):
        pd_gravity(planar([0.5, 0.4]), ref, 1.0, 1.0, model=irb1100())


# ------------------------------------------------------------------------------- drives


def _samples(t: list[float], q: list[float], qd: list[float] | None = None,
             qdd: list[float] | None = None) -> SimpleNamespace:
    zero = [0.0] * len(t)
    return SimpleNamespace(t=np.array(t), q=np.array(q)[:, None],
                           qd=np.array(zero if qd is None else qd)[:, None],
                           qdd=np.array(zero if qdd is None else qdd)[:, None])


def test_a_single_sample_and_a_resting_trajectory_give_the_holding_torque() -> None:
    # F = 20 N at rest, motoring through the gear: 20 / (100 * 0.5) = 0.4 N m
    for motion in (_samples([0.0], [0.1]), quintic(0.3, 0.3, 1.0)):
        r = size_drives(HEAVY, motion, DRIVE)
        assert r.rms_torque[0] == pytest.approx(0.4)
        assert r.peak_torque[0] == pytest.approx(0.4)
        assert r.peak_speed[0] == 0.0 and r.energy[0] == 0.0
        assert r.margin[0] == pytest.approx(0.6) and r.limiting == ("rms torque",)


def test_a_bad_trajectory_is_rejected_instead_of_passing() -> None:
    # NaN position on a LinearDrive (q unused by its dynamics) used to pass with margin 0.6
    with pytest.raises(ValueError, match=r"trajectory\.q with finite entries, got NaN"):
        size_drives(HEAVY, _samples([0.0, 1.0], [0.0, np.nan]), DRIVE)
    # time running backwards used to give the first sample's torque as RMS and zero energy
    with pytest.raises(ValueError, match=r"trajectory\.t non-decreasing, got a step of -1\.0 s"):
        size_drives(HEAVY, _samples([1.0, 0.0], [0.0, 0.0]), DRIVE)
    with pytest.raises(ValueError, match="at least one sample, got none"):
        size_drives(HEAVY, _samples([], []), DRIVE)
    short = _samples([0.0, 1.0, 2.0], [0.0, 0.0, 0.0])
    short.qd = np.zeros((2, 1))
    with pytest.raises(ValueError, match=r"trajectory.qd with shape \(3, 1\) .*got shape "
                                         r"\(2, 1\)"):
        size_drives(HEAVY, short, DRIVE)
    # (n, N) passed for (N, n) used to be reshaped silently, mixing samples and joints
    swapped = _samples([0.0, 1.0, 2.0], [0.0, 0.0, 0.0])
    swapped.q, swapped.qd, swapped.qdd = np.zeros((3, 2)), np.ones((2, 3)), np.zeros((3, 2))
    with pytest.raises(ValueError, match=r"trajectory.qd with shape \(3, 2\)"):
        size_drives(SimpleNamespace(n_joints=2, inverse_dynamics=None), swapped, DRIVE)


def test_a_numpy_scalar_payload_is_a_mass_and_a_bool_is_rejected() -> None:
    robot = irb1100()
    move = quintic(np.zeros(6), np.deg2rad([30, 20, -10, 0, 30, 0]), 1.0)
    ref = size_drives(robot, move, DRIVE, payload=1.0)
    r32 = size_drives(robot, move, DRIVE, payload=np.float32(1.0))  # was a TypeError
    np.testing.assert_allclose(r32.peak_torque, ref.peak_torque, rtol=1e-12)
    assert not np.allclose(ref.peak_torque, size_drives(robot, move, DRIVE).peak_torque)
    with pytest.raises(ValueError, match="payload to be a number, got True"):  # was 1 kg
        size_drives(robot, move, DRIVE, payload=True)


def test_drives_and_catalogues_of_the_wrong_kind_get_a_clear_error() -> None:
    robot = irb1100()
    move = quintic(np.zeros(6), np.deg2rad([30, 20, -10, 0, 30, 0]), 1.0)
    with pytest.raises(ValueError, match=r"got str at drives\[5\]"):
        size_drives(robot, move, [DRIVE] * 5 + ["x"])
    with pytest.raises(TypeError, match="sequence of 6 Drives, got Motor"):
        size_drives(robot, move, DRIVE.motor)
    axis_move = trapezoidal(0.0, 0.4, v_max=0.5, a_max=2.0)
    with pytest.raises(ValueError, match=r"catalogue of Motor, got str at catalogue\[1\]"):
        choose_motors(HEAVY, axis_move, [DRIVE.motor, "x"], gear_ratio=100.0)  # AttributeError
    with pytest.raises(TypeError, match="catalogue as a sequence of Motor, got Motor"):
        choose_motors(HEAVY, axis_move, DRIVE.motor, gear_ratio=100.0)
    with pytest.raises(ValueError, match=r"gear_ratio as a scalar or with shape \(6,\), got "
                                         r"shape \(2,\)"):
        choose_motors(robot, move, [DRIVE.motor], gear_ratio=[100.0, 100.0])
    with pytest.raises(ValueError, match=r"efficiency as a scalar or with shape \(6,\)"):
        choose_motors(robot, move, [DRIVE.motor], gear_ratio=100.0, efficiency=np.ones((6, 1)))
    # nothing fits: the largest motor, reported as failing (documented), not an IndexError
    tiny = [Motor(0.01, 0.02, 1000.0, name="a"), Motor(0.02, 0.03, 1000.0, name="b")]
    r = choose_motors(HEAVY, axis_move, tiny, gear_ratio=100.0)
    assert r.drives[0].motor.name == "b" and not r.ok[0] and r.margin[0] < 0


def test_a_bad_envelope_names_the_values() -> None:
    with pytest.raises(ValueError, match=r"speeds increasing from 0 \(at least two\), got "
                                         r"\[0.0, 60.0, 30.0, 100.0\]"):
        Motor(1.0, 3.0, 100.0, envelope=([0, 60, 30, 100], [3, 3, 2, 1]))
    with pytest.raises(ValueError, match=r"envelope torques >= 0, got \[3.0, -1.0\]"):
        Motor(1.0, 3.0, 100.0, envelope=([0, 100], [3, -1]))
    with pytest.raises(ValueError, match=r"envelope = \(speeds, torques\), got 5"):
        Motor(1.0, 3.0, 100.0, envelope=5)  # was a TypeError from len()
    with pytest.raises(ValueError, match=r"envelope = \(speeds, torques\), got \(\[0, 1\]"):
        Motor(1.0, 3.0, 100.0, envelope=([0, 1], [3, 3], 1))


def test_braking_applies_the_efficiency_the_other_way_and_earns_no_energy() -> None:
    d = Drive(Motor(1.0, 3.0, 1000.0), gear_ratio=10.0, efficiency=0.8)
    w, M = d.motor_side(qd=[1.0, -1.0, 1.0, -1.0, 0.0], qdd=[0.0] * 5,
                        tau=[8.0, 8.0, -8.0, -8.0, 8.0])
    np.testing.assert_allclose(w, [10.0, -10.0, 10.0, -10.0, 0.0])
    # motoring 8 / (10 0.8) = 1; braking 8 0.8 / 10 = 0.64; at rest: motoring
    np.testing.assert_allclose(M, [1.0, 0.64, -0.64, -1.0, 1.0])
    # lowering a 10 N weight 0.4 m: the load drives throughout, no energy delivered
    axis = LinearDrive(mass=1.0, viscous=0.0, coulomb=0.0, weight=10.0)
    down = size_drives(axis, trapezoidal(0.4, 0.0, v_max=0.5, a_max=2.0).resample(1e-4),
                       Drive(Motor(1.0, 3.0, 1000.0), gear_ratio=100.0, efficiency=0.5))
    assert down.energy[0] == 0.0 and (down.torque * down.speed).min() < 0
    up = size_drives(axis, trapezoidal(0.0, 0.4, v_max=0.5, a_max=2.0).resample(1e-4),
                     Drive(Motor(1.0, 3.0, 1000.0), gear_ratio=100.0, efficiency=0.5))
    assert up.energy[0] == pytest.approx(10.0 * 0.4 / 0.5, rel=1e-3)  # m g h / eta


def test_a_motor_that_is_only_too_slow_fails_on_speed_with_a_finite_margin() -> None:
    # 0.2 m in 1 s through a 1000:1 gear: peak motor speed 375 rad/s (quintic: 1.875 h / T)
    move = quintic(0.0, 0.2, 1.0).resample(1e-3)
    slow = Drive(Motor(1.0, 3.0, 100.0, rotor_inertia=1e-4), 1000.0, 0.9)
    report = size_drives(AXIS, move, slow)
    assert report.peak_speed[0] == pytest.approx(375.0)
    # (was: margin -inf, blamed on the torque-speed envelope, which is 0 above max_speed)
    assert report.limiting == ("speed",)
    assert report.margin[0] == pytest.approx(1.0 - 375.0 / 100.0)
    fast = Drive(Motor(1.0, 3.0, 1000.0, rotor_inertia=1e-4), 1000.0, 0.9)
    assert size_drives(AXIS, move, fast).margin[0] == pytest.approx(1.0 - 375.0 / 1000.0)


def test_tracking_study_shows_a_prismatic_joints_error_in_mm() -> None:
    # a SCARA's third joint slides: its error is in m, shown x 1e3 as mm, not as mrad
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from robotik.control import pd, tracking_study
    from robotik.models import scara
    from robotik.trajectories import quintic

    robot = scara()
    ref = quintic(np.zeros(4), [0.3, -0.2, 0.05, 0.1], 0.3)
    Md = np.diag(robot.mass_matrix(np.zeros(4)))
    study = tracking_study(robot, ref, {"PD": pd(ref, kp=400.0 * Md, kd=40.0 * Md)})
    assert study.prismatic == (False, False, True, False)
    assert [study.unit(j) for j in range(4)] == ["mrad", "mrad", "mm", "mrad"]
    assert "(mrad or mm)" in study.table()
    art = study.plot()
    assert [a.get_ylabel() for a in art.axes] == ["e1 (mrad)", "e2 (mrad)", "e3 (mm)",
                                                  "e4 (mrad)"]
    rms_mm = 1e3 * study.results["PD"].rms_error[2]
    assert art.lines["PD"][2].get_label() == f"PD (RMS {rms_mm:.3g} mm)"
    np.testing.assert_allclose(art.lines["PD"][2].get_ydata(),
                               1e3 * study.results["PD"].error[:, 2])
    plt.close(art.figure)
