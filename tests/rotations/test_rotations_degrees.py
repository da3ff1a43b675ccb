"""``degrees=True`` on every rotation constructor and extractor, as in scipy.spatial.transform."""

from __future__ import annotations

import inspect

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import robotik.rotations as rot
import robotik.transforms as tf

SHAPES = [(), (1,), (3, 1, 2)]
ELEMENTARY = [(rot.rot_x, "x"), (rot.rot_y, "y"), (rot.rot_z, "z")]
TRANSFORMS = [(tf.rot_x, rot.rot_x), (tf.rot_y, rot.rot_y), (tf.rot_z, rot.rot_z)]
TAKES_DEGREES = [rot.rot_x, rot.rot_y, rot.rot_z, rot.matrix_from_euler, rot.euler_from_matrix,
                 rot.quaternion_from_euler, rot.euler_from_quaternion,
                 rot.matrix_from_axis_angle, rot.axis_angle_from_matrix,
                 rot.quaternion_from_axis_angle, rot.axis_angle_from_quaternion,
                 tf.rot_x, tf.rot_y, tf.rot_z]


@pytest.mark.parametrize("func", TAKES_DEGREES, ids=lambda f: f"{f.__module__}.{f.__name__}")
def test_degrees_is_keyword_only_and_false_by_default(func) -> None:
    param = inspect.signature(func).parameters["degrees"]
    assert param.kind is inspect.Parameter.KEYWORD_ONLY
    assert param.default is False


@pytest.mark.parametrize("func", TAKES_DEGREES, ids=lambda f: f"{f.__module__}.{f.__name__}")
def test_degrees_must_be_a_bool(func) -> None:
    args = {"rot_x": (1.0,), "rot_y": (1.0,), "rot_z": (1.0,)}.get(func.__name__)
    if args is None:
        first = next(iter(inspect.signature(func).parameters))
        args = {"angles": ([0.1, 0.2, 0.3], "xyz"), "R": (np.eye(3),),
                "q": ([1.0, 0.0, 0.0, 0.0],), "axis": ([0, 0, 1], 1.0)}[first]
        if first in ("R", "q") and "seq" in inspect.signature(func).parameters:
            args = (*args, "xyz")
    kwargs = {"extrinsic": True} if "extrinsic" in inspect.signature(func).parameters else {}
    with pytest.raises(ValueError, match="Expected degrees to be True or False, got 'yes'"):
        func(*args, degrees="yes", **kwargs)


@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize(("func", "axis"), ELEMENTARY)
def test_elementary_rotations_in_degrees_match_scipy(func, axis, shape, rng) -> None:
    deg = rng.uniform(-360.0, 360.0, shape)
    expected = Rotation.from_euler(axis, deg.reshape(-1, 1), degrees=True).as_matrix()
    got = func(deg, degrees=True)
    assert got.shape == (*shape, 3, 3)
    np.testing.assert_allclose(got.reshape(-1, 3, 3), expected, atol=1e-14)
    np.testing.assert_allclose(got, func(np.deg2rad(deg)), atol=1e-15)


@pytest.mark.parametrize(("func", "axis"), ELEMENTARY)
def test_single_float_in_degrees_is_exactly_the_radian_call(func, axis) -> None:
    for deg in (30.0, 90, -135.5):
        np.testing.assert_array_equal(func(deg, degrees=True), func(np.deg2rad(deg)))
    np.testing.assert_array_equal(func(90.0, degrees=False), func(90.0))


@pytest.mark.parametrize(("tf_func", "rot_func"), TRANSFORMS)
def test_transform_rotations_take_degrees(tf_func, rot_func, rng) -> None:
    deg = rng.uniform(-180.0, 180.0, 5)
    T = tf_func(deg, degrees=True)
    np.testing.assert_array_equal(T[:, :3, :3], rot_func(deg, degrees=True))
    np.testing.assert_array_equal(T[:, 3], np.tile([0.0, 0.0, 0.0, 1.0], (5, 1)))


@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize(("seq", "extrinsic"), [("ZYZ", False), ("xyz", True), ("ZXY", False)])
def test_euler_in_degrees_matches_scipy_both_ways(seq, extrinsic, shape, rng) -> None:
    deg = rng.uniform(-170.0, 170.0, (*shape, 3))
    deg[..., 1] = rng.uniform(10.0, 80.0, shape)  # away from gimbal lock for both kinds
    scipy_seq = seq.lower() if extrinsic else seq.upper()
    reference = Rotation.from_euler(scipy_seq, deg.reshape(-1, 3), degrees=True)
    R = rot.matrix_from_euler(deg, seq, extrinsic=extrinsic, degrees=True)
    np.testing.assert_allclose(R.reshape(-1, 3, 3), reference.as_matrix(), atol=1e-14)
    q = rot.quaternion_from_euler(deg, seq, extrinsic=extrinsic, degrees=True)
    np.testing.assert_allclose(
        q.reshape(-1, 4), rot.canonical_quaternion(
            rot.quaternion_wxyz_from_xyzw(reference.as_quat())), atol=1e-14)
    back = rot.euler_from_matrix(R, seq, extrinsic=extrinsic, degrees=True)
    np.testing.assert_allclose(back.reshape(-1, 3), reference.as_euler(scipy_seq, degrees=True),
                               atol=1e-10)
    np.testing.assert_allclose(back, deg, atol=1e-10)
    np.testing.assert_allclose(rot.euler_from_quaternion(q, seq, extrinsic=extrinsic,
                                                         degrees=True), deg, atol=1e-10)


@pytest.mark.parametrize("shape", SHAPES)
def test_axis_angle_in_degrees_matches_scipy_rotation_vectors(shape, rng) -> None:
    axis = rng.normal(size=(*shape, 3))
    deg = rng.uniform(1.0, 179.0, shape)
    unit = axis / np.linalg.norm(axis, axis=-1, keepdims=True)
    reference = Rotation.from_rotvec((unit * deg[..., None]).reshape(-1, 3), degrees=True)
    R = rot.matrix_from_axis_angle(axis, deg, degrees=True)
    np.testing.assert_allclose(R.reshape(-1, 3, 3), reference.as_matrix(), atol=1e-14)
    q = rot.quaternion_from_axis_angle(axis, deg, degrees=True)
    np.testing.assert_allclose(q, rot.quaternion_from_axis_angle(axis, np.deg2rad(deg)),
                               atol=1e-15)
    for got_axis, got_angle in (rot.axis_angle_from_matrix(R, degrees=True),
                                rot.axis_angle_from_quaternion(q, degrees=True)):
        assert got_angle.shape == shape
        np.testing.assert_allclose(got_angle.reshape(-1),
                                   np.linalg.norm(reference.as_rotvec(degrees=True), axis=-1),
                                   atol=1e-10)
        np.testing.assert_allclose(got_axis, unit, atol=1e-10)


def test_radians_stay_the_default(rng) -> None:
    R = rot.matrix_from_axis_angle([1.0, 2.0, 3.0], 2.5)
    _, angle = rot.axis_angle_from_matrix(R)
    _, angle_deg = rot.axis_angle_from_matrix(R, degrees=True)
    assert float(angle) == pytest.approx(2.5, abs=1e-12)
    assert float(angle_deg) == pytest.approx(np.rad2deg(2.5), abs=1e-10)
