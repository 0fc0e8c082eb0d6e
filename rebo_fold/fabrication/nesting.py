"""Nesting: place every copy of every part of one material on as few sheets as possible.

Each copy is a rectangle *cell*: the part's footprint, a label band below it
for its engraved label, and the part gap.  The usable area is the sheet less
its margins, plus one gap (the last cell's gap may fall in the margin).
Labels stay horizontal (the 2D model's texts have no angle), so three
orientation policies are tried:

* ``free``: the packer may turn each part that allows it; its cell reserves
  the band below *and* beside the part, so the label fits either way;
* ``as-drawn`` and ``turned``: the part is turned (or not) beforehand, and
  its cell reserves the band below only.

All parts get the same policy, and with up to three distinct turnable parts
every mix of policies is tried as well.

Cells are packed with rectpack (MaxRects, Skyline and Guillotine heuristics,
bin first fit, several sort orders).  The packing with the fewest sheets
wins, ties broken by the emptiest last sheet, then the most compact sheets,
then the fixed strategy order, so the result is deterministic.  Sizes are
packed as integers of 0.01 mm, rounded so a cell never shrinks.  Parts fill
each sheet from the top.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import SpecError
from .beds import Size

QUANTUM = 100          # packing grid: 1/QUANTUM mm
POLICIES = ("free", "as-drawn", "turned")


@dataclass(frozen=True)
class Item:
    """One copy of a part, as the packer sees it (footprint size in mm)."""

    part: str
    copy: int
    width: float
    height: float
    rotate: bool = True

    def __post_init__(self) -> None:
        if not (self.width > 0 and self.height > 0):
            raise SpecError(f"part {self.part}", f"has an empty footprint {self.width:g} x {self.height:g} mm")


@dataclass(frozen=True)
class Placement:
    """Where one copy went: sheet index, footprint box on the sheet (mm), turned or not."""

    part: str
    copy: int
    sheet: int
    x: float            # lower-left corner of the part's footprint on the sheet
    y: float
    width: float        # footprint size on the sheet (after turning)
    height: float
    rotated: bool       # turned 90 degrees counter-clockwise
    label_y: float      # the label band is [label_y, y)
    label_width: float  # room for the label, from x

    @property
    def box(self) -> tuple[float, float, float, float]:
        return self.x, self.y, self.x + self.width, self.y + self.height


@dataclass(frozen=True)
class Layout:
    """The packing of one material: every placement, the sheet and its settings."""

    sheet: Size
    margin: float
    gap: float
    band: float
    placements: tuple[Placement, ...]
    sheet_count: int
    strategy: str

    def on_sheet(self, index: int) -> list[Placement]:
        return [p for p in self.placements if p.sheet == index]


@dataclass(frozen=True)
class _Cell:
    width: float        # mm, band and gap included
    height: float
    turned: bool        # turned before packing
    free: bool          # the packer may turn it
    label_width: float  # room for the label beside the footprint's width


def _cell(item: Item, policy: str, gap: float, band: float) -> _Cell:
    w, h = item.width, item.height
    if item.rotate and policy == "free":
        side = band if band > 0 else 0.0
        return _Cell(w + side + gap, h + band + gap, False, True, side)
    if item.rotate and policy == "turned":
        return _Cell(h + gap, w + band + gap, True, False, 0.0)
    return _Cell(w + gap, h + band + gap, False, False, 0.0)


def usable(sheet: Size, margin: float, gap: float) -> tuple[float, float]:
    return sheet.width - 2 * margin + gap, sheet.height - 2 * margin + gap


def lower_bound(items: Sequence[Item], sheet: Size, margin: float, gap: float, band: float = 0.0) -> int:
    """No packing needs fewer sheets than the smallest cells' total area over the usable area."""
    uw, uh = usable(sheet, margin, gap)
    area = sum((i.width + gap) * (i.height + band + gap) for i in items)
    return max(1, math.ceil(area / (uw * uh) - 1e-9))


