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


def test_compare_puts_before_and_after_side_by_side_and_flags_slower_rows(tmp_path: Path) -> None:
    from benchmarks.compare import compare

    head = ("| case | robotik | reference | ratio | target | per item | met |\n"
            "|---|---|---|---|---|---|---|\n")
    (tmp_path / "before.md").write_text(
        "Measured day 1.\n\n" + head + "| fk | 10 us | 20 us (pin) | 2.00x | - | 10 us | yes |\n"
        "| ik | 1 ms | - | - | - | 1 ms | yes |\n| old | 1 s | - | - | - | 1 s | yes |\n")
    (tmp_path / "after.md").write_text(
        "Measured day 2.\n\n" + head + "| fk | 12 us | 20 us (pin) | 1.67x | - | 12 us | yes |\n"
        "| ik | 500 us | - | - | - | 500 us | yes |\n| new | 1 ms | - | - | - | 1 ms | yes |\n")
    text = compare(tmp_path / "before.md", tmp_path / "after.md")
    assert "| fk | 10 us | 12 us | 1.20 (slower) | 20 us (pin) | 2.00x | 1.67x | - | yes |" in text
    assert "| ik | 1 ms | 500 us | 0.50 |" in text
    assert "| new | - | 1 ms | new |" in text
    assert "no longer has: old." in text
    assert "Rows more than 10 % slower: 1 (fk)." in text


def test_instruction_counts_run_a_case_and_read_callgrinds_report(capsys) -> None:
    from benchmarks.instructions import collected, main

    assert main(["--inside", str(ROOT), "bench_parallel", "Delta IK, one pose", "2"]) == 0
    with pytest.raises(SystemExit, match="no case 'nope' in bench_parallel"):
        main(["--inside", str(ROOT), "bench_parallel", "nope", "1"])
    assert collected("==42== Events    : Ir\n==42== Collected : 123456789\n") == 123456789
    with pytest.raises(RuntimeError, match="no instruction count"):
        collected("valgrind: command not found")


def test_a_self_timed_case_reports_the_best_time_it_measured() -> None:
    from benchmarks._harness import Case, run_case

    reported = iter([0.04, 0.02, 0.03] * 10)
    row = run_case(Case("self-timed", lambda: next(reported), max_seconds=0.025,
                        self_timed=True), quick=True)
    assert row["robotik"] == 0.02 and row["reference"] is None and row["ok"]
    row = run_case(Case("too slow", lambda: 0.04, max_seconds=0.025, self_timed=True))
    assert row["robotik"] == 0.04 and not row["ok"]
