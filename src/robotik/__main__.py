"""Command line: ``python -m robotik tour`` (the guided tour) and ``... exercises`` (coursework)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import robotik
from robotik.exercises import add_command, run_command
from robotik.tour import CHAPTERS, run_tour


def build_parser() -> argparse.ArgumentParser:
    chapters = "\n".join(f"  {name:<12} {desc}" for name, (_, desc) in CHAPTERS.items())
    parser = argparse.ArgumentParser(
        prog="python -m robotik",
        description="robotik: robotics for teaching, following the course formula sheet.",
    )
    parser.add_argument("--version", action="version", version=f"robotik {robotik.__version__}")
    sub = parser.add_subparsers(dest="command")
    tour = sub.add_parser(
        "tour", help="guided run through the formula sheet",
        description="Guided run through the formula sheet.\n\nchapters:\n" + chapters,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    tour.add_argument("--chapter", action="append", choices=list(CHAPTERS), metavar="NAME",
                      help="run only this chapter (repeatable); see the list below")
    tour.add_argument("--plots", type=Path, metavar="DIR", help="write the figures as PNG to DIR")
    add_command(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 0
    if args.command == "exercises":
        return run_command(args, sys.stdout)
    run_tour(sys.stdout, chapters=args.chapter, plots_dir=args.plots)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
