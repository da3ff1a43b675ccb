"""Every batched public function on an empty batch and on a batch of one (issue 14).

One table, :data:`CASES`, holds a call for every public function and method whose inputs take
a leading batch ``(..., item)``: its single-item inputs, and the call with those inputs
(``call(*items)``). The test gives each call

- the single items: the reference result;
- a batch of 1 (each item with a leading axis of 1): every array of the result has that
  leading axis and equals the single result;
- a batch of 0: every array of the result has the shape ``(0, *single_shape)``.

``test_the_table_walks_the_whole_public_api`` finds the batched functions by their
documented ``(..., `` shapes in every public namespace and fails for one that is neither in
the table nor in :data:`NOT_BATCHED` (with the reason).
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

from robotik import dynamics, estimation, kinematics, rotations, transforms, vehicles
from robotik.drives import LinearDrive
from robotik.mobile import OccupancyGrid, arc_poses
from robotik.models import irb1100
from robotik.parallel import DeltaRobot, StewartPlatform
from robotik.vehicles import DifferentialDrive

ROBOT = irb1100()
Q = np.array([0.1, -0.4, 0.3, 0.5, 0.6, -0.2])
QD = np.array([0.3, -0.2, 0.1, 0.4, -0.5, 0.2])
QDD = np.array([-0.1, 0.2, 0.3, -0.4, 0.1, 0.5])
POSE = ROBOT.forward_kinematics(Q)
JAC = ROBOT.jacobian(Q)
R = rotations.matrix_from_euler([0.3, -0.5, 0.7], "ZYX", extrinsic=False)
QUAT = rotations.quaternion_from_matrix(R)
QUAT2 = rotations.quaternion_from_euler([0.1, 0.2, -0.3], "XYZ", extrinsic=True)
ANGLES = np.array([0.3, -0.5, 0.7])
AXIS = np.array([0.0, 0.6, 0.8])
P_AB = np.array([0.1, -0.2, 0.3])
OPW = ROBOT.opw_parameters
DELTA = DeltaRobot(0.2, 0.05, 0.3, 0.8)
P_DELTA = np.array([0.05, -0.02, -0.7])
THETA_DELTA = DELTA.inverse_kinematics(P_DELTA)
STEWART = StewartPlatform.hexagonal(0.5, 0.3, np.deg2rad(20), np.deg2rad(20))
T_STEWART = transforms.transform_from(rotations.rot_x(0.05), [0.01, -0.02, 0.6])
L_STEWART = STEWART.inverse_kinematics(T_STEWART)
GRID = OccupancyGrid.from_ascii("....\n.#..\n....")
DRIVE = LinearDrive(2.0, 0.5, 0.2, weight=3.0)
KF = estimation.KalmanFilter(np.eye(2), [[1.0, 0.0]], 0.01 * np.eye(2), [[0.1]], [0.0, 1.0],
                             np.eye(2))
X2, P2 = np.array([0.5, -1.0]), np.array([[2.0, 0.3], [0.3, 1.0]])
LANDMARK = np.array([2.0, 1.0])
POSE2D = np.array([0.5, -0.2, 0.3])
CD = dynamics.cartesian_dynamics(ROBOT, Q, QD)

#: name -> (call, single items); the call gets the items (or their batches) positionally
CASES: dict[str, tuple[Callable[..., Any], list[Any]]] = {
    # rotations
    "rotations.rot_x": (rotations.rot_x, [0.4]),
    "rotations.rot_y": (rotations.rot_y, [0.4]),
    "rotations.rot_z": (rotations.rot_z, [0.4]),
    "rotations.skew": (rotations.skew, [P_AB]),
    "rotations.compose": (rotations.compose, [R, R.T]),
    "rotations.check_rotation_matrix": (rotations.check_rotation_matrix, [R]),
    "rotations.is_rotation_matrix": (rotations.is_rotation_matrix, [R]),
    "rotations.project_to_rotation": (rotations.project_to_rotation, [R]),
    "rotations.matrix_from_axes": (rotations.matrix_from_axes, [R[:, 0], R[:, 1], R[:, 2]]),
    "rotations.matrix_from_euler": (
        lambda a: rotations.matrix_from_euler(a, "ZYZ", extrinsic=False), [ANGLES]),
    "rotations.euler_from_matrix": (
        lambda m: rotations.euler_from_matrix(m, "XYZ", extrinsic=True), [R]),
    "rotations.quaternion_from_euler": (
        lambda a: rotations.quaternion_from_euler(a, "ZYX", extrinsic=False), [ANGLES]),
    "rotations.euler_from_quaternion": (
        lambda q: rotations.euler_from_quaternion(q, "ZXZ", extrinsic=False), [QUAT]),
    "rotations.euler_rate_matrix": (
        lambda a: rotations.euler_rate_matrix(a, "ZYX", extrinsic=False), [ANGLES]),
    "rotations.matrix_from_axis_angle": (rotations.matrix_from_axis_angle, [AXIS, 0.7]),
    "rotations.axis_angle_from_matrix": (rotations.axis_angle_from_matrix, [R]),
    "rotations.quaternion_from_axis_angle": (rotations.quaternion_from_axis_angle,
                                             [AXIS, 0.7]),
    "rotations.axis_angle_from_quaternion": (rotations.axis_angle_from_quaternion, [QUAT]),
    "rotations.matrix_from_rotation_vector": (rotations.matrix_from_rotation_vector,
                                              [0.7 * AXIS]),
    "rotations.matrix_from_quaternion": (rotations.matrix_from_quaternion, [QUAT]),
    "rotations.quaternion_from_matrix": (rotations.quaternion_from_matrix, [R]),
    "rotations.normalize_quaternion": (rotations.normalize_quaternion, [2.0 * QUAT]),
    "rotations.canonical_quaternion": (rotations.canonical_quaternion, [-QUAT]),
    "rotations.quaternion_conjugate": (rotations.quaternion_conjugate, [QUAT]),
    "rotations.quaternion_inverse": (rotations.quaternion_inverse, [QUAT]),
    "rotations.quaternion_multiply": (rotations.quaternion_multiply, [QUAT, QUAT2]),
    "rotations.quaternion_rotate": (rotations.quaternion_rotate, [QUAT, P_AB]),
    "rotations.quaternion_slerp": (rotations.quaternion_slerp, [QUAT, QUAT2, 0.3]),
    "rotations.quaternion_wxyz_from_xyzw": (rotations.quaternion_wxyz_from_xyzw, [QUAT]),
    "rotations.quaternion_xyzw_from_wxyz": (rotations.quaternion_xyzw_from_wxyz, [QUAT]),
    # transforms
    "transforms.rot_x": (transforms.rot_x, [0.4]),
    "transforms.rot_y": (transforms.rot_y, [0.4]),
    "transforms.rot_z": (transforms.rot_z, [0.4]),
    "transforms.trans_x": (transforms.trans_x, [0.4]),
    "transforms.trans_y": (transforms.trans_y, [0.4]),
    "transforms.trans_z": (transforms.trans_z, [0.4]),
    "transforms.transform_from": (transforms.transform_from, [R, P_AB]),
    "transforms.rotation_of": (transforms.rotation_of, [POSE]),
    "transforms.translation_of": (transforms.translation_of, [POSE]),
    "transforms.check_transform": (transforms.check_transform, [POSE]),
    "transforms.check_pose": (transforms.check_pose, [POSE]),
    "transforms.invert_transform": (transforms.invert_transform, [POSE]),
    "transforms.compose": (transforms.compose, [POSE, POSE]),
    "transforms.apply_transform": (transforms.apply_transform, [POSE, P_AB]),
    "transforms.twist_from_transform": (transforms.twist_from_transform, [POSE]),
    "transforms.transform_from_twist": (
        transforms.transform_from_twist, [np.array([0.1, -0.2, 0.3, 0.4, -0.5, 0.6])]),
    "transforms.adjoint": (transforms.adjoint, [POSE]),
    # kinematics
    "kinematics.forward_kinematics": (lambda q: kinematics.forward_kinematics(ROBOT, q), [Q]),
    "kinematics.link_frames": (lambda q: kinematics.link_frames(ROBOT, q), [Q]),
    "kinematics.chain_frames": (lambda q: kinematics.chain_frames(ROBOT.chain, q), [Q]),
    "kinematics.joint_motion": (lambda q: kinematics.joint_motion(ROBOT.chain, q), [Q]),
    "kinematics.jacobian": (lambda q: kinematics.jacobian(ROBOT, q, frame="tool"), [Q]),
    "kinematics.jacobian_derivative": (
        lambda q, qd: kinematics.jacobian_derivative(ROBOT, q, qd), [Q, QD]),
    "kinematics.analytic_jacobian": (
        lambda q: kinematics.analytic_jacobian(ROBOT, q, "ZYX", extrinsic=False), [Q]),
    "kinematics.euler_rate_matrix": (
        lambda a: kinematics.euler_rate_matrix(a, "XYZ", extrinsic=True), [ANGLES]),
    "kinematics.analytic_inverse_kinematics": (
        lambda T: kinematics.analytic_inverse_kinematics(ROBOT, T).q, [POSE]),
    "kinematics.opw_forward": (lambda q: kinematics.opw_forward(OPW, q), [Q]),
    "kinematics.opw_inverse": (lambda T: kinematics.opw_inverse(OPW, T), [POSE]),
    "kinematics.opw_singularity_factors": (
        lambda q: kinematics.opw_singularity_factors(OPW, q), [Q]),
    "kinematics.confdata_from_joints": (lambda q: kinematics.confdata_from_joints(OPW, q),
                                        [Q]),
    "kinematics.OPWGeometry.flange_poses": (lambda q: ROBOT.chain.opw.flange_poses(q), [Q]),
    "kinematics.solve_ik": (
        lambda T, q0: kinematics.solve_ik(ROBOT, T, q0).q, [POSE, Q + 0.05]),
    "kinematics.manipulability": (kinematics.manipulability, [JAC]),
    "kinematics.condition_number": (kinematics.condition_number, [JAC]),
    "kinematics.singular_values": (kinematics.singular_values, [JAC]),
    "kinematics.manipulability_ellipsoid": (
        lambda q: kinematics.manipulability_ellipsoid(ROBOT, q).axes, [Q]),
    "kinematics.joint_velocities": (kinematics.joint_velocities, [JAC, np.arange(6.0)]),
    "kinematics.numeric_jacobian": (
        lambda q: kinematics.numeric_jacobian(lambda x: np.sin(x) * x[..., :1], q), [Q]),
    # dynamics
    "dynamics.mass_matrix": (lambda q: dynamics.mass_matrix(ROBOT, q), [Q]),
    "dynamics.mass_matrix_derivatives": (lambda q: dynamics.mass_matrix_derivatives(ROBOT, q),
                                         [Q]),
    "dynamics.coriolis_matrix": (lambda q, qd: dynamics.coriolis_matrix(ROBOT, q, qd), [Q, QD]),
    "dynamics.velocity_torques": (lambda q, qd: dynamics.velocity_torques(ROBOT, q, qd),
                                  [Q, QD]),
    "dynamics.gravity_torques": (lambda q: dynamics.gravity_torques(ROBOT, q), [Q]),
    "dynamics.friction_torques": (lambda qd: dynamics.friction_torques(ROBOT, qd), [QD]),
    "dynamics.tcp_force_torques": (
        lambda q, f: dynamics.tcp_force_torques(ROBOT, q, f), [Q, np.arange(1.0, 7.0)]),
    "dynamics.inverse_dynamics": (
        lambda q, qd, qdd: dynamics.inverse_dynamics(ROBOT, q, qd, qdd), [Q, QD, QDD]),
    "dynamics.forward_dynamics": (
        lambda q, qd, tau: dynamics.forward_dynamics(ROBOT, q, qd, tau), [Q, QD, QDD]),
    "dynamics.mechanical_energy": (lambda q, qd: dynamics.mechanical_energy(ROBOT, q, qd),
                                   [Q, QD]),
    "dynamics.jacobian_derivative_times_velocity": (
        lambda q, qd: dynamics.jacobian_derivative_times_velocity(ROBOT, q, qd), [Q, QD]),
    "dynamics.cartesian_dynamics": (
        lambda q, qd: dynamics.cartesian_dynamics(ROBOT, q, qd).Lambda, [Q, QD]),
    "dynamics.CartesianDynamics.wrench": (CD.wrench, [np.arange(6.0)]),
    "dynamics.CartesianDynamics.torques": (CD.torques, [np.arange(6.0)]),
    "dynamics.cholesky_solve": (
        lambda b: dynamics.cholesky_solve(ROBOT.mass_matrix(Q), b), [QD]),
    # estimation
    "estimation.kf_predict": (
        lambda x, P: estimation.kf_predict(x, P, [[1.0, 0.1], [0.0, 1.0]], 0.01 * np.eye(2)),
        [X2, P2]),
    "estimation.kf_correct": (
        lambda x, P, z: estimation.kf_correct(x, P, z, [[1.0, 0.0]], [[0.1]]),
        [X2, P2, np.array([0.3])]),
    "estimation.KalmanFilter.predict": (
        lambda x, P: estimation.KalmanFilter(
            np.eye(2), [[1.0, 0.0]], 0.01 * np.eye(2), [[0.1]], x, P).predict(), [X2, P2]),
    "estimation.KalmanFilter.correct": (
        lambda x, P, z: estimation.KalmanFilter(
            np.eye(2), [[1.0, 0.0]], 0.01 * np.eye(2), [[0.1]], x, P).correct(z),
        [X2, P2, np.array([0.3])]),
    "estimation.ExtendedKalmanFilter.correct": (
        lambda x, P, z: estimation.ExtendedKalmanFilter(
            lambda s, u: s, lambda s: s[..., :1] ** 2, 0.01 * np.eye(2), [[0.1]], x,
            P).correct(z), [X2, P2, np.array([0.3])]),
    "estimation.ExtendedKalmanFilter.jacobians": (
        lambda x, P: estimation.ExtendedKalmanFilter(
            lambda s, u: np.sin(s), lambda s: s[..., :1] ** 2, 0.01 * np.eye(2), [[0.1]], x,
            P).jacobians(), [X2, P2]),
    "estimation.UnscentedKalmanFilter.correct": (
        lambda x, P, z: estimation.UnscentedKalmanFilter(
            lambda s, u: s, lambda s: s[..., :1] ** 2, 0.01 * np.eye(2), [[0.1]], x, P,
            alpha=0.5, beta=2.0, kappa=0.0).correct(z), [X2, P2, np.array([0.3])]),
    "estimation.UnscentedKalmanFilter.sigma_points": (
        lambda x, P: estimation.UnscentedKalmanFilter(
            lambda s, u: s, lambda s: s[..., :1], 0.01 * np.eye(2), [[0.1]], x, P,
            alpha=0.5, beta=2.0, kappa=0.0).sigma_points(), [X2, P2]),
    "estimation.merwe_sigma_points": (
        lambda x, P: estimation.merwe_sigma_points(x, P, alpha=0.5, beta=2.0,
                                                   kappa=0.0).points,  # (weights: shared)
        [X2, P2]),
    "estimation.nees": (estimation.nees, [X2, X2 + 0.1, P2]),
    "estimation.nis": (estimation.nis, [np.array([0.3]), np.array([[0.5]])]),
    "estimation.angle_residual": (estimation.angle_residual(1), [POSE2D, -POSE2D]),
    "estimation.bearing_residual": (estimation.bearing_residual, [np.array([1.0, 3.0]),
                                                                  np.array([1.2, -3.0])]),
    "estimation.bearing_mean": (
        lambda pts: estimation.bearing_mean(pts, [0.5, 0.25, 0.25]),
        [np.array([[1.0, 3.0], [1.1, -3.1], [0.9, 3.1]])]),
    "estimation.measurement_noise": (estimation.measurement_noise, [np.array([0.1, 0.2])]),
    "estimation.process_noise_from_inputs": (
        lambda s: estimation.process_noise_from_inputs([[0.5], [1.0]], s), [np.array([0.3])]),
    "estimation.numerical_jacobian": (
        lambda x: estimation.numerical_jacobian(lambda s: np.sin(s), x), [X2]),
    # vehicles and mobile
    "vehicles.range_bearing": (lambda s: vehicles.range_bearing(s, LANDMARK), [POSE2D]),
    "vehicles.range_bearing_jacobian": (
        lambda s: vehicles.range_bearing_jacobian(s, LANDMARK), [POSE2D]),
    "vehicles.DifferentialDrive.wheel_speeds": (DifferentialDrive(0.1, 0.4).wheel_speeds,
                                                [np.array([0.5, 0.2])]),
    "mobile.arc_poses": (arc_poses, [POSE2D, 0.5, 1.2]),
    "mobile.OccupancyGrid.world_from_grid": (GRID.world_from_grid, [np.array([1.0, 2.0])]),
    "mobile.OccupancyGrid.cell_from_world": (GRID.cell_from_world, [np.array([1.2, 0.7])]),
    "mobile.OccupancyGrid.contains_cell": (GRID.contains_cell, [np.array([1, 5])]),
    "mobile.OccupancyGrid.is_free": (GRID.is_free, [np.array([1.0, 1.0])]),
    "mobile.OccupancyGrid.segment_free": (GRID.segment_free,
                                          [np.array([0.0, 0.0]), np.array([2.0, 3.0])]),
    # parallel
    "parallel.DeltaRobot.inverse_kinematics": (DELTA.inverse_kinematics, [P_DELTA]),
    "parallel.DeltaRobot.reachable": (DELTA.reachable, [P_DELTA]),
    "parallel.DeltaRobot.effector_joints": (DELTA.effector_joints, [P_DELTA]),
    "parallel.DeltaRobot.forward_kinematics": (DELTA.forward_kinematics, [THETA_DELTA]),
    "parallel.DeltaRobot.elbows": (DELTA.elbows, [THETA_DELTA]),
    "parallel.DeltaRobot.jacobian": (DELTA.jacobian, [THETA_DELTA]),
    "parallel.DeltaRobot.jacobian_factors": (DELTA.jacobian_factors, [THETA_DELTA]),
    "parallel.DeltaRobot.singularity_measures": (DELTA.singularity_measures, [THETA_DELTA]),
    "parallel.DeltaRobot.is_singular": (DELTA.is_singular, [THETA_DELTA]),
    "parallel.StewartPlatform.inverse_kinematics": (STEWART.inverse_kinematics, [T_STEWART]),
    "parallel.StewartPlatform.attachment_points": (STEWART.attachment_points, [T_STEWART]),
    "parallel.StewartPlatform.leg_vectors": (STEWART.leg_vectors, [T_STEWART]),
    "parallel.StewartPlatform.leg_segments": (STEWART.leg_segments, [T_STEWART]),
    "parallel.StewartPlatform.jacobian": (STEWART.jacobian, [T_STEWART]),
    "parallel.StewartPlatform.condition_number": (STEWART.condition_number, [T_STEWART]),
    "parallel.StewartPlatform.actuator_forces": (STEWART.actuator_forces,
                                                 [T_STEWART, np.arange(6.0)]),
    "parallel.StewartPlatform.forward_kinematics": (
        lambda L: STEWART.forward_kinematics(L).T, [L_STEWART]),
    # drives
    "drives.LinearDrive.inverse_dynamics": (
        DRIVE.inverse_dynamics, [np.array([0.1]), np.array([0.2]), np.array([-0.3])]),
    "drives.LinearDrive.gravity_torques": (DRIVE.gravity_torques, [np.array([0.1])]),
}

#: documented with (..., shapes) but not batched over items, with the reason
NOT_BATCHED = {
    "kinematics.raise_if_singular": "a check that raises; returns None",
    "kinematics.warn_if_degrees": "a check that warns; returns None",
    "estimation.rts_smoother": "a whole run over time, not a batch of items",
}


def arrays_of(result: Any) -> list[np.ndarray]:
    """The arrays (and numbers) a result holds, in order: tuples, dataclasses, named tuples."""
    if isinstance(result, np.ndarray | float | int | np.generic | bool):
        return [np.asarray(result)]
    if dataclasses.is_dataclass(result) and not isinstance(result, type):
        return [a for f in dataclasses.fields(result)
                for a in arrays_of(getattr(result, f.name))]
    if isinstance(result, tuple | list):
        return [a for item in result for a in arrays_of(item)]
    return []  # names, labels, None


def batched(items: list[Any], size: int) -> list[np.ndarray]:
    return [np.repeat(np.asarray(x)[None], size, axis=0) for x in items]


@pytest.mark.parametrize("name", sorted(CASES))
def test_batch_of_one_equals_the_single_call_and_an_empty_batch_is_empty(name: str) -> None:
    call, items = CASES[name]
    single = arrays_of(call(*items))
    assert single, f"{name}: no arrays in the result"
    one = arrays_of(call(*batched(items, 1)))
    empty = arrays_of(call(*batched(items, 0)))
    assert len(one) == len(single) == len(empty), name
    for s, o, e in zip(single, one, empty, strict=True):
        assert o.shape == (1, *s.shape), (name, o.shape, s.shape)
        assert e.shape == (0, *s.shape), (name, e.shape, s.shape)
        assert o.dtype.kind == s.dtype.kind and e.dtype.kind == s.dtype.kind, name
        np.testing.assert_allclose(o[0], s, rtol=1e-12, atol=1e-12, err_msg=name)


PACKAGES = ("rotations", "transforms", "kinematics", "dynamics", "estimation", "vehicles",
            "mobile", "parallel", "trajectories", "drives", "control")


def documented_batched() -> set[str]:
    """Public functions and methods whose docstrings give a shape ``(..., ``."""
    found = set()
    for package in PACKAGES:
        module = importlib.import_module(f"robotik.{package}")
        for name in module.__all__:
            obj = getattr(module, name)
            if inspect.isfunction(obj) and "(...," in (obj.__doc__ or ""):
                found.add(f"{package}.{name}")
            elif inspect.isclass(obj):
                for attr, member in vars(obj).items():
                    if (not attr.startswith("_") and callable(member)
                            and "(...," in (getattr(member, "__doc__", None) or "")):
                        found.add(f"{package}.{name}.{attr}")
    return found


def test_the_table_walks_the_whole_public_api() -> None:
    missing = documented_batched() - set(CASES) - set(NOT_BATCHED)
    assert not missing, f"batched public functions without an empty-batch case: {missing}"
    stale = (set(CASES) | set(NOT_BATCHED)) - documented_batched()
    assert not stale, f"cases for names that are not (or no longer) batched and public: {stale}"
