"""Data of the dynamics exercises: a drive, its motion and forces, an arm, from a seed."""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["make_variant"]


def make_variant(seed: int | None) -> dict[str, Any]:
    """Drive mass (kg), friction (N s/m, N), weight (N), motions and an arm (m, kg, rad).

    Examples
    --------
    >>> make_variant(None)["mass"]
    10.0
    """
    if seed is None:
        return {"mass": 10.0, "viscous": 2.0, "coulomb": 5.0, "weight": 19.62,
                "a": [1.0, -0.5, 2.0, 0.0], "v": [0.5, -1.0, 0.0, -0.2],
                "lengths": [0.4, 0.3], "masses": [2.0, 1.5], "q": [0.3, 0.5]}
    rng = np.random.default_rng(seed)
    return {"mass": round(float(rng.uniform(1.0, 20.0)), 2),
            "viscous": round(float(rng.uniform(0.5, 5.0)), 2),
            "coulomb": round(float(rng.uniform(1.0, 10.0)), 2),
            "weight": round(float(rng.choice([0.0, 1.0]) * rng.uniform(5.0, 50.0)), 2),
            "a": rng.uniform(-2.0, 2.0, 4).round(2).tolist(),
            "v": [*rng.uniform(-1.0, 1.0, 3).round(2).tolist(), 0.0],
            "lengths": rng.uniform(0.2, 0.6, 2).round(3).tolist(),
            "masses": rng.uniform(0.5, 3.0, 2).round(2).tolist(),
            "q": rng.uniform(-np.pi, np.pi, 2).round(3).tolist()}
