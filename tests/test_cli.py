"""The command line: ``python -m robotik tour`` and its options."""

from __future__ import annotations

import io
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import robotik
from robotik.__main__ import main
from robotik.tour import CHAPTERS, run_tour


def run_cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "robotik", *args], capture_output=True,
                          text=True, timeout=300, check=False, cwd=cwd,
                          env={"MPLBACKEND": "Agg", "PATH": "/usr/bin:/bin"})


def test_version() -> None:
    proc = run_cli("--version")
    assert proc.returncode == 0
    assert proc.stdout.strip() == f"robotik {robotik.__version__}"


def test_help_lists_every_chapter() -> None:
    proc = run_cli("tour", "--help")
    assert proc.returncode == 0
    for name in CHAPTERS:
        assert name in proc.stdout
    assert "--plots" in proc.stdout and "--chapter" in proc.stdout


def test_no_command_prints_help() -> None:
    proc = run_cli()
    assert proc.returncode == 0
    assert "tour" in proc.stdout


def test_unknown_chapter_is_an_error() -> None:
    proc = run_cli("tour", "--chapter", "nonsense")
    assert proc.returncode == 2
    assert "invalid choice" in proc.stderr


def test_whole_tour_prints_every_chapter_and_saves_figures(tmp_path: Path) -> None:
    stream = io.StringIO()
    ctx = run_tour(stream, plots_dir=tmp_path / "plots")
    text = stream.getvalue()
    for heading in ("Rotations", "Denavit-Hartenberg", "Inverse kinematics",
                    "Velocity kinematics", "Kalman", "Tour finished"):
        assert heading in text, heading
    assert "cfx" in text and "confdata" in text        # the 8 IK configurations
    pngs = sorted((tmp_path / "plots").glob("*.png"))
    assert len(pngs) >= 5
    assert sorted(ctx.saved) == pngs
    for png in pngs:
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("name", list(CHAPTERS))
def test_each_chapter_runs_alone(name: str) -> None:
    stream = io.StringIO()
    run_tour(stream, chapters=[name])
    assert len(stream.getvalue().splitlines()) > 5


def test_main_runs_one_chapter(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["tour", "--chapter", "transforms"]) == 0
    out = capsys.readouterr().out
    assert "homogeneous" in out.lower() or "Homogeneous" in out
    assert "Tour finished" in out


def test_run_tour_rejects_unknown_chapters() -> None:
    with pytest.raises(ValueError, match="Unknown chapter 'x'"):
        run_tour(io.StringIO(), chapters=["x"])


def test_tour_into_a_reader_that_stops_early_exits_quietly() -> None:
    """``python -m robotik tour | head -n 3``: no BrokenPipeError, the status of SIGPIPE."""
    proc = subprocess.Popen(
        [sys.executable, "-u", "-m", "robotik", "tour", "--chapter", "rotations", "--chapter",
         "dh"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        env={"MPLBACKEND": "Agg", "PATH": "/usr/bin:/bin"})
    assert proc.stdout is not None and proc.stderr is not None
    head = [proc.stdout.readline() for _ in range(3)]
    proc.stdout.close()  # the reader goes away while the tour still has chapters to print
    status = proc.wait(timeout=300)
    stderr = proc.stderr.read()
    assert head[1].startswith("Rotations")
    assert stderr == ""
    assert status == 141


def test_tour_prints_the_whole_homogeneous_transform_where_it_says_t() -> None:
    from robotik.models import irb1100

    stream = io.StringIO()
    run_tour(stream, chapters=["dh", "ik"])
    text = stream.getvalue()
    robot = irb1100("0.58")
    for q in (np.zeros(6), np.deg2rad([20.0, 10.0, -30.0, 40.0, 50.0, 60.0])):
        T = robot.forward_kinematics(q)
        rows = ["    " + " ".join(f"{v:>8.4f}" for v in row) for row in np.round(T, 4) + 0.0]
        block = "\n".join(rows)
        assert text.count(block) == (2 if q.any() else 1), block  # dh (and ik) chapter
    assert "T_base_tool0 =\n" in text and "TCP pose T = T_base_tool0" in text


@pytest.mark.parametrize(("chapter", "figure"), [("rotations", "rotations_zyz.png"),
                                                  ("transforms", "transforms_chain.png")])
def test_rotations_and_transforms_chapters_write_a_figure(chapter: str, figure: str,
                                                          tmp_path: Path) -> None:
    ctx = run_tour(io.StringIO(), chapters=[chapter], plots_dir=tmp_path)
    assert [p.name for p in ctx.saved] == [figure]
    assert (tmp_path / figure).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (tmp_path / figure).stat().st_size > 10_000


def test_command_line_runs_without_the_test_extras() -> None:
    # `pip install robotik` installs no pytest: the command line (and the exercises command's
    # help) must start without it; only grading asks for pytest, with a message
    code = ("import runpy, sys\n"
            "sys.modules['pytest'] = None\n"        # import pytest now raises ImportError
            "sys.argv = ['robotik', 'exercises', '--help']\n"
            "runpy.run_module('robotik', run_name='__main__')\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=300, check=False,
                          env={"MPLBACKEND": "Agg", "PATH": "/usr/bin:/bin"})
    assert proc.returncode == 0, proc.stderr
    assert "exercises" in proc.stdout
