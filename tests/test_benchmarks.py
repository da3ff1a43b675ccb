"""The benchmark cases run (one call each, quick sizes); their timings are not checked here."""

from __future__ import annotations

import importlib
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from benchmarks.run import discover  # noqa: E402

MODULES = discover([])


def test_every_area_has_a_benchmark_module() -> None:
    for area in ("rotations", "forward", "ik", "jacobian", "dynamics", "estimation", "mobile",
                 "motion", "import"):
        assert any(area in name for name in MODULES), (area, MODULES)


@pytest.mark.parametrize("name", MODULES)
def test_benchmark_cases_run(name: str) -> None:
    module = importlib.import_module(f"benchmarks.{name}")
    make = getattr(module, "make_cases", None)
    cases = make(quick=True) if make is not None else module.CASES
    assert cases
    for case in cases:
        if case.setup is not None:
            case.setup()
        case.robotik()
        if case.reference is not None:
            case.reference()
        if case.scaling is not None:
            assert len(case.sizes) == 3 and case.sizes[-1] >= 100 * case.sizes[0], case.name
            case.scaling(case.sizes[0])()


def test_scaling_exponent_fit() -> None:
    from benchmarks._harness import fit_exponent

    assert abs(fit_exponent((10, 100, 1000), [1.0, 10.0, 100.0]) - 1.0) < 1e-12
    assert abs(fit_exponent((10, 100, 1000), [1.0, 100.0, 1e4]) - 2.0) < 1e-12
