"""Pinocchio interop: a :class:`~robotik.robots.SerialRobot` as a ``pinocchio.Model``.

Requires Pinocchio (``pip install pin`` or ``robotik[pinocchio]``). The model is built
joint by joint, so the robot's joint frames become Pinocchio's joint frames exactly:

- joint i is a revolute (``JointModelRX/RY/RZ`` or ``RevoluteUnaligned``) or prismatic
  (``PX/PY/PZ`` or ``PrismaticUnaligned``) joint about the chain's axis;
- its placement in joint i-1 is ``placement_i @ motion_i(offset_i)`` (the offset folded in),
  and joint 1's placement in the universe also contains the robot's ``base``;
- joint limits, speed and effort limits, viscous (``model.damping``) and Coulomb
  coefficients are copied; Coulomb friction ``f_c`` becomes the dry-friction range
  ``[-f_c, f_c]`` (``lowerDryFrictionLimit``, ``upperDryFrictionLimit`` = ``model.friction``),
  as Pinocchio's URDF parser builds it (Pinocchio's ``rnea``/``aba`` do not apply friction:
  ``pin.rnea(...) == robot.inverse_dynamics(...) - robot.friction_torques(v)``);
- link i's inertia (mass, centre of mass and tensor about it, in joint frame i) is appended
  to joint i;
- frames ``"base"`` (fixed on the universe), one ``JOINT`` frame per joint, ``"flange"``
  and ``"tcp"`` (``OP_FRAME`` on the last joint) are added, so no joint may be named
  ``"universe"``, ``"base"``, ``"flange"`` or ``"tcp"`` (``ValueError``).

So ``data.oMi[i]`` equals ``robot.link_frames(q)[i]`` and ``data.oMf[tool_frame_id]`` equals
``robot.forward_kinematics(q)``, with Pinocchio's ``q`` equal to robotik's ``q``.
"""

from robotik.interop._pinocchio import to_pinocchio

__all__ = ["to_pinocchio"]
