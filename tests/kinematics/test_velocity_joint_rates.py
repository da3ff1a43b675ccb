"""joint_velocities: exact inverse, pseudo-inverse, damped least squares."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from test_jacobian_helpers import chain_from_pinocchio, load_model

from robotik.errors import SingularityError, SingularityWarning
from robotik.kinematics import jacobian, joint_velocities
from robotik.models import irb1100


@pytest.mark.parametrize("shape", [(), (1,), (3, 1, 2)])
def test_inverse_reproduces_the_twist(shape: tuple[int, ...], rng: np.random.Generator) -> None:
    J = jacobian(irb1100(), rng.uniform(-1, 1, (*shape, 6)) + np.array([0, 0, 0, 0, 1.0, 0]))
    xd = rng.normal(size=(*shape, 6))
    qd = joint_velocities(J, xd)
    assert qd.shape == (*shape, 6)
    np.testing.assert_allclose(np.einsum("...ij,...j->...i", J, qd), xd, atol=1e-9)
    # one twist for a stack of Jacobians broadcasts
    if shape:
        qd1 = joint_velocities(J, xd.reshape(-1, 6)[0])
        np.testing.assert_allclose(np.einsum("...ij,...j->...i", J, qd1),
                                   np.broadcast_to(xd.reshape(-1, 6)[0], (*shape, 6)),
                                   atol=1e-9)


def test_inverse_raises_at_singularity_with_the_singular_value() -> None:
    J = jacobian(irb1100(), [0.1, 0.2, -0.3, 0.4, 0.0, 0.5])  # q5 = 0: wrist singular
    with pytest.raises(SingularityError, match=r"smallest singular value \d\.\d+e-\d+"):
        joint_velocities(J, np.ones(6))
    stack = np.stack([jacobian(irb1100(), [0.1, 0.2, -0.3, 0.4, 0.5, 0.5]), J])
    with pytest.raises(SingularityError, match=r"at batch index \(1,\)"):
        joint_velocities(stack, np.ones(6))


def test_pinv_gives_minimum_norm_rates_for_a_redundant_arm(rng: np.random.Generator) -> None:
    chain, _, _ = chain_from_pinocchio(load_model("panda"), "panda_hand_tcp")
    J = jacobian(chain, rng.uniform(-1.5, 1.5, 7))
    xd = rng.normal(size=6)
    qd = joint_velocities(J, xd, method="pinv")
    np.testing.assert_allclose(J @ qd, xd, atol=1e-10)
    np.testing.assert_allclose(qd, np.linalg.pinv(J) @ xd, atol=1e-12)
    # minimum norm: no component in the null space of J
    null = np.linalg.svd(J)[2][-1]
    assert abs(null @ qd) < 1e-10
    with pytest.raises(ValueError, match="Expected a square J for method='inverse'"):
        joint_velocities(J, xd)


def test_dls_equals_its_svd_form_and_is_bounded(rng: np.random.Generator) -> None:
    J = jacobian(irb1100(), [0.1, 0.2, -0.3, 0.4, 1e-4, 0.5])  # close to the wrist singularity
    xd = rng.normal(size=6)
    lam = 0.05
    U, s, Vt = np.linalg.svd(J)
    expected = Vt.T @ (s / (s**2 + lam**2) * (U.T @ xd))
    with pytest.warns(SingularityWarning, match="smallest singular value .* < damping 0.05"):
        qd = joint_velocities(J, xd, method="dls", damping=lam)
    np.testing.assert_allclose(qd, expected, atol=1e-10)
    assert np.linalg.norm(qd) <= np.linalg.norm(xd) / (2 * lam) + 1e-12
    with pytest.raises(SingularityError, match=r"Jacobian is singular .*use method='dls'"):
        joint_velocities(jacobian(irb1100(), [0.1, 0.2, -0.3, 0.4, 0.0, 0.5]), xd)
    # the exact inverse there gives rates orders of magnitude larger
    assert np.linalg.norm(joint_velocities(J, xd)) > 100 * np.linalg.norm(qd)


def test_dls_without_damping_at_a_regular_configuration_is_the_inverse(
        rng: np.random.Generator) -> None:
    J = jacobian(irb1100(), [0.1, 0.6, -0.3, 0.4, 0.8, 0.5])
    xd = rng.normal(size=6)
    with warnings.catch_warnings():
        warnings.simplefilter("error", SingularityWarning)
        qd = joint_velocities(J, xd, method="dls", damping=0.0)
    np.testing.assert_allclose(qd, joint_velocities(J, xd), atol=1e-9)


def test_dls_without_damping_at_a_singular_jacobian_raises() -> None:
    # J J^T = diag(1, 0) is exactly singular: no numpy LinAlgError, a SingularityError
    with pytest.raises(SingularityError, match=r"smallest singular value 0\b.*damping > 0"):
        joint_velocities([[1.0, 0.0], [0.0, 0.0]], [1.0, 1.0], method="dls", damping=0.0)


def test_bad_arguments() -> None:
    J = np.eye(6)
    with pytest.raises(ValueError, match="Expected method 'inverse', 'pinv' or 'dls', got 'lu'"):
        joint_velocities(J, np.ones(6), method="lu")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"Expected x_dot \(tool velocity\) with shape"):
        joint_velocities(J, np.ones(3))
    with pytest.raises(ValueError, match="Expected x_dot with finite entries, got NaN"):
        joint_velocities(J, np.full(6, np.nan))
    with pytest.raises(ValueError, match=r"Expected J \(Jacobian\) with shape \(\.\.\., m, n\)"):
        joint_velocities(np.ones(6), np.ones(6))
    with pytest.raises(ValueError, match="Expected damping >= 0"):
        joint_velocities(J, np.ones(6), method="dls", damping=-1.0)
    for method in ("inverse", "pinv", "dls"):
        with pytest.raises(ValueError, match=r"Expected J and x_dot with broadcastable batch "
                                             r"shapes, got shapes \(4, 6, 6\) and \(3, 6\)"):
            joint_velocities(np.tile(J, (4, 1, 1)), np.ones((3, 6)), method=method)
