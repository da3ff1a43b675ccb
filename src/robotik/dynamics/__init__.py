"""Dynamics: the multibody equation of motion.

The formula sheet's chapter *Roboterdynamik* (the 1-DOF drive ``F = m a + f_v v + f_c
sign(v) + g``, :class:`robotik.drives.LinearDrive`, lives in :mod:`robotik.drives`):

- the multibody terms of ``tau = M(q) qdd + V(q, qd) qd + F(qd) + G(q) + J(q)^T f``:
  :func:`inverse_dynamics` (recursive Newton-Euler), :func:`mass_matrix` (composite rigid
  bodies), :func:`coriolis_matrix`, :func:`velocity_torques`, :func:`gravity_torques`,
  :func:`friction_torques`, :func:`tcp_force_torques`;
- :func:`forward_dynamics` (Cholesky solve), :func:`simulate` (fixed-step integration with
  stiction, a :class:`SimulationResult`), :func:`cartesian_dynamics` (operational-space
  inertia), :func:`with_payload`.

Every function takes a :class:`~robotik.kinematics.Chain` or a
:class:`~robotik.robots.SerialRobot` (whose methods of the same names delegate here) and
serves one state, shape (n,), or a batch, shape (..., n).
"""

import warnings as _warnings
from typing import Any as _Any

from robotik.dynamics._cartesian import (
    CartesianDynamics,
    cartesian_dynamics,
    jacobian_derivative_times_velocity,
)
from robotik.dynamics._coriolis import coriolis_matrix, mass_matrix_derivatives
from robotik.dynamics._forward import cholesky_solve, forward_dynamics
from robotik.dynamics._payload import combine_inertias, with_friction, with_payload
from robotik.dynamics._simulate import SimulationResult, mechanical_energy, simulate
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
    "SimulationResult",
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

#: names kept for one release: old name -> (module, new name, what to write instead)
_DEPRECATED = {
    "Trajectory": ("robotik.dynamics._simulate", "SimulationResult",
                   "robotik.dynamics.SimulationResult (the result of simulate)"),
    "LinearDrive": ("robotik.drives", "LinearDrive", "robotik.drives.LinearDrive"),
    "DriveTrajectory": ("robotik.drives", "DriveTrajectory",
                        "robotik.drives.DriveTrajectory"),
}


def __getattr__(name: str) -> _Any:
    """Deprecated names, resolved on use (dynamics does not import drives when loaded)."""
    if name in _DEPRECATED:
        import importlib

        module, new, hint = _DEPRECATED[name]
        _warnings.warn(f"robotik.dynamics.{name} is deprecated and will be removed in the next "
                      f"release: use {hint}", DeprecationWarning, stacklevel=2)
        return getattr(importlib.import_module(module), new)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
