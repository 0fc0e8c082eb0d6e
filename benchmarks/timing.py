"""Timing helpers shared by the benchmark scripts (tables, never assertions)."""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any


def cpu_s(pid: int) -> float:
    """CPU seconds (user + system) a process has used so far (Linux /proc)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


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


def print_goal_table(rows: list[tuple[str, float, float | None, str]], digits: int = 3) -> None:
    """Rows of (benchmark, seconds, goal seconds or None, note) as an aligned table."""
    width = max(len(r[0]) for r in rows)
    print(f"{'benchmark':<{width}}  {'seconds':>8}  {'goal':>6}  note")
    for name, t, goal, note in rows:
        g = f"{goal:g}" if goal else "-"
        print(f"{name:<{width}}  {t:8.{digits}f}  {g:>6}  {note}")
