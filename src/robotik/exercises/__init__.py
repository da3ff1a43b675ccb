"""Graded exercises for every chapter of the course, with variants per student.

Each chapter (``rotations``, ``transforms``, ``dh``, ``ik``, ``jacobians``, ``dynamics``,
``parallel``, ``kalman``, ``mobile``) is a package ``robotik.exercises.<chapter>`` holding

- ``task/<chapter>.py``: the exercises, as functions whose body is "your turn";
- ``solution/<chapter>.py``: the reference solution (it ships with robotik, so a student
  can look it up after trying: the exercises are for practice, not for exams);
- ``grade_<chapter>.py``: the grading tests (pytest, with the helpers of
  :mod:`robotik.testing`), which compute the expected answers with robotik;
- ``variant.py``: the chapter's data (DH parameters, poses, maps, noise levels) from a
  seed, so every student can get different numbers.

From the command line::

    python -m robotik exercises list
    python -m robotik exercises start rotations work/ --seed 17
    python -m robotik exercises check work/
    python -m robotik exercises variant rotations --seed 17

Examples
--------
>>> from robotik.exercises import CHAPTERS
>>> list(CHAPTERS)[:3]
['rotations', 'transforms', 'dh']
"""

from ._catalog import CHAPTERS, Chapter, get_chapter
from ._cli import add_command, run_command
from ._workspace import check, find_chapter_folders, format_variant, list_chapters, start

__all__ = ["CHAPTERS", "Chapter", "add_command", "check", "find_chapter_folders",
           "format_variant", "get_chapter", "list_chapters", "run_command", "start"]
