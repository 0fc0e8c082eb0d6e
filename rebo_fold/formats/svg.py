"""SVG at true size: width/height in mm and a matching viewBox.

Stroke-only hairlines with explicit ``stroke``/``stroke-opacity`` attributes
on flat ``<line>``/``<path>``/``<circle>`` elements (arcs as path ``A``
commands, holes as true circles): no CSS classes and no transforms,
so laser software (LightBurn, Inkscape, Glowforge) and Origami Simulator
read the geometry as written.  Layers are Inkscape layer groups, except in
the simulator profile, whose importer wants every element at the top level.
"""

from __future__ import annotations

from typing import Any
from xml.etree import ElementTree

import svgwrite

from ..tolerances import TOL
from . import arcs
from .drawing import Circle, Drawing, DrawOptions, Item, Path2D, build_drawing
from .layers import CUT_ORDER, Operation, Profile
from .layers import profile as get_profile

INKSCAPE_NS = "http://www.inkscape.org/namespaces/inkscape"


def _num(x: float) -> str:
    return f"{round(float(x), TOL.precision):.{TOL.precision}f}".rstrip("0").rstrip(".") or "0"


def drawing_to_svg(drawing: Drawing, prof: Profile) -> bytes:
    """svgwrite makes the document, its layers and its text; the strokes (a pattern's hundreds of
    lines) are written as the text svgwrite would write for them (its attributes, in its order), each
    coordinate formatted once, and put where a marker stands in each layer: the same bytes, at a
    fraction of the cost of a svgwrite (or ElementTree) object each."""
    u = prof.user_unit
    w, h = drawing.width, drawing.height
    dwg = svgwrite.Drawing(size=(f"{_num(w)}mm", f"{_num(h)}mm"), profile="full", debug=False,
                           viewBox=f"0 0 {_num(w / u)} {_num(h / u)}")
    dwg.set_desc(title=drawing.title, desc=drawing.description)
    if not prof.flat:
        dwg.attribs["xmlns:inkscape"] = INKSCAPE_NS
    root = dwg.get_xml()
    numbers: dict[float, str] = {}             # a pattern repeats its coordinates: format each once

    def num(x: float) -> str:
        if x == 0.0:                           # -0.0 is the same key as 0.0 but written "-0"
            return _num(x)
        text = numbers.get(x)
        if text is None:
            text = numbers[x] = _num(x)
        return text

    def pt(p) -> tuple[str, str]:
        return num(float(p[0]) / u), num((h - float(p[1])) / u)

    groups: dict[Operation, ElementTree.Element] = {}
    strokes: dict[int, list[str]] = {}         # id of a layer element -> its strokes' text

    def target(op: Operation) -> ElementTree.Element:
        if prof.flat:
            return root
        if op not in groups:
            g = dwg.g(id=op.value)
            g.attribs["inkscape:groupmode"] = "layer"
            g.attribs["inkscape:label"] = op.value
            groups[op] = g.get_xml()
        return groups[op]

    def written(item: Item) -> list[str]:
        el = target(item.op)
        if id(el) not in strokes:              # the marker keeps the strokes' place among its children
            strokes[id(el)] = []
            el.append(ElementTree.Comment(_marker(el)))
        return strokes[id(el)]

    def add(item: Item, tag: str, attrs: dict[str, str], named: bool = True) -> None:
        if item.name and named:
            attrs["id"] = _escape(item.name)
        written(item).append(_element(tag, attrs))

    def line(item: Item, look: tuple, x1: str, y1: str, x2: str, y2: str, named: bool = True) -> None:
        if item.name and named:
            add(item, "line", {"x1": x1, "y1": y1, "x2": x2, "y2": y2, **styles[look]}, named)
        else:                                  # the style's attributes all sort before x1
            written(item).append(f'<line{style_text[look]} x1="{x1}" x2="{x2}" y1="{y1}" y2="{y2}" />')

    for op in CUT_ORDER:                       # create the layers in cut order
        if prof.has(op) and not prof.flat:
            target(op)
    styles: dict[tuple, dict[str, str]] = {}
    style_text: dict[tuple, str] = {}
    for item in drawing.ordered():
        if not prof.has(item.op):              # the profile has no such layer (simulator: no labels)
            continue
        look = (item.op, item.role, isinstance(item, Path2D), item.fold_angle if isinstance(item, Path2D) else 0.0)
        if look not in styles:
            styles[look] = {k: _escape(v) for k, v in _stroke(item, prof).items()}
            style_text[look] = _attributes(styles[look])
            assert max(styles[look]) < "x1", "a line's coordinates are written after its style"
        attrs = styles[look]
        if isinstance(item, Circle):
            cx, cy = pt(item.centre)
            add(item, "circle", {"cx": cx, "cy": cy, "r": _num(item.radius / u), **attrs})
        elif not prof.flat and len(item.points) == 2 and not item.closed and not item.is_arced:
            (x1, y1), (x2, y2) = item.points.tolist()           # most creases: one straight line
            line(item, look, num(x1 / u), num((h - y1) / u), num(x2 / u), num((h - y2) / u))
        elif prof.flat:
            for i, (p, q, b) in enumerate(item.segments()):    # flat files: one element per segment
                if arcs.is_straight(b):
                    (x1, y1), (x2, y2) = pt(p), pt(q)
                    line(item, look, x1, y1, x2, y2, named=i == 0)
                else:                                        # ids stay unique
                    add(item, "path", {"d": f"M {' '.join(pt(p))} {_arc_to(p, q, b, pt, u)}", **attrs},
                        named=i == 0)
        else:
            add(item, "path", {"d": _path_data(item, pt, u), **attrs})
    for text in (t for t in drawing.texts if prof.has(t.op)):
        style = prof.styles[text.op]
        el = dwg.text(text.text, insert=pt((text.x, text.y)), fill=style.colour, stroke="none",
                      font_size=_num(text.height / u), font_family="sans-serif")
        if text.width is not None:             # squeeze or stretch to the room it was given
            el.attribs["textLength"] = _num(text.width / u)
            el.attribs["lengthAdjust"] = "spacingAndGlyphs"
        target(text.op).append(el.get_xml())
    root.extend(groups.values())
    out = ElementTree.tostring(root, encoding="unicode")
    for layer in (root, *groups.values()):
        if id(layer) in strokes:
            out = out.replace(f"<!--{_marker(layer)}-->", "".join(strokes[id(layer)]), 1)
    return out.encode() + b"\n"


