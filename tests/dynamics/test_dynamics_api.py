"""Public API of robotik.dynamics and validation of bad input."""

from __future__ import annotations

import numpy as np
import pytest

import robotik.dynamics as dyn
from robotik import models
from robotik.kinematics import Chain


def test_all_is_sorted_unique_and_resolves() -> None:
    names = dyn.__all__
    assert len(names) == len(set(names))
    assert names == sorted(names)
    for name in names:
        assert getattr(dyn, name) is not None


def _one_link(**kw):
    base = dict(placements=np.eye(4)[None], axes=[[0, 0, 1]], prismatic=[False],
                masses=[1.0], coms=[[0.1, 0, 0]], inertias=[np.eye(3) * 0.01])
    base.update(kw)
    return Chain(**base)


def test_shapes_and_nan_are_rejected() -> None:
    robot = models.ur5()
    with pytest.raises(ValueError, match=r"Expected q \(joint values\) with shape \(\.\.\., 6\)"):
        robot.inverse_dynamics(np.zeros(5), np.zeros(6), np.zeros(6))
    with pytest.raises(ValueError, match="qd with finite entries, got NaN"):
        robot.inverse_dynamics(np.zeros(6), [np.nan] * 6, np.zeros(6))
    with pytest.raises(ValueError, match=r"f_tcp .* shape \(\.\.\., 6\)"):
        robot.inverse_dynamics(np.zeros(6), np.zeros(6), np.zeros(6), f_tcp=np.zeros(3))
    with pytest.raises(ValueError, match="broadcastable"):
        robot.inverse_dynamics(np.zeros((2, 6)), np.zeros((3, 6)), np.zeros(6))
    with pytest.raises(ValueError, match=r"gravity with shape \(3,\)"):
        robot.gravity_torques(np.zeros(6), gravity=[0, 9.81])
    with pytest.raises(ValueError, match=r"tau \(joint torques\)"):
        robot.forward_dynamics(np.zeros(6), np.zeros(6), np.zeros(2))


def test_batch_shapes_that_do_not_broadcast_name_the_arguments() -> None:
    robot = models.ur5()
    q4, x3 = np.zeros((4, 6)), np.zeros((3, 6))
    with pytest.raises(ValueError, match=r"got q \(4,\), qd \(3,\), tau \(\)$"):
        robot.forward_dynamics(q4, x3, np.zeros(6))
    with pytest.raises(ValueError, match=r"Expected tau with a batch shape that broadcasts "
                                         r"against q's and qd's \(4,\), got shape \(3, 6\)"):
        robot.forward_dynamics(q4, np.zeros(6), x3)
    with pytest.raises(ValueError, match=r"Expected f_tcp with a batch shape that broadcasts "
                                         r"against the joint values' \(4,\)"):
        robot.tcp_force_torques(q4, x3)
    with pytest.raises(ValueError, match=r"got q \(4,\), qd \(3,\)$"):
        dyn.mechanical_energy(robot, q4, x3)


def test_empty_batches_give_empty_results() -> None:
    robot = models.ur5()
    empty = np.zeros((0, 6))
    assert robot.inverse_dynamics(empty, np.zeros(6), np.zeros(6)).shape == (0, 6)
    assert robot.mass_matrix(empty).shape == (0, 6, 6)
    assert robot.gravity_torques(np.zeros((2, 0, 6))).shape == (2, 0, 6)


def test_bad_inertials_name_the_link() -> None:
    with pytest.raises(ValueError, match="non-negative mass for link 1"):
        dyn.inverse_dynamics(_one_link(masses=[-1.0]), [0.0], [0.0], [0.0])
    bad = np.diag([0.01, 0.01, -0.02])
    with pytest.raises(ValueError, match=r"positive .*definite inertia for link 1"):
        dyn.mass_matrix(_one_link(inertias=[bad]), [0.0])
    skew = np.array([[0.01, 0.005, 0], [0, 0.01, 0], [0, 0, 0.01]])
    with pytest.raises(ValueError, match="symmetric inertia for link 1"):
        dyn.gravity_torques(_one_link(inertias=[skew]), [0.0])
    with pytest.raises(ValueError, match="non-negative coulomb friction for joint 1"):
        dyn.friction_torques(_one_link(coulomb=[-0.5]), [1.0])
    robot = models.irb1100()
    with pytest.raises(ValueError, match="non-negative viscous friction for joint 3"):
        robot.with_friction([0, 0, -1, 0, 0, 0], 0.0)
    with pytest.raises(ValueError, match=r"viscous with shape \(6,\)"):
        robot.with_friction([0, 0], 0.0)
    inertias = np.array(robot.chain.inertias)
    inertias[3] = -np.eye(3) * 1e-3
    with pytest.raises(ValueError, match=r"link 4 \(joint4\)|link 4"):
        dyn.check_inertials(robot.chain.replace(inertias=inertias), robot.joint_names)
    with pytest.raises(ValueError, match="payload"):
        robot.with_payload(1.0, [0, 0, 0], -np.eye(3))
    with pytest.raises(ValueError, match="mass >= 0"):
        robot.with_payload(-1.0)


