"""Dynamics: the 1-DOF drive with friction and the multibody equation of motion.

The formula sheet's chapter *Roboterdynamik*:

- :class:`LinearDrive`: ``F = m a + f_v v + f_c sign(v) + g`` with inverse and direct
  dynamics and a stick-slip simulation;
- the multibody terms of ``tau = M(q) qdd + V(q, qd) qd + F(qd) + G(q) + J(q)^T f``:
  :func:`inverse_dynamics` (recursive Newton-Euler), :func:`mass_matrix` (composite rigid
  bodies), :func:`coriolis_matrix`, :func:`velocity_torques`, :func:`gravity_torques`,
  :func:`friction_torques`, :func:`tcp_force_torques`;
- :func:`forward_dynamics` (Cholesky solve), :func:`simulate` (fixed-step integration with
  stiction), :func:`cartesian_dynamics` (operational-space inertia), :func:`with_payload`.

Every function takes a :class:`~robotik.kinematics.Chain` or a
:class:`~robotik.robots.SerialRobot` (whose methods of the same names delegate here) and
serves one state, shape (n,), or a batch, shape (..., n).
"""

from __future__ import annotations

from robotik.dynamics._cartesian import (
    CartesianDynamics,
    cartesian_dynamics,
    jacobian_derivative_times_velocity,
)
from robotik.dynamics._coriolis import coriolis_matrix, mass_matrix_derivatives
from robotik.dynamics._drive import DriveTrajectory, LinearDrive
from robotik.dynamics._forward import cholesky_solve, forward_dynamics
from robotik.dynamics._payload import combine_inertias, with_friction, with_payload
from robotik.dynamics._simulate import Trajectory, mechanical_energy, simulate
from robotik.dynamics._terms import (
    friction_torques,
    gravity_torques,
    inverse_dynamics,
    mass_matrix,
    tcp_force_torques,
    velocity_torques,
)
from robotik.kinematics import check_inertials  # re-export: the chain checks its inertials

__all__ = [
    "CartesianDynamics",
    "DriveTrajectory",
    "LinearDrive",
    "Trajectory",
    "cartesian_dynamics",
    "check_inertials",
    "cholesky_solve",
    "combine_inertias",
    "coriolis_matrix",
    "forward_dynamics",
    "friction_torques",
    "gravity_torques",
    "inverse_dynamics",
    "jacobian_derivative_times_velocity",
    "mass_matrix",
    "mass_matrix_derivatives",
    "mechanical_energy",
    "simulate",
    "tcp_force_torques",
    "velocity_torques",
    "with_friction",
    "with_payload",
]
