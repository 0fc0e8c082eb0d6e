"""Laser files for flat parts with true circles and arcs (the robot's plates).

The crease-pattern drawing (``drawing.py``) holds polylines only; a plate
needs holes as real circles (DXF ``CIRCLE``, SVG ``<circle>``) and an
outline made of arcs (DXF LWPOLYLINE bulges, SVG ``A`` path commands), so a
cutter traces them smoothly and a CAD user can measure them.  Same layer
model (``layers.py``), same house style as ``svg.py``/``dxf.py``: true-mm
size, stroke-only hairlines with explicit attributes, no CSS or transforms,
R2010 with ``$INSUNITS = 4``, BYLAYER colour, and cut order: engraving
first, inner cuts next, outline last.
"""

from __future__ import annotations

import io
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..assembly.plates import PlateLayout
from ..errors import SpecError
from ..tolerances import TOL
from .drawing import Text
from .layers import CUT_ORDER, Operation, Profile, profile as get_profile
from .svg import INKSCAPE_NS, _num

PLATE_PROFILES = ("laser", "print")


@dataclass
class Circle:
    op: Operation
    centre: tuple[float, float]
    radius: float
    name: str = ""


@dataclass
class Loop:
    """A closed loop of straight and arc segments: bulge ``b`` on vertex i bends the
    segment i -> i+1 into an arc of sweep ``4 atan(b)`` (positive: counter-clockwise)."""

    op: Operation
    points: np.ndarray
    bulges: np.ndarray
    role: str = "inner"           # inner cut or outline
    name: str = ""


@dataclass
class PlateDrawing:
    width: float
    height: float
    origin: tuple[float, float]   # where the plate centre sits on the sheet (mm)
    circles: list[Circle]
    loops: list[Loop]
    texts: list[Text]
    title: str
    description: str
    metadata: dict[str, Any] = field(default_factory=dict)

    def ordered(self) -> list[Circle | Loop]:
        """Engraving first, then inner cuts (holes and slots), the outline last."""
        rank = {op: i for i, op in enumerate(CUT_ORDER)}
        items: list[Circle | Loop] = [*self.circles, *self.loops]
        return sorted(items, key=lambda it: (rank[it.op], isinstance(it, Loop) and it.role == "outline"))


def plate_drawing(layout: PlateLayout, margin: float = 5.0, kerf: float = 0.0) -> PlateDrawing:
    """Place a plate on its sheet (lower-left at the origin) and apply the kerf to cuts."""
    if not (math.isfinite(margin) and margin >= 0):
        raise SpecError("margin", f"= {margin!r} must be >= 0 mm", "margin = 5")
    x0, y0, x1, y1 = layout.bounds
    shift = np.array([margin - x0, margin - y0])
    half = kerf / 2.0

    def at(p) -> tuple[float, float]:
        q = np.asarray(p, dtype=float) + shift
        return float(q[0]), float(q[1])

    circles = [Circle(Operation.LABEL if h.engrave else Operation.CUT, at(h.centre),
                      h.diameter / 2.0 - (0.0 if h.engrave else half), h.name) for h in layout.holes]
    loops = [Loop(Operation.CUT, s.corners(-half) + shift, np.zeros(4), "inner", s.name) for s in layout.slots]
    pts, bulges = layout.outline_arcs(half)
    loops.append(Loop(Operation.CUT, pts + shift, bulges, "outline", "outline"))
    texts = [Text(Operation.LABEL, *at((t.x, t.y)), t.height, t.text) for t in layout.labels]
    return PlateDrawing(
        width=float(x1 - x0 + 2 * margin), height=float(y1 - y0 + 2 * margin), origin=at((0.0, 0.0)),
        circles=circles, loops=loops, texts=texts,
        title=f"REBO juggler {layout.part}",
        description=(f"{layout.part}: {layout.thickness:g} mm acrylic, seen from above (+z). Units: mm. "
                     f"Plate centre at ({at((0, 0))[0]:.3f}, {at((0, 0))[1]:.3f}) mm from the lower-left "
                     f"corner. Kerf {kerf:g} mm applied to cuts. Engrave first, inner cuts next, outline last."),
        metadata={"part": layout.part, "plate_centre_mm": list(at((0.0, 0.0))), "kerf_mm": kerf},
    )