def test_singular_mass_matrix_raises() -> None:
    from robotik.errors import SingularityError

    massless = _one_link(masses=[0.0], inertias=[np.zeros((3, 3))])
    with pytest.raises(SingularityError, match="positive definite"):
        dyn.forward_dynamics(massless, [0.0], [0.0], [1.0])
    with pytest.raises(SingularityError, match="positive definite"):  # a batch as well
        dyn.forward_dynamics(massless, np.zeros((3, 1)), np.zeros((3, 1)), np.ones((3, 1)))


def test_robot_methods_delegate(rng) -> None:
    robot = models.irb1100()
    q = rng.uniform(-1, 1, 6)
    np.testing.assert_array_equal(robot.mass_matrix(q), dyn.mass_matrix(robot.chain, q))
    np.testing.assert_array_equal(robot.gravity_torques(q), dyn.gravity_torques(robot, q))
    heavy = robot.with_payload(2.0)
    assert heavy.name == robot.name and heavy.chain.masses[-1] == robot.chain.masses[-1] + 2


def test_dynamics_does_not_import_robots_or_plotting() -> None:
    import subprocess
    import sys

    code = ("import sys, robotik.dynamics; "
            "print(any(m.startswith(('robotik.robots', 'robotik.plotting', 'matplotlib', "
            "'pinocchio')) for m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "False"


@pytest.mark.parametrize("m_shape,b_shape", [((), ()), ((), (4,)), ((3,), ()), ((3,), (3,)),
                                             ((2, 1), (1, 5))])
def test_cholesky_solve_equals_a_linear_solve(m_shape, b_shape, rng) -> None:
    A = rng.normal(size=(*m_shape, 5, 5))
    M = A @ np.swapaxes(A, -1, -2) + 5 * np.eye(5)
    b = rng.normal(size=(*b_shape, 5))
    x = dyn.cholesky_solve(M, b)
    shape = np.broadcast_shapes(m_shape, b_shape)
    assert x.shape == (*shape, 5)
    expected = np.linalg.solve(np.broadcast_to(M, (*shape, 5, 5)),
                               np.broadcast_to(b, (*shape, 5))[..., None])[..., 0]
    np.testing.assert_allclose(x, expected, atol=1e-12)


def test_cholesky_solve_bad_input() -> None:
    from robotik.errors import SingularityError

    with pytest.raises(ValueError, match=r"Expected M with shape \(\.\.\., n, n\), got shape "
                                         r"\(2, 3\)"):
        dyn.cholesky_solve(np.ones((2, 3)), np.ones(3))
    with pytest.raises(ValueError, match=r"Expected b \(right-hand sides\) with shape "
                                         r"\(\.\.\., 2\)"):
        dyn.cholesky_solve(np.eye(2), np.ones(3))
    with pytest.raises(ValueError, match="Expected b with finite entries, got NaN"):
        dyn.cholesky_solve(np.eye(2), [np.nan, 1.0])
    with pytest.raises(ValueError, match="Expected M and b with broadcastable batch shapes"):
        dyn.cholesky_solve(np.tile(np.eye(2), (3, 1, 1)), np.ones((4, 2)))
    with pytest.raises(SingularityError, match="not positive definite"):
        dyn.cholesky_solve(np.diag([1.0, -1.0]), [1.0, 1.0])
    with pytest.raises(SingularityError, match="not positive definite"):
        dyn.cholesky_solve(np.diag([1.0, -1.0])[None], [1.0, 1.0])
