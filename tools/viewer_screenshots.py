"""Regenerate the screenshots of docs/viewer.md with a headless Chromium.

Run: python tools/viewer_screenshots.py [--out docs/_static/viewer]

Each picture is the real viewer page (robotik.viewer, served on 127.0.0.1) rendered by the
same browser helpers the browser tests use (robotik.viewer.browser): Debian's
chromium-headless-shell (or chromium) with software WebGL, driven by playwright. The PNGs
are committed, so building the docs needs no browser; rerun this script when the viewer's
look changes.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from robotik.mobile import RRT, load_map
from robotik.models import irb1100
from robotik.parallel import DeltaRobot, StewartPlatform
from robotik.robots import SerialRobot
from robotik.viewer import MapScene, Viewer
from robotik.viewer.browser import launch_chromium, open_page, set_camera, wait_for_frames

ROOT = Path(__file__).resolve().parent.parent


def ur5_urdf() -> str:
    """The UR5 URDF file shipped by example-robot-data (meshes next to it)."""
    from example_robot_data.robots_loader import ROBOTS, getModelPath

    loader = ROBOTS["ur5"]
    path = Path(getModelPath(loader.path)) / loader.path / loader.urdf_subpath
    return str(path / loader.urdf_filename)


def scenes() -> list[tuple[str, object, np.ndarray | None, tuple, tuple]]:
    """(file name, robot or scene, q, camera position, camera target) of each picture."""
    grid = load_map("maze")
    rrt = RRT(grid, None, step=1.0, max_iterations=3000, goal_tolerance=0.5,
              rng=np.random.default_rng(2), goal_bias=0.1)
    path = rrt.plan([1.0, 1.0, 0.0], [19.0, 13.0, 0.0])
    heading = np.arctan2(*np.diff(path.points, axis=0).T[::-1])
    poses = np.column_stack([path.points, np.append(heading, heading[-1])])
    stewart = StewartPlatform.hexagonal(0.5, 0.3, np.deg2rad(20), np.deg2rad(20),
                                        leg_range=(0.4, 0.9))
    return [
        ("irb1100.png", irb1100(), np.deg2rad([20, 25, -15, 30, 50, 0]),
         (1.1, -1.3, 0.9), (0.15, 0.0, 0.4)),
        ("ur5_meshes.png", SerialRobot.from_urdf(ur5_urdf(), tip_link="tool0"),
         np.deg2rad([0, -70, 90, -110, -90, 0]), (1.2, 1.0, 0.9), (0.0, 0.1, 0.3)),
        ("delta.png", DeltaRobot(0.2, 0.05, 0.3, 0.8), np.array([0.05, -0.02, -0.7]),
         (1.4, -1.6, 0.2), (0.0, 0.0, -0.4)),
        ("stewart.png", stewart, np.array([0.03, 0.0, 0.56, 0.05, -0.04, 0.2]),
         (1.3, -1.5, 1.2), (0.0, 0.0, 0.35)),
        ("mobile_rrt.png", MapScene(grid, tree=rrt, path=path, poses=poses),
         poses[len(poses) // 2], (10.0, -6.0, 16.0), (10.0, 7.5, 0.0)),
    ]


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "_static" / "viewer")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    with launch_chromium() as browser:
        for name, robot, q, eye, target in scenes():
            with Viewer(robot, q=q, verbose=False) as viewer:
                page = open_page(browser, viewer, width=1000, height=620)
                set_camera(viewer, eye, target)
                wait_for_frames(page)
                page.screenshot(path=str(args.out / name))
                page.close()
            print("wrote", args.out / name)


if __name__ == "__main__":
    main()
