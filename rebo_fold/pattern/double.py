"""Concentric double-layer REBO: an outer and an inner tube that must nest.

Both tubes share the axis, the layer height, the layer count, the side count
and the angular phase, so their layer boundaries and waists line up.  The
corner fins stand outward (they lie in the plane of their face, beyond the
corner), so what can touch is the inner tube's sheet, fins included, against
the outer tube's faces.

Clearance is computed in horizontal sections between the sheets' mid-surfaces.
Within one half-layer every point of both sheets moves linearly with height,
so the smallest horizontal gap ``g`` is reached on a layer boundary or a
waist: checking those two sections is exact, not sampled.  The outer tube's
section shrinks or grows by at most ``cot(beta_outer)`` per unit of height,
so no point of the outer sheet is closer than ``g * sin(beta_outer)`` in 3D:
that is the clearance reported and checked (it is the exact 3D gap where the
layer boundaries bind, as for the juggler).  A pair nests when the clearance
is at least half of each sheet plus one sheet thickness of free gap.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import SpecError
from ..tolerances import TOL
from .geometry import side_drop
from .rest_state import corner_frames, rest_state
from .spec import ReboSpec

SHARED = ("n_sides", "n_layers", "layer_height")


def required_clearance(outer: ReboSpec, inner: ReboSpec) -> float:
    """Mid-surface gap for one free sheet thickness between the two sheets (mm)."""
    return 0.5 * (outer.thickness + inner.thickness) + max(outer.thickness, inner.thickness)


def clearance_profile(outer: ReboSpec, inner: ReboSpec) -> dict[str, float]:
    """Smallest horizontal mid-surface gap (mm) at the layer boundaries and at the waists."""
    n = inner.n_sides
    _, _, normal = corner_frames(n)
    slots = np.arange(2 * n + 2)
    out = {}
    for row, name, apothem in ((0, "boundary", outer.geometry.apothem),
                               (1, "waist", outer.geometry.waist_apothem)):
        pts = rest_state(inner, np.full_like(slots, row), slots)[:, :2]
        reach = (pts @ normal.T).max(axis=1)          # support of each point on the outer's sides
        out[name] = float(apothem - reach.max())
    return out


def clearance(outer: ReboSpec, inner: ReboSpec) -> float:
    """Lower bound on the 3D gap between the mid-surfaces (mm); negative if they cross."""
    return min(clearance_profile(outer, inner).values()) * math.sin(outer.geometry.beta)


def _nests(outer: ReboSpec, inner: ReboSpec) -> bool:
    return clearance(outer, inner) >= required_clearance(outer, inner)


def _search(make, good: float, bad: float, steps: int = 60) -> float | None:
    """Bisect between a value that nests and one that does not for the boundary
    value closest to ``bad``; None if ``good`` does not nest either."""
    def ok(v: float) -> bool:
        try:
            return _nests(*make(v))
        except SpecError:
            return False
    if not ok(good):
        return None
    for _ in range(steps):
        mid = 0.5 * (good + bad)
        good, bad = (mid, bad) if ok(mid) else (good, mid)
    return good


@dataclass(frozen=True)
class NestingFix:
    layer: str          # "outer" or "inner"
    parameter: str
    current: float
    value: float        # the smallest change that nests

    def __str__(self) -> str:
        op = ">=" if self.value > self.current else "<="
        return f"{self.layer} {self.parameter} {op} {self.value:.2f}"


def nesting_fixes(outer: ReboSpec, inner: ReboSpec) -> list[NestingFix]:
    """The smallest single-parameter changes that make the pair nest, smallest first.

    Options: enlarge the outer base side (what the paper did), shrink the
    inner base side, or shrink the inner tuck (smaller fins).
    """
    fixes = []
    a_o, a_i, b_i = outer.base_side, inner.base_side, inner.tuck
    up = _search(lambda v: (outer.replace(base_side=v), inner), a_o + 10 * a_i + 100, a_o)
    if up is not None:
        fixes.append(NestingFix("outer", "base_side", a_o, math.ceil(up * 100) / 100))
    smallest = inner.min_small_side + side_drop(inner.n_sides, inner.layer_height, math.radians(inner.cone_angle))
    down = _search(lambda v: (outer, inner.replace(base_side=v)), smallest * (1 + TOL.bound) + TOL.bound, a_i)
    if down is not None:
        fixes.append(NestingFix("inner", "base_side", a_i, math.floor(down * 100) / 100))
    if b_i > 0:
        tuck = _search(lambda v: (outer, inner.replace(tuck=v)), 0.0, b_i)
        if tuck is not None:
            fixes.append(NestingFix("inner", "tuck", b_i, math.floor(tuck * 100) / 100))
    return sorted(fixes, key=lambda f: abs(f.value - f.current) / max(f.current, TOL.bound))


@dataclass(frozen=True)
class DoubleSpec:
    """An outer and an inner REBO glued concentrically (stiffnesses add)."""

    outer: ReboSpec
    inner: ReboSpec

    def __post_init__(self) -> None:
        for name in SHARED:
            a, b = getattr(self.outer, name), getattr(self.inner, name)
            if a != b:
                raise SpecError(f"inner.{name}", f"= {b:g} differs from outer.{name} = {a:g}; "
                                "concentric layers must share it", f"inner.{name} = {a:g}")
        gap, need = self.clearance, required_clearance(self.outer, self.inner)
        if gap < need:
            fixes = nesting_fixes(self.outer, self.inner)
            hint = " or ".join(str(f) for f in fixes) if fixes else None
            raise SpecError("inner", f"does not nest inside outer: clearance {gap:.3f} mm "
                            f"(need >= {need:.3f} mm, one sheet thickness between the sheets)", hint)

    @property
    def clearance(self) -> float:
        """Lower bound on the 3D mid-surface gap between the tubes (mm), see the module doc."""
        return clearance(self.outer, self.inner)

    @property
    def required_clearance(self) -> float:
        return required_clearance(self.outer, self.inner)

    def parts(self) -> dict[str, ReboSpec]:
        return {"outer": self.outer, "inner": self.inner}

    def replace(self, **changes: Any) -> DoubleSpec:
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        return {"outer": self.outer.to_dict(), "inner": self.inner.to_dict()}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> DoubleSpec:
        if not isinstance(data, dict):
            raise SpecError("spring", "must be a table with [outer] and [inner] tables", "[outer] and [inner] tables")
        missing = [k for k in ("outer", "inner") if k not in data]
        if missing:
            raise SpecError(missing[0], "missing table in a double-layer spec", "[outer] and [inner] tables")
        extra = sorted(k for k in data if k not in ("outer", "inner"))
        if extra:
            raise SpecError(extra[0], "is given beside the [outer] and [inner] tables",
                            f"{extra[0]} inside [outer] and [inner]")
        for name in ("outer", "inner"):
            if not isinstance(data[name], dict):
                raise SpecError(name, "must be a table of spec fields", f"[{name}] with cone_angle = 45")
        return cls(outer=ReboSpec.from_dict(data["outer"], "outer."),
                   inner=ReboSpec.from_dict(data["inner"], "inner."))


def design_parts(design: ReboSpec | DoubleSpec, part: str = "both") -> dict[str, ReboSpec]:
    """The single specs of a design keyed by part name (single, outer, inner)."""
    if isinstance(design, DoubleSpec):
        if part == "both":
            return design.parts()
        if part in ("outer", "inner"):
            return {part: design.parts()[part]}
        raise SpecError("part", f"= {part!r} is not a layer of a double design", "part outer, inner or both")
    if part not in ("both", "single"):
        raise SpecError("part", f"= {part!r} needs a double-layer design", "part single, or preset juggler")
    return {"single": design}
