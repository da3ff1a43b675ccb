"""Data of the parallel-robot exercises: a Delta robot, angles and positions, from a seed."""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["make_variant"]


def make_variant(seed: int | None) -> dict[str, Any]:
    """Delta dimensions (m), actuator angles (rad) and an effector height (m).

    Examples
    --------
    >>> make_variant(None)["dimensions"]
    [0.2, 0.05, 0.3, 0.8]
    """
    if seed is None:
        return {"dimensions": [0.2, 0.05, 0.3, 0.8],
                "theta": np.deg2rad([[20.0, 30.0, 40.0], [-10.0, 45.0, 5.0]]).tolist()}
    rng = np.random.default_rng(seed)
    R = float(rng.uniform(0.1, 0.3))
    dims = [round(R, 3), round(float(rng.uniform(0.02, 0.08)), 3),
            round(float(rng.uniform(0.2, 0.4)), 3), round(float(rng.uniform(0.6, 1.0)), 3)]
    return {"dimensions": dims, "theta": rng.uniform(-0.3, 0.9, (2, 3)).round(3).tolist()}
