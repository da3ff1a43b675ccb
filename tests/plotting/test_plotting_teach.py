"""teach: sliders set from code move the drawn arm to FK; read-outs match the library.

Headless under Agg: slider values are set with ``Slider.set_val`` (display units, as a
person drags them), buttons are pressed through their ``clicked`` observers.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from _plotting_helpers import segments3d
from matplotlib.colors import to_rgba

from robotik.errors import GimbalLockWarning
from robotik.kinematics import (
    analytic_inverse_kinematics,
    confdata_from_joints,
    jacobian,
    manipulability,
    singularities,
)
from robotik.models import irb1100, ur5
from robotik.parallel import DeltaRobot, StewartPlatform
from robotik.plotting import Teach, teach, teach_model
from robotik.rotations import euler_from_matrix, matrix_from_euler

Q0 = np.deg2rad([10.0, 20.0, -30.0, 40.0, 50.0, 60.0])
RED = to_rgba("tab:red")


def press(t: Teach, name: str) -> None:
    t.buttons[name]._observers.process("clicked", None)


def drawn_origins(t: Teach) -> np.ndarray:
    return np.stack(t.artists.links[0].get_data_3d(), axis=1)


def test_sliders_in_degrees_move_the_drawn_arm_to_fk(rng) -> None:
    robot = irb1100()
    t = teach(robot, Q0)
    assert [s.valmin for s in t.sliders] == pytest.approx(np.rad2deg(robot.lower))
    assert [s.valmax for s in t.sliders] == pytest.approx(np.rad2deg(robot.upper))
    for _ in range(5):
        q = rng.uniform(robot.lower, robot.upper)
        for slider, value in zip(t.sliders, np.rad2deg(q), strict=True):
            slider.set_val(value)
        np.testing.assert_allclose(t.q, q, atol=1e-12)
        np.testing.assert_allclose(drawn_origins(t), robot.link_frames(q)[:, :3, 3],
                                   atol=1e-12)
        T = robot.forward_kinematics(q)
        np.testing.assert_allclose(t.tcp, T[:3, 3], atol=1e-12)
        tcp_axes = np.stack([segments3d(c)[0, 1] - segments3d(c)[0, 0]
                             for c in t.artists.tcp.lines], axis=1)
        np.testing.assert_allclose(tcp_axes / np.linalg.norm(tcp_axes, axis=0), T[:3, :3],
                                   atol=1e-12)


def test_readout_matches_the_library_functions(rng) -> None:
    robot = irb1100()
    t = teach(robot)
    for q in rng.uniform(robot.lower, robot.upper, (10, 6)):
        t.q = q
        r = t.readout
        T = robot.forward_kinematics(q)
        np.testing.assert_allclose(r["position_mm"], 1000 * T[:3, 3], atol=1e-9)
        np.testing.assert_allclose(r["euler_deg"],
                                   np.rad2deg(euler_from_matrix(T[:3, :3], "ZYZ",
                                                                extrinsic=False)))
        assert r["confdata"] == tuple(confdata_from_joints(robot.opw_parameters, q))
        assert r["manipulability"] == pytest.approx(manipulability(jacobian(robot, q)))
        nearest = min(singularities(robot, q, tol=1.0), key=lambda s: s.measure)
        assert r["singularity"]["kind"] == nearest.kind
        assert r["singularity"]["measure"] == pytest.approx(nearest.measure)
        assert "axis1" in t.text.get_text() or "TCP" in t.text.get_text()
        assert f"{r['position_mm'][2]:.1f}" in t.text.get_text()


def test_wrist_singularity_turns_the_arm_red_and_back() -> None:
    t = teach(irb1100(), Q0)
    t.sliders[4].set_val(0.0)  # q5 = 0: axes 4 and 6 collinear
    assert t.readout["singularity"] == {"kind": "wrist", "measure": 0.0, "near": True}
    assert to_rgba(t.artists.links[0].get_color()) == RED
    t.sliders[4].set_val(45.0)
    assert not t.readout["singularity"]["near"]
    assert to_rgba(t.artists.links[0].get_color()) != RED


def test_slider_turns_red_outside_its_limit() -> None:
    robot = irb1100()
    t = teach(robot, Q0)
    q = Q0.copy()
    q[2] = robot.upper[2] + 0.2  # beyond joint 3's range
    t.q = q
    assert t.readout["within_limits"].tolist() == [True, True, False, True, True, True]
    assert to_rgba(t.sliders[2].poly.get_facecolor()) == RED
    assert to_rgba(t.sliders[1].poly.get_facecolor()) != RED
    assert t.sliders[2].val == pytest.approx(np.rad2deg(q[2]))  # shown, not clipped


def test_next_ik_solution_cycles_through_all_eight_of_the_pose() -> None:
    robot = irb1100()
    t = teach(robot, Q0)
    T = robot.forward_kinematics(Q0)
    sols = analytic_inverse_kinematics(robot, T, q_near=Q0, within_limits=False)
    expected = sols.q[sols.valid]
    assert len(expected) == 8
    seen = []
    for _ in range(8):
        press(t, "next IK solution")
        np.testing.assert_allclose(robot.forward_kinematics(t.q), T, atol=1e-9)
        np.testing.assert_allclose(t.tcp, T[:3, 3], atol=1e-9)
        seen.append(t.q)
    # every solution visited once (up to 2 pi copies), the eighth press comes back to the start
    diff = np.array(seen)[:, None] - expected[None]
    distance = np.linalg.norm(np.angle(np.exp(1j * diff)), axis=-1)
    assert sorted(np.argmin(distance, axis=1).tolist()) == list(range(8))
    assert distance.min(axis=1).max() < 1e-9
    np.testing.assert_allclose(np.angle(np.exp(1j * (seen[-1] - Q0))), 0.0, atol=1e-9)
    cfx = [t.model.readout(q)["confdata"][3] for q in seen]
    assert sorted(cfx) == list(range(8))


def test_home_and_zero_buttons() -> None:
    robot = irb1100()
    t = teach(robot, Q0)
    press(t, "zero")
    np.testing.assert_allclose(t.q, np.zeros(6))
    assert [s.val for s in t.sliders] == [0.0] * 6
    press(t, "home")
    np.testing.assert_allclose(t.q, Q0)
    np.testing.assert_allclose([s.val for s in t.sliders], np.rad2deg(Q0))


def test_arm_without_analytic_ik_has_no_cycle_button_and_a_rank_measure() -> None:
    robot = ur5()                # wrist offsets: not OPW-shaped, no analytic IK
    t = teach(robot, np.deg2rad([0, 30, -60, 0, 40, 0]))
    assert set(t.buttons) == {"home", "zero"}
    s = singularities(robot, t.q, tol=1.0)[0]
    assert t.readout["singularity"]["kind"] == "rank"
    assert t.readout["singularity"]["measure"] == pytest.approx(s.measure)
    assert t.readout["confdata"] is None
    with pytest.raises(ValueError, match="opw_parameters"):
        t.next_solution()


def test_blitted_picture_equals_a_full_redraw() -> None:
    t = teach(irb1100(), Q0)
    canvas = t.figure.canvas
    t.sliders[1].set_val(-35.0)
    t.sliders[4].set_val(0.0)  # also recolours the arm
    blitted = np.asarray(canvas.buffer_rgba()).copy()
    canvas.draw()
    full = np.asarray(canvas.buffer_rgba()).copy()
    assert np.mean(np.any(blitted != full, axis=-1)) < 1e-3
    t.sliders[1].set_val(20.0)
    assert np.mean(np.any(np.asarray(canvas.buffer_rgba()) != full, axis=-1)) > 1e-3


def test_delta_sliders_move_the_effector_and_legs_follow_ik() -> None:
    robot = DeltaRobot(0.2, 0.05, 0.3, 0.8)
    t = teach(robot)
    assert t.model.names == ("x", "y", "z")
    for p in ([0.05, -0.02, -0.7], [-0.1, 0.12, -0.55]):
        for slider, value in zip(t.sliders, 1000 * np.array(p), strict=True):
            slider.set_val(value)
        theta = robot.inverse_kinematics(p)
        np.testing.assert_allclose(segments3d(t.artists.arms)[:, 1], robot.elbows(theta),
                                   atol=1e-12)
        np.testing.assert_allclose(segments3d(t.artists.legs)[:, 1],
                                   robot.effector_joints(p), atol=1e-12)
        np.testing.assert_allclose(t.tcp, p, atol=1e-12)
        np.testing.assert_allclose(t.readout["actuators_deg"], np.rad2deg(theta))
        direct, inverse = robot.singularity_measures(theta)
        assert t.readout["singularity"]["measure"] == pytest.approx(min(direct, inverse))
    t.sliders[2].set_val(-1090.0)  # below the reach of the arms
    assert not t.readout["reachable"]
    assert all(to_rgba(c) == RED for c in t.artists.legs.get_colors())


def test_stewart_sliders_set_the_platform_pose() -> None:
    sp = StewartPlatform.hexagonal(0.5, 0.3, np.deg2rad(20), np.deg2rad(20),
                                   leg_range=(0.4, 0.9))
    t = teach(sp)
    values = [20.0, -10.0, 600.0, 5.0, -4.0, 10.0]  # mm and deg
    for slider, value in zip(t.sliders, values, strict=True):
        slider.set_val(value)
    T = np.eye(4)
    T[:3, :3] = matrix_from_euler(np.deg2rad(values[3:]), "xyz", extrinsic=True)
    T[:3, 3] = np.array(values[:3]) / 1000
    legs = segments3d(t.artists.legs)
    np.testing.assert_allclose(legs[:, 1], sp.attachment_points(T), atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(legs[:, 1] - legs[:, 0], axis=1),
                               sp.inverse_kinematics(T), atol=1e-12)
    np.testing.assert_allclose(t.readout["actuators_mm"], 1000 * sp.inverse_kinematics(T))
    assert t.readout["singularity"]["measure"] == pytest.approx(1 / sp.condition_number(T))
    t.sliders[2].set_val(1000 * (t.model.upper[2]))  # legs beyond their stroke
    assert not t.readout["reachable"]
    assert any(to_rgba(c) == RED for c in t.artists.legs.get_colors())


def test_gimbal_lock_is_reported_not_warned() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error", GimbalLockWarning)
        r = teach_model(DeltaRobot(0.2, 0.05, 0.3, 0.8)).readout([0.0, 0.0, -0.7])
    assert r["gimbal_lock"]
    np.testing.assert_allclose(r["euler_deg"], 0.0)


def test_bad_input_is_rejected() -> None:
    with pytest.raises(ValueError, match="Expected a SerialRobot"):
        teach(object())
    with pytest.raises(ValueError, match=r"Expected q \(.*\) with shape \(6,\)"):
        teach(irb1100(), [0.0, 1.0])
    t = teach(irb1100())
    with pytest.raises(ValueError, match=r"Expected q \(.*\) with shape \(6,\)"):
        t.q = np.zeros(5)
