"""The chapters of the exercise collection and where their files live in the package."""

from __future__ import annotations

import importlib
import json
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["CHAPTERS", "Chapter", "check_seed", "get_chapter", "read_seed"]


@dataclass(frozen=True)
class Chapter:
    """One chapter of the exercise collection.

    Attributes
    ----------
    name : str
        Short name used on the command line (``"rotations"``); also the package
        ``robotik.exercises.<name>`` and the student's file ``<name>.py``.
    title : str
        Chapter title (the lecture's chapter).
    """

    name: str
    title: str

    @property
    def package(self) -> str:
        """The chapter's package, ``robotik.exercises.<name>``."""
        return f"robotik.exercises.{self.name}"

    @property
    def grader(self) -> str:
        """The module with the grading tests (pytest, ``grade_<name>.py``)."""
        return f"{self.package}.grade_{self.name}"

    @property
    def filename(self) -> str:
        """The student's file, ``<name>.py``."""
        return f"{self.name}.py"

    def task_path(self) -> Path:
        """The task file (empty "your turn" functions) inside the installed package."""
        return Path(str(resources.files(self.package).joinpath("task").joinpath(self.filename)))

    def solution_path(self) -> Path:
        """The reference solution inside the installed package."""
        return Path(str(resources.files(self.package).joinpath("solution").joinpath(self.filename)))

    def make_variant(self, seed: int | None) -> dict[str, Any]:
        """The chapter's data for ``seed`` (None: the data of the printed task).

        Raises
        ------
        ValueError
            For a seed that is not None or an integer >= 0 (numpy's generators take no
            negative seeds).

        Examples
        --------
        >>> get_chapter("dh").make_variant(3) == get_chapter("dh").make_variant(3)
        True
        >>> get_chapter("dh").make_variant(-1)
        Traceback (most recent call last):
        ...
        ValueError: Expected seed None or an integer >= 0, got -1
        """
        check_seed(seed)
        module = importlib.import_module(f"{self.package}.variant")
        data: dict[str, Any] = module.make_variant(seed)
        return data

    def exercises(self) -> list[tuple[str, str]]:
        """(function name, docstring summary) of each "your turn" function of the task.

        The summary is the docstring's first paragraph on one line (a summary may wrap).

        Examples
        --------
        >>> get_chapter("parallel").exercises()[2][1][-24:]
        'three arms can reach it.'
        """
        module = importlib.import_module(f"{self.package}.task.{self.name}")
        # in the order of the file (exercise 1 first), not the sorted __all__
        names = [n for n in vars(module) if n in module.__all__]
        return [(n, _summary(getattr(module, n).__doc__)) for n in names]


def _summary(doc: str | None) -> str:
    """The first paragraph of a docstring, its lines joined by single spaces."""
    paragraph = (doc or "").strip().split("\n\n", 1)[0]
    return " ".join(line.strip() for line in paragraph.splitlines())


CHAPTERS: dict[str, Chapter] = {
    c.name: c for c in (
        Chapter("rotations", "Rotations: matrices, Euler angles, axis-angle, quaternions"),
        Chapter("transforms", "Homogeneous transforms"),
        Chapter("dh", "Denavit-Hartenberg parameters and forward kinematics"),
        Chapter("ik", "Inverse kinematics"),
        Chapter("jacobians", "Velocities, Jacobians and singularities"),
        Chapter("dynamics", "Robot dynamics"),
        Chapter("parallel", "Parallel robots"),
        Chapter("kalman", "Kalman filter"),
        Chapter("mobile", "Mobile robots"),
    )
}


def check_seed(seed: Any) -> None:
    """Raise ValueError unless ``seed`` is None or an integer >= 0 (not a bool)."""
    if seed is None:
        return
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValueError(f"Expected seed None or an integer >= 0, got {seed!r}")


def get_chapter(name: str) -> Chapter:
    """The chapter called ``name``.

    Raises
    ------
    ValueError
        For an unknown name (the message lists the chapters).

    Examples
    --------
    >>> get_chapter("ik").title
    'Inverse kinematics'
    """
    try:
        return CHAPTERS[name]
    except KeyError:
        raise ValueError(f"Expected a chapter name, one of {', '.join(CHAPTERS)}; "
                         f"got {name!r}") from None


def read_seed(folder: Path) -> int | None:
    """The variant seed recorded in ``folder/exercise.json`` (None: the printed task)."""
    info = folder / "exercise.json"
    if not info.exists():
        return None
    seed = json.loads(info.read_text()).get("seed")
    return None if seed is None else int(seed)
