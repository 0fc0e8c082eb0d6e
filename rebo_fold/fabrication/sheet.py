"""One sheet as one Drawing: every placed part moved (and turned) onto the sheet.

The result is an ordinary ``formats.drawing.Drawing``, so SVG and DXF come
from the same ``drawing_to_svg`` / ``drawing_to_dxf`` as single patterns,
with the same layers and colours; ``Drawing.ordered`` puts the whole sheet
in cut order (labels and scores of every part first, glue marks, inner
cuts, every outline last).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..formats.drawing import Drawing, Path2D, Text
from ..formats.layers import Operation, Profile
from ..pattern.layout import PRINTED_SIDE_NOTE
from .nesting import Layout, Placement, check_separation
from .parts import CHAR_WIDTH, Part

LABEL_HEIGHT = 3.0                 # mm, engraved part labels
LABEL_BAND = 1.6 * LABEL_HEIGHT    # reserved below each part (see nesting)
MIN_LABEL_HEIGHT = 1.2             # below this a label is shortened to the part's name


@dataclass(frozen=True)
class SheetInfo:
    index: int          # 0-based
    count: int          # sheets of this material
    material: str
    project: str


def place_points(points: np.ndarray, part: Part, at: Placement) -> np.ndarray:
    """Part coordinates -> sheet coordinates (turn 90 degrees counter-clockwise if placed so)."""
    x0, y0, x1, y1 = part.footprint
    local = points - (x0, y0)
    if at.rotated:
        local = np.column_stack([(y1 - y0) - local[:, 1], local[:, 0]])
    return local + (at.x, at.y)


def fit_label(text: str, name: str, width: float) -> tuple[str, float] | None:
    """The label text and height that fit ``width`` mm: full text, else the part's name, else none."""
    for t in (text, name):
        h = min(LABEL_HEIGHT, width / (CHAR_WIDTH * max(len(t), 1)))
        if h >= MIN_LABEL_HEIGHT:
            return t, h
    return None


def sheet_drawing(layout: Layout, index: int, parts: dict[str, Part], prof: Profile, info: SheetInfo) -> Drawing:
    """The combined drawing of sheet ``index`` of ``layout``."""
    placed = layout.on_sheet(index)
    check_separation(placed, layout.gap)
    W, H = layout.sheet.width, layout.sheet.height
    paths: list[Path2D] = []
    texts: list[Text] = []
    for at in placed:
        part = parts[at.part]
        for p in part.drawing.paths:
            paths.append(Path2D(p.op, place_points(p.points, part, at), p.closed, p.fold_angle, p.role))
        for t in part.drawing.texts:                   # parts with texts never turn (Part.__post_init__)
            x, y = place_points(np.array([[t.x, t.y]]), part, at)[0]
            texts.append(Text(t.op, float(x), float(y), t.height, t.text))
        if part.label and prof.has(Operation.LABEL) and layout.band > 0:
            fitted = fit_label(f"{part.label} #{at.copy}", f"{part.name} #{at.copy}", at.label_width)
            if fitted:
                texts.append(Text(Operation.LABEL, at.x, at.label_y + 0.3 * LABEL_HEIGHT, fitted[1], fitted[0]))
    title = (f"{info.project} | sheet {index + 1} of {info.count} | {info.material} | "
             f"{W:g} x {H:g} mm | printed side up")
    if prof.has(Operation.LABEL) and layout.margin >= 4.0:
        fitted = fit_label(title, f"sheet {index + 1}/{info.count}", W - 2 * layout.margin)
        if fitted:
            h = min(fitted[1], 0.4 * layout.margin)
            texts.append(Text(Operation.LABEL, layout.margin, H - 0.5 * layout.margin - 0.35 * h, h, fitted[0]))
    names = sorted({p.part for p in placed})
    return Drawing(
        width=W, height=H, paths=paths, texts=texts,
        title=f"REBO fabrication sheet {index + 1} of {info.count}: {info.material} ({prof.name} profile)",
        description=(f"Sheet {index + 1} of {info.count} for {info.project}, material {info.material}, "
                     f"{W:g} x {H:g} mm, {len(placed)} part(s): {', '.join(names)}. Units: mm "
                     f"(1 user unit = {prof.user_unit:g} mm). {PRINTED_SIDE_NOTE}. Cut order: labels, scores, "
                     f"glue marks, inner cuts, outlines last. Profile: {prof.description}."),
        metadata={"sheet": index + 1, "of": info.count, "material": info.material, "profile": prof.name,
                  "printed_side": "outside"},
    )
