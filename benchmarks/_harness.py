"""A tiny timing harness: robotik next to a reference library, in the same process.

Each ``benchmarks/bench_*.py`` module defines ``make_cases(quick) -> list[Case]``. A case
times two callables (robotik's and the reference's) on the same prepared input with
``timeit`` (best of several alternating rounds) and reports the ratio
reference_time / robotik_time,
so a ratio above 1 means robotik is faster. ``target`` is the ratio the issue asks for
(e.g. 3.0 for "at least 3x faster", 1.0 for "at least as fast"); an absolute time target
in seconds can be given as ``max_seconds`` instead (or in addition), and a bound on the time
robotik may take beyond the reference's as ``max_extra_seconds`` (e.g. an import that
includes the reference's own import).

A case may also report how its cost grows with the size of the work: ``scaling`` maps a
work size (number of targets, map cells, graph edges, filter steps, ...) to a callable doing
that much work, and ``sizes`` lists three sizes spanning at least 100x. The harness times
each size and fits the exponent ``k`` of ``time ~ size^k`` by least squares on the log-log
points (1 = linear).
"""

from __future__ import annotations

import math
import timeit
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any


@dataclass
class Case:
    """One benchmark: robotik's callable, the reference's callable, and the target."""

    name: str
    robotik: Callable[[], Any]
    reference: Callable[[], Any] | None = None
    reference_name: str = ""
    target: float | None = None
    max_seconds: float | None = None
    max_extra_seconds: float | None = None
    per: int = 1  # number of items per call, to report time per item
    note: str = ""
    setup: Callable[[], None] | None = field(default=None, repr=False)
    scaling: Callable[[int], Callable[[], Any]] | None = field(default=None, repr=False)
    sizes: tuple[int, ...] = ()
    size_unit: str = ""
    #: robotik's callable measures itself and returns its time in seconds (a latency
    #: timed inside a browser page, where the call's own round trip is not the quantity)
    self_timed: bool = False


def fit_exponent(sizes: tuple[int, ...], times: list[float]) -> float:
    """Least-squares slope of log(time) over log(size): ``time ~ size^k``."""
    xs = [math.log(s) for s in sizes]
    ys = [math.log(t) for t in times]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys, strict=True)) / sum(
        (x - mx) ** 2 for x in xs)


def measure_scaling(case: Case, *, quick: bool = False) -> tuple[list[float], float] | None:
    """Best time at each of ``case.sizes`` and the fitted exponent (None without scaling)."""
    if case.scaling is None or not case.sizes:
        return None
    min_total, repeat = (0.02, 2) if quick else (0.2, 5)
    times = [best_time(case.scaling(size), min_total=min_total, repeat=repeat)
             for size in case.sizes]
    return times, fit_exponent(case.sizes, times)


def _timer(fn: Callable[[], Any], min_total: float) -> tuple[timeit.Timer, int]:
    timer = timeit.Timer(fn)
    number, _ = timer.autorange()
    return timer, max(1, int(number * min_total / 0.2))


def best_time(fn: Callable[[], Any], *, min_total: float = 0.2, repeat: int = 5) -> float:
    """Best time of one call of ``fn`` in seconds (auto-ranged number of loops)."""
    timer, number = _timer(fn, min_total)
    return min(timer.repeat(repeat=repeat, number=number)) / number


def run_case(case: Case, *, quick: bool = False) -> dict[str, Any]:
    """Time a case; returns a row for the table.

    robotik and the reference are timed in alternating rounds (robotik, reference,
    robotik, ...) and each side keeps its best round, so a burst of load on a shared machine
    hits both sides alike instead of one of them.
    """
    if case.setup is not None:
        case.setup()
    min_total, repeat = (0.05, 3) if quick else (0.2, 5)
    if case.self_timed:  # the best of the times the callable reports
        t = min(float(case.robotik()) for _ in range(2 * repeat))
        ok = case.max_seconds is None or t / case.per <= case.max_seconds
        return {"name": case.name, "robotik": t, "reference": None, "ref_name": "",
                "ratio": None, "target": None, "max_seconds": case.max_seconds,
                "max_extra_seconds": None, "per": case.per, "ok": ok, "note": case.note,
                "scaling": None}
    t_r_timer, n_r = _timer(case.robotik, min_total)
    timers = [(t_r_timer, n_r)]
    if case.reference is not None:
        timers.append(_timer(case.reference, min_total))
    best = [float("inf")] * len(timers)
    for _ in range(repeat):
        for k, (timer, number) in enumerate(timers):
            best[k] = min(best[k], timer.timeit(number=number) / number)
    t_r = best[0]
    t_ref = best[1] if case.reference is not None else None
    ratio = t_ref / t_r if t_ref is not None else None
    ok = True
    if case.target is not None and ratio is not None:
        ok = ratio >= case.target
    if case.max_seconds is not None:
        ok = ok and (t_r / case.per) <= case.max_seconds
    if case.max_extra_seconds is not None and t_ref is not None:
        ok = ok and t_r - t_ref <= case.max_extra_seconds
    scaling = measure_scaling(case, quick=quick)
    return {"name": case.name, "robotik": t_r, "reference": t_ref, "ref_name": case.reference_name,
            "ratio": ratio, "target": case.target, "max_seconds": case.max_seconds,
            "max_extra_seconds": case.max_extra_seconds, "per": case.per, "ok": ok,
            "note": case.note,
            "scaling": None if scaling is None else {
                "sizes": list(case.sizes), "times": scaling[0], "exponent": scaling[1],
                "unit": case.size_unit}}


