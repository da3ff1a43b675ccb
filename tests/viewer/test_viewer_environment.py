"""The viewer's environment map switch (its effect on the rendered picture is checked in the
browser tests, test_viewer_browser.py)."""

from __future__ import annotations

import pytest

from robotik.models import irb1100
from robotik.viewer import Viewer


@pytest.mark.parametrize("value", ["no", 0, None, 1])
def test_environment_map_must_be_true_or_false(value) -> None:
    with pytest.raises(ValueError, match="Expected environment_map to be True or False"):
        Viewer(irb1100(), verbose=False, environment_map=value)


def test_environment_map_off_from_the_start_and_switched_from_python() -> None:
    with Viewer(irb1100(), verbose=False, environment_map=False) as v:
        assert v.environment_map is False and v._environment_box.value is False
        v.environment_map = True
        assert v.environment_map is True and v._environment_box.value is True
        with pytest.raises(ValueError, match="True or False, got 'off'"):
            v.environment_map = "off"
        assert v.environment_map is True
    with pytest.raises(ValueError, match="open Viewer to set environment_map"):
        v.environment_map = False


def test_environment_map_on_by_default_and_switched_by_the_page_check_box() -> None:
    with Viewer(irb1100(), verbose=False) as v:
        assert v.environment_map is True
        v._environment_box.value = False  # as a click in the page does
        assert v.environment_map is False
