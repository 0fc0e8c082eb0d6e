"""The SVG writer writes the strokes' text itself, for speed (a pattern has hundreds): its bytes must be
exactly what svgwrite writes when every element is made as a svgwrite object, the writer it replaced."""

from __future__ import annotations

import numpy as np
import pytest
import svgwrite

from rebo_fold.errors import SpecError
from rebo_fold.formats import arcs
from rebo_fold.formats.drawing import Circle, Drawing, DrawOptions, Path2D, build_drawing, plate_drawing
from rebo_fold.formats.layers import CUT_ORDER, PROFILES, Operation
from rebo_fold.formats.svg import INKSCAPE_NS, _arc_to, _num, _path_data, _stroke, drawing_to_svg
from rebo_fold.pattern.double import design_parts
from rebo_fold.pattern.layout import build_pattern
from rebo_fold.pattern.presets import PRESETS, preset


def svgwrite_reference(drawing: Drawing, prof) -> bytes:
    """Every element a svgwrite object, the document serialised by svgwrite (the writer before 59be034)."""
    u, h = prof.user_unit, drawing.height
    dwg = svgwrite.Drawing(size=(f"{_num(drawing.width)}mm", f"{_num(h)}mm"), profile="full", debug=False,
                           viewBox=f"0 0 {_num(drawing.width / u)} {_num(h / u)}")
    dwg.set_desc(title=drawing.title, desc=drawing.description)
    if not prof.flat:
        dwg.attribs["xmlns:inkscape"] = INKSCAPE_NS

    def pt(p):
        return _num(p[0] / u), _num((h - p[1]) / u)

    groups: dict = {}

    def target(op):
        if prof.flat:
            return dwg
        if op not in groups:
            g = groups[op] = dwg.g(id=op.value)
            g.attribs["inkscape:groupmode"] = "layer"
            g.attribs["inkscape:label"] = op.value
        return groups[op]

    def add(item, element, named=True):
        if item.name and named:
            element.attribs["id"] = item.name
        target(item.op).add(element)

    for op in CUT_ORDER:
        if prof.has(op) and not prof.flat:
            target(op)
    for item in drawing.ordered():
        if not prof.has(item.op):
            continue
        attrs = {k.replace("-", "_"): v for k, v in _stroke(item, prof).items()}
        if isinstance(item, Circle):
            add(item, dwg.circle(center=pt(item.centre), r=_num(item.radius / u), **attrs))
        elif prof.flat or (len(item.points) == 2 and not item.closed and not item.is_arced):
            for i, (p, q, b) in enumerate(item.segments()):
                if arcs.is_straight(b):
                    add(item, dwg.line(start=pt(p), end=pt(q), **attrs), named=i == 0)
                else:
                    add(item, dwg.path(d=f"M {' '.join(pt(p))} {_arc_to(p, q, b, pt, u)}", **attrs), named=i == 0)
        else:
            add(item, dwg.path(d=_path_data(item, pt, u), **attrs))
    for text in (t for t in drawing.texts if prof.has(t.op)):
        style = prof.styles[text.op]
        el = dwg.text(text.text, insert=pt((text.x, text.y)), fill=style.colour, stroke="none",
                      font_size=_num(text.height / u), font_family="sans-serif")
        if text.width is not None:
            el.attribs["textLength"] = _num(text.width / u)
            el.attribs["lengthAdjust"] = "spacingAndGlyphs"
        target(text.op).add(el)
    for g in groups.values():
        dwg.add(g)
    return dwg.tostring().encode() + b"\n"


def _buildable() -> list[str]:
    out = []
    for name in PRESETS:
        try:
            preset(name)
        except SpecError:                                    # specimen-15: the paper's, with no exact frustum
            continue
        out.append(name)
    return out


def _drawings():
    options = (None, DrawOptions(kerf=0.2, perforation=(2, 1)), DrawOptions(label=False, glue_marks=True))
    for name in _buildable():
        for part, spec in design_parts(preset(name), "both").items():
            pat = build_pattern(spec)
            for i, opt in enumerate(options):
                yield f"{name}/{part}/{i}", pat, opt


@pytest.mark.parametrize("profile", sorted(PROFILES))
def test_every_preset_s_pattern_is_what_svgwrite_writes(profile):
    prof = PROFILES[profile]
    checked = 0
    for label, pat, opt in _drawings():
        drawing = build_drawing(pat, prof, opt)
        assert drawing_to_svg(drawing, prof) == svgwrite_reference(drawing, prof), label
        checked += 1
    assert checked >= 3 * len(_buildable()) >= 3 * (len(PRESETS) - 1)


def test_plates_named_items_and_awkward_ids_are_what_svgwrite_writes():
    from rebo_fold.assembly.plates import plate_layout, tabbed_patterns
    from rebo_fold.assembly.robot import RobotSpec

    spec = RobotSpec()
    patterns = tabbed_patterns(spec)
    laser = PROFILES["laser"]
    for name in ("bottom", "top"):                          # true circles, arcs, engraved text
        drawing = plate_drawing(plate_layout(spec, name, patterns), kerf=0.15)
        assert drawing.circles and drawing_to_svg(drawing, laser) == svgwrite_reference(drawing, laser)
    arc = Path2D(Operation.CUT, np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]]), bulges=[0.4, 0.0, -0.2],
                 closed=True, role="inner", name='slot "a" & <b>\t1')
    line = Path2D(Operation.MOUNTAIN, np.array([[1.0, 2.0], [3.0, -0.0]]), fold_angle=-90.0, name="m&1")
    ring = Circle(Operation.CUT, np.array([5.0, 5.0]), 1.5, role="inner", name="hole<1>")
    drawing = Drawing(width=20.0, height=20.0, paths=[arc, line], texts=[], title="t & <u>", description='d "q"',
                      circles=[ring])
    for prof in PROFILES.values():
        assert drawing_to_svg(drawing, prof) == svgwrite_reference(drawing, prof), prof.name
