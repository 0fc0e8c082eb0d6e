"""DXF R2010 in millimetres ($INSUNITS = 4), one layer per operation.

Entities carry BYLAYER colour and line type and are written in cut order
(label, scores, glue marks, inner cuts, outline last); closed outlines are
closed LWPOLYLINEs, arcs are their bulges, holes are CIRCLEs.  A text given
a width is a TEXT with FIT alignment between its two ends, so no viewer's
font can run it past that width.

The same drawing always gives the same bytes, in any thread and process:
each document's dates, GUIDs and ezdxf markers are set to fixed values
(ezdxf's own ``write`` stamps the clock and a random GUID unless a global
option is flipped, which two threads writing at once would race on), and
the CLASSES section gets a fixed order (ezdxf adds the classes of the object
types in use by iterating a set, whose order follows PYTHONHASHSEED).
"""

from __future__ import annotations

import io
from datetime import datetime
from typing import Any

import ezdxf
from ezdxf import units
from ezdxf.document import CONST_GUID, CONST_MARKER_STRING, CREATED_BY_EZDXF, WRITTEN_BY_EZDXF
from ezdxf.enums import TextEntityAlignment
from ezdxf.lldxf.tagwriter import TagWriter
from ezdxf.sections.classes import ClassesSection
from ezdxf.tools import juliandate

from ..tolerances import TOL
from .drawing import Circle, Drawing, DrawOptions, build_drawing
from .layers import CUT_ORDER, Profile
from .layers import profile as get_profile

FIXED_DATE = juliandate(datetime(2000, 1, 1, 0, 0))     # what ezdxf writes in its reproducible mode
DATE_VARS = ("$TDCREATE", "$TDUCREATE", "$TDUPDATE", "$TDUUPDATE")
GUID_VARS = ("$VERSIONGUID", "$FINGERPRINTGUID")


def drawing_to_dxf(drawing: Drawing, prof: Profile) -> bytes:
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
    for text in (t for t in drawing.texts if prof.has(t.op)):    # a profile draws only its own layers
        entity = msp.add_text(text.text, height=text.height, dxfattribs={"layer": text.op.value.upper()})
        start = (round(text.x, r), round(text.y, r))
        if text.width is None:
            entity.set_placement(start)
        else:                               # squeezed or stretched to exactly its width
            entity.set_placement(start, (round(text.x + text.width, r), start[1]), align=TextEntityAlignment.FIT)
    for item in (it for it in drawing.ordered() if prof.has(it.op)):
        layer = {"layer": item.op.value.upper()}
        if isinstance(item, Circle):
            msp.add_circle((round(item.centre[0], r), round(item.centre[1], r)), round(item.radius, r),
                           dxfattribs=layer)
            continue
        pts = [(round(float(x), r), round(float(y), r)) for x, y in item.points]
        if item.bulges is not None:
            xyb = [(x, y, round(float(b), TOL.bulge_precision)) for (x, y), b in zip(pts, item.bulges)]
            msp.add_lwpolyline(xyb, format="xyb", close=item.closed, dxfattribs=layer)
        elif len(pts) == 2 and not item.closed:
            msp.add_line(pts[0], pts[1], dxfattribs=layer)
        else:
            msp.add_lwpolyline(pts, close=item.closed, dxfattribs=layer)
    doc.set_modelspace_vport(height=drawing.height, center=(drawing.width / 2, drawing.height / 2))
    return reproducible_bytes(doc)


def reproducible_bytes(doc: Any) -> bytes:
    """``doc.write`` without the clock, random GUIDs or hash-seeded order; touches no global option."""
    doc.commit_pending_changes()
    doc.update_all()                        # required classes, app ids, extents; stamps now() and a GUID ...
    for var in DATE_VARS:                   # ... which are replaced here, in this document only
        doc.header[var] = FIXED_DATE
    for var in GUID_VARS:
        doc.header[var] = CONST_GUID
    meta = doc.ezdxf_metadata()
    for key in (CREATED_BY_EZDXF, WRITTEN_BY_EZDXF):
        meta[key] = CONST_MARKER_STRING
    _sort_classes(doc)
    stream = io.StringIO()
    doc.export_sections(TagWriter(stream, write_handles=True, dxfversion=doc.dxfversion))
    return stream.getvalue().encode("utf-8")


def _sort_classes(doc: Any) -> None:
    """The version's required classes in ezdxf's own order, then every other class by name."""
    reference = ClassesSection()            # without a document it adds just the required list
    reference.add_required_classes(doc.dxfversion)
    rank = {key: i for i, key in enumerate(reference.classes)}
    classes = doc.classes.classes
    ordered = sorted(classes.items(), key=lambda kv: (rank.get(kv[0], len(rank)), kv[0]))
    classes.clear()
    classes.update(ordered)


def render_dxf(pattern, profile: str = "laser", options: DrawOptions | None = None, **_: Any) -> bytes:
    """DXF bytes of a crease pattern (or of a ready Drawing) in one profile."""
    prof = get_profile(profile)
    drawing = pattern if isinstance(pattern, Drawing) else build_drawing(pattern, prof, options)
    return drawing_to_dxf(drawing, prof)
