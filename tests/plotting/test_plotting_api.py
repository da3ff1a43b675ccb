"""The public API of robotik.plotting, and that the core never imports matplotlib."""

from __future__ import annotations

import ast
import inspect
import pathlib
import subprocess
import sys
import textwrap

import robotik.plotting as rp


def test_all_is_sorted_unique_and_resolves() -> None:
    names = rp.__all__
    assert len(names) == len(set(names))
    assert names == sorted(names)
    for name in names:
        assert getattr(rp, name) is not None


def test_every_public_function_has_ax_and_a_docstring_example() -> None:
    for name in rp.__all__:
        obj = getattr(rp, name)
        assert inspect.isclass(obj) or (obj.__doc__ and ">>>" in obj.__doc__), name
        if inspect.isfunction(obj) and name.startswith(("plot_", "animate_")):
            params = inspect.signature(obj).parameters
            if name != "plot_configurations":  # makes its own figure grid
                assert "ax" in params and params["ax"].kind is inspect.Parameter.KEYWORD_ONLY


def test_plotting_never_calls_show() -> None:
    # no call of any ``*.show()`` in the code (docstrings may mention plt.show())
    src = pathlib.Path(rp.__file__).parent
    for path in src.glob("*.py"):
        tree = ast.parse(path.read_text())
        calls = [node for node in ast.walk(tree) if isinstance(node, ast.Call)
                 and isinstance(node.func, ast.Attribute) and node.func.attr == "show"]
        assert not calls, path.name


def test_core_imports_without_matplotlib() -> None:
    # every subpackage except plotting (and the tour, which imports plotting lazily)
    code = textwrap.dedent("""
        import importlib, pkgutil, sys
        import robotik
        for info in pkgutil.iter_modules(robotik.__path__):
            if info.name in ("plotting", "tour", "__main__") or info.name.startswith("_"):
                continue
            if info.name in ("interop", "symbolic", "viewer"):
                continue  # optional extras (Pinocchio, sympy; the viewer builds on plotting)
            importlib.import_module("robotik." + info.name)
        bad = sorted(m for m in sys.modules if m.split(".")[0] == "matplotlib")
        print("matplotlib" if bad else "clean")
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=False, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    assert out.stdout.strip().splitlines()[-1] == "clean", out.stdout + out.stderr


def _records_with_ax(ax2d, ax3d):
    """(record, the axes it must name) for every function that returns one artists record."""
    import numpy as np

    from robotik.mobile import PRM, RRT, OccupancyGrid, bug2
    from robotik.models import planar
    from robotik.parallel import DeltaRobot

    arm = planar([1.0, 0.5])
    grid = OccupancyGrid.from_ascii("......\n..#...\n......")
    prm = PRM(grid, 15, rng=np.random.default_rng(0))
    rrt = RRT(OccupancyGrid(np.zeros((8, 8), bool)), None, step=1.0, max_iterations=200,
              goal_tolerance=1.0, rng=np.random.default_rng(0))
    rrt.plan([1.0, 1.0, 0.0], [6.0, 6.0, 0.0])
    delta = DeltaRobot(0.2, 0.05, 0.3, 0.8)
    calls3 = {
        "plot_frame": lambda ax: rp.plot_frame(np.eye(4), ax=ax),
        "plot_rotation": lambda ax: rp.plot_rotation(np.eye(3), ax=ax),
        "plot_robot": lambda ax: rp.plot_robot(arm, [0.1, 0.2], ax=ax),
        "plot_workspace": lambda ax: rp.plot_workspace(arm, samples=20, rng=0, ax=ax),
        "plot_ellipsoid": lambda ax: rp.plot_ellipsoid(np.zeros(3), np.eye(3), ax=ax),
        "plot_parallel": lambda ax: rp.plot_parallel(delta, [0.0, 0.0, -0.7], ax=ax),
    }
    calls2 = {
        "plot_covariance_ellipse": lambda ax: rp.plot_covariance_ellipse(np.zeros(2),
                                                                        np.eye(2), ax=ax),
        "plot_grid": lambda ax: rp.plot_grid(grid, ax=ax),
        "plot_roadmap": lambda ax: rp.plot_roadmap(prm, ax=ax),
        "plot_tree": lambda ax: rp.plot_tree(rrt, ax=ax),
        "plot_bug_trace": lambda ax: rp.plot_bug_trace(bug2(grid, (1, 0), (1, 5)), grid=grid,
                                                       ax=ax),
        "plot_workspace xy": lambda ax: rp.plot_workspace(arm, samples=20, rng=0,
                                                          projection="xy", ax=ax),
        "animate_robot": lambda ax: rp.animate_robot(arm, np.zeros((2, 2)), ax=ax),
        "animate_vehicle": lambda ax: rp.animate_vehicle(np.zeros((2, 3)), ax=ax),
        "plot_vehicle": lambda ax: rp.plot_vehicle(np.zeros(3), ax=ax),
    }
    calls3["animate_robot"] = calls2.pop("animate_robot")
    for name, call in calls3.items():
        yield name, call(None), None
        yield name, call(ax3d), ax3d
    for name, call in calls2.items():
        yield name, call(None), None
        yield name, call(ax2d), ax2d


def test_every_record_names_its_axes() -> None:
    # notebook users continue drawing on the same axes: rp.plot_frame(T).ax.plot(...)
    import matplotlib.pyplot as plt
    from matplotlib.axes import Axes

    fig = plt.figure()
    ax2d, ax3d = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2, projection="3d")
    seen = set()
    for name, record, given in _records_with_ax(ax2d, ax3d):
        seen.add(name.split()[0])
        if hasattr(record, "show_frame"):
            record.show_frame(0)  # an animation: rendered once, so no deletion warning
        assert isinstance(record.ax, Axes), name
        if given is not None:
            assert record.ax is given, name
        else:
            assert record.ax not in (ax2d, ax3d), name
    returns_record = {n for n in rp.__all__ if n.startswith(("plot_", "animate_"))}
    # the rest return a figure with its axes (grids of panels)
    assert returns_record - seen == {"plot_configurations", "plot_trajectory", "plot_filter",
                                     "plot_drive_report", "plot_tracking"}


def test_gallery_has_one_figure_script_per_function() -> None:
    # docs/gallery.md: a section, an image and the script for every plot_/animate_ function
    import re

    root = pathlib.Path(__file__).resolve().parents[2]
    gallery = (root / "docs" / "gallery.md").read_text()
    figures = root / "examples" / "figures"
    functions = [n for n in rp.__all__ if n.startswith(("plot_", "animate_"))]
    for name in functions:
        stem = "fig_plotting_" + name.removeprefix("plot_")
        assert (figures / f"{stem}.py").is_file(), stem
        assert f"### `{name}`" in gallery, name
        assert f"(_generated/{stem}.png)" in gallery, stem
        assert f"../examples/figures/{stem}.py" in gallery, stem
    # and nothing in the gallery points at a script that does not exist
    for stem in re.findall(r"_generated/(fig_plotting_\w+)\.png", gallery):
        assert (figures / f"{stem}.py").is_file(), stem
