"""Nesting: parts never overlap or leave the sheet (checked on the written SVG and DXF with
shapely), the sheet count is near the area bound, oversize parts are refused clearly."""

from __future__ import annotations

import io
import itertools
import math
import xml.etree.ElementTree as ET

import ezdxf
import pytest
from shapely.geometry import LineString, Polygon, box
from shapely.ops import unary_union

from rebo_fold.errors import SpecError
from rebo_fold.fabrication.beds import BEDS, Size
from rebo_fold.fabrication.bundle import build_bundle
from rebo_fold.fabrication.nesting import Item, check_separation, lower_bound, nest
from rebo_fold.fabrication.project import project_from_dict
from rebo_fold.outputs import write_result

LASER = {"cut": "#FF0000"}


def svg_geometry(data: bytes):
    """(sheet w, h in mm, closed cut outlines as polygons, every other line)."""
    root = ET.fromstring(data)
    w, h = (float(root.get(k).removesuffix("mm")) for k in ("width", "height"))
    vb = [float(v) for v in root.get("viewBox").split()]
    assert math.isclose(vb[2], w) and math.isclose(vb[3], h)          # laser profile: 1 unit = 1 mm
    outlines, lines = [], []
    for el in root.iter():
        tag = el.tag.split("}")[1]
        if tag == "path":
            d = el.get("d")
            pts = [tuple(float(v) for v in t.split()) for t in d.replace("M", "").replace("Z", "").split("L")]
            pts = [(x, h - y) for x, y in pts]
            if d.endswith("Z") and el.get("stroke") == LASER["cut"]:
                outlines.append(Polygon(pts))
            else:
                lines.append(LineString(pts))
        elif tag == "line":
            lines.append(LineString([(float(el.get("x1")), h - float(el.get("y1"))),
                                     (float(el.get("x2")), h - float(el.get("y2")))]))
    return w, h, outlines, lines


def dxf_geometry(data: bytes):
    doc = ezdxf.read(io.StringIO(data.decode()))
    assert doc.header["$INSUNITS"] == 4
    auditor = doc.audit()
    assert not auditor.has_errors
    msp = doc.modelspace()
    outlines = [Polygon([p[:2] for p in e.get_points()]) for e in msp.query("LWPOLYLINE[layer=='CUT']") if e.closed]
    lines = [LineString([p[:2] for p in e.get_points()]) for e in msp.query("LWPOLYLINE") if not e.closed]
    lines += [LineString([tuple(e.dxf.start)[:2], tuple(e.dxf.end)[:2]]) for e in msp.query("LINE")]
    order = [e.dxf.layer for e in msp if e.dxftype() in ("LINE", "LWPOLYLINE")]
    return outlines, lines, order


def check_sheet(outlines, lines, w, h, margin, gap):
    assert outlines
    inner = box(margin - 1e-6, margin - 1e-6, w - margin + 1e-6, h - margin + 1e-6)
    for poly in outlines:
        assert poly.is_valid and inner.contains(poly)                    # stays on the sheet, inside its margins
    for a, b in itertools.combinations(outlines, 2):
        assert a.distance(b) >= gap - 1e-6                               # never overlaps, never shares a line
    parts = unary_union(outlines).buffer(1e-6)
    assert all(parts.contains(line) for line in lines)                   # every crease sits on a part
    cut_len = sum(p.exterior.length for p in outlines)
    assert math.isclose(unary_union([p.exterior for p in outlines]).length, cut_len, rel_tol=1e-9)   # no doubled cuts


@pytest.fixture(scope="module")
def multi_sheet_build():
    project = project_from_dict({
        "project": {"name": "nest-test"},
        "machine": {"bed": "hobby-495x279", "margin": 8, "gap": 2.5, "kerf": 0.2},
        "parts": [{"preset": "juggler", "count": 3}, {"name": "s35", "spec": {"cone_angle": 35}, "count": 2},
                  {"name": "fixed", "preset": "juggler-outer", "rotate": False}],
        "output": {"formats": ["svg", "dxf"], "jobsheet": False},
    })
    return build_bundle(project)


def test_written_svg_and_dxf_parts_do_not_overlap_or_leave_the_sheet(multi_sheet_build):
    b = multi_sheet_build
    files = {f.path: f.data for f in b.outputs.files}
    assert len(b.sheets) >= 2
    n_outlines = 0
    for sh in b.sheets:
        w, h, outlines, lines = svg_geometry(files[sh.files["svg"]])
        assert (w, h) == (495, 279)
        check_sheet(outlines, lines, w, h, margin=8, gap=2.5 - 0.2)          # kerf/2 each side eats into the gap
        d_outlines, d_lines, order = dxf_geometry(files[sh.files["dxf"]])
        check_sheet(d_outlines, d_lines, w, h, margin=8, gap=2.5 - 0.2)
        assert len(d_outlines) == len(outlines)
        # cut order across all parts: every score before any cut, outlines last
        first_cut = order.index("CUT")
        assert all(layer == "CUT" or layer == "GLUE" for layer in order[first_cut:])
        assert set(order[:first_cut]) <= {"MOUNTAIN", "VALLEY", "GLUE", "LABEL"}
        n_outlines += len(outlines)
    assert n_outlines == 3 * 2 + 2 + 1


