"""``python -m robotik exercises ...`` end to end in a temporary folder.

One real ``python -m robotik exercises check`` subprocess (it runs the graders with pytest
in a further subprocess, as a student's shell would); the other commands run through the
same ``main`` in this process, which keeps the test to a few seconds.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from robotik.__main__ import main
from robotik.exercises import CHAPTERS, get_chapter


def test_list_names_every_chapter_and_exercise(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["exercises", "list"]) == 0
    out = capsys.readouterr().out
    for chapter in CHAPTERS.values():
        assert chapter.name in out
        for name, _ in chapter.exercises():
            assert name in out


def test_start_check_and_variant(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                 monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    # a student starts three chapters (one with a seed): one done, one wrong, one untouched
    assert main(["exercises", "start", "kalman", "work", "--seed", "11"]) == 0
    assert main(["exercises", "start", "rotations", "work"]) == 0
    assert main(["exercises", "start", "dh", "work"]) == 0
    assert "Started dh in work" in capsys.readouterr().out
    work = tmp_path / "work"
    assert json.loads((work / "kalman" / "exercise.json").read_text()) == {
        "chapter": "kalman", "seed": 11}
    readme = (work / "kalman" / "README.md").read_text(encoding="utf-8")
    assert "Prädiktion" in readme and "seed 11" in readme
    shutil.copy(get_chapter("kalman").solution_path(), work / "kalman" / "kalman.py")
    task = work / "rotations" / "rotations.py"
    task.write_text(get_chapter("rotations").solution_path().read_text().replace(
        "np.column_stack([x1, y1, z1])", "np.vstack([x1, y1, z1])"))

    env = dict(os.environ, MPLBACKEND="Agg")
    proc = subprocess.run([sys.executable, "-m", "robotik", "exercises", "check", "work"],
                          cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300,
                          check=False)
    assert proc.returncode == 1, proc.stdout + proc.stderr
    out = proc.stdout
    assert "kalman (seed 11): 3 of 3 checks pass" in out
    assert "rotations (printed task): 4 of 5 checks pass" in out
    assert "FAIL  ex1_rotation_from_axes" in out
    assert "likely mistake: R is the transpose" in out
    assert "dh (printed task): 0 of 3 checks pass" in out
    assert "NotImplementedError: your turn: exercise 1, dh_transform" in out
    assert "7 of 11 checks pass" in out

    # starting again does not overwrite the work
    assert main(["exercises", "start", "rotations", "work"]) == 1
    assert "exists already" in capsys.readouterr().out
    assert "vstack" in task.read_text()

    assert main(["exercises", "variant", "kalman", "--seed", "11"]) == 0
    out = capsys.readouterr().out
    assert "Data of the chapter 'kalman' (seed 11):" in out
    assert f"dt = {get_chapter('kalman').make_variant(11)['dt']!r}" in out


def test_check_of_an_empty_folder_explains(tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["exercises", "check", str(tmp_path)]) == 2
    out = capsys.readouterr().out
    assert "no exercise folder" in out and "exercises start" in out


def test_tour_is_still_the_other_command(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([]) == 0
    out = capsys.readouterr().out
    assert "tour" in out and "exercises" in out
