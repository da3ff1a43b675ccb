"""docs/inverse_kinematics.md: its code runs, its numbers and tables are current, its figures
exist as examples/figures/fig_*.py; the tour chapter "ik" runs and saves its figure."""

from __future__ import annotations

import io
import math
import re
from pathlib import Path

import numpy as np

from robotik.kinematics import cartesian_path
from robotik.models import irb1100
from robotik.tour import run_tour

ROOT = Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "inverse_kinematics.md"
WORKED_Q = np.deg2rad([20, 10, -30, 40, 50, 60])


def _text() -> str:
    return PAGE.read_text(encoding="utf-8")


def _flat() -> str:
    """The page with line breaks and runs of spaces folded (for quoted phrases)."""
    return " ".join(_text().split())


def test_page_code_blocks_run() -> None:
    blocks = re.findall(r"```python\n(.*?)```", _text(), flags=re.S)
    assert len(blocks) >= 3
    namespace: dict[str, object] = {}
    for i, block in enumerate(blocks):
        exec(compile(block, f"inverse_kinematics.md block {i}", "exec"), namespace)
    report, fine, across = namespace["report"], namespace["fine"], namespace["across"]
    # the values the block quotes in its comments
    assert (report.success, report.step, report.singularity, report.cfx_after) == (
        False, 19, "wrist", None)
    assert "passing close to the wrist singularity" in report.message
    assert "without crossing it" in report.message
    assert np.nanmin(report.factors[:, 0]) > 0.025
    assert fine.success and fine.cfx == 0
    np.testing.assert_allclose(np.rad2deg(fine.q[-1]), [20, 10, -30, 220, 50, -120],
                               atol=1e-9)
    assert (across.step, across.singularity, across.cfx_after) == (20, "wrist", 1)
    assert "wrist singularity at step 20 of 41" in across.message
    assert "configuration change cfx 0 -> cfx 1" in across.message


def test_confdata_table_is_the_output() -> None:
    robot = irb1100("0.58")
    sols = robot.inverse_kinematics(robot.forward_kinematics(WORKED_Q))
    rows = re.findall(r"^\| (\d) \| \[([^\]]*)\] \| (\w+) \| (\w+) \| ([\w ]+) \|$", _text(),
                      flags=re.M)
    assert [int(r[0]) for r in rows] == list(range(8))
    text = repr(sols).splitlines()[2:]
    for (cfx, conf, shoulder, elbow, wrist), line in zip(rows, text, strict=True):
        values = [int(x.replace("\u2212", "-")) for x in conf.split(",")]
        assert values == sols.confdata[int(cfx)].tolist()
        assert line.split("]")[1].split()[:2] == [shoulder, elbow]  # the repr's labels
        assert wrist in line
    every = robot.inverse_kinematics(robot.forward_kinematics(WORKED_Q), all_turns=True)
    assert f"The worked example has {every.n_valid} in-range joint vectors" in _flat()


def test_worked_numbers_are_current() -> None:
    robot = irb1100("0.58")
    p = robot.opw_parameters
    T = robot.forward_kinematics(WORKED_Q)
    text = _flat()
    mm = np.round(T[:3, 3] * 1000, 1)
    assert f"p = ({mm[0]}, {mm[1]}, {mm[2]})$ mm" in text
    C = T[:3, 3] - p.c4 * T[:3, 2]
    c = np.round(C * 1000, 1)
    assert "(307.4, 111.9, 714.7)" in text and np.allclose(c, [307.4, 111.9, 714.7])
    rho = math.hypot(C[0], C[1])
    assert f"= {rho * 1000:.1f}$ mm" in text and f"X = {rho * 1000:.1f}$ mm" in text
    k, psi3 = math.hypot(p.a2, p.c3), math.atan2(p.a2, p.c3)
    assert f"= {(C[2] - p.c1) * 1000:.1f}$ mm" in text and f"= {k * 1000:.1f}$ mm" in text
    cos_e = (rho**2 + (C[2] - p.c1) ** 2 - p.c2**2 - k**2) / (2 * p.c2 * k)
    assert f"= {cos_e:.4f}$" in text and f"\\pm {math.degrees(math.acos(cos_e)):.2f}°" in text
    assert f"\\psi_3 = {math.degrees(psi3):.3f}°" in text
    sols = robot.inverse_kinematics(T)
    assert np.allclose(np.rad2deg(sols.q[2, 1:3]), [70.30, -146.18], atol=0.005)


def test_figures_exist_as_scripts_and_errata_are_flagged() -> None:
    text = _flat()
    figures = re.findall(r"_generated/(fig_\w+)\.png", text)
    assert set(figures) == {"fig_ik_configurations", "fig_ik_cartesian_path"}
    for name in figures:
        assert (ROOT / "examples" / "figures" / f"{name}.py").is_file()
    assert "ERRATA (Z-Y-Z from R)" in text
    assert "nicht invertierbar" in text


def test_tour_chapter_ik(tmp_path: Path) -> None:
    out = io.StringIO()
    ctx = run_tour(out, chapters=["ik"], plots_dir=tmp_path)
    text = out.getvalue()
    assert "IKSolutions(IRB 1100-4/0.58: 8 of 8 slots valid)" in text
    err = re.search(r"max \|FK\(q\) - T\| = (\S+)", text)
    assert err is not None and float(err.group(1)) < 1e-12
    assert "joint vectors reach the pose" in text
    assert "q4 = 75.0 deg, q6 = 25.0 deg (q4 + q6 = 100 deg)" in text
    assert "converged" in text
    assert "SingularityError" in text and "wrist singularity" in text
    assert [p.name for p in ctx.saved] == ["ik_configurations.png"]
    assert (tmp_path / "ik_configurations.png").stat().st_size > 10_000


def test_cartesian_path_figure_story() -> None:
    # fig_ik_cartesian_path.py shows one regular line and one that stops at q5 = 0
    robot = irb1100("0.58")
    T0 = robot.forward_kinematics(WORKED_Q)
    T_down = T0.copy()
    T_down[2, 3] -= 0.10
    assert cartesian_path(robot, T0, T_down, 41).success
    flipped = robot.forward_kinematics(np.deg2rad([20, 10, -30, 40, -50, 60]))
    bad = cartesian_path(robot, T0, flipped, 41, on_failure="report")
    assert bad.singularity == "wrist" and bad.factors[bad.step, 0] < 0.05
