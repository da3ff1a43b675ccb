"""What the frozen Chain derives: its OPW parameters, kernels, and nothing that goes stale.

The OPW parameters are derived from the chain's geometry and checked by forward kinematics
(robotik.kinematics.Chain.opw); derived robots (with_tool, with_chain, with_payload, ...)
are new chains, so their analytic IK always uses their own geometry.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from test_ik_opw import IRB_58, IRB_475, IRB_2400, ODD, opw_chain, pinocchio_model, pose_errors

from robotik.kinematics import Chain, OPWParameters, chain_frames, opw_forward
from robotik.models import irb1100, irb1100_dh_rows, planar, puma560, scara, ur5
from robotik.robots import SerialRobot


def _pinocchio_tcp(robot: SerialRobot, q: np.ndarray) -> np.ndarray:
    """T_world_TCP of a Pinocchio model built joint by joint from the chain."""
    chain = robot.chain
    model, frame = pinocchio_model(chain)
    data = model.createData()
    out = np.empty((*q.shape[:-1], 4, 4))
    for idx in np.ndindex(q.shape[:-1]):
        pin.framesForwardKinematics(model, data, q[idx])
        out[idx] = chain.base @ data.oMf[frame].homogeneous
    return out


# ------------------------------------------------------------------ derivation
@pytest.mark.parametrize("variant,params", [("0.58", IRB_58), ("0.475", IRB_475)])
def test_library_model_parameters_are_derived_exactly(variant: str,
                                                      params: OPWParameters) -> None:
    robot = irb1100(variant)
    assert robot.opw_parameters == params  # the published values, bit for bit
    assert robot.chain.opw is not None
    np.testing.assert_array_equal(robot.chain.opw.base, np.eye(4))
    np.testing.assert_array_equal(robot.chain.opw.flange, np.eye(4))


@pytest.mark.parametrize("params", [IRB_58, IRB_2400, ODD], ids=["irb1100", "irb2400", "odd"])
def test_parameters_of_a_chain_built_from_them(params: OPWParameters) -> None:
    # lateral offset b, a1, mirrored axes (signs) and offsets come back as they were made
    derived = opw_chain(params).opw
    assert derived is not None
    p = derived.parameters
    assert p.signs == params.signs
    for name in ("a1", "a2", "b", "c1", "c2", "c3", "c4"):
        assert getattr(p, name) == pytest.approx(getattr(params, name), abs=1e-15)
    np.testing.assert_allclose(p.offsets, params.offsets, atol=1e-15)


def test_standard_dh_chain_has_the_same_parameters_as_the_modified_one() -> None:
    standard = SerialRobot.from_standard_dh(irb1100_dh_rows("0.58", "standard"))
    modified = SerialRobot.from_modified_dh(irb1100_dh_rows("0.58", "modified"))
    assert modified.opw_parameters == IRB_58
    assert standard.opw_parameters is not None
    q = np.random.default_rng(3).uniform(-np.pi, np.pi, (50, 6))
    # the same arm: the same flange poses through each chain's own OPW frames
    for robot in (standard, modified):
        geometry = robot.chain.opw
        assert geometry is not None
        T = geometry.flange_poses(robot.forward_kinematics(q))
        np.testing.assert_allclose(opw_forward(geometry.parameters, q), T, atol=1e-13)


def test_puma560_is_opw_shaped_with_a_lateral_offset(rng: np.random.Generator) -> None:
    robot = puma560()
    p = robot.opw_parameters
    assert p is not None and abs(p.b) == pytest.approx(0.15005, abs=1e-15)
    q = rng.uniform(robot.lower, robot.upper, (200, 6))
    T = robot.forward_kinematics(q)
    sols = robot.inverse_kinematics(T, within_limits=False)
    assert sols.valid.any(axis=-1).all()
    ok = sols.valid
    dp, dr = pose_errors(_pinocchio_tcp(robot, np.where(ok[..., None], sols.q, 0.0)),
                         T[:, None])
    assert dp[ok].max() < 1e-9 and dr[ok].max() < 1e-9


@pytest.mark.parametrize("factory", [ur5, scara, lambda: planar([0.5, 0.4])],
                         ids=["ur5", "scara", "planar"])
def test_chains_that_are_not_opw_shaped_have_none(factory) -> None:
    robot = factory()
    assert robot.chain.opw is None and robot.opw_parameters is None
    with pytest.raises(ValueError, match=r"not OPW-shaped .*use robotik\.kinematics\.solve_ik"):
        robot.inverse_kinematics(np.eye(4))


def test_a_urdf_style_chain_gets_frames_relating_it_to_the_opw_frames() -> None:
    # the IRB 1100 with a link-0 frame 0.1 m below axis 1's base plane and turned about z,
    # and a flange 0.02 m off axis 6: OPW frames that are not the chain's own
    base_offset = np.eye(4)
    base_offset[:3, :3] = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
    base_offset[:3, 3] = [0.0, 0.0, 0.1]
    flange = np.eye(4)
    flange[:3, 3] = [0.02, 0.0, 0.0]
    chain = irb1100().chain
    placements = np.array(chain.placements)
    placements[0] = base_offset @ placements[0]
    shifted = chain.replace(placements=placements, flange=flange)
    geometry = shifted.opw
    assert geometry is not None
    assert not np.allclose(geometry.base, np.eye(4)) or geometry.parameters.c1 != 0.327
    robot = SerialRobot(shifted, name="shifted")
    q = np.random.default_rng(5).uniform(robot.lower, robot.upper, (100, 6))
    T = robot.forward_kinematics(q)
    sols = robot.inverse_kinematics(T, within_limits=False)
    assert sols.valid.any(axis=-1).all()
    ok = sols.valid
    dp, dr = pose_errors(robot.forward_kinematics(np.where(ok[..., None], sols.q, 0.0)),
                         T[:, None])
    assert dp[ok].max() < 1e-9 and dr[ok].max() < 1e-9


# ------------------------------------------------------------------ given parameters
def test_given_parameters_are_checked_against_the_derived_ones() -> None:
    chain = irb1100().chain
    assert SerialRobot(chain, opw_parameters=IRB_58).opw_parameters == IRB_58
    wrong = OPWParameters(a1=0.0, a2=-0.010, b=0.0, c1=0.327, c2=0.281, c3=0.300, c4=0.064,
                          offsets=(0, 0, -np.pi / 2, 0, 0, 0))
    with pytest.raises(ValueError, match=r"Expected opw_parameters that describe the chain "
                                         r"of 'arm', got .*c2=0\.281.* gives .*c2=0\.28"):
        SerialRobot(chain, name="arm", opw_parameters=wrong)
    with pytest.raises(ValueError, match=r"not OPW-shaped .*drop opw_parameters"):
        SerialRobot(ur5().chain, opw_parameters=IRB_58)
    with pytest.raises(TypeError, match="Expected opw_parameters to be OPWParameters or None, "
                                        "got dict"):
        SerialRobot(chain, opw_parameters={"a1": 0.0})  # type: ignore[arg-type]


# ------------------------------------------------------------------ derived robots
def test_tool_and_base_changes_keep_the_analytic_ik_exact(rng: np.random.Generator) -> None:
    robot = irb1100()
    tool = np.eye(4)
    tool[:3, :3] = [[0, 0, 1], [0, 1, 0], [-1, 0, 0]]
    tool[:3, 3] = [0.05, 0.0, 0.12]
    base = np.eye(4)
    base[:3, 3] = [0.3, -0.2, 0.8]
    for derived in (robot.with_tool(tool), robot.with_base(base),
                    robot.with_tool(tool).with_base(base)):
        assert derived.opw_parameters == robot.opw_parameters
        q = rng.uniform(derived.lower, derived.upper, (50, 6))
        T = derived.forward_kinematics(q)
        sols = derived.inverse_kinematics(T, within_limits=False)
        assert sols.valid.any(axis=-1).all()
        dp, dr = pose_errors(derived.forward_kinematics(np.where(sols.valid[..., None],
                                                                 sols.q, 0.0)), T[:, None])
        assert dp[sols.valid].max() < 1e-9 and dr[sols.valid].max() < 1e-9


def test_payload_and_friction_share_the_geometry() -> None:
    robot = irb1100()
    robot.forward_kinematics(np.zeros(6))  # the kernels are built ...
    heavy = robot.with_payload(2.0, [0.0, 0.0, 0.05]).with_friction(np.zeros(6), np.zeros(6))
    assert heavy.chain.kernels is robot.chain.kernels  # ... once for both
    assert heavy.opw_parameters == robot.opw_parameters
    assert heavy.chain.masses[-1] == pytest.approx(robot.chain.masses[-1] + 2.0)


def test_a_chain_that_is_no_longer_opw_shaped_raises() -> None:
    robot = irb1100()
    robot.inverse_kinematics(np.eye(4))  # the parameters were derived and used ...
    placements = np.array(robot.chain.placements)
    tilt = np.eye(4)
    tilt[:3, :3] = [[1, 0, 0], [0, math.cos(1e-3), -math.sin(1e-3)],
                    [0, math.sin(1e-3), math.cos(1e-3)]]
    placements[4] = placements[4] @ tilt  # axis 5 tilted by 1 mrad: no spherical wrist
    bent = robot.with_chain(placements=placements)
    assert bent.opw_parameters is None  # ... and are not carried over
    with pytest.raises(ValueError, match=r"robot 'IRB 1100-4/0\.58' has no analytic inverse "
                                         r"kinematics .*not OPW-shaped"):
        bent.inverse_kinematics(robot.forward_kinematics(np.zeros(6)))


def _perturbed_rows(dalpha: list[float], dlength: list[float], dtheta: list[float]
                    ) -> np.ndarray:
    rows = irb1100_dh_rows("0.58", "modified").copy()
    rows[:, 0] += dalpha
    rows[:, 1] += dlength[:6]
    rows[:, 2] += dtheta
    rows[:, 3] += dlength[6:]
    return rows


#: the entries of the modified DH rows (alpha, a, theta, d) whose change keeps the arm
#: OPW-shaped: a0, a1, a2, a3 (base, shoulder, upper arm, elbow offsets), d1, d2, d3, d4,
#: d6 (heights, lateral offsets, forearm, flange) and every theta (offsets); a4, a5, d5 and
#: any twist break the spherical wrist or the parallel axes
_KEEPS_SHAPE = np.array([1, 1, 1, 1, 0, 0, 1, 1, 1, 1, 0, 1], dtype=float)
small = st.floats(-0.05, 0.05)


@settings(max_examples=60)
@given(st.booleans(), st.lists(st.sampled_from([0.0, 0.0, 1e-3, -0.02]), min_size=6,
                               max_size=6),
       st.lists(small, min_size=12, max_size=12), st.lists(small, min_size=6, max_size=6),
       st.integers(0, 2**31 - 1))
def test_property_perturbed_dh_rows_never_give_a_wrong_valid_solution(
        keep_shape: bool, dalpha: list[float], dlength: list[float], dtheta: list[float],
        seed: int) -> None:
    """Random perturbations of the IRB 1100's DH rows (twists, lengths, offsets): the analytic
    IK either refuses (the chain is no longer OPW-shaped) or every solution it reports valid
    reproduces the pose within 1e-9 (checked against Pinocchio). Half the examples change
    only what keeps the arm OPW-shaped, and those must keep their analytic IK."""
    if keep_shape:
        dalpha = [0.0] * 6
        dlength = list(np.array(dlength) * _KEEPS_SHAPE)
    robot = SerialRobot.from_modified_dh(_perturbed_rows(dalpha, dlength, dtheta),
                                         name="perturbed")
    q = np.random.default_rng(seed).uniform(-np.pi, np.pi, (8, 6))
    T = robot.forward_kinematics(q)
    if keep_shape:
        assert robot.opw_parameters is not None
    if robot.opw_parameters is None:
        with pytest.raises(ValueError, match="not OPW-shaped"):
            robot.inverse_kinematics(T)
        return
    sols = robot.inverse_kinematics(T, within_limits=False)
    ok = sols.valid
    assert ok.any(axis=-1).all()  # the original configuration's branch at least
    dp, dr = pose_errors(_pinocchio_tcp(robot, np.where(ok[..., None], sols.q, 0.0)),
                         T[:, None])
    assert dp[ok].max() <= 1e-9 and dr[ok].max() <= 1e-9


def test_perturbed_lengths_keep_the_arm_opw_shaped() -> None:
    # changed link lengths and joint offsets of an OPW arm are still an OPW arm
    rows = _perturbed_rows([0.0] * 6, [0.01, 0.02, 0.03, 0.02, 0.0, 0.0, 0.04, 0.01, 0.02, 0.05,
                                       0.0, 0.01], [0.1, -0.2, 0.0, 0.3, 0.0, 0.2])
    p = SerialRobot.from_modified_dh(rows).opw_parameters
    assert p is not None and p.b != 0.0 and p.a1 != 0.0


def test_the_chain_frames_reference_agrees_with_the_generated_kernels(
        rng: np.random.Generator) -> None:
    chain: Chain = puma560().chain
    q = rng.uniform(-np.pi, np.pi, (20, 6))
    from robotik.kinematics import link_frames

    np.testing.assert_allclose(link_frames(chain, q), chain_frames(chain, q), atol=1e-14)
