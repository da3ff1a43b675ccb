"""The tour chapter "motion" runs, its numbers are the library's and its figures are saved."""

from __future__ import annotations

import io
import re
from pathlib import Path

from robotik.tour import run_tour


def test_tour_chapter_motion(tmp_path: Path) -> None:
    out = io.StringIO()
    ctx = run_tour(out, chapters=["motion"], plots_dir=tmp_path)
    text = out.getvalue()
    assert re.search(r"trapezoidal \(LSPB\)\s+1\.500\s+1\.000\s+2\.000", text)
    assert re.search(r"S-curve\s+1\.700\s+1\.000\s+2\.000\s+finite", text)
    assert "axis2" in text and "FAILS (rms torque)" in text
    rows = dict(re.findall(r"^\s+(PD|computed torque)\s+(\d[0-9.e+-]*)\s", text, flags=re.M))
    assert float(rows["PD"]) > 1e3 * float(rows["computed torque"])
    assert [p.name for p in ctx.saved] == ["motion_profiles.png", "motion_tracking.png"]
