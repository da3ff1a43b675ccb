"""Checks the graders share (on top of the assertion helpers of :mod:`robotik.testing`)."""

from __future__ import annotations

from typing import Any

from robotik._testing import answer_array

__all__ = ["check_one_answer"]


def check_one_answer(answer: Any, name: str, shape: tuple[int, ...]) -> None:
    """Fail when ``answer`` is a stack of answers of ``shape`` where one is asked for.

    The helpers of :mod:`robotik.testing` compare a batch of answers with one expected item
    (the expected one broadcasts), so a (1, 4, 4) array, or two copies of the right
    quaternion, would pass for "the 4x4 transform". Other shapes are left to the helpers,
    whose messages name the column vector or the transpose. The answer itself is not
    converted: pass it on unchanged (its dtype feeds the float32 hint).

    Examples
    --------
    >>> import numpy as np
    >>> check_one_answer(np.eye(4), "the answer of transform_from", (4, 4))
    >>> check_one_answer(np.eye(4)[None], "the answer of transform_from", (4, 4))
    Traceback (most recent call last):
    ...
    AssertionError: the answer of transform_from should have shape (4, 4), got shape
    (1, 4, 4): a stack of 1 answer(s) of shape (4, 4) where one is asked for
    """
    arr = answer_array(answer, name, str(shape))
    lead = arr.ndim - len(shape)
    if lead > 0 and arr.shape[lead:] == shape:
        count = arr.size // max(1, int(arr[(0,) * lead].size))
        raise AssertionError(f"{name} should have shape {shape}, got shape {arr.shape}: a "
                             f"stack of {count} answer(s) of shape {shape} where one is "
                             "asked for")
