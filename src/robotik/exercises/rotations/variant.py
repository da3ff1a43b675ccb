"""Data of the rotations exercises: Euler angles, axes and angles, from a seed."""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["make_variant"]


def make_variant(seed: int | None) -> dict[str, Any]:
    """Euler triples (rad), a gimbal-lock case, an axis-angle pair and a near-180 case.

    Examples
    --------
    >>> make_variant(None)["euler_zyz"][0]
    [0.5235987755982988, 0.7853981633974483, 1.0471975511965976]
    >>> make_variant(1) != make_variant(2)
    True
    """
    if seed is None:
        euler = np.deg2rad([[30.0, 45.0, 60.0], [-120.0, 100.0, 10.0], [170.0, 5.0, -90.0]])
        lock = [0.4, 0.3]
        axis, angle, point = [1.0, -2.0, 0.5], 0.8, [0.3, 0.1, -0.2]
    else:
        rng = np.random.default_rng(seed)
        euler = np.column_stack([rng.uniform(-np.pi, np.pi, 3), rng.uniform(0.1, 3.0, 3),
                                 rng.uniform(-np.pi, np.pi, 3)])
        lock = rng.uniform(-1.5, 1.5, 2).tolist()
        axis = rng.normal(size=3).round(3).tolist()
        angle = float(rng.uniform(0.2, 3.0))
        point = rng.uniform(-1.0, 1.0, 3).round(3).tolist()
    return {"euler_zyz": np.asarray(euler).tolist(), "gimbal_lock_alpha_gamma": lock,
            "axis": axis, "angle": angle, "point": point}
