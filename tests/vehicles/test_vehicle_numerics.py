"""Numerical edge cases of robotik.vehicles found in review (references by series / mpmath)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robotik._columns import ARRAY, FLOAT
from robotik.vehicles import Unicycle
from robotik.vehicles._arc import dsinc


def _dsinc_series(a: float) -> float:
    """sinc'(a) by 12 terms of its series (exact to double precision for |a| <= 1)."""
    return sum((-1) ** n * 2 * n * a ** (2 * n - 1) / math.factorial(2 * n + 1)
               for n in range(1, 13))


@pytest.mark.parametrize("a", [1.0001e-4, 3e-4, 1e-3, 1e-2, 0.1, 0.3, -2e-4])
def test_dsinc_no_cancellation_above_old_threshold(a: float) -> None:
    # the closed form (a cos a - sin a) / a^2 had relative errors up to 7e-9 here
    ref = _dsinc_series(a)
    assert dsinc(FLOAT, a) == pytest.approx(ref, rel=1e-15, abs=0.0)
    assert float(dsinc(ARRAY, np.array([a]))[0]) == pytest.approx(ref, rel=1e-15, abs=0.0)


def test_unicycle_control_jacobian_small_turn() -> None:
    # omega dt / 2 = 1.05e-4 at heading pi/2: dy'/domega = v dt^2 / 2 (c sinc + s sinc') is
    # dominated by sinc'; its relative error was 3.9e-9
    th, v, w, dt = math.pi / 2, 1.0, 2.1e-4, 1.0
    h = 0.5 * w * dt
    s = math.sin(h) / h
    ds = _dsinc_series(h)
    c, sn = math.cos(th + h), math.sin(th + h)
    ref = v * dt * 0.5 * dt * (c * s + sn * ds)
    G = Unicycle().jacobian_control([0.0, 0.0, th], [v, w], dt)
    Gb = Unicycle().jacobian_control(np.array([[0.0, 0.0, th]] * 2), [v, w], dt)
    assert G[1, 1] == pytest.approx(ref, rel=1e-13, abs=0.0)
    assert Gb[0, 1, 1] == pytest.approx(ref, rel=1e-13, abs=0.0)