def test_rotation_only_where_allowed(multi_sheet_build):
    placements = [p for layout in multi_sheet_build.layouts.values() for p in layout.placements]
    assert not any(p.rotated for p in placements if p.part == "fixed")
    assert any(p.rotated for p in placements)                       # the others did turn where it helped


def test_sheet_count_near_the_area_bound_and_fast_enough_to_be_useful():
    items = [Item("outer", i + 1, 156.0, 113.14) for i in range(30)] + \
            [Item("inner", i + 1, 120.0, 189.3) for i in range(20)]
    sheet = BEDS["laser-600x400"]
    layout = nest(items, sheet, margin=10, gap=3, band=4.8)
    assert len(layout.placements) == 50
    assert layout.sheet_count <= lower_bound(items, sheet, 10, 3, 4.8) + 1
    check_separation(layout.placements, 3)
    for p in layout.placements:
        assert 10 - 1e-9 <= p.x and p.x + p.width <= 590 + 1e-9
        assert 10 - 1e-9 <= p.label_y and p.y + p.height <= 390 + 1e-9
    # known case: identical 156 x 113 parts fit 9 to a 600 x 400 sheet (3 turned columns of 3 would not)
    same = nest([Item("outer", i + 1, 156.0, 113.14) for i in range(18)], sheet, 10, 3, 4.8)
    assert same.sheet_count == 2


def test_nesting_is_deterministic():
    items = [Item(f"p{i % 3}", i + 1, 40.0 + 7 * (i % 5), 30.0 + 11 * (i % 4)) for i in range(25)]
    a = nest(items, BEDS["a4"], 10, 2, 0)
    b = nest(items, BEDS["a4"], 10, 2, 0)
    assert a == b


def test_part_larger_than_the_bed_is_refused_with_both_sizes():
    with pytest.raises(SpecError) as err:
        nest([Item("big", 1, 300.0, 250.0)], BEDS["a4"], margin=10, gap=3)
    text = str(err.value)
    assert "300.0 x 250.0 mm" in text and "190.0 x 277.0 mm" in text and "a4 (210 x 297 mm)" in text
    # it would fit turned, but turning is not allowed
    with pytest.raises(SpecError, match="rotation not allowed"):
        nest([Item("tall", 1, 250.0, 150.0, rotate=False)], BEDS["a4"], margin=10, gap=3)
    assert nest([Item("tall", 1, 250.0, 150.0)], BEDS["a4"], 10, 3).placements[0].rotated


def test_zero_gap_is_refused():
    with pytest.raises(SpecError, match="gap"):
        nest([Item("a", 1, 10, 10)], Size("s", 100, 100), 5, 0)


def test_perforated_scores_stay_on_their_parts():
    project = project_from_dict({"machine": {"perforation": [2.0, 1.0], "bed": "a4"},
                                 "parts": [{"preset": "juggler-outer", "count": 2}],
                                 "output": {"formats": ["svg"], "jobsheet": False}})
    b = build_bundle(project)
    data = next(f.data for f in b.outputs.files if f.path.endswith(".svg"))
    w, h, outlines, lines = svg_geometry(data)
    check_sheet(outlines, lines, w, h, margin=10, gap=3)
    dashes = [line.length for line in lines if len(line.coords) == 2]
    assert len(dashes) > 500 and max(dashes) <= 2.0 + 1e-6      # real cut dashes, none longer than the cut length


@pytest.fixture(scope="module")
def dense_sheet_dxfs(tmp_path_factory):
    """Six juggler springs on 600 x 400 mm sheets: the layout whose bottom-row DXF labels used to
    overprint each other by about 8 mm (ezdxf's, and LibreCAD's, font runs wider than 0.6 em)."""
    project = project_from_dict({"parts": [{"preset": "juggler", "count": 6}],
                                 "output": {"formats": ["dxf"], "jobsheet": False}})
    b = build_bundle(project)
    folder = tmp_path_factory.mktemp("dense")
    write_result(b.outputs.result({}, b), folder)
    return b, folder


def test_dxf_labels_never_overlap_and_stay_in_their_bands(dense_sheet_dxfs):
    from ezdxf import bbox

    b, folder = dense_sheet_dxfs
    assert len(b.sheets) >= 1 and len(b.sheets[0].layout.on_sheet(0)) >= 6
    for sh in b.sheets:
        doc = ezdxf.readfile(folder / sh.files["dxf"])
        assert not doc.audit().has_errors
        boxes = {}
        for t in doc.modelspace().query("TEXT"):
            ext = bbox.extents([t])                 # measured by ezdxf with its own font metrics
            boxes[t.dxf.text] = box(ext.extmin.x, ext.extmin.y, ext.extmax.x, ext.extmax.y)
        placed = sh.layout.on_sheet(sh.index)
        assert len(boxes) == len(placed) + 1        # one label per copy and the sheet's title
        for a, c in itertools.combinations(boxes.values(), 2):
            assert a.intersection(c).area < 1e-9
        W, H, m = sh.layout.sheet.width, sh.layout.sheet.height, sh.layout.margin
        for at in placed:
            label = next(v for k, v in boxes.items() if k.startswith(at.part) and k.endswith(f" #{at.copy}"))
            band = box(at.x, at.label_y, at.x + at.label_width, at.y).buffer(1e-6)
            assert band.contains(label), (at, label.bounds)
        title = next(v for k, v in boxes.items() if k.startswith("rebo | sheet"))
        assert box(m, H - m, W - m, H).contains(title)
