"""The viewer page in a real (headless) Chromium: pixels, GUI input, playback, offline.

The camera is set from Python, the robot's points are projected with the page's camera and
the rendered canvas is read back: where FK puts a joint, the joint's dark grey must be
drawn; along the links, the links' orange. Slider values are typed into the page's GUI.
"""

from __future__ import annotations

# ruff: noqa: F811 - the "browser" fixture is imported from _viewer_helpers, used by name
import numpy as np
import pytest
from _viewer_helpers import browser, ur5_urdf_path  # noqa: F401 - the fixture

from robotik.mobile import load_map
from robotik.models import irb1100
from robotik.parallel import DeltaRobot, StewartPlatform
from robotik.robots import SerialRobot
from robotik.viewer import MapScene, Viewer
from robotik.viewer.browser import (
    canvas_pixels,
    open_page,
    project,
    set_camera,
    set_slider,
    wait_for_frames,
)

Q = np.deg2rad([20.0, 25.0, -15.0, 30.0, 50.0, 0.0])
EYE, TARGET = (1.1, -1.3, 0.9), (0.15, 0.0, 0.4)


def _wait(condition, timeout=30.0):
    import time

    end = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < end, "timed out"
        time.sleep(0.05)


def near(img, uv, radius=3):
    """The pixels (k, 4) within ``radius`` of the image point ``uv``."""
    u, v = (round(float(c)) for c in uv)
    return img[max(v - radius, 0):v + radius + 1, max(u - radius, 0):u + radius + 1]\
        .reshape(-1, 4).astype(int)


def is_orange(px):
    return (px[:, 3] > 200) & (px[:, 0] > 150) & (px[:, 0] - px[:, 2] > 70)


def is_dark(px):
    return (px[:, 3] > 200) & (px[:, :3].max(axis=1) < 150)


def drawn_at(page, v, robot, q, timeout=30.0):
    """The canvas once the arm is drawn at ``q``: orange at every link point FK gives.

    A pose set from Python reaches the page over the websocket; on a loaded machine that can
    take longer than a few frames, so the canvas is read until the pose shows (the caller's
    assertions then run on that picture, or on the last one after ``timeout``).
    """
    import time

    end = time.monotonic() + timeout
    while True:
        wait_for_frames(page)
        img = canvas_pixels(page)
        uvs = project(v, link_points(robot, q), img.shape[1::-1])
        if all(is_orange(near(img, uv, 2)).mean() > 0.5 for uv in uvs) \
                or time.monotonic() > end:
            return img
        time.sleep(0.1)


def link_points(robot, q, shortest=0.08):
    """World points on the drawn links: the middle of each straight piece from a joint
    origin to the next (perpendicular to the next joint axis, then along it), for the
    pieces longer than ``shortest`` (m)."""
    chain, F = robot.chain, robot.link_frames(q)
    out = []
    for i in range(robot.n_joints - 1):
        T = chain.placements[i]
        p, z = T[:3, 3], T[:3, :3] @ chain.axes[i]
        corner = p - (p @ z) * z
        for a, b in ((np.zeros(3), corner), (corner, p)):
            if np.linalg.norm(b - a) > shortest:
                out.append(F[i, :3, :3] @ (0.5 * (a + b)) + F[i, :3, 3])
    return np.array(out)


@pytest.fixture(scope="module")
def arm(browser):
    robot = irb1100()
    with Viewer(robot, q=Q, verbose=False) as v:
        v._gizmo.visible = False  # drawn on top of everything: not part of these checks
        page = open_page(browser, v)
        set_camera(v, EYE, TARGET)
        wait_for_frames(page)
        yield robot, v, page, browser.requested
        page.close()


