"""Analytic Jacobian and Euler-rate matrix for all 12 sequences in both modes."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from robotik.errors import SingularityError
from robotik.kinematics import (
    analytic_jacobian,
    chain_frames,
    euler_rate_matrix,
    jacobian,
    numeric_jacobian,
)
from robotik.models import irb1100
from robotik.rotations import euler_from_matrix, matrix_from_euler

TAIT_BRYAN = ["".join(p) for p in itertools.permutations("xyz")]
PROPER = [a + b + a for a in "xyz" for b in "xyz" if a != b]
SEQUENCES = TAIT_BRYAN + PROPER


def vee(S: np.ndarray) -> np.ndarray:
    return 0.5 * np.array([S[2, 1] - S[1, 2], S[0, 2] - S[2, 0], S[1, 0] - S[0, 1]])


@pytest.mark.parametrize("extrinsic", [False, True])
@pytest.mark.parametrize("seq", SEQUENCES)
def test_euler_rate_matrix_maps_rates_to_omega(seq: str, extrinsic: bool,
                                               rng: np.random.Generator) -> None:
    """omega = E phi_dot, with omega from dR/dt R^T by central differences."""
    for _ in range(3):
        phi = rng.uniform(-1.2, 1.2, 3) + np.array([0.0, 1.5 if seq in PROPER else 0.0, 0.0])
        rates = rng.normal(size=3)
        h = 1e-6
        dR = (matrix_from_euler(phi + h * rates, seq, extrinsic=extrinsic)
              - matrix_from_euler(phi - h * rates, seq, extrinsic=extrinsic)) / (2 * h)
        R = matrix_from_euler(phi, seq, extrinsic=extrinsic)
        omega = vee(dR @ R.T)
        E = euler_rate_matrix(phi, seq, extrinsic=extrinsic)
        np.testing.assert_allclose(E @ rates, omega, atol=1e-8)
        b = phi[1]
        expected = abs(np.sin(b)) if seq in PROPER else abs(np.cos(b))
        assert abs(np.linalg.det(E)) == pytest.approx(expected, abs=1e-12)


def test_euler_rate_matrix_batch_and_hyphenated_sequence(rng: np.random.Generator) -> None:
    phi = rng.uniform(-1, 1, (3, 1, 2, 3))
    E = euler_rate_matrix(phi, "Z-Y-Z", extrinsic=False)
    assert E.shape == (3, 1, 2, 3, 3)
    np.testing.assert_allclose(E[2, 0, 1], euler_rate_matrix(phi[2, 0, 1], "zyz",
                                                             extrinsic=False), atol=1e-15)
    with pytest.raises(ValueError, match="extrinsic"):
        euler_rate_matrix(phi, "ZYZ", extrinsic=None)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"two consecutive equal axes .* got 'ZZY'"):
        euler_rate_matrix(phi, "ZZY", extrinsic=False)


@pytest.mark.parametrize("extrinsic", [False, True])
@pytest.mark.parametrize("seq", SEQUENCES)
def test_analytic_jacobian_equals_finite_differences(seq: str, extrinsic: bool,
                                                     rng: np.random.Generator) -> None:
    """Rows [p; phi] of the TCP, differentiated numerically (away from angle wrap-around)."""
    robot = irb1100()

    def pose(q: np.ndarray) -> np.ndarray:
        T = chain_frames(robot.chain, q)[..., -1, :, :]
        return np.concatenate([T[..., :3, 3], euler_from_matrix(T[..., :3, :3], seq,
                                                                extrinsic=extrinsic)], -1)

    checked = 0
    while checked < 3:
        q = rng.uniform(-2, 2, 6)
        phi = pose(q)[3:]
        if np.any(np.abs(np.abs(phi) - np.pi) < 0.05) or np.any(np.abs(phi) < 0.05):
            continue  # next to the (-pi, pi] cut or a lock of the inverse: skip the sample
        Ja = analytic_jacobian(robot, q, seq, extrinsic=extrinsic)
        np.testing.assert_allclose(Ja, numeric_jacobian(pose, q), atol=1e-6)
        np.testing.assert_array_equal(Ja[:3], jacobian(robot, q)[:3])
        checked += 1


def test_analytic_jacobian_batch_equals_loop(rng: np.random.Generator) -> None:
    robot = irb1100()
    q = rng.uniform(-2, 2, (3, 1, 2, 6))
    Ja = analytic_jacobian(robot, q, "ZYZ", extrinsic=False)
    assert Ja.shape == (3, 1, 2, 6, 6)
    np.testing.assert_allclose(Ja[1, 0, 1], analytic_jacobian(robot, q[1, 0, 1], "ZYZ",
                                                              extrinsic=False), atol=1e-13)


def test_gimbal_lock_raises_singularity_error() -> None:
    """At q = 0 the IRB 1100 flange has R = Ry(90 deg): Z-Y-Z is regular, X-Y-Z locked."""
    robot = irb1100()
    q = np.zeros(6)
    analytic_jacobian(robot, q, "ZYZ", extrinsic=False)  # beta = 90 deg: fine
    with pytest.raises(SingularityError, match=r"gimbal lock: middle angle 1\.5708"):
        analytic_jacobian(robot, q, "XYZ", extrinsic=False)
    # with q5 = 90 deg the flange z axis is vertical: Z-Y-Z beta = 0 or pi (second item)
    with pytest.raises(SingularityError, match="'ZYZ' \\(intrinsic\\) at gimbal lock"):
        analytic_jacobian(robot, np.array([[0.1, 0.2, -0.3, 0, 0, 0],
                                           [0.0, 0.0, 0.0, 0.0, np.pi / 2, 0.0]]),
                          "ZYZ", extrinsic=False)
