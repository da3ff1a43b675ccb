"""Data of the transforms exercises: two poses and a point, from a seed."""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["make_variant"]


def make_variant(seed: int | None) -> dict[str, Any]:
    """ZYX Euler angles (rad) and translations (m) of T_0_1 and T_1_2, and a point r_2 (m).

    Examples
    --------
    >>> sorted(make_variant(None))
    ['euler_0_1', 'euler_1_2', 'p_0_1', 'p_1_2', 'r_2']
    """
    if seed is None:
        return {"euler_0_1": [0.5, -0.2, 0.3], "p_0_1": [0.4, 0.1, 0.6],
                "euler_1_2": [-1.0, 0.4, 0.8], "p_1_2": [0.0, 0.25, -0.1],
                "r_2": [0.05, -0.02, 0.1]}
    rng = np.random.default_rng(seed)
    return {"euler_0_1": rng.uniform(-1.5, 1.5, 3).round(3).tolist(),
            "p_0_1": rng.uniform(-1.0, 1.0, 3).round(3).tolist(),
            "euler_1_2": rng.uniform(-1.5, 1.5, 3).round(3).tolist(),
            "p_1_2": rng.uniform(-0.5, 0.5, 3).round(3).tolist(),
            "r_2": rng.uniform(-0.2, 0.2, 3).round(3).tolist()}