def _check_profile(name: str) -> Profile:
    if name not in PLATE_PROFILES:
        raise SpecError("profile", f"= {name!r} has no use for a plate (no creases)",
                        "profile " + " or ".join(PLATE_PROFILES))
    return get_profile(name)


def _arc(p: np.ndarray, q: np.ndarray, bulge: float) -> tuple[float, bool, bool]:
    """SVG arc parameters of a bulged segment: radius, large-arc flag, sweep flag.

    SVG's y axis points down, so a counter-clockwise arc on the sheet is drawn
    in SVG's negative-angle direction: sweep flag 0."""
    chord = float(np.linalg.norm(q - p))
    radius = chord * (1.0 + bulge * bulge) / (4.0 * abs(bulge))
    return radius, abs(bulge) > 1.0, bulge < 0


def render_plate_svg(drawing: PlateDrawing, profile: str = "laser") -> bytes:
    import svgwrite

    prof = _check_profile(profile)
    w, h = drawing.width, drawing.height
    dwg = svgwrite.Drawing(size=(f"{_num(w)}mm", f"{_num(h)}mm"), profile="full", debug=False,
                           viewBox=f"0 0 {_num(w)} {_num(h)}")
    dwg.set_desc(title=drawing.title, desc=drawing.description)
    dwg.attribs["xmlns:inkscape"] = INKSCAPE_NS
    groups = {}
    for op in CUT_ORDER:
        if prof.has(op) and op in (Operation.LABEL, Operation.CUT):
            g = dwg.g(id=op.value)
            g.attribs["inkscape:groupmode"] = "layer"
            g.attribs["inkscape:label"] = "engrave" if op is Operation.LABEL else op.value
            groups[op] = g

    def pt(p) -> tuple[str, str]:
        return _num(p[0]), _num(h - p[1])

    def attrs(op: Operation) -> dict[str, str]:
        style = prof.styles[op]
        out = {"stroke": style.colour, "stroke_opacity": "1", "stroke_width": _num(style.width), "fill": "none"}
        if style.dasharray:
            out["stroke_dasharray"] = style.dasharray
        return out

    for item in drawing.ordered():
        if isinstance(item, Circle):
            cx, cy = pt(item.centre)
            el = dwg.circle(center=(cx, cy), r=_num(item.radius), **attrs(item.op))
        else:
            pts, bul = item.points, item.bulges
            d = [f"M {' '.join(pt(pts[0]))}"]
            for i in range(len(pts)):
                p, q = pts[i], pts[(i + 1) % len(pts)]
                if abs(bul[i]) < 1e-12:
                    d.append(f"L {' '.join(pt(q))}")
                else:
                    r, large, sweep = _arc(p, q, float(bul[i]))
                    d.append(f"A {_num(r)} {_num(r)} 0 {int(large)} {int(sweep)} {' '.join(pt(q))}")
            if abs(bul[-1]) < 1e-12:
                d.pop()                   # the closing straight side is the Z
            el = dwg.path(d=" ".join(d) + " Z", **attrs(item.op))
        if item.name:
            el.attribs["id"] = item.name
        groups[item.op].add(el)
    for text in drawing.texts:
        x, y = pt((text.x, text.y))
        groups[text.op].add(dwg.text(text.text, insert=(x, y), fill=prof.styles[text.op].colour, stroke="none",
                                     font_size=_num(text.height), font_family="sans-serif"))
    for g in groups.values():
        dwg.add(g)
    return dwg.tostring().encode() + b"\n"


LAYER_NAMES = {Operation.LABEL: "ENGRAVE", Operation.CUT: "CUT"}


