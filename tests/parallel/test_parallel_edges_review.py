"""Second review of the parallel robots' edges: the statics' singularity test in any unit of
length, the reasons given for far-away or degenerate input, and the mirror assembly mode of
the Stewart platform (reported in range by design: lengths cannot tell it apart)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import robotik.transforms as tf
from robotik.errors import SingularityError, UnreachablePoseError
from robotik.parallel import DeltaRobot, StewartPlatform

DELTA = DeltaRobot(0.2, 0.05, 0.3, 0.8)
SP = StewartPlatform.hexagonal(0.5, 0.3, np.deg2rad(20.0), np.deg2rad(20.0),
                               leg_range=(0.45, 0.85))
LOAD = [0.0, 0.0, 100.0, 0.0, 0.0, 0.0]  # a pure force: the leg forces (N) are unit-free


def _in_unit(scale: float, yaw: float) -> tuple[StewartPlatform, np.ndarray]:
    """SP drawn in another unit of length (1 m = ``scale`` units) at home turned by ``yaw``."""
    sp = StewartPlatform(SP.base_points * scale, SP.platform_points * scale)
    T = SP.home_pose() @ tf.rot_z(yaw)
    T[:3, 3] *= scale
    return sp, T


# ------------------------------------------------------------------ Stewart statics
@pytest.mark.parametrize("scale", [1.0, 1e3, 1e-3])
def test_actuator_forces_near_fichter_do_not_depend_on_the_unit(scale: float) -> None:
    # 1e-9 rad from Fichter's singular yaw: condition number 2.68e9, well conditioned enough.
    # before: the test ran on the raw J (columns in m and m/rad), so the same pose in um
    # raised SingularityError while in m it gave the forces (and in mm from 1e-10 rad on)
    sp, T = _in_unit(scale, math.pi / 2 - 1e-9)
    assert sp.condition_number(T) == pytest.approx(2.6752e9, rel=1e-3)
    tau = sp.actuator_forces(T, LOAD)
    ref = SP.actuator_forces(_in_unit(1.0, math.pi / 2 - 1e-9)[1], LOAD)
    np.testing.assert_allclose(tau, ref, rtol=1e-5)
    assert tau[0] == pytest.approx(2.409e10, rel=1e-3)
    np.testing.assert_allclose(sp.jacobian(T).T @ tau, LOAD, atol=1e-6 * np.abs(tau).max())


@pytest.mark.parametrize("scale", [1.0, 1e3, 1e-3])
def test_actuator_forces_singular_past_1e12_in_every_unit(scale: float) -> None:
    # 1e-12 rad from the singular yaw: condition number 2.68e12 > 1e12 in every unit
    sp, T = _in_unit(scale, math.pi / 2 - 1e-12)
    with pytest.raises(SingularityError, match=r"singular pose: J\^T tau = w has no unique "
                                               r"solution \(expected condition_number <= "
                                               r"1e12, got 2\.68e\+12\)"):
        sp.actuator_forces(T, LOAD)
    with pytest.raises(SingularityError, match=r"singular pose at index \(1,\)"):
        sp.actuator_forces(np.stack([_in_unit(scale, 0.1)[1], T]), LOAD)


def test_condition_number_at_fichter_is_rounding_level_not_inf() -> None:
    # the docstring: at a singular pose kappa is about 1e16 (inf only for sigma_min == 0)
    kappa = float(SP.condition_number(SP.home_pose() @ tf.rot_z(math.pi / 2)))
    assert 1e14 < kappa < 1e17
    with pytest.raises(SingularityError, match=r"got (\d\.\d+e\+1[4-7]|inf)\)"):
        SP.actuator_forces(SP.home_pose() @ tf.rot_z(math.pi / 2), LOAD)


# --------------------------------------------------------------- Stewart Jacobian
def test_jacobian_zero_leg_names_the_leg_and_the_pose() -> None:
    # leg 3's platform joint on its base joint at T = I: d_3 = 0 exactly
    platform = SP.platform_points.copy()
    platform[3] = SP.base_points[3]
    sp = StewartPlatform(SP.base_points, platform)
    assert sp.inverse_kinematics(np.eye(4))[3] == 0.0
    # before: "Expected T with legs of nonzero length, got a leg of length 0" (which leg?)
    with pytest.raises(ValueError, match=r"Expected T with legs of nonzero length \(the leg "
                                         r"direction u_i = d_i / l_i is undefined\), got "
                                         r"leg 3 of length 0\.0$"):
        sp.jacobian(np.eye(4))
    with pytest.raises(ValueError, match=r"got leg 3 of length 0\.0 at index \(1,\)$"):
        sp.jacobian(np.stack([tf.trans_z(0.6), np.eye(4)]))
    with pytest.raises(ValueError, match=r"leg 3 of length 0\.0 at index \(0, 1\)$"):
        sp.condition_number(np.stack([tf.trans_z(0.6), np.eye(4)])[None])
    assert np.isfinite(sp.jacobian(tf.trans_z(0.6))).all()


# ---------------------------------------------------------------- Delta IK reasons
@pytest.mark.parametrize("p", [[0.0, 0.0, -1e300], [1e200, 0.0, -1.0], [0.0, -3e160, -0.5]])
def test_delta_far_position_is_reported_out_of_reach_of_an_arm(p: list[float]) -> None:
    # |p|^2 overflows to inf: before, inf <= inf said every arm reaches p, and the message
    # blamed the assembly mode ("the forward kinematics of the solved angles misses p");
    # the third p (arm 0's rho stays finite) was reported right before as well
    with pytest.raises(UnreachablePoseError, match=r"outside the Delta workspace: arm 0 "
                                                   r"cannot reach it"):
        DELTA.inverse_kinematics(p)
    with np.errstate(over="ignore", invalid="ignore"):
        with pytest.raises(UnreachablePoseError, match=r"at index \(1,\) is outside the "
                                                       r"Delta workspace: arm 0 cannot"):
            DELTA.inverse_kinematics([[0.0, 0.0, -0.7], p])
        assert not DELTA.reachable(p)
        assert DELTA.reachable([[0.0, 0.0, -0.7], p]).tolist() == [True, False]
    # an ordinary miss keeps its reason
    with pytest.raises(UnreachablePoseError, match="arm 0 cannot reach it"):
        DELTA.inverse_kinematics([0.0, 0.0, -2.0])


# ------------------------------------------------------ Stewart mirror assembly mode
def test_mirror_pose_has_the_same_lengths_and_the_other_sign_of_det_j() -> None:
    """The documented decision: a pose below the base plane is judged by its leg lengths,
    which equal those of its mirror image above, so it is in range; it belongs to the mirror
    assembly mode, det J has the other sign, and a straight lift from one to the other
    passes det J = 0 (platform in the base plane)."""
    H = SP.home_pose()
    M = np.diag([1.0, 1.0, -1.0, 1.0])
    for T in (H, tf.trans_z(0.6) @ tf.trans_x(0.03) @ tf.rot_z(0.2)):
        below = M @ T @ M  # the platform (planar, z = 0) reflected in the base plane
        np.testing.assert_allclose(SP.inverse_kinematics(below), SP.inverse_kinematics(T),
                                   rtol=0, atol=1e-15)  # strict: in range, no error
        assert SP.within_range(SP.inverse_kinematics(below))
        det_up, det_down = (float(np.linalg.det(SP.jacobian(X))) for X in (T, below))
        assert det_up == pytest.approx(-det_down, rel=1e-12) and abs(det_up) > 1e-3
        assert np.all(SP.leg_vectors(below)[:, 2] < 0.0)  # the recipe of the class notes
        assert np.all(SP.leg_vectors(T)[:, 2] > 0.0)
    # home and its mirror image: det J = -0.1120 and +0.1120; 0 with the platform at z = 0
    h = H[2, 3]
    dets = [float(np.linalg.det(SP.jacobian(tf.trans_z(z)))) for z in (h, 0.0, -h)]
    np.testing.assert_allclose(dets, [-0.11201487, 0.0, 0.11201487], rtol=0, atol=1e-8)
    # FK from home stays in the working mode; all_solutions(above_base=True) drops mirrors
    res = SP.forward_kinematics(SP.inverse_kinematics(H))
    np.testing.assert_allclose(res.T, H, rtol=0, atol=1e-12)
    modes = SP.all_solutions(SP.inverse_kinematics(H), 300, rng=0, above_base=True)
    assert len(modes) >= 1 and np.all(SP.leg_vectors(modes)[..., 2] > 0.0)
