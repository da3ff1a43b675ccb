"""Regression tests of the second review of the tour: the command line takes chapter names
as the docs write them, and the printed numbers agree with independent computations."""

from __future__ import annotations

import io
import re

import networkx as nx
import numpy as np
import pytest
import scipy.linalg

from robotik.__main__ import main
from robotik.tour import run_tour


def chapter_text(name: str) -> str:
    stream = io.StringIO()
    run_tour(stream, chapters=[name])
    return stream.getvalue()


# ----------------------------------------------------------------- command line


def test_tour_takes_chapter_names_as_arguments(capsys: pytest.CaptureFixture[str]) -> None:
    # docs/motion.md: "`python -m robotik tour motion` prints a summary"; before, argparse
    # answered "unrecognized arguments: motion"
    assert main(["tour", "transforms", "rotations"]) == 0
    out = capsys.readouterr().out
    assert out.index("Homogeneous transforms") < out.index("Rotations: 0R1")
    assert "Tour finished" in out
    assert "Denavit-Hartenberg" not in out


def test_tour_positional_and_option_chapters_run_in_order(
        capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["tour", "transforms", "--chapter", "rotations"]) == 0
    out = capsys.readouterr().out
    assert out.index("Homogeneous transforms") < out.index("Rotations: 0R1")
    assert "Denavit-Hartenberg" not in out


def test_tour_unknown_positional_chapter_is_a_usage_error(
        capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exit_:
        main(["tour", "nonsense"])
    assert exit_.value.code == 2
    assert "invalid choice: 'nonsense'" in capsys.readouterr().err


def test_tour_without_chapters_still_means_all(monkeypatch: pytest.MonkeyPatch) -> None:
    import robotik.__main__ as cli

    seen: list[object] = []

    def spy(stream: object, *, chapters: object = None, plots_dir: object = None) -> None:
        seen.append(chapters)

    monkeypatch.setattr(cli, "run_tour", spy)
    assert main(["tour"]) == 0
    assert seen == [None]


# ----------------------------------------------------------------- numbers


def test_kalman_steady_state_gain_is_the_riccati_fixed_point() -> None:
    # before: "Steady-state gain K = [0.1125, 0.0598]", the gain 4 steps after a dropped
    # sample; the fixed point of the Riccati equation is [0.1037, 0.0568]
    text = chapter_text("kalman")
    match = re.search(r"Steady-state gain \(a measurement every step\) K = \[([-\d.]+), "
                      r"([-\d.]+)\]", text)
    assert match is not None, text
    dt, sigma_a, sigma_z = 0.1, 0.3, 0.5
    A = np.array([[1.0, dt], [0.0, 1.0]])
    H = np.array([[1.0, 0.0]])
    G = np.array([[dt * dt / 2], [dt]])
    P = scipy.linalg.solve_discrete_are(A.T, H.T, sigma_a**2 * G @ G.T,
                                        np.array([[sigma_z**2]]))
    K = (P @ H.T / (H @ P @ H.T + sigma_z**2)).ravel()
    assert np.allclose([float(match[1]), float(match[2])], K, atol=6e-5)
    assert "filter says (sqrt diag P)" in text


def test_motion_cubic_jerk_is_not_called_finite() -> None:
    # before: the cubic's jerk was "finite", though its acceleration jumps from 0 to
    # 6 D / T^2 at the start (docs/motion.md: "acceleration steps at the ends")
    text = chapter_text("motion")
    rows = {line.split()[0]: line for line in text.splitlines()
            if line.strip().split(" ")[0] in ("cubic", "quintic", "trapezoidal", "S-curve")}
    assert "impulses at the ends" in rows["cubic"]
    assert rows["quintic"].rstrip().endswith("finite")
    assert rows["S-curve"].rstrip().endswith("finite")
    assert "impulses" in rows["trapezoidal"]
    # the peaks against the closed forms (D = 1 rad, T = 1.5 s)
    cubic = [float(v) for v in rows["cubic"].split()[1:4]]
    quintic = [float(v) for v in rows["quintic"].split()[2:5]]
    assert np.allclose(cubic, [1.5, 1.5 / 1.5, 6 / 1.5**2], atol=1e-3)
    assert np.allclose(quintic, [1.5, 15 / 8 / 1.5, 10 / np.sqrt(3) / 1.5**2], atol=1e-3)


def test_mobile_dijkstra_table_agrees_with_networkx() -> None:
    from robotik.tour._mobile import ROADS

    text = chapter_text("mobile")
    graph = nx.DiGraph([(u, v, {"weight": w}) for u, nb in ROADS.items() for v, w in nb.items()])
    lengths = nx.single_source_dijkstra_path_length(graph, "Depot")
    for node, d in lengths.items():
        assert re.search(rf"^  {node:<6} {d:6.1f}  ", text, flags=re.M), node
    route = " -> ".join(nx.dijkstra_path(graph, "Depot", "Goal"))
    assert f"shortest Depot -> Goal: {route} ({lengths['Goal']:.1f} km)" in text


def test_parallel_delta_ik_rows_agree_with_the_exercise_formula() -> None:
    from robotik.exercises.parallel.solution.parallel import delta_ik
    from robotik.parallel import DeltaRobot

    text = chapter_text("parallel")
    robot = DeltaRobot(0.2, 0.05, 0.3, 0.8)
    theta = np.rad2deg(delta_ik(robot, [0.05, -0.2, -0.85]))
    assert np.array2string(theta, precision=2) in text
