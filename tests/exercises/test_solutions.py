"""Every reference solution passes its grader, for the printed task and for variants."""

from __future__ import annotations

import importlib
import inspect
from types import ModuleType
from typing import Any

import pytest

from robotik.exercises import CHAPTERS, get_chapter

SEEDS = [None, 0, 7, 2024]


def grader_tests(name: str) -> list[Any]:
    module = importlib.import_module(get_chapter(name).grader)
    return [f for n, f in inspect.getmembers(module, inspect.isfunction)
            if n.startswith("test_")]


def solution(name: str) -> ModuleType:
    return importlib.import_module(f"robotik.exercises.{name}.solution.{name}")


def test_every_chapter_has_at_least_three_exercises() -> None:
    assert len(CHAPTERS) == 9
    for chapter in CHAPTERS.values():
        # the graders' tests are named test_exN_...: at least exercises 1, 2 and 3
        numbers = {f.__name__.split("_")[1] for f in grader_tests(chapter.name)}
        assert {"ex1", "ex2", "ex3"} <= numbers, (chapter.name, numbers)
        assert len(chapter.exercises()) >= 2, chapter.name


def test_task_and_solution_define_the_same_functions() -> None:
    for name in CHAPTERS:
        task = importlib.import_module(f"robotik.exercises.{name}.task.{name}")
        assert task.__all__ == solution(name).__all__
        for fn in task.__all__:
            assert (inspect.signature(getattr(task, fn))
                    == inspect.signature(getattr(solution(name), fn)))
            with pytest.raises(NotImplementedError, match="your turn"):
                getattr(task, fn)(*[None] * len(inspect.signature(getattr(task, fn)).parameters))


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("name", list(CHAPTERS))
def test_solution_passes_its_grader(name: str, seed: int | None) -> None:
    variant = get_chapter(name).make_variant(seed)
    for test in grader_tests(name):
        test(solution(name), variant)


@pytest.mark.parametrize("name", list(CHAPTERS))
def test_variants_differ_and_repeat(name: str) -> None:
    chapter = get_chapter(name)
    assert chapter.make_variant(5) == chapter.make_variant(5)
    assert chapter.make_variant(5) != chapter.make_variant(6)
    assert chapter.make_variant(None) != chapter.make_variant(5)


def test_copied_numbers_fail_for_another_seed() -> None:
    # an answer hard-coded for one student's data fails the grader of another's
    mine = get_chapter("transforms").make_variant(1)
    from robotik.exercises.transforms import grade_transforms
    from robotik.exercises.transforms.solution import transforms as sol

    T_0_1, T_1_2 = grade_transforms._poses(mine)
    copied = sol.point_in_frame_0(T_0_1, T_1_2, mine["r_2"])
    cheat = ModuleType("cheat")
    cheat.point_in_frame_0 = lambda *args: copied  # type: ignore[attr-defined]
    grade_transforms.test_ex3_point_in_frame_0(cheat, mine)
    with pytest.raises(AssertionError, match="r_0"):
        grade_transforms.test_ex3_point_in_frame_0(cheat, get_chapter("transforms")
                                                   .make_variant(2))
