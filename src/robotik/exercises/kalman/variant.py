"""Data of the Kalman exercises: a model, noise levels and a measurement, from a seed."""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["make_variant"]


def make_variant(seed: int | None) -> dict[str, Any]:
    """Time step (s), noise standard deviations, a state, covariance and measurement.

    Examples
    --------
    >>> make_variant(None)["dt"]
    0.1
    """
    if seed is None:
        return {"dt": 0.1, "sigma_acceleration": 0.5, "sigma_position": 0.2,
                "x": [1.0, 0.5], "P_diagonal": [0.3, 0.2], "u": [0.4], "z": [1.2]}
    rng = np.random.default_rng(seed)
    return {"dt": round(float(rng.uniform(0.02, 0.5)), 3),
            "sigma_acceleration": round(float(rng.uniform(0.1, 2.0)), 3),
            "sigma_position": round(float(rng.uniform(0.05, 1.0)), 3),
            "x": rng.uniform(-2.0, 2.0, 2).round(3).tolist(),
            "P_diagonal": rng.uniform(0.05, 1.0, 2).round(3).tolist(),
            "u": rng.uniform(-1.0, 1.0, 1).round(3).tolist(),
            "z": rng.uniform(-2.0, 2.0, 1).round(3).tolist()}
