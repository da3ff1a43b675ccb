"""Run every benchmark module (``benchmarks/bench_*.py``) and print the table of ratios.

Usage::

    python -m benchmarks              # all modules
    python -m benchmarks rotations    # modules whose name contains "rotations"
    python -m benchmarks --quick      # fewer repeats (smoke test)

A ratio above 1 means robotik is faster than the reference library measured in the same
process on the same input.
"""

from __future__ import annotations

import argparse
import importlib
import os
import pkgutil
import platform
import sys
import time
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from benchmarks._harness import format_markdown, format_scaling, format_table, run_case


def discover(filters: list[str]) -> list[str]:
    """Names of the benchmark modules matching any of ``filters`` (all when empty)."""
    here = Path(__file__).resolve().parent
    names = sorted(m.name for m in pkgutil.iter_modules([str(here)]) if m.name.startswith("bench_"))
    if filters:
        names = [n for n in names if any(f in n for f in filters)]
    return names


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("filters", nargs="*", help="substrings of module names to run")
    parser.add_argument("--quick", action="store_true", help="fewer repeats")
    parser.add_argument("--markdown", type=Path, metavar="FILE",
                        help="also write the table as Markdown to FILE")
    args = parser.parse_args(argv)
    rows = []
    for name in discover(args.filters):
        module = importlib.import_module(f"benchmarks.{name}")
        make = getattr(module, "make_cases", None)
        cases = make(quick=args.quick) if make is not None else module.CASES
        for case in cases:
            row = run_case(case, quick=args.quick)
            rows.append(row)
            print(f"  measured {row['name']}", file=sys.stderr, flush=True)
    print(format_table(rows))
    if args.markdown is not None:
        load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
        header = (f"Measured {time.strftime('%Y-%m-%d')} on {platform.machine()} with "
                  f"{os.cpu_count()} cores, Python {platform.python_version()}; load "
                  f"average at the end of the run: {load}.\n\n")
        scaling = format_scaling(rows)
        text = header + format_markdown(rows) + "\n"
        if scaling:
            text += ("\nHow the cost grows with the work (time ~ size^k, k fitted on the "
                     "three sizes):\n\n" + scaling + "\n")
        args.markdown.write_text(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
