"""The committed notebooks are exactly what jupytext makes of their percent-format sources.

The sources ``examples/notebooks/src/NN_name.py`` are what we edit; the ``.ipynb`` beside
them are paired with jupytext (``examples/notebooks/jupytext.toml``) and regenerated with
``jupytext --sync examples/notebooks/src/*.py``. This test fails when one was edited
without the other, so they cannot drift. (Cell ids are random per generation and carry
no content; they are not compared.)
"""

from __future__ import annotations

from pathlib import Path

import jupytext
import nbformat
import pytest

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = ROOT / "examples" / "notebooks"
SOURCES = sorted((NOTEBOOKS / "src").glob("*.py"))


def content(nb: nbformat.NotebookNode) -> list[tuple[str, str]]:
    return [(cell.cell_type, cell.source) for cell in nb.cells]


def test_every_notebook_has_a_source() -> None:
    assert len(SOURCES) >= 9
    assert ({p.stem for p in NOTEBOOKS.glob("*.ipynb")} == {p.stem for p in SOURCES})


@pytest.mark.parametrize("source", SOURCES, ids=lambda p: p.stem)
def test_notebook_is_generated_from_its_source(source: Path) -> None:
    generated = jupytext.read(source, fmt="py:percent")
    committed = nbformat.read(NOTEBOOKS / f"{source.stem}.ipynb", as_version=4)
    assert content(committed) == content(generated), (
        f"{source.stem}.ipynb differs from its source: run "
        f"jupytext --sync examples/notebooks/src/{source.name}")
    assert committed.metadata.get("kernelspec") == generated.metadata.get("kernelspec")
    for cell in committed.cells:
        assert not cell.get("outputs"), f"{source.stem}.ipynb has outputs; regenerate it"
