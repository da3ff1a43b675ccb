"""robotik: robotics for teaching.

robotik follows the notation of the course formula sheet (Roboterkinematik):
rotations and homogeneous transforms, serial robots (Denavit-Hartenberg and URDF),
forward and inverse kinematics, Jacobians, dynamics, parallel robots, Kalman filters
and mobile-robot planning.

Subpackages are imported on first use, so ``import robotik`` alone is instant and
``robotik.models``, ``robotik.rotations``, ... work right after it (``dir(robotik)``
lists them)::

    >>> import robotik
    >>> robotik.models.ur5().n_joints
    6
    >>> import robotik.rotations as rot
    >>> rot.rot_z(0.0).shape
    (3, 3)

The core needs only numpy and scipy; ``robotik.plotting`` needs matplotlib and
``robotik.interop.pinocchio`` needs Pinocchio.
"""

import os as _os
from importlib import import_module as _import_module
from types import ModuleType as _ModuleType

__version__ = "0.1.0"

__all__ = ["__version__"]



def _public_submodules() -> frozenset[str]:
    """The subpackages and modules of robotik whose names have no leading underscore."""
    names = set()
    for folder in __path__:
        for entry in _os.scandir(folder):
            if entry.name.startswith(("_", ".")):
                continue
            if entry.is_dir() and _os.path.isfile(_os.path.join(entry.path, "__init__.py")):
                names.add(entry.name)
            elif entry.is_file() and entry.name.endswith(".py"):
                names.add(entry.name[:-3])
    return frozenset(names)


#: The public subpackages and modules, imported on first attribute access (PEP 562).
_SUBMODULES = _public_submodules()


def __getattr__(name: str) -> _ModuleType:
    if name in _SUBMODULES:
        return _import_module(f"{__name__}.{name}")  # the import also sets the attribute
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *_SUBMODULES})
