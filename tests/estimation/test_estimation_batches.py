"""Empty and one-item batches across the public API of estimation, vehicles and mobile.

Every batched function accepts a leading batch of size 0 and returns empty arrays of the
right shape, and a batch of one item equals the single call.
"""

from __future__ import annotations

import numpy as np
import pytest

from robotik.estimation import (
    ExtendedKalmanFilter,
    KalmanFilter,
    UnscentedKalmanFilter,
    angle_residual,
    bearing_mean,
    bearing_residual,
    kf_correct,
    kf_predict,
    measurement_noise,
    merwe_sigma_points,
    nees,
    nis,
    numerical_jacobian,
    process_noise_from_inputs,
    rts_smoother,
)
from robotik.mobile import OccupancyGrid, arc_poses
from robotik.vehicles import (
    Bicycle,
    DifferentialDrive,
    Unicycle,
    range_bearing,
    range_bearing_jacobian,
    wrap_angle,
)

A = np.array([[1.0, 0.1], [0.0, 1.0]])
H = np.array([[1.0, 0.0]])
Q = 0.01 * np.eye(2)
R = np.array([[0.5]])
GRID = OccupancyGrid(np.eye(6, dtype=bool)[::-1] | np.eye(6, k=2, dtype=bool))
MODELS = {"unicycle": Unicycle(), "diffdrive": DifferentialDrive(0.1, 0.3),
          "bicycle": Bicycle(2.0, 0.5)}


def vec(batch, n, seed):
    return np.random.default_rng(seed).normal(size=(*batch, n))


def spd(batch, n, seed):
    G = np.random.default_rng(seed).normal(size=(*batch, n, n))
    return G @ G.swapaxes(-1, -2) + np.eye(n)


def kalman(batch):
    kf = KalmanFilter(A, H, Q, R, vec(batch, 2, 1), spd(batch, 2, 2))
    kf.predict()
    kf.correct(vec(batch, 1, 3))
    run = kf.run(vec((3, *batch), 1, 4))
    per_filter = [np.moveaxis(a, 0, len(batch))  # time first -> after the batch axes
                  for a in (run.x, run.P, run.y, rts_smoother(run, A).x)]
    return (kf.x, kf.P, kf.K, *per_filter)


def extended(batch):
    ekf = ExtendedKalmanFilter(lambda x, u: x + np.sin(x), lambda x: x[..., :1] ** 2, Q, R,
                               vec(batch, 2, 1), spd(batch, 2, 2))
    ekf.predict()
    c = ekf.correct(vec(batch, 1, 3))
    return (c.x, c.P, c.K, c.y, c.S)


def unscented(vectorized):
    def run(batch):
        ukf = UnscentedKalmanFilter(lambda x, u: x + np.sin(x), lambda x: x[..., :1] ** 2, Q,
                                    R, vec(batch, 2, 1), spd(batch, 2, 2), alpha=0.5,
                                    beta=2.0, kappa=0.0, vectorized=vectorized)
        ukf.predict()
        c = ukf.correct(vec(batch, 1, 3))
        return (c.x, c.P, c.K, c.y, c.S)
    return run


def model_method(model, method, batched_dt=False):
    def run(batch):
        state, control = vec(batch, 3, 1), 0.3 * vec(batch, 2, 2)
        dt = np.full(batch, 0.1) if batched_dt else 0.1
        if batched_dt:  # one pose and control, a batch of time steps
            state, control = vec((), 3, 1), 0.3 * vec((), 2, 2)
        return (getattr(MODELS[model], method)(state, control, dt),)
    return run


def single_model_method(model, method):
    return lambda: (getattr(MODELS[model], method)(vec((), 3, 1), 0.3 * vec((), 2, 2), 0.1),)


