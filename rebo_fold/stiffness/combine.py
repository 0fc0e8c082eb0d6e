"""Combining springs (N/m): concentric layers and robot legs in parallel, stacks in series."""

from __future__ import annotations

import math
from collections.abc import Iterable


def _values(stiffnesses: Iterable[float]) -> list[float]:
    ks = [float(k) for k in stiffnesses]
    if not ks:
        raise ValueError("need at least one stiffness")
    for k in ks:
        if not (math.isfinite(k) and k > 0):
            raise ValueError(f"stiffness must be finite and > 0 N/m, got {k}")
    return ks


def parallel(*stiffnesses: float) -> float:
    """Springs sharing one displacement (concentric layers, the juggler's three legs): K = sum K_i."""
    return sum(_values(stiffnesses))


def series(*stiffnesses: float) -> float:
    """Springs sharing one force (REBOs stacked end to end): 1/K = sum 1/K_i."""
    return 1.0 / sum(1.0 / k for k in _values(stiffnesses))


def robot_stiffness(spring: float, n_springs: int = 3) -> float:
    """K_es of a platform on ``n_springs`` equal springs in parallel (the juggler: 3 K_s)."""
    if n_springs < 1:
        raise ValueError("n_springs must be >= 1")
    return parallel(*([spring] * n_springs))
