"""Planar vehicle motion models: unicycle, differential drive and kinematic bicycle.

Every model has the state ``(x, y, theta)`` (position of the reference point in the world
frame, heading from the world x axis, counter-clockwise positive) and turns its control into
a body velocity ``(v, omega)``; ``step`` then integrates exactly along the circular arc that a
constant ``(v, omega)`` traces over ``dt`` (see :func:`robotik.vehicles._arc.arc_step`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from robotik._validation import check_array, check_scalar

from ._arc import ARRAY, SCALAR, arc_partials, arc_step

__all__ = ["Bicycle", "DifferentialDrive", "Unicycle"]

FloatArray = NDArray[np.float64]
_isfinite = math.isfinite


def _check_inputs(
    state: ArrayLike, control: ArrayLike, dt: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray]:
    x = check_array(state, "state", (3,))
    u = check_array(control, "control", (2,))
    t = check_array(dt, "dt")
    try:
        np.broadcast_shapes(x.shape[:-1], u.shape[:-1], t.shape)
    except ValueError:
        raise ValueError(
            f"Expected state, control and dt with broadcastable batch shapes, got "
            f"{x.shape[:-1]}, {u.shape[:-1]} and {t.shape}"
        ) from None
    return x, u, t


def _as_single(state: Any, control: Any, dt: Any) -> tuple[float, ...] | None:
    """One configuration as six Python floats, or None (then the checked array path runs)."""
    try:
        if np.ndim(state) != 1 or np.ndim(control) != 1 or np.ndim(dt) != 0:
            return None
        x, y, th = (float(v) for v in state)
        u0, u1 = (float(v) for v in control)
        t = float(dt)
    except (TypeError, ValueError):
        return None
    values = (x, y, th, u0, u1, t)
    if not all(map(_isfinite, values)):
        return None
    return values


def _set_positive(obj: object, *names: str) -> None:
    """Validate positive scalar fields of a frozen dataclass in ``__post_init__``."""
    for name in names:
        object.__setattr__(obj, name, check_scalar(getattr(obj, name), name, positive=True))


def _matrix(rows: list[list[Any]]) -> FloatArray:
    """Stack entries (scalars or broadcastable arrays) into an array (..., r, c)."""
    shape = np.broadcast_shapes(*(np.shape(e) for row in rows for e in row))
    return np.stack([np.stack([np.broadcast_to(e, shape) for e in row], axis=-1)
                     for row in rows], axis=-2).astype(np.float64, copy=False)


class _ArcVehicle:
    """Shared step and Jacobians of the models; subclasses map control -> (v, omega).

    ``_vw(u0, u1, scalar)`` gives the body velocity and ``_vw_jacobian(u0, u1, scalar)`` its
    derivative ``((dv/du0, dv/du1), (dw/du0, dw/du1))`` with plain arithmetic, on Python
    floats (``scalar``) or on arrays.
    """

    def _vw(self, u0: Any, u1: Any, scalar: bool) -> tuple[Any, Any]:  # pragma: no cover
        raise NotImplementedError

    def _vw_jacobian(self, u0: Any, u1: Any, scalar: bool) -> tuple[Any, Any, Any, Any]:
        raise NotImplementedError  # pragma: no cover

    def body_velocity(self, control: ArrayLike) -> FloatArray:
        """Body velocity ``(v, omega)`` (m/s, rad/s), shape (..., 2), from the control (..., 2).

        Examples
        --------
        >>> from robotik.vehicles import Unicycle
        >>> Unicycle().body_velocity([[1.0, 0.5], [2.0, 0.0]])  # a batch of two controls
        array([[1. , 0.5],
               [2. , 0. ]])
        """
        u = check_array(control, "control", (2,))
        v, w = self._vw(u[..., 0], u[..., 1], False)
        return np.stack(np.broadcast_arrays(v, w), axis=-1).astype(np.float64, copy=False)

    def step(self, state: ArrayLike, control: ArrayLike, dt: ArrayLike) -> FloatArray:
        """Integrate the state over ``dt`` with the control held constant.

        Parameters
        ----------
        state : array_like, shape (..., 3)
            ``(x, y, theta)`` in m, m, rad.
        control : array_like, shape (..., 2)
            The model's control (see the class docstring).
        dt : float or array_like, shape (...)
            Time step in s (negative integrates backwards).

        Returns
        -------
        new_state : ndarray, shape (..., 3)
            The state after ``dt``; ``theta`` is not wrapped (use :func:`wrap_angle`).

        Raises
        ------
        ValueError
            On wrong shapes, non-broadcastable batches or non-finite values.

        Notes
        -----
        Exact integration along the arc with :math:`d = \\omega\\,\\Delta t`:

        .. math::

            x' = x + v\\Delta t\\cos(\\theta + d/2)\\,\\frac{\\sin(d/2)}{d/2},\\quad
            y' = y + v\\Delta t\\sin(\\theta + d/2)\\,\\frac{\\sin(d/2)}{d/2},\\quad
            \\theta' = \\theta + d

        equal to :math:`x + \\tfrac{v}{\\omega}(\\sin(\\theta + d) - \\sin\\theta)` etc., but
        without the 0/0 on a straight line. One configuration (1-D state and control, scalar
        dt) runs on Python floats, a batch on arrays, with the same kernel.

        Examples
        --------
        >>> from robotik.vehicles import Unicycle
        >>> Unicycle().step([0.0, 0.0, 0.0], [1.0, np.pi], 1.0).round(4)  # half a circle
        array([0.    , 0.6366, 3.1416])
        >>> Unicycle().step(np.zeros((4, 3)), [1.0, 0.0], 0.5).shape  # a batch of poses
        (4, 3)
        """
        single = _as_single(state, control, dt)
        if single is not None:
            x, y, th, u0, u1, t = single
            v, w = self._vw(u0, u1, True)
            return np.array(arc_step(x, y, th, v, w, t, SCALAR))
        X, U, T = _check_inputs(state, control, dt)
        v, w = self._vw(U[..., 0], U[..., 1], False)
        out = arc_step(X[..., 0], X[..., 1], X[..., 2], v, w, T, ARRAY)
        return np.stack(np.broadcast_arrays(*out), axis=-1)

    def jacobian_state(self, state: ArrayLike, control: ArrayLike, dt: ArrayLike) -> FloatArray:
        """Jacobian of :meth:`step` with respect to the state.

        Parameters
        ----------
        state, control, dt
            As for :meth:`step`.

        Returns
        -------
        F : ndarray, shape (..., 3, 3)
            ``d step / d state`` (the EKF's :math:`\\underline{A}`).

        Examples
        --------
        >>> from robotik.vehicles import Unicycle
        >>> F = Unicycle().jacobian_state([0.0, 0.0, 0.0], [1.0, 0.0], 2.0)  # 2 m ahead
        >>> F + 0.0  # turning the start heading by d theta moves the end point 2 d theta in y
        array([[1., 0., 0.],
               [0., 1., 2.],
               [0., 0., 1.]])
        """
        single = _as_single(state, control, dt)
        if single is not None:
            _, _, th, u0, u1, t = single
            v, w = self._vw(u0, u1, True)
            a, b = arc_partials(th, v, w, t, SCALAR, control=False)
            return np.array([[1.0, 0.0, a], [0.0, 1.0, b], [0.0, 0.0, 1.0]])
        X, U, T = _check_inputs(state, control, dt)
        v, w = self._vw(U[..., 0], U[..., 1], False)
        a, b = arc_partials(X[..., 2], v, w, T, ARRAY, control=False)
        return _matrix([[1.0, 0.0, a], [0.0, 1.0, b], [0.0, 0.0, 1.0]])

    def jacobian_control(
        self, state: ArrayLike, control: ArrayLike, dt: ArrayLike
    ) -> FloatArray:
        """Jacobian of :meth:`step` with respect to the control.

        Parameters
        ----------
        state, control, dt
            As for :meth:`step`.

        Returns
        -------
        G : ndarray, shape (..., 3, 2)
            ``d step / d control``; with the control noise covariance :math:`M` the process
            noise is :math:`Q = G M G^T` (the sheet's :math:`Q = B E\\{w w^T\\} B^T`).

        Examples
        --------
        >>> from robotik.vehicles import Unicycle
        >>> Unicycle().jacobian_control([0.0, 0.0, 0.0], [1.0, 0.0], 2.0)
        array([[2., 0.],
               [0., 2.],
               [0., 2.]])
        """
        single = _as_single(state, control, dt)
        th: Any
        u0: Any
        u1: Any
        t: Any
        if single is not None:
            _, _, th, u0, u1, t = single
            scalar = True
        else:
            X, U, T = _check_inputs(state, control, dt)
            th, u0, u1, t = X[..., 2], U[..., 0], U[..., 1], T
            scalar = False
        ops = SCALAR if scalar else ARRAY
        v, w = self._vw(u0, u1, scalar)
        _, _, xv, yv, xw, yw, thw = arc_partials(th, v, w, t, ops)
        j00, j01, j10, j11 = self._vw_jacobian(u0, u1, scalar)
        rows = [[xv * j00 + xw * j10, xv * j01 + xw * j11],
                [yv * j00 + yw * j10, yv * j01 + yw * j11],
                [thw * j10, thw * j11]]
        return np.array(rows, dtype=np.float64) if scalar else _matrix(rows)


@dataclass(frozen=True)
class Unicycle(_ArcVehicle):
    """Unicycle: control = body velocity ``(v, omega)`` (m/s, rad/s).

    Examples
    --------
    >>> from robotik.vehicles import Unicycle
    >>> Unicycle().step([0.0, 0.0, 0.0], [1.0, np.pi / 2], 1.0).round(4)  # quarter circle
    array([0.6366, 0.6366, 1.5708])
    >>> Unicycle().step([0.0, 0.0, 0.0], [2.0, 0.0], 0.5)  # straight line, no 0/0
    array([1., 0., 0.])
    """

    def _vw(self, u0: Any, u1: Any, scalar: bool) -> tuple[Any, Any]:
        return u0, u1

    def _vw_jacobian(self, u0: Any, u1: Any, scalar: bool) -> tuple[Any, Any, Any, Any]:
        return 1.0, 0.0, 0.0, 1.0


@dataclass(frozen=True)
class DifferentialDrive(_ArcVehicle):
    """Differential drive: control = wheel speeds ``(omega_r, omega_l)`` in rad/s.

    Parameters
    ----------
    wheel_radius : float
        Wheel radius r in m (> 0).
    track_width : float
        Distance b between the two wheel contact points in m (> 0).

    Notes
    -----
    .. math::

        v = \\frac{r(\\omega_r + \\omega_l)}{2}, \\qquad
        \\omega = \\frac{r(\\omega_r - \\omega_l)}{b}

    Examples
    --------
    >>> from robotik.vehicles import DifferentialDrive
    >>> robot = DifferentialDrive(wheel_radius=0.05, track_width=0.3)
    >>> robot.body_velocity([12.0, 8.0]).round(4)
    array([0.5   , 0.6667])
    >>> robot.wheel_speeds([0.5, 0.0])
    array([10., 10.])
    """

    wheel_radius: float
    track_width: float

    def __post_init__(self) -> None:
        _set_positive(self, "wheel_radius", "track_width")

    def _vw(self, u0: Any, u1: Any, scalar: bool) -> tuple[Any, Any]:
        r = self.wheel_radius
        return 0.5 * r * (u0 + u1), r * (u0 - u1) / self.track_width

    def _vw_jacobian(self, u0: Any, u1: Any, scalar: bool) -> tuple[Any, Any, Any, Any]:
        r, b = self.wheel_radius, self.track_width
        return 0.5 * r, 0.5 * r, r / b, -r / b

    def wheel_speeds(self, body_velocity: ArrayLike) -> FloatArray:
        """Wheel speeds ``(omega_r, omega_l)``, shape (..., 2), for a body velocity (v, omega).

        Examples
        --------
        >>> from robotik.vehicles import DifferentialDrive
        >>> DifferentialDrive(wheel_radius=0.05, track_width=0.3).wheel_speeds([0.0, 1.0])
        array([ 3., -3.])
        """
        vw = check_array(body_velocity, "body_velocity", (2,))
        half = 0.5 * self.track_width * vw[..., 1]
        return np.stack([(vw[..., 0] + half), (vw[..., 0] - half)], axis=-1) / self.wheel_radius


@dataclass(frozen=True)
class Bicycle(_ArcVehicle):
    """Kinematic bicycle (car-like): control = ``(v, delta)``, speed and steering angle.

    The reference point is the rear-axle centre; ``omega = v tan(delta) / L``.

    Parameters
    ----------
    wheelbase : float
        Distance L between rear and front axle in m (> 0).
    max_steer : float
        Steering limit in rad, in (0, pi/2). The steering actuator saturates there: steering
        angles beyond +-max_steer act as +-max_steer (and their derivative is zero).

    Examples
    --------
    >>> from robotik.vehicles import Bicycle
    >>> car = Bicycle(wheelbase=2.5, max_steer=np.deg2rad(30))
    >>> round(car.min_turning_radius, 4)
    4.3301
    >>> car.body_velocity([1.0, np.deg2rad(45)]).round(4)  # saturated at 30 deg
    array([1.    , 0.2309])
    """

    wheelbase: float
    max_steer: float

    def __post_init__(self) -> None:
        _set_positive(self, "wheelbase", "max_steer")
        if not self.max_steer < np.pi / 2:
            raise ValueError(f"Expected max_steer < pi/2, got {self.max_steer}")

    @property
    def min_turning_radius(self) -> float:
        """Smallest turning radius ``L / tan(max_steer)`` in m (of the rear-axle centre)."""
        return float(self.wheelbase / np.tan(self.max_steer))

    def _steer(self, delta: Any, scalar: bool) -> Any:
        m = self.max_steer
        return min(max(delta, -m), m) if scalar else np.clip(delta, -m, m)

    def _vw(self, u0: Any, u1: Any, scalar: bool) -> tuple[Any, Any]:
        tan = math.tan if scalar else np.tan
        return u0, u0 * tan(self._steer(u1, scalar)) / self.wheelbase

    def _vw_jacobian(self, u0: Any, u1: Any, scalar: bool) -> tuple[Any, Any, Any, Any]:
        d = self._steer(u1, scalar)
        L = self.wheelbase
        tan: Any
        cos: Any
        if scalar:
            tan, cos = math.tan, math.cos
            inside = 1.0 if abs(u1) <= self.max_steer else 0.0
        else:
            tan, cos = np.tan, np.cos
            inside = (np.abs(u1) <= self.max_steer).astype(np.float64)
        return 1.0, 0.0, tan(d) / L, inside * u0 / (L * cos(d) ** 2)
