"""Command line: ``python -m robotik tour [CHAPTER ...]`` (the guided tour) and ``...
exercises`` (coursework).

``python -m robotik tour motion dh`` and ``python -m robotik tour --chapter motion --chapter
dh`` run the same chapters (positional names first, then the ``--chapter`` ones).
"""

from __future__ import annotations

import argparse
import functools
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import ParamSpec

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
    # no choices= on the positional: argparse rejects an empty nargs="*" list against them
    tour.add_argument("names", nargs="*", metavar="CHAPTER",
                      help="run only these chapters (same as --chapter); see the list above")
    tour.add_argument("--chapter", action="append", choices=list(CHAPTERS), metavar="NAME",
                      help="run only this chapter (repeatable); see the list above")
    tour.add_argument("--plots", type=Path, metavar="DIR", help="write the figures as PNG to DIR")
    add_command(sub)
    return parser


#: exit status when the reader of the output goes away, as for a command killed by SIGPIPE
#: (128 + 13), which is what ``yes | head`` and other command-line tools report
EXIT_BROKEN_PIPE = 141


_P = ParamSpec("_P")


def _quiet_on_broken_pipe(run: Callable[_P, int]) -> Callable[_P, int]:
    """``run``, but a reader that stops early (``python -m robotik tour | head``) ends it
    quietly with :data:`EXIT_BROKEN_PIPE` instead of a ``BrokenPipeError`` traceback."""

    @functools.wraps(run)
    def wrapper(*args: _P.args, **kwargs: _P.kwargs) -> int:
        try:
            status = run(*args, **kwargs)
            sys.stdout.flush()  # a closed pipe shows up here at the latest
        except BrokenPipeError:
            # the interpreter flushes stdout once more at exit: let that go to /dev/null
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
            return EXIT_BROKEN_PIPE
        return status

    return wrapper


@_quiet_on_broken_pipe
def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 0
    if args.command == "exercises":
        return run_command(args, sys.stdout)
    chapters = [*args.names, *(args.chapter or [])]
    unknown = [name for name in chapters if name not in CHAPTERS]
    if unknown:
        parser.error(f"argument CHAPTER: invalid choice: {unknown[0]!r} (choose from "
                     f"{', '.join(CHAPTERS)})")
    run_tour(sys.stdout, chapters=chapters or None, plots_dir=args.plots)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
