"""Headless Chromium for the viewer: screenshots, pixels, slider input and latency.

The browser tests, the docs screenshots (``tools/viewer_screenshots.py``) and the
benchmark drive the viewer page through this module, with the Python ``playwright``
package (test extra) and a Chromium from the operating system (Debian:
``apt-get install chromium-headless-shell`` or ``chromium``), launched through
``executable_path`` so that nothing is downloaded. WebGL runs on SwiftShader (software).

Examples
--------
>>> from robotik.viewer.browser import CHROMIUM_ARGS
>>> "--use-angle=swiftshader" in CHROMIUM_ARGS
True
"""

from robotik.viewer._browser import (
    CHROMIUM_ARGS,
    CHROMIUM_CANDIDATES,
    canvas_pixels,
    find_chromium,
    launch_chromium,
    open_page,
    project,
    screenshot,
    set_camera,
    set_slider,
    slider_latency,
    slider_update_latency,
    wait_for_frames,
)

__all__ = [
    "CHROMIUM_ARGS",
    "CHROMIUM_CANDIDATES",
    "canvas_pixels",
    "find_chromium",
    "launch_chromium",
    "open_page",
    "project",
    "screenshot",
    "set_camera",
    "set_slider",
    "slider_latency",
    "slider_update_latency",
    "wait_for_frames",
]
