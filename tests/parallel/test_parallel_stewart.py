"""StewartPlatform: leg lengths, Newton FK, Jacobian, statics, assembly modes, bad input."""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

import robotik.transforms as tf
from robotik.errors import SingularityError, UnreachablePoseError
from robotik.parallel import StewartForwardResult, StewartPlatform
from robotik.rotations import matrix_from_axis_angle

SP = StewartPlatform.hexagonal(0.5, 0.3, np.deg2rad(20.0), np.deg2rad(20.0),
                               leg_range=(0.45, 0.85))


def random_poses(sp: StewartPlatform, n: int, rng: np.random.Generator, *, shift: float = 0.1,
                 tilt: float = 0.25) -> np.ndarray:
    """Random poses around the home pose (translations +-shift, rotations up to tilt)."""
    axis = rng.normal(size=(n, 3))
    R = matrix_from_axis_angle(axis, rng.uniform(0.0, tilt, size=n))
    p = sp.home_pose()[:3, 3] + rng.uniform(-shift, shift, size=(n, 3))
    return tf.transform_from(R, p)


def perturb(T: np.ndarray, rng: np.random.Generator, size: float) -> np.ndarray:
    n = T.shape[0]
    dR = matrix_from_axis_angle(rng.normal(size=(n, 3)), rng.uniform(0, size, n))
    out = T.copy()
    out[:, :3, :3] = dR @ T[:, :3, :3]
    out[:, :3, 3] += rng.uniform(-size, size, size=(n, 3))
    return out


# ------------------------------------------------------------ inverse kinematics
def test_pure_translation_by_hand() -> None:
    # l_i^2 = |b_i - a_i|_xy^2 + h^2 for a platform translated straight up by h
    h = 0.6
    T = tf.trans_z(h)
    d = SP.base_points - SP.platform_points
    expected = np.sqrt(np.sum(d[:, :2] ** 2, axis=1) + h * h)
    np.testing.assert_allclose(SP.inverse_kinematics(T), expected, atol=1e-15)
    # the hexagonal layout: each leg spans 40 degrees (10 to 50) between circles of 0.5 and 0.3 m
    l = math.sqrt(0.5**2 + 0.3**2 - 2 * 0.5 * 0.3 * math.cos(math.radians(40.0)) + h * h)
    np.testing.assert_allclose(SP.inverse_kinematics(T), l, atol=1e-15)


def test_rotation_about_z_by_hand() -> None:
    # a yaw psi about the vertical axis moves platform joint i by psi along its circle,
    # so the angle spanned by leg i changes from 40 deg to 40 -+ psi (the legs alternate)
    h, psi = 0.55, math.radians(15.0)
    T = tf.trans_z(h) @ tf.rot_z(psi)
    spans = np.radians(40.0) + psi * np.array([-1, 1, -1, 1, -1, 1])
    expected = np.sqrt(0.25 + 0.09 - 0.3 * np.cos(spans) + h * h)
    np.testing.assert_allclose(SP.inverse_kinematics(T), expected, atol=1e-15)


# Wolfram System Modeler, IndustryExamples library, model
# IndustryExamples.IndustrialManufacturing.StewartPlatform (components Base, Platform, Legs):
# https://reference.wolfram.com/system-modeler/libraries/IndustryExamples/
#   IndustryExamples.IndustrialManufacturing.StewartPlatform.Components.Base.html
#   (legBasePoints), ...Components.Platform.html (legPlatformRelativePositions,
#   platformHeight = 0.15) and ...Components.Legs.html (initialLengths, legDirections).
# Modelica's world frame has y up, so the initial pose is a lift of 0.15 m along y.
WOLFRAM_BASE = [[0.14488887394336, 0, 0.0388228567653781],
                [-0.0388228567653781, 0, 0.14488887394336],
                [-0.106066017177982, 0, 0.106066017177982],
                [-0.106066017177982, 0, -0.106066017177982],
                [-0.0388228567653781, 0, -0.14488887394336],
                [0.14488887394336, 0, -0.0388228567653781]]
