"""Edge cases of the teach tools: limits, singular IK cycles, bare chains, bad input, and
the browser viewer's Python side (no browser: viser serves on 127.0.0.1 only).
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
from matplotlib.colors import to_rgba

from robotik.kinematics import analytic_inverse_kinematics, confdata_from_joints
from robotik.mobile import load_map
from robotik.models import irb1100, scara
from robotik.parallel import DeltaRobot, StewartPlatform
from robotik.plotting import teach, teach_model
from robotik.viewer import MapScene, Viewer
from robotik.viewer._scenes import pose_from_node

Q0 = np.deg2rad([10.0, 20.0, -30.0, 40.0, 50.0, 60.0])
RED = to_rgba("tab:red")


def cycle(model, q, presses):
    seen, x = [], np.asarray(q, dtype=float)
    for _ in range(presses):
        x = model.next_solution(x)
        seen.append(x)
    return np.array(seen)


def turns(a, b):
    """Distance of joint vectors modulo full turns."""
    return np.linalg.norm(np.angle(np.exp(1j * (np.asarray(a) - np.asarray(b)))), axis=-1)


# ------------------------------------------------------------------------------- teach
def test_start_beyond_a_limit_is_shown_as_it_is_like_the_q_setter() -> None:
    robot = irb1100()
    q = Q0.copy()
    q[2] = np.deg2rad(70.0)  # joint 3 range is -205..55 deg
    t = teach(robot, q)
    np.testing.assert_allclose(t.q, q)  # q itself is never clipped
    assert t.sliders[2].val == pytest.approx(70.0)  # was clipped to 55.0 at start
    assert t.sliders[2].valtext.get_text() == "70.0"
    assert to_rgba(t.sliders[2].poly.get_facecolor()) == RED
    assert t.readout["within_limits"].tolist() == [True, True, False, True, True, True]
    t.q = q  # the setter shows the same
    assert t.sliders[2].val == pytest.approx(70.0)
    t.q = robot.upper  # exactly at the limits: inside, nothing red
    assert t.readout["within_limits"].all()
    np.testing.assert_allclose([s.val for s in t.sliders], np.rad2deg(robot.upper))


def test_nan_slider_value_is_rejected_and_q_stays_usable() -> None:
    t = teach(irb1100(), Q0)
    with pytest.raises(ValueError, match=r"Expected a finite value for slider axis2 \(deg\), "
                                         r"got nan"):
        t.sliders[1].set_val(float("nan"))
    np.testing.assert_allclose(t.q, Q0)  # was [.., nan, ..] and every later move failed
    t.sliders[4].set_val(30.0)
    assert t.q[4] == pytest.approx(math.radians(30.0))
    assert t.readout["singularity"]["measure"] == pytest.approx(0.5)  # |sin 30 deg|


def test_prismatic_slider_is_in_millimetres() -> None:
    robot = scara()
    t = teach(robot)
    assert t.model.units == ("deg", "deg", "mm", "deg")
    t.sliders[2].set_val(100.0)  # mm
    assert t.q[2] == pytest.approx(0.1)
    t.sliders[0].set_val(30.0)  # deg
    assert t.q[0] == pytest.approx(math.radians(30.0))
    np.testing.assert_allclose(t.readout["position_mm"],
                               1000 * robot.forward_kinematics(t.q)[:3, 3], atol=1e-9)


def test_bare_chain_of_an_opw_arm_has_confdata_and_the_ik_cycle() -> None:
    robot = irb1100()
    chain = robot.chain
    model = teach_model(chain)
    r = model.readout(Q0)
    assert r["confdata"] == tuple(int(c) for c in
                                  confdata_from_joints(robot.opw_parameters, Q0))  # was None
    assert r["confdata"] == (0, 0, 0, 0)
    assert model.has_ik_cycle  # was False: no "next IK solution" button for a Chain
    seen = cycle(model, Q0, 8)
    T = robot.forward_kinematics(Q0)
    for q in seen:
        np.testing.assert_allclose(robot.forward_kinematics(q), T, atol=1e-9)
    assert sorted(model.readout(q)["confdata"][3] for q in seen) == list(range(8))
    assert turns(seen[-1], Q0) < 1e-9
    t = teach(chain, Q0)
    assert "next IK solution" in t.buttons


@pytest.mark.parametrize(("name", "q", "count"), [
    # q5 = 0: slot 1 is a duplicate of slot 0; q4 + q6 is all IK can tell
    ("wrist", np.deg2rad([10.0, 20.0, -30.0, 0.0, 0.0, 60.0]), 7),
    # stretched arm, sin(theta3 + psi3) = 0: elbow up = elbow down
    ("elbow", np.array([0.2, 0.3, -math.pi / 2 - math.atan2(-0.01, 0.3), 0.4, 0.5, 0.6]), 4),
])
def test_ik_cycle_at_a_singularity_visits_each_distinct_solution_once(name, q, count) -> None:
    robot = irb1100()
    model = teach_model(robot)
    assert model.readout(q)["singularity"]["kind"] == name
    sols = analytic_inverse_kinematics(robot, robot.forward_kinematics(q), within_limits=False)
    assert int(sols.n_valid) == count
    seen = cycle(model, q, count)
    T = robot.forward_kinematics(q)
    for x in seen:
        np.testing.assert_allclose(robot.forward_kinematics(x), T, atol=1e-9)
    distinct = turns(seen[:, None], seen[None])
    assert (distinct + np.eye(count) > 1e-6).all()  # no solution twice in one round
    assert turns(seen[-1], q) < 1e-9  # and back to the start


def test_stewart_home_is_a_copy_of_the_callers_array() -> None:
    sp = StewartPlatform.hexagonal(0.5, 0.3, np.deg2rad(20), np.deg2rad(20),
                                   leg_range=(0.4, 0.9))
    x = np.array([0.03, 0.0, 0.56, 0.05, -0.04, 0.2])
    t = teach(sp, x)
    x[2] = 0.7  # the caller reuses the array
    t.zero()
    t.home()
    np.testing.assert_allclose(t.q, [0.03, 0.0, 0.56, 0.05, -0.04, 0.2])  # was z = 0.7
    np.testing.assert_allclose(t.model.home[2], 0.56)


def test_delta_teach_unreachable_poses_turn_the_legs_red_without_nan() -> None:
    robot = DeltaRobot(0.2, 0.05, 0.3, 0.8)
    t = teach(robot)
    for p in ([0.15, 0.0, 0.0], [0.0, 0.0, -1.1], [0.45, 0.45, 0.0]):
        t.q = p
        assert not t.readout["reachable"]
        assert t.readout["singularity"]["kind"] == "unreachable"
        assert all(to_rgba(c) == RED for c in t.artists.legs.get_colors())
        np.testing.assert_allclose(t.tcp, p, atol=1e-12)


# ------------------------------------------------------------------------------ viewer
def test_viewer_delta_leg_on_its_base_joint_does_not_crash() -> None:
    robot = DeltaRobot(0.2, 0.05, 0.3, 0.8)
    p = np.array([0.15, 0.0, 0.0])  # effector joint 0 exactly on base joint 0, unreachable
    with Viewer(robot, verbose=False) as v:
        v.q = p  # was ValueError: Expected R with finite entries, got NaN
        np.testing.assert_allclose(v.q, p)
        assert not v.readout["reachable"]
        for i in range(3):
            fore = pose_from_node(v._scene.nodes[f"fore{i}"])
            assert np.isfinite(fore).all()
            assert tuple(v._scene.nodes[f"fore{i}/mesh"].color) == (220, 30, 30)
        np.testing.assert_allclose(pose_from_node(v._scene.nodes["fore0"])[:3, 2],
                                   [0.0, 0.0, -1.0], atol=1e-12)


def test_viewer_map_scene_checks_q_poses_and_t() -> None:
    grid = load_map("maze")
    with pytest.raises(ValueError, match=r"Expected q \(vehicle pose \(x, y, theta\)\) with "
                                         r"shape \(3,\), got shape \(2,\)"):
        Viewer(grid, q=[1.0, 2.0], verbose=False)  # was IndexError
    with pytest.raises(ValueError, match="Expected q with finite entries, got NaN"):
        Viewer(grid, q=[1.0, 2.0, math.nan], verbose=False)
    with pytest.raises(ValueError, match="Expected poses with finite entries, got NaN"):
        Viewer(MapScene(grid, poses=[[1.0, 1.0, math.nan]]), verbose=False)
    poses = np.array([[1.0, 1.0, 0.0], [2.0, 1.0, 0.2], [3.0, 1.5, 0.4]])
    with pytest.raises(ValueError, match=r"Expected t with 3 entries \(one per pose\), got 2"):
        Viewer(MapScene(grid, poses=poses, t=[0.0, 0.1]), verbose=False)
    with pytest.raises(ValueError, match=r"Expected t in non-decreasing order, got "
                                         r"t\[2\] = 0.05 after t\[1\] = 0.1"):
        Viewer(MapScene(grid, poses=poses, t=[0.0, 0.1, 0.05]), verbose=False)
    with pytest.raises(ValueError, match="Expected t only together with poses"):
        Viewer(MapScene(grid, t=[0.0, 0.1, 0.2]), verbose=False)


def test_viewer_map_scene_poses_are_loaded_into_the_play_controls() -> None:
    grid = load_map("maze")
    poses = np.array([[1.0, 1.0, 0.0], [2.0, 1.0, 0.2], [3.0, 1.5, 0.4]])
    with Viewer(MapScene(grid, poses=poses, t=[0.0, 0.05, 0.1]), verbose=False) as v:
        np.testing.assert_allclose(v.q, poses[0])
        assert v._time_slider is not None  # was None: poses and t silently ignored
        assert v._time_slider.max == pytest.approx(0.1)
        assert v._play_button.label == "play"  # loaded, paused
        v._toggle_pause()  # the page's play button
        v.wait(5.0)
        np.testing.assert_allclose(v.q, poses[-1])


def test_viewer_play_after_close_and_speed_types() -> None:
    q = Q0 + np.outer(np.linspace(0.0, 1.0, 4), [0.1, 0.0, 0.0, 0.0, 0.0, 0.0])
    v = Viewer(irb1100(), q=Q0, verbose=False)
    v.play(q, [0.0, 0.01, 0.02, 0.03], speed=np.float32(4.0))  # was "Expected speed > 0"
    np.testing.assert_allclose(v.q, q[-1])
    with pytest.raises(ValueError, match="Expected speed > 0 as a finite real number, got True"):
        v.play(q, speed=True)
    with pytest.raises(ValueError, match="Expected speed > 0 as a finite real number, got inf"):
        v.play(q, speed=math.inf)
    v.close()
    v.close()
    with pytest.raises(ValueError, match="Expected an open Viewer for play"):
        v.play(q)  # was: returned at once, nothing played, no error


def test_viewer_play_input_checks_and_edge_timings() -> None:
    with Viewer(irb1100(), q=Q0, verbose=False) as v:
        with pytest.raises(ValueError, match=r"Expected trajectory with shape \(N, 6\), got "
                                             r"shape \(0, 6\)"):
            v.play(np.zeros((0, 6)))
        with pytest.raises(ValueError, match=r"with shape \(\.\.\., 6\), got shape \(3, 5\)"):
            v.play(np.zeros((3, 5)))
        with pytest.raises(ValueError, match="Expected trajectory with finite entries"):
            v.play(np.full((2, 6), math.nan), [0.0, 0.1])
        with pytest.raises(ValueError, match=r"Expected t in non-decreasing order, got "
                                             r"t\[2\] = 0.1 after t\[1\] = 0.2"):
            v.play(np.zeros((3, 6)), [0.0, 0.2, 0.1])
        np.testing.assert_allclose(v.q, Q0)  # nothing played by the rejected calls
        v.play(Q0[None] + 0.1)  # one sample: shown at once
        np.testing.assert_allclose(v.q, Q0 + 0.1)
        q = Q0 + np.outer([0.0, 0.1, 0.2], np.ones(6))
        v.play(q, [0.0, 0.02, 0.02], speed=2.0)  # duplicate times: ends on the last row
        np.testing.assert_allclose(v.q, q[-1])
        np.testing.assert_allclose(v.link_poses, irb1100().link_frames(q[-1]), atol=1e-12)


def test_viewer_keeps_its_own_copy_of_a_played_trajectory() -> None:
    robot = irb1100()
    with Viewer(robot, q=Q0, verbose=False) as v:
        q = np.zeros((3, 6))
        q[:, 4] = [0.1, 0.2, 0.3]
        v.play(q, [0.0, 0.01, 0.02])
        q[-1] = 1.0  # the caller reuses the array
        np.testing.assert_allclose(v.q, [0.0, 0.0, 0.0, 0.0, 0.3, 0.0])  # was all 1.0
        np.testing.assert_allclose(v.link_poses, robot.link_frames(v.q), atol=1e-12)


def test_viewer_resume_keeps_the_play_speed() -> None:
    t = np.linspace(0.0, 6.0, 7)
    q = Q0 + np.outer(t / 6.0, [0.3, 0.0, 0.0, 0.0, 0.0, 0.0])
    with Viewer(irb1100(), q=Q0, verbose=False) as v:
        v.play(q, t, speed=30.0, wait=False)  # 0.2 s at speed 30
        v._toggle_pause()  # the page's pause button
        time.sleep(0.2)
        v._toggle_pause()  # and play again
        start = time.perf_counter()
        v.wait(4.0)  # at speed 1 (the old resume) the rest took up to 6 s
        assert time.perf_counter() - start < 3.0
        np.testing.assert_allclose(v.q, q[-1])


def test_euler_readout_flags_gimbal_lock_without_touching_the_warning_filters(monkeypatch
                                                                              ) -> None:
    # catch_warnings swaps the process-wide filters: a read-out in the viewer's play thread
    # could lose another thread's warnings. The lock now comes back as a flag.
    import warnings

    def not_thread_safe(*args, **kwargs):
        raise AssertionError("the read-out must not use warnings.catch_warnings")

    model = teach_model(irb1100())
    monkeypatch.setattr(warnings, "catch_warnings", not_thread_safe)
    filters = list(warnings.filters)
    locked = model.readout(np.deg2rad([0.0, 0.0, 0.0, 0.0, 90.0, 0.0]))  # tool along -z
    free = model.readout(np.zeros(6))
    assert warnings.filters == filters
    assert locked["gimbal_lock"] is True and free["gimbal_lock"] is False
    np.testing.assert_allclose(locked["euler_deg"], [0.0, 180.0, 0.0], atol=1e-9)
    np.testing.assert_allclose(free["euler_deg"], [0.0, 90.0, 0.0], atol=1e-9)
