"""The robot library against its documented data: reach, both DH tables, units of limits."""

from __future__ import annotations

import numpy as np
import pytest

from robotik.models import irb1100, irb1100_dh_rows, planar, puma560, scara, ur3, ur5, ur10
from robotik.robots import SerialRobot

ALL = [lambda: irb1100("0.58"), lambda: irb1100("0.475"), ur3, ur5, ur10, puma560, scara,
       lambda: planar([0.5, 0.4, 0.3])]


@pytest.mark.parametrize("variant", ["0.58", "0.475"])
def test_irb1100_standard_dh_table_gives_the_same_robot(variant, rng):
    std = SerialRobot.from_standard_dh(irb1100_dh_rows(variant, "standard"))
    mod = irb1100(variant)
    q = rng.uniform(-np.pi, np.pi, (50, 6))  # (the std robot has no limits)
    np.testing.assert_allclose(std.forward_kinematics(q), mod.forward_kinematics(q),
                               atol=1e-15)


@pytest.mark.parametrize(("variant", "reach_mm"), [("0.58", 580.2), ("0.475", 475.2)])
def test_irb1100_reach_at_the_wrist_centre_matches_the_name(variant, reach_mm):
    # shared/reference/irb1100.md: reach c2 + sqrt(c3^2 + 10^2) = 475.2 / 580.2 mm,
    # the farthest the wrist centre gets from axis 2 (arm stretched)
    r = irb1100(variant)
    p = r.opw_parameters
    assert p is not None
    reach = p.c2 + np.hypot(p.c3, p.a2)
    assert round(reach * 1000, 1) == reach_mm
    # stretched (elbow singularity): q3 = -90 deg - atan2(a2, c3)
    q3 = -np.pi / 2 - np.arctan2(p.a2, p.c3)
    F = r.link_frames([0.0, 0.0, q3, 0.0, 0.0, 0.0])
    wrist, shoulder = F[5, :3, 3], F[2, :3, 3]
    np.testing.assert_allclose(np.linalg.norm(wrist - shoulder), reach, atol=1e-15)


@pytest.mark.parametrize("factory", ALL)
def test_revolute_limits_are_radians_and_inertials_physical(factory):
    r = factory()
    c = r.chain
    revolute = ~c.prismatic
    # no finite range beyond +-400 deg (IRB 1100 axis 6): a limit in degrees is caught
    for limits in (r.lower[revolute], r.upper[revolute]):
        finite = limits[np.isfinite(limits)]
        assert np.all(np.abs(finite) <= np.deg2rad(400) + 1e-12)
    speeds = r.velocity_limits[revolute]
    assert np.all(speeds[np.isfinite(speeds)] < 50.0)  # rad/s, not deg/s
    for m, I in zip(c.masses, c.inertias, strict=True):
        e = np.linalg.eigvalsh(I)
        assert e[0] >= -1e-15
        if m > 0 and r.name != "PUMA 560":  # PUMA link 3: published, documented violation
            assert e[0] + e[1] >= e[2] - 1e-12


def test_scara_reach_and_stroke_as_documented():
    r = scara()
    T = r.forward_kinematics([0.0, 0.0, 0.0, 0.0])
    np.testing.assert_allclose(np.hypot(*T[:2, 3]), 0.6, atol=1e-15)  # 0.325 + 0.275
    assert (r.lower[2], r.upper[2]) == (0.0, 0.21)
    z_top = T[2, 3]
    z_bottom = r.forward_kinematics([0.0, 0.0, 0.21, 0.0])[2, 3]
    np.testing.assert_allclose(z_top - z_bottom, 0.21, atol=1e-15)