WOLFRAM_PLATFORM = [[0.0707106781186548, 0, 0.0707106781186548],
                    [0.0258819045102521, 0, 0.0965925826289068],
                    [-0.0965925826289068, 0, 0.0258819045102521],
                    [-0.0965925826289068, 0, -0.0258819045102521],
                    [0.0258819045102521, 0, -0.0965925826289068],
                    [0.0707106781186548, 0, -0.0707106781186548]]
WOLFRAM_LENGTH = 0.170350338674353  # initialLengths, all six legs
WOLFRAM_DIRECTIONS = [[-0.435444956563936, 0.880538313966868, 0.187189656336606],
                      [0.379833475995148, 0.880538313966868, -0.283511566165877],
                      [0.0556114805687882, 0.880538313966868, -0.470701222502483],
                      [0.0556114805687882, 0.880538313966868, 0.470701222502483],
                      [0.379833475995148, 0.880538313966868, 0.283511566165877],
                      [-0.435444956563936, 0.880538313966868, -0.187189656336606]]


def test_published_pose_and_leg_lengths_wolfram_system_modeler() -> None:
    """A published pose/leg-length pair with complete geometry: the Stewart platform of
    Wolfram System Modeler's IndustryExamples library (URLs above), at its initial pose.
    The published lengths and leg directions are reproduced to rounding (they are printed
    with 15 significant digits), and the forward kinematics finds the pose again."""
    sp = StewartPlatform(WOLFRAM_BASE, WOLFRAM_PLATFORM)
    T = tf.trans_y(0.15)  # platformHeight along Modelica's vertical y
    np.testing.assert_allclose(sp.inverse_kinematics(T), WOLFRAM_LENGTH, rtol=0, atol=1e-15)
    np.testing.assert_allclose(sp.jacobian(T)[:, :3], WOLFRAM_DIRECTIONS, rtol=0, atol=1e-14)
    lengths = np.full(6, WOLFRAM_LENGTH)
    res = sp.forward_kinematics(lengths, T_guess=tf.trans_y(0.14) @ tf.rot_x(0.05))
    assert res.success
    np.testing.assert_allclose(res.T, T, rtol=0, atol=1e-12)
    modes = sp.all_solutions(lengths, 500, rng=0)
    assert any(np.allclose(K, T, atol=1e-9) for K in modes)


def test_hexagonal_layout() -> None:
    np.testing.assert_allclose(np.linalg.norm(SP.base_points, axis=1), 0.5)
    np.testing.assert_allclose(np.linalg.norm(SP.platform_points, axis=1), 0.3)
    az_b = np.degrees(np.arctan2(SP.base_points[:, 1], SP.base_points[:, 0])) % 360
    az_p = np.degrees(np.arctan2(SP.platform_points[:, 1], SP.platform_points[:, 0])) % 360
    np.testing.assert_allclose(az_b, [350, 10, 110, 130, 230, 250], atol=1e-12)
    np.testing.assert_allclose(az_p, [310, 50, 70, 170, 190, 290], atol=1e-12)
    home = SP.home_pose()
    np.testing.assert_allclose(SP.inverse_kinematics(home), 0.65, atol=1e-12)  # mid stroke


def test_strict_leg_range() -> None:
    with pytest.raises(UnreachablePoseError, match=r"leg 0 at length .*outside leg_range"):
        SP.inverse_kinematics(tf.trans_z(1.5))
    lengths = SP.inverse_kinematics(np.stack([SP.home_pose(), tf.trans_z(1.5)]), strict=False)
    np.testing.assert_array_equal(SP.within_range(lengths), [True, False])
    with pytest.raises(UnreachablePoseError, match=r"at index \(1,\)"):
        SP.inverse_kinematics(np.stack([SP.home_pose(), tf.trans_z(1.5)]))