def _marker(layer: ElementTree.Element) -> str:
    return f"rebo-strokes-{id(layer)}"


def _element(tag: str, attrs: dict[str, str]) -> str:
    """An empty element as ElementTree writes it."""
    return f"<{tag}{_attributes(attrs)} />"


def _attributes(attrs: dict[str, str]) -> str:
    """Attributes as ElementTree writes them, sorted (svgwrite's order); the values are numbers or escaped
    already (``_escape``: ids and styles)."""
    return "".join(f' {k}="{v}"' for k, v in sorted(attrs.items()))


_ESCAPES = (("&", "&amp;"), ("<", "&lt;"), (">", "&gt;"), ('"', "&quot;"), ("\r", "&#13;"), ("\n", "&#10;"),
            ("\t", "&#09;"))


def _escape(value: str) -> str:
    """An attribute value as ElementTree escapes it."""
    for raw, entity in _ESCAPES:
        if raw in value:
            value = value.replace(raw, entity)
    return value


def _stroke(item: Item, prof: Profile) -> dict[str, str]:
    """Explicit stroke attributes (no CSS): colour, opacity, width, dashes in user units."""
    u = prof.user_unit
    style = prof.styles[item.op]
    colour = prof.border_colour if (item.role == "outline" and prof.border_colour) else style.colour
    crease = isinstance(item, Path2D) and item.role == "crease"
    angle = item.fold_angle if isinstance(item, Path2D) else 0.0
    opacity = min(abs(angle) / 180.0, 1.0) if (prof.opacity_from_angle and crease) else 1.0
    attrs = {"stroke": colour, "stroke-opacity": _num(opacity), "stroke-width": _num(style.width / u),
             "fill": "none"}
    if style.dasharray:
        attrs["stroke-dasharray"] = " ".join(_num(float(v) / u) for v in style.dasharray.split())
    return attrs


def _arc_to(p, q, bulge: float, pt, u: float) -> str:
    r = _num(arcs.radius(p, q, bulge) / u)
    large, sweep = arcs.svg_flags(bulge)
    return f"A {r} {r} 0 {large} {sweep} {' '.join(pt(q))}"


def _path_data(path: Path2D, pt, u: float) -> str:
    """M, then L for straight segments and A for arcs; a closed path's last straight side is Z."""
    steps = [f"M {' '.join(pt(path.points[0]))}"]
    segments = path.segments()
    for p, q, b in segments:
        steps.append(f"L {' '.join(pt(q))}" if arcs.is_straight(b) else _arc_to(p, q, b, pt, u))
    if path.closed:
        if arcs.is_straight(segments[-1][2]):
            steps.pop()
        steps.append("Z")
    return " ".join(steps)


def render_svg(pattern, profile: str = "laser", options: DrawOptions | None = None, **_: Any) -> bytes:
    """SVG bytes of a crease pattern (or of a ready Drawing) in one profile."""
    prof = get_profile(profile)
    drawing = pattern if isinstance(pattern, Drawing) else build_drawing(pattern, prof, options)
    return drawing_to_svg(drawing, prof)
