"""Edge cases of robotik.drives found in a second review (after control/test_control_edges)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from robotik.drives import Drive, LinearDrive, Motor, size_drives
from robotik.trajectories import trapezoidal

HEAVY = LinearDrive(mass=2.0, viscous=0.0, coulomb=0.0, weight=20.0)
DRIVE = Drive(Motor(1.0, 3.0, 1000.0, rotor_inertia=1e-4), gear_ratio=100.0, efficiency=0.5)


def _samples(t: list[float], qd: list[float], qdd: list[float]) -> SimpleNamespace:
    return SimpleNamespace(t=np.array(t), q=np.zeros((len(t), 1)), qd=np.array(qd)[:, None],
                           qdd=np.array(qdd)[:, None])


def test_samples_at_one_instant_give_their_rms_not_the_first_ones_torque() -> None:
    # F = 20 N and 2 * 10 + 20 = 40 N at rest: motor side 0.4 and 0.8 N m (+ J_M i a = 0.1)
    r = size_drives(HEAVY, _samples([0.5, 0.5], [0.0, 0.0], [0.0, 10.0]), DRIVE)
    np.testing.assert_allclose(r.torque[:, 0], [0.4, 0.9])
    # (was 0.4, the first sample alone, with the peak at 0.9 beside it)
    assert r.rms_torque[0] == pytest.approx(np.sqrt((0.4**2 + 0.9**2) / 2))
    assert r.peak_torque[0] == pytest.approx(0.9) and r.energy[0] == 0.0


def test_rms_torque_is_time_weighted_over_unequal_steps() -> None:
    # 1 s at 0.4 N m, then 3 s at 0.9 N m (a long step between the two halves counts by
    # its length; a sample mean of the 4 samples would give sqrt((0.16 + 0.81 * 3) / 4))
    t, a = [0.0, 1.0, 1.0, 4.0], [0.0, 0.0, 10.0, 10.0]
    r = size_drives(HEAVY, _samples(t, [0.0] * 4, a), DRIVE)
    assert r.rms_torque[0] == pytest.approx(np.sqrt((0.4**2 * 1 + 0.9**2 * 3) / 4))
    dense = np.linspace(0.0, 4.0, 4001)
    ad = np.where(dense < 1.0, 0.0, 10.0)
    rd = size_drives(HEAVY, _samples(list(dense), [0.0] * dense.size, list(ad)), DRIVE)
    assert rd.rms_torque[0] == pytest.approx(r.rms_torque[0], rel=1e-3)


def test_reflection_law_rotor_inertia_times_ratio_squared_and_efficiency() -> None:
    # motoring: i eta M = tau + eta i^2 J_M qdd; braking: i M = eta tau + i^2 J_M qdd
    d = Drive(Motor(1.0, 3.0, 1000.0, rotor_inertia=2e-4), gear_ratio=50.0, efficiency=0.8)
    qd, qdd, tau = np.array([1.0, -1.0]), np.array([3.0, 3.0]), np.array([10.0, 10.0])
    w, M = d.motor_side(qd=qd, qdd=qdd, tau=tau)
    np.testing.assert_allclose(w, [50.0, -50.0])
    np.testing.assert_allclose(50 * 0.8 * M[0], 10.0 + 0.8 * 50**2 * 2e-4 * 3.0)
    np.testing.assert_allclose(50 * M[1], 0.8 * 10.0 + 50**2 * 2e-4 * 3.0)


def test_a_motion_that_only_brakes_has_no_positive_peak_power() -> None:
    # lowering 20 N at 0.5 m/s: the load drives throughout, the motor brakes (documented)
    axis = LinearDrive(mass=1.0, viscous=0.0, coulomb=0.0, weight=20.0)
    move = trapezoidal(0.4, 0.0, v_max=0.5, a_max=2.0)
    r = size_drives(axis, move, Drive(Motor(1.0, 3.0, 1000.0), gear_ratio=100.0,
                                      efficiency=0.5))
    assert r.peak_power[0] <= 0.0 and r.energy[0] == 0.0
    # regenerative peak: 20 N and 1 kg * 2 m/s^2 of braking at 0.5 m/s, times eta
    regen = -(r.torque * r.speed).min(axis=0)
    assert regen[0] == pytest.approx(0.5 * (20.0 + 2.0) * 0.5, rel=1e-2)


def test_envelope_is_symmetric_in_speed_and_zero_beyond_max_speed() -> None:
    m = Motor(1.3, 3.8, 600.0, envelope=([0, 300, 600], [3.8, 3.8, 1.9]))
    np.testing.assert_allclose(m.available_torque([-600.0, -300.0, 600.0, 600.0001, -601.0]),
                               [1.9, 3.8, 1.9, 0.0, 0.0])


def test_an_empty_time_grid_for_the_linear_drive_is_refused() -> None:
    drive = LinearDrive(mass=1.0, viscous=0.5, coulomb=2.0)
    with pytest.raises(ValueError, match="t_eval with at least one time, got none"):
        drive.simulate(3.0, (0.0, 1.0), t_eval=[])  # was an IndexError
    with pytest.raises(ValueError, match=r"t_eval sorted and within t_span = \(0, 1\), got "
                                         r"times from 0 to 2 s"):
        drive.simulate(3.0, (0.0, 1.0), t_eval=[0.0, 2.0])
    with pytest.raises(ValueError, match=r"from 0 to 1 s, not sorted"):
        drive.simulate(3.0, (0.0, 1.0), t_eval=[0.0, 1.0, 0.5])


def test_force_at_rest_leaves_out_the_coulomb_term_as_documented() -> None:
    drive = LinearDrive(mass=2.0, viscous=1.0, coulomb=5.0, weight=3.0)
    np.testing.assert_allclose(drive.force(acceleration=[1.0, 1.0, 1.0],
                                           velocity=[0.0, 1e-300, -1e-300]),
                               [5.0, 10.0, 0.0])
