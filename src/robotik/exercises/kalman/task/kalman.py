"""Kalman filter: prediction, correction and tuning Q and R.

Fill in the three functions (replace each ``raise NotImplementedError``). States are 1-D
arrays x of shape (n,) (not column vectors), covariances P of shape (n, n). The sheet's
model: x_k = A x_{k-1} + B u_{k-1} + w_k, z_k = H x_k + v_k, with the process noise w
(covariance Q, Prozessrauschen) and the measurement noise v (covariance R, Messrauschen).

1. *Prediction (Prädiktion).* ``predict(x, P, A, B, u, Q)``: the prior
   x = A x + B u and P = A P A^T + Q, returned as the tuple (x, P).
2. *Correction (Korrektur).* ``correct(x, P, z, H, R)``: K = P H^T (H P H^T + R)^-1,
   x = x + K (z - H x), P = (I - K H) P, returned as the tuple (x, P).
3. *Tuning.* ``tune_constant_velocity(dt, sigma_acceleration, sigma_position)``: the Q and R
   (as the tuple (Q, R)) for a 1-D constant-velocity model, state (position, velocity),
   A = [[1, dt], [0, 1]], H = [[1, 0]]: the true acceleration is white noise held over each
   step with standard deviation sigma_acceleration (m/s^2), the sensor measures the
   position with standard deviation sigma_position (m). The grader runs your filter in
   Monte Carlo and checks that its covariance matches its actual errors (NEES test).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["correct", "predict", "tune_constant_velocity"]


def predict(x: ArrayLike, P: ArrayLike, A: ArrayLike, B: ArrayLike, u: ArrayLike,
            Q: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Exercise 1: the predicted state (n,) and covariance (n, n)."""
    raise NotImplementedError("your turn: exercise 1, predict")


def correct(x: ArrayLike, P: ArrayLike, z: ArrayLike, H: ArrayLike,
            R: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Exercise 2: the corrected state (n,) and covariance (n, n) after the measurement z."""
    raise NotImplementedError("your turn: exercise 2, correct")


def tune_constant_velocity(dt: float, sigma_acceleration: float,
                           sigma_position: float) -> tuple[NDArray[np.float64],
                                                           NDArray[np.float64]]:
    """Exercise 3: the process noise Q (2, 2) and the measurement noise R (1, 1)."""
    raise NotImplementedError("your turn: exercise 3, tune_constant_velocity")
