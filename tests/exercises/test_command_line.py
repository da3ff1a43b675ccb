"""``python -m robotik exercises ...`` end to end in a temporary folder."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

from robotik.exercises import CHAPTERS, get_chapter


def run(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.run([sys.executable, "-m", "robotik", "exercises", *args], cwd=cwd,
                          env=env, capture_output=True, text=True, timeout=300, check=False)


def test_list_names_every_chapter_and_exercise(tmp_path: Path) -> None:
    proc = run("list", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    for chapter in CHAPTERS.values():
        assert chapter.name in proc.stdout
        for name, _ in chapter.exercises():
            assert name in proc.stdout


def test_start_check_and_variant(tmp_path: Path) -> None:
    # a student starts two chapters, one with a seed, and has done only one of them
    assert run("start", "kalman", "work", "--seed", "11", cwd=tmp_path).returncode == 0
    proc = run("start", "rotations", "work", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    work = tmp_path / "work"
    assert json.loads((work / "kalman" / "exercise.json").read_text()) == {
        "chapter": "kalman", "seed": 11}
    readme = (work / "kalman" / "README.md").read_text()
    assert "Prädiktion" in readme and "seed 11" in readme
    shutil.copy(get_chapter("kalman").solution_path(), work / "kalman" / "kalman.py")

    proc = run("check", "work", cwd=tmp_path)
    assert proc.returncode == 1
    assert "kalman (seed 11): 3 of 3 checks pass" in proc.stdout
    assert "rotations (printed task): 0 of 5 checks pass" in proc.stdout
    assert "NotImplementedError: your turn: exercise 1, rotation_from_axes" in proc.stdout
    assert "3 of 8 checks pass" in proc.stdout

    # a wrong answer: the feedback names the mistake
    task = work / "rotations" / "rotations.py"
    task.write_text(get_chapter("rotations").solution_path().read_text().replace(
        "np.column_stack([x1, y1, z1])", "np.vstack([x1, y1, z1])"))
    proc = run("check", str(work / "rotations"), cwd=tmp_path)
    assert proc.returncode == 1
    assert "4 of 5 checks pass" in proc.stdout
    assert "FAIL  ex1_rotation_from_axes" in proc.stdout
    assert "likely mistake: R is the transpose" in proc.stdout

    # starting again does not overwrite the work
    proc = run("start", "rotations", "work", cwd=tmp_path)
    assert proc.returncode == 1 and "exists already" in proc.stdout
    assert "vstack" in task.read_text()

    proc = run("variant", "kalman", "--seed", "11", cwd=tmp_path)
    assert proc.returncode == 0
    assert "Data of the chapter 'kalman' (seed 11):" in proc.stdout
    assert str(get_chapter("kalman").make_variant(11)["dt"]) in proc.stdout


def test_check_of_an_empty_folder_explains(tmp_path: Path) -> None:
    proc = run("check", cwd=tmp_path)
    assert proc.returncode == 2
    assert "no exercise folder" in proc.stdout and "exercises start" in proc.stdout
