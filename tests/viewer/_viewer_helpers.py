"""Helpers of the viewer tests."""

from __future__ import annotations

from pathlib import Path

from example_robot_data.robots_loader import ROBOTS, getModelPath


def ur5_urdf_path() -> str:
    """example-robot-data's UR5 URDF (its meshes are found through package:// paths)."""
    loader = ROBOTS["ur5"]
    path = Path(getModelPath(loader.path)) / loader.path / loader.urdf_subpath
    return str(path / loader.urdf_filename)
