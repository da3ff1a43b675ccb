"""Kalman filter: the reference solution."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["correct", "predict", "tune_constant_velocity"]


def predict(x: ArrayLike, P: ArrayLike, A: ArrayLike, B: ArrayLike, u: ArrayLike,
            Q: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Exercise 1: x = A x + B u, P = A P A^T + Q.

    >>> x, P = predict([0.0, 1.0], np.eye(2), [[1, 1], [0, 1]], [[0], [1]], [0.5], 0.1 * np.eye(2))
    >>> x, P
    (array([1. , 1.5]), array([[2.1, 1. ],
           [1. , 1.1]]))
    """
    A_, P_ = np.asarray(A, dtype=np.float64), np.asarray(P, dtype=np.float64)
    x_new = A_ @ np.asarray(x, dtype=np.float64) + np.asarray(B, dtype=np.float64) @ np.asarray(
        u, dtype=np.float64)
    return x_new, A_ @ P_ @ A_.T + np.asarray(Q, dtype=np.float64)


def correct(x: ArrayLike, P: ArrayLike, z: ArrayLike, H: ArrayLike,
            R: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Exercise 2: K = P H^T (H P H^T + R)^-1, x += K (z - H x), P = (I - K H) P.

    >>> correct([0.0], [[1.0]], [2.0], [[1.0]], [[1.0]])      # equal trust: halfway
    (array([1.]), array([[0.5]]))
    """
    x_, P_ = np.asarray(x, dtype=np.float64), np.asarray(P, dtype=np.float64)
    H_, R_ = np.asarray(H, dtype=np.float64), np.asarray(R, dtype=np.float64)
    S = H_ @ P_ @ H_.T + R_
    K = np.linalg.solve(S, H_ @ P_).T            # = P H^T S^-1 (S and P are symmetric)
    x_new = x_ + K @ (np.asarray(z, dtype=np.float64) - H_ @ x_)
    return x_new, (np.eye(len(x_)) - K @ H_) @ P_


def tune_constant_velocity(dt: float, sigma_acceleration: float,
                           sigma_position: float) -> tuple[NDArray[np.float64],
                                                           NDArray[np.float64]]:
    """Exercise 3: Q = G sigma_a^2 G^T with G = [dt^2 / 2, dt], R = [[sigma_p^2]].

    The acceleration enters the state through G (the sheet's Q = B E{w w^T} B^T); R is the
    variance of the sensor, the square of its standard deviation.

    >>> Q, R = tune_constant_velocity(1.0, 1.0, 0.5)
    >>> Q, R
    (array([[0.25, 0.5 ],
           [0.5 , 1.  ]]), array([[0.25]]))
    """
    G = np.array([dt * dt / 2.0, dt])
    return sigma_acceleration**2 * np.outer(G, G), np.array([[sigma_position**2]])