def test_geometry_for_plotting(rng: np.random.Generator) -> None:
    T = random_poses(SP, 4, rng)
    seg = SP.leg_segments(T)
    assert seg.shape == (4, 6, 2, 3)
    np.testing.assert_allclose(seg[:, :, 0], np.broadcast_to(SP.base_points, (4, 6, 3)))
    np.testing.assert_allclose(seg[:, :, 1], tf.apply_transform(T[:, None], SP.platform_points))
    np.testing.assert_allclose(np.linalg.norm(SP.leg_vectors(T), axis=-1),
                               SP.inverse_kinematics(T, strict=False), atol=1e-15)


# ------------------------------------------------------------ forward kinematics
def test_round_trip_ten_thousand_poses_from_nearby_guess(rng: np.random.Generator) -> None:
    T = random_poses(SP, 10_000, rng)
    lengths = SP.inverse_kinematics(T, strict=False)
    guess = perturb(T, rng, 0.02)
    res = SP.forward_kinematics(lengths, T_guess=guess)
    assert isinstance(res, StewartForwardResult)
    assert res.success.shape == (10_000,) and np.all(res.success)
    assert np.all(res.residual <= 1e-12)
    assert np.max(res.iterations) <= 8  # quadratic convergence from a nearby guess
    np.testing.assert_allclose(res.T, T, rtol=0, atol=1e-9)
    assert "10000 of 10000" in res.message
    # and IK(FK(l)) = l
    np.testing.assert_allclose(SP.inverse_kinematics(res.T, strict=False), lengths, atol=1e-12)


def test_fk_from_home_single() -> None:
    T = tf.trans_z(0.6) @ tf.trans_x(0.04) @ tf.rot_y(0.1) @ tf.rot_z(-0.2)
    res = SP.forward_kinematics(SP.inverse_kinematics(T))
    assert res.success is True and isinstance(res.iterations, int)
    assert isinstance(res.residual, float) and res.residual <= 1e-12
    assert "converged in" in res.message
    np.testing.assert_allclose(res.T, T, atol=1e-10)


def test_newton_converges_quadratically() -> None:
    T = tf.trans_z(0.6) @ tf.rot_x(0.2)
    lengths = SP.inverse_kinematics(T)
    residuals = [SP.forward_kinematics(lengths, T_guess=tf.trans_z(0.6), max_iterations=k,
                                       tol=1e-300).residual for k in range(5)]
    # 0.05 -> 2.6e-3 -> 1.1e-5 -> 7.8e-11 -> 1e-16 m: each step squares the error
    # (r_{k+1} <= C r_k^2 with C about 1 / m), the mark of the exact analytic Jacobian
    assert residuals[0] > 1e-2
    for r0, r1 in itertools.pairwise(residuals):
        assert r1 <= 5.0 * r0**2 or r1 < 1e-14


def test_fk_reports_failure_without_raising() -> None:
    # legs far too short for this geometry: no assembly exists
    res = SP.forward_kinematics(np.full(6, 0.01), max_iterations=20)
    assert res.success is False and res.iterations == 20 and res.residual > 1e-3
    assert "not converged after 20 iterations" in res.message
    res0 = SP.forward_kinematics(SP.inverse_kinematics(tf.trans_z(0.6) @ tf.rot_x(0.2)),
                                 max_iterations=0)
    assert res0.success is False and res0.iterations == 0


@pytest.mark.parametrize("shape", [(), (1,), (3, 1, 2)])
def test_batch_equals_loop(shape: tuple[int, ...], rng: np.random.Generator) -> None:
    n = int(np.prod(shape))
    T = random_poses(SP, n, rng).reshape(*shape, 4, 4)
    lengths = SP.inverse_kinematics(T)
    J = SP.jacobian(T)
    res = SP.forward_kinematics(lengths)
    assert lengths.shape == (*shape, 6) and J.shape == (*shape, 6, 6)
    assert res.T.shape == (*shape, 4, 4)
    for idx in np.ndindex(*shape):
        np.testing.assert_array_equal(lengths[idx], SP.inverse_kinematics(T[idx]))
        np.testing.assert_allclose(J[idx], SP.jacobian(T[idx]), atol=1e-15)
        one = SP.forward_kinematics(lengths[idx])
        np.testing.assert_allclose(res.T[idx], one.T, atol=1e-12)
        assert bool(np.asarray(res.success)[idx]) == one.success


