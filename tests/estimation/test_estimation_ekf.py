"""Extended Kalman filter: EKF localisation against filterpy, Jacobians, angle residuals."""

from __future__ import annotations

import numpy as np
import pytest
from filterpy.kalman import ExtendedKalmanFilter as FilterpyEKF

from robotik.estimation import (
    ExtendedKalmanFilter,
    KalmanFilter,
    angle_residual,
    bearing_residual,
    numerical_jacobian,
    process_noise_from_inputs,
)
from robotik.vehicles import DifferentialDrive, Unicycle, range_bearing, range_bearing_jacobian

LANDMARKS = np.array([[5.0, 5.0], [-5.0, 5.0], [-5.0, -5.0], [6.0, -4.0]])
DT = 0.1
CONTROL_STD = np.array([0.05, np.deg2rad(3.0)])
MEAS_STD = np.array([0.1, np.deg2rad(2.0)] * len(LANDMARKS))


def h(x):
    return range_bearing(x[..., None, :], LANDMARKS).reshape(*x.shape[:-1], 2 * len(LANDMARKS))


def H_jac(x):
    J = range_bearing_jacobian(x[..., None, :], LANDMARKS)  # (..., k, 2, 3)
    return J.reshape(*x.shape[:-1], 2 * len(LANDMARKS), 3)


def simulate(rng, T=200, robot=None):
    robot = Unicycle() if robot is None else robot
    x = np.array([0.0, -2.0, 0.0])
    u_cmd = np.array([1.0, 0.4]) if isinstance(robot, Unicycle) else np.array([12.0, 9.0])
    xs, zs, us = [], [], []
    for _ in range(T):
        x = robot.step(x, u_cmd + rng.normal(size=2) * CONTROL_STD, DT)
        xs.append(x)
        zs.append(bearing_residual(h(x) + rng.normal(size=MEAS_STD.size) * MEAS_STD, 0.0))
        us.append(u_cmd)
    return np.array(xs), np.array(zs), np.array(us)


def make_ekf(robot, x0, P0, **kw):
    def Q(x, u):
        return process_noise_from_inputs(robot.jacobian_control(x, u, DT), CONTROL_STD)

    return ExtendedKalmanFilter(
        f=lambda x, u: robot.step(x, u, DT), h=h, Q=Q, R=np.diag(MEAS_STD**2), x0=x0, P0=P0,
        residual=bearing_residual, **kw)


@pytest.mark.parametrize("robot", [Unicycle(), DifferentialDrive(0.05, 0.3)],
                         ids=["unicycle", "diffdrive"])
def test_localisation_matches_filterpy_over_200_steps(robot, rng):
    _, zs, us = simulate(rng, robot=robot)
    x0, P0 = np.array([0.1, -1.9, 0.05]), np.diag([0.1, 0.1, 0.05])
    ours = make_ekf(robot, x0, P0,
                    F_jacobian=lambda x, u: robot.jacobian_state(x, u, DT), H_jacobian=H_jac)

    class Ref(FilterpyEKF):
        def predict_x(self, u=0):
            self.x = robot.step(self.x, u, DT)

    ref = Ref(dim_x=3, dim_z=MEAS_STD.size)
    ref.x, ref.P, ref.R = x0.copy(), P0.copy(), np.diag(MEAS_STD**2)
    for k in range(200):
        ref.F = robot.jacobian_state(ref.x, us[k], DT)
        ref.Q = process_noise_from_inputs(robot.jacobian_control(ref.x, us[k], DT), CONTROL_STD)
        ref.predict(u=us[k])
        ours.predict(us[k])
        np.testing.assert_allclose(ours.x, ref.x, rtol=0, atol=1e-10)
        np.testing.assert_allclose(ours.P, ref.P, rtol=0, atol=1e-10)
        ref.update(zs[k], HJacobian=H_jac, Hx=h, residual=bearing_residual)
        ours.correct(zs[k])
        # filterpy's EKF update is the Joseph form too: agreement to rounding
        np.testing.assert_allclose(ours.x, ref.x, rtol=0, atol=1e-10)
        np.testing.assert_allclose(ours.P, ref.P, rtol=0, atol=1e-10)


def test_finite_difference_jacobians_track_the_analytic_filter(rng):
    robot = Unicycle()
    truth, zs, us = simulate(rng, T=100)
    x0, P0 = np.array([0.1, -1.9, 0.05]), np.diag([0.1, 0.1, 0.05])
    exact = make_ekf(robot, x0, P0, F_jacobian=lambda x, u: robot.jacobian_state(x, u, DT),
                     H_jacobian=H_jac)
    numeric = make_ekf(robot, x0, P0)
    run_e, run_n = exact.run(zs, us), numeric.run(zs, us)
    np.testing.assert_allclose(run_n.x, run_e.x, atol=1e-6)
    np.testing.assert_allclose(run_n.P, run_e.P, atol=1e-7)
    # and the filter localises: error well inside the 3-sigma band most of the time
    err = np.linalg.norm(run_e.x[:, :2] - truth[:, :2], axis=1)
    assert np.median(err) < 0.1


