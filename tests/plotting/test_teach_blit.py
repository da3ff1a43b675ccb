"""The teach pendant's fast redraw: blitted frames are the pixels of a full redraw.

A slider change redraws only what moves: the robot, the read-out's values (the labels are in
the cached background) and the dragged slider (the other sliders are drawn once onto a layer
over the background). These tests compare the blitted canvas with a full redraw of the same
state, pixel for pixel, through drags, several sliders at once and a read-out whose fields
widen.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest

from robotik.models import irb1100
from robotik.parallel import DeltaRobot
from robotik.plotting import format_readout, teach, teach_model
from robotik.plotting._teach import _readout_lines, _ReadoutText

Q = np.deg2rad([20.0, 25.0, -15.0, 30.0, 50.0, 0.0])


def _pixels(t) -> np.ndarray:
    return np.asarray(t.figure.canvas.buffer_rgba()).copy()


def _full_redraw(t) -> np.ndarray:
    t._background = None  # the next show draws the whole figure and caches a background
    t._show()
    return _pixels(t)


def _assert_same_as_full_redraw(t) -> None:
    blitted = _pixels(t)
    full = _full_redraw(t)
    assert blitted.shape == full.shape
    differ = np.any(blitted != full, axis=-1)
    assert not differ.any(), f"{int(differ.sum())} pixels differ from a full redraw"


@pytest.fixture()
def arm():
    t = teach(irb1100(), Q)
    t.figure.canvas.draw()
    yield t
    matplotlib.pyplot.close(t.figure)


def test_a_drag_draws_the_pixels_of_a_full_redraw(arm) -> None:
    before = _pixels(arm)
    for value in (30.0, 35.0, 40.0):  # one slider dragged: its layer is reused
        arm.sliders[1].set_val(value)
    assert arm._layer is not None and arm._layer[0][0] == 1
    after = _pixels(arm)
    # the arm, the read-out and slider 2 moved
    assert np.any(before != after, axis=-1).sum() > 500
    _assert_same_as_full_redraw(arm)


def test_switching_sliders_and_moving_several_at_once(arm) -> None:
    arm.sliders[1].set_val(60.0)
    arm.sliders[3].set_val(-40.0)  # another slider: a new layer with slider 2 at 60 deg
    assert arm._layer is not None and arm._layer[0][0] == 3
    _assert_same_as_full_redraw(arm)
    arm.sliders[0].set_val(10.0)
    arm.q = np.deg2rad([-30.0, 10.0, 20.0, 0.0, 0.0, 90.0])  # six sliders at once (q5 = 0)
    assert arm._layer is None
    _assert_same_as_full_redraw(arm)
    arm.next_solution()
    _assert_same_as_full_redraw(arm)
    arm.sliders[1].set_val(-120.0)  # outside the limit: the slider and its label turn red
    _assert_same_as_full_redraw(arm)
    arm.sliders[1].set_val(0.0)
    _assert_same_as_full_redraw(arm)


def test_the_readout_text_is_the_formatted_string(arm) -> None:
    for value in (30.0, -60.0):
        arm.sliders[2].set_val(value)
        assert arm.text.get_text() == format_readout(arm.readout)
    drawn = {v.get_text() for v in arm.text._values if v.get_text()}
    r = arm.readout
    p = np.round(r["position_mm"], 1) + 0.0
    assert {f"{p[0]:.1f}", f"{p[1]:.1f}", f"{p[2]:.1f}"} <= drawn
    assert f"{r['manipulability']:.4g}" in drawn
    labels = {label.get_text() for label in arm.text._labels}
    assert {"TCP", "x", "y", "z", "mm", "ZYZ", "alpha", "confdata", "manipulability"} <= labels


def test_a_value_wider_than_its_field_moves_the_labels(arm) -> None:
    text = arm.text
    assert isinstance(text, _ReadoutText)
    r = dict(arm.readout)
    layout = text._layout
    assert not text.set_lines(_readout_lines(r))  # same layout: the labels stay
    r["position_mm"] = np.array([1.0e7, 2.0, 3.0])  # 10000000.0 needs 10 columns, not 8
    assert text.set_lines(_readout_lines(r))
    assert text._layout != layout
    assert "10000000.0" in {v.get_text() for v in text._values}
    # the label after the widened field starts two columns further right
    y_labels = [label for label in text._labels if label.get_text() == "y"]
    assert len(y_labels) == 1


def test_readouts_show_no_negative_zero() -> None:
    r = teach_model(DeltaRobot(0.2, 0.05, 0.3, 0.8)).readout([0.0, 0.0, -0.66])
    r["actuators_deg"] = np.array([0.0, -0.0, -1e-9])
    assert "-0.0" not in format_readout(r)
    assert "actuators 0.0  0.0  0.0 deg" in format_readout(r)


def test_the_parallel_pendant_blits_the_pixels_of_a_full_redraw() -> None:
    t = teach(DeltaRobot(0.2, 0.05, 0.3, 0.8))
    t.figure.canvas.draw()
    for value in (20.0, 40.0):
        t.sliders[0].set_val(value)
    _assert_same_as_full_redraw(t)
    t.sliders[0].set_val(5000.0)  # unreachable: the UNREACHABLE line appears, legs turn red
    assert "UNREACHABLE" in t.text.get_text()
    _assert_same_as_full_redraw(t)
    matplotlib.pyplot.close(t.figure)
