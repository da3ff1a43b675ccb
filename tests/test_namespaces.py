"""Public namespaces: ``import robotik`` reaches every subpackage, and every public module
shows exactly its ``__all__`` (plus its subpackages), no stray helper names."""

from __future__ import annotations

import importlib
import pkgutil
import subprocess
import sys
from types import ModuleType

import numpy as np
import pytest

import robotik
from robotik.errors import RobotikError, SingularityError

#: Stray names still in modules that another engineer is rewriting right now (issue 18:
#: robotik.testing and robotik.symbolic). The test asserts them exactly, so it fails as
#: soon as they are cleaned up (then drop the entry) or a new stray name appears.
PENDING: dict[str, set[str]] = {}
#: course material below these packages (each exercise's task, solution and grading files,
#: which students copy and run as scripts), not library namespaces
NOT_API = ("robotik.exercises.",)


def public_modules() -> list[str]:
    """Every module of robotik whose dotted name has no part with a leading underscore."""
    names = ["robotik"]
    for info in pkgutil.walk_packages(robotik.__path__, "robotik."):
        if not any(part.startswith("_") for part in info.name.split(".")) and not (
                info.name.startswith(NOT_API)):
            names.append(info.name)
    return sorted(names)


def public_submodules(module: ModuleType) -> set[str]:
    path = getattr(module, "__path__", None)
    if path is None:
        return set()
    return {info.name for info in pkgutil.iter_modules(path) if not info.name.startswith("_")}


def test_every_subpackage_is_found() -> None:
    names = set(public_modules())
    for sub in ("rotations", "transforms", "kinematics", "dynamics", "robots", "models",
                "parallel", "estimation", "vehicles", "mobile", "plotting", "interop", "tour",
                "errors", "testing"):
        assert f"robotik.{sub}" in names


@pytest.mark.parametrize("name", public_modules())
def test_public_names_are_all_plus_subpackages(name: str) -> None:
    module = importlib.import_module(name)
    exported = list(getattr(module, "__all__", ()))
    assert len(exported) == len(set(exported)), f"{name}.__all__ has duplicates"
    for item in exported:
        assert hasattr(module, item), f"{name}.__all__ names {item!r}, which does not resolve"
    # (names that are no identifiers, such as "@py_builtins", are pytest's assertion rewriting
    # of a module that it also collected for its doctests)
    shown = {n for n in dir(module) if not n.startswith("_") and n.isidentifier()}
    subs = public_submodules(module)
    stray = shown - set(exported) - subs
    assert stray == PENDING.get(name, set()), f"stray public names in {name}: {sorted(stray)}"
    assert set(exported) - {"__version__"} <= shown


def test_import_robotik_alone_reaches_subpackages_lazily() -> None:
    code = (
        "import sys, robotik\n"
        "assert 'robotik.models' not in sys.modules and 'matplotlib' not in sys.modules\n"
        "assert {'models', 'rotations', 'plotting', 'mobile'} <= set(dir(robotik))\n"
        "print(robotik.models.ur5().n_joints, robotik.rotations.rot_z(0.0).shape)\n"
        "assert 'matplotlib' not in sys.modules and 'robotik.plotting' not in sys.modules\n"
        "try:\n"
        "    robotik.nonsense\n"
        "except AttributeError as exc:\n"
        "    print(exc)\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120, check=False)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines() == ["6 (3, 3)", "module 'robotik' has no attribute 'nonsense'"]


def test_vehicle_models_still_import_from_mobile() -> None:
    from robotik.mobile import Bicycle
    from robotik.vehicles import Bicycle as VehicleBicycle

    assert Bicycle is VehicleBicycle
    with pytest.raises(AttributeError, match=r"module 'robotik\.mobile' has no attribute 'Car'"):
        robotik.mobile.Car  # noqa: B018


def test_singularity_error_is_numpys_linalg_error() -> None:
    assert issubclass(SingularityError, np.linalg.LinAlgError)
    assert issubclass(SingularityError, RobotikError)
    from robotik.dynamics import cholesky_solve

    with pytest.raises(np.linalg.LinAlgError, match="positive definite") as exc:
        cholesky_solve([[1.0, 0.0], [0.0, 0.0]], [1.0, 1.0])
    assert isinstance(exc.value, SingularityError)
