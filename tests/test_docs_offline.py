"""The docs site and the animation player work without internet.

The built site itself is checked by ``docs/check_offline.py`` in CI right after the docs
build (building the docs a second time here would double that cost); these tests check the
checker, the docs configuration and the player.
"""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def load_checker():  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location("check_offline", ROOT / "docs" /
                                                  "check_offline.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_checker_finds_cdn_scripts_and_stylesheets(tmp_path: Path) -> None:
    checker = load_checker()
    (tmp_path / "_static" / "mathjax").mkdir(parents=True)
    (tmp_path / "_static" / "mathjax" / "tex-chtml.js").write_text("")
    (tmp_path / "_static" / "alabaster.css").write_text("")
    (tmp_path / "ok.html").write_text(
        '<script src="_static/mathjax/tex-chtml.js"></script>'
        '<link rel="stylesheet" href="_static/alabaster.css?v=1"><a href="https://x.org">link</a>')
    assert checker.check_site(tmp_path) == []
    (tmp_path / "bad.html").write_text(
        '<script defer src="https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js">'
        '</script><link rel="stylesheet" href="//fonts.example/x.css">')
    assert checker.check_site(tmp_path) == [
        "bad.html: https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js",
        "bad.html: //fonts.example/x.css"]
    assert checker.main([str(tmp_path)]) == 1


def test_checker_finds_the_sites_own_missing_scripts(tmp_path: Path) -> None:
    # a docs build without the docs extra's MathJax copy points to a file that is not there
    checker = load_checker()
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "page.html").write_text(
        '<script src="../_static/mathjax/tex-chtml.js"></script>')
    assert checker.check_site(tmp_path) == [
        "sub/page.html: missing ../_static/mathjax/tex-chtml.js"]
    (tmp_path / "_static" / "mathjax").mkdir(parents=True)
    (tmp_path / "_static" / "mathjax" / "tex-chtml.js").write_text("")
    assert checker.check_site(tmp_path) == []


def test_docs_serve_mathjax_from_the_site() -> None:
    # the docs build copies MathJax from the docs extra's django-static-mathjax into _static
    # (conf.py refuses to build without it) and the built site is checked for missing files
    # by docs/check_offline.py in CI; here: the configuration and the extra that provides it
    conf = (ROOT / "docs" / "conf.py").read_text()
    assert re.search(r'^mathjax_path = "mathjax/tex-chtml.js"$', conf, re.M)
    assert 'find_spec("mathjax")' in conf and '"static" / "mathjax" / "es5"' in conf
    pyproject = (ROOT / "pyproject.toml").read_text()
    docs_extra = re.search(r"^docs = \[(.*?)\]", pyproject, re.M | re.S)
    assert docs_extra is not None and '"django-static-mathjax' in docs_extra.group(1)


def test_animation_player_has_no_cdn_and_visible_buttons() -> None:
    import matplotlib.pyplot as plt

    from robotik.plotting import animate_vehicle

    s = np.linspace(0.0, 1.0, 3)
    anim = animate_vehicle(np.stack([s, s, 0 * s], axis=1), interval=100)
    html = anim.to_jshtml()
    plt.close(anim.figure)
    assert load_checker().external_resources(html) == []
    assert "font-awesome" not in html and 'class="fa ' not in html
    buttons = re.findall(r'<button title="([^"]+)"[^>]*>\s*([^<\s]+)\s*</button>', html)
    assert dict(buttons)["Play"] == "\u25b6" and dict(buttons)["Pause"] == "||"
    assert len(buttons) == 9
    assert anim._repr_html_ is not None
