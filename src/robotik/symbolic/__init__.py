"""Symbolic derivations with sympy (optional: ``pip install robotik[symbolic]``).

Forward kinematics, the geometric Jacobian and its determinant (factorised into the
shoulder, elbow and wrist singularities), and the equations of motion by Lagrange
(M, C from the Christoffel symbols, G). sympy is imported only when a function here is
called, so ``import robotik.symbolic`` works without it.

>>> from robotik.symbolic import symbolic_forward_kinematics
>>> from robotik.models import planar
>>> symbolic_forward_kinematics(planar([1.0, 1.0]))[0, 3]
cos(q1) + cos(q1 + q2)
"""

from robotik.symbolic._forward import joint_symbols, symbolic_forward_kinematics
from robotik.symbolic._jacobian import (
    JacobianDeterminant,
    jacobian_determinant,
    symbolic_jacobian,
)
from robotik.symbolic._lagrange import (
    LagrangeDynamics,
    joint_velocity_symbols,
    lagrange_dynamics,
)

__all__ = ["JacobianDeterminant", "LagrangeDynamics", "jacobian_determinant", "joint_symbols",
           "joint_velocity_symbols", "lagrange_dynamics", "symbolic_forward_kinematics",
           "symbolic_jacobian"]
