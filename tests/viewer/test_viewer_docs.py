"""docs/viewer.md: its screenshots exist (committed PNGs) and come from the screenshot tool."""

from __future__ import annotations

import re
from pathlib import Path

from PIL import Image

ROOT = Path(__file__).resolve().parents[2]


def test_every_screenshot_of_the_page_is_committed_and_made_by_the_tool() -> None:
    page = (ROOT / "docs" / "viewer.md").read_text()
    shown = re.findall(r"\(_static/viewer/(\w+\.png)\)", page)
    made = re.findall(r'"(\w+\.png)"', (ROOT / "tools" / "viewer_screenshots.py").read_text())
    assert shown and sorted(shown) == sorted(made)
    for name in shown:
        with Image.open(ROOT / "docs" / "_static" / "viewer" / name) as image:
            assert image.format == "PNG" and image.size[0] >= 800, name
            pixels = image.convert("RGB").getcolors(1 << 20)
            assert pixels is not None and len(pixels) > 200, name  # a real picture
    assert "viewer" in (ROOT / "docs" / "index.md").read_text()
    assert ".. automodule:: robotik.viewer" in (ROOT / "docs" / "api.md").read_text()
