"""Edge cases of robotik.transforms: the tolerance argument itself, near the rigid limit."""

from __future__ import annotations

import numpy as np
import pytest

import robotik.transforms as tf

T1 = tf.trans_x(1.0) @ tf.rot_z(0.3)
CALLS = {
    "check_transform": lambda T, atol: tf.check_transform(T, atol=atol),
    "invert_transform": lambda T, atol: tf.invert_transform(T, atol=atol),
    "compose": lambda T, atol: tf.compose(T, T, atol=atol),
    "apply_transform": lambda T, atol: tf.apply_transform(T, [1.0, 2.0, 3.0], atol=atol),
    "transform_from": lambda T, atol: tf.transform_from(T[..., :3, :3], T[..., :3, 3],
                                                        atol=atol),
}


@pytest.mark.parametrize("call", sorted(CALLS))
@pytest.mark.parametrize("atol", [float("nan"), -1e-9, -1.0])
@pytest.mark.parametrize("batch", [False, True])
def test_nan_or_negative_atol_is_named_not_blamed_on_the_bottom_row(call, atol, batch):
    # before: "Expected T with bottom row (0, 0, 0, 1), got [0. 0. 0. 1.]" for a rigid T
    T = np.stack([T1, T1]) if batch else T1
    with pytest.raises(ValueError, match=r"^Expected atol to be a tolerance >= 0, got "):
        CALLS[call](T, atol)


def test_compose_without_factors_checks_atol_too():
    with pytest.raises(ValueError, match="atol"):
        tf.compose(atol=float("nan"))
    np.testing.assert_array_equal(tf.compose(), np.eye(4))


def test_zero_and_infinite_atol_are_tolerances():
    exact = np.eye(4)
    assert tf.check_transform(exact, atol=0.0) is not None
    np.testing.assert_array_equal(tf.invert_transform(exact, atol=0.0), np.eye(4))
    T = T1.copy()
    T[0, 0] += 0.5  # far from rigid: accepted only by an infinite tolerance, not repaired
    np.testing.assert_array_equal(tf.check_transform(T, atol=np.inf), T)
    with pytest.raises(ValueError, match="rotation matrix"):
        tf.check_transform(T, atol=0.1)


@pytest.mark.parametrize("shape", [(), (2,), (3, 1)])
def test_near_rigid_limit_accepted_as_is_and_single_equals_batch(shape):
    # max |R R^T - I| just below / above the tolerance: same verdict single and batched,
    # and an accepted transform is returned unchanged (nothing is projected)
    base = tf.rot_z(0.4) @ tf.rot_x(-1.1)
    for eps, ok in [(0.4e-9, True), (0.6e-9, False), (2e-9, False)]:
        T = base.copy()
        T[:3, :3] *= 1.0 + eps  # R R^T - I = ((1 + eps)^2 - 1) I, about 2 eps
        err = abs(T[:3, :3] @ T[:3, :3].T - np.eye(3)).max()
        assert bool(err <= 1e-9) is ok
        Tb = np.broadcast_to(T, (*shape, 4, 4))
        if ok:
            np.testing.assert_array_equal(tf.check_transform(Tb), Tb)
            np.testing.assert_array_equal(tf.check_pose(Tb), Tb)
        else:
            with pytest.raises(ValueError, match="rotation matrix"):
                tf.check_transform(Tb)
            np.testing.assert_array_equal(tf.check_pose(Tb), Tb)  # within 1e-6