def _fits(c: _Cell, uw: float, uh: float) -> bool:
    return (c.width <= uw + 1e-9 and c.height <= uh + 1e-9) or \
        (c.free and c.height <= uw + 1e-9 and c.width <= uh + 1e-9)


def _refuse(item: Item, sheet: Size, margin: float, gap: float, band: float) -> SpecError:
    uw, uh = usable(sheet, margin, gap)
    w, h = item.width, item.height + band
    return SpecError(f"part {item.part}", f"is {w:.1f} x {h:.1f} mm with its label band, larger than the usable "
                     f"{uw - gap:.1f} x {uh - gap:.1f} mm of sheet {sheet} with {margin:g} mm margins"
                     + ("" if item.rotate else " (rotation not allowed)"),
                     f"a sheet of at least {w + 2 * margin:.0f} x {h + 2 * margin:.0f} mm"
                     + (f" (or {item.height + 2 * margin:.0f} x {item.width + band + 2 * margin:.0f})"
                        if item.rotate else "") + ", or smaller machine.margin")


MIXED_PARTS = 3        # up to this many distinct turnable parts, every per-part policy mix is tried
MIXED_STRIDE = 3       # ... each with every third packing strategy (the uniform policies get all)


def _assignments(items: Sequence[Item]) -> list[dict[str, str]]:
    """Orientation policy per turnable part: the uniform ones first, then (few parts) every mix."""
    names = list(dict.fromkeys(it.part for it in items if it.rotate))
    if not names:
        return [{}]
    out = [{n: p for n in names} for p in POLICIES]
    if len(names) <= MIXED_PARTS:
        out += [dict(zip(names, combo)) for combo in itertools.product(POLICIES, repeat=len(names))
                if len(set(combo)) > 1]
    return out


def _strategies():
    import rectpack as rp

    algos = [("maxrects-bssf", rp.MaxRectsBssf), ("maxrects-baf", rp.MaxRectsBaf), ("maxrects-bl", rp.MaxRectsBl),
             ("skyline-bl", rp.SkylineBl), ("guillotine-bssf-sas", rp.GuillotineBssfSas)]
    sorts = [("area", rp.SORT_AREA), ("long-side", rp.SORT_LSIDE), ("short-side", rp.SORT_SSIDE),
             ("perimeter", rp.SORT_PERI)]
    return [(f"{a}/{s}", algo, sort) for a, algo in algos for s, sort in sorts]


def _per_item_rotation(algo, allowed: Sequence[bool]):
    """rectpack turns all rectangles or none; this lets each one say (its rid indexes ``allowed``)."""
    class PerItem(algo):
        def add_rect(self, width, height, rid=None):
            self.rot = bool(allowed[rid])
            return super().add_rect(width, height, rid)
    return PerItem


def _pack(cells: list[tuple[int, int]], allowed: list[bool], bin_wh: tuple[int, int], algo, sort):
    import rectpack as rp

    packer = rp.PackerBFF(pack_algo=_per_item_rotation(algo, allowed), sort_algo=sort, rotation=True)
    packer.add_bin(*bin_wh, count=float("inf"))
    for rid, (w, h) in enumerate(cells):
        packer.add_rect(w, h, rid)
    packer.pack()
    return packer.rect_list()


