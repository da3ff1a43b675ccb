"""Angle intervals of the parallel robots are in radians: a degree interval is refused.

``DeltaRobot.workspace(angle_range=...)`` samples actuator angles uniformly from the
interval. Angles a whole turn apart are the same configuration, so an interval wider than
one full turn only repeats configurations: it is refused as degrees by mistake
(``(-40, 80)`` would be a 120-rad interval).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from robotik.parallel import DeltaRobot, StewartPlatform

ROBOT = DeltaRobot(0.2, 0.05, 0.3, 0.8)

#: ROBOT.workspace(200, rng=7, angle_range=...) computed with the code before the width
#: check was added (robotik checkout of this change, unchanged _delta.py): the number of
#: points, the first three points and the column sums.
BEFORE = {
    (-math.radians(40.0), math.radians(80.0)): (
        200,
        [[0.18132697164407624, -0.0994618053325591, -0.9364169998752163],
         [0.25367096489645535, 0.36337774534049994, -0.619926413971366],
         [0.5112589269218765, -0.018649196033590155, -0.5989657675553197]],
        [6.349620381059094, -1.3755274533102706, -140.11401593784967]),
    (-math.pi, math.pi): (
        67,
        [[-0.14131334679239665, -0.005463765580081607, -0.4853639967414411],
         [0.21785615098203343, 0.06539784594811976, -0.49530073490489035],
         [0.4935815794866506, -0.5533595431454009, -0.594502694812569]],
        [2.2965331691237667, -2.531795834785545, -29.532888253375567]),
    (0.0, 2.0 * math.pi): (
        58,
        [[-0.08965073209863728, -0.7282114889685107, -0.4631015044718167],
         [-0.19304247450363748, -0.012859607116470474, -0.4858874432188696],
         [0.5267249250680234, 0.2985606812985472, -0.23854637796556524]],
        [-0.16425993189828955, 1.1855696886540241, -24.151313316608675]),
}


@pytest.mark.parametrize("degrees", [(-40, 80), (-40.0, 80.0), (0, 360), (-90, 90),
                                     (10, 20), np.array([-40.0, 80.0])])
def test_delta_workspace_refuses_a_degree_interval(degrees: object) -> None:
    lo, hi = (float(v) for v in degrees)  # type: ignore[attr-defined]
    match = (rf"Expected angle_range at most one full turn wide \(high - low <= 2 pi rad\), "
             rf"got \({lo!r}, {hi!r}\), {hi - lo:g} rad wide: angles are in radians \(if "
             rf"these are degrees, pass angle_range=np\.radians\(\({lo:g}, {hi:g}\)\)\)")
    with pytest.raises(ValueError, match=match):
        ROBOT.workspace(100, rng=0, angle_range=degrees)  # type: ignore[arg-type]


def test_delta_workspace_degree_hint_works() -> None:
    # the hint of the message, followed, gives the default workspace (-40..80 degrees)
    with pytest.raises(ValueError, match=r"np\.radians\(\(-40, 80\)\)"):
        ROBOT.workspace(300, rng=2, angle_range=(-40, 80))
    fixed = ROBOT.workspace(300, rng=2, angle_range=tuple(np.radians((-40, 80))))
    np.testing.assert_array_equal(fixed, ROBOT.workspace(300, rng=2))


@pytest.mark.parametrize("angle_range", list(BEFORE))
def test_delta_workspace_radian_interval_unchanged(angle_range: tuple[float, float]) -> None:
    n, first, sums = BEFORE[angle_range]
    cloud = ROBOT.workspace(200, rng=7, angle_range=angle_range)
    assert cloud.shape == (n, 3)
    np.testing.assert_allclose(cloud[:3], first, rtol=0, atol=1e-15)
    np.testing.assert_allclose(cloud.sum(axis=0), sums, rtol=1e-13, atol=1e-13)


def test_delta_workspace_points_come_from_the_interval() -> None:
    # independent check: the inverse kinematics of every point lies in -40..80 degrees
    cloud = ROBOT.workspace(500, rng=3)
    theta = np.degrees(ROBOT.inverse_kinematics(cloud))
    assert len(cloud) == 500
    assert theta.min() >= -40.0 - 1e-9 and theta.max() <= 80.0 + 1e-9


@pytest.mark.parametrize("angle_range", [
    (-math.pi, math.pi),
    (0.0, 2.0 * math.pi),
    tuple(np.radians((0.0, 360.0))),
    tuple(np.deg2rad((-180.0, 180.0))),
    (100.0, 100.0 + 2.0 * math.pi),  # anywhere: rounding of hi - lo is allowed for
    (-1e3, -1e3 + 2.0 * math.pi),
])
def test_delta_workspace_accepts_exactly_one_full_turn(angle_range: tuple[float, float]
                                                       ) -> None:
    cloud = ROBOT.workspace(300, rng=5, angle_range=angle_range)
    assert 0 < len(cloud) < 300  # a full turn: some triples cannot be assembled
    assert bool(ROBOT.reachable(cloud).all())
    # the same triples, a whole number of turns apart: the same configurations
    shift = 2.0 * math.pi * round(angle_range[0] / (2.0 * math.pi))
    reduced = (angle_range[0] - shift, angle_range[1] - shift)
    np.testing.assert_allclose(ROBOT.workspace(300, rng=5, angle_range=reduced), cloud,
                               rtol=0, atol=1e-9)


@pytest.mark.parametrize("angle_range", [(0.0, 2.0 * math.pi + 1e-6),
                                         (-math.pi, math.pi + 1e-7), (0.0, 7.0)])
def test_delta_workspace_refuses_just_over_one_full_turn(angle_range: tuple[float, float]
                                                         ) -> None:
    with pytest.raises(ValueError, match=r"angle_range at most one full turn wide.*radians"):
        ROBOT.workspace(10, rng=0, angle_range=angle_range)


def test_delta_workspace_other_angle_range_errors_unchanged() -> None:
    with pytest.raises(ValueError, match=r"angle_range with low < high, got \(1.0, 0.0\)"):
        ROBOT.workspace(10, rng=0, angle_range=(1.0, 0.0))
    with pytest.raises(ValueError, match=r"angle_range as \(low, high\)"):
        ROBOT.workspace(10, rng=0, angle_range=(0.0,))  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"angle_range\[1\] to be finite"):
        ROBOT.workspace(10, rng=0, angle_range=(0.0, math.inf))


def test_stewart_hexagonal_refuses_pair_angles_in_degrees() -> None:
    # the other angle parameter of robotik.parallel: already bounded by 2 pi / 3 rad
    with pytest.raises(ValueError, match=r"Expected base_angle in \[0, 2 pi / 3\), got 20.0"):
        StewartPlatform.hexagonal(0.5, 0.3, 20, np.deg2rad(20))
    with pytest.raises(ValueError, match=r"platform_angle in \[0, 2 pi / 3\), got 20.0"):
        StewartPlatform.hexagonal(0.5, 0.3, np.deg2rad(20), 20)
    sp = StewartPlatform.hexagonal(0.5, 0.3, np.deg2rad(20), np.deg2rad(20))
    azimuths = np.degrees(np.arctan2(sp.base_points[:, 1], sp.base_points[:, 0]))
    np.testing.assert_allclose(azimuths, [-10, 10, 110, 130, -130, -110], atol=1e-12)
