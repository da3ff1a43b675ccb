"""Estimation: robotik's Kalman filters next to filterpy's.

- one predict + correct of a 4-state, 2-measurement filter (target: no slower than filterpy);
- 1000 independent filters stepped as one batch, against 1000 filterpy filters in a loop
  (target: at least 20x the throughput);
- the EKF localisation step of issue 19 (unicycle, 4 range-bearing landmarks, predict +
  correct, bearing residual wrapped) against filterpy's ``ExtendedKalmanFilter`` with the same
  models (target: at least 1.5x), with its scaling over 10, 100 and 1000 filter steps;
- for information: the pure functions on the batch, and one UKF localisation step.
"""

from __future__ import annotations

import numpy as np
from filterpy.kalman import ExtendedKalmanFilter as FilterpyEKF
from filterpy.kalman import KalmanFilter as FilterpyKF
from filterpy.kalman import MerweScaledSigmaPoints
from filterpy.kalman import UnscentedKalmanFilter as FilterpyUKF

from benchmarks._harness import Case
from robotik.estimation import (
    ExtendedKalmanFilter,
    KalmanFilter,
    UnscentedKalmanFilter,
    bearing_residual,
    kf_correct,
    kf_predict,
    white_noise_acceleration,
)
from robotik.vehicles import Unicycle, range_bearing, range_bearing_jacobian

DT = 0.1


def _cv_model() -> tuple[np.ndarray, ...]:
    # planar constant velocity, state (x, vx, y, vy), position measured
    A = np.kron(np.eye(2), np.array([[1.0, DT], [0.0, 1.0]]))
    H = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]])
    Q = white_noise_acceleration(DT, 0.5, 2, block_size=2)
    R = np.diag([0.04, 0.04])
    return A, H, Q, R


def _filterpy_kf(A, H, Q, R) -> FilterpyKF:
    f = FilterpyKF(dim_x=4, dim_z=2)
    f.F, f.H, f.Q, f.R = A, H, Q, R
    f.x = np.zeros(4)
    f.P = np.eye(4)
    return f


def make_cases(quick: bool) -> list[Case]:
    A, H, Q, R = _cv_model()
    rng = np.random.default_rng(0)
    z = np.array([0.3, -0.2])

    ours = KalmanFilter(A, H, Q, R, np.zeros(4), np.eye(4))
    ref = _filterpy_kf(A, H, Q, R)

    def one_ours() -> None:
        ours.predict()
        ours.correct(z)
        ours.history.clear()  # keep the record from growing over millions of timing loops

    def one_ref() -> None:
        ref.predict()
        ref.update(z)

    n = 200 if quick else 1000
    zb = rng.normal(size=(n, 2))
    batch = KalmanFilter(A, H, Q, R, np.zeros((n, 4)), np.eye(4))
    refs = [_filterpy_kf(A, H, Q, R) for _ in range(n)]

    def batch_ours() -> None:
        batch.predict()
        batch.correct(zb)
        batch.history.clear()

    def batch_ref() -> None:
        for f, zi in zip(refs, zb, strict=True):
            f.predict()
            f.update(zi)

    state = {"x": np.zeros((n, 4)), "P": np.broadcast_to(np.eye(4), (n, 4, 4)).copy()}

    def batch_pure() -> None:
        x, P = kf_predict(state["x"], state["P"], A, Q)
        c = kf_correct(x, P, zb, H, R)
        state["x"], state["P"] = c.x, c.P

    # EKF / UKF localisation: unicycle, 4 range-bearing landmarks
    robot = Unicycle()
    marks = np.array([[5.0, 5.0], [-5.0, 5.0], [-5.0, -5.0], [6.0, -4.0]])
    u = np.array([1.0, 0.3])

    def h(x):
        return range_bearing(x[..., None, :], marks).reshape(*x.shape[:-1], 8)

    def H_jac(x):
        return range_bearing_jacobian(x[..., None, :], marks).reshape(*x.shape[:-1], 8, 3)

    Qv, Rv = np.diag([1e-3, 1e-3, 1e-4]), np.diag([0.01, 1e-3] * 4)
    x0, P0 = np.array([0.0, 0.0, 0.1]), np.diag([0.1, 0.1, 0.05])
    zl = h(x0)
    ekf = ExtendedKalmanFilter(lambda x, u: robot.step(x, u, DT), h, Qv, Rv, x0, P0,
                               F_jacobian=lambda x, u: robot.jacobian_state(x, u, DT),
                               H_jacobian=H_jac, residual=bearing_residual)

    class RefEKF(FilterpyEKF):
        def predict_x(self, u=0):
            self.x = robot.step(self.x, u, DT)

    ref_ekf = RefEKF(dim_x=3, dim_z=8)
    ref_ekf.x, ref_ekf.P, ref_ekf.Q, ref_ekf.R = x0.copy(), P0.copy(), Qv, Rv

    # both filters step on and on (a fixed measurement keeps them near x0)
    def ekf_ours() -> None:
        ekf.predict(u)
        ekf.correct(zl)
        ekf.history.clear()

    def ekf_steps(steps: int):
        def run() -> None:
            for _ in range(steps):
                ekf_ours()
        return run

    def ekf_ref() -> None:
        ref_ekf.F = robot.jacobian_state(ref_ekf.x, u, DT)
        ref_ekf.predict(u=u)
        ref_ekf.update(zl, HJacobian=H_jac, Hx=h, residual=bearing_residual)

    ukf = UnscentedKalmanFilter(lambda x, u: robot.step(x, u, DT), h, Qv, Rv, x0, P0,
                                alpha=0.3, beta=2.0, kappa=0.0, residual=bearing_residual,
                                vectorized=True)
    ref_ukf = FilterpyUKF(dim_x=3, dim_z=8, dt=DT, fx=lambda x, dt: robot.step(x, u, dt),
                          hx=h, points=MerweScaledSigmaPoints(3, 0.3, 2.0, 0.0),
                          residual_z=bearing_residual)
    ref_ukf.Q, ref_ukf.R = Qv, Rv

    def ukf_ours() -> None:
        ukf.predict(u)
        ukf.correct(zl)
        ukf.history.clear()

    ref_ukf.x, ref_ukf.P = x0.copy(), P0.copy()

    def ukf_ref() -> None:
        ref_ukf.predict()
        ref_ukf.update(zl)

    return [
        Case("EKF localisation step, 4 landmarks", ekf_ours, ekf_ref,
             reference_name="filterpy", target=1.5, note="analytic Jacobians",
             scaling=ekf_steps, sizes=(10, 100, 1000), size_unit="steps"),
        Case("KF predict+correct, 4 states, 2 measurements", one_ours, one_ref,
             reference_name="filterpy", target=1.0),
        Case(f"KF {n} filters as one batch (KalmanFilter)", batch_ours, batch_ref,
             reference_name=f"filterpy x{n} loop", target=20.0, per=n),
        Case(f"KF {n} filters, pure kf_predict/kf_correct (validated)", batch_pure, batch_ref,
             reference_name=f"filterpy x{n} loop", per=n,
             note="checks P, Q, R every call (eigvalsh)"),
        Case("UKF localisation step, 4 landmarks", ukf_ours, ukf_ref,
             reference_name="filterpy", note="vectorized f and h"),
    ]