def test_linear_model_equals_kalman_filter(rng):
    A = np.array([[1.0, 0.1], [0.0, 1.0]])
    Hm = np.array([[1.0, 0.0]])
    Q, R = np.diag([1e-4, 1e-2]), np.array([[0.25]])
    zs = rng.normal(size=(40, 1)).cumsum(axis=0)
    kf = KalmanFilter(A, Hm, Q, R, [0.0, 0.0], np.eye(2)).run(zs)
    ekf = ExtendedKalmanFilter(lambda x, u: x @ A.T, lambda x: x @ Hm.T, Q, R, [0.0, 0.0],
                               np.eye(2), F_jacobian=lambda x, u: A, H_jacobian=lambda x: Hm)
    run = ekf.run(zs)
    np.testing.assert_allclose(run.x, kf.x, atol=1e-12)
    np.testing.assert_allclose(run.P, kf.P, atol=1e-12)
    fd = ExtendedKalmanFilter(lambda x, u: x @ A.T, lambda x: x @ Hm.T, Q, R, [0.0, 0.0],
                              np.eye(2)).run(zs)
    np.testing.assert_allclose(fd.x, kf.x, atol=1e-8)


@pytest.mark.parametrize("shape", [(), (1,), (3, 1, 2)], ids=str)
def test_batch_equals_loop(shape, rng):
    robot = Unicycle()
    _, zs1, us1 = simulate(rng, T=8)
    zs = np.broadcast_to(zs1.reshape(8, *(1,) * len(shape), -1), (8, *shape, zs1.shape[-1]))
    us = np.broadcast_to(us1.reshape(8, *(1,) * len(shape), 2), (8, *shape, 2))
    x0 = np.array([0.1, -1.9, 0.05]) + 0.05 * rng.normal(size=(*shape, 3))
    P0 = np.diag([0.1, 0.1, 0.05])
    batch = make_ekf(robot, x0, P0).run(zs, us)
    for idx in np.ndindex(*shape):
        sl = (slice(None), *idx)
        single = make_ekf(robot, x0[idx], P0).run(zs[sl], us[sl])
        np.testing.assert_allclose(batch.x[sl], single.x, atol=1e-10)
        np.testing.assert_allclose(batch.P[sl], single.P, atol=1e-10)


def test_bearing_residual_prevents_a_2pi_innovation():
    # the robot faces -x and sees a landmark straight behind... at bearing ~ +-pi
    marks = np.array([[-10.0, 0.0]])

    def hb(x):
        return range_bearing(x, marks[0])

    true = np.array([0.0, 0.0, 0.02])  # bearing of the landmark: pi - 0.02
    z = hb(true)
    assert z[1] > 3.1
    est = np.array([0.0, 0.0, -0.02])  # predicted bearing: -(pi - 0.02), i.e. about -3.12
    good = ExtendedKalmanFilter(lambda x, u: x, hb, 1e-6 * np.eye(3), np.diag([0.01, 1e-4]),
                                est, np.diag([0.01, 0.01, 0.01]), residual=bearing_residual)
    bad = ExtendedKalmanFilter(lambda x, u: x, hb, 1e-6 * np.eye(3), np.diag([0.01, 1e-4]),
                               est, np.diag([0.01, 0.01, 0.01]))
    cg, cb = good.correct(z), bad.correct(z)
    assert abs(cg.y[1]) < 0.05
    assert abs(cb.y[1]) > 6.0  # 2 pi - 0.04: the filter is pulled the wrong way round
    assert abs(good.x[2] - true[2]) < abs(est[2] - true[2])
    assert abs(bad.x[2] - true[2]) > 1.0


def test_angle_residual_and_numerical_jacobian():
    res = angle_residual(1)
    np.testing.assert_allclose(res([1.0, 3.1], [0.5, -3.1]), [0.5, 6.2 - 2 * np.pi])
    # numerical Jacobian across the wrap: with the residual the derivative is right
    marks = np.array([-10.0, 0.0])
    x = np.array([0.0, 0.0, 0.0])  # bearing exactly pi: differences straddle the wrap
    J = numerical_jacobian(lambda s: range_bearing(s, marks), x, residual=bearing_residual)
    np.testing.assert_allclose(J, range_bearing_jacobian(x, marks), atol=1e-8)
    with pytest.raises(ValueError, match="integer indices"):
        angle_residual(1.5)  # type: ignore[arg-type]


