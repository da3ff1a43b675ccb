"""Parallel robots: Delta and Stewart kinematics, batched, next to a naive numeric solver.

No library computes Delta or Stewart kinematics to compare with, and the issue sets no
performance targets for parallel robots, so the targets here are this module's own, set
with a margin of several times the time measured on a loaded shared machine:

- the closed-form batches (Delta IK and FK, Stewart IK) and the single-pose paths (which
  run on Python floats, without numpy's per-call overhead) have absolute targets per pose;
- the numeric forward kinematics is timed next to the naive approach a student would
  write: ``scipy.optimize.fsolve`` per pose on the same equations (numerical Jacobian),
  on the same poses. Ratios above 1: robotik faster.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import fsolve
from scipy.spatial.transform import Rotation

import robotik.transforms as tf
from benchmarks._harness import Case
from robotik.parallel import DeltaRobot, StewartPlatform
from robotik.rotations import matrix_from_axis_angle

DELTA = DeltaRobot(0.2, 0.05, 0.3, 0.8)
STEWART = StewartPlatform.hexagonal(0.5, 0.3, np.deg2rad(20.0), np.deg2rad(20.0),
                                    leg_range=(0.45, 0.85))


def _delta_fsolve(theta: np.ndarray, guess: np.ndarray) -> np.ndarray:
    """Naive Delta FK: fsolve on the three forearm-length equations, one pose at a time."""
    out = np.empty_like(guess)
    radial = DELTA.base_joints / DELTA.base_radius  # unit vectors u_i
    for k in range(len(theta)):
        centres = DELTA.elbows(theta[k]) - DELTA.effector_radius * radial  # C_i = E_i - r u_i

        def eqs(p: np.ndarray, c: np.ndarray = centres) -> np.ndarray:
            return np.sum((p - c) ** 2, axis=1) - DELTA.forearm**2

        out[k] = fsolve(eqs, guess[k], xtol=1e-12)
    return out


def _stewart_fsolve(lengths: np.ndarray, x0: np.ndarray) -> np.ndarray:
    """Naive Stewart FK: fsolve on the six leg equations over (p, rotation vector)."""
    out = np.empty((len(lengths), 6))
    for k in range(len(lengths)):

        def eqs(x: np.ndarray, ln: np.ndarray = lengths[k]) -> np.ndarray:
            R = Rotation.from_rotvec(x[3:]).as_matrix()
            q = x[:3] + STEWART.platform_points @ R.T
            return np.linalg.norm(q - STEWART.base_points, axis=1) - ln

        out[k] = fsolve(eqs, x0, xtol=1e-12)
    return out


def make_cases(quick: bool) -> list[Case]:
    rng = np.random.default_rng(7)
    n_big = 20_000 if quick else 100_000
    theta = rng.uniform(np.deg2rad(-20.0), np.deg2rad(70.0), size=(n_big, 3))
    p = DELTA.forward_kinematics(theta)
    one_theta, one_p = theta[0], p[0]

    n_cmp = 50 if quick else 200
    guess = np.tile([0.0, 0.0, -0.7], (n_cmp, 1))

    n_T = 2_000 if quick else 10_000
    R = matrix_from_axis_angle(rng.normal(size=(n_T, 3)), rng.uniform(0.0, 0.25, n_T))
    T = tf.transform_from(R, STEWART.home_pose()[:3, 3] + rng.uniform(-0.1, 0.1, (n_T, 3)))
    lengths = STEWART.inverse_kinematics(T, strict=False)
    inside = STEWART.within_range(lengths)  # poses within the leg strokes
    T, lengths = T[inside], lengths[inside]
    n_T = len(T)
    n_fk = 50 if quick else 200
    x_home = np.concatenate([STEWART.home_pose()[:3, 3], np.zeros(3)])

    return [
        Case(f"Delta IK, batch of {n_big}", robotik=lambda: DELTA.inverse_kinematics(p),
             max_seconds=2e-6, per=n_big, note="closed form, per pose"),
        Case(f"Delta FK, batch of {n_big}", robotik=lambda: DELTA.forward_kinematics(theta),
             max_seconds=2e-6, per=n_big, note="three-sphere intersection, per pose"),
        Case("Delta IK, one pose", robotik=lambda: DELTA.inverse_kinematics(one_p),
             max_seconds=5e-5, note="Python floats"),
        Case("Delta FK, one pose", robotik=lambda: DELTA.forward_kinematics(one_theta),
             max_seconds=5e-5, note="Python floats"),
        Case("Delta Jacobian, one pose", robotik=lambda: DELTA.jacobian(one_theta),
             max_seconds=2e-4, note="FK and factors on Python floats, numpy det and solve"),
        Case(f"Delta FK closed form vs fsolve, {n_cmp} poses",
             robotik=lambda: DELTA.forward_kinematics(theta[:n_cmp]),
             reference=lambda: _delta_fsolve(theta[:n_cmp], guess),
             reference_name="scipy fsolve per pose", target=10.0, per=n_cmp),
        Case(f"Stewart IK, batch of {n_T}", robotik=lambda: STEWART.inverse_kinematics(T),
             max_seconds=2e-6, per=n_T, note="closed form, per pose"),
        Case(f"Stewart FK Newton from home, batch of {n_fk}",
             robotik=lambda: STEWART.forward_kinematics(lengths[:n_fk]),
             reference=lambda: _stewart_fsolve(lengths[:n_fk], x_home),
             reference_name="scipy fsolve per pose", target=10.0, per=n_fk,
             note="same start pose for both"),
        Case(f"Stewart FK Newton from home, batch of {n_T}",
             robotik=lambda: STEWART.forward_kinematics(lengths),
             max_seconds=5e-5, per=n_T),
        Case("Stewart IK, one pose", robotik=lambda: STEWART.inverse_kinematics(T[0]),
             max_seconds=2e-4, note="Python floats, incl. the rigid-transform check of T"),
        Case("Stewart FK Newton, one pose",
             robotik=lambda: STEWART.forward_kinematics(lengths[0]),
             reference=lambda: _stewart_fsolve(lengths[:1], x_home),
             reference_name="scipy fsolve", target=2.0, max_seconds=1e-3,
             note="Python floats, LAPACK 6x6 solve"),
        Case("Stewart assembly modes, 500 starts",
             robotik=lambda: STEWART.all_solutions(lengths[0], 500, rng=0),
             max_seconds=1.0, note="one length vector"),
    ]
