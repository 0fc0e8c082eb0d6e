"""Timing helpers shared by the benchmark scripts (tables, never assertions)."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any


def timed(fn: Callable[[], Any], repeat: int = 3) -> tuple[float, Any]:
    """Best wall time (s) over ``repeat`` runs, and the last run's result."""
    best, value = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        value = fn()
        best = min(best, time.perf_counter() - t0)
    return best, value


def best_of(fn: Callable[[], Any], repeat: int = 3) -> float:
    """Best wall time (s) over ``repeat`` runs."""
    return timed(fn, repeat)[0]
