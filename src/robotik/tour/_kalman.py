"""Tour chapter "kalman": a Kalman filter on a noisy track, with RMS errors."""

from __future__ import annotations

from typing import Any

import numpy as np

from robotik.estimation import (
    KalmanFilter,
    consistency_bounds,
    lowpass,
    measure_lag,
    measurement_noise,
    nees,
    rts_smoother,
    white_noise_acceleration,
)


def _track(rng: np.random.Generator, steps: int, dt: float, sigma_a: float, sigma_z: float,
           x0: np.ndarray, P0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Constant-velocity tracks (steps, runs, 2) and their position measurements.

    Each run's true initial state is drawn from N(x0[i], P0), the prior the filter is given,
    so that the filter's error is consistent with its P from the first step on (a start
    fixed for every run would make the early NEES too small).
    """
    A = np.array([[1.0, dt], [0.0, 1.0]])
    Gamma = np.array([0.5 * dt**2, dt])
    runs = x0.shape[0]
    x = x0 + rng.standard_normal((runs, 2)) @ np.linalg.cholesky(P0).T
    truth, zs = [], []
    for _ in range(steps):
        x = x @ A.T + rng.normal(0.0, sigma_a, (runs, 1)) * Gamma
        truth.append(x)
        zs.append(x[:, :1] + rng.normal(0.0, sigma_z, (runs, 1)))
    return np.array(truth), np.array(zs)


def run(ctx: Any) -> None:
    """Filter a noisy constant-velocity track; print RMS errors, consistency and the lag."""
    rng = np.random.default_rng(2026)
    dt, steps, runs, sigma_a, sigma_z = 0.1, 150, 200, 0.3, 0.5
    A = np.array([[1.0, dt], [0.0, 1.0]])
    H = np.array([[1.0, 0.0]])
    Q = white_noise_acceleration(dt, sigma_a, dim=2)
    R = measurement_noise([sigma_z])

    ctx.heading("Kalman filter: x_k = A x_(k-1) + B u_(k-1) + w_k,  z_k = H x_k + v_k")
    ctx.print("Constant-velocity track, state (position, velocity), position measured at 10 Hz;")
    ctx.print(f"acceleration noise {sigma_a} m/s^2 -> Q = white_noise_acceleration(dt, "
              f"{sigma_a}, 2), sensor {sigma_z} m -> R = diag(std^2).")
    ctx.print("Note (ERRATA): the sheet prints z_k = H x_(k-1); the model is z_k = H x_k.")
    ctx.print(f"{runs} independent tracks are filtered as one batch of filters; each starts at "
              "a draw from the")
    ctx.print("filter's prior x0 = (0 m, 1 m/s), P0 = diag(0.5^2, 0.5^2).")

    # the prior: about 1 m/s, 0.5 m and 0.5 m/s standard deviation; each track starts at a
    # draw from it, so the NEES below tests the filter from the first step on
    x0, P0 = np.tile([0.0, 1.0], (runs, 1)), np.diag([0.25, 0.25])
    truth, zs = _track(rng, steps, dt, sigma_a, sigma_z, x0, P0)
    zs[5::10] = np.nan  # every tenth sample dropped: the correction is skipped
    kf = KalmanFilter(A, H, Q, R, x0=x0, P0=P0)
    result = kf.run(zs)
    smooth = rts_smoother(result, A)

    start = 20  # skip the first 2 s (start-up transient from P0)

    def rms(e: np.ndarray) -> np.ndarray:
        return np.asarray(np.sqrt(np.nanmean(e[start:] ** 2, axis=(0, 1))))

    held = zs[..., 0].copy()  # a low-pass filter needs every sample: hold the last one
    for k in range(1, steps):
        held[k] = np.where(np.isnan(held[k]), held[k - 1], held[k])
    lp = lowpass(held, dt, 0.5)
    ctx.print()
    ctx.print(f"  {'RMS error after 2 s':<28}{'position (m)':>14}{'velocity (m/s)':>16}")
    ctx.print(f"  {'raw measurement':<28}{rms(zs[..., 0] - truth[..., 0]):>14.3f}{'-':>16}")
    ctx.print(f"  {'low-pass 0.5 Hz':<28}{rms(lp - truth[..., 0]):>14.3f}{'-':>16}")
    for name, est in (("Kalman filter", result.x), ("RTS smoother (offline)", smooth.x)):
        e = rms(est - truth)
        ctx.print(f"  {name:<28}{e[0]:>14.3f}{e[1]:>16.3f}")
    predicted = np.sqrt(result.P[-1, 0, 0, 0])
    ctx.print(f"  {'filter says (sqrt diag P)':<28}{predicted:>14.3f}"
              f"{np.sqrt(result.P[-1, 0, 1, 1]):>16.3f}")

    lag_lp = np.median([measure_lag(truth[start:, i, 0], lp[start:, i], dt, max_lag=2.0)
                        for i in range(20)])
    lag_kf = np.median([measure_lag(truth[start:, i, 0], result.x[start:, i, 0], dt,
                                    max_lag=2.0) for i in range(20)])
    ctx.print()
    ctx.print(f"Lag behind the true position: low-pass {lag_lp:.2f} s, Kalman filter "
              f"{lag_kf:.2f} s (median of 20 tracks;")
    ctx.print("  the sheet's remark: a low-pass filter strong enough for noisy signals shifts "
              "the phase).")

    mean_nees = nees(truth, result.x, result.P).mean(axis=1)
    low, high = consistency_bounds(2, runs, 0.95)
    inside = np.mean((mean_nees >= low) & (mean_nees <= high))
    ctx.print(f"Consistency: mean NEES over {runs} runs inside the 95 % band "
              f"[{low:.2f}, {high:.2f}] at {100 * inside:.0f} % of the steps.")
    # the gain does not depend on the measured values: one filter that sees every sample
    # settles to the steady state (the Riccati fixed point); the tracks above, with every
    # tenth sample dropped, never get there (their P grows at each gap)
    steady = KalmanFilter(A, H, Q, R, x0=x0[0], P0=P0).run(
        np.zeros((steps, 1)))
    after_gap = int(np.flatnonzero(np.isnan(zs[:, 0, 0]))[-1]) + 1
    ctx.print(f"Steady-state gain (a measurement every step) K = "
              f"{np.round(steady.K[-1, :, 0], 4).tolist()}; just after a dropped sample "
              f"K = {np.round(result.K[after_gap, 0, :, 0], 4).tolist()}.")

    if ctx.plots_dir is not None:
        from robotik.plotting import plot_filter

        t = dt * np.arange(1, steps + 1)
        art = plot_filter(t, truth[:, 0], result.x[:, 0], result.P[:, 0], z=zs[:, 0],
                          z_index=[0], labels=["position (m)", "velocity (m/s)"])
        art.axes[0].set_title("Kalman filter: estimate and 2-sigma band")
        ctx.save_figure(art.figure, "kalman_track")