def test_guess_broadcasts_over_lengths(rng: np.random.Generator) -> None:
    T = random_poses(SP, 5, rng, shift=0.03, tilt=0.1)
    res = SP.forward_kinematics(SP.inverse_kinematics(T), T_guess=SP.home_pose())
    assert np.all(res.success)
    np.testing.assert_allclose(res.T, T, atol=1e-9)
    with pytest.raises(ValueError, match="broadcastable"):
        SP.forward_kinematics(np.full((5, 6), 0.6), T_guess=np.broadcast_to(np.eye(4),
                                                                            (3, 4, 4)))


# ----------------------------------------------------------------- Jacobian
def test_jacobian_matches_finite_differences(rng: np.random.Generator) -> None:
    T = random_poses(SP, 20, rng)
    J = SP.jacobian(T)
    h = 1e-6
    fd = np.empty_like(J)
    for k in range(6):
        step = np.zeros(6)
        step[k] = h

        def moved(s: float, k: int = k) -> np.ndarray:
            out = T.copy()
            twist = np.zeros(6)
            twist[k] = s
            out[:, :3, 3] += twist[:3]
            out[:, :3, :3] = matrix_from_axis_angle(np.where(np.any(twist[3:]), twist[3:],
                                                             [1.0, 0, 0]),
                                                    np.linalg.norm(twist[3:])) @ T[:, :3, :3]
            return SP.inverse_kinematics(out, strict=False)

        fd[..., k] = (moved(h) - moved(-h)) / (2 * h)
    np.testing.assert_allclose(J, fd, atol=1e-8)


def test_jacobian_rows_are_unit_leg_and_moment_terms(rng: np.random.Generator) -> None:
    T = random_poses(SP, 10, rng)
    J = SP.jacobian(T)
    d = SP.leg_vectors(T)
    u = d / np.linalg.norm(d, axis=-1, keepdims=True)
    r = SP.attachment_points(T) - T[:, None, :3, 3]
    np.testing.assert_allclose(J[..., :3], u, atol=1e-15)
    np.testing.assert_allclose(J[..., 3:], np.cross(r, u), atol=1e-15)


def test_fichter_singularity_at_ninety_degrees_yaw() -> None:
    # Fichter (1986): the symmetric platform is singular when turned by 90 degrees about
    # its vertical axis, at any height
    H = SP.home_pose()
    assert SP.condition_number(H) < 10.0
    kappa = [SP.condition_number(H @ tf.rot_z(np.deg2rad(a))) for a in (60, 80, 89, 90)]
    assert kappa[0] < kappa[1] < kappa[2] < 1e3 < 1e12 < kappa[3]
    with pytest.raises(SingularityError, match="singular pose"):
        SP.actuator_forces(H @ tf.rot_z(np.pi / 2), [0, 0, 100.0, 0, 0, 0])


# ------------------------------------------------------------------- statics
def test_actuator_forces_balance_the_wrench(rng: np.random.Generator) -> None:
    T = random_poses(SP, 50, rng)
    w = rng.normal(size=(50, 6)) * [100, 100, 500, 20, 20, 20]
    tau = SP.actuator_forces(T, w)
    u = SP.leg_vectors(T)
    u /= np.linalg.norm(u, axis=-1, keepdims=True)
    r = SP.attachment_points(T) - T[:, None, :3, 3]
    np.testing.assert_allclose(np.einsum("ni,nij->nj", tau, u), w[:, :3], atol=1e-9)
    np.testing.assert_allclose(np.einsum("ni,nij->nj", tau, np.cross(r, u)), w[:, 3:],
                               atol=1e-9)
    # virtual work: tau . l_dot = w . twist for any twist
    twist = rng.normal(size=(50, 6))
    ldot = np.einsum("nij,nj->ni", SP.jacobian(T), twist)
    np.testing.assert_allclose(np.sum(tau * ldot, axis=1), np.sum(w * twist, axis=1),
                               rtol=1e-9, atol=1e-9)


