"""DeltaRobot: closed-form IK and FK, round trips, Jacobians, singularities, bad input."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from robotik.errors import SingularityError, UnreachablePoseError
from robotik.parallel import DeltaRobot

ROBOT = DeltaRobot(base_radius=0.2, effector_radius=0.05, upper_arm=0.3, forearm=0.8)
LO, HI = np.deg2rad(-30.0), np.deg2rad(75.0)


def arm_terms(robot: DeltaRobot, p: np.ndarray) -> tuple[np.ndarray, ...]:
    """The arm equation a cos(t) - c sin(t) = k of each arm (..., 3), transcribed from the
    documented geometry: effector joint relative to the motor axis, radial a, tangential b,
    vertical c."""
    phi = np.deg2rad([0.0, 120.0, 240.0])
    x, y, z = p[..., 0:1], p[..., 1:2], p[..., 2:3]
    a = x * np.cos(phi) + y * np.sin(phi) + robot.effector_radius - robot.base_radius
    b = y * np.cos(phi) - x * np.sin(phi)
    c = np.broadcast_to(z, a.shape)
    k = (a * a + b * b + c * c + robot.upper_arm**2 - robot.forearm**2) / (2 * robot.upper_arm)
    return a, c, k


def assert_same_angles(single: np.ndarray, batch: np.ndarray) -> None:
    """A single call and a batch run the same kernel, on Python floats (math) and on numpy
    columns: math.atan2 and numpy's vectorised arctan2 may round differently in the last
    bit, so the angles agree to 2 ulp (not always bit for bit)."""
    np.testing.assert_array_max_ulp(single, batch, maxulp=2)


def assert_same_positions(single: np.ndarray, batch: np.ndarray) -> None:
    """The same for positions and Jacobian factors (sin, cos and sqrt only): bit for bit
    where math and numpy round sin and cos alike (as here), within 1e-15 m in any case."""
    np.testing.assert_allclose(single, batch, rtol=0, atol=1e-15)


def regular_samples(robot: DeltaRobot, n: int, rng: np.random.Generator,
                    margin: float = 1e-2) -> tuple[np.ndarray, np.ndarray]:
    """Actuator angles away from both singularity kinds, and their effector positions."""
    theta = rng.uniform(LO, HI, size=(n, 3))
    p = robot.forward_kinematics(theta, strict=False)
    keep = ~np.isnan(p[:, 0])
    direct, inverse = robot.singularity_measures(theta[keep])
    good = (direct > margin) & (inverse > margin)
    return theta[keep][good], p[keep][good]


# ------------------------------------------------------------------ round trips
def test_round_trip_ten_thousand_poses(rng: np.random.Generator) -> None:
    theta, p = regular_samples(ROBOT, 10_000, rng)
    assert len(p) > 9000
    assert np.all(p[:, 2] < 0.0)  # the default branch is below the base
    theta_back = ROBOT.inverse_kinematics(p)
    # FK(IK(x)) = x for every workspace point
    np.testing.assert_allclose(ROBOT.forward_kinematics(theta_back), p, rtol=0, atol=1e-10)
    # IK(FK(theta)) = theta where the sampled theta is the elbow-out root;
    # otherwise theta is the other root of the same arm equation, with smaller cos(theta)
    same = np.abs(theta_back - theta) < 1e-9
    assert same.mean() > 0.95
    assert np.all(np.cos(theta_back[~same]) > np.cos(theta[~same]))
    np.testing.assert_allclose(theta_back[same.all(axis=1)], theta[same.all(axis=1)],
                               rtol=0, atol=1e-10)


def test_elbow_out_branch_has_larger_radial_elbow(rng: np.random.Generator) -> None:
    _, p = regular_samples(ROBOT, 500, rng)
    theta = ROBOT.inverse_kinematics(p)
    elbows = ROBOT.elbows(theta)
    radial = np.linalg.norm(elbows[..., :2], axis=-1)
    # the other root: reflect the elbow about the line motor axis -> effector joint
    a, c, k = arm_terms(ROBOT, p)
    psi = np.arctan2(-c, a)
    other = 2.0 * psi - theta
    other_radial = ROBOT.base_radius + ROBOT.upper_arm * np.cos(other)
    assert np.all(radial >= other_radial - 1e-12)
    # both roots satisfy the arm equation a cos - c sin = k
    np.testing.assert_allclose(a * np.cos(other) - c * np.sin(other), k, atol=1e-12)
    # and the other root is what the elbow-in mode returns, where it is reachable
    inward = ROBOT.inverse_kinematics(p, elbow="in", strict=False)
    ok = ~np.isnan(inward[:, 0])
    assert ok.sum() > 100
    np.testing.assert_allclose(np.cos(inward[ok]), np.cos(other[ok]), atol=1e-9)
    np.testing.assert_allclose(np.sin(inward[ok]), np.sin(other[ok]), atol=1e-9)


def test_points_above_the_base_plane_are_unreachable(rng: np.random.Generator) -> None:
    # The effector works below the base (z < 0). Above it the arm equations can still
    # have real roots (a mirror image of the workspace exists mathematically), but the
    # robot cannot put its effector there: reachable is False and IK raises, saying why.
    p = np.column_stack([rng.uniform(-0.3, 0.3, 2000), rng.uniform(-0.3, 0.3, 2000),
                         rng.uniform(0.0, 0.6, 2000)])
    p[0] = [0.0, 0.0, 0.0]  # the base plane itself is not below it
    a, c, k = arm_terms(ROBOT, p)
    roots = np.all(k * k <= a * a + c * c, axis=-1)
    assert roots.sum() > 100  # the mirror image: every arm equation solvable
    for elbow in ("out", "in"):
        assert not np.any(ROBOT.reachable(p, elbow=elbow))
        assert np.all(np.isnan(ROBOT.inverse_kinematics(p, strict=False, elbow=elbow)))
    with pytest.raises(UnreachablePoseError, match=r"expected p below the base plane "
                                                   r"\(z < 0.*got z = 0\.0"):
        ROBOT.inverse_kinematics(p[0])
    with pytest.raises(UnreachablePoseError, match=r"at index \(0,\).*below the base plane"):
        ROBOT.inverse_kinematics(p[roots])


def test_geometry_lengths_hold(rng: np.random.Generator) -> None:
    theta, p = regular_samples(ROBOT, 200, rng)
    elbows = ROBOT.elbows(theta)
    upper = np.linalg.norm(elbows - ROBOT.base_joints, axis=-1)
    fore = np.linalg.norm(ROBOT.effector_joints(p) - elbows, axis=-1)
    np.testing.assert_allclose(upper, ROBOT.upper_arm, atol=1e-12)
    np.testing.assert_allclose(fore, ROBOT.forearm, atol=1e-12)
    # the motor axes are tangential, so each upper arm moves in its radial plane
    along_axis = np.einsum("...ij,ij->...i", elbows - ROBOT.base_joints, ROBOT.actuator_axes)
    np.testing.assert_allclose(along_axis, 0.0, atol=1e-12)


def test_positive_angle_turns_arm_down() -> None:
    down = ROBOT.elbows(np.deg2rad([10.0, 10.0, 10.0]))
    up = ROBOT.elbows(np.deg2rad([-10.0, -10.0, -10.0]))
    assert np.all(down[:, 2] < 0.0) and np.all(up[:, 2] > 0.0)
    np.testing.assert_allclose(np.degrees(ROBOT.actuator_angles), [0.0, 120.0, 240.0])


def test_both_branches_satisfy_constraints(rng: np.random.Generator) -> None:
    theta, _ = regular_samples(ROBOT, 100, rng)
    pp = ROBOT.forward_kinematics(theta, both=True)
    assert pp.shape == (len(theta), 2, 3)
    assert np.all(pp[:, 0, 2] < pp[:, 1, 2])
    for k in range(2):
        fore = np.linalg.norm(ROBOT.effector_joints(pp[:, k]) - ROBOT.elbows(theta), axis=-1)
        np.testing.assert_allclose(fore, ROBOT.forearm, atol=1e-12)


@given(st.floats(-0.3, 0.3), st.floats(-0.3, 0.3), st.floats(-0.95, -0.35))
def test_fk_of_ik_property(x: float, y: float, z: float) -> None:
    p = np.array([x, y, z])
    if not ROBOT.reachable(p):
        with pytest.raises(UnreachablePoseError, match="outside the Delta workspace"):
            ROBOT.inverse_kinematics(p)
        assert np.all(np.isnan(ROBOT.inverse_kinematics(p, strict=False)))
        return
    theta = ROBOT.inverse_kinematics(p)
    if min(ROBOT.singularity_measures(theta)) < 1e-6:
        return
    both = ROBOT.forward_kinematics(theta, both=True)
    # p is one of the two assembly modes (the lower one unless p is above the centres)
    assert min(np.max(np.abs(both[0] - p)), np.max(np.abs(both[1] - p))) < 1e-9


# ------------------------------------------- reachable <=> IK succeeds <=> FK(IK) = p
@pytest.mark.parametrize("elbow", ["out", "in"])
def test_dense_sweep_reachable_iff_ik_succeeds_iff_fk_reproduces(elbow: str) -> None:
    """A 61 x 61 x 41 grid over and beyond the workspace, for both elbow modes.

    reachable(p) is exactly where IK succeeds (non-NaN, and the strict single call does not
    raise), and there FK(IK(p)) = p within the stated tolerance. The verdicts are checked
    against an independent transcription of the arm equation: every reachable point has
    real roots, lies below the base and is the lower FK branch of its roots; every point
    with real roots below the base that is reported unreachable is the *upper* branch
    (the other assembly mode) or a direct-kinematics singularity.
    """
    robot = DeltaRobot(0.2, 0.05, 0.3, 0.8, elbow=elbow)
    other = "in" if elbow == "out" else "out"
    assert DeltaRobot(0.2, 0.05, 0.3, 0.8, elbow=other).inverse_kinematics(
        [0.0, 0.0, -0.7], elbow=elbow).tolist() == robot.inverse_kinematics(
        [0.0, 0.0, -0.7]).tolist()  # the keyword overrides the robot's mode
    xy, z = np.linspace(-1.2, 1.2, 61), np.linspace(-1.3, 0.3, 41)
    p = np.stack(np.meshgrid(xy, xy, z, indexing="ij"), axis=-1).reshape(-1, 3)
    mask = robot.reachable(p)
    theta = robot.inverse_kinematics(p, strict=False)
    valid = ~np.isnan(theta).any(axis=-1)
    np.testing.assert_array_equal(mask, valid)
    assert 15_000 < mask.sum() < 25_000
    tol = 1e-9 * (0.2 + 0.3 + 0.8)  # the default tol times the robot size (m)
    assert np.abs(robot.forward_kinematics(theta[mask]) - p[mask]).max() <= tol
    # the independent verdict
    a, c, k = arm_terms(robot, p)
    rho2 = a * a + c * c
    roots = np.all(k * k < rho2 * (1.0 - 1e-9), axis=-1)
    no_roots = np.any(k * k > rho2 * (1.0 + 1e-9), axis=-1)
    assert not np.any(~roots & ~no_roots)  # no grid point on the boundary within 1e-9
    below = p[:, 2] < 0.0
    assert not np.any(mask & (no_roots | ~below))
    sign = 1.0 if elbow == "out" else -1.0
    t = np.arctan2(-c, a) - sign * np.arccos(np.clip(k / np.sqrt(rho2), -1.0, 1.0))
    cand = roots & below
    branches = robot.forward_kinematics(t[cand], both=True, strict=False)
    lower = np.abs(branches[:, 0] - p[cand]).max(axis=-1)
    upper = np.abs(branches[:, 1] - p[cand]).max(axis=-1)
    ok = mask[cand]
    assert lower[ok].max() <= 1e-12
    singular = np.isnan(upper)
    assert (~ok).sum() > 50 and np.all(upper[~ok & ~singular] <= 1e-12)
    for th in t[cand][~ok & singular]:
        with pytest.raises(SingularityError, match="centres on one line"):
            robot.forward_kinematics(th)
    # strict single calls raise exactly where the batch says unreachable
    rng = np.random.default_rng(5)
    picks = np.concatenate([rng.choice(np.flatnonzero(mask), 40),
                            rng.choice(np.flatnonzero(cand & ~mask), 20),
                            rng.choice(np.flatnonzero(~cand), 20)])
    for i in picks:
        if mask[i]:
            assert_same_angles(robot.inverse_kinematics(p[i]), theta[i])
        else:
            with pytest.raises(UnreachablePoseError, match="outside the Delta workspace"):
                robot.inverse_kinematics(p[i])


def test_other_assembly_mode_is_reported_with_its_reason() -> None:
    # the upper FK branch of angles whose two branches both lie below the base
    theta = np.deg2rad([70.0, 70.0, 70.0])
    robot = DeltaRobot(0.2, 0.05, 0.3, 0.3)
    lower, upper = robot.forward_kinematics(theta, both=True)
    assert upper[2] < 0.0 and lower[2] < upper[2]
    assert robot.reachable(lower) and not robot.reachable(upper)
    with pytest.raises(UnreachablePoseError,
                       match=r"in the elbow-out mode: the forward kinematics of the solved "
                             r"angles misses p by more than 1e-09 m \(p is in the other "
                             r"assembly mode"):
        robot.inverse_kinematics(upper)
    with pytest.raises(UnreachablePoseError, match=r"at index \(1,\).*other assembly mode"):
        robot.inverse_kinematics([lower, upper])


# ---------------------------------------------------------- reference values
def test_symmetric_pose_by_hand() -> None:
    # all arms horizontal: the sphere centres are on a circle of radius R - r + rf at z = 0,
    # so p = (0, 0, -sqrt(re^2 - (R - r + rf)^2))
    radius = 0.2 - 0.05 + 0.3
    np.testing.assert_allclose(ROBOT.forward_kinematics([0.0, 0.0, 0.0]),
                               [0.0, 0.0, -math.sqrt(0.8**2 - radius**2)], atol=1e-15)
    # and the IK of a point on the axis is the same angle for all arms, from the arm
    # equation in its plane: (a - rf cos t)^2 + (c + rf sin t)^2 = re^2
    t = ROBOT.inverse_kinematics([0.0, 0.0, -0.7])
    a, c = 0.05 - 0.2, -0.7
    np.testing.assert_allclose((a - 0.3 * np.cos(t)) ** 2 + (c + 0.3 * np.sin(t)) ** 2, 0.64,
                               atol=1e-14)
    np.testing.assert_allclose(t, t[0])


def zavatsky_ik(x0: float, y0: float, z0: float, e: float, f: float, re: float,
                rf: float) -> np.ndarray:
    """The inverse kinematics as published in M. Zavatsky's tutorial "Delta robot
    kinematics" (Trossen Robotics forum, 2009), in its own frame and notation: triangle sides
    e, f (mm), first arm in the YZ plane on the -y side, the other two at +-120 degrees,
    each arm solved by intersecting its circle with the forearm sphere (the elbow with the
    smaller y, i.e. farther out, is kept)."""

    def angle_yz(x: float, y: float, z: float) -> float:
        y1 = -0.5 * f / math.sqrt(3.0)           # motor axis
        y -= 0.5 * e / math.sqrt(3.0)            # shift the centre to the effector joint
        a = (x * x + y * y + z * z + rf * rf - re * re - y1 * y1) / (2.0 * z)
        b = (y1 - y) / z
        d = -(a + b * y1) ** 2 + rf * (b * b * rf + rf)
        assert d >= 0.0
        yj = (y1 - a * b - math.sqrt(d)) / (b * b + 1.0)
        zj = a + b * yj
        return math.degrees(math.atan(-zj / (y1 - yj))) + (180.0 if yj > y1 else 0.0)

    c120, s120 = -0.5, math.sqrt(3.0) / 2.0
    return np.array([
        angle_yz(x0, y0, z0),
        angle_yz(x0 * c120 + y0 * s120, y0 * c120 - x0 * s120, z0),
        angle_yz(x0 * c120 - y0 * s120, y0 * c120 + x0 * s120, z0),
    ])


def test_against_zavatsky_tutorial() -> None:
    """Dimensions from the tutorial (e = 115, f = 457.3, re = 232, rf = 112 mm).

    The tutorial publishes the dimensions and the algorithm but no numeric angle/position
    pair, so the check compares robotik with an independent transcription of the
    tutorial's equations in the tutorial's own frame (first arm on -y): robotik's frame is
    the tutorial's turned by +90 degrees about z, and the radii are side / (2 sqrt 3).

    A second search for a published Delta pair (textbook and lecture-note examples such
    as R. L. Williams II, "The Delta Parallel Robot: Kinematics Solutions", Ohio
    University, 2016, and open-source tests) found none whose numbers could be read and
    checked here, so no published angle/position pair is asserted; the Stewart platform
    has one (Wolfram System Modeler, see test_parallel_stewart.py).
    """
    e, f, re, rf = 115.0, 457.3, 232.0, 112.0
    robot = DeltaRobot(f / (2.0 * math.sqrt(3.0)), e / (2.0 * math.sqrt(3.0)), rf, re)
    turn = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # Rz(90 deg)
    # by hand: theta = 0 -> z = -sqrt(re^2 - (R - r + rf)^2), R = 132.0111, r = 33.1976 mm
    np.testing.assert_allclose(robot.forward_kinematics([0.0, 0.0, 0.0])[2], -96.8590,
                               atol=1e-4)
    grid = [(0.0, 0.0, -150.0), (30.0, -20.0, -180.0), (-50.0, 40.0, -220.0),
            (60.0, 60.0, -200.0), (-80.0, -30.0, -160.0), (10.0, 90.0, -250.0)]
    for x, y, z in grid:
        tutorial = zavatsky_ik(x, y, z, e, f, re, rf)
        ours = np.degrees(robot.inverse_kinematics(turn @ np.array([x, y, z])))
        np.testing.assert_allclose(ours, tutorial, atol=1e-9)
        back = turn.T @ robot.forward_kinematics(np.deg2rad(tutorial))
        np.testing.assert_allclose(back, [x, y, z], atol=1e-9)


# ------------------------------------------------------------------ Jacobians
def test_jacobian_matches_central_differences(rng: np.random.Generator) -> None:
    theta, _ = regular_samples(ROBOT, 50, rng, margin=0.05)
    J = ROBOT.jacobian(theta)
    h = 1e-6
    fd = np.empty_like(J)
    for k in range(3):
        step = np.zeros(3)
        step[k] = h
        fd[..., k] = (ROBOT.forward_kinematics(theta + step)
                      - ROBOT.forward_kinematics(theta - step)) / (2 * h)
    np.testing.assert_allclose(J, fd, atol=1e-8)


def test_jacobian_factors_relation(rng: np.random.Generator) -> None:
    theta, _ = regular_samples(ROBOT, 50, rng)
    A, B = ROBOT.jacobian_factors(theta)
    # A rows are the forearm vectors, of length re; B is diagonal
    np.testing.assert_allclose(np.linalg.norm(A, axis=-1), ROBOT.forearm, atol=1e-12)
    off = B - np.einsum("...ii->...i", B)[..., None] * np.eye(3)
    assert np.all(off == 0.0)
    J = ROBOT.jacobian(theta)
    np.testing.assert_allclose(A @ J, B, atol=1e-12)
    # inverse relation: theta_dot = B^-1 A p_dot
    pdot = rng.normal(size=(len(theta), 3))
    thdot = np.linalg.solve(B, np.einsum("...ij,...j->...i", A, pdot)[..., None])[..., 0]
    np.testing.assert_allclose(np.einsum("...ij,...j->...i", J, thdot), pdot, atol=1e-9)


def test_type_two_singularity_forearms_coplanar() -> None:
    # equal angles with R - r + rf cos(t) = re: the centres' circle has radius re, so the
    # effector is in the centres' plane and the three forearms are coplanar
    robot = DeltaRobot(0.2, 0.05, 0.3, 0.4)
    t0 = math.acos((0.4 - 0.15) / 0.3)
    theta = [t0, t0, t0]
    direct, inverse = robot.singularity_measures(theta)
    assert direct < 1e-12 < 0.1 < inverse
    assert robot.is_singular(theta)
    with pytest.raises(SingularityError, match="type II"):
        robot.jacobian(theta)
    # both branches coincide there
    both = robot.forward_kinematics(theta, both=True)
    np.testing.assert_allclose(both[0], both[1], atol=1e-6)


def test_type_one_singularity_stretched_arm() -> None:
    # a point on the axis at distance rf + re from every motor axis: all arms stretched
    a = ROBOT.effector_radius - ROBOT.base_radius
    z = -math.sqrt((ROBOT.upper_arm + ROBOT.forearm) ** 2 - a * a)
    theta = ROBOT.inverse_kinematics([0.0, 0.0, z])
    direct, inverse = ROBOT.singularity_measures(theta)
    assert inverse < 1e-12 and direct > 1e-3
    assert ROBOT.is_singular(theta)
    # J exists but has rank 0 here: no actuator rate moves the effector to first order
    np.testing.assert_allclose(ROBOT.jacobian(theta), 0.0, atol=1e-9)
    # just outside: unreachable
    with pytest.raises(UnreachablePoseError):
        ROBOT.inverse_kinematics([0.0, 0.0, z - 1e-6])


def test_regular_pose_is_not_singular() -> None:
    assert not ROBOT.is_singular(np.deg2rad([20.0, 30.0, 40.0]))


# ----------------------------------------------------------- batches, workspace
@pytest.mark.parametrize("shape", [(), (1,), (3, 1, 2)])
def test_batch_equals_loop(shape: tuple[int, ...], rng: np.random.Generator) -> None:
    theta = rng.uniform(0.1, 0.8, size=(*shape, 3))
    p = ROBOT.forward_kinematics(theta)
    t = ROBOT.inverse_kinematics(p)
    J = ROBOT.jacobian(theta)
    d, i = ROBOT.singularity_measures(theta)
    assert p.shape == (*shape, 3) and J.shape == (*shape, 3, 3) and d.shape == shape
    for idx in np.ndindex(*shape):
        assert_same_positions(ROBOT.forward_kinematics(theta[idx]), p[idx])
        assert_same_angles(ROBOT.inverse_kinematics(p[idx]), t[idx])
        np.testing.assert_allclose(J[idx], ROBOT.jacobian(theta[idx]), atol=1e-15)
        np.testing.assert_allclose(i[idx], ROBOT.singularity_measures(theta[idx])[1])


def test_nonstrict_masks_unreachable_rows() -> None:
    p = np.array([[0.0, 0.0, -0.7], [0.0, 0.0, -3.0], [0.1, 0.0, -0.6]])
    theta = ROBOT.inverse_kinematics(p, strict=False)
    np.testing.assert_array_equal(np.isnan(theta).any(axis=1), [False, True, False])
    np.testing.assert_array_equal(ROBOT.reachable(p), [True, False, True])
    with pytest.raises(UnreachablePoseError, match=r"at index \(1,\)"):
        ROBOT.inverse_kinematics(p)
    # forearm 0.3: closes with all arms hanging down, not with all arms horizontal
    short = DeltaRobot(0.2, 0.05, 0.3, 0.3)
    fk = short.forward_kinematics([[1.2, 1.2, 1.2], [0.0, 0.0, 0.0]], strict=False)
    assert not np.isnan(fk[0]).any() and np.isnan(fk[1]).all()
    with pytest.raises(UnreachablePoseError, match=r"at index \(1,\)"):
        short.forward_kinematics([[1.2, 1.2, 1.2], [0.0, 0.0, 0.0]])


def test_collinear_sphere_centres_raise_singularity_error() -> None:
    # R - r + rf cos(theta) = 0 for every arm (cos = -1/2): all three sphere centres lie on
    # the z axis, so the spheres meet in a circle, not in two points
    theta = np.array([2.0, 2.0, -2.0]) * np.pi / 3.0
    for th in (theta, theta[None]):
        with pytest.raises(SingularityError, match="centres on one line"):
            ROBOT.forward_kinematics(th)
        assert np.all(np.isnan(ROBOT.forward_kinematics(th, strict=False)))
        assert ROBOT.forward_kinematics(th, strict=False, both=True).shape == (*th.shape[:-1],
                                                                               2, 3)


def test_single_pose_path_equals_batch_path(rng: np.random.Generator) -> None:
    """One pose runs the kernel on Python floats, a batch on numpy columns: the same
    numbers (to the last bit of math's and numpy's sin, cos and atan2), for both branches,
    and the same NaN rows and errors outside the workspace."""
    theta = np.vstack([rng.uniform(0.1, 0.8, size=(20, 3)), [[0.0, 0.0, 0.0]]])
    both = ROBOT.forward_kinematics(theta, both=True)
    p = both[:, 0]
    back = ROBOT.inverse_kinematics(p)
    A, B = ROBOT.jacobian_factors(theta)
    for k in range(len(theta)):
        assert_same_positions(ROBOT.forward_kinematics(theta[k], both=True), both[k])
        assert_same_angles(ROBOT.inverse_kinematics(list(p[k])), back[k])
        A1, B1 = ROBOT.jacobian_factors(theta[k])
        assert_same_positions(A1, A[k])
        assert_same_positions(B1, B[k])
    short = DeltaRobot(0.2, 0.05, 0.3, 0.1)  # cannot close at theta = 0
    assert short.forward_kinematics([0.0, 0.0, 0.0], both=True, strict=False).shape == (2, 3)
    assert np.all(np.isnan(short.forward_kinematics([0.0, 0.0, 0.0], strict=False)))
    far = [0.0, 0.0, -3.0]
    assert np.all(np.isnan(ROBOT.inverse_kinematics(far, strict=False)))
    with pytest.raises(UnreachablePoseError, match="arm 0 cannot reach"):
        ROBOT.inverse_kinematics(far)


def test_fk_unassemblable_angles_raise() -> None:
    short = DeltaRobot(0.2, 0.05, 0.3, 0.1)  # forearm too short to close at theta = 0
    with pytest.raises(UnreachablePoseError, match="cannot be assembled"):
        short.forward_kinematics([0.0, 0.0, 0.0])


def test_workspace_cloud(rng: np.random.Generator) -> None:
    cloud = ROBOT.workspace(3000, rng=rng)
    assert cloud.ndim == 2 and cloud.shape[1] == 3 and 0 < len(cloud) <= 3000
    assert np.all(cloud[:, 2] < 0.0)
    assert np.all(ROBOT.reachable(cloud))
    np.testing.assert_array_equal(ROBOT.workspace(500, rng=4), ROBOT.workspace(500, rng=4))
    # 120-degree symmetry of the angle box maps onto the cloud's mean at the axis
    np.testing.assert_allclose(cloud[:, :2].mean(axis=0), 0.0, atol=0.01)
    with pytest.raises(ValueError, match="angle_range"):
        ROBOT.workspace(10, rng=0, angle_range=(1.0, 0.0))


# ------------------------------------------------------------------ bad input
@pytest.mark.parametrize("kwargs, name", [
    ({"base_radius": 0.0}, "base_radius"),
    ({"upper_arm": -1.0}, "upper_arm"),
    ({"forearm": float("nan")}, "forearm"),
    ({"effector_radius": -0.1}, "effector_radius"),
])
def test_bad_dimensions(kwargs: dict[str, float], name: str) -> None:
    dims = {"base_radius": 0.2, "effector_radius": 0.05, "upper_arm": 0.3, "forearm": 0.8}
    dims.update(kwargs)
    with pytest.raises(ValueError, match=name):
        DeltaRobot(**dims)


def test_bad_arrays() -> None:
    with pytest.raises(ValueError, match=r"Expected p with shape \(\.\.\., 3\), got shape \(2,\)"):
        ROBOT.inverse_kinematics([0.0, -0.5])
    with pytest.raises(ValueError, match="Expected p with finite entries, got NaN"):
        ROBOT.inverse_kinematics([0.0, np.nan, -0.5])
    with pytest.raises(ValueError, match=r"Expected theta with shape \(\.\.\., 3\)"):
        ROBOT.forward_kinematics(np.zeros((2, 4)))
    with pytest.raises(ValueError, match="Expected theta with finite entries, got inf"):
        ROBOT.jacobian([0.0, np.inf, 0.0])
    with pytest.raises(ValueError, match="tol"):
        ROBOT.is_singular([0.1, 0.2, 0.3], tol=0.0)


@pytest.mark.parametrize("kwargs, match", [
    ({"samples": 2.5}, r"samples to be an integer >= 1, got 2.5"),
    ({"samples": 0}, r"samples to be an integer >= 1, got 0"),
    ({"samples": True}, r"samples to be an integer >= 1, got True"),
    ({"samples": 10, "angle_range": (0.0, 1.0, 2.0)}, r"angle_range as \(low, high\)"),
    ({"samples": 10, "angle_range": (np.nan, 1.0)}, r"angle_range\[0\] to be finite"),
])
def test_workspace_arguments_checked_not_truncated(kwargs: dict, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        ROBOT.workspace(rng=0, **kwargs)
    assert len(ROBOT.workspace(10.0, rng=0)) <= 10  # a whole float is a count


def test_workspace_samples_the_given_angle_range() -> None:
    # a range of width 1e-9 rad around 0.3 rad: every point is (nearly) FK(0.3, 0.3, 0.3)
    cloud = ROBOT.workspace(50, rng=0, angle_range=(0.3, 0.3 + 1e-9))
    assert cloud.shape == (50, 3)
    np.testing.assert_allclose(cloud, np.broadcast_to(ROBOT.forward_kinematics([0.3] * 3),
                                                      (50, 3)), atol=1e-8)


@pytest.mark.parametrize("call, error, match", [
    (lambda: DeltaRobot(0.2, 0.05, 0.3, 0.8, elbow="up"), ValueError,
     r"Expected elbow 'out' or 'in', got 'up'"),
    (lambda: DeltaRobot(0.0, 0.05, 0.3, 0.8), ValueError, r"Expected base_radius > 0, got 0\.0"),
    (lambda: DeltaRobot(0.2, 0.05, 0.3, "long"), ValueError,
     r"Expected forearm to be a number, got 'long'"),
    (lambda: ROBOT.inverse_kinematics([0.0, 0.0, -0.7], elbow="down"), ValueError,
     r"Expected elbow 'out', 'in' or None \(the robot's mode\), got 'down'"),
    (lambda: ROBOT.reachable([0.0, 0.0, -0.7], tol=0.0), ValueError,
     r"Expected tol > 0, got 0\.0"),
    (lambda: ROBOT.forward_kinematics([0.1, 0.2, 0.3], tol=np.inf), ValueError,
     r"Expected tol to be finite, got inf"),
    (lambda: ROBOT.inverse_kinematics([[0.0, 0.0, -0.7], [0.0, 0.0, -3.0]]),
     UnreachablePoseError, r"Position at index \(1,\) is outside the Delta workspace: arm 0 "
                           r"cannot reach it"),
    (lambda: ROBOT.jacobian(np.array([[0.1, 0.2, 0.3], [2.0, 2.0, -2.0]]) * [[1], [np.pi / 3]]),
     SingularityError, r"Actuator angles at index \(1,\) put the three forearm spheres' "
                       r"centres on one line"),
])
def test_bad_input_messages_name_argument_expected_and_actual(
        call: Callable[[], object], error: type[Exception], match: str) -> None:
    with pytest.raises(error, match=match):
        call()
