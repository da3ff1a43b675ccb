"""Instruction counts of benchmark cases, for two checkouts side by side (needs valgrind).

Wall-clock times on a shared 2-core machine vary by up to 1.5x between runs, which hides
a 10 % regression. The number of instructions a call executes does not depend on the load:
this script counts them with valgrind's callgrind for one case of a benchmark module, in two
source trees (e.g. the 0.1.0 checkout and the working tree), and prints the ratio.

Usage::

    python -m benchmarks.instructions --before ../robotik-0.1.0 bench_ik \\
        "robot.inverse_kinematics, one pose" --calls 500

Each tree is run twice under callgrind, with the case's setup and one warm-up call, then
with ``--calls`` more calls; the difference divided by ``--calls`` is the count per call
(setup, imports and compilation cancel). The garbage collector is off during the counted
calls, ``PYTHONHASHSEED=0`` is set and OpenBLAS runs on the calling thread only (its idle
worker threads spin and would be counted too, up to 40 % of a small call), so that the
counts repeat to a few per cent (object addresses and the allocator still vary between
runs): repeat a count before reading a difference of a few per cent.
"""

from __future__ import annotations

import argparse
import gc
import importlib
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent.parent


def _run_case(root: str, module: str, name: str, calls: int) -> None:
    """Inside the counted process: set up the case of ``module`` in tree ``root`` and call it."""
    sys.path.insert(0, root)
    mod = importlib.import_module(f"benchmarks.{module}")
    make = getattr(mod, "make_cases", None)
    cases = make(quick=False) if make is not None else mod.CASES
    matches = [c for c in cases if c.name == name]
    if not matches:
        raise SystemExit(f"no case {name!r} in {module}; cases: {[c.name for c in cases]}")
    case = matches[0]
    if case.setup is not None:
        case.setup()
    case.robotik()
    # the cyclic garbage collector's passes cost in proportion to everything the module's
    # setup keeps alive, not to the case: they are left out
    gc.collect()
    gc.disable()
    for _ in range(calls):
        case.robotik()


def count(root: Path, module: str, name: str, calls: int) -> float:
    """Instructions per call of the case in the source tree ``root``."""
    env = {**os.environ, "PYTHONHASHSEED": "0", "OPENBLAS_NUM_THREADS": "1",
           "OMP_NUM_THREADS": "1", "PYTHONPATH": f"{root / 'src'}{os.pathsep}{root}"}
    totals = []
    for n in (0, calls):
        # this file runs the case (the other tree need not have it); the case comes from
        # the tree's own benchmarks package
        cmd = ["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", sys.executable,
               __file__, "--inside", str(root), module, name, str(n)]
        out = subprocess.run(cmd, env=env, capture_output=True, text=True, cwd=root)
        if out.returncode != 0:
            raise RuntimeError(f"the case failed in {root}:\n{out.stderr[-3000:]}")
        totals.append(collected(out.stderr))
    return (totals[1] - totals[0]) / calls


def collected(stderr: str) -> int:
    """The instruction count in callgrind's report (``==123== Collected : 4567``)."""
    found = re.search(r"Collected\s*:\s*(\d+)", stderr)
    if found is None:
        raise RuntimeError(f"no instruction count in valgrind's output:\n{stderr}")
    return int(found.group(1))


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if args[:1] == ["--inside"]:
        root, module, name, calls = args[1:5]
        _run_case(root, module, name, int(calls))
        return 0
    parser = argparse.ArgumentParser(prog="python -m benchmarks.instructions",
                                     description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("module", help="benchmark module, e.g. bench_ik")
    parser.add_argument("case", help="the case's name as in the table")
    parser.add_argument("--before", type=Path, required=True,
                        help="the other source tree (with src/ and benchmarks/)")
    parser.add_argument("--after", type=Path, default=HERE, help="default: this tree")
    parser.add_argument("--calls", type=int, default=100, help="counted calls per run")
    ns = parser.parse_args(args)
    if shutil.which("valgrind") is None:
        raise SystemExit("valgrind is not installed (apt-get install valgrind)")
    before = count(ns.before.resolve(), ns.module, ns.case, ns.calls)
    after = count(ns.after.resolve(), ns.module, ns.case, ns.calls)
    print(f"| {ns.case} | {before:.4g} | {after:.4g} | {after / before:.3f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
