"""The fast forward-kinematics kernel against the reference chain_frames."""

from __future__ import annotations

import numpy as np
import pytest

from robotik.kinematics import Chain, chain_frames, forward_kinematics, link_frames
from robotik.models import irb1100, planar, puma560, scara, ur3, ur5, ur10
from robotik.robots import SerialRobot

MODELS = [irb1100, ur5, ur3, ur10, puma560, scara, lambda: planar([0.4, 0.3, 0.2])]


def random_chain(rng, n, *, general_axes=True):
    """A chain with random placements, random unit axes and mixed joint types."""
    placements = []
    for _ in range(n):
        A = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        if np.linalg.det(A) < 0:
            A[:, 0] *= -1
        P = np.eye(4)
        P[:3, :3], P[:3, 3] = A, rng.normal(size=3)
        placements.append(P)
    if general_axes:
        axes = rng.normal(size=(n, 3))
        axes[0] = [0, 0, -1]
        axes[1 % n] = [1, 0, 0]
        axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    else:
        axes = np.tile([0, 0, 1.0], (n, 1))
    flange = np.eye(4)
    flange[:3, 3] = rng.normal(size=3)
    return Chain(placements=placements, axes=axes, prismatic=rng.random(n) < 0.3,
                 offsets=rng.normal(size=n), flange=flange, base=placements[0],
                 tool=placements[-1])


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("shape", [(), (1,), (3, 1, 2)])
def test_models_agree_with_reference(model, shape, rng):
    r = model()
    q = rng.uniform(-3, 3, (*shape, r.n_joints))
    F = r.link_frames(q)
    assert F.shape == (*shape, r.n_joints + 2, 4, 4)
    np.testing.assert_allclose(F, chain_frames(r.chain, q), atol=1e-13)
    np.testing.assert_allclose(r.forward_kinematics(q), F[..., -1, :, :], atol=1e-15)


@pytest.mark.parametrize("n", [1, 2, 7])
def test_general_axes_and_prismatic_joints(n, rng):
    c = random_chain(rng, n)
    q = rng.uniform(-3, 3, (20, n))
    np.testing.assert_allclose(link_frames(c, q), chain_frames(c, q), atol=1e-12)
    np.testing.assert_allclose(forward_kinematics(c, q), chain_frames(c, q)[:, -1], atol=1e-12)


def test_batch_equals_loop(rng):
    r = ur5()
    q = rng.uniform(-3, 3, (3, 1, 2, 6))
    batch = r.forward_kinematics(q)
    frames = r.link_frames(q)
    for idx in np.ndindex(q.shape[:-1]):
        np.testing.assert_array_equal(batch[idx], r.forward_kinematics(q[idx]))
        np.testing.assert_allclose(frames[idx], r.link_frames(q[idx]), atol=1e-15)


def test_empty_batch_and_list_input():
    r = planar([1.0, 1.0])
    assert r.forward_kinematics(np.zeros((0, 2))).shape == (0, 4, 4)
    np.testing.assert_allclose(r.forward_kinematics([0, 0])[:3, 3], [2, 0, 0])


@pytest.mark.parametrize("shape", [(6,), (1, 6), (4, 6), (2, 1, 6)])
def test_input_is_not_modified(shape, rng):
    r = irb1100()  # has joint offsets
    q = rng.uniform(-1, 1, shape)
    copy = q.copy()
    r.forward_kinematics(q)
    r.link_frames(q)
    np.testing.assert_array_equal(q, copy)


def test_results_are_fresh_arrays():
    r = planar([1.0])
    T = r.forward_kinematics([0.0])
    T[0, 3] = 99.0
    assert r.forward_kinematics([0.0])[0, 3] == 1.0


def test_wrong_q_length_names_q_and_shapes():
    r = irb1100()
    with pytest.raises(ValueError, match=r"Expected q \(joint values\) with shape \(\.\.\., 6\), "
                                         r"got shape \(5,\)"):
        r.forward_kinematics(np.zeros(5))
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 6\), got shape \(2, 7\)"):
        r.link_frames(np.zeros((2, 7)))
    with pytest.raises(ValueError, match="finite"):
        r.forward_kinematics([0, 0, np.nan, 0, 0, 0])


def test_out_of_limits_is_allowed_but_reported():
    r = irb1100()
    q = np.array([0, 0, np.deg2rad(100), 0, 0, 0])
    assert r.forward_kinematics(q).shape == (4, 4)
    assert not r.within_limits(q)
    assert r.within_limits(np.zeros(6))


def test_planar_2r_closed_form(rng):
    l1, l2 = 0.7, 0.4
    r = planar([l1, l2])
    q = rng.uniform(-3, 3, (50, 2))
    p = r.forward_kinematics(q)[..., :3, 3]
    expected = np.stack([l1 * np.cos(q[:, 0]) + l2 * np.cos(q.sum(1)),
                         l1 * np.sin(q[:, 0]) + l2 * np.sin(q.sum(1)), np.zeros(50)], -1)
    np.testing.assert_allclose(p, expected, atol=1e-14)


def test_kernel_accepts_robot_or_chain(rng):
    r = SerialRobot.from_standard_dh(rng.uniform(-1, 1, (3, 4)))
    q = rng.uniform(-1, 1, 3)
    np.testing.assert_array_equal(forward_kinematics(r, q), forward_kinematics(r.chain, q))


def test_generated_code_is_shared_only_between_equal_kinematics(rng):
    r = ur5()
    heavier = r.with_chain(masses=r.chain.masses * 2)  # same kinematics: same code
    assert heavier.chain.kernels.forward is r.chain.kernels.forward
    T = np.eye(4)
    T[2, 3] = 0.1
    tooled = r.with_tool(T)
    assert tooled.chain.kernels.forward is not r.chain.kernels.forward
    q = rng.uniform(-3, 3, 6)
    np.testing.assert_allclose(tooled.forward_kinematics(q), r.forward_kinematics(q) @ T,
                               atol=1e-15)
