"""DXF R2010 in millimetres ($INSUNITS = 4), one layer per operation.

Entities carry BYLAYER colour and line type; the outline is a closed
LWPOLYLINE; entities are written in cut order (label, scores, glue marks,
inner cuts, outline last).  Header dates and GUIDs are fixed so the same
pattern always gives the same bytes.
"""

from __future__ import annotations

import io
from typing import Any

import ezdxf
from ezdxf import units

from ..tolerances import TOL
from .drawing import Drawing, DrawOptions, build_drawing
from .layers import CUT_ORDER, Profile, profile as get_profile


def drawing_to_dxf(drawing: Drawing, prof: Profile) -> bytes:
    saved = ezdxf.options.write_fixed_meta_data_for_testing
    ezdxf.options.write_fixed_meta_data_for_testing = True     # no dates or random GUIDs
    try:
        return _build(drawing, prof)
    finally:
        ezdxf.options.write_fixed_meta_data_for_testing = saved


def _build(drawing: Drawing, prof: Profile) -> bytes:
    dashed = any(st.linetype != "CONTINUOUS" for st in prof.styles.values())
    doc = ezdxf.new("R2010", setup=["linetypes"] if dashed else False)   # no unused tables: faster
    doc.units = units.MM
    doc.header["$INSUNITS"] = 4
    doc.header["$MEASUREMENT"] = 1          # metric
    doc.header["$LUNITS"] = 2               # decimal
    for op in CUT_ORDER:
        if prof.has(op):
            style = prof.styles[op]
            doc.layers.add(op.value.upper(), color=style.aci, linetype=style.linetype)
    msp = doc.modelspace()
    r = TOL.precision
    for text in drawing.texts:
        msp.add_text(text.text, height=text.height, dxfattribs={"layer": text.op.value.upper()}) \
            .set_placement((round(text.x, r), round(text.y, r)))
    for path in drawing.ordered():
        layer = {"layer": path.op.value.upper()}
        pts = [(round(float(x), r), round(float(y), r)) for x, y in path.points]
        if len(pts) == 2 and not path.closed:
            msp.add_line(pts[0], pts[1], dxfattribs=layer)
        else:
            msp.add_lwpolyline(pts, close=path.closed, dxfattribs=layer)
    doc.set_modelspace_vport(height=drawing.height, center=(drawing.width / 2, drawing.height / 2))
    stream = io.StringIO()
    doc.write(stream)
    return stream.getvalue().encode("utf-8")


def render_dxf(pattern, profile: str = "laser", options: DrawOptions | None = None, **_: Any) -> bytes:
    """DXF bytes of a crease pattern (or of a ready Drawing) in one profile."""
    prof = get_profile(profile)
    drawing = pattern if isinstance(pattern, Drawing) else build_drawing(pattern, prof, options)
    return drawing_to_dxf(drawing, prof)