def test_actuator_forces_carry_a_weight_symmetrically() -> None:
    # 600 N upwards on the platform at home: six equal forces with 6 tau u_z = 600
    tau = SP.actuator_forces(SP.home_pose(), [0, 0, 600.0, 0, 0, 0])
    uz = SP.home_pose()[2, 3] / 0.65
    np.testing.assert_allclose(tau, 100.0 / uz, rtol=1e-12)


# ------------------------------------------------------------- assembly modes
def test_all_solutions_of_the_sample_length_vector() -> None:
    lengths = SP.inverse_kinematics(SP.home_pose())
    poses = SP.all_solutions(lengths, 1000, rng=0)
    # every pose found closes all six legs and they are pairwise distinct
    np.testing.assert_allclose(SP.inverse_kinematics(poses, strict=False),
                               np.broadcast_to(lengths, (len(poses), 6)), atol=1e-10)
    for i in range(len(poses)):
        for j in range(i):
            assert np.max(np.abs(poses[i] - poses[j])) > 1e-4
    # the home pose is the highest mode; modes come in mirror pairs about the base plane
    np.testing.assert_allclose(poses[0], SP.home_pose(), atol=1e-9)
    mirror = np.diag([1.0, 1.0, -1.0])
    for T in poses:
        # reflecting the platform joints through z = 0 gives another mode of the list
        q = mirror @ (T[:3, :3] @ SP.platform_points.T + T[:3, 3:4])
        assert any(np.allclose(q, K[:3, :3] @ SP.platform_points.T + K[:3, 3:4], atol=1e-8)
                   for K in poses)
    # the number reported in the docs and the tour: 8 real assembly modes, 4 above
    assert len(poses) == 8
    assert len(SP.all_solutions(lengths, 1000, rng=0, above_base=True)) == 4


def test_all_solutions_agree_with_scipy_multistart() -> None:
    """scipy.optimize.least_squares on the 6 leg equations (position + rotation vector,
    numerical Jacobian) from independent random starts finds no mode robotik missed."""
    lengths = SP.inverse_kinematics(SP.home_pose())
    ours = SP.all_solutions(lengths, 1000, rng=0)
    gen = np.random.default_rng(99)

    def legs(x: np.ndarray) -> np.ndarray:
        R = Rotation.from_rotvec(x[3:]).as_matrix()
        return np.linalg.norm(x[:3] + SP.platform_points @ R.T - SP.base_points, axis=1) - lengths

    found = 0
    for _ in range(100):
        x0 = np.concatenate([gen.uniform(-0.8, 0.8, 3), Rotation.random(random_state=gen)
                             .as_rotvec()])
        sol = least_squares(legs, x0, xtol=1e-15, ftol=1e-15, gtol=1e-15)
        if np.max(np.abs(sol.fun)) > 1e-10:
            continue
        found += 1
        T = tf.transform_from(Rotation.from_rotvec(sol.x[3:]).as_matrix(), sol.x[:3])
        assert any(np.allclose(T, K, atol=1e-6) for K in ours)
    assert found > 15


def test_general_platform_modes_close_the_legs(rng: np.random.Generator) -> None:
    b = rng.uniform(-1, 1, (6, 3)) * [1, 1, 0.2]
    a = rng.uniform(-0.6, 0.6, (6, 3)) * [1, 1, 0.3]
    sp = StewartPlatform(b, a)
    lengths = sp.inverse_kinematics(tf.trans_z(1.0) @ tf.rot_x(0.2))
    poses = sp.all_solutions(lengths, 400, rng=rng)
    assert len(poses) >= 1 and len(poses) <= 40
    np.testing.assert_allclose(sp.inverse_kinematics(poses), np.broadcast_to(lengths,
                               (len(poses), 6)), atol=1e-10)


# ------------------------------------------------------------------ bad input
def test_collinear_points_rejected() -> None:
    line = np.outer(np.linspace(-1, 1, 6), [1.0, 0.5, 0.0])
    with pytest.raises(ValueError, match="Expected base_points not all on one line"):
        StewartPlatform(line, SP.platform_points)
    with pytest.raises(ValueError, match="Expected platform_points not all on one line"):
        StewartPlatform(SP.base_points, np.zeros((6, 3)))