def test_callable_process_noise_and_errors():
    robot = Unicycle()
    with pytest.raises(ValueError, match="Expected f to be callable"):
        ExtendedKalmanFilter(1, h, np.eye(3), np.eye(8), np.zeros(3), np.eye(3))
    with pytest.raises(ValueError, match=r"h\(x\) with shape \(\.\.\., 2\) to match R"):
        ExtendedKalmanFilter(lambda x, u: x, h, np.eye(3), np.eye(2), np.zeros(3), np.eye(3))
    ekf = ExtendedKalmanFilter(lambda x, u: robot.step(x, u, DT), h, np.eye(3), np.eye(8),
                               np.zeros(3), np.eye(3), F_jacobian=lambda x, u: np.eye(2))
    with pytest.raises(ValueError, match=r"F_jacobian to return shape \(3, 3\)"):
        ekf.predict([1.0, 0.0])
    bad_f = ExtendedKalmanFilter(lambda x, u: x * np.nan, h, np.eye(3), np.eye(8), np.zeros(3),
                                 np.eye(3), F_jacobian=lambda x, u: np.eye(3))
    with pytest.raises(ValueError, match="finite values"):
        bad_f.predict()
    with pytest.raises(ValueError, match="Expected Q to be positive semi-definite"):
        ExtendedKalmanFilter(lambda x, u: x, h, -np.eye(3), np.eye(8), np.zeros(3), np.eye(3))


def test_non_finite_model_outputs_raise_instead_of_passing_for_missing_data():
    # a NaN from h would otherwise look like a dropped sample and skip the correction
    # silently; NaN from a Jacobian or Q(x, u) would spread through P
    def lin(x, u):
        return x

    def first(x):
        return x[..., :1]

    def nan_h(x):
        return x[..., :1] * np.nan

    cases = [
        (dict(f=lin, h=nan_h, Q=np.eye(2)), "correct", r"h\(x\) to return finite"),
        (dict(f=lin, h=first, Q=lambda x, u: np.full((2, 2), np.nan)), "predict",
         r"Q\(x, u\) to return finite"),
        (dict(f=lin, h=first, Q=np.eye(2), F_jacobian=lambda x, u: np.full((2, 2), np.inf)),
         "predict", "F_jacobian to return finite"),
        (dict(f=lin, h=first, Q=np.eye(2), H_jacobian=lambda x: np.full((1, 2), np.nan)),
         "correct", "H_jacobian to return finite"),
    ]
    for kwargs, step, match in cases:
        jac = {k: kwargs.pop(k) for k in ("F_jacobian", "H_jacobian") if k in kwargs}
        ekf = ExtendedKalmanFilter(kwargs["f"], kwargs["h"], kwargs["Q"], [[1.0]], [0.0, 0.0],
                                   np.eye(2), **jac)
        with pytest.raises(ValueError, match=match):
            ekf.predict() if step == "predict" else ekf.correct([1.0])
    # a measurement NaN is still a dropped sample
    ekf = ExtendedKalmanFilter(lin, first, np.eye(2), [[1.0]], [0.0, 0.0], np.eye(2))
    assert ekf.correct([np.nan]).K.tolist() == [[0.0], [0.0]]


def test_residual_helpers_reject_wrong_shapes():
    from robotik.estimation import bearing_mean

    with pytest.raises(ValueError, match=r"\(range, bearing\) pairs, got shape \(3,\)"):
        bearing_residual([1.0, 2.0, 3.0], [0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"Expected weights with shape \(3,\)"):
        bearing_mean(np.ones((3, 2)), [0.5, 0.5])
    with pytest.raises(ValueError, match=r"Expected points with shape \(\.\.\., N, 2 k\)"):
        bearing_mean(np.ones(2), [1.0])
    with pytest.raises(ValueError, match="Expected step > 0"):
        numerical_jacobian(lambda x: x, [1.0, 2.0], step=0.0)


def test_a_jacobian_refilled_in_place_is_read_at_every_step() -> None:
    """The filter keeps the Joseph form's work arrays between corrections; a user's
    H_jacobian that refills one array in place must still be read anew at every step."""
    from robotik.estimation import ExtendedKalmanFilter

    def f(x, u):
        return np.array([x[0] + 0.1 * np.cos(x[1]), x[1] + 0.05])

    def h(x):
        return np.array([np.hypot(x[0], 1.0), np.sin(x[1])])

    buffer = np.empty((2, 2))

    def H_fresh(x):
        return np.array([[x[0] / np.hypot(x[0], 1.0), 0.0], [0.0, np.cos(x[1])]])

    def H_refilled(x):
        buffer[...] = H_fresh(x)
        return buffer

    def F(x, u):
        return np.array([[1.0, -0.1 * np.sin(x[1])], [0.0, 1.0]])

    runs = []
    for Hj in (H_fresh, H_refilled):
        ekf = ExtendedKalmanFilter(f, h, np.eye(2) * 1e-3, np.eye(2) * 1e-2, [0.5, 0.2],
                                   np.eye(2) * 0.1, F_jacobian=F, H_jacobian=Hj)
        for z in ([1.2, 0.3], [1.3, 0.35], [1.25, 0.5], [1.4, 0.45]):
            ekf.predict(None)
            ekf.correct(z)
        runs.append((ekf.x.copy(), ekf.P.copy()))
    np.testing.assert_array_equal(runs[0][0], runs[1][0])
    np.testing.assert_array_equal(runs[0][1], runs[1][1])
