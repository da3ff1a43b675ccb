"""IRB 1100 singularities: det J against the closed form, detection on sampled singular sets."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robotik.kinematics import jacobian, opw_singularity_factors, singular_values, singularities
from robotik.models import irb1100

VARIANTS = ["0.58", "0.475"]


def closed_form_det(robot: object, q: np.ndarray) -> np.ndarray:
    p = robot.opw_parameters  # type: ignore[attr-defined]
    r, s3, s5 = opw_singularity_factors(p, q)
    return -p.c2 * math.hypot(p.a2, p.c3) * r * s3 * s5


def random_in_range(robot: object, rng: np.random.Generator, size: int) -> np.ndarray:
    return rng.uniform(robot.lower, robot.upper, (size, 6))  # type: ignore[attr-defined]


@pytest.mark.parametrize("variant", VARIANTS)
def test_det_jacobian_equals_closed_form(variant: str, rng: np.random.Generator) -> None:
    """det of the 6x6 Jacobian at tool0 = -c2 kappa r sin(theta3 + psi3) sin(theta5).

    This also fixes the joint-angle mapping theta = signs * q - offsets (theta3 = q3 + 90
    deg): with theta3 = q3 - 90 deg the sign of sin(theta3 + psi3) and of det J flips.
    """
    robot = irb1100(variant)
    q = random_in_range(robot, rng, 2000)
    det = np.linalg.det(jacobian(robot, q))
    np.testing.assert_allclose(det, closed_form_det(robot, q), rtol=1e-9, atol=1e-15)
    # the determinant does not depend on the TCP or on the frame of the Jacobian
    tool = np.eye(4)
    tool[:3, 3] = [0.02, -0.05, 0.12]
    det_tool = np.linalg.det(jacobian(robot.with_tool(tool), q[:50], frame="tool"))
    np.testing.assert_allclose(det_tool, det[:50], rtol=1e-9, atol=1e-15)


def test_elbow_angle_matches_reference_table() -> None:
    """irb1100.md: stretched elbow at q3 = -88.09 deg (0.58) and -87.71 deg (0.475)."""
    for variant, q3 in (("0.58", -88.09), ("0.475", -87.71)):
        p = irb1100(variant).opw_parameters
        exact = -90.0 - math.degrees(math.atan2(p.a2, p.c3))
        assert exact == pytest.approx(q3, abs=0.005)


def wrist_singular(robot: object, rng: np.random.Generator) -> np.ndarray:
    q = random_in_range(robot, rng, 1)[0]
    q[4] = rng.choice([0.0, np.pi])
    return q


def elbow_singular(robot: object, rng: np.random.Generator) -> np.ndarray:
    p = robot.opw_parameters  # type: ignore[attr-defined]
    q = random_in_range(robot, rng, 1)[0]
    q[4] = rng.uniform(0.3, 1.5)
    q[2] = -np.pi / 2 - math.atan2(p.a2, p.c3) + rng.choice([0.0, np.pi])
    return q


def shoulder_singular(robot: object, rng: np.random.Generator) -> np.ndarray:
    """Solve r = c2 sin(theta2) + kappa sin(theta2 + theta3 + psi3) = 0 for q3."""
    p = robot.opw_parameters  # type: ignore[attr-defined]
    kappa, psi3 = math.hypot(p.a2, p.c3), math.atan2(p.a2, p.c3)
    q = random_in_range(robot, rng, 1)[0]
    q[1] = rng.uniform(-0.8, 0.8)
    q[4] = rng.uniform(0.3, 1.5)
    theta3 = math.asin(-(p.a1 + p.c2 * math.sin(q[1])) / kappa) - q[1] - psi3
    q[2] = theta3 - np.pi / 2
    return q


SAMPLERS = {"wrist": wrist_singular, "elbow": elbow_singular, "shoulder": shoulder_singular}


@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("kind", sorted(SAMPLERS))
def test_detects_sampled_singular_configurations(kind: str, variant: str,
                                                 rng: np.random.Generator) -> None:
    robot = irb1100(variant)
    for _ in range(20):
        q = SAMPLERS[kind](robot, rng)
        found = singularities(robot, q)
        assert kind in [s.kind for s in found], (q, found)
        record = next(s for s in found if s.kind == kind)
        assert record.measure <= 1e-12
        assert kind in record.description
        # the Jacobian really loses rank there, and the generic rank test agrees
        s = singular_values(jacobian(robot, q))
        assert s[-1] / s[0] < 1e-12
        generic = singularities(robot, q, method="rank")
        assert [g.kind for g in generic] == ["rank"] and generic[0].rank == 5


def test_several_kinds_at_once() -> None:
    """Arm stretched straight up (q2 = 0) with q5 = 0: the wrist centre is on axis 1 too."""
    robot = irb1100()
    q = np.zeros(6)
    q[2] = -np.pi / 2 - math.atan2(robot.opw_parameters.a2, robot.opw_parameters.c3)
    assert sorted(s.kind for s in singularities(robot, q)) == ["elbow", "shoulder", "wrist"]
    q[1] = 0.4  # leaning forward: no longer above axis 1
    assert sorted(s.kind for s in singularities(robot, q)) == ["elbow", "wrist"]


@pytest.mark.parametrize("variant", VARIANTS)
def test_no_singularity_at_random_regular_configurations(variant: str,
                                                         rng: np.random.Generator) -> None:
    robot = irb1100(variant)
    q = random_in_range(robot, rng, 300)
    r, s3, s5 = opw_singularity_factors(robot.opw_parameters, q)
    regular = (np.abs(s5) > 1e-3) & (np.abs(s3) > 1e-3) & (np.abs(r) > 1e-3)
    assert regular.mean() > 0.95
    for qi in q[regular]:
        assert singularities(robot, qi) == []
        assert robot.singularities(qi) == []


def test_tolerance_widens_the_singular_set() -> None:
    robot = irb1100()
    q = np.array([0.0, 0.3, -0.5, 0.2, 1e-3, 0.1])
    assert singularities(robot, q) == []
    near = singularities(robot, q, tol=1e-2)
    assert [s.kind for s in near] == ["wrist"]
    assert near[0].measure == pytest.approx(math.sin(1e-3))


def test_bad_input() -> None:
    robot = irb1100()
    with pytest.raises(ValueError, match=r"one configuration\) with shape \(6,\)"):
        singularities(robot, np.zeros((2, 6)))
    with pytest.raises(ValueError, match="Expected q with finite entries, got NaN"):
        singularities(robot, [0, 0, 0, np.nan, 0, 0])
    with pytest.raises(ValueError, match="Expected tol > 0"):
        singularities(robot, np.zeros(6), tol=0.0)
