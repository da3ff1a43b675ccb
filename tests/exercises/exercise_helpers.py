"""Helpers shared by the graders' edge tests: a student module made from the reference
solution with some functions replaced, and one grader test run on a variant."""

from __future__ import annotations

import importlib
from collections.abc import Callable
from types import ModuleType
from typing import Any

from robotik.exercises import get_chapter


def student_with(chapter: str, **functions: Callable[..., Any]) -> ModuleType:
    """The reference solution with some functions replaced."""
    solution = importlib.import_module(f"robotik.exercises.{chapter}.solution.{chapter}")
    student = ModuleType(f"student_{chapter}")
    student.__dict__.update({k: v for k, v in vars(solution).items() if not k.startswith("__")})
    student.__dict__.update(functions)
    return student


def grade(chapter: str, test: str, student: ModuleType, seed: int | None) -> None:
    """Run the grader test ``test`` of ``chapter`` on ``student`` with the variant of ``seed``."""
    grader = importlib.import_module(get_chapter(chapter).grader)
    getattr(grader, test)(student, get_chapter(chapter).make_variant(seed))
