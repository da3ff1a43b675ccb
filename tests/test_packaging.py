"""The release artefacts: sdist and wheel build, pass ``twine check``, hold what they should,
and the wheel installed in a fresh virtual environment imports every subpackage."""

from __future__ import annotations

import importlib.util
import os
import re
import shutil
import subprocess
import sys
import sysconfig
import tarfile
import zipfile
from pathlib import Path

import pytest

try:
    import tomllib
except ImportError:  # Python 3.10 (pytest needs tomli there)
    import tomli as tomllib

ROOT = Path(__file__).resolve().parent.parent
SRC = ROOT / "src" / "robotik"
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())
#: what a copy of the source tree leaves out (virtual environments, caches, build output)
NOT_SOURCE = shutil.ignore_patterns(".git", ".venv*", "__pycache__", "*.py[cod]", "build",
                                    "dist", "*.egg-info", "_build", "_generated", ".*_cache",
                                    ".hypothesis", ".ipynb_checkpoints")
ENV = {**os.environ, "PIP_DISABLE_PIP_VERSION_CHECK": "1", "PIP_NO_INPUT": "1"}


def run(*args: str | Path, cwd: Path | None = None) -> str:
    proc = subprocess.run([str(a) for a in args], capture_output=True, text=True, cwd=cwd,
                          env=ENV, timeout=600, check=False)
    assert proc.returncode == 0, f"{args} failed:\n{proc.stdout}\n{proc.stderr}"
    return proc.stdout


def public_subpackages() -> set[str]:
    return {p.name for p in SRC.iterdir()
            if (p / "__init__.py").is_file() and not p.name.startswith("_")}


@pytest.fixture(scope="module")
def dist(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """sdist and wheel of a clean copy of the source tree (the wheel is built from the sdist,
    so a file missing from the sdist breaks the wheel too); no build isolation, offline."""
    base = tmp_path_factory.mktemp("packaging")
    tree = base / "robotik"
    shutil.copytree(ROOT, tree, ignore=NOT_SOURCE)
    run(sys.executable, "-m", "build", "--no-isolation", "--outdir", base / "dist", tree)
    return base / "dist"


def only(folder: Path, pattern: str) -> Path:
    found = sorted(folder.glob(pattern))
    assert len(found) == 1, found
    return found[0]


def test_twine_check_passes(dist: Path) -> None:
    out = run(sys.executable, "-m", "twine", "check", "--strict", *sorted(dist.iterdir()))
    assert out.count("PASSED") == 2, out


def test_sdist_holds_tests_docs_examples_and_no_build_debris(dist: Path) -> None:
    sdist = only(dist, "robotik-*.tar.gz")
    with tarfile.open(sdist) as tar:
        names = {name.split("/", 1)[1] for name in tar.getnames() if "/" in name}
    for needed in ("pyproject.toml", "README.md", "LICENSE", "CHANGELOG.md", "MANIFEST.in",
                   "conftest.py", "tests/conftest.py", "tests/test_packaging.py",
                   "docs/conf.py", "docs/index.md", "examples/figures/fig_rotations_zyz.py",
                   "examples/exercises/README.md", "benchmarks/run.py",
                   "src/robotik/py.typed"):
        assert needed in names, needed
    tracked = {p.relative_to(ROOT).as_posix() for p in (ROOT / "tests").rglob("*.py")
               if "__pycache__" not in p.parts}
    assert tracked <= names  # every test module
    assert len([n for n in names if n.startswith("examples/notebooks/src/")]) >= 9
    assert not [n for n in names if "__pycache__" in n or n.startswith((".venv", "docs/_build"))]


def test_wheel_holds_the_package_and_its_data_only(dist: Path) -> None:
    wheel = only(dist, "robotik-*-py3-none-any.whl")
    with zipfile.ZipFile(wheel) as zf:
        names = set(zf.namelist())
        metadata = zf.read(next(n for n in names if n.endswith(".dist-info/METADATA"))).decode()
    assert {n.split("/")[0] for n in names} == {"robotik", wheel.name.split("-py3")[0]
                                               + ".dist-info"}
    for sub in public_subpackages():
        assert f"robotik/{sub}/__init__.py" in names, sub
    # every package-data pattern matches a real file, and that file is in the wheel
    for pattern in PYPROJECT["tool"]["setuptools"]["package-data"]["robotik"]:
        matches = sorted(SRC.glob(pattern))
        assert matches, f"package-data pattern {pattern!r} matches no file"
        for path in matches:
            assert f"robotik/{path.relative_to(SRC).as_posix()}" in names
    # the metadata a user sees on the package index
    for dep in PYPROJECT["project"]["dependencies"]:
        assert f"Requires-Dist: {dep}" in metadata
    for key in ("Documentation", "Source", "Changelog"):
        assert re.search(rf"^Project-URL: {key}, https://", metadata, re.MULTILINE), key
    assert "Classifier: Programming Language :: Python :: 3.10" in metadata
    assert "Classifier: Development Status :: " in metadata
    assert "Requires-Python: >=3.10" in metadata


def test_wheel_in_a_fresh_venv_imports_every_subpackage(dist: Path, tmp_path: Path) -> None:
    """The wheel alone (no source tree on the path); numpy, scipy, ... come from the test
    environment's site-packages, added after the fresh venv's own (a .pth file)."""
    wheel = only(dist, "robotik-*-py3-none-any.whl")
    venv = tmp_path / "venv"
    python = venv / ("Scripts/python.exe" if os.name == "nt" else "bin/python")
    if importlib.util.find_spec("pip") is not None:  # this environment's pip installs there
        run(sys.executable, "-m", "venv", "--without-pip", venv)
        pip = [sys.executable, "-m", "pip", "--python", python]
    else:  # e.g. a venv made by uv: the fresh venv brings its own pip (offline, ensurepip)
        run(sys.executable, "-m", "venv", venv)
        pip = [python, "-m", "pip"]
    run(*pip, "install", "--quiet", "--no-deps", "--no-index", wheel)
    own = Path(run(python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])")
               .strip())
    ours = {sysconfig.get_paths()[key] for key in ("purelib", "platlib")}
    (own / "zz_test_environment.pth").write_text(
        "".join(f"import site; site.addsitedir({path!r})\n" for path in sorted(ours)))
    code = (
        "import importlib, pkgutil, robotik\n"
        "names = sorted(m.name for m in pkgutil.walk_packages(robotik.__path__, 'robotik.')\n"
        "               if not any(p.startswith('_') for p in m.name.split('.')))\n"
        "for name in names:\n"
        "    importlib.import_module(name)\n"
        "print(robotik.__file__)\n"
        "print(' '.join(names))\n"
    )
    location, imported = run(python, "-c", code, cwd=tmp_path).splitlines()
    assert Path(location).is_relative_to(venv), location  # the wheel's copy, not the source
    names = set(imported.split())
    assert {f"robotik.{sub}" for sub in public_subpackages()} <= names
    assert {"robotik.errors", "robotik.testing", "robotik.interop.pinocchio"} <= names
