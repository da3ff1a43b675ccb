"""cartesian_path on a line that ends on a singular set: no configuration change (the
mirror of a line that starts on one), while a line crossing a singular set in the middle
still reports the change; the reversed line reports the same as the forward one."""

from __future__ import annotations

import numpy as np
import pytest

from robotik.errors import SingularityError
from robotik.kinematics import analytic_inverse_kinematics, cartesian_path, opw_singularity_factors
from robotik.models import irb1100

#: the cfx bit that flips across each singular set (wrist: q5 < 0, elbow, shoulder)
_BIT = {"wrist": 1, "elbow": 2, "shoulder": 4}
#: the factor of opw_singularity_factors (r, sin(theta3 + psi3), sin theta5) per set
_FACTOR = {"shoulder": 0, "elbow": 1, "wrist": 2}


@pytest.fixture(scope="module")
def robot():
    return irb1100()


def _fk(robot, deg):
    return robot.forward_kinematics(np.deg2rad(deg))


def _ry(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _ending(robot, kind):
    """A line of 11 steps from a regular pose to a pose on the ``kind`` singular set."""
    T0 = _fk(robot, [0, 10, -20, 0, 40, 0])
    if kind == "elbow":  # the arm stretched (theta3 + psi3 = 0)
        q = np.deg2rad([0.0, 10.0, 0.0, 0.0, 40.0, 0.0])
        q[2] = -np.pi / 2 - np.arctan2(-0.010, 0.300)
        return T0, robot.forward_kinematics(q)
    if kind == "wrist":  # q5 from 20 deg to 0, q4 and q6 off zero
        return _fk(robot, [10, 20, -30, 30, 20, 40]), _fk(robot, [10, 20, -30, 30, 0, 40])
    Ta = _fk(robot, [0, -20, -40, 0, 60, 0])  # shoulder: the wrist centre ends on axis 1
    wc = Ta[:3, 3] - 0.064 * Ta[:3, 2]
    Tb = Ta.copy()
    Tb[0, 3] -= wc[0]
    return Ta, Tb


@pytest.mark.parametrize("kind", ["elbow", "wrist", "shoulder"])
def test_a_path_ending_on_a_singular_set_is_no_configuration_change(robot, kind) -> None:
    # old code: "the path passes the <kind> singularity at step 10 of 11 ...: a
    # configuration change cfx 0 -> cfx 0 ^ bit" (cfx_after set) for a line that only
    # reaches the singular set at its last pose
    T0, T1 = _ending(robot, kind)
    path = cartesian_path(robot, T0, T1, 11, on_failure="report")
    assert not path.success and path.step == 10 and path.singularity == kind
    assert path.factors[10, ("wrist", "elbow", "shoulder").index(kind)] < 1e-12
    assert path.cfx_after is None and "configuration change" not in path.message
    assert f"ends at the {kind} singularity (step 10 of 11" in path.message
    # the solved steps reproduce the line in the start's configuration
    np.testing.assert_allclose(robot.forward_kinematics(path.q[:10]), path.T[:10], atol=1e-9)
    assert np.isnan(path.q[10:]).all()
    # independent check that nothing is crossed: at the end pose the configuration and its
    # neighbour across the set coincide (the analytic IK merges them), and its solution in
    # the path's configuration reaches the pose on the singular set
    ik = analytic_inverse_kinematics(robot, T1)
    assert ik.status[path.cfx] == "ok" and ik.status[path.cfx ^ _BIT[kind]] == "merged"
    np.testing.assert_allclose(robot.forward_kinematics(ik.q[path.cfx]), T1, atol=1e-12)
    factor = opw_singularity_factors(robot.opw_parameters, ik.q[path.cfx])[_FACTOR[kind]]
    assert abs(factor) < 1e-12
    with pytest.raises(SingularityError, match=rf"ends at the {kind} singularity"):
        cartesian_path(robot, T0, T1, 11)


def test_a_fine_path_ending_on_the_wrist_set_is_no_configuration_change(robot) -> None:
    # with 2001 steps the last three lie within singular_tol of q5 = 0: the run of singular
    # steps goes on to the end, the line still only reaches the set
    T0, T1 = _fk(robot, [0, 10, -20, 0, 40, 0]), _fk(robot, [0, 10, -20, 0, 0, 0])
    path = cartesian_path(robot, T0, T1, 2001, on_failure="report")
    assert path.step == 1998 and path.singularity == "wrist" and path.cfx_after is None
    assert (path.factors[1998:, 0] < 1e-3).all() and path.factors[1997, 0] >= 1e-3
    assert "ends at the wrist singularity (steps 1998 to 2000 of 2001" in path.message


def _crossing(robot, kind):
    """A line that crosses the ``kind`` singular set in the middle, and its step count."""
    if kind == "wrist":  # tool tilted by -+11.5 deg about y through q5 = 0 (step 10 of 21)
        T = _fk(robot, [0, 10, -20, 0, 0, 0])
        Ta, Tb = T.copy(), T.copy()
        Ta[:3, :3] = T[:3, :3] @ _ry(-0.2)
        Tb[:3, :3] = T[:3, :3] @ _ry(0.2)
        return Ta, Tb, 21
    if kind == "wrist jump":  # q5 from 40 to -40 deg, q5 = 0 between two samples
        return _fk(robot, [0, 10, -20, 0, 40, 0]), _fk(robot, [0, 10, -20, 0, -40, 0]), 41
    Ta = _fk(robot, [0, -20, -40, 0, 60, 0])  # shoulder: the wrist centre across axis 1
    wc = Ta[:3, 3] - 0.064 * Ta[:3, 2]
    Tb = Ta.copy()
    Tb[0, 3] -= 2 * wc[0]
    return Ta, Tb, 41


@pytest.mark.parametrize(("kind", "step"), [("wrist", 10), ("wrist jump", 20),
                                            ("shoulder", 20)])
def test_a_path_crossing_in_the_middle_still_reports_the_change(robot, kind, step) -> None:
    Ta, Tb, n = _crossing(robot, kind)
    path = cartesian_path(robot, Ta, Tb, n, on_failure="report")
    singularity = kind.split()[0]
    assert not path.success and path.step == step and path.singularity == singularity
    assert path.cfx_after == path.cfx ^ _BIT[singularity]
    assert f"configuration change cfx {path.cfx} -> cfx {path.cfx_after}" in path.message
    # beyond the crossing the goal lies on the far side: its solution in the continued
    # configuration is regular (the line does not end on the set): |sin q5| = 0.2 or 0.64,
    # the wrist centre 45.6 mm from axis 1
    ik = analytic_inverse_kinematics(robot, Tb)
    assert ik.status[path.cfx_after] == "ok"
    factor = opw_singularity_factors(robot.opw_parameters, ik.q[path.cfx_after])
    assert abs(factor[_FACTOR[singularity]]) > 0.04


@pytest.mark.parametrize("case", ["end elbow", "end wrist", "end shoulder", "cross wrist",
                                  "cross wrist jump", "cross shoulder"])
def test_the_reversed_path_reports_the_same(robot, case) -> None:
    what, kind = case.split(" ", 1)
    if what == "end":
        Ta, Tb = _ending(robot, kind)
        n = 11
    else:
        Ta, Tb, n = _crossing(robot, kind)
    forward = cartesian_path(robot, Ta, Tb, n, on_failure="report")
    backward = cartesian_path(robot, Tb, Ta, n, cfx=forward.cfx, on_failure="report")
    assert (backward.success, backward.singularity, backward.cfx, backward.cfx_after) == (
        forward.success, forward.singularity, forward.cfx, forward.cfx_after)
    assert ("configuration change" in backward.message) == (
        "configuration change" in forward.message)
    np.testing.assert_allclose(backward.T, forward.T[::-1], atol=1e-12)
    if what == "end":  # ends on the set forward, starts on it backward
        assert forward.cfx_after is None and (forward.step, backward.step) == (n - 1, 0)
        assert "starts at" in backward.message and "ends at" in forward.message
    else:  # the same crossing, found from the other side (between the same two samples
        # for the jump: steps 20 and 21 of 41)
        assert forward.step + backward.step in (n - 1, n)
