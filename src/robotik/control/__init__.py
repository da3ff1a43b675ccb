"""Control: joint controllers that follow a trajectory, with dynamic compensation.

The sheet's "Verstärkung zur Verbesserung des Bahnfolgeverhaltens (Regelung mit
Kompensation der dynamischen Kräfte)": each function returns a :class:`Controller`, a
callable ``torque(t, q, qd)`` that :func:`robotik.dynamics.simulate` (and
``robot.simulate``) accepts, tracking a :class:`~robotik.trajectories.JointTrajectory`:

- :func:`pd`: PD only (lags and sags);
- :func:`pd_gravity`: PD plus gravity compensation G(q);
- :func:`pid_feedforward`: PID plus the inverse dynamics of the reference;
- :func:`computed_torque`: feedback linearisation with the inverse dynamics.

``model=`` gives a controller a mismatched robot model (a wrong payload or friction) and
``tau_max=`` the actuator saturation (from the drives' peak torques).
:func:`tracking_study` runs one reference under several controllers and compares the
errors.
"""

from ._controllers import Controller, computed_torque, pd, pd_gravity, pid_feedforward
from ._study import TrackingResult, TrackingStudy, tracking_study

__all__ = [
    "Controller",
    "TrackingResult",
    "TrackingStudy",
    "computed_torque",
    "pd",
    "pd_gravity",
    "pid_feedforward",
    "tracking_study",
]
