"""Helpers of the viewer tests: the UR5 URDF of example-robot-data and a headless Chromium.

The browser is Debian's chromium-headless-shell (or chromium), started once per module by
robotik.viewer.browser. If it is not installed the browser tests fail (they are never
skipped): `.ci/run` installs it.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from example_robot_data.robots_loader import ROBOTS, getModelPath


def ur5_urdf_path() -> str:
    """example-robot-data's UR5 URDF (its meshes are found through package:// paths)."""
    loader = ROBOTS["ur5"]
    path = Path(getModelPath(loader.path)) / loader.path / loader.urdf_subpath
    return str(path / loader.urdf_filename)


@pytest.fixture(scope="module")
def browser():
    """A headless Chromium (playwright BrowserContext) recording every requested URL."""
    from robotik.viewer.browser import find_chromium, launch_chromium

    try:
        executable = find_chromium()
    except FileNotFoundError as exc:
        pytest.fail(f"The browser tests need Chromium: {exc}", pytrace=False)
    with launch_chromium(executable=executable) as context:
        context.requested = []  # every URL any page of this browser asked for
        context.on("request", lambda request: context.requested.append(request.url))
        yield context