def render_plate_dxf(drawing: PlateDrawing, profile: str = "laser") -> bytes:
    import ezdxf
    from ezdxf import units

    prof = _check_profile(profile)
    saved = ezdxf.options.write_fixed_meta_data_for_testing
    ezdxf.options.write_fixed_meta_data_for_testing = True      # reproducible bytes
    try:
        doc = ezdxf.new("R2010", setup=False)
        doc.units = units.MM
        doc.header["$INSUNITS"] = 4
        doc.header["$MEASUREMENT"] = 1
        doc.header["$LUNITS"] = 2
        for op, name in LAYER_NAMES.items():
            doc.layers.add(name, color=prof.styles[op].aci)
        msp = doc.modelspace()
        r = TOL.precision
        for text in drawing.texts:
            msp.add_text(text.text, height=text.height, dxfattribs={"layer": LAYER_NAMES[text.op]}) \
                .set_placement((round(text.x, r), round(text.y, r)))
        for item in drawing.ordered():
            layer = {"layer": LAYER_NAMES[item.op]}
            if isinstance(item, Circle):
                msp.add_circle((round(item.centre[0], r), round(item.centre[1], r)), round(item.radius, r),
                               dxfattribs=layer)
            else:
                pts = [(round(float(x), r), round(float(y), r), round(float(b), 12))
                       for (x, y), b in zip(item.points, item.bulges)]
                msp.add_lwpolyline(pts, format="xyb", close=True, dxfattribs=layer)
        doc.set_modelspace_vport(height=drawing.height, center=(drawing.width / 2, drawing.height / 2))
        stream = io.StringIO()
        doc.write(stream)
        return stream.getvalue().encode("utf-8")
    finally:
        ezdxf.options.write_fixed_meta_data_for_testing = saved


def _loop_points(loop: Loop, step_deg: float = 3.0) -> np.ndarray:
    """The loop as a polyline, arcs sampled every ``step_deg`` (for pictures only)."""
    out = []
    pts = loop.points
    for i in range(len(pts)):
        p, q, b = pts[i], pts[(i + 1) % len(pts)], float(loop.bulges[i])
        out.append(p)
        if abs(b) < 1e-12:
            continue
        sweep = 4.0 * math.atan(b)
        chord = q - p
        r = float(np.linalg.norm(chord)) * (1 + b * b) / (4 * abs(b))
        mid = (p + q) / 2.0
        normal = np.array([-chord[1], chord[0]]) / np.linalg.norm(chord)
        centre = mid + normal * (r * math.cos(sweep / 2.0)) * math.copysign(1.0, b)
        a0 = math.atan2(p[1] - centre[1], p[0] - centre[0])
        steps = max(2, int(abs(math.degrees(sweep)) / step_deg))
        for t in np.linspace(0, sweep, steps + 1)[1:-1]:
            out.append(centre + r * np.array([math.cos(a0 + t), math.sin(a0 + t)]))
    return np.asarray(out)


def render_plate_png(drawings: list[PlateDrawing], dpi: int = 110) -> bytes:
    """A picture of one or more plates side by side: red cuts, black engraving."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure
    from matplotlib.patches import Circle as CirclePatch

    colours = {Operation.CUT: "#d62728", Operation.LABEL: "#222222"}
    fig = Figure(figsize=(5.0 * len(drawings), 5.3))
    for i, d in enumerate(drawings):
        ax = fig.add_subplot(1, len(drawings), i + 1)
        for item in d.ordered():
            colour = colours[item.op]
            if isinstance(item, Circle):
                ax.add_patch(CirclePatch(item.centre, item.radius, fill=False, ec=colour, lw=0.8))
            else:
                p = _loop_points(item)
                ax.plot(*np.vstack([p, p[:1]]).T, color=colour, lw=0.8)
        for t in d.texts:
            ax.text(t.x, t.y, t.text, fontsize=5, color=colours[t.op])
        ax.set_xlim(0, d.width)
        ax.set_ylim(0, d.height)
        ax.set_aspect("equal")
        ax.set_title(f"{d.metadata['part']} ({d.width:.0f} x {d.height:.0f} mm)", fontsize=9)
        ax.tick_params(labelsize=7)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, metadata={"Software": None})
    return buf.getvalue()
