"""SVG at true size: width/height in mm and a matching viewBox.

Stroke-only hairlines with explicit ``stroke``/``stroke-opacity`` attributes
on flat ``<line>``/``<path>`` elements: no CSS classes and no transforms,
so laser software (LightBurn, Inkscape, Glowforge) and Origami Simulator
read the geometry as written.  Layers are Inkscape layer groups, except in
the simulator profile, whose importer wants every element at the top level.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import svgwrite

from ..tolerances import TOL
from .drawing import Drawing, DrawOptions, build_drawing
from .layers import CUT_ORDER, Operation, Profile, profile as get_profile

INKSCAPE_NS = "http://www.inkscape.org/namespaces/inkscape"


def _num(x: float) -> str:
    return f"{round(float(x), TOL.precision):.{TOL.precision}f}".rstrip("0").rstrip(".") or "0"


def drawing_to_svg(drawing: Drawing, prof: Profile) -> bytes:
    u = prof.user_unit
    w, h = drawing.width, drawing.height
    dwg = svgwrite.Drawing(size=(f"{_num(w)}mm", f"{_num(h)}mm"), profile="full", debug=False,
                           viewBox=f"0 0 {_num(w / u)} {_num(h / u)}")
    dwg.set_desc(title=drawing.title, desc=drawing.description)
    if not prof.flat:
        dwg.attribs["xmlns:inkscape"] = INKSCAPE_NS

    def pt(p: np.ndarray) -> tuple[str, str]:
        return _num(p[0] / u), _num((h - p[1]) / u)

    groups: dict[Operation, Any] = {}

    def target(op: Operation):
        if prof.flat:
            return dwg
        if op not in groups:
            g = dwg.g(id=op.value)
            g.attribs["inkscape:groupmode"] = "layer"
            g.attribs["inkscape:label"] = op.value
            groups[op] = g
        return groups[op]

    for op in CUT_ORDER:                       # create the layers in cut order
        if prof.has(op) and not prof.flat:
            target(op)
    for path in drawing.ordered():
        style = prof.styles[path.op]
        colour = style.colour
        if path.role == "outline" and prof.border_colour:
            colour = prof.border_colour
        opacity = min(abs(path.fold_angle) / 180.0, 1.0) if (prof.opacity_from_angle and path.role == "crease") \
            else 1.0
        attrs = {"stroke": colour, "stroke_opacity": _num(opacity), "stroke_width": _num(style.width / u),
                 "fill": "none"}
        if style.dasharray:
            attrs["stroke_dasharray"] = " ".join(_num(float(v) / u) for v in style.dasharray.split())
        pts = path.points
        if prof.flat or (len(pts) == 2 and not path.closed):
            loop = np.vstack([pts, pts[:1]]) if path.closed else pts
            for a, b in zip(loop[:-1], loop[1:]):
                target(path.op).add(dwg.line(start=pt(a), end=pt(b), **attrs))
        else:
            d = "M " + " L ".join(" ".join(pt(p)) for p in pts) + (" Z" if path.closed else "")
            target(path.op).add(dwg.path(d=d, **attrs))
    for text in drawing.texts:
        style = prof.styles[text.op]
        x, y = pt(np.array([text.x, text.y]))
        target(text.op).add(dwg.text(text.text, insert=(x, y), fill=style.colour, stroke="none",
                                     font_size=_num(text.height / u), font_family="sans-serif"))
    for g in groups.values():
        dwg.add(g)
    return dwg.tostring().encode() + b"\n"


def render_svg(pattern, profile: str = "laser", options: DrawOptions | None = None, **_: Any) -> bytes:
    """SVG bytes of a crease pattern (or of a ready Drawing) in one profile."""
    prof = get_profile(profile)
    drawing = pattern if isinstance(pattern, Drawing) else build_drawing(pattern, prof, options)
    return drawing_to_svg(drawing, prof)
