"""Quaternions against scipy and Pinocchio: Shepperd, canonical sign, algebra, slerp."""

from __future__ import annotations

import re
import warnings

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation, Slerp

import robotik.rotations as rot

SHAPES = [(), (1,), (3, 1, 2)]


def random_quaternions(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    q = rng.normal(size=(*shape, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def near_pi_matrices(rng: np.random.Generator, n: int) -> np.ndarray:
    """Rotations by pi and within 1e-9 of pi about random axes (w -> 0)."""
    axes = rng.normal(size=(n, 3))
    angles = np.where(np.arange(n) % 2 == 0, np.pi, np.pi - 1e-9)
    return rot.matrix_from_axis_angle(axes, angles)


def test_quaternion_from_matrix_matches_scipy_and_pinocchio(rng) -> None:
    R = np.concatenate([Rotation.random(300, rng=rng).as_matrix(), near_pi_matrices(rng, 50),
                        rot.rot_x([0.0, np.pi]), rot.rot_y([np.pi]), rot.rot_z([np.pi])])
    q = rot.quaternion_from_matrix(R)
    ref = Rotation.from_matrix(R).as_quat(canonical=True)
    # scipy's canonical form (w >= 0, ties broken by the first nonzero component) equals
    # robotik's except where w is 0 up to rounding; compare as rotations there.
    same = np.abs(q[:, 0]) > 1e-8
    np.testing.assert_allclose(q[same], rot.quaternion_wxyz_from_xyzw(ref)[same], atol=1e-15)
    np.testing.assert_allclose(rot.matrix_from_quaternion(q), R, atol=2e-15)
    for n in range(0, len(R), 17):
        pq = pin.Quaternion(R[n])
        pq_wxyz = rot.quaternion_wxyz_from_xyzw(pq.coeffs())
        assert min(np.abs(q[n] - pq_wxyz).max(), np.abs(q[n] + pq_wxyz).max()) < 1e-15
        np.testing.assert_allclose(rot.matrix_from_quaternion(q[n]), pq.toRotationMatrix(),
                                   atol=2e-15)


def test_shepperd_branches_are_all_exercised_and_accurate() -> None:
    # Largest of (trace, r11, r22, r33) picks the branch: identity, and pi about x, y, z.
    cases = {
        "w": (np.eye(3), [1.0, 0, 0, 0]),
        "x": (rot.matrix_from_axis_angle([1, 0.1, 0.1], np.pi - 0.1), None),
        "y": (rot.matrix_from_axis_angle([0.1, 1, 0.1], np.pi - 0.1), None),
        "z": (rot.matrix_from_axis_angle([0.1, 0.1, 1], np.pi - 0.1), None),
    }
    for R, expected in cases.values():
        q = rot.quaternion_from_matrix(R)
        np.testing.assert_allclose(np.linalg.norm(q), 1.0, atol=1e-15)
        np.testing.assert_allclose(rot.matrix_from_quaternion(q), R, atol=2e-15)
        if expected is not None:
            np.testing.assert_allclose(q, expected, atol=0)


def test_sheets_formula_fails_near_180_degrees_shepperd_does_not(rng) -> None:
    R = rot.matrix_from_axis_angle(rng.normal(size=3), np.pi - 1e-9)
    with np.errstate(invalid="ignore", divide="ignore"):
        e0 = 0.5 * np.sqrt(1 + np.trace(R))  # 1 + tr R is rounding noise here (~1e-18)
        sheet = np.array([e0, (R[2, 1] - R[1, 2]) / (4 * e0), (R[0, 2] - R[2, 0]) / (4 * e0),
                          (R[1, 0] - R[0, 1]) / (4 * e0)])
    q = rot.quaternion_from_matrix(R)
    # the sheet's quaternion is NaN or far from unit length
    assert not np.all(np.isfinite(sheet)) or abs(np.linalg.norm(sheet) - 1) > 1e-6
    np.testing.assert_allclose(rot.matrix_from_quaternion(q), R, atol=2e-15)


def test_canonical_sign(rng) -> None:
    q = rot.quaternion_from_matrix(Rotation.random(500, rng=rng).as_matrix())
    assert np.all(q[:, 0] >= 0)
    # w == 0 exactly: the first nonzero of (x, y, z) is positive
    for R, expected in [(rot.rot_x(np.pi), [0, 1, 0, 0]), (rot.rot_y(np.pi), [0, 0, 1, 0]),
                        (rot.rot_z(np.pi), [0, 0, 0, 1])]:
        np.testing.assert_allclose(rot.quaternion_from_matrix(np.round(R, 15) + 0.0), expected,
                                   atol=1e-16)
    R = np.array([[-1.0, 0, 0], [0, 0, -1], [0, -1, 0]])  # pi about (0, 1, -1)/sqrt(2)
    q = rot.quaternion_from_matrix(R)
    assert q[0] == 0.0 and q[1] == 0.0 and q[2] > 0 and q[3] < 0
    np.testing.assert_allclose(rot.canonical_quaternion([0.0, 0.0, -0.6, 0.8]), [0, 0, 0.6, -0.8])
    np.testing.assert_allclose(rot.canonical_quaternion([-0.5, 0.5, 0.5, 0.5]),
                               [0.5, -0.5, -0.5, -0.5])


@pytest.mark.parametrize("shape", SHAPES)
def test_batch_equals_loop(shape, rng) -> None:
    q = rot.canonical_quaternion(random_quaternions(rng, shape))
    p = random_quaternions(rng, shape)
    R = rot.matrix_from_quaternion(q)
    q_back = rot.quaternion_from_matrix(R)
    prod = rot.quaternion_multiply(p, q)
    v = rng.normal(size=(*shape, 3))
    rotated = rot.quaternion_rotate(q, v)
    assert R.shape == (*shape, 3, 3) and q_back.shape == (*shape, 4)
    for idx in np.ndindex(*shape):
        np.testing.assert_allclose(R[idx], rot.matrix_from_quaternion(q[idx]), atol=1e-16)
        np.testing.assert_allclose(q_back[idx], rot.quaternion_from_matrix(R[idx]), atol=1e-16)
        np.testing.assert_allclose(prod[idx], rot.quaternion_multiply(p[idx], q[idx]),
                                   atol=1e-16)
        np.testing.assert_allclose(rotated[idx], rot.quaternion_rotate(q[idx], v[idx]),
                                   atol=1e-15)
    np.testing.assert_allclose(q_back, q, atol=1e-15)


def test_large_batch_spans_several_chunks(rng) -> None:
    R = Rotation.random(20_000, rng=rng).as_matrix()
    q = rot.quaternion_from_matrix(R)
    np.testing.assert_allclose(rot.matrix_from_quaternion(q), R, atol=2e-15)
    # a non-unit quaternion in a later chunk is found, too (too long and too short)
    for scale in (1.0 + 1e-6, 1.0 - 1e-6):
        bad = q.copy()
        bad[-3] *= scale
        with pytest.raises(ValueError, match="unit quaternion"):
            rot.matrix_from_quaternion(bad)
    # NaN and inf anywhere are named (the kernel's norm test catches them), without warnings
    for value, word in ((np.nan, "NaN"), (np.inf, "inf"), (-np.inf, "inf")):
        for index in (0, 9000, -1):
            bad = q.copy()
            bad[index, 2] = value
            with warnings.catch_warnings():
                warnings.simplefilter("error")
                with pytest.raises(ValueError, match=f"q with finite entries, got {word}"):
                    rot.matrix_from_quaternion(bad)


def test_hamilton_product_and_group_laws(rng) -> None:
    one, i, j, k = np.eye(4)
    np.testing.assert_array_equal(rot.quaternion_multiply(i, j), k)
    np.testing.assert_array_equal(rot.quaternion_multiply(j, k), i)
    np.testing.assert_array_equal(rot.quaternion_multiply(k, i), j)
    np.testing.assert_array_equal(rot.quaternion_multiply(j, i), -k)
    for u in (i, j, k):
        np.testing.assert_array_equal(rot.quaternion_multiply(u, u), -one)
    p, q, r = (random_quaternions(rng, (20,)) for _ in range(3))
    lhs = rot.quaternion_multiply(rot.quaternion_multiply(p, q), r)
    rhs = rot.quaternion_multiply(p, rot.quaternion_multiply(q, r))
    np.testing.assert_allclose(lhs, rhs, atol=1e-15)
    # p * q corresponds to R(p) @ R(q), and agrees with Pinocchio's product
    np.testing.assert_allclose(rot.matrix_from_quaternion(rot.quaternion_multiply(p, q)),
                               rot.matrix_from_quaternion(p) @ rot.matrix_from_quaternion(q),
                               atol=2e-15)
    for n in range(5):
        pp = pin.Quaternion(*p[n]) * pin.Quaternion(*q[n])
        np.testing.assert_allclose(rot.quaternion_multiply(p[n], q[n]),
                                   rot.quaternion_wxyz_from_xyzw(pp.coeffs()), atol=1e-15)
    # inverse and conjugate
    np.testing.assert_allclose(rot.quaternion_multiply(p, rot.quaternion_conjugate(p)),
                               np.tile(one, (20, 1)), atol=1e-15)
    s = 3.0 * p
    np.testing.assert_allclose(rot.quaternion_multiply(s, rot.quaternion_inverse(s)),
                               np.tile(one, (20, 1)), atol=1e-14)
    np.testing.assert_allclose(rot.quaternion_inverse(p), rot.quaternion_conjugate(p),
                               atol=1e-15)


def test_multiply_broadcasts_one_against_many(rng) -> None:
    p = random_quaternions(rng, ())
    q = random_quaternions(rng, (4, 2))
    out = rot.quaternion_multiply(p, q)
    assert out.shape == (4, 2, 4)
    np.testing.assert_allclose(out[2, 1], rot.quaternion_multiply(p, q[2, 1]), atol=1e-16)


def test_quaternion_rotate_matches_matrix_and_scipy(rng) -> None:
    q = random_quaternions(rng, (50,))
    v = rng.normal(size=(50, 3))
    expected = np.einsum("nij,nj->ni", rot.matrix_from_quaternion(q), v)
    np.testing.assert_allclose(rot.quaternion_rotate(q, v), expected, atol=1e-14)
    np.testing.assert_allclose(
        rot.quaternion_rotate(q, v),
        Rotation.from_quat(rot.quaternion_xyzw_from_wxyz(q)).apply(v), atol=1e-14)
    # one quaternion, many vectors
    np.testing.assert_allclose(rot.quaternion_rotate(q[0], v), v @ rot.matrix_from_quaternion(
        q[0]).T, atol=1e-14)
    # one quaternion, one vector (the plain-float path)
    for n in range(5):
        np.testing.assert_allclose(rot.quaternion_rotate(q[n], v[n]), expected[n], atol=1e-14)


def test_axis_angle_conversions(rng) -> None:
    axes = rng.normal(size=(100, 3))
    angles = np.concatenate([rng.uniform(0, np.pi, 96), [0.0, 1e-10, np.pi - 1e-9, np.pi]])
    q = rot.quaternion_from_axis_angle(axes, angles)
    np.testing.assert_allclose(rot.matrix_from_quaternion(q),
                               rot.matrix_from_axis_angle(axes, angles), atol=2e-15)
    axis, theta = rot.axis_angle_from_quaternion(q)
    np.testing.assert_allclose(theta, angles, atol=1e-12)
    unit = axes / np.linalg.norm(axes, axis=1, keepdims=True)
    np.testing.assert_allclose(axis[1:96], unit[1:96], atol=1e-12)
    np.testing.assert_array_equal(axis[96], [0.0, 0.0, 1.0])
    # angles above pi come back as the equivalent rotation with angle in [0, pi]
    q = rot.quaternion_from_axis_angle([0, 0, 1], 1.5 * np.pi)
    assert q[0] >= 0
    axis, theta = rot.axis_angle_from_quaternion(q)
    np.testing.assert_allclose(axis, [0, 0, -1], atol=1e-15)
    assert theta == pytest.approx(0.5 * np.pi)
    # -q is the same rotation
    a1, t1 = rot.axis_angle_from_quaternion(-q)
    np.testing.assert_allclose(a1, axis, atol=1e-16)
    assert t1 == theta
    # single items at angle 0 and exactly pi (w == 0: first nonzero of the axis positive)
    for q0 in ([1.0, 0, 0, 0], [-1.0, 0, 0, 0]):
        axis, theta = rot.axis_angle_from_quaternion(q0)
        np.testing.assert_array_equal(axis, [0.0, 0.0, 1.0])
        assert theta == 0.0
    axis, theta = rot.axis_angle_from_quaternion([0.0, 0.0, -0.6, 0.8])
    np.testing.assert_allclose(axis, [0.0, 0.6, -0.8], atol=1e-16)
    assert theta == pytest.approx(np.pi, abs=1e-15)


def test_quaternion_from_axis_angle_normalizes_the_axis_and_rejects_zero(rng) -> None:
    axes = rng.normal(size=(6, 3))
    unit = axes / np.linalg.norm(axes, axis=1, keepdims=True)
    np.testing.assert_allclose(rot.quaternion_from_axis_angle(3.0 * axes, 0.8),
                               rot.quaternion_from_axis_angle(unit, 0.8), atol=1e-16)
    for n in range(6):
        np.testing.assert_allclose(rot.quaternion_from_axis_angle(0.1 * axes[n], 0.8),
                                   rot.quaternion_from_axis_angle(unit[n], 0.8), atol=1e-16)
    for bad in ([0.0, 0.0, 0.0], np.zeros((2, 3))):
        with pytest.raises(ValueError, match="axis with nonzero length"):
            rot.quaternion_from_axis_angle(bad, 0.3)
    with pytest.raises(ValueError, match="angle with finite entries"):
        rot.quaternion_from_axis_angle([1.0, 0, 0], np.nan)
    msg = "Expected axis (..., 3) and angle (...) with broadcastable shapes, got (2, 3) and (3,)"
    with pytest.raises(ValueError, match=re.escape(msg)):
        rot.quaternion_from_axis_angle(np.ones((2, 3)), np.ones(3))


def test_slerp_matches_scipy_and_takes_the_short_way(rng) -> None:
    q0, q1 = random_quaternions(rng, (2,))
    t = np.linspace(0, 1, 11)
    ours = rot.quaternion_slerp(q0, q1, t)
    assert ours.shape == (11, 4)
    key = Rotation.from_quat(rot.quaternion_xyzw_from_wxyz(np.stack([q0, q1])))
    ref = Slerp([0, 1], key)(t).as_quat(canonical=True)
    np.testing.assert_allclose(ours, rot.quaternion_wxyz_from_xyzw(ref), atol=1e-14)
    # endpoints, and the same result for -q1 (shortest path)
    np.testing.assert_allclose(rot.matrix_from_quaternion(ours[0]),
                               rot.matrix_from_quaternion(q0), atol=1e-15)
    np.testing.assert_allclose(rot.matrix_from_quaternion(ours[-1]),
                               rot.matrix_from_quaternion(q1), atol=1e-15)
    np.testing.assert_allclose(rot.quaternion_slerp(q0, -q1, t), ours, atol=1e-15)
    # constant angular speed: equal steps have equal angles
    steps = [rot.axis_angle_from_quaternion(rot.quaternion_multiply(
        rot.quaternion_conjugate(ours[n]), ours[n + 1]))[1] for n in range(10)]
    np.testing.assert_allclose(steps, steps[0], atol=1e-12)


def test_slerp_of_nearly_equal_quaternions_and_batches(rng) -> None:
    q0 = random_quaternions(rng, (5,))
    q1 = rot.normalize_quaternion(q0 + 1e-9)
    out = rot.quaternion_slerp(q0, q1, 0.5)
    assert out.shape == (5, 4)
    np.testing.assert_allclose(np.linalg.norm(out, axis=1), 1.0, atol=1e-15)
    np.testing.assert_allclose(rot.matrix_from_quaternion(out),
                               rot.matrix_from_quaternion(q0), atol=1e-8)
    t = rng.uniform(0, 1, (3, 5))
    out = rot.quaternion_slerp(q0, random_quaternions(rng, (5,)), t)
    assert out.shape == (3, 5, 4)


def test_converters_round_trip_and_match_pinocchio() -> None:
    q = np.array([0.5, 0.5, -0.5, 0.5])
    xyzw = rot.quaternion_xyzw_from_wxyz(q)
    np.testing.assert_array_equal(xyzw, [0.5, -0.5, 0.5, 0.5])
    np.testing.assert_array_equal(rot.quaternion_wxyz_from_xyzw(xyzw), q)
    np.testing.assert_allclose(pin.Quaternion(*q).coeffs(), xyzw)


def test_normalize_quaternion() -> None:
    np.testing.assert_allclose(rot.normalize_quaternion([0.0, 3.0, 0.0, 4.0]), [0, 0.6, 0, 0.8])
    np.testing.assert_allclose(rot.normalize_quaternion([[-2.0, 0, 0, 0]]), [[-1.0, 0, 0, 0]])


def test_bad_quaternions_are_rejected() -> None:
    with pytest.raises(ValueError, match="nonzero norm, got norm 0"):
        rot.matrix_from_quaternion([0.0, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="nonzero norm"):
        rot.normalize_quaternion(np.zeros((2, 4)))
    with pytest.raises(ValueError, match="nonzero norm"):
        rot.quaternion_inverse([0.0, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"unit quaternion .*got norm 2; normalize_quaternion"):
        rot.matrix_from_quaternion([2.0, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="unit quaternion"):
        rot.matrix_from_quaternion(np.array([[1.0, 0, 0, 0]] * 3 + [[1.0, 1.0, 0, 0]]))
    msg = "Expected q (quaternion (w, x, y, z)) with shape (..., 4), got shape (3,)"
    with pytest.raises(ValueError, match=re.escape(msg)):
        rot.matrix_from_quaternion([1.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="q with finite entries, got NaN"):
        rot.quaternion_rotate([np.nan, 0, 0, 0], [1.0, 0, 0])
    with pytest.raises(ValueError, match="q0 to be a unit quaternion"):
        rot.quaternion_slerp([1.0, 1.0, 0, 0], [1.0, 0, 0, 0], 0.5)
    with pytest.raises(ValueError, match="broadcastable"):
        rot.quaternion_multiply(np.ones((2, 4)), np.ones((3, 4)))
    with pytest.raises(ValueError, match="rotation matrix"):
        rot.quaternion_from_matrix(np.diag([-1.0, -1.0, -1.0]))


@given(w=st.floats(-1, 1), x=st.floats(-1, 1), y=st.floats(-1, 1), z=st.floats(-1, 1))
def test_property_quaternion_round_trip(w, x, y, z) -> None:
    q = np.array([w, x, y, z])
    if np.linalg.norm(q) < 1e-3:
        q = np.array([0.0, 0.0, 0.0, 1.0])
    q = rot.normalize_quaternion(q)
    R = rot.matrix_from_quaternion(q)
    back = rot.quaternion_from_matrix(R)
    np.testing.assert_allclose(rot.matrix_from_quaternion(back), R, atol=2e-15)
    assert min(np.abs(back - q).max(), np.abs(back + q).max()) < 1e-14
    assert back[0] >= 0


@given(x=st.floats(-1, 1), y=st.floats(-1, 1), z=st.floats(-1, 1),
       angle=st.one_of(st.floats(0, np.pi), st.sampled_from([0.0, 1e-12, np.pi - 1e-9, np.pi])))
def test_property_axis_angle_quaternion_round_trip(x, y, z, angle) -> None:
    axis = np.array([x, y, z])
    if np.linalg.norm(axis) < 1e-3:
        axis = np.array([0.0, 0.0, 1.0])
    q = rot.quaternion_from_axis_angle(axis, angle)  # the plain-float path
    np.testing.assert_allclose(q, rot.quaternion_from_axis_angle(axis[None], [angle])[0],
                               atol=1e-16)
    assert q[0] >= 0
    np.testing.assert_allclose(rot.matrix_from_quaternion(q),
                               rot.matrix_from_axis_angle(axis, angle), atol=2e-15)
    k, theta = rot.axis_angle_from_quaternion(q)
    assert abs(theta - angle) < 1e-12
    np.testing.assert_allclose(rot.matrix_from_axis_angle(k, theta),
                               rot.matrix_from_quaternion(q), atol=2e-15)
    v = np.array([0.3, -0.2, 0.9])
    np.testing.assert_allclose(rot.quaternion_rotate(q, v), rot.matrix_from_quaternion(q) @ v,
                               atol=1e-15)


def test_quaternion_from_a_loosely_orthonormal_matrix_is_unit(rng) -> None:
    # accepted with atol=1e-3, a matrix orthonormal to 4e-4 gave a quaternion with a norm off
    # by 4.7e-5 (documented as unit; matrix_from_quaternion then refused it)
    R = rot.matrix_from_quaternion(rot.normalize_quaternion(rng.normal(size=(50, 4))))
    noisy = R + rng.uniform(-1e-4, 1e-4, size=R.shape)
    for M in (noisy, noisy[0]):  # a batch and one matrix
        q = rot.quaternion_from_matrix(M, atol=1e-3)
        np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, rtol=0, atol=4e-16)
        np.testing.assert_allclose(rot.matrix_from_quaternion(q), M, atol=3e-3)
        assert np.all(q[..., 0] >= 0.0)
    # the default atol: as before, a unit quaternion of each rotation to rounding
    np.testing.assert_allclose(np.linalg.norm(rot.quaternion_from_matrix(R), axis=-1), 1.0,
                               rtol=0, atol=4e-16)