def test_the_arm_is_drawn_where_fk_puts_it(arm) -> None:
    robot, v, page, _ = arm
    img = canvas_pixels(page)
    assert img.shape[2] == 4 and img.shape[0] > 300
    F = robot.link_frames(Q)
    # base, shoulder and elbow origins: the robot's colours (dark grey joints, orange
    # links); at the wrist and the TCP the TCP gizmo is drawn on top: not background there
    for k in range(robot.n_joints + 2):
        px = near(img, project(v, F[k, :3, 3], img.shape[1::-1])[0], 2)
        if k <= 3:
            assert (is_dark(px) | is_orange(px)).mean() > 0.8, (k, px[:3])
        else:
            assert ((px[:, 3] > 200) & (px[:, :3].min(axis=1) < 200)).mean() > 0.8, k
    elbow = project(v, F[3, :3, 3], img.shape[1::-1])[0]
    assert is_dark(near(img, elbow, 1)).mean() > 0.5  # a joint
    points = link_points(robot, Q)
    assert len(points) >= 2
    for uv in project(v, points, img.shape[1::-1]):
        assert is_orange(near(img, uv, 2)).mean() > 0.5, uv
    # far from the robot: only background (transparent canvas or the light grid)
    corner = near(img, (15, 15))
    assert not is_orange(corner).any() and not is_dark(corner).any()


def test_moving_a_joint_changes_the_picture(arm) -> None:
    robot, v, page, _ = arm
    before = canvas_pixels(page)
    q = Q + np.deg2rad([40.0, 0, 0, 0, 0, 0])
    v.q = q
    after = drawn_at(page, v, robot, q)
    changed = np.any(np.abs(after.astype(int) - before.astype(int)) > 40, axis=-1)
    assert changed.mean() > 0.002
    for uv in project(v, link_points(robot, q), after.shape[1::-1]):
        assert is_orange(near(after, uv, 2)).mean() > 0.5, uv
    v.q = Q
    wait_for_frames(page)


def test_the_environment_map_switch_changes_the_light_on_the_links(arm) -> None:
    # without the environment map only viser's default lights shine: the links get darker
    # (it is the switch for a browser without a graphics card, where the map doubles the
    # frame time), and with it again the picture comes back
    import time

    robot, v, page, _ = arm
    points = link_points(robot, Q)

    def link_brightness(img):
        return np.mean([near(img, uv, 2)[:, :3].mean()
                        for uv in project(v, points, img.shape[1::-1])])

    lit = link_brightness(drawn_at(page, v, robot, Q))
    v.environment_map = False
    end, dark = time.monotonic() + 30.0, lit
    while dark > lit - 15.0 and time.monotonic() < end:
        wait_for_frames(page)
        dark = link_brightness(canvas_pixels(page))
    v.environment_map = True
    end, back = time.monotonic() + 30.0, dark
    while abs(back - lit) > 3.0 and time.monotonic() < end:
        wait_for_frames(page)
        back = link_brightness(canvas_pixels(page))
    assert dark < lit - 15.0, (lit, dark)
    assert abs(back - lit) <= 3.0, (lit, back)


def test_a_slider_typed_in_the_page_moves_the_python_side(arm) -> None:
    robot, v, page, _ = arm
    set_slider(page, "axis2 (deg)", 42.5)
    _wait(lambda: abs(v.q[1] - np.deg2rad(42.5)) < 1e-9)
    expected = Q.copy()
    expected[1] = np.deg2rad(42.5)
    np.testing.assert_allclose(v.q, expected, atol=1e-12)
    np.testing.assert_allclose(v.link_poses, robot.link_frames(expected), atol=1e-12)
    assert "TCP" in v._readout.content
    img = drawn_at(page, v, robot, expected)
    for uv in project(v, link_points(robot, expected), img.shape[1::-1]):
        assert is_orange(near(img, uv, 2)).mean() > 0.5, uv
    v.q = Q