def format_scaling(rows: list[dict[str, Any]]) -> str:
    """Markdown table of the rows that measured their scaling (empty string if none)."""
    lines = []
    for r in rows:
        sc = r.get("scaling")
        if not sc:
            continue
        points = ", ".join(f"{size:g} {sc['unit']}: {_fmt_time(t)}".replace("  ", " ")
                           for size, t in zip(sc["sizes"], sc["times"], strict=True))
        lines.append(f"| {r['name']} | {points} | {sc['exponent']:.2f} |")
    if not lines:
        return ""
    return "\n".join(["| case | time at three work sizes | fitted exponent |",
                      "|---|---|---|", *lines])


def _fmt_time(t: float | None) -> str:
    if t is None:
        return "-"
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("us", 1e-6), ("ns", 1e-9)):
        if t >= scale:
            return f"{t / scale:.3g} {unit}"
    return f"{t / 1e-9:.3g} ns"


def format_table(rows: list[dict[str, Any]]) -> str:
    """A plain-text table of the measured rows."""
    header = ("case", "robotik", "reference", "ratio", "target", "per item", "ok")
    lines = []
    for r in rows:
        target = []
        if r["target"] is not None:
            target.append(f">= {r['target']:g}x")
        if r["max_seconds"] is not None:
            target.append(f"<= {_fmt_time(r['max_seconds'])}/item")
        if r.get("max_extra_seconds") is not None:
            target.append(f"<= reference + {_fmt_time(r['max_extra_seconds'])}")
        ref = _fmt_time(r["reference"]) + (f" ({r['ref_name']})" if r["ref_name"] else "")
        lines.append((
            r["name"], _fmt_time(r["robotik"]), ref,
            "-" if r["ratio"] is None else f"{r['ratio']:.2f}x",
            ", ".join(target) or "-", _fmt_time(r["robotik"] / r["per"]),
            "yes" if r["ok"] else "NO",
        ))
    widths = [max(len(str(x)) for x in col) for col in zip(header, *lines, strict=False)]
    fmt = "  ".join(f"{{:<{w}}}" for w in widths)
    out = [fmt.format(*header), fmt.format(*("-" * w for w in widths))]
    out += [fmt.format(*row) for row in lines]
    return "\n".join(out)


def format_markdown(rows: list[dict[str, Any]]) -> str:
    """The same table as Markdown (for docs/benchmarks.md)."""
    lines = ["| case | robotik | reference | ratio | target | per item | met |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        target = []
        if r["target"] is not None:
            target.append(f">= {r['target']:g}x")
        if r["max_seconds"] is not None:
            target.append(f"<= {_fmt_time(r['max_seconds'])}/item")
        if r.get("max_extra_seconds") is not None:
            target.append(f"<= reference + {_fmt_time(r['max_extra_seconds'])}")
        ref = _fmt_time(r["reference"]) + (f" ({r['ref_name']})" if r["ref_name"] else "")
        ratio = "-" if r["ratio"] is None else f"{r['ratio']:.2f}x"
        lines.append(f"| {r['name']} | {_fmt_time(r['robotik'])} | {ref} | {ratio} | "
                     f"{', '.join(target) or '-'} | {_fmt_time(r['robotik'] / r['per'])} | "
                     f"{'yes' if r['ok'] else 'NO'} |")
    return "\n".join(lines)
