"""The code blocks of docs/dynamics.md run as written, and the numbers they quote are current."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from robotik.drives import LinearDrive
from robotik.models import irb1100

PAGE = Path(__file__).resolve().parents[2] / "docs" / "dynamics.md"


def test_page_code_blocks_run() -> None:
    blocks = re.findall(r"```python\n(.*?)```", PAGE.read_text(encoding="utf-8"), flags=re.S)
    assert len(blocks) >= 2
    namespace: dict[str, object] = {}
    for i, block in enumerate(blocks):
        exec(compile(block, f"dynamics.md block {i}", "exec"), namespace)


def test_quoted_numbers_are_current() -> None:
    text = PAGE.read_text(encoding="utf-8")
    drive = LinearDrive(mass=12.0, viscous=40.0, coulomb=15.0, weight=12.0 * 9.81)
    assert "= 176.72 N" in text
    np.testing.assert_allclose(drive.force(acceleration=2.0, velocity=0.5), 176.72, atol=1e-12)
    np.testing.assert_allclose(drive.acceleration(force=176.72, velocity=0.5), 2.0, atol=1e-12)
    assert "[0, -21.17, -8.81, 0, -0.15, 0]" in text
    G = irb1100().gravity_torques(np.deg2rad([0, 30, -20, 0, 40, 0]))
    np.testing.assert_allclose(G, [0, -21.17, -8.81, 0, -0.15, 0], atol=0.005)