def test_a_trajectory_plays_to_its_final_pose(arm) -> None:
    robot, v, page, _ = arm
    t = np.linspace(0.0, 0.6, 13)
    q = Q + np.outer(t / 0.6, np.deg2rad([-50.0, 10.0, 20.0, 0.0, -20.0, 30.0]))
    v.play(q, t)
    np.testing.assert_allclose(v.q, q[-1])
    np.testing.assert_allclose(v.link_poses, robot.link_frames(q[-1]), atol=1e-12)
    img = drawn_at(page, v, robot, q[-1])
    for uv in project(v, link_points(robot, q[-1]), img.shape[1::-1]):
        assert is_orange(near(img, uv, 2)).mean() > 0.5, uv
    # the TCP trail was drawn through the samples
    trail = np.asarray(v._trail_handle.points)
    np.testing.assert_allclose(trail[-1, 1], robot.forward_kinematics(q[-1])[:3, 3],
                               atol=1e-9)
    v.q = Q


def test_the_page_loads_nothing_from_outside(arm) -> None:
    _, v, _page, requests = arm  # every request since the browser started (the page load)
    hosts = {url.split("/")[2] for url in requests if url.startswith(("http", "ws"))}
    assert v.url.split("/")[2] in hosts
    assert all(host.startswith("127.0.0.1:") for host in hosts), hosts
    assert not [u for u in requests if not u.startswith(("http://127.0.0.1", "ws://127.0.0.1",
                                                          "data:", "blob:"))]


def test_ur5_meshes_are_drawn_where_fk_puts_the_links(browser) -> None:
    robot = SerialRobot.from_urdf(ur5_urdf_path(), tip_link="tool0")
    q = np.deg2rad([0, -70, 90, -110, -90, 0])
    # viser's lights only (the "arm" pages check the environment map): the map costs each
    # page load about 5 s of software WebGL, and these checks are about where things are drawn
    with Viewer(robot, q=q, verbose=False, environment_map=False) as v:
        page = open_page(browser, v)
        set_camera(v, (1.2, 1.0, 0.9), (0.0, 0.1, 0.3))
        wait_for_frames(page)
        img = canvas_pixels(page)
        F = robot.link_frames(q)
        # UR5 link frames sit inside the mesh shells: opaque, not background
        for k in (1, 2, 3, 4):
            px = near(img, project(v, F[k, :3, 3], img.shape[1::-1])[0], 2)
            opaque = (px[:, 3] > 200) & (px[:, :3].min(axis=1) < 235)
            assert opaque.mean() > 0.5, (k, px[:3])
        page.close()


@pytest.mark.parametrize("name", ["delta", "stewart", "map"])
def test_parallel_and_map_scenes_draw_their_platform(browser, name) -> None:
    if name == "delta":
        robot, q = DeltaRobot(0.2, 0.05, 0.3, 0.8), np.array([0.05, -0.02, -0.7])
        eye, target = (1.4, -1.6, 0.2), (0.0, 0.0, -0.4)
    elif name == "stewart":
        robot = StewartPlatform.hexagonal(0.5, 0.3, np.deg2rad(20), np.deg2rad(20),
                                          leg_range=(0.4, 0.9))
        q, eye, target = np.array([0.0, 0.0, 0.56, 0.0, 0.0, 0.0]), (1.3, -1.5, 1.2), \
            (0.0, 0.0, 0.35)
    else:
        robot, q = MapScene(load_map("maze")), np.array([10.0, 7.0, 0.3])
        eye, target = (10.0, 0.0, 14.0), (10.0, 7.0, 0.0)
    with Viewer(robot, q=q, verbose=False, environment_map=False) as v:  # (as for the UR5)
        page = open_page(browser, v)
        set_camera(v, eye, target)
        wait_for_frames(page)
        img = canvas_pixels(page)
        T = v.tcp_pose
        if name == "stewart":  # inside the plate, off its frame axes: between two joints
            local = 0.5 * robot.platform_points[0:2].mean(axis=0) + [0.0, 0.0, 0.01]
        elif name == "delta":
            local = np.array([0.0, 0.0, 0.01])
        else:
            local = np.zeros(3)
        point = T[:3, :3] @ local + T[:3, 3]
        assert is_orange(near(img, project(v, point, img.shape[1::-1])[0], 2)).mean() > 0.5
        page.close()
