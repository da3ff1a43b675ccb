"""Third review of robotik.parallel's edges: the assembly modes of the Stewart platform where
two of them meet (Fichter's singular yaw), for a loose tolerance and in another unit of
length, cross-checked against scipy.optimize.least_squares from independent starts."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

import robotik.transforms as tf
from robotik.parallel import StewartPlatform

SP = StewartPlatform.hexagonal(0.5, 0.3, np.deg2rad(20.0), np.deg2rad(20.0),
                               leg_range=(0.45, 0.85))
MIRROR = np.diag([1.0, 1.0, -1.0, 1.0])


def _in_unit(scale: float) -> StewartPlatform:
    """SP drawn in another unit of length (1 m = ``scale`` units), no leg range."""
    return StewartPlatform(SP.base_points * scale, SP.platform_points * scale)


def _pose(yaw: float, scale: float) -> np.ndarray:
    """Home turned by ``yaw`` about z, its position in units of ``scale``."""
    T = SP.home_pose() @ tf.rot_z(yaw)
    T[:3, 3] *= scale
    return T


def _scipy_modes(sp: StewartPlatform, lengths: np.ndarray, n: int) -> list[np.ndarray]:
    """Poses from least_squares on the six leg equations (position, rotation vector;
    numerical Jacobian) from ``n`` random starts, those that close the legs."""
    gen = np.random.default_rng(42)
    scale = float(lengths.max())

    def legs(x: np.ndarray) -> np.ndarray:
        R = Rotation.from_rotvec(x[3:]).as_matrix()
        q = x[:3] * scale + sp.platform_points @ R.T
        return (np.linalg.norm(q - sp.base_points, axis=1) - lengths) / scale

    out = []
    for _ in range(n):
        x0 = np.concatenate([gen.uniform(-1.0, 1.0, 3), Rotation.random(random_state=gen)
                             .as_rotvec()])
        sol = least_squares(legs, x0, xtol=1e-15, ftol=1e-15, gtol=1e-15)
        if np.max(np.abs(sol.fun)) < 1e-12:
            out.append(tf.transform_from(Rotation.from_rotvec(sol.x[3:]).as_matrix(),
                                         sol.x[:3] * scale))
    return out


@pytest.mark.parametrize("scale", [1.0, 1e3])
def test_all_solutions_at_a_singular_pose_reports_each_mode_once(scale: float) -> None:
    """At Fichter's singular yaw (90 degrees) two modes meet in the pose and two in its
    mirror image: two distinct poses. Before: Newton stops within tol of the double root,
    about sqrt(tol) from it, so one mode came back as several poses 1e-6 .. 6e-6 apart: 8
    poses (4 copies of the pose) in m, 402 in mm (merged only within 1e-6 mm)."""
    sp = _in_unit(scale)
    T = _pose(math.pi / 2, scale)
    lengths = sp.inverse_kinematics(T)
    poses = sp.all_solutions(lengths, 1000, rng=0)
    assert len(poses) == 2
    np.testing.assert_allclose(poses[0], T, rtol=0, atol=1e-6 * scale)
    np.testing.assert_allclose(poses[1], MIRROR @ T @ MIRROR, rtol=0, atol=1e-6 * scale)
    np.testing.assert_allclose(sp.inverse_kinematics(poses), np.broadcast_to(lengths, (2, 6)),
                               rtol=0, atol=1e-12 * scale)
    assert len(sp.all_solutions(lengths, 1000, rng=0, above_base=True)) == 1
    # scipy from independent starts: every solution it finds is one of the two
    found = _scipy_modes(sp, lengths, 40)
    assert len(found) >= 10
    for K in found:
        assert min(np.max(np.abs((K - P) / [1, 1, 1, scale]))
                   for P in poses) < 1e-4


def test_all_solutions_near_a_singular_pose_keeps_the_close_twin() -> None:
    """1e-5 rad from the singular yaw the two modes are 2e-5 apart: both are kept (the
    polish does not merge distinct roots), the twin near yaw 90 deg + 1e-5."""
    T = _pose(math.pi / 2 - 1e-5, 1.0)
    lengths = SP.inverse_kinematics(T, strict=False)
    poses = SP.all_solutions(lengths, 1000, rng=0, above_base=True)
    assert len(poses) == 2
    np.testing.assert_allclose(SP.inverse_kinematics(poses, strict=False),
                               np.broadcast_to(lengths, (2, 6)), rtol=0, atol=1e-12)
    yaws = sorted(math.atan2(P[1, 0], P[0, 0]) for P in poses)
    assert yaws[0] == pytest.approx(math.pi / 2 - 1e-5, abs=1e-9)
    assert yaws[1] == pytest.approx(math.pi / 2 + 1e-5, abs=1e-7)


@pytest.mark.parametrize("tol", [1e-6, 1e-8])
@pytest.mark.parametrize("scale", [1.0, 1e3])
def test_all_solutions_count_does_not_depend_on_tol_or_unit(tol: float, scale: float) -> None:
    """The home lengths have 8 real modes (test_parallel_stewart). Before: tol=1e-6 gave 28
    poses in m (Newton's last iterate up to tol from the root), and tol=1e-8 in mm 181."""
    sp = _in_unit(scale)
    lengths = sp.inverse_kinematics(_pose(0.0, scale))
    ref = SP.all_solutions(lengths / scale, 1000, rng=0)
    assert len(ref) == 8
    poses = sp.all_solutions(lengths, 1000, rng=0, tol=tol)
    assert len(poses) == 8
    ref[:, :3, 3] *= scale
    for P in poses:  # the same modes (the order of modes of equal height may differ)
        assert min(np.max(np.abs((P - K) / [1, 1, 1, scale])) for K in ref) < 1e-9
    for i in range(len(poses)):
        for j in range(i):
            assert np.max(np.abs((poses[i] - poses[j]) / [1, 1, 1, scale])) > 1e-4
