"""The OPW closed form at and near every singularity, on eight real arms, against mpmath.

Every solution :func:`robotik.kinematics.opw_inverse` returns for a pose within 1e-12 ... 1e-6
(rad, or m for the shoulder) of a wrist, elbow (stretched and folded) or shoulder
singularity must reproduce the pose to 1e-9 m and 1e-9 rad. The reference is independent of
robotik's formulas: the forward kinematics of the arm's joint chain (a product of constant
placements and rotations about the joint axes, the paper's zero pose) evaluated in mpmath
with 40 significant digits, for the pose and for each solution.

The arms cover every geometry class of the closed form: offsets that vanish (a1 = 0 on the
IRB 1100 and TX40, a2 = 0 and a lateral offset b != 0 on the TX40), two equal link terms
(c2 = c3, so the folded elbow reaches axis 2 exactly, on the TX40; c1 = c2 on the LR Mate),
joint offsets on axis 2 or 3, and mirrored joint directions (the KUKA arms' signs).

Parameters: lengths (m) and zero offsets as published in the ROS-Industrial OPW parameter
files of the arms (``opw_parameters_*.yaml``) and the manufacturers' dimension drawings; the
test needs the geometry classes, not the last millimetre of a data sheet.
"""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest

from robotik.kinematics import OPWParameters, opw_inverse, opw_singularity_factors

HALF_PI = math.pi / 2
ROBOTS = {
    "ABB IRB 1100-4/0.58": OPWParameters(
        a1=0.0, a2=-0.010, b=0.0, c1=0.327, c2=0.280, c3=0.300, c4=0.064,
        offsets=(0, 0, -HALF_PI, 0, 0, 0)),
    "ABB IRB 2400-10": OPWParameters(
        a1=0.100, a2=-0.135, b=0.0, c1=0.615, c2=0.705, c3=0.755, c4=0.085,
        offsets=(0, 0, -HALF_PI, 0, 0, 0)),
    "ABB IRB 6640-235/2.55": OPWParameters(
        a1=0.320, a2=-0.200, b=0.0, c1=0.780, c2=1.075, c3=1.1425, c4=0.200,
        offsets=(0, 0, -HALF_PI, 0, 0, 0)),
    "KUKA KR 6 R700 sixx": OPWParameters(
        a1=0.025, a2=-0.035, b=0.0, c1=0.400, c2=0.315, c3=0.365, c4=0.080,
        offsets=(0, -HALF_PI, 0, 0, 0, 0), signs=(-1, 1, 1, -1, 1, -1)),
    "KUKA KR 16-2": OPWParameters(
        a1=0.260, a2=-0.035, b=0.0, c1=0.675, c2=0.680, c3=0.670, c4=0.115,
        offsets=(0, -HALF_PI, 0, 0, 0, 0), signs=(-1, 1, 1, -1, 1, -1)),
    "FANUC LR Mate 200iD": OPWParameters(
        a1=0.050, a2=-0.035, b=0.0, c1=0.330, c2=0.330, c3=0.335, c4=0.080,
        offsets=(0, 0, -HALF_PI, 0, 0, math.pi), signs=(1, 1, -1, -1, -1, -1)),
    "Staubli TX40": OPWParameters(
        a1=0.0, a2=0.0, b=0.035, c1=0.320, c2=0.225, c3=0.225, c4=0.065,
        offsets=(0, 0, -HALF_PI, 0, 0, 0)),
    "Comau NJ 220-2.7": OPWParameters(
        a1=0.400, a2=-0.250, b=0.0, c1=0.830, c2=1.175, c3=1.444, c4=0.246,
        offsets=(0, 0, -HALF_PI, 0, 0, 0)),
}
KINDS = ("wrist", "elbow stretched", "elbow folded", "shoulder")
#: distances from the singularity: 0 (on it) and 1e-12 ... 1e-6 of both signs
DISTANCES = [0.0, *[s * 10.0 ** e for e in range(-12, -5) for s in (1.0, -1.0)]]

mp.mp.dps = 40


# ---------------------------------------------------------------- high-precision reference
def _rot(axis: str, t: mp.mpf) -> mp.matrix:
    c, s = mp.cos(t), mp.sin(t)
    if axis == "z":
        return mp.matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    return mp.matrix([[c, 0, s], [0, 1, 0], [-s, 0, c]])  # about y


def _pose_mp(p: OPWParameters, theta: list[mp.mpf]) -> tuple[mp.matrix, mp.matrix]:
    """World rotation and position of the flange: the joint chain of the paper's zero pose
    (arm straight up: axis 1 along z, axes 2, 3, 5 along y, axes 4 and 6 along z), with the
    constant translations between the joints, in mpmath."""
    mpf = mp.mpf
    steps = [(0, 0, 0), (p.a1, 0, p.c1), (0, p.b, p.c2), (p.a2, 0, p.c3), (0, 0, 0), (0, 0, 0)]
    axes = "zyyzyz"
    R = mp.eye(3)
    x = mp.matrix([0, 0, 0])
    for step, axis, t in zip(steps, axes, theta, strict=True):
        x = x + R * mp.matrix([mpf(v) for v in step])
        R = R * _rot(axis, t)
    x = x + R * mp.matrix([0, 0, mpf(p.c4)])
    return R, x


def _theta_of_q(p: OPWParameters, q: np.ndarray) -> list[mp.mpf]:
    """Model angles ``theta = signs * q - offsets`` in mpmath (exact from the floats)."""
    return [mp.mpf(float(s)) * mp.mpf(float(v)) - mp.mpf(float(o))
            for s, v, o in zip(p.signs, q, p.offsets, strict=True)]


