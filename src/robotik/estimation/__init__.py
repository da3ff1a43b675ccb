"""State estimation: Kalman filter, EKF, UKF, tuning and consistency tests.

The formula sheet's chapter Kalman-Filter, in its notation:
:math:`x_k = A x_{k-1} + B u_{k-1} + w_k`, :math:`z_k = H x_k + v_k` (the sheet prints
:math:`H x_{k-1}`; see ERRATA), with noise covariances Q and R, state covariance P and gain K.

- Pure, batched steps: :func:`kf_predict`, :func:`kf_correct` (Joseph form).
- Filters: :class:`KalmanFilter`, :class:`ExtendedKalmanFilter`,
  :class:`UnscentedKalmanFilter` (all with ``predict``, ``correct``, ``run``, ``history``),
  and :func:`rts_smoother` for a finished linear run.
- Tuning: :func:`process_noise_from_inputs`, :func:`measurement_noise`,
  :func:`white_noise_acceleration`; consistency: :func:`nees`, :func:`nis`,
  :func:`consistency_bounds`.
- Angles: :func:`bearing_residual`, :func:`angle_residual`, :func:`bearing_mean`; the vehicle
  models for EKF localisation are in :mod:`robotik.vehicles`.
- The sheet's opening remark (why model-based): :func:`lowpass`, :func:`measure_lag`.

Examples
--------
>>> from robotik.estimation import KalmanFilter, white_noise_acceleration
>>> kf = KalmanFilter(A=[[1, 0.1], [0, 1]], H=[[1, 0]], Q=white_noise_acceleration(0.1, 1.0, 2),
...                   R=[[0.25]], x0=[0, 0], P0=np.eye(2))
>>> run = kf.run(0.1 * np.arange(1, 51))  # a target at 1 m/s, sampled at 10 Hz
>>> round(float(run.x[-1, 1]), 1)  # the estimated speed
1.0
"""

from robotik.estimation._consistency import consistency_bounds, nees, nis
from robotik.estimation._ekf import ExtendedKalmanFilter
from robotik.estimation._history import FilterRun, FilterStep
from robotik.estimation._kalman_filter import KalmanFilter, SmoothedRun, rts_smoother
from robotik.estimation._linear import Correction, Prediction, kf_correct, kf_predict
from robotik.estimation._lowpass import lowpass, measure_lag
from robotik.estimation._residuals import (
    angle_residual,
    bearing_mean,
    bearing_residual,
    numerical_jacobian,
)
from robotik.estimation._tuning import (
    measurement_noise,
    process_noise_from_inputs,
    white_noise_acceleration,
)
from robotik.estimation._ukf import SigmaPoints, UnscentedKalmanFilter, merwe_sigma_points

__all__ = [
    "Correction",
    "ExtendedKalmanFilter",
    "FilterRun",
    "FilterStep",
    "KalmanFilter",
    "Prediction",
    "SigmaPoints",
    "SmoothedRun",
    "UnscentedKalmanFilter",
    "angle_residual",
    "bearing_mean",
    "bearing_residual",
    "consistency_bounds",
    "kf_correct",
    "kf_predict",
    "lowpass",
    "measure_lag",
    "measurement_noise",
    "merwe_sigma_points",
    "nees",
    "nis",
    "numerical_jacobian",
    "process_noise_from_inputs",
    "rts_smoother",
    "white_noise_acceleration",
]
