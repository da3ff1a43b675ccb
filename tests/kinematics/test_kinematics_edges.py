"""Edge cases of the kinematics kernels: undamped DLS at singularities, Cartesian paths that
start at a joint limit or cross a singular set between two samples."""

import warnings

import numpy as np
import pytest

from robotik.errors import SingularityError, SingularityWarning
from robotik.kinematics import cartesian_path, jacobian, joint_velocities, opw_singularity_factors
from robotik.models import irb1100

XD = np.array([0.1, 0.0, 0.0, 0.0, 0.2, 0.3])


@pytest.fixture(scope="module")
def robot():
    return irb1100()


def _wrist_jacobian(robot, q5):
    return jacobian(robot.chain, np.array([0.1, 0.2, -0.3, 0.4, q5, 0.5]))


# ------------------------------------------------------------------ joint_velocities, DLS
def test_dls_without_damping_raises_at_exact_singularity(robot):
    # q5 = 0: sigma_min ~ 3e-17; the normal equations used to return rates whose twist
    # missed x_dot by 0.33 without any error or warning
    J = _wrist_jacobian(robot, 0.0)
    with pytest.raises(SingularityError, match="damping = 0 does not regularize"):
        joint_velocities(J, XD, method="dls", damping=0.0)


@pytest.mark.parametrize("damping", [0.0, 1e-12])
def test_dls_with_tiny_damping_near_singularity_is_accurate(robot, damping):
    # q5 = 1e-9 (sigma_min 2.2e-10, regular for tol = 1e-10): J J^T squares the condition
    # number, so the old solve missed x_dot by 0.12; the SVD form matches the exact inverse
    J = _wrist_jacobian(robot, 1e-9)
    qd = joint_velocities(J, XD, method="dls", damping=damping)
    exact = joint_velocities(J, XD, method="inverse")
    assert np.linalg.norm(J @ qd - XD) < 1e-5
    np.testing.assert_allclose(qd, exact, rtol=1e-4)
    assert np.abs(qd).max() > 1e8  # the true rates are huge: not damped away


def test_dls_without_damping_refuses_a_tall_jacobian():
    # 3 x 2: J J^T has rank 2 < 3; the old message blamed a singular value of 0.618
    J = np.array([[1.0, 1.0], [0.0, 1.0], [0.0, 0.0]])
    with pytest.raises(SingularityError, match=r"J J\^T \(3 x 3\).*rank at most 2 < 3"):
        joint_velocities(J, [1.0, 1.0, 0.0], method="dls", damping=0.0)


@pytest.mark.parametrize("shape", [(6, 6), (6, 7), (3, 2), (2, 3), (4, 6, 6)])
@pytest.mark.parametrize("damping", [0.05, 1.0])
def test_dls_equals_damped_normal_equations(shape, damping):
    rng = np.random.default_rng(7)
    J = rng.normal(size=shape)
    x = rng.normal(size=shape[:-1])
    JT = np.swapaxes(J, -1, -2)
    A = J @ JT + damping**2 * np.eye(shape[-2])
    expected = (JT @ np.linalg.solve(A, x[..., None]))[..., 0]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        qd = joint_velocities(J, x, method="dls", damping=damping)
    sigma_min = np.linalg.svd(J, compute_uv=False)[..., -1].min()
    assert any(issubclass(w.category, SingularityWarning) for w in caught) == (
        sigma_min < damping)
    np.testing.assert_allclose(qd, expected, atol=1e-12)
    for i in np.ndindex(shape[:-2]):  # batch equals a loop of single calls
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", SingularityWarning)
            one = joint_velocities(J[i], x[i], method="dls", damping=damping)
        np.testing.assert_allclose(qd[i], one, atol=1e-14)


# ------------------------------------------------------------------ cartesian_path, limits
@pytest.mark.parametrize("from_q_start", [True, False])
@pytest.mark.parametrize("upper", [False, True])
@pytest.mark.parametrize("joint", range(6))
def test_cartesian_path_starting_at_a_joint_limit(robot, joint, upper, from_q_start):
    # a joint exactly at its limit comes back from the closed form up to rounding (e.g.
    # q3 = 55 deg + 1e-16); the path used to fail at step 0 ("joint 3 leaves its range")
    chain = robot.chain
    q = np.deg2rad([10.0, 10.0, -20.0, 30.0, 40.0, 50.0])
    q[joint] = chain.upper[joint] if upper else chain.lower[joint]
    T0 = robot.forward_kinematics(q)
    path = cartesian_path(robot, T0, T0, 5, q_start=q if from_q_start else None,
                          on_failure="report")
    assert path.success, path.message
    assert np.all((path.q >= chain.lower) & (path.q <= chain.upper))
    np.testing.assert_allclose(robot.forward_kinematics(path.q), path.T, atol=1e-9)
    if from_q_start:
        np.testing.assert_allclose(path.q[0], q, atol=1e-9)


def test_cartesian_path_leaving_a_joint_limit_still_fails(robot):
    q = np.deg2rad([10.0, 10.0, -20.0, 30.0, 40.0, 50.0])
    q[2] = robot.chain.upper[2]
    T0 = robot.forward_kinematics(q)
    T1 = T0.copy()
    T1[2, 3] -= 0.02
    path = cartesian_path(robot, T0, T1, 11, q_start=q, on_failure="report")
    assert not path.success and path.step == 1
    assert "joint 3 leaves its range at step 1" in path.message


# ------------------------------------------------------------------ cartesian_path, singular
def _shoulder_line(robot, sideways):
    """A line along x through (sideways = 0) or beside the wrist centre on axis 1."""
    params = robot.opw_parameters
    q2 = np.deg2rad(-14.543651323143724)  # r = 0 for q3 = -60 deg, q5 = 0.5
    q = np.array([0.0, q2, -np.pi / 3, 0.0, 0.5, 0.0])
    assert abs(float(opw_singularity_factors(params, q)[0])) < 1e-12
    T = robot.forward_kinematics(q)
    Ta, Tb = T.copy(), T.copy()
    Ta[0, 3] += 0.05
    Tb[0, 3] -= 0.05
    Tb[1, 3] += sideways
    return Ta, Tb


@pytest.mark.parametrize("n_steps", [8, 20, 21])
def test_cartesian_path_through_shoulder_is_a_configuration_change(robot, n_steps):
    Ta, Tb = _shoulder_line(robot, 0.0)
    path = cartesian_path(robot, Ta, Tb, n_steps, on_failure="report")
    assert not path.success
    assert path.singularity == "shoulder" and path.cfx == 0 and path.cfx_after == 4
    with pytest.raises(SingularityError, match="configuration change cfx 0 -> cfx 4"):
        cartesian_path(robot, Ta, Tb, n_steps)


@pytest.mark.parametrize("n_steps", [7, 20])
def test_cartesian_path_between_samples_through_wrist_is_a_crossing(robot, n_steps):
    # q5 = 40 deg -> -40 deg crosses q5 = 0 between two samples (no sample is singular)
    T0 = robot.forward_kinematics(np.deg2rad([0, 10, -20, 0, 40, 0]))
    T1 = robot.forward_kinematics(np.deg2rad([0, 10, -20, 0, -40, 0]))
    path = cartesian_path(robot, T0, T1, n_steps, on_failure="report")
    assert not path.success and path.singularity == "wrist" and path.cfx_after == 1
    assert "jumps across the wrist singularity" in path.message
