"""Tiling a large sheet over printer pages (A4, Letter) with a fixed overlap.

Pure geometry, no drawing: ``tile_grid`` says which part of the sheet each
page shows, ``alignment_marks`` where the registration marks go (in the
middle of every overlap strip, so each mark is printed on both pages it
joins).  Rows count from the top of the sheet, columns from the left; a
page's name is its column letter and row number (``B2``).
"""

from __future__ import annotations

import math
import string
from dataclasses import dataclass

import numpy as np

from ..errors import SpecError
from .beds import Size


@dataclass(frozen=True)
class Tile:
    number: int          # 1-based page number, reading order
    row: int             # 0-based from the top
    col: int             # 0-based from the left
    rows: int
    cols: int
    x0: float            # the region of the sheet printed on this page (mm, sheet frame, y up)
    y0: float
    x1: float
    y1: float
    page: Size           # the paper, in the orientation used
    margin: float        # printer margin around the printed region (mm)

    @property
    def name(self) -> str:
        return f"{column_letters(self.col)}{self.row + 1}"


def column_letters(i: int) -> str:
    letters = ""
    i += 1
    while i:
        i, r = divmod(i - 1, 26)
        letters = string.ascii_uppercase[r] + letters
    return letters


def _count(length: float, content: float, overlap: float) -> int:
    return max(1, math.ceil((length - overlap) / (content - overlap) - 1e-9))


def tile_grid(width: float, height: float, paper: Size, overlap: float = 10.0,
              margin: float = 12.0) -> list[Tile]:
    """Pages that cover a ``width`` x ``height`` mm sheet; neighbours share exactly ``overlap`` mm.

    The paper is used upright or turned, whichever needs fewer pages (upright on a tie)."""
    best = None
    for pw, ph in ((paper.width, paper.height), (paper.height, paper.width)):
        cw, ch = pw - 2 * margin, ph - 2 * margin
        if cw <= overlap or ch <= overlap:
            raise SpecError("output.tile_overlap", f"= {overlap:g} mm leaves nothing of a {cw:g} x {ch:g} mm "
                            "printable area", "output.tile_overlap = 10")
        cols, rows = _count(width, cw, overlap), _count(height, ch, overlap)
        if best is None or cols * rows < best[0]:
            best = (cols * rows, pw, ph, cw, ch, cols, rows)
    assert best is not None                  # the loop above always sets it
    _, pw, ph, cw, ch, cols, rows = best
    page = Size(paper.name if pw == paper.width else f"{paper.name}-landscape", pw, ph, paper.description)
    tiles: list[Tile] = []
    for r in range(rows):
        for c in range(cols):
            x0 = c * (cw - overlap)
            y1 = height - r * (ch - overlap)
            tiles.append(Tile(len(tiles) + 1, r, c, rows, cols, x0, y1 - ch, x0 + cw, y1, page, margin))
    return tiles


def alignment_marks(tiles: list[Tile], overlap: float) -> np.ndarray:
    """(k, 2) sheet positions of registration marks: two per seam between neighbouring pages."""
    if not tiles:
        return np.zeros((0, 2))
    by_pos = {(t.row, t.col): t for t in tiles}
    marks = []
    for t in tiles:
        right, below = by_pos.get((t.row, t.col + 1)), by_pos.get((t.row + 1, t.col))
        if right is not None:                 # vertical seam: the strip [right.x0, t.x1]
            x = 0.5 * (right.x0 + t.x1)
            marks += [(x, t.y0 + f * (t.y1 - t.y0)) for f in (0.25, 0.75)]
        if below is not None:                 # horizontal seam: the strip [t.y0, below.y1]
            y = 0.5 * (t.y0 + below.y1)
            marks += [(t.x0 + f * (t.x1 - t.x0), y) for f in (0.25, 0.75)]
    return np.asarray(marks, dtype=float)
