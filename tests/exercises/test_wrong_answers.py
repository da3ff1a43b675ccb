"""Every grader fails the typical wrong answers, with a message naming the likely mistake.

Each case replaces one function of the reference solution by a typical wrong version and
runs the chapter's grading test on the printed task's data and on a variant.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from types import ModuleType
from typing import Any

import numpy as np
import pytest

import robotik.rotations as rot
from robotik.exercises import get_chapter

# ----------------------------------------------------------------- wrong answers


def rows_instead_of_columns(x1: Any, y1: Any, z1: Any) -> np.ndarray:
    return np.vstack([x1, y1, z1])


def zyz_in_degrees(R: Any) -> np.ndarray:
    return np.rad2deg(rot.euler_from_matrix(R, "ZYZ", extrinsic=False))


def zyx_instead_of_zyz(R: Any) -> np.ndarray:
    return rot.euler_from_matrix(R, "ZYX", extrinsic=False)


def extrinsic_instead_of_intrinsic(R: Any) -> np.ndarray:
    return rot.euler_from_matrix(R, "ZYZ", extrinsic=True)


def sheet_formula_at_gimbal_lock(R: Any) -> np.ndarray:
    beta = np.arccos(R[2, 2])
    return np.array([np.arctan2(R[1, 2] / np.sin(beta), R[0, 2] / np.sin(beta)), beta,
                     np.arctan2(R[2, 1] / np.sin(beta), -R[2, 0] / np.sin(beta))])


def rodrigues_minus_theta(w: Any, theta: float, r: Any) -> np.ndarray:
    return rot.matrix_from_axis_angle(np.asarray(w) / np.linalg.norm(w), -theta) @ r


def quaternion_sheet_formula(R: Any) -> np.ndarray:
    e0 = 0.5 * np.sqrt(max(1.0 + np.trace(R), 0.0))
    return np.array([e0, (R[2, 1] - R[1, 2]) / (4 * e0), (R[0, 2] - R[2, 0]) / (4 * e0),
                     (R[1, 0] - R[0, 1]) / (4 * e0)])


def quaternion_scalar_last(R: Any) -> np.ndarray:
    return np.roll(rot.quaternion_from_matrix(R), -1)


def transform_row_vector(R: Any, p: Any) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = R
    T[3, :3] = p
    return T


def invert_minus_p(T: Any) -> np.ndarray:
    out = np.eye(4)
    out[:3, :3] = T[:3, :3].T
    out[:3, 3] = -T[:3, 3]
    return out


def point_as_column(T01: Any, T12: Any, r2: Any) -> np.ndarray:
    return ((T01 @ T12)[:3, :3] @ r2 + (T01 @ T12)[:3, 3]).reshape(3, 1)


def point_homogeneous(T01: Any, T12: Any, r2: Any) -> np.ndarray:
    return np.asarray(T01 @ T12 @ np.append(r2, 1.0))


def point_wrong_order(T01: Any, T12: Any, r2: Any) -> np.ndarray:
    return np.asarray((T12 @ T01 @ np.append(r2, 1.0))[:3])


def dh_standard(alpha: float, a: float, theta: float, d: float) -> np.ndarray:
    import robotik.transforms as tf
    return tf.rot_z(theta) @ tf.trans_z(d) @ tf.trans_x(a) @ tf.rot_x(alpha)


def fk_without_offsets(rows: Any, q: Any) -> np.ndarray:
    from robotik.exercises.dh.solution.dh import dh_transform
    T = np.eye(4)
    for (alpha, a, _, d), qi in zip(np.asarray(rows), q, strict=True):
        T = T @ dh_transform(alpha, a, qi, d)
    return T


def tool_on_the_left(rows: Any, q: Any, T_base: Any, T_tool: Any) -> np.ndarray:
    from robotik.exercises.dh.solution.dh import forward_kinematics
    return np.asarray(T_base @ T_tool @ forward_kinematics(rows, q))


def ik_one_configuration(x: float, y: float, l1: float, l2: float) -> np.ndarray:
    from robotik.exercises.ik.solution.ik import planar_ik
    return planar_ik(x, y, l1, l2)[:1]


def ik_clipped(x: float, y: float, l1: float, l2: float) -> np.ndarray:
    c2 = np.clip((x * x + y * y - l1 * l1 - l2 * l2) / (2 * l1 * l2), -1, 1)
    q2 = np.arccos(c2)
    return np.array([[np.arctan2(y, x) - np.arctan2(l2 * np.sin(q2), l1 + l2 * c2), q2]])


def ik_first_solution(robot: Any, T: Any, q_current: Any) -> np.ndarray:
    sols = robot.inverse_kinematics(T)
    own = robot.inverse_kinematics(robot.forward_kinematics(q_current))
    slot = int(np.nanargmin(np.abs((own.q - q_current + np.pi) % (2 * np.pi) - np.pi)
                            .max(axis=1)))
    return np.asarray(sols.q[(slot + 2) % 8])       # another configuration


def jacobian_no_chain_rule(q: Any, l1: float, l2: float) -> np.ndarray:
    q1, q2 = q
    return np.array([[-l1 * np.sin(q1), -l2 * np.sin(q1 + q2)],
                     [l1 * np.cos(q1), l2 * np.cos(q1 + q2)]])


def velocity_angular_first(robot: Any, q: Any, qd: Any) -> np.ndarray:
    v = robot.jacobian(q) @ qd
    return np.concatenate([v[3:], v[:3]])


def wrist_exactly_zero(q: Any) -> bool:
    return bool(q[4] == 0.0)           # misses q5 = 180 deg and round-off near 0


def force_wrong_friction_sign(m: float, fv: float, fc: float, g: float, a: Any,
                              v: Any) -> np.ndarray:
    return np.asarray(m * np.asarray(a) - fv * np.asarray(v) - fc * np.sign(v) + g)


def acceleration_sign_zero(m: float, fv: float, fc: float, g: float, F: float,
                           v: float) -> float:
    return float((F - fv * v - fc * np.sign(v) - g) / m)


def gravity_point_masses(q: Any, l1: float, l2: float, m1: float, m2: float) -> np.ndarray:
    c1, c12 = np.cos(q[0]), np.cos(q[0] + q[1])
    return 9.81 * np.array([(m1 + m2) * l1 * c1 + m2 * l2 * c12, m2 * l2 * c12])


def elbows_up(robot: Any, theta: Any) -> np.ndarray:
    return np.asarray(robot.elbows(-np.asarray(theta)))


def delta_elbow_in(robot: Any, p: Any) -> np.ndarray:
    from robotik.exercises.parallel.solution import parallel as sol
    a, c, k, rho = sol._arm_terms(robot, p)
    psi, spread = np.arctan2(-c, a), np.arccos(np.clip(k / rho, -1, 1))
    roots = np.stack([psi + spread, psi - spread])
    return np.asarray(roots[np.argmin(np.cos(roots), axis=0), np.arange(3)])


def delta_always_reachable(robot: Any, p: Any) -> bool:
    return True


def predict_without_Q(x: Any, P: Any, A: Any, B: Any, u: Any, Q: Any) -> tuple[Any, Any]:
    A = np.asarray(A)
    return A @ x + np.asarray(B) @ u, A @ P @ A.T


def predict_column_vector(x: Any, P: Any, A: Any, B: Any, u: Any, Q: Any) -> tuple[Any, Any]:
    A = np.asarray(A)
    return (A @ x + np.asarray(B) @ u).reshape(-1, 1), A @ P @ A.T + Q


def correct_without_R(x: Any, P: Any, z: Any, H: Any, R: Any) -> tuple[Any, Any]:
    K = P @ H.T @ np.linalg.inv(H @ P @ H.T)
    return x + K @ (z - H @ x), (np.eye(len(x)) - K @ H) @ P


def tune_R_as_sigma(dt: float, sa: float, sp: float) -> tuple[Any, Any]:
    G = np.array([dt * dt / 2, dt])
    return sa**2 * np.outer(G, G), np.array([[sp]])


def tune_Q_too_small(dt: float, sa: float, sp: float) -> tuple[Any, Any]:
    G = np.array([dt * dt / 2, dt])
    return 1e-4 * sa**2 * np.outer(G, G), np.array([[sp**2]])


def distance_corner_cutting(occupied: Any, goal: Any) -> np.ndarray:
    from robotik.mobile import OccupancyGrid, distance_transform
    return distance_transform(OccupancyGrid(occupied), goal, corner_cutting=True)


def dijkstra_hops(graph: Any, source: Any) -> dict[Any, float]:
    from robotik.mobile import dijkstra
    return {k: float(v) for k, v in dijkstra({u: {w: 1.0 for w in nb} for u, nb in
                                              graph.items()}, source)[0].items()}


def plan_straight_line(occupied: Any, start: Any, goal: Any) -> np.ndarray:
    return np.array([start, goal], dtype=float)


def plan_through_walls(occupied: Any, start: Any, goal: Any) -> np.ndarray:
    from robotik.exercises.mobile.solution.mobile import plan
    path = plan(np.zeros_like(np.asarray(occupied)), start, goal)
    assert path is not None
    return path


# (chapter, function replaced, wrong version, grading test, expected message)
CASES: list[tuple[str, str, Callable[..., Any], str, str]] = [
    ("rotations", "rotation_from_axes", rows_instead_of_columns, "test_ex1_rotation_from_axes",
     "likely mistake: R is the transpose"),
    ("rotations", "zyz_from_matrix", zyz_in_degrees, "test_ex2_zyz_from_matrix",
     "likely mistake: the angles are in degrees"),
    ("rotations", "zyz_from_matrix", zyx_instead_of_zyz, "test_ex2_zyz_from_matrix",
     "likely mistake: these are the intrinsic ZYX angles of the rotation, not ZYZ"),
    ("rotations", "zyz_from_matrix", extrinsic_instead_of_intrinsic, "test_ex2_zyz_from_matrix",
     "likely mistake: extrinsic angles given for the intrinsic sequence ZYZ"),
    ("rotations", "zyz_from_matrix", sheet_formula_at_gimbal_lock,
     "test_ex2_zyz_at_gimbal_lock", "gimbal lock .* sin.beta. = 0"),
    ("rotations", "rotate_about_axis", rodrigues_minus_theta, "test_ex3_rotate_about_axis",
     "likely mistake: rotated by -theta"),
    ("rotations", "quaternion_from_matrix", quaternion_sheet_formula,
     "test_ex4_quaternion_from_matrix", "E0 = cos.theta/2. .* normalising does not help"),
    ("rotations", "quaternion_from_matrix", quaternion_scalar_last,
     "test_ex4_quaternion_from_matrix", r"scalar-last order \(x, y, z, w\)"),
    ("transforms", "transform_from", transform_row_vector, "test_ex1_transform_from",
     "translation was written into the last row; it belongs in the last column"),
    ("transforms", "invert_transform", invert_minus_p, "test_ex2_invert_transform",
     "translation -p instead of -R\\^T p"),
    ("transforms", "point_in_frame_0", point_as_column, "test_ex3_point_in_frame_0",
     r"a column vector of shape \(3, 1\)"),
    ("transforms", "point_in_frame_0", point_homogeneous, "test_ex3_point_in_frame_0",
     "homogeneous vector with the trailing 1"),
    ("transforms", "point_in_frame_0", point_wrong_order, "test_ex3_point_in_frame_0",
     "the product in the wrong order"),
    ("dh", "dh_transform", dh_standard, "test_ex1_dh_transform",
     "the standard .* order Rz Tz Tx Rx"),
    ("dh", "forward_kinematics", fk_without_offsets, "test_ex2_forward_kinematics",
     "without the offset"),
    ("dh", "tool_pose", tool_on_the_left, "test_ex3_tool_pose",
     "tool transform multiplied on the left"),
    ("ik", "planar_ik", ik_one_configuration, "test_ex1_both_elbow_configurations",
     "missing: solution .*the other elbow configuration"),
    ("ik", "planar_ik", ik_clipped, "test_ex2_unreachable_goal",
     "out of reach .* empty array of shape \\(0, 2\\)"),
    ("ik", "same_configuration", ik_first_solution, "test_ex3_same_configuration",
     "likely mistake: this is the solution '.*', but the robot stands in"),
    ("jacobians", "planar_jacobian", jacobian_no_chain_rule, "test_ex1_planar_jacobian",
     "misses the chain rule"),
    ("jacobians", "tool_velocity", velocity_angular_first, "test_ex2_tool_velocity",
     r"\[w; v\]: robotik and the sheet put the linear velocity first"),
    ("jacobians", "wrist_singular", wrist_exactly_zero, "test_ex3_wrist_singular",
     "the wrist is (not )?singular"),
    ("dynamics", "drive_force", force_wrong_friction_sign, "test_ex1_drive_force",
     "likely mistake: the sign of the friction"),
    ("dynamics", "drive_acceleration", acceleration_sign_zero,
     "test_ex2_coulomb_friction_at_rest", "the drive sticks .* sign.0. = 0"),
    ("dynamics", "gravity_torques_2r", gravity_point_masses, "test_ex3_gravity_torques_2r",
     "point masses at the link ends"),
    ("parallel", "delta_elbows", elbows_up, "test_ex1_delta_elbows",
     "positive angles turn the arm down"),
    ("parallel", "delta_ik", delta_elbow_in, "test_ex2_delta_ik", "the elbow-in root"),
    ("parallel", "delta_reachable", delta_always_reachable, "test_ex3_unreachable_goal",
     "is out of reach, but delta_reachable returned True"),
    ("kalman", "predict", predict_without_Q, "test_ex1_predict",
     "likely mistake: Q is missing"),
    ("kalman", "predict", predict_column_vector, "test_ex1_predict",
     r"column vector of shape \(2, 1\)"),
    ("kalman", "correct", correct_without_R, "test_ex2_correct", "R is missing in K"),
    ("kalman", "tune_constant_velocity", tune_R_as_sigma, "test_ex3_tuning",
     "standard deviation of the sensor; R is its variance"),
    ("kalman", "tune_constant_velocity", tune_Q_too_small, "test_ex3_tuning",
     r"overconfident.*P is too small \(increase Q or R\)"),
    ("mobile", "distance_transform", distance_corner_cutting, "test_ex1_distance_transform",
     "cut the corners"),
    ("mobile", "dijkstra", dijkstra_hops, "test_ex2_dijkstra", "a shorter way goes"),
    ("mobile", "plan", plan_straight_line, "test_ex3_plan", "crosses an obstacle"),
    ("mobile", "plan", plan_through_walls, "test_ex3_unreachable_goal",
     "enclosed by obstacles.*return None"),
]


def student_with(chapter: str, name: str, wrong: Callable[..., Any]) -> ModuleType:
    """The reference solution with one function replaced by a wrong one."""
    solution = importlib.import_module(f"robotik.exercises.{chapter}.solution.{chapter}")
    student = ModuleType(f"student_{chapter}")
    student.__dict__.update({k: v for k, v in vars(solution).items() if not k.startswith("__")})
    setattr(student, name, wrong)
    return student


@pytest.mark.parametrize("seed", [None, 3])
@pytest.mark.parametrize(("chapter", "name", "wrong", "test", "message"), CASES,
                         ids=[f"{c[0]}-{c[2].__name__}" for c in CASES])
def test_wrong_answer_fails_naming_the_mistake(chapter: str, name: str,
                                               wrong: Callable[..., Any], test: str,
                                               message: str, seed: int | None) -> None:
    grader = importlib.import_module(get_chapter(chapter).grader)
    variant = get_chapter(chapter).make_variant(seed)
    with np.errstate(all="ignore"), pytest.raises(AssertionError, match=message):
        getattr(grader, test)(student_with(chapter, name, wrong), variant)


def test_every_chapter_is_tested_with_wrong_answers() -> None:
    assert {c[0] for c in CASES} == set(importlib.import_module("robotik.exercises").CHAPTERS)
