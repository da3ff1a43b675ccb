"""Elementary rotations, skew matrix, R from frame axes, composition, rotation checks."""

from __future__ import annotations

import re

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import robotik.rotations as rot

SHAPES = [(), (1,), (3, 1, 2)]
ELEMENTARY = [(rot.rot_x, "x"), (rot.rot_y, "y"), (rot.rot_z, "z")]


def random_rotations(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    n = int(np.prod(shape))
    return Rotation.random(n, rng=rng).as_matrix().reshape(*shape, 3, 3)


@pytest.mark.parametrize(("fn", "axis"), ELEMENTARY)
def test_elementary_rotation_matches_scipy(fn, axis, rng) -> None:
    theta = rng.uniform(-4, 4, 50)
    expected = Rotation.from_euler(axis, theta[:, None]).as_matrix()
    np.testing.assert_allclose(fn(theta), expected, atol=1e-15)
    for t in theta[:5]:
        np.testing.assert_allclose(fn(float(t)), Rotation.from_euler(axis, t).as_matrix(),
                                   atol=1e-15)


@pytest.mark.parametrize(("fn", "axis"), ELEMENTARY)
@pytest.mark.parametrize("shape", SHAPES)
def test_elementary_batch_equals_loop(fn, axis, shape, rng) -> None:
    theta = rng.uniform(-4, 4, shape)
    out = fn(theta)
    assert out.shape == (*shape, 3, 3)
    for idx in np.ndindex(*shape):
        np.testing.assert_array_equal(out[idx], fn(float(theta[idx])))


def test_elementary_rotation_fixes_its_axis_and_turns_counter_clockwise() -> None:
    np.testing.assert_allclose(rot.rot_z(np.pi / 2) @ [1, 0, 0], [0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(rot.rot_x(np.pi / 2) @ [0, 1, 0], [0, 0, 1], atol=1e-15)
    np.testing.assert_allclose(rot.rot_y(np.pi / 2) @ [0, 0, 1], [1, 0, 0], atol=1e-15)
    np.testing.assert_allclose(rot.rot_y(0.7) @ [0, 1, 0], [0, 1, 0], atol=0)


@pytest.mark.parametrize("bad", [np.nan, np.inf, [0.0, np.nan]])
def test_elementary_rejects_non_finite(bad) -> None:
    with pytest.raises(ValueError, match="theta with finite entries"):
        rot.rot_x(bad)


@pytest.mark.parametrize("shape", SHAPES)
def test_skew_is_the_cross_product_matrix(shape, rng) -> None:
    v = rng.normal(size=(*shape, 3))
    w = rng.normal(size=(*shape, 3))
    S = rot.skew(v)
    assert S.shape == (*shape, 3, 3)
    np.testing.assert_allclose(np.einsum("...ij,...j->...i", S, w), np.cross(v, w), atol=1e-14)
    np.testing.assert_array_equal(S, -np.swapaxes(S, -1, -2))


def test_skew_differs_from_the_sheets_misprint() -> None:
    # ERRATA: the sheet prints [[0, -wx, wy], [wx, 0, -wz], [-wy, wz, 0]].
    wx, wy, wz = 1.0, 2.0, 3.0
    sheet = np.array([[0, -wx, wy], [wx, 0, -wz], [-wy, wz, 0]])
    r = np.array([0.5, -1.0, 2.0])
    assert not np.allclose(sheet @ r, np.cross([wx, wy, wz], r))
    np.testing.assert_allclose(rot.skew([wx, wy, wz]) @ r, np.cross([wx, wy, wz], r))


def test_skew_rejects_bad_shape() -> None:
    msg = "Expected v (vector) with shape (..., 3), got shape (2,)"
    with pytest.raises(ValueError, match=re.escape(msg)):
        rot.skew([1.0, 2.0])


def test_matrix_from_axes_standard_frame_gives_the_axes_as_columns(rng) -> None:
    R = random_rotations(rng, (4,))
    out = rot.matrix_from_axes(R[..., 0], R[..., 1], R[..., 2])
    np.testing.assert_allclose(out, R, atol=1e-15)


def test_matrix_from_axes_dot_product_formula(rng) -> None:
    R0 = random_rotations(rng, (5,))  # frame 0 axes in world coordinates
    R1 = random_rotations(rng, (5,))  # frame 1 axes in world coordinates
    out = rot.matrix_from_axes(R1[..., 0], R1[..., 1], R1[..., 2],
                               R0[..., 0], R0[..., 1], R0[..., 2])
    for n in range(5):
        for i in range(3):
            for j in range(3):
                assert out[n, i, j] == pytest.approx(R1[n, :, j] @ R0[n, :, i], abs=1e-15)
    # and it is the relative rotation R_0_1 = R_w_0^T R_w_1
    np.testing.assert_allclose(out, np.swapaxes(R0, -1, -2) @ R1, atol=1e-15)


def test_matrix_from_axes_rejects_left_handed_and_non_orthonormal() -> None:
    with pytest.raises(ValueError, match=r"right-handed orthonormal frame.*det"):
        rot.matrix_from_axes([1, 0, 0], [0, 1, 0], [0, 0, -1])
    with pytest.raises(ValueError, match="right-handed orthonormal frame"):
        rot.matrix_from_axes([1, 0, 0], [0.1, 1, 0], [0, 0, 1])
    with pytest.raises(ValueError, match="all of x0, y0, z0 or none"):
        rot.matrix_from_axes([1, 0, 0], [0, 1, 0], [0, 0, 1], x0=[1, 0, 0])
    with pytest.raises(ValueError, match="z1"):
        rot.matrix_from_axes([1, 0, 0], [0, 1, 0], [0, 1])


def test_compose_equals_matmul_chain(rng) -> None:
    Rs = [random_rotations(rng, (3, 2)) for _ in range(4)]
    np.testing.assert_allclose(rot.compose(*Rs), Rs[0] @ Rs[1] @ Rs[2] @ Rs[3], atol=1e-14)
    np.testing.assert_array_equal(rot.compose(), np.eye(3))
    # broadcasting a single matrix against a batch
    np.testing.assert_allclose(rot.compose(Rs[0][0, 0], Rs[1]), Rs[0][0, 0] @ Rs[1], atol=1e-15)


def test_compose_rejects_non_rotations() -> None:
    with pytest.raises(ValueError, match=r"Rs\[1\] to be a rotation matrix"):
        rot.compose(np.eye(3), 2 * np.eye(3))
    drifted = rot.rot_z(0.3) + 1e-7
    with pytest.raises(ValueError, match=r"Rs\[0\] to be a rotation matrix"):
        rot.compose(drifted, np.eye(3))
    np.testing.assert_array_equal(rot.compose(drifted, np.eye(3), atol=1e-6), drifted)
    msg = "Expected Rs with broadcastable batch shapes, got (3, 3), (2, 3, 3), (3, 3, 3)"
    with pytest.raises(ValueError, match=re.escape(msg)):
        rot.compose(np.eye(3), rot.rot_x(np.zeros(2)), rot.rot_x(np.zeros(3)))


@pytest.mark.parametrize("shape", SHAPES)
def test_check_rotation_matrix_accepts_rotations(shape, rng) -> None:
    R = random_rotations(rng, shape)
    out = rot.check_rotation_matrix(R)
    np.testing.assert_array_equal(out, R)
    assert np.all(rot.is_rotation_matrix(R))


def test_check_rotation_matrix_error_messages() -> None:
    msg = "Expected R (rotation matrix) with shape (..., 3, 3), got shape (4,)"
    with pytest.raises(ValueError, match=re.escape(msg)):
        rot.check_rotation_matrix(np.zeros(4))
    with pytest.raises(ValueError, match="R with finite entries, got NaN"):
        rot.check_rotation_matrix(np.full((3, 3), np.nan))
    with pytest.raises(ValueError, match="orthonormal within atol=1e-09"):
        rot.check_rotation_matrix(np.eye(3) * 1.001)
    with pytest.raises(ValueError, match=r"det -1 \(a reflection\)"):
        rot.check_rotation_matrix(-np.eye(3))
    batch = np.stack([np.eye(3), np.eye(3), np.eye(3) + 1e-3])
    with pytest.raises(ValueError, match=r"at index \(2,\)"):
        rot.check_rotation_matrix(batch)
    batch = np.stack([np.eye(3), np.diag([1.0, -1.0, 1.0]), np.eye(3)])
    with pytest.raises(ValueError, match=r"det -1 \(a reflection\) at index \(1,\)"):
        rot.check_rotation_matrix(batch)


def test_check_rotation_matrix_tolerance_is_a_parameter() -> None:
    R = rot.rot_z(0.3) + 1e-7
    with pytest.raises(ValueError, match=r"max \|R R\^T - I\| = 2.5e-07; .*pass atol=1e-06"):
        rot.check_rotation_matrix(R)
    rot.check_rotation_matrix(R, atol=1e-6)


def test_is_rotation_matrix_flags() -> None:
    batch = np.stack([np.eye(3), 2 * np.eye(3), -np.eye(3), np.full((3, 3), np.nan)])
    np.testing.assert_array_equal(rot.is_rotation_matrix(batch), [True, False, False, False])
    assert rot.is_rotation_matrix(np.eye(3)) is True


def test_project_to_rotation_is_nearest_and_idempotent(rng) -> None:
    R = random_rotations(rng, (20,))
    noisy = R + 1e-3 * rng.normal(size=R.shape)
    P = rot.project_to_rotation(noisy)
    assert np.all(rot.is_rotation_matrix(P, atol=1e-12))
    np.testing.assert_allclose(rot.project_to_rotation(P), P, atol=1e-14)
    # nearest: no other sampled rotation is closer in the Frobenius norm
    for n in range(5):
        d_best = np.linalg.norm(P[n] - noisy[n])
        others = random_rotations(rng, (200,))
        assert d_best <= np.linalg.norm(others - noisy[n], axis=(-2, -1)).min()
        # a small rotation of P moves away from noisy
        for t in (1e-4, -1e-4):
            assert d_best <= np.linalg.norm(P[n] @ rot.rot_x(t) - noisy[n]) + 1e-15
    # a reflection with distinct singular values goes to its (unique) nearest proper rotation
    U, V = random_rotations(rng, (2,))
    np.testing.assert_allclose(rot.project_to_rotation(U @ np.diag([3.0, 2.0, -1.0]) @ V.T),
                               U @ V.T, atol=1e-14)


@pytest.mark.parametrize("M, kind", [
    (-np.eye(3), "reflection"),                    # every half turn is as near
    (np.diag([1.0, 1.0, -1.0]), "reflection"),     # every turn about x (and z) is as near
    (np.diag([2.0, 1.0, -1.0]), "reflection"),     # every turn about x
    (np.zeros((3, 3)), "rank below 2"),
    (np.outer([1.0, 2.0, 0.0], [0.0, 1.0, 1.0]), "rank below 2"),
])
def test_project_to_rotation_refuses_a_matrix_without_a_unique_nearest_rotation(M, kind, rng):
    # (the SVD would return one member of the family, chosen by rounding)
    R = random_rotations(rng, (2,))
    for A in (M, R[0] @ M @ R[1]):  # also when the tie is not along the axes
        with pytest.raises(ValueError, match=f"unique nearest rotation matrix.*{kind}"):
            rot.project_to_rotation(A)
    with pytest.raises(ValueError, match=r"at index \(1,\)"):
        rot.project_to_rotation(np.stack([np.eye(3), M]))
    # the family: these members are equally near (so no answer is the nearest one)
    if kind == "reflection" and M[0, 0] == 1.0:
        for member in (np.eye(3), rot.rot_x(np.pi), rot.rot_x(0.7)):
            assert np.isclose(np.trace(member.T @ M), 1.0)


def test_project_to_rotation_near_a_tie_is_unique_and_right(rng) -> None:
    # rank 2 and a reflection with a small gap have one nearest rotation: returned exactly
    np.testing.assert_allclose(rot.project_to_rotation(np.diag([1.0, 1.0, 0.0])), np.eye(3),
                               atol=1e-15)
    M = np.diag([2.0, 1.0, -(1.0 - 1e-6)])
    np.testing.assert_allclose(rot.project_to_rotation(M), np.eye(3), atol=1e-15)
    R = random_rotations(rng, (2,))
    np.testing.assert_allclose(rot.project_to_rotation(R[0] @ M @ R[1]), R[0] @ R[1],
                               atol=1e-9)
