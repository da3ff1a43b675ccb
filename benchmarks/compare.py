"""Put two benchmark tables side by side: before and after a change, one row per case.

Usage::

    python -m benchmarks --markdown after.md                   # on the changed code
    (on the old checkout) python -m benchmarks --markdown before.md
    python -m benchmarks.compare before.md after.md > table.md

Both runs should be back to back on the same machine. The table gives robotik's time before
and after, the change (after / before: below 1 is faster), the after run's reference, the
ratio to the reference in both runs (measured in one process, so it is less sensitive to the
machine's state than the times), target and verdict. Rows slower by more than 10 % are
flagged.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

_UNITS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
_TIME = re.compile(r"^\s*([0-9.]+(?:e[-+]?\d+)?)\s*(ns|us|ms|s)\b")


def parse_time(text: str) -> float | None:
    """Seconds of a time as the harness prints it (``'55.1 ms'``), None for ``'-'``.

    >>> parse_time("55.1 ms"), parse_time("662 ns"), parse_time("-")
    (0.0551, 6.62e-07, None)
    """
    m = _TIME.match(text)
    return None if m is None else round(float(m.group(1)) * _UNITS[m.group(2)], 15)


def read_table(path: Path) -> tuple[str, dict[str, list[str]]]:
    """The header line (machine and load) and the rows by case name of a Markdown table."""
    header, rows = "", {}
    for line in path.read_text().splitlines():
        if line.startswith("Measured"):
            header = line
        if line.startswith("| ") and not line.startswith("| case") and "---" not in line:
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if len(cells) == 7:
                rows[cells[0]] = cells
    return header, rows


def compare(before: Path, after: Path) -> str:
    head_b, rows_b = read_table(before)
    head_a, rows_a = read_table(after)
    lines = [f"Before: {head_b.removeprefix('Measured ')}", "",
             f"After: {head_a.removeprefix('Measured ')}", "",
             "| case | before | after | after / before | reference (after) | ratio before "
             "| ratio after | target | met |",
             "|---|---|---|---|---|---|---|---|---|"]
    slower = []
    for name, cells in rows_a.items():
        _, t_after, ref, ratio, target, _, met = cells
        old = rows_b.get(name)
        t_before = old[1] if old else "-"
        ratio_before = old[3] if old else "-"
        a, b = parse_time(t_after), parse_time(t_before)
        if a is not None and b is not None and b > 0:
            change = f"{a / b:.2f}"
            if a > 1.1 * b:
                change += " (slower)"
                slower.append(name)
        else:
            change = "new" if old is None else "-"
        lines.append(f"| {name} | {t_before} | {t_after} | {change} | {ref} | {ratio_before} "
                     f"| {ratio} | {target} | {met} |")
    gone = [name for name in rows_b if name not in rows_a]
    if gone:
        lines += ["", "Rows of the before run that the after run no longer has: "
                  + "; ".join(gone) + "."]
    lines += ["", f"Rows more than 10 % slower: {len(slower)}"
              + (f" ({'; '.join(slower)})." if slower else ".")]
    return "\n".join(lines) + "\n"


def main(argv: list[str]) -> int:
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    sys.stdout.write(compare(Path(argv[0]), Path(argv[1])))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
