"""The code blocks of docs/motion.md run as written, and the numbers they quote are current."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from robotik.drives import LinearDrive, Motor, choose_motors
from robotik.trajectories import trapezoidal

PAGE = Path(__file__).resolve().parents[2] / "docs" / "motion.md"


def test_page_code_blocks_run() -> None:
    blocks = re.findall(r"```python\n(.*?)```", PAGE.read_text(encoding="utf-8"), flags=re.S)
    assert len(blocks) >= 3
    for i, block in enumerate(blocks):
        namespace: dict[str, object] = {}
        exec(compile(block, f"motion.md block {i}", "exec"), namespace)


def test_quoted_drive_numbers_are_current() -> None:
    text = PAGE.read_text(encoding="utf-8")
    axis = LinearDrive(mass=12.0, viscous=40.0, coulomb=15.0, weight=12.0 * 9.81)
    move = trapezoidal(0.0, 0.4, v_max=0.5, a_max=2.0)
    catalogue = [Motor(0.16, 0.48, 377.0, rotor_inertia=1e-5, name="small"),
                 Motor(0.32, 0.95, 377.0, rotor_inertia=2e-5, name="medium"),
                 Motor(0.64, 1.90, 377.0, rotor_inertia=4e-5, name="large")]
    report = choose_motors(axis, move, catalogue, gear_ratio=2 * np.pi / 0.01, efficiency=0.9)
    assert "medium: RMS 0.266 N m of 0.32, limited by speed" in text
    assert report.drives[0].motor.name == "medium"
    assert round(float(report.rms_torque[0]), 3) == 0.266
    assert report.limiting == ("speed",)
    assert "in 1.05 s" in text and round(move.duration, 2) == 1.05
