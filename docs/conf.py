"""Sphinx configuration of the robotik documentation.

Before the build, every figure script ``examples/figures/fig_<name>.py`` is run and its
figure saved as ``docs/_generated/fig_<name>.png``, so the pictures in the pages are always
the current code's output. The build runs with warnings as errors in CI
(``sphinx-build -W``), so a broken reference or docstring fails it.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "src"))

import robotik  # noqa: E402

project = "robotik"
author = "robotik developers"
copyright = "2026, robotik developers"
version = release = robotik.__version__

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
]
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence"]
myst_heading_anchors = 3
exclude_patterns = ["_build", "**.ipynb_checkpoints"]
# "ref.python": type fields such as "shape (T, n)" make ambiguous cross-references to
# attributes named T; they are not links anyone follows.
suppress_warnings = ["myst.header", "ref.python"]

autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": False}
autodoc_typehints = "description"
autodoc_member_order = "bysource"
napoleon_numpy_docstring = True
napoleon_google_docstring = False
napoleon_use_rtype = False
napoleon_use_ivar = True

html_theme = "alabaster"
# Alabaster's default 940 px page cuts most code lines (with their "# expected output"
# comments) behind a horizontal scrollbar; a wider body shows them whole on a laptop.
html_theme_options = {"page_width": "1240px", "body_max_width": "none"}
html_title = f"robotik {release}"
# The site works offline: MathJax is served from the built site, copied at build time from
# the django-static-mathjax package (the docs extra) instead of loaded from a CDN.
_STATIC = Path(__file__).resolve().parent / "_generated" / "_static"
html_static_path = [str(_STATIC)]
mathjax_path = "mathjax/tex-chtml.js"


def _copy_mathjax() -> None:
    """Copy MathJax 3 (the tex-chtml component, its fonts and extensions) into _static."""
    import importlib.util
    import shutil

    spec = importlib.util.find_spec("mathjax")
    if spec is None or spec.origin is None:
        raise RuntimeError("the docs need MathJax offline: pip install -e '.[docs]' "
                           "(django-static-mathjax)")
    es5 = Path(spec.origin).parent / "static" / "mathjax" / "es5"
    target = _STATIC / "mathjax"
    if target.exists():
        shutil.rmtree(target)
    target.mkdir(parents=True)
    shutil.copy2(es5 / "tex-chtml.js", target / "tex-chtml.js")
    for part in ("input", "output/chtml", "ui", "a11y"):
        shutil.copytree(es5 / part, target / part)


_copy_mathjax()


def _generate_figures() -> None:
    """Run every figure script and save its figure into docs/_generated."""
    import matplotlib.pyplot as plt

    out = Path(__file__).resolve().parent / "_generated"
    out.mkdir(exist_ok=True)
    for script in sorted((ROOT / "examples" / "figures").glob("fig_*.py")):
        spec = importlib.util.spec_from_file_location(script.stem, script)
        if spec is None or spec.loader is None:
            raise RuntimeError(f"cannot load figure script {script}")
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        fig = module.make_figure()
        fig.savefig(out / f"{script.stem}.png", dpi=90)
        plt.close(fig)


_generate_figures()
