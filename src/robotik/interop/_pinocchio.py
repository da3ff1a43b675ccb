"""The implementation of :mod:`robotik.interop.pinocchio` (see there)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from robotik.kinematics import Chain, joint_motion
from robotik.robots import SerialRobot

__all__ = ["to_pinocchio"]

_AXIS_JOINTS = {
    (False, 0): pin.JointModelRX, (False, 1): pin.JointModelRY, (False, 2): pin.JointModelRZ,
    (True, 0): pin.JointModelPX, (True, 1): pin.JointModelPY, (True, 2): pin.JointModelPZ,
}


def _joint_model(axis: np.ndarray, prismatic: bool) -> Any:
    for k in range(3):
        unit = np.zeros(3)
        unit[k] = 1.0
        if np.allclose(axis, unit, atol=1e-15, rtol=0.0):
            return _AXIS_JOINTS[(prismatic, k)]()
    if prismatic:
        return pin.JointModelPrismaticUnaligned(*axis)
    return pin.JointModelRevoluteUnaligned(*axis)


def _se3(T: np.ndarray) -> Any:
    return pin.SE3(np.array(T[:3, :3]), np.array(T[:3, 3]))


#: names Pinocchio or :func:`to_pinocchio` give to other joints and frames of the model
_RESERVED_NAMES = ("universe", "base", "flange", "tcp")


def _check_joint_names(names: tuple[str, ...]) -> None:
    """Raise unless no joint is called like Pinocchio's root joint or an added frame."""
    for i, name in enumerate(names):
        if str(name) in _RESERVED_NAMES:
            raise ValueError(
                f"Expected joint names other than 'universe', 'base', 'flange' and 'tcp' (the "
                f"names of Pinocchio's root joint and of the frames to_pinocchio adds), got "
                f"joint {i + 1} named {str(name)!r}; rename it with "
                f"robot.replace(joint_names=...)")


def to_pinocchio(robot: SerialRobot) -> tuple[Any, int]:
    """Build a Pinocchio model of a serial robot.

    Parameters
    ----------
    robot : SerialRobot
        The robot (its chain, names and limits are used).

    Returns
    -------
    model : pinocchio.Model
        One joint per robot joint (``model.nq == robot.n_joints``, same joint order and
        names), with limits, friction, inertias and the frames ``"base"``, ``"flange"`` and
        ``"tcp"``.
    tool_frame_id : int
        The id of the ``"tcp"`` frame: ``data.oMf[tool_frame_id]`` is ``T_world_TCP``.

    Raises
    ------
    TypeError
        If ``robot`` is not a :class:`~robotik.robots.SerialRobot` (a bare
        :class:`~robotik.kinematics.Chain` has no joint and robot names: wrap it as
        ``SerialRobot(chain)``).
    ValueError
        If a joint is named ``"universe"``, ``"base"``, ``"flange"`` or ``"tcp"``: Pinocchio's
        root joint and the frames added here have these names, so ``model.getJointId`` or
        ``model.getFrameId`` would find the wrong one (or fail on two frames of one name).

    Notes
    -----
    Pinocchio has no joint offsets: ``motion_i(q_i + offset_i) = motion_i(offset_i)
    motion_i(q_i)`` for a joint about or along a fixed axis, so the offset is folded into
    the joint placement and Pinocchio's configuration equals robotik's q.

    Coulomb friction ``f_c`` becomes Pinocchio's dry-friction range
    ``lowerDryFrictionLimit = -f_c``, ``upperDryFrictionLimit = f_c`` (``model.friction``
    reads the upper one), as Pinocchio's URDF parser does with ``<dynamics friction=...>``;
    viscous friction becomes ``model.damping``. These are data only: Pinocchio's ``rnea``
    and ``aba`` do not apply them, so for a robot with friction (such as
    :func:`~robotik.models.irb1100`) ``pin.rnea(model, data, q, v, a)`` equals
    ``robot.inverse_dynamics(q, v, a) - robot.friction_torques(v)``, not
    ``robot.inverse_dynamics(q, v, a)``. robotik has no rotor inertia, so
    ``model.armature`` stays zero. Gravity is Pinocchio's default ``(0, 0, -9.81)``,
    robotik's default too. A robot without joints gives a model whose
    ``"flange"`` and ``"tcp"`` frames sit on the universe at ``base @ flange`` and
    ``base @ flange @ tool``.

    Examples
    --------
    >>> import pinocchio as pin
    >>> from robotik.models import irb1100
    >>> robot = irb1100()
    >>> model, tcp = to_pinocchio(robot)
    >>> data = model.createData()
    >>> q = np.deg2rad([10, 20, -30, 40, 50, 60])
    >>> pin.framesForwardKinematics(model, data, q)
    >>> bool(np.allclose(data.oMf[tcp].homogeneous, robot.forward_kinematics(q)))
    True

    Pinocchio's inverse dynamics leave the joint friction out:

    >>> v, a = np.full(6, 0.5), np.zeros(6)
    >>> tau = pin.rnea(model, data, q, v, a)
    >>> bool(np.allclose(tau, robot.inverse_dynamics(q, v, a) - robot.friction_torques(v)))
    True
    """
    if not isinstance(robot, SerialRobot):
        hint = "; wrap it as robotik.robots.SerialRobot(chain)" if isinstance(
            robot, Chain) else ""
        raise TypeError(f"Expected robot to be a SerialRobot, got {type(robot).__name__}"
                        f"{hint}")
    chain = robot.chain
    names = robot.joint_names
    _check_joint_names(names)
    model = pin.Model()
    model.name = str(robot.name)
    # the offsets folded into the placements: placement_i @ motion_i(offset_i)
    placements = chain.placements @ joint_motion(chain, np.zeros(chain.n_joints))
    parent = 0
    for i in range(chain.n_joints):
        axis, prismatic = chain.axes[i], bool(chain.prismatic[i])
        placement = chain.base @ placements[i] if i == 0 else placements[i]
        joint_id = model.addJoint(
            parent, _joint_model(axis, prismatic), _se3(placement), str(names[i]),
            np.array([robot.effort_limits[i]]), np.array([robot.velocity_limits[i]]),
            np.array([robot.lower[i]]), np.array([robot.upper[i]]))
        model.appendBodyToJoint(joint_id, pin.Inertia(float(chain.masses[i]),
                                                      np.array(chain.coms[i]),
                                                      np.array(chain.inertias[i])),
                                pin.SE3.Identity())
        model.addJointFrame(joint_id)
        parent = joint_id
    model.damping = np.array(chain.viscous, dtype=float)
    # a symmetric dry-friction range, as Pinocchio's URDF parser builds it (setting only
    # model.friction would leave the lower limit at 0)
    model.lowerDryFrictionLimit = -np.array(chain.coulomb, dtype=float)
    model.upperDryFrictionLimit = np.array(chain.coulomb, dtype=float)
    base = model.addFrame(pin.Frame("base", 0, 0, _se3(chain.base), pin.FrameType.OP_FRAME))
    if chain.n_joints:
        last_frame = model.getFrameId(str(names[-1]), pin.FrameType.JOINT)
        flange_placement = chain.flange
    else:  # no joint frame carries the base: the flange sits on the universe
        last_frame, flange_placement = base, chain.base @ chain.flange
    flange = model.addFrame(pin.Frame("flange", parent, last_frame, _se3(flange_placement),
                                      pin.FrameType.OP_FRAME))
    tcp = model.addFrame(pin.Frame("tcp", parent, flange, _se3(flange_placement @ chain.tool),
                                   pin.FrameType.OP_FRAME))
    return model, int(tcp)
