"""Kinematics kernels: forward kinematics, Jacobians, singularities, inverse kinematics.

The kernels work on the arrays of a :class:`Chain`; :class:`robotik.robots.SerialRobot`
methods delegate to them.
"""

from robotik.kinematics._chain import (
    Chain,
    ChainLike,
    as_chain,
    chain_frames,
    check_inertials,
    joint_motion,
    warn_if_degrees,
)
from robotik.kinematics._forward import forward_kinematics, link_frames
from robotik.kinematics._ik import IKSolutions, analytic_inverse_kinematics, confdata_from_joints
from robotik.kinematics._jacobian import (
    analytic_jacobian,
    euler_rate_matrix,
    jacobian,
    jacobian_derivative,
    numeric_jacobian,
)
from robotik.kinematics._kernels import kernel_source
from robotik.kinematics._numeric_ik import IKResult, solve_ik
from robotik.kinematics._opw import opw_forward, opw_inverse
from robotik.kinematics._opw_geometry import OPWGeometry
from robotik.kinematics._opw_parameters import OPWParameters
from robotik.kinematics._paths import CartesianPath, cartesian_path
from robotik.kinematics._singularities import (
    ManipulabilityEllipsoid,
    Singularity,
    condition_number,
    manipulability,
    manipulability_ellipsoid,
    opw_singularity_factors,
    raise_if_singular,
    singular_values,
    singularities,
)
from robotik.kinematics._velocity import ResolvedRateResult, joint_velocities, resolved_rate

__all__ = [
    "CartesianPath",
    "Chain",
    "ChainLike",
    "IKResult",
    "IKSolutions",
    "ManipulabilityEllipsoid",
    "OPWGeometry",
    "OPWParameters",
    "ResolvedRateResult",
    "Singularity",
    "analytic_inverse_kinematics",
    "analytic_jacobian",
    "as_chain",
    "cartesian_path",
    "chain_frames",
    "check_inertials",
    "condition_number",
    "confdata_from_joints",
    "euler_rate_matrix",
    "forward_kinematics",
    "jacobian",
    "jacobian_derivative",
    "joint_motion",
    "joint_velocities",
    "kernel_source",
    "link_frames",
    "manipulability",
    "manipulability_ellipsoid",
    "numeric_jacobian",
    "opw_forward",
    "opw_inverse",
    "opw_singularity_factors",
    "raise_if_singular",
    "resolved_rate",
    "singular_values",
    "singularities",
    "solve_ik",
    "warn_if_degrees",
]