# name -> (batched call, single call); the batched call gets the batch shape
CASES = {
    "kf_predict": (lambda b: kf_predict(vec(b, 2, 1), spd(b, 2, 2), A, Q),
                   lambda: kf_predict(vec((), 2, 1), spd((), 2, 2), A, Q)),
    "kf_correct": (lambda b: kf_correct(vec(b, 2, 1), spd(b, 2, 2), vec(b, 1, 3), H, R),
                   lambda: kf_correct(vec((), 2, 1), spd((), 2, 2), vec((), 1, 3), H, R)),
    "KalmanFilter": (kalman, lambda: kalman(())),
    "ExtendedKalmanFilter": (extended, lambda: extended(())),
    "UnscentedKalmanFilter": (unscented(False), lambda: unscented(False)(())),
    "UnscentedKalmanFilter vectorized": (unscented(True), lambda: unscented(True)(())),
    "merwe_sigma_points": (
        lambda b: merwe_sigma_points(vec(b, 2, 1), spd(b, 2, 2), alpha=1.0, beta=2.0,
                                     kappa=0.0).points,
        lambda: merwe_sigma_points(vec((), 2, 1), spd((), 2, 2), alpha=1.0, beta=2.0,
                                   kappa=0.0).points),
    "nees": (lambda b: nees(vec(b, 2, 1), vec(b, 2, 2), spd(b, 2, 3)),
             lambda: nees(vec((), 2, 1), vec((), 2, 2), spd((), 2, 3))),
    "nis": (lambda b: nis(vec(b, 2, 1), spd(b, 2, 3)), lambda: nis(vec((), 2, 1), spd((), 2, 3))),
    "bearing_residual": (lambda b: bearing_residual(vec(b, 4, 1), vec(b, 4, 2)),
                         lambda: bearing_residual(vec((), 4, 1), vec((), 4, 2))),
    "angle_residual": (lambda b: angle_residual(1)(vec(b, 3, 1), vec(b, 3, 2)),
                       lambda: angle_residual(1)(vec((), 3, 1), vec((), 3, 2))),
    "bearing_mean": (lambda b: bearing_mean(vec((*b, 3), 2, 1), [0.2, 0.3, 0.5]),
                     lambda: bearing_mean(vec((3,), 2, 1), [0.2, 0.3, 0.5])),
    "numerical_jacobian": (lambda b: numerical_jacobian(np.sin, vec(b, 2, 1)),
                           lambda: numerical_jacobian(np.sin, vec((), 2, 1))),
    "process_noise_from_inputs": (
        lambda b: process_noise_from_inputs(vec((*b, 2), 1, 1), np.abs(vec(b, 1, 2))),
        lambda: process_noise_from_inputs(vec((2,), 1, 1), np.abs(vec((), 1, 2)))),
    "measurement_noise": (lambda b: measurement_noise(np.abs(vec(b, 2, 1))),
                          lambda: measurement_noise(np.abs(vec((), 2, 1)))),
    "range_bearing": (lambda b: range_bearing(vec(b, 3, 1), vec(b, 2, 2)),
                      lambda: range_bearing(vec((), 3, 1), vec((), 2, 2))),
    "range_bearing_jacobian": (lambda b: range_bearing_jacobian(vec(b, 3, 1), vec(b, 2, 2)),
                               lambda: range_bearing_jacobian(vec((), 3, 1), vec((), 2, 2))),
    "wrap_angle": (lambda b: wrap_angle(10 * vec(b, 1, 1)[..., 0]),
                   lambda: wrap_angle(10 * vec((), 1, 1)[0])),
    "DifferentialDrive.wheel_speeds": (
        lambda b: MODELS["diffdrive"].wheel_speeds(vec(b, 2, 1)),
        lambda: MODELS["diffdrive"].wheel_speeds(vec((), 2, 1))),
    "OccupancyGrid.segment_free": (
        lambda b: GRID.segment_free(2.5 + vec(b, 2, 1), 2.5 + vec(b, 2, 2)),
        lambda: GRID.segment_free(2.5 + vec((), 2, 1), 2.5 + vec((), 2, 2))),
    "OccupancyGrid.contains_cell": (
        lambda b: GRID.contains_cell(np.rint(3 * vec(b, 2, 1)).astype(int)),
        lambda: GRID.contains_cell(np.rint(3 * vec((), 2, 1)).astype(int))),
    "arc_poses": (lambda b: arc_poses(vec(b, 3, 1), vec(b, 1, 2)[..., 0], vec(b, 1, 3)[..., 0]),
                  lambda: arc_poses(vec((), 3, 1), vec((), 1, 2)[0], vec((), 1, 3)[0])),
}
def grid_method(name):
    method = getattr(GRID, name)
    return (lambda b: method(2.5 + vec(b, 2, 1)), lambda: method(2.5 + vec((), 2, 1)))


for _name in ("world_from_grid", "grid_from_world", "cell_from_world", "is_free"):
    CASES[f"OccupancyGrid.{_name}"] = grid_method(_name)
for _model in MODELS:
    for _method in ("step", "jacobian_state", "jacobian_control"):
        CASES[f"{_model}.{_method}"] = (model_method(_model, _method),
                                        single_model_method(_model, _method))
        CASES[f"{_model}.{_method}, batched dt"] = (model_method(_model, _method, True),
                                                    single_model_method(_model, _method))
    CASES[f"{_model}.body_velocity"] = (
        lambda b, m=MODELS[_model]: m.body_velocity(vec(b, 2, 1)),
        lambda m=MODELS[_model]: m.body_velocity(vec((), 2, 1)))


def as_tuple(out):
    return tuple(out) if isinstance(out, tuple) else (out,)


@pytest.mark.parametrize("name", sorted(CASES))
def test_empty_batch_and_batch_of_one(name):
    batched, single = CASES[name]
    one = [np.asarray(a) for a in as_tuple(batched((1,)))]
    ref = [np.asarray(a) for a in as_tuple(single())]
    for got, expect in zip(one, ref, strict=True):
        assert got.shape == (1, *expect.shape)
        # the batch path may order its floating-point sums differently (BLAS on stacks)
        np.testing.assert_allclose(got[0], expect, rtol=1e-13, atol=1e-14)
    for batch in ((0,), (2, 0)):
        empty = [np.asarray(a) for a in as_tuple(batched(batch))]
        for got, expect in zip(empty, ref, strict=True):
            assert got.shape == (*batch, *expect.shape)
            assert got.dtype == expect.dtype