def test_bad_shapes_and_values() -> None:
    with pytest.raises(ValueError, match=r"Expected base_points .* with shape \(6, 3\)"):
        StewartPlatform(np.zeros((5, 3)), SP.platform_points)
    bad = SP.platform_points.copy()
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match="Expected platform_points with finite entries"):
        StewartPlatform(SP.base_points, bad)
    with pytest.raises(ValueError, match="leg_range"):
        StewartPlatform(SP.base_points, SP.platform_points, leg_range=(0.9, 0.4))
    with pytest.raises(ValueError, match="leg_range"):
        StewartPlatform(SP.base_points, SP.platform_points, leg_range=(-1.0, 0.4))
    with pytest.raises(ValueError, match="leg_range"):
        StewartPlatform(SP.base_points, SP.platform_points, leg_range=0.5)  # type: ignore
    with pytest.raises(ValueError, match="Expected lengths > 0"):
        SP.forward_kinematics([0.6, 0.6, 0.0, 0.6, 0.6, 0.6])
    with pytest.raises(ValueError, match="Expected lengths > 0"):
        SP.all_solutions([0.6, 0.6, -0.1, 0.6, 0.6, 0.6], 10, rng=0)
    with pytest.raises(ValueError, match=r"Expected lengths with shape \(\.\.\., 6\)"):
        SP.forward_kinematics([0.6] * 5)
    with pytest.raises(ValueError, match="Expected lengths with finite entries, got NaN"):
        SP.forward_kinematics([0.6, np.nan, 0.6, 0.6, 0.6, 0.6])
    with pytest.raises(ValueError, match="T_guess"):
        SP.forward_kinematics([0.6] * 6, T_guess=np.eye(3))
    with pytest.raises(ValueError, match=r"Expected T \(homogeneous transform\)"):
        SP.inverse_kinematics(np.eye(3))
    with pytest.raises(ValueError, match="rotation"):
        SP.jacobian(np.diag([2.0, 1.0, 1.0, 1.0]))
    with pytest.raises(ValueError, match=r"Expected wrench with shape \(\.\.\., 6\)"):
        SP.actuator_forces(SP.home_pose(), [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="base_angle"):
        StewartPlatform.hexagonal(0.5, 0.3, np.deg2rad(130.0), 0.1)
    with pytest.raises(ValueError, match="platform_radius"):
        StewartPlatform.hexagonal(0.5, 0.0, 0.1, 0.1)


def test_platform_is_immutable() -> None:
    with pytest.raises(ValueError, match="read-only"):
        SP.base_points[0, 0] = 1.0


def test_all_solutions_empty_when_no_assembly_exists() -> None:
    poses = SP.all_solutions(np.full(6, 0.01), 50, rng=0, max_iterations=20)
    assert poses.shape == (0, 4, 4)


@given(st.floats(-0.08, 0.08), st.floats(-0.08, 0.08), st.floats(-0.08, 0.08),
       st.floats(-0.2, 0.2), st.floats(-0.2, 0.2), st.floats(-0.2, 0.2))
def test_fk_of_ik_property(x: float, y: float, z: float, a: float, b: float, c: float) -> None:
    T = SP.home_pose() @ tf.trans_x(x) @ tf.trans_y(y) @ tf.trans_z(z)
    T = T @ tf.rot_z(c) @ tf.rot_y(b) @ tf.rot_x(a)
    res = SP.forward_kinematics(SP.inverse_kinematics(T, strict=False))
    assert res.success and res.residual <= 1e-12
    np.testing.assert_allclose(res.T, T, atol=1e-9)


def test_zero_length_leg_rejected_by_jacobian() -> None:
    # platform joints on the base joints at T = I: every leg has length 0, u is undefined
    sp = StewartPlatform(SP.base_points, SP.base_points)
    with pytest.raises(ValueError, match="legs of nonzero length"):
        sp.jacobian(np.eye(4))


def test_single_length_vector_path_equals_batch_path(rng: np.random.Generator) -> None:
    """One length vector runs Newton on Python floats, a batch on numpy stacks: the same
    steps, so the same iterations, and poses equal to rounding, with and without a guess."""
    T = random_poses(SP, 6, rng)
    lengths = SP.inverse_kinematics(T)
    guess = perturb(T, rng, 0.02)
    for guess_k in (None, *guess):
        batch = SP.forward_kinematics(lengths, T_guess=guess_k if guess_k is None else
                                      np.broadcast_to(guess_k, (6, 4, 4)))
        for k in range(6):
            one = SP.forward_kinematics(lengths[k], T_guess=guess_k)
            assert one.iterations == batch.iterations[k] and one.success
            np.testing.assert_allclose(one.T, batch.T[k], rtol=0, atol=1e-14)
            np.testing.assert_allclose(one.residual, batch.residual[k], rtol=0, atol=1e-15)


def test_newton_with_a_singular_start_reports_failure() -> None:
    # platform joints on the base joints at T = I: every leg has length 0 and the Newton
    # matrix is zero; the least-squares step (pinv) is 0, so no progress and no exception
    sp = StewartPlatform(SP.base_points, SP.base_points)
    for lengths in (np.full(6, 0.5), np.full((1, 6), 0.5)):
        res = sp.forward_kinematics(lengths, T_guess=np.eye(4), max_iterations=5)
        assert not np.any(res.success) and np.all(res.iterations == 5)
        np.testing.assert_allclose(res.residual, 0.5)


@pytest.mark.parametrize("call, match", [
    (lambda: SP.forward_kinematics(np.full(6, 0.65), max_iterations=2.5),
     r"max_iterations to be an integer >= 0, got 2.5"),
    (lambda: SP.forward_kinematics(np.full((2, 6), 0.65), max_iterations=-1),
     r"max_iterations to be an integer >= 0, got -1"),
    (lambda: SP.all_solutions(np.full(6, 0.65), 2.5), r"n_starts to be an integer >= 1"),
    (lambda: SP.all_solutions(np.full(6, 0.65), True), r"n_starts to be an integer >= 1"),
    (lambda: SP.all_solutions(np.full(6, 0.65), 5, max_iterations=-1),
     r"max_iterations to be an integer >= 0"),
    (lambda: StewartPlatform(SP.base_points, SP.platform_points, leg_range=("a", 1.0)),
     r"leg_range as two numbers"),
    (lambda: SP.forward_kinematics([0.6] * 5 + [np.inf]), "lengths with finite entries, got inf"),
])
def test_counts_and_ranges_are_checked_not_truncated(call: Callable[[], object],
                                                     match: str) -> None:
    with pytest.raises(ValueError, match=match):
        call()


def test_home_pose_when_no_lift_reaches_mid_stroke() -> None:
    # joints 0.34 m apart sideways, stroke 0.1..0.2 m: no lift gives 0.15 m legs, so the
    # home pose is the height with the shortest legs (documented), here the base plane
    sp = StewartPlatform(SP.base_points, SP.platform_points, leg_range=(0.1, 0.2))
    np.testing.assert_array_equal(sp.home_pose(), np.eye(4))
    # with a stroke that can be reached, the mean squared length is mid-stroke
    np.testing.assert_allclose(np.mean(SP.inverse_kinematics(SP.home_pose()) ** 2), 0.65**2)


def test_tolerance_is_relative_to_the_leg_lengths() -> None:
    # the same platform in millimetres: Newton converges with the default tol, and the
    # residual is below tol * max(1, max l) = 1e-12 * 650 mm
    mm = StewartPlatform(SP.base_points * 1000.0, SP.platform_points * 1000.0)
    T = tf.trans_z(620.0) @ tf.rot_x(0.1) @ tf.trans_x(30.0)
    lengths = mm.inverse_kinematics(T)
    res = mm.forward_kinematics(lengths, T_guess=tf.trans_z(600.0))
    assert res.success
    assert res.residual <= 1e-12 * lengths.max()
    np.testing.assert_allclose(res.T, T, atol=1e-9 * 1000.0)


def test_two_legs_between_the_same_points_rejected() -> None:
    b, a = SP.base_points.copy(), SP.platform_points.copy()
    b[3], a[3] = b[1], a[1]
    with pytest.raises(ValueError, match="legs 1 and 3 joining the same base_points"):
        StewartPlatform(b, a)
    # a 3-3 layout shares joints pairwise on one body only: allowed
    StewartPlatform.hexagonal(0.5, 0.3, 0.0, np.deg2rad(20.0))


# ------------------------------------------------------- "valid" is always verified
def test_fk_success_is_the_inverse_kinematics_of_the_returned_pose(
        rng: np.random.Generator) -> None:
    """From poor starts (random orientations, few steps) some items converge and some do
    not; success is exactly where the public IK of the returned pose (which also checks
    that T is a rigid transform) gives the lengths back, and the residual is IK's error."""
    n = 400
    T = random_poses(SP, n, rng)
    lengths = SP.inverse_kinematics(T, strict=False)
    guess = tf.transform_from(matrix_from_axis_angle(rng.normal(size=(n, 3)),
                                                     rng.uniform(0.0, 2.5, n)),
                              SP.home_pose()[:3, 3] + rng.uniform(-0.3, 0.3, (n, 3)))
    res = SP.forward_kinematics(lengths, T_guess=guess, max_iterations=6)
    assert 50 < res.success.sum() < n - 50
    error = np.abs(SP.inverse_kinematics(res.T, strict=False) - lengths).max(axis=-1)
    np.testing.assert_array_equal(res.residual, error)
    np.testing.assert_array_equal(res.success, error <= 1e-12 * np.maximum(1.0,
                                                                           lengths.max(-1)))
    for k in np.flatnonzero(~res.success)[:5]:  # the single call agrees
        one = SP.forward_kinematics(lengths[k], T_guess=guess[k], max_iterations=6)
        assert one.success is False and one.residual == res.residual[k]
        assert f"not converged after {one.iterations} iterations" in one.message
    # every pose all_solutions reports is verified the same way
    modes = SP.all_solutions(lengths[0], 200, rng=1)
    assert len(modes) > 0
    assert np.abs(SP.inverse_kinematics(modes, strict=False) - lengths[0]).max() <= 1e-12


def test_length_and_broadcast_errors_name_the_argument() -> None:
    with pytest.raises(ValueError, match=r"Expected lengths > 0, got 0\.0 for leg 2$"):
        SP.forward_kinematics([0.6, 0.6, 0.0, 0.6, 0.6, 0.6])
    with pytest.raises(ValueError, match=r"Expected lengths > 0, got -0\.1 for leg 4 at "
                                         r"index \(1,\)"):
        SP.forward_kinematics([[0.6] * 6, [0.6] * 4 + [-0.1, 0.6]])
    with pytest.raises(ValueError, match=r"Expected lengths with shape \(6,\), got shape "
                                         r"\(2, 6\)"):
        SP.all_solutions(np.full((2, 6), 0.6), 10, rng=0)
    with pytest.raises(ValueError, match=r"Expected T \(\.\.\., 4, 4\) and wrench \(\.\.\., 6\) "
                                         r"with broadcastable batch shapes, got \(2, 4, 4\) "
                                         r"and \(3, 6\)"):
        SP.actuator_forces(np.stack([SP.home_pose()] * 2), np.zeros((3, 6)))
    with pytest.raises(ValueError, match=r"Expected tol > 0, got -1\.0"):
        SP.forward_kinematics([0.6] * 6, tol=-1.0)
    with pytest.raises(UnreachablePoseError, match=r"Pose at index \(1,\) needs leg 0 at "
                                                   r"length 1\.5\d*, outside leg_range "
                                                   r"\(0\.45, 0\.85\)"):
        SP.inverse_kinematics(np.stack([SP.home_pose(), tf.trans_z(1.5)]))
