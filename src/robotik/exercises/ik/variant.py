"""Data of the IK exercises: link lengths, goals and a six-axis pose, from a seed."""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["make_variant"]


def make_variant(seed: int | None) -> dict[str, Any]:
    """Link lengths (m), a reachable goal (m), IRB 1100 joints (rad) and a motion step (rad).

    Examples
    --------
    >>> make_variant(None)["lengths"]
    [0.4, 0.3]
    """
    if seed is None:
        return {"lengths": [0.4, 0.3], "goal": [0.45, 0.3],
                "q_current": [0.3, 0.2, 0.1, 0.4, 0.5, 0.2],
                "step": [0.05, -0.04, 0.03, 0.1, -0.05, 0.2]}
    rng = np.random.default_rng(seed)
    l1, l2 = rng.uniform(0.2, 0.6, 2).round(3)
    r = rng.uniform(abs(l1 - l2) + 0.05, l1 + l2 - 0.05)
    phi = rng.uniform(-np.pi, np.pi)
    q = rng.uniform(-1.0, 1.0, 6)
    q[4] = rng.choice([-1.0, 1.0]) * rng.uniform(0.3, 1.5)      # away from the wrist singularity
    return {"lengths": [float(l1), float(l2)],
            "goal": [float(r * np.cos(phi)), float(r * np.sin(phi))],
            "q_current": q.round(3).tolist(), "step": rng.uniform(-0.05, 0.05, 6).tolist()}
