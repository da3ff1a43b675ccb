"""Interactive exploration: teach's slider-to-redraw and the browser viewer's slider-to-scene.

No other library offers these to compare with, so the targets are the issue's absolute ones:

- ``teach`` (matplotlib): a slider change redraws the arm, its read-out and the sliders by
  blitting onto the cached background, goal <= 30 ms for the 6R arm (Agg canvas here; an
  interactive backend adds copying the pixels to the screen);
- the viewer (viser in a headless Chromium with software WebGL): from typing a joint value
  into the page's slider field to the first rendered frame whose pixels show the moved arm
  (Python callback, scene update over the websocket and rendering included), goal <= 50 ms
  for the 6R arm with meshes (the UR5's URDF meshes). Each call is one such round trip,
  timed in the page (``performance.now()``, from the input event to the changed frame; the
  call's own overhead, e.g. reading the frame before the change, is not counted);
- the part of that latency before the rendering: from the input event to the viewer's
  flush of the scene update (the websocket message, the Python callback with forward
  kinematics and read-out, the scene nodes), timed on the system clock that the page and
  Python share. With software WebGL the frame itself takes hundreds of milliseconds for
  the UR5's meshes; a graphics card draws it in a few;
- the same slider to scene with ``Viewer(environment_map=False)`` (viser's lights alone):
  without a graphics card the environment map costs 40 to 60 % of the frame.

The browser and the viewer are started once (case setup) and closed at exit.
"""

from __future__ import annotations

import atexit
import queue
import threading
import time
from typing import Any

import matplotlib

matplotlib.use("Agg")

import numpy as np

from benchmarks._harness import Case
from robotik.models import irb1100
from robotik.parallel import DeltaRobot
from robotik.plotting import teach

Q = np.deg2rad([20.0, 25.0, -15.0, 30.0, 50.0, 0.0])
UR5_Q = np.deg2rad([0.0, -70.0, 90.0, -110.0, -90.0, 0.0])


class _Slider:
    """Alternate one slider between two values, so every call is a real change."""

    def __init__(self, move: Any, values: tuple[float, float]) -> None:
        self.move, self.values, self.k = move, values, 0

    def __call__(self) -> Any:
        self.k ^= 1
        return self.move(self.values[self.k])


def ur5_robot() -> Any:
    """``SerialRobot.from_urdf`` of example-robot-data's UR5 (tip ``tool0``, with meshes)."""
    from pathlib import Path

    from example_robot_data.robots_loader import ROBOTS, getModelPath

    from robotik.robots import SerialRobot

    loader = ROBOTS["ur5"]
    path = Path(getModelPath(loader.path)) / loader.path / loader.urdf_subpath
    return SerialRobot.from_urdf(str(path / loader.urdf_filename), tip_link="tool0")