def _errors(R_ref: mp.matrix, x_ref: mp.matrix, p: OPWParameters, q: np.ndarray
            ) -> tuple[float, float]:
    """Position error (m) and rotation angle (rad) of the pose of ``q`` against the reference."""
    R, x = _pose_mp(p, _theta_of_q(p, q))
    dx = x - x_ref
    pos = mp.sqrt(sum(dx[i] ** 2 for i in range(3)))
    D = R_ref.T * R
    w = [D[2, 1] - D[1, 2], D[0, 2] - D[2, 0], D[1, 0] - D[0, 1]]
    ang = mp.asin(min(mp.mpf(1), mp.sqrt(sum(v * v for v in w)) / 2))
    return float(pos), float(ang)


# ---------------------------------------------------------------- poses near singularities
def _model_angles(p: OPWParameters, kind: str, d: float, rng: np.random.Generator
                  ) -> list[mp.mpf]:
    """Model angles (mpmath) of a configuration at distance ``d`` from the singularity.

    wrist: theta5 = d; elbow: theta3 + psi3 = d (stretched) or pi - d (folded); shoulder: the
    wrist centre at distance d (m) from axis 1 in the arm plane (from the cylinder of radius
    b for b != 0).
    """
    t = [mp.mpf(float(v)) for v in rng.uniform(-2.5, 2.5, 6)]
    t[4] = mp.mpf(float(rng.uniform(0.3, 2.5)) * float(rng.choice([-1.0, 1.0])))
    k = mp.sqrt(mp.mpf(p.a2) ** 2 + mp.mpf(p.c3) ** 2)
    psi3 = mp.atan2(p.a2, p.c3)
    dd = mp.mpf(d)
    if kind == "wrist":
        t[4] = dd
    elif kind == "elbow stretched":
        t[2] = dd - psi3
    elif kind == "elbow folded":
        t[2] = mp.pi - dd - psi3
    else:  # shoulder: a1 + A sin t2 + B cos t2 = d
        A = p.c2 + k * mp.cos(t[2] + psi3)
        B = k * mp.sin(t[2] + psi3)
        t[1] = mp.asin((dd - p.a1) / mp.sqrt(A * A + B * B)) - mp.atan2(B, A)
    return t


def _pose_float(R: mp.matrix, x: mp.matrix) -> np.ndarray:
    T = np.eye(4)
    for i in range(3):
        for j in range(3):
            T[i, j] = float(R[i, j])
        T[i, 3] = float(x[i])
    return T


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("name", list(ROBOTS))
def test_every_solution_near_a_singularity_reproduces_the_pose(name: str, kind: str) -> None:
    p = ROBOTS[name]
    rng = np.random.default_rng(abs(hash((name, kind))) % 2**32)
    worst_pos = worst_ang = 0.0
    for d in DISTANCES:
        theta = _model_angles(p, kind, d, rng)
        R_ref, x_ref = _pose_mp(p, theta)
        T = _pose_float(R_ref, x_ref)
        sols = opw_inverse(p, T)
        found = ~np.isnan(sols).any(axis=-1)
        assert found.any(), f"{name}, {kind}, d={d:g}: no solution for a reachable pose"
        q_true = [float(mp.mpf(s) * (v + o)) for s, v, o in zip(p.signs, theta, p.offsets,
                                                                   strict=True)]
        # the configuration the pose came from is among the solutions (up to 2 pi per joint
        # and, on the singularity itself, up to the undetermined sum/difference)
        for q in sols[found]:
            pos, ang = _errors(R_ref, x_ref, p, q)
            worst_pos, worst_ang = max(worst_pos, pos), max(worst_ang, ang)
            assert pos <= 1e-9 and ang <= 1e-9, (
                f"{name}, {kind}, d={d:g}: solution {np.round(q, 6)} misses the pose by "
                f"{pos:.2e} m and {ang:.2e} rad (from q = {np.round(q_true, 6)})")
    # the bound has room: rounding of the closed form, not luck
    assert worst_pos < 1e-10 and worst_ang < 1e-10, (worst_pos, worst_ang)


@pytest.mark.parametrize("name", list(ROBOTS))
def test_the_pose_configuration_is_found_near_singularities(name: str) -> None:
    """Off the singularity (d >= 1e-9) the original joint angles are one of the solutions.

    Not where two singularities meet: on the TX40 (a1 = 0, c2 = c3) the folded elbow puts the
    wrist centre on axis 2, which lies on the shoulder's cylinder of radius b, so the pose
    fixes theta2 only through the wrist centre's nanometre offsets, which rounding of the
    pose (1e-16 m) already blurs by ``b 1e-16 / d`` m; there every solution still reproduces
    the pose (the test above), but which joint angles made it is not recoverable.
    """
    p = ROBOTS[name]
    rng = np.random.default_rng(7)
    for kind in KINDS:
        for d in (1e-9, -1e-9, 1e-7, 1e-6):
            theta = _model_angles(p, kind, d, rng)
            T = _pose_float(*_pose_mp(p, theta))
            q_true = np.array([float(mp.mpf(s) * (v + o)) for s, v, o in
                               zip(p.signs, theta, p.offsets, strict=True)])
            sols = opw_inverse(p, T, q_near=q_true)
            factors = np.abs(opw_singularity_factors(p, q_true))
            if np.count_nonzero(factors < 1e-6) > 1:
                assert name == "Staubli TX40" and kind == "elbow folded", (name, kind, factors)
                continue
            diff = np.angle(np.exp(1j * (sols - q_true)))  # joint-wise, modulo 2 pi
            gap = np.nanmin(np.abs(diff).max(axis=-1))
            # sqrt conditioning of the branch next to a singularity: sqrt(1e-16 / d) rad
            assert gap <= 1e-6 + math.sqrt(1e-16 / abs(d)), (name, kind, d, gap)
