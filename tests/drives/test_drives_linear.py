"""LinearDrive: the sheet's F = m a + f_v v + f_c sign(v) + g against analytic solutions."""

from __future__ import annotations

import numpy as np
import pytest

from robotik.drives import LinearDrive

DRIVE = LinearDrive(mass=2.0, viscous=3.0, coulomb=4.0, weight=1.0)


def test_force_and_acceleration_are_inverse(rng) -> None:
    a = rng.normal(size=(3, 4))
    v = rng.normal(size=(3, 4))
    F = DRIVE.force(acceleration=a, velocity=v)
    np.testing.assert_allclose(F, 2.0 * a + 3.0 * v + 4.0 * np.sign(v) + 1.0)
    np.testing.assert_allclose(DRIVE.acceleration(force=F, velocity=v), a)


def test_constant_force_from_rest_matches_analytic_solution() -> None:
    F = 20.0
    res = DRIVE.simulate(F, (0.0, 3.0))
    t = res.t
    k = (F - 1.0 - 4.0) / 3.0
    tau = 2.0 / 3.0
    np.testing.assert_allclose(res.v, k * (1 - np.exp(-t / tau)), atol=1e-8)
    np.testing.assert_allclose(res.x, k * (t - tau * (1 - np.exp(-t / tau))), atol=1e-8)
    np.testing.assert_allclose(res.a, (k / tau) * np.exp(-t / tau), atol=1e-7)
    assert not res.stuck[1:].any()


def test_without_viscous_friction_motion_is_uniformly_accelerated() -> None:
    drive = LinearDrive(mass=4.0, viscous=0.0, coulomb=2.0)
    res = drive.simulate(10.0, (0.0, 1.0))
    np.testing.assert_allclose(res.v, 2.0 * res.t, atol=1e-9)


@pytest.mark.parametrize("F", [5.0, -3.0, 1.0 + 4.0, 1.0 - 4.0])
def test_stiction_threshold_holds_the_drive_exactly(F: float) -> None:
    res = DRIVE.simulate(F, (0.0, 2.0))  # |F - g| <= f_c
    assert np.all(res.x == 0.0) and np.all(res.v == 0.0) and res.stuck.all()


def test_just_above_threshold_breaks_away_in_the_right_direction() -> None:
    res = DRIVE.simulate(1.0 - 4.0 - 0.5, (0.0, 1.0))
    assert res.v[-1] < 0 and res.x[-1] < 0
    np.testing.assert_allclose(res.v[-1], -0.5 / 3.0 * (1 - np.exp(-1.5)), rtol=1e-7)


def test_deceleration_stops_at_the_analytic_time_and_stays_put() -> None:
    # v0 = 2, F = g: m v' = -f_v v - f_c  ->  stop at t* = m/f_v ln(1 + f_v v0 / f_c)
    res = DRIVE.simulate(1.0, (0.0, 3.0), v0=2.0, x0=0.5)
    t_stop = 2.0 / 3.0 * np.log(1 + 3.0 * 2.0 / 4.0)
    np.testing.assert_allclose(res.switches, [t_stop], rtol=1e-9)
    after = res.t > t_stop
    assert np.all(res.v[after] == 0.0)  # no creep, no chattering
    assert np.ptp(res.x[after]) == 0.0
    x_stop = 0.5 + (2.0 + 4 / 3) * (2 / 3) * (1 - np.exp(-1.5 * t_stop)) - 4 / 3 * t_stop
    np.testing.assert_allclose(res.x[-1], x_stop, rtol=1e-9)


def test_sinusoidal_force_sticks_and_slips_at_the_predicted_times() -> None:
    res = DRIVE.simulate(lambda t, x, v: 1.0 + 10.0 * np.sin(2 * np.pi * t), (0.0, 0.3),
                         t_eval=np.linspace(0, 0.3, 301))
    # breaks away when |10 sin(2 pi t)| = f_c = 4
    np.testing.assert_allclose(res.switches[0], np.arcsin(0.4) / (2 * np.pi), atol=1e-6)
    assert res.stuck[res.t < res.switches[0]].all()
    assert np.all(res.v[res.t > res.switches[0] + 1e-3] > 0)


