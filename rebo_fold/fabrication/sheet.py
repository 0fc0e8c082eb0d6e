"""One sheet as one Drawing: every placed part moved (and turned) onto the sheet.

The result is an ordinary ``formats.drawing.Drawing``, so SVG and DXF come
from the same ``drawing_to_svg`` / ``drawing_to_dxf`` as single patterns and
plates, with the same layers and colours; ``Drawing.ordered`` puts the whole
sheet in cut order (labels and scores of every part first, glue marks, inner
cuts, every outline last).  The sheet's turn is a rotation, never a mirror,
so arcs keep their bulges and circles their radii; only points and centres
move.  Every label is given the width the nesting reserved for it, so the
writers fit it there (see ``formats.drawing.Text``).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..formats.drawing import CHAR_WIDTH, Circle, Drawing, Path2D, Text
from ..formats.layers import Operation, Profile
from ..pattern.layout import PRINTED_SIDE_NOTE
from .nesting import Layout, Placement, check_separation
from .parts import Part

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
    x0, y0, _x1, y1 = part.footprint
    local = points - (x0, y0)
    if at.rotated:
        local = np.column_stack([(y1 - y0) - local[:, 1], local[:, 0]])
    return local + (at.x, at.y)


def _placed_name(name: str, part: Part, at: Placement) -> str:
    """Ids stay unique on the sheet: they get the part and the copy."""
    return f"{part.name}-{at.copy}-{name}" if name else ""


def place_path(path: Path2D, part: Part, at: Placement) -> Path2D:
    return replace(path, points=place_points(path.points, part, at), name=_placed_name(path.name, part, at))


def place_circle(circle: Circle, part: Part, at: Placement) -> Circle:
    centre = place_points(np.array([circle.centre]), part, at)[0]
    return replace(circle, centre=(float(centre[0]), float(centre[1])), name=_placed_name(circle.name, part, at))


def fit_label(text: str, name: str, width: float) -> tuple[str, float] | None:
    """The label text and height that fit ``width`` mm: full text, else the part's name, else none."""
    for t in (text, name):
        h = min(LABEL_HEIGHT, width / (CHAR_WIDTH * max(len(t), 1)))
        if h >= MIN_LABEL_HEIGHT:
            return t, h
    return None


def label_text(op: Operation, x: float, y: float, fitted: tuple[str, float]) -> Text:
    """A label exactly as long as the room ``fit_label`` planned for it."""
    text, height = fitted
    return Text(op, x, y, height, text, width=CHAR_WIDTH * height * len(text))


def sheet_drawing(layout: Layout, index: int, parts: dict[str, Part], prof: Profile, info: SheetInfo) -> Drawing:
    """The combined drawing of sheet ``index`` of ``layout``."""
    placed = layout.on_sheet(index)
    check_separation(placed, layout.gap)
    W, H = layout.sheet.width, layout.sheet.height
    paths: list[Path2D] = []
    circles: list[Circle] = []
    texts: list[Text] = []
    for at in placed:
        part = parts[at.part]
        paths += [place_path(p, part, at) for p in part.drawing.paths]
        circles += [place_circle(c, part, at) for c in part.drawing.circles]
        for t in part.drawing.texts:                   # parts with texts never turn (Part.__post_init__)
            x, y = place_points(np.array([[t.x, t.y]]), part, at)[0]
            texts.append(replace(t, x=float(x), y=float(y)))
        if part.label and prof.has(Operation.LABEL) and layout.band > 0:
            fitted = fit_label(f"{part.label} #{at.copy}", f"{part.name} #{at.copy}", at.label_width)
            if fitted:
                texts.append(label_text(Operation.LABEL, at.x, at.label_y + 0.3 * LABEL_HEIGHT, fitted))
    title = (f"{info.project} | sheet {index + 1} of {info.count} | {info.material} | "
             f"{W:g} x {H:g} mm | printed side up")
    if prof.has(Operation.LABEL) and layout.margin >= 4.0:
        fitted = fit_label(title, f"sheet {index + 1}/{info.count}", W - 2 * layout.margin)
        if fitted:
            h = min(fitted[1], 0.4 * layout.margin)
            texts.append(label_text(Operation.LABEL, layout.margin, H - 0.5 * layout.margin - 0.35 * h,
                                    (fitted[0], h)))
    names = sorted({p.part for p in placed})
    return Drawing(
        width=W, height=H, paths=paths, texts=texts, circles=circles,
        title=f"REBO fabrication sheet {index + 1} of {info.count}: {info.material} ({prof.name} profile)",
        description=(f"Sheet {index + 1} of {info.count} for {info.project}, material {info.material}, "
                     f"{W:g} x {H:g} mm, {len(placed)} part(s): {', '.join(names)}. Units: mm "
                     f"(1 user unit = {prof.user_unit:g} mm). {PRINTED_SIDE_NOTE}. Cut order: labels, scores, "
                     f"glue marks, inner cuts, outlines last. Profile: {prof.description}."),
        metadata={"sheet": index + 1, "of": info.count, "material": info.material, "profile": prof.name,
                  "printed_side": "outside"},
    )
