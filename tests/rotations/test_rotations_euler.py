"""Euler angles: all 12 sequences x 2 modes against scipy, laws, gimbal lock, bad input."""

from __future__ import annotations

import itertools
import re
import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import robotik.rotations as rot
from robotik.errors import GimbalLockWarning

SEQS = ["".join(p) for p in itertools.product("xyz", repeat=3) if p[0] != p[1] and p[1] != p[2]]
CONVENTIONS = [(s, ext) for s in SEQS for ext in (False, True)]
SHAPES = [(), (1,), (3, 1, 2)]
ELEMENTARY = {"x": rot.rot_x, "y": rot.rot_y, "z": rot.rot_z}


def scipy_seq(seq: str, extrinsic: bool) -> str:
    """scipy spells intrinsic sequences in upper case and extrinsic ones in lower case."""
    return seq.lower() if extrinsic else seq.upper()


def is_proper(seq: str) -> bool:
    return seq[0].lower() == seq[2].lower()


def lock_angles(seq: str) -> tuple[float, float]:
    return (0.0, np.pi) if is_proper(seq) else (np.pi / 2, -np.pi / 2)


def random_angles(rng: np.random.Generator, n: int) -> np.ndarray:
    return rng.uniform(-np.pi, np.pi, (n, 3))


def wrapped_difference(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = np.abs(a - b) % (2 * np.pi)
    return np.minimum(d, 2 * np.pi - d)


@pytest.mark.parametrize(("seq", "extrinsic"), CONVENTIONS)
def test_matrix_from_euler_matches_scipy(seq, extrinsic, rng) -> None:
    angles = random_angles(rng, 200)
    expected = Rotation.from_euler(scipy_seq(seq, extrinsic), angles).as_matrix()
    np.testing.assert_allclose(rot.matrix_from_euler(angles, seq, extrinsic=extrinsic),
                               expected, atol=2e-15)
    single = rot.matrix_from_euler(angles[0], seq, extrinsic=extrinsic)
    np.testing.assert_allclose(single, expected[0], atol=2e-15)


@pytest.mark.parametrize("seq", SEQS)
def test_intrinsic_is_the_product_of_elementary_rotations(seq, rng) -> None:
    a, b, c = rng.uniform(-np.pi, np.pi, 3)
    i, j, k = (ELEMENTARY[ch] for ch in seq)
    np.testing.assert_allclose(rot.matrix_from_euler([a, b, c], seq, extrinsic=False),
                               i(a) @ j(b) @ k(c), atol=1e-15)
    np.testing.assert_allclose(rot.matrix_from_euler([a, b, c], seq, extrinsic=True),
                               k(c) @ j(b) @ i(a), atol=1e-15)


@pytest.mark.parametrize("seq", SEQS)
def test_intrinsic_equals_extrinsic_reversed(seq, rng) -> None:
    angles = random_angles(rng, 50)
    np.testing.assert_allclose(
        rot.matrix_from_euler(angles, seq, extrinsic=False),
        rot.matrix_from_euler(angles[:, ::-1], seq[::-1], extrinsic=True), atol=1e-15)


@pytest.mark.parametrize(("seq", "extrinsic"), CONVENTIONS)
def test_euler_from_matrix_matches_scipy_and_round_trips(seq, extrinsic, rng) -> None:
    angles = random_angles(rng, 300)
    R = Rotation.from_euler(scipy_seq(seq, extrinsic), angles).as_matrix()
    ours = rot.euler_from_matrix(R, seq, extrinsic=extrinsic)
    np.testing.assert_allclose(rot.matrix_from_euler(ours, seq, extrinsic=extrinsic), R,
                               atol=1e-14)
    # Same angles as scipy (modulo 2 pi) away from the lock, where both are well defined;
    # scipy loses accuracy as the middle angle approaches the lock, robotik does not (its
    # result reproduces R above), so the comparison keeps a margin of 1e-2 rad.
    theirs = Rotation.from_matrix(R).as_euler(scipy_seq(seq, extrinsic))
    mid = ours[:, 1]
    far = (np.abs(np.sin(mid)) > 1e-2) if is_proper(seq) else (np.abs(np.cos(mid)) > 1e-2)
    assert far.sum() > 250
    assert wrapped_difference(ours[far], theirs[far]).max() < 1e-11


@pytest.mark.parametrize(("seq", "extrinsic"), CONVENTIONS)
def test_euler_ranges(seq, extrinsic, rng) -> None:
    R = Rotation.random(500, rng=rng).as_matrix()
    angles = rot.euler_from_matrix(R, seq, extrinsic=extrinsic)
    for col in (0, 2):
        assert np.all(angles[:, col] > -np.pi) and np.all(angles[:, col] <= np.pi)
    if is_proper(seq):
        assert np.all((angles[:, 1] >= 0) & (angles[:, 1] <= np.pi))
    else:
        assert np.all(np.abs(angles[:, 1]) <= np.pi / 2)


def test_first_and_third_angle_pi_not_minus_pi() -> None:
    # Rotations whose first or third angle is exactly pi come back as +pi, never -pi.
    R = rot.matrix_from_euler([np.pi, 0.5, np.pi], "ZYZ", extrinsic=False)
    angles = rot.euler_from_matrix(R, "ZYZ", extrinsic=False)
    np.testing.assert_allclose(np.abs(angles), [np.pi, 0.5, np.pi], atol=1e-15)
    assert np.all(angles > -np.pi)


@pytest.mark.parametrize(("seq", "extrinsic"), CONVENTIONS)
def test_gimbal_lock_warns_once_sets_third_angle_zero_and_reproduces(seq, extrinsic, rng) -> None:
    n = 40
    angles = random_angles(rng, n)
    b0, b1 = lock_angles(seq)
    angles[: n // 2, 1] = b0
    angles[n // 2 :, 1] = b1
    R = rot.matrix_from_euler(angles, seq, extrinsic=extrinsic)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        out = rot.euler_from_matrix(R, seq, extrinsic=extrinsic)
    locks = [w for w in caught if issubclass(w.category, GimbalLockWarning)]
    assert len(locks) == 1
    assert f"{n} of {n}" in str(locks[0].message)
    np.testing.assert_array_equal(out[:, 2], 0.0)
    assert np.all(out[:, 0] > -np.pi) and np.all(out[:, 0] <= np.pi)
    np.testing.assert_allclose(rot.matrix_from_euler(out, seq, extrinsic=extrinsic), R,
                               atol=1e-12)
    # the single-item path agrees and warns too
    with pytest.warns(GimbalLockWarning):
        single = rot.euler_from_matrix(R[0], seq, extrinsic=extrinsic)
    np.testing.assert_allclose(single, out[0], atol=1e-15)


@pytest.mark.parametrize(("seq", "extrinsic"), CONVENTIONS)
@pytest.mark.parametrize("offset", [1e-9, -1e-9, 1e-7, 1e-12])
def test_near_gimbal_lock_is_accurate_and_silent(seq, extrinsic, offset, rng) -> None:
    angles = random_angles(rng, 50)
    b0, b1 = lock_angles(seq)
    angles[:25, 1] = b0 + abs(offset) if is_proper(seq) else b0 - abs(offset)
    angles[25:, 1] = b1 - abs(offset) if is_proper(seq) else b1 + abs(offset)
    R = rot.matrix_from_euler(angles, seq, extrinsic=extrinsic)
    with warnings.catch_warnings():
        warnings.simplefilter("error", GimbalLockWarning)
        out = rot.euler_from_matrix(R, seq, extrinsic=extrinsic)
    np.testing.assert_allclose(rot.matrix_from_euler(out, seq, extrinsic=extrinsic), R,
                               atol=1e-14)
    np.testing.assert_allclose(wrapped_difference(out[:, 1], angles[:, 1]), 0, atol=1e-15)


def test_identity_is_gimbal_lock_for_proper_euler_only() -> None:
    with pytest.warns(GimbalLockWarning):
        np.testing.assert_array_equal(rot.euler_from_matrix(np.eye(3), "zxz", extrinsic=False), 0)
    with warnings.catch_warnings():
        warnings.simplefilter("error", GimbalLockWarning)
        np.testing.assert_array_equal(rot.euler_from_matrix(np.eye(3), "zyx", extrinsic=False), 0)


@pytest.mark.parametrize(("seq", "extrinsic"), [("ZYZ", False), ("xyz", True), ("yxz", False)])
@pytest.mark.parametrize("shape", SHAPES)
def test_batch_equals_loop(seq, extrinsic, shape, rng) -> None:
    angles = rng.uniform(-np.pi, np.pi, (*shape, 3))
    R = rot.matrix_from_euler(angles, seq, extrinsic=extrinsic)
    E = rot.euler_from_matrix(R, seq, extrinsic=extrinsic)
    q = rot.quaternion_from_euler(angles, seq, extrinsic=extrinsic)
    assert R.shape == (*shape, 3, 3) and E.shape == (*shape, 3) and q.shape == (*shape, 4)
    for idx in np.ndindex(*shape):
        np.testing.assert_allclose(R[idx], rot.matrix_from_euler(angles[idx], seq,
                                                                 extrinsic=extrinsic), atol=1e-15)
        np.testing.assert_allclose(E[idx], rot.euler_from_matrix(R[idx], seq,
                                                                 extrinsic=extrinsic), atol=1e-15)
        np.testing.assert_allclose(q[idx], rot.quaternion_from_euler(angles[idx], seq,
                                                                     extrinsic=extrinsic),
                                   atol=1e-16)


def test_large_batch_spans_several_chunks(rng) -> None:
    angles = random_angles(rng, 20_000)
    R = rot.matrix_from_euler(angles, "zyx", extrinsic=False)
    np.testing.assert_allclose(R, Rotation.from_euler("ZYX", angles).as_matrix(), atol=2e-15)
    np.testing.assert_allclose(rot.matrix_from_euler(rot.euler_from_matrix(R, "zyx",
                                                                           extrinsic=False),
                                                     "zyx", extrinsic=False), R, atol=1e-14)


def test_empty_batch() -> None:
    assert rot.matrix_from_euler(np.zeros((0, 3)), "ZYZ", extrinsic=False).shape == (0, 3, 3)
    assert rot.euler_from_matrix(np.zeros((0, 3, 3)), "ZYZ", extrinsic=False).shape == (0, 3)


def test_sequence_spelling_is_free() -> None:
    angles = [0.3, -1.1, 2.0]
    ref = rot.matrix_from_euler(angles, "ZYZ", extrinsic=False)
    for spelling in ("zyz", "Z-Y-Z", "z-y-z", "ZyZ"):
        np.testing.assert_array_equal(rot.matrix_from_euler(angles, spelling, extrinsic=False),
                                      ref)


@pytest.mark.parametrize("seq", ["XXY", "xyy", "XYZW", "XY", "ABC", "", "x_y_z"])
def test_invalid_sequences_are_rejected(seq) -> None:
    with pytest.raises(ValueError, match=r"Expected seq .*got '"):
        rot.matrix_from_euler([0.0, 0.0, 0.0], seq, extrinsic=False)
    with pytest.raises(ValueError, match=r"Expected seq"):
        rot.euler_from_matrix(np.eye(3), seq, extrinsic=True)


def test_consecutive_equal_axes_message() -> None:
    with pytest.raises(ValueError, match=r"without two consecutive equal axes.*'XXY'"):
        rot.matrix_from_euler([0.1, 0.2, 0.3], "XXY", extrinsic=True)


def test_extrinsic_is_required_and_boolean() -> None:
    with pytest.raises(TypeError, match="required keyword-only argument: 'extrinsic'"):
        rot.matrix_from_euler([0.1, 0.2, 0.3], "ZYZ")  # type: ignore[call-arg]
    with pytest.raises(ValueError, match="extrinsic to be True or False"):
        rot.matrix_from_euler([0.1, 0.2, 0.3], "ZYZ", extrinsic="yes")  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="required keyword-only argument: 'extrinsic'"):
        rot.euler_from_matrix(np.eye(3), "ZYZ")  # type: ignore[call-arg]


def test_bad_angles_and_matrices_are_rejected() -> None:
    msg = "angles (Euler angles) with shape (..., 3), got shape (2,)"
    with pytest.raises(ValueError, match=re.escape(msg)):
        rot.matrix_from_euler([0.1, 0.2], "ZYZ", extrinsic=False)
    with pytest.raises(ValueError, match="angles with finite entries, got NaN"):
        rot.matrix_from_euler([0.1, np.nan, 0.2], "ZYZ", extrinsic=False)
    with pytest.raises(ValueError, match="rotation matrix"):
        rot.euler_from_matrix(np.eye(3) * 1.01, "ZYZ", extrinsic=False)
    with pytest.raises(ValueError, match=r"det -1"):
        rot.euler_from_matrix(np.diag([1.0, -1.0, 1.0]), "xyz", extrinsic=True)
    with pytest.raises(ValueError, match="inf"):
        rot.euler_from_matrix(np.full((2, 3, 3), np.inf), "xyz", extrinsic=True)


def test_slightly_non_orthonormal_input_within_atol(rng) -> None:
    R = Rotation.random(100, rng=rng).as_matrix()
    noisy = R + 3e-10 * rng.uniform(-1, 1, R.shape)
    angles = rot.euler_from_matrix(noisy, "ZYZ", extrinsic=False)
    assert np.all(np.isfinite(angles))
    np.testing.assert_allclose(rot.matrix_from_euler(angles, "ZYZ", extrinsic=False), R,
                               atol=1e-8)
    with pytest.raises(ValueError, match="orthonormal"):
        rot.euler_from_matrix(R + 1e-6, "ZYZ", extrinsic=False)


def test_sheet_zyz_matrix_and_inverse() -> None:
    """The sheet's Z-Y-Z product and its inverse formulas (atan2 form)."""
    al, be, ga = np.deg2rad([30.0, 45.0, 60.0])
    ca, sa, cb, sb, cg, sg = np.cos(al), np.sin(al), np.cos(be), np.sin(be), np.cos(ga), np.sin(ga)
    sheet = np.array([
        [ca * cb * cg - sa * sg, -ca * cb * sg - sa * cg, ca * sb],
        [sa * cb * cg + ca * sg, -sa * cb * sg + ca * cg, sa * sb],
        [-sb * cg, sb * sg, cb],
    ])
    R = rot.matrix_from_euler([al, be, ga], "Z-Y-Z", extrinsic=False)
    np.testing.assert_allclose(R, sheet, atol=1e-15)
    beta = np.arctan2(np.hypot(R[2, 0], R[2, 1]), R[2, 2])
    alpha = np.arctan2(R[1, 2], R[0, 2])
    gamma = np.arctan2(R[2, 1], -R[2, 0])
    np.testing.assert_allclose(rot.euler_from_matrix(R, "ZYZ", extrinsic=False),
                               [alpha, beta, gamma], atol=1e-15)


def test_sheet_zxz_errata_entries() -> None:
    """ERRATA: r23 = -c(alpha) s(beta), r12 = -c(alpha) s(gamma) - s(alpha) c(beta) c(gamma)."""
    al, be, ga = 0.4, 1.1, -0.7
    R = rot.matrix_from_euler([al, be, ga], "ZXZ", extrinsic=False)
    assert R[1, 2] == pytest.approx(-np.cos(al) * np.sin(be), abs=1e-15)
    assert R[0, 1] == pytest.approx(
        -np.cos(al) * np.sin(ga) - np.sin(al) * np.cos(be) * np.cos(ga), abs=1e-15)
    # the misprinted entries are different numbers
    assert R[1, 2] != pytest.approx(-al * np.sin(be), abs=1e-3)
    assert R[0, 1] != pytest.approx(
        -np.cos(al) * np.sin(ga) - np.sin(al) * np.sin(be) * np.cos(ga), abs=1e-3)


def test_sheet_ranges_mapping() -> None:
    # The sheet's 0..360 degree range is reached by adding 2 pi to negative alpha, gamma.
    R = rot.matrix_from_euler(np.deg2rad([300.0, 45.0, 200.0]), "ZYZ", extrinsic=False)
    angles = np.rad2deg(rot.euler_from_matrix(R, "ZYZ", extrinsic=False))
    np.testing.assert_allclose(angles, [-60.0, 45.0, -160.0], atol=1e-12)
    np.testing.assert_allclose(np.mod(angles, 360.0), [300.0, 45.0, 200.0], atol=1e-12)


@pytest.mark.parametrize(("seq", "extrinsic"), CONVENTIONS)
def test_quaternion_from_euler_matches_scipy(seq, extrinsic, rng) -> None:
    angles = random_angles(rng, 100)
    q = rot.quaternion_from_euler(angles, seq, extrinsic=extrinsic)
    ref = Rotation.from_euler(scipy_seq(seq, extrinsic), angles).as_quat(canonical=True)
    np.testing.assert_allclose(q, rot.quaternion_wxyz_from_xyzw(ref), atol=1e-15)
    assert np.all(q[:, 0] >= 0)
    E = rot.euler_from_quaternion(q, seq, extrinsic=extrinsic)
    np.testing.assert_allclose(rot.matrix_from_euler(E, seq, extrinsic=extrinsic),
                               rot.matrix_from_quaternion(q), atol=1e-14)


def test_euler_from_quaternion_warns_at_lock_and_checks_norm() -> None:
    q = rot.quaternion_from_euler([0.3, np.pi / 2, 0.2], "xyz", extrinsic=True)
    with pytest.warns(GimbalLockWarning):
        E = rot.euler_from_quaternion(q, "xyz", extrinsic=True)
    assert E[2] == 0.0
    np.testing.assert_allclose(rot.quaternion_from_euler(E, "xyz", extrinsic=True), q,
                               atol=1e-12)
    with pytest.raises(ValueError, match="unit quaternion"):
        rot.euler_from_quaternion([1.0, 1.0, 0.0, 0.0], "xyz", extrinsic=True)


angle = st.floats(-10.0, 10.0, allow_nan=False)
special = st.sampled_from([0.0, np.pi, -np.pi, np.pi / 2, -np.pi / 2, np.pi - 1e-9, 1e-9])


@given(a=st.one_of(angle, special), b=st.one_of(angle, special), c=st.one_of(angle, special),
       convention=st.sampled_from(CONVENTIONS))
def test_property_euler_round_trip_reproduces_the_matrix(a, b, c, convention) -> None:
    seq, extrinsic = convention
    R = rot.matrix_from_euler([a, b, c], seq, extrinsic=extrinsic)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", GimbalLockWarning)
        E = rot.euler_from_matrix(R, seq, extrinsic=extrinsic)
        E2 = rot.euler_from_matrix(rot.matrix_from_euler(E, seq, extrinsic=extrinsic), seq,
                                   extrinsic=extrinsic)
    np.testing.assert_allclose(rot.matrix_from_euler(E, seq, extrinsic=extrinsic), R,
                               atol=1e-12)
    # away from the lock, angles in range are a fixed point of the round trip (near the lock
    # the first and third angle are ill-conditioned individually; only R is reproduced)
    distance = abs(np.sin(E[1])) if is_proper(seq) else abs(np.cos(E[1]))
    if distance > 1e-3:
        np.testing.assert_allclose(wrapped_difference(E2, E), 0, atol=1e-9)


@pytest.mark.parametrize(("seq", "extrinsic"), CONVENTIONS)
def test_inside_the_lock_tolerance_warns_and_still_reproduces(seq, extrinsic, rng) -> None:
    # |sin b| (proper) or |cos b| (Tait-Bryan) of 1e-13 is below GIMBAL_LOCK_TOLERANCE
    assert rot.GIMBAL_LOCK_TOLERANCE == pytest.approx(1000 * np.finfo(float).eps)
    angles = random_angles(rng, 20)
    b0, _ = lock_angles(seq)
    angles[:, 1] = b0 + 1e-13 if is_proper(seq) else b0 - 1e-13
    R = rot.matrix_from_euler(angles, seq, extrinsic=extrinsic)
    with pytest.warns(GimbalLockWarning, match="20 of 20"):
        out = rot.euler_from_matrix(R, seq, extrinsic=extrinsic)
    np.testing.assert_array_equal(out[:, 2], 0.0)
    np.testing.assert_allclose(rot.matrix_from_euler(out, seq, extrinsic=extrinsic), R,
                               atol=1e-12)
