"""Data of the Jacobian exercises: arm lengths, joint angles and speeds, from a seed."""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["make_variant"]


def make_variant(seed: int | None) -> dict[str, Any]:
    """Lengths (m), planar joints (rad), six-axis joints (rad) and speeds (rad/s).

    Examples
    --------
    >>> make_variant(None)["q_planar"]
    [0.3, 0.9]
    """
    if seed is None:
        return {"lengths": [0.4, 0.3], "q_planar": [0.3, 0.9],
                "q": [0.2, -0.3, 0.4, 0.5, 0.7, -0.2], "qd": [0.5, -0.2, 0.3, 1.0, -0.4, 0.8]}
    rng = np.random.default_rng(seed)
    return {"lengths": rng.uniform(0.2, 0.6, 2).round(3).tolist(),
            "q_planar": rng.uniform(-2.5, 2.5, 2).round(3).tolist(),
            "q": rng.uniform(-1.2, 1.2, 6).round(3).tolist(),
            "qd": rng.uniform(-1.0, 1.0, 6).round(3).tolist()}
