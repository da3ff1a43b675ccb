"""Fail when a page of the built documentation loads a script or stylesheet from the web.

Usage: ``python docs/check_offline.py docs/_build/html`` (CI runs it after the docs build).
The site must work without internet: MathJax is served from ``_static`` (see ``conf.py``),
and the animations' player has no CDN icons (``robotik.plotting``).
"""

from __future__ import annotations

import sys
from html.parser import HTMLParser
from pathlib import Path

EXTERNAL = ("http://", "https://", "//")


class _Resources(HTMLParser):
    """Collects the ``src`` of scripts and the ``href`` of stylesheets of one page."""

    def __init__(self) -> None:
        super().__init__()
        self.found: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = dict(attrs)
        if tag == "script" and a.get("src"):
            self.found.append(str(a["src"]))
        if tag == "link" and "stylesheet" in (a.get("rel") or "") and a.get("href"):
            self.found.append(str(a["href"]))


def external_resources(html: str) -> list[str]:
    """The scripts and stylesheets of a page that are loaded from another host.

    >>> external_resources('<script src="_static/x.js"></script>')
    []
    >>> external_resources('<link rel="stylesheet" href="https://cdn.example/a.css">')
    ['https://cdn.example/a.css']
    """
    parser = _Resources()
    parser.feed(html)
    return [url for url in parser.found if url.strip().lower().startswith(EXTERNAL)]


def missing_resources(html: str, folder: Path) -> list[str]:
    """The site's own scripts and stylesheets of a page (in ``folder``) that do not exist.

    A page that points to ``_static/mathjax/tex-chtml.js`` when the docs build did not copy
    MathJax shows raw formulas offline as surely as one that loads it from a CDN.
    """
    parser = _Resources()
    parser.feed(html)
    missing = []
    for url in parser.found:
        if url.strip().lower().startswith(EXTERNAL):
            continue
        path = url.split("#", 1)[0].split("?", 1)[0]
        if path and not (folder / path).exists():
            missing.append(url)
    return missing


def check_site(root: Path) -> list[str]:
    """One line ``page: url`` per external script or stylesheet in the site at ``root``,
    and ``page: missing url`` per script or stylesheet of the site that is not there."""
    problems = []
    pages = sorted(root.rglob("*.html"))
    if not pages:
        return [f"{root}: no HTML pages (build the docs first)"]
    for page in pages:
        html = page.read_text(encoding="utf-8", errors="replace")
        for url in external_resources(html):
            problems.append(f"{page.relative_to(root)}: {url}")
        for url in missing_resources(html, page.parent):
            problems.append(f"{page.relative_to(root)}: missing {url}")
    return problems


def main(argv: list[str]) -> int:
    root = Path(argv[0] if argv else "docs/_build/html")
    problems = check_site(root)
    for line in problems:
        print(line)
    print(f"{len(problems)} external or missing scripts or stylesheets in {root}")
    return 1 if problems else 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