def nest(items: Sequence[Item], sheet: Size, margin: float, gap: float, band: float = 0.0) -> Layout:
    """Pack ``items`` on sheets of ``sheet`` size; SpecError if one cannot fit at all."""
    if gap <= 0:
        raise SpecError("machine.gap", f"= {gap:g} mm: parts must not touch (a shared edge is a doubled cut)",
                        "machine.gap = 3")
    items = list(items)
    if not items:
        return Layout(sheet, margin, gap, band, (), 0, "-")
    uw, uh = usable(sheet, margin, gap)
    for it in items:
        if not any(_fits(_cell(it, p, gap, band), uw, uh) for p in POLICIES):
            raise _refuse(it, sheet, margin, gap, band)
    bin_wh = (math.floor(uw * QUANTUM + 1e-6), math.floor(uh * QUANTUM + 1e-6))
    best = None
    strategies = _strategies()
    for assign in _assignments(items):
        cells = [_cell(it, assign.get(it.part, "as-drawn"), gap, band) for it in items]
        if not all(_fits(c, uw, uh) for c in cells):
            continue                  # a part fits this sheet only in another orientation
        q = [(math.ceil(c.width * QUANTUM - 1e-6), math.ceil(c.height * QUANTUM - 1e-6)) for c in cells]
        allowed = [c.free and w != h for c, (w, h) in zip(cells, q)]
        uniform = len(set(assign.values())) <= 1
        label = next(iter(assign.values()), "as-drawn") if uniform else \
            "mixed(" + ",".join(f"{k}:{v}" for k, v in assign.items()) + ")"
        for name, algo, sort in (strategies if uniform else strategies[::MIXED_STRIDE]):
            rects = _pack(q, allowed, bin_wh, algo, sort)
            if len(rects) != len(items):      # never drop a part silently
                continue
            score = _score(rects)
            if best is None or score < best[0]:
                best = (score, f"{label}/{name}", rects, cells, q)
    if best is None:
        raise RuntimeError("no packing placed every part")
    _, name, rects, cells, q = best
    return Layout(sheet, margin, gap, band, _placements(items, cells, q, rects, sheet, margin, band),
                  1 + max(r[0] for r in rects), name)


def _score(rects) -> tuple:
    n = 1 + max(r[0] for r in rects)
    per_sheet = np.zeros(n)
    extent = np.zeros((n, 2))
    for b, x, y, w, h, _ in rects:
        per_sheet[b] += w * h
        extent[b] = np.maximum(extent[b], (x + w, y + h))
    # fewest sheets; then the emptiest last sheet (whole sheets before it); then compact sheets
    return n, per_sheet[-1], float(np.prod(extent, axis=1).sum())


def _placements(items, cells, q, rects, sheet: Size, margin, band) -> tuple[Placement, ...]:
    # rectpack packs from the lower-left corner; mirror so parts fill the sheet from the top
    # (where cutters home) and what is left over is one strip at the bottom.
    out = []
    for b, x, y, w, h, rid in rects:
        it, c = items[rid], cells[rid]
        swapped = (w, h) != q[rid]
        rotated = c.turned != swapped
        fw, fh = (it.height, it.width) if rotated else (it.width, it.height)
        top = sheet.height - margin - y / QUANTUM
        out.append(Placement(it.part, it.copy, b, margin + x / QUANTUM, top - fh, fw, fh, rotated,
                             top - fh - band, fw + c.label_width))
    out.sort(key=lambda p: (p.sheet, -round(p.y, 3), round(p.x, 3)))   # reading order: top row first
    return tuple(out)


def check_separation(placements: Sequence[Placement], gap: float) -> None:
    """Raise if two footprints on one sheet come closer than ``gap``: with a gap > 0 no two
    parts can share, and so double, a cut line."""
    if len(placements) < 2:
        return
    sheet = np.array([p.sheet for p in placements])
    box = np.array([p.box for p in placements])
    # separated along x or along y, for every pair on the same sheet
    dx = np.maximum(box[:, None, 0] - box[None, :, 2], box[None, :, 0] - box[:, None, 2])
    dy = np.maximum(box[:, None, 1] - box[None, :, 3], box[None, :, 1] - box[:, None, 3])
    close = (np.maximum(dx, dy) < gap - 1e-6) & (sheet[:, None] == sheet[None, :])
    np.fill_diagonal(close, False)
    if close.any():
        i, j = np.argwhere(close)[0]
        raise RuntimeError(f"parts {placements[i].part}#{placements[i].copy} and {placements[j].part}"
                           f"#{placements[j].copy} are closer than the gap {gap:g} mm")
