"""The guided tour through the formula sheet (``python -m robotik tour``).

Each chapter lives in its own module ``robotik.tour._<name>`` with a function
``run(ctx: TourContext) -> None`` that prints readable tables via ``ctx.print`` and, when
``ctx.plots_dir`` is set, saves its figures with ``ctx.save_figure(fig, name)``.
"""

import importlib as _importlib
import time as _time
from collections.abc import Callable as _Callable
from dataclasses import dataclass as _dataclass
from dataclasses import field as _field
from pathlib import Path as _Path
from typing import Any as _Any
from typing import TextIO as _TextIO

__all__ = ["CHAPTERS", "TourContext", "run_tour"]

#: chapter name -> (module, one-line description); the order is the sheet's.
CHAPTERS: dict[str, tuple[str, str]] = {
    "rotations": ("robotik.tour._rotations", "rotations, Euler angles, axis-angle, quaternions"),
    "transforms": ("robotik.tour._transforms", "homogeneous transforms"),
    "dh": ("robotik.tour._dh", "Denavit-Hartenberg table and forward kinematics (IRB 1100)"),
    "ik": ("robotik.tour._ik", "inverse kinematics: the 8 configurations of one pose"),
    "jacobians": ("robotik.tour._jacobians", "Jacobian and singularities along a path"),
    "dynamics": ("robotik.tour._dynamics", "gravity and inverse-dynamics torques"),
    "motion": ("robotik.tour._motion", "trajectories, drive sizing and compensated control"),
    "parallel": ("robotik.tour._parallel", "Delta robot and Stewart platform"),
    "kalman": ("robotik.tour._kalman", "Kalman filter on a noisy track"),
    "mobile": ("robotik.tour._mobile", "path planning on a built-in map"),
}


@_dataclass
class TourContext:
    """What a chapter gets: where to print and where (if anywhere) to save figures."""

    stream: _TextIO
    plots_dir: _Path | None = None
    saved: list[_Path] = _field(default_factory=list)

    def print(self, *args: _Any) -> None:
        """Print to the tour's output stream."""
        print(*args, file=self.stream)

    def heading(self, title: str) -> None:
        """Print a chapter or section heading."""
        self.print()
        self.print(title)
        self.print("=" * len(title))

    def save_figure(self, fig: _Any, name: str) -> _Path | None:
        """Save a matplotlib figure as ``<plots_dir>/<name>.png`` (if plots are wanted)."""
        if self.plots_dir is None:
            return None
        self.plots_dir.mkdir(parents=True, exist_ok=True)
        path = self.plots_dir / f"{name}.png"
        fig.savefig(path, dpi=100)
        import matplotlib.pyplot as plt

        plt.close(fig)
        self.saved.append(path)
        self.print(f"  [figure saved: {path}]")
        return path


def _chapter_runner(name: str) -> _Callable[[TourContext], None]:
    """The ``run`` function of chapter ``name``."""
    module_name, _ = CHAPTERS[name]
    module = _importlib.import_module(module_name)
    run: _Callable[[TourContext], None] = module.run
    return run


def run_tour(stream: _TextIO, *, chapters: list[str] | None = None,
             plots_dir: _Path | None = None) -> TourContext:
    """Run the given chapters (all by default) and return the context."""
    if plots_dir is not None:
        import matplotlib

        matplotlib.use("Agg")
    ctx = TourContext(stream=stream, plots_dir=plots_dir)
    names = list(CHAPTERS) if not chapters else chapters
    for name in names:
        if name not in CHAPTERS:
            raise ValueError(f"Unknown chapter {name!r}; expected one of {', '.join(CHAPTERS)}")
    start = _time.perf_counter()
    for name in names:
        _chapter_runner(name)(ctx)
    ctx.print()
    ctx.print(f"Tour finished in {_time.perf_counter() - start:.1f} s.")
    return ctx
