"""Range checks for every number a user gives: finite, inside a stated range, whole where it counts.

One place so every refusal reads the same: the parameter, its range and a value
inside it (``SpecError``), and never after any work has been done.
"""

from __future__ import annotations

import math
from typing import Any

from .errors import SpecError


def _fmt(x: float) -> str:
    return f"{x:.6g}"


def _range(lo: float, hi: float, lo_open: bool, hi_open: bool, unit: str) -> str:
    left, right = "(" if lo_open else "[", ")" if hi_open else "]"
    return f"{left}{_fmt(lo)}, {_fmt(hi)}{right}{' ' + unit if unit else ''}"


def number(value: Any, name: str, lo: float, hi: float, *, lo_open: bool = False, hi_open: bool = False,
           unit: str = "", example: float | None = None) -> float:
    """``value`` as a float if it is a finite number in the range, else a SpecError."""
    bounds = _range(lo, hi, lo_open, hi_open, unit)
    good = example if example is not None else _inside(lo, hi)
    hint = f"{name} = {_fmt(good)}"
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SpecError(name, f"= {value!r} is not a number; it must lie in {bounds}", hint)
    v = float(value)
    if not math.isfinite(v):
        raise SpecError(name, f"= {v} is not a finite number; it must lie in {bounds}", hint)
    if v < lo or v > hi or (lo_open and v == lo) or (hi_open and v == hi):
        near = min(max(v, lo), hi) if not (lo_open or hi_open) else good
        raise SpecError(name, f"= {_fmt(v)} is outside {bounds}", f"{name} = {_fmt(near)}")
    return v


def whole(value: Any, name: str, lo: int, hi: int, *, example: int | None = None) -> int:
    """``value`` as an int if it is a whole number in [lo, hi], else a SpecError."""
    good = example if example is not None else lo
    ok = not isinstance(value, bool) and (isinstance(value, int) or
                                           (isinstance(value, float) and math.isfinite(value) and value.is_integer()))
    if not ok:
        raise SpecError(name, f"= {value!r} must be a whole number in [{lo}, {hi}]", f"{name} = {good}")
    v = int(value)
    if not lo <= v <= hi:
        raise SpecError(name, f"= {v} is outside [{lo}, {hi}]", f"{name} = {min(max(v, lo), hi)}")
    return v


def _inside(lo: float, hi: float) -> float:
    """A round value inside a range, for a hint."""
    if lo <= 1.0 <= hi:
        return 1.0
    return lo if lo > 0 else hi