def test_force_may_depend_on_state() -> None:
    # a spring F = -k x released from x0 with no friction: harmonic oscillation
    drive = LinearDrive(mass=1.0, viscous=0.0, coulomb=0.0)
    res = drive.simulate(lambda t, x, v: -4.0 * x, (0.0, 2.0), x0=0.1)
    np.testing.assert_allclose(res.x, 0.1 * np.cos(2.0 * res.t), atol=1e-8)


def test_bad_parameters_raise() -> None:
    with pytest.raises(ValueError, match="mass > 0"):
        LinearDrive(mass=0.0, viscous=1.0, coulomb=1.0)
    with pytest.raises(ValueError, match="viscous >= 0"):
        LinearDrive(mass=1.0, viscous=-1.0, coulomb=1.0)
    with pytest.raises(ValueError, match="coulomb >= 0"):
        LinearDrive(mass=1.0, viscous=1.0, coulomb=-0.1)
    with pytest.raises(ValueError, match="finite"):
        LinearDrive(mass=1.0, viscous=1.0, coulomb=1.0, weight=np.nan)
    with pytest.raises(ValueError, match="t1 > t0"):
        DRIVE.simulate(1.0, (1.0, 0.0))
    with pytest.raises(ValueError, match=r"Expected t_span = \(t0, t1\), got \(1.0,\)"):
        DRIVE.simulate(1.0, (1.0,))
    with pytest.raises(ValueError, match=r"force\(t, x, v\) to be finite, got nan at t = 0 s"):
        DRIVE.simulate(lambda t, x, v: np.nan, (0.0, 1.0))
    with pytest.raises(ValueError, match=r"force\(t, x, v\) to be finite, got inf at t = 0.5"):
        DRIVE.simulate(lambda t, x, v: 10.0 if t < 0.5 else np.inf, (0.0, 1.0))
    with pytest.raises(ValueError, match="NaN"):
        DRIVE.force(acceleration=[np.nan], velocity=[0.0])


def test_positional_force_and_acceleration_still_work_with_a_deprecation_warning() -> None:
    with pytest.warns(DeprecationWarning, match=r"force\(acceleration=..., velocity=...\)"):
        F = DRIVE.force(1.0, 0.5)
    assert float(F) == DRIVE.force(acceleration=1.0, velocity=0.5)
    with pytest.warns(DeprecationWarning, match=r"acceleration\(force=..., velocity=...\)"):
        a = DRIVE.acceleration(F, 0.5)
    np.testing.assert_allclose(a, 1.0)


def test_keyword_arguments_are_checked() -> None:
    with pytest.raises(TypeError, match="missing the keyword argument velocity="):
        DRIVE.force(acceleration=1.0)
    with pytest.raises(TypeError, match="both by position and by keyword"), \
            pytest.warns(DeprecationWarning):
        DRIVE.force(1.0, acceleration=2.0)
    with pytest.raises(TypeError, match="takes 2 arguments"):
        DRIVE.force(1.0, 2.0, 3.0)


def test_old_dynamics_names_warn_and_resolve_to_the_new_ones() -> None:
    import subprocess
    import sys

    import robotik.drives as drives
    import robotik.dynamics as dynamics

    with pytest.warns(DeprecationWarning, match="use robotik.drives.LinearDrive"):
        assert dynamics.LinearDrive is drives.LinearDrive
    with pytest.warns(DeprecationWarning, match="use robotik.drives.DriveTrajectory"):
        assert dynamics.DriveTrajectory is drives.DriveTrajectory
    with pytest.warns(DeprecationWarning, match="SimulationResult"):
        assert dynamics.Trajectory is dynamics.SimulationResult
    with pytest.raises(AttributeError, match="no attribute 'Nope'"):
        dynamics.Nope  # noqa: B018
    # importing dynamics does not import drives (the layers run one way)
    code = "import sys, robotik.dynamics; print('robotik.drives' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"