class _BrowserSession:
    """A headless Chromium with a UR5 viewer page, opened on first use, closed at exit.

    Playwright's sync API runs in a thread of its own here, so that a benchmark run inside
    pytest (tests/test_benchmarks.py) does not collide with the browser tests' playwright
    in the main thread.
    """

    def __init__(self) -> None:
        self.thread: threading.Thread | None = None
        self.jobs: queue.Queue[Any] = queue.Queue()

    def _serve(self, ready: queue.Queue[Any]) -> None:
        from robotik.viewer import Viewer
        from robotik.viewer.browser import (
            launch_chromium,
            open_page,
            project,
            set_camera,
            slider_latency,
            slider_update_latency,
            wait_for_frames,
        )

        try:
            with launch_chromium() as browser, Viewer(ur5_robot(), q=UR5_Q,
                                                     verbose=False) as viewer:
                page = open_page(browser, viewer, width=800, height=600)
                set_camera(viewer, (1.2, 1.0, 0.9), (0.0, 0.1, 0.3))
                wait_for_frames(page)
                # pixels around the forearm: they change when the shoulder pan joint turns
                F = viewer.link_poses
                u, v = project(viewer, 0.5 * (F[3, :3, 3] + F[4, :3, 3]))[0]
                region = [int(u) - 60, int(v) - 60, 120, 120]
                ready.put(None)
                while (job := self.jobs.get()) is not None:
                    value, rendered, environment, answer = job
                    label = "shoulder_pan_joint (deg)"
                    try:
                        if viewer.environment_map != environment:
                            viewer.environment_map = environment
                            time.sleep(1.0)  # (the page loads or drops the map)
                            wait_for_frames(page)
                        answer.put(float((slider_latency(page, label, [value], region,
                                                         timeout=30.0) if rendered
                                          else slider_update_latency(
                                              page, viewer, label, [value], timeout=30.0))[0]))
                    except Exception as exc:  # to the caller waiting for the answer
                        answer.put(exc)
        except BaseException as exc:  # reported to the caller waiting for the page
            ready.put(exc)

    def start(self) -> None:
        if self.thread is not None:
            return
        ready: queue.Queue[Any] = queue.Queue()
        self.thread = threading.Thread(target=self._serve, args=(ready,), daemon=True)
        self.thread.start()
        atexit.register(self.close)
        error = ready.get()
        if error is not None:
            self.close()
            raise RuntimeError(f"the browser session did not start: {error}") from error

    def latency(self, value: float) -> float:
        """Slider input to the first frame that shows the change (s)."""
        return self._ask(value, True)

    def latency_without_environment(self, value: float) -> float:
        """The same with ``Viewer.environment_map`` False (viser's lights only) (s)."""
        return self._ask(value, True, environment=False)

    def update_latency(self, value: float) -> float:
        """Slider input to the viewer's scene update sent to the page (s)."""
        return self._ask(value, False)

    def _ask(self, value: float, rendered: bool, environment: bool = True) -> float:
        answer: queue.Queue[Any] = queue.Queue()
        self.jobs.put((value, rendered, environment, answer))
        ms = answer.get()
        if isinstance(ms, Exception):
            raise RuntimeError(f"the viewer page did not answer: {ms}") from ms
        if ms < 0:
            raise RuntimeError("the viewer page did not show the slider change")
        return ms / 1000.0

    def close(self) -> None:
        if self.thread is not None:
            self.jobs.put(None)
            self.thread.join(60.0)
            self.thread = None


BROWSER = _BrowserSession()


def make_cases(quick: bool) -> list[Case]:
    arm = teach(irb1100(), Q)
    delta = teach(DeltaRobot(0.2, 0.05, 0.3, 0.8))
    arm_move = _Slider(arm.sliders[1].set_val, (25.0, 35.0))
    delta_move = _Slider(delta.sliders[0].set_val, (20.0, -20.0))
    ur5_move = _Slider(BROWSER.latency, (5.0, -5.0))
    ur5_plain = _Slider(BROWSER.latency_without_environment, (15.0, -15.0))
    # (other values than the row above: every call is a change, whichever row ran last)
    ur5_update = _Slider(BROWSER.update_latency, (10.0, -10.0))
    return [
        Case("teach: slider to redraw, IRB 1100 (6R)", robotik=arm_move, max_seconds=0.030,
             setup=arm.figure.canvas.draw, note="blitted, Agg canvas"),
        Case("teach: slider to redraw, Delta robot", robotik=delta_move, max_seconds=0.030,
             setup=delta.figure.canvas.draw, note="legs by IK"),
        Case("viewer: slider to scene in the browser, UR5 with meshes", robotik=ur5_move,
             max_seconds=0.050, setup=BROWSER.start, self_timed=True,
             note="headless Chromium, software WebGL"),
        Case("viewer: slider to scene update sent, UR5 with meshes", robotik=ur5_update,
             max_seconds=0.050, setup=BROWSER.start, self_timed=True,
             note="input event to the viewer's flush; the frame rendering follows"),
        # last: the page drops the map once (loading it again costs seconds of software WebGL)
        Case("viewer: slider to scene in the browser, UR5 with meshes, no environment map",
             robotik=ur5_plain, max_seconds=0.050, setup=BROWSER.start, self_timed=True,
             note="Viewer(environment_map=False)"),
    ]
