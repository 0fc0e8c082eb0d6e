"""SVG and DXF re-read: true size, layers, closed outline, no doubled lines."""

from __future__ import annotations

import io
import math
import xml.etree.ElementTree as ET

import ezdxf
import numpy as np
import pytest
from shapely.geometry import LineString, Point, Polygon
from shapely.ops import unary_union

from rebo_fold.formats import render
from rebo_fold.formats.drawing import DrawOptions
from rebo_fold.formats.layers import PROFILES, Operation
from rebo_fold.pattern.layout import build_pattern
from rebo_fold.pattern.spec import ReboSpec

NS = {"s": "http://www.w3.org/2000/svg"}
SPECS = [ReboSpec(), ReboSpec(cone_angle=25, base_side=19, tuck=0), ReboSpec(n_sides=4, cone_angle=55, tuck=2)]


def parse_svg(data: bytes):
    root = ET.fromstring(data)
    w, h = (float(root.get(k).removesuffix("mm")) for k in ("width", "height"))
    vb = [float(v) for v in root.get("viewBox").split()]
    unit = w / vb[2]
    segs, closed = [], []
    for el in root.iter():
        tag = el.tag.split("}")[1]
        if tag == "line":
            p = [(float(el.get(a)) * unit, (vb[3] - float(el.get(b))) * unit) for a, b in (("x1", "y1"), ("x2", "y2"))]
            segs.append((el.get("stroke"), float(el.get("stroke-opacity")), p))
        elif tag == "path":
            toks = el.get("d").replace("M", "").replace("Z", "").split("L")
            p = [(float(t.split()[0]) * unit, (vb[3] - float(t.split()[1])) * unit) for t in toks]
            (closed if el.get("d").endswith("Z") else segs).append((el.get("stroke"), 1.0, p))
        if tag in ("line", "path"):
            assert el.get("fill") == "none" and el.get("transform") is None and el.get("class") is None
    return root, (w, h, vb, unit), segs, closed


def lengths_by_assignment(pat):
    length = pat.edge_lengths()
    return {a: float(length[pat.edges_assignment == a].sum()) for a in "MV"}


def no_overlaps(lines) -> bool:
    """Segments that double or overlap each other shrink under a union."""
    total = sum(l.length for l in lines)
    return math.isclose(unary_union(lines).length, total, rel_tol=1e-7)


@pytest.mark.parametrize("spec", SPECS, ids=lambda s: s.describe()[:40])
def test_laser_svg_true_size_colours_and_lengths(spec):
    pat = build_pattern(spec)
    opt = DrawOptions(margin=5)
    _root, (w, h, vb, unit), segs, closed = parse_svg(render(pat, "svg", profile="laser", options=opt))
    assert vb[:2] == [0, 0] and unit == pytest.approx(1.0)
    assert w == pytest.approx(pat.width + 10) and h > pat.height + 10
    prof = PROFILES["laser"].styles
    cuts = [c for c in closed if c[0] == prof[Operation.CUT].colour]
    assert len(cuts) == 1 and [c[0] for c in closed if c not in cuts] == [prof[Operation.GLUE].colour]
    outline = np.array(cuts[0][2])
    assert np.ptp(outline[:, 0]) == pytest.approx(pat.width) and np.ptp(outline[:, 1]) == pytest.approx(pat.height)
    want = lengths_by_assignment(pat)
    for letter, op in (("M", Operation.MOUNTAIN), ("V", Operation.VALLEY)):
        lines = [LineString(p) for c, _, p in segs if c == prof[op].colour]
        assert sum(l.length for l in lines) == pytest.approx(want[letter], rel=1e-7)
        assert no_overlaps(lines)
    colours = {c for c, _, _ in segs + closed}
    assert colours <= {s.colour for s in prof.values()}


def test_simulator_svg_uses_only_importer_colours_and_fold_opacity():
    pat = build_pattern(ReboSpec())
    root, (w, _h, vb, unit), segs, closed = parse_svg(render(pat, "svg", profile="simulator"))
    assert unit == pytest.approx(0.1) and w == pytest.approx(vb[2] * 0.1)
    assert not closed and all(el.tag.split("}")[1] != "g" for el in root)
    allowed = {"#000000", "#FF0000", "#0000FF", "#00FF00", "#FFFF00", "#FF00FF"}
    assert {c for c, _, _ in segs} <= allowed
    by_angle = {round(abs(a), 4) / 180 for a in pat.edges_foldAngle[pat.edges_assignment != "B"]}
    assert {round(o, 4) for c, o, _ in segs if c != "#000000"} <= {round(v, 4) for v in by_angle}
    shortest = min(math.dist(*p) for _, _, p in segs) / unit
    assert shortest > 3.0                     # survives the importer's 3-unit vertex merge
    assert len(segs) == len(pat.edges_vertices)


def test_svg_text_label_says_what_it_is():
    data = render(build_pattern(ReboSpec()), "svg").decode()
    assert "beta=45" in data and "printed side out" in data and "OUTSIDE of the tube" in data


@pytest.mark.parametrize("spec", SPECS, ids=lambda s: s.describe()[:40])
def test_dxf_units_layers_order_and_geometry(spec):
    pat = build_pattern(spec)
    doc = ezdxf.read(io.StringIO(render(pat, "dxf").decode()))
    assert doc.dxfversion == "AC1024" and doc.header["$INSUNITS"] == 4
    assert not doc.audit().has_errors
    layers = {l.dxf.name: l.dxf.color for l in doc.layers}
    for op, style in PROFILES["laser"].styles.items():
        assert layers[op.value.upper()] == style.aci
    ents = list(doc.modelspace())
    assert all(e.dxf.color == 256 for e in ents)                 # BYLAYER
    last = ents[-1]
    assert last.dxftype() == "LWPOLYLINE" and last.closed and last.dxf.layer == "CUT"
    pts = np.array(last.get_points("xy"))
    assert np.ptp(pts[:, 0]) == pytest.approx(pat.width) and np.ptp(pts[:, 1]) == pytest.approx(pat.height)
    order = [e.dxf.layer for e in ents]
    assert order.index("CUT") > max(i for i, l in enumerate(order) if l in ("MOUNTAIN", "VALLEY"))
    want = lengths_by_assignment(pat)
    for letter, layer in (("M", "MOUNTAIN"), ("V", "VALLEY")):
        lines = [LineString([e.dxf.start.vec2, e.dxf.end.vec2]) for e in ents
                 if e.dxftype() == "LINE" and e.dxf.layer == layer]
        lines += [LineString(e.get_points("xy")) for e in ents
                  if e.dxftype() == "LWPOLYLINE" and e.dxf.layer == layer and not e.closed]
        assert sum(l.length for l in lines) == pytest.approx(want[letter], rel=1e-7)
        assert no_overlaps(lines)


def test_perforation_makes_real_dashes_and_kerf_moves_only_cuts():
    pat = build_pattern(ReboSpec())
    plain = ezdxf.read(io.StringIO(render(pat, "dxf").decode())).modelspace()
    opt = DrawOptions(perforation=(2.0, 1.0), kerf=0.2)
    perf = list(ezdxf.read(io.StringIO(render(pat, "dxf", options=opt).decode())).modelspace())
    dashes = [e for e in perf if e.dxftype() == "LINE" and e.dxf.layer in ("MOUNTAIN", "VALLEY")]
    lengths = np.array([math.dist(e.dxf.start, e.dxf.end) for e in dashes])
    assert len(dashes) > 3 * len([e for e in plain if e.dxf.layer in ("MOUNTAIN", "VALLEY")])
    assert lengths.max() <= 2.0 + 1e-5
    cut = np.array(perf[-1].get_points("xy"))
    assert np.ptp(cut[:, 0]) == pytest.approx(pat.width + 0.2) and np.ptp(cut[:, 1]) == pytest.approx(pat.height + 0.2)
    crease_total = sum(lengths_by_assignment(pat).values())
    cut_share = lengths.sum() / crease_total
    assert 0.55 < cut_share < 0.75                               # about cut / (cut + bridge) = 2/3


def test_print_profile_has_dashed_creases_and_dxf_linetypes():
    pat = build_pattern(ReboSpec())
    svg = render(pat, "svg", profile="print").decode()
    assert 'stroke-dasharray="2 1.2"' in svg and 'stroke-dasharray="3 1 0.6 1"' in svg
    doc = ezdxf.read(io.StringIO(render(pat, "dxf", profile="print").decode()))
    assert doc.layers.get("VALLEY").dxf.linetype == "DASHED"


def test_outputs_are_deterministic():
    pat = build_pattern(ReboSpec())
    for fmt in ("svg", "dxf", "fold"):
        assert render(pat, fmt) == render(build_pattern(ReboSpec()), fmt)


def test_png_preview_is_a_png():
    data = render(build_pattern(ReboSpec()), "png")
    assert data[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("beta", [20, 35, 60])
def test_diagonals_are_drawn_at_alpha(beta):
    spec = ReboSpec(cone_angle=beta, tuck=0 if beta < 30 else 4)
    pat = build_pattern(spec)
    _, _, segs, _ = parse_svg(render(pat, "svg"))
    valley = PROFILES["laser"].styles[Operation.VALLEY].colour
    angles = []
    for colour, _, pts in segs:
        p = np.array(pts)
        d = np.diff(p, axis=0)
        for dx, dy in d[(np.abs(d[:, 0]) > 1e-6) & (np.abs(d[:, 1]) > 1e-6)]:
            assert colour == valley                       # only the diagonals are slanted
            angles.append(math.degrees(math.atan2(abs(dy), abs(dx))))
    assert len(angles) == 2 * spec.n_sides * spec.n_layers
    assert np.allclose(angles, math.degrees(spec.geometry.alpha), atol=1e-4)


def test_profiles_and_styles_are_read_only_values():
    import dataclasses

    laser = PROFILES["laser"]
    with pytest.raises(TypeError):
        PROFILES["mine"] = laser                                  # the table is a read-only mapping
    with pytest.raises(TypeError):
        laser.styles[Operation.CUT] = laser.styles[Operation.LABEL]
    with pytest.raises(dataclasses.FrozenInstanceError):
        laser.user_unit = 0.1
    with pytest.raises(dataclasses.FrozenInstanceError):
        laser.styles[Operation.CUT].colour = "#000000"
    # a variant is a new value; the original keeps its colours
    mine = dataclasses.replace(laser, name="mine", styles={**laser.styles,
                                                           Operation.CUT: dataclasses.replace(
                                                               laser.styles[Operation.CUT], colour="#FF00FF")})
    assert mine.styles[Operation.CUT].colour == "#FF00FF" and laser.styles[Operation.CUT].colour == "#FF0000"
    assert hash(laser) == hash(dataclasses.replace(laser)) and laser == dataclasses.replace(laser)
    with pytest.raises(TypeError, match="Operation to a Style"):
        dataclasses.replace(laser, styles={"cut": laser.styles[Operation.CUT]})


# -- one drawing model: arcs, circles and fitted texts, read back from SVG and DXF ------------------

def arced_drawing():
    """A rounded slot (two half circles), a hole, an engraved ring, an open arc and a fitted text."""
    from rebo_fold.formats.drawing import Circle, Drawing, Path2D, Text

    slot = Path2D(Operation.CUT, [[20, 10], [60, 10], [60, 30], [20, 30]], closed=True, role="outline",
                  bulges=[0, 1, 0, 1], name="slot")                   # half circles of radius 10 at both ends
    arc = Path2D(Operation.VALLEY, [[20, 40], [40, 40]], bulges=[-math.tan(math.pi / 8), 0])   # 90 deg, clockwise
    return Drawing(90, 50, [arc, slot], [Text(Operation.LABEL, 5, 44, 3, "fitted label", width=30)], "t", "t",
                   circles=[Circle(Operation.CUT, (30, 20), 4, name="hole"),
                            Circle(Operation.LABEL, (50, 20), 6, role="engrave")])


def test_path_geometry_arcs_included():
    from shapely.geometry import box

    d = arced_drawing()
    arc, slot = d.paths
    exact = box(20, 10, 60, 30).union(Point(20, 20).buffer(10, quad_segs=512)).union(
        Point(60, 20).buffer(10, quad_segs=512))
    assert slot.area == pytest.approx(exact.area, rel=1e-5) and slot.length == pytest.approx(80 + 20 * math.pi)
    lo, hi = slot.bounds()
    assert np.allclose(lo, (10, 10)) and np.allclose(hi, (70, 30))             # the arcs reach past the vertices
    pts = slot.polyline(0.001)
    assert np.allclose(pts[0], pts[-1]) and Polygon(pts).area == pytest.approx(exact.area, rel=1e-4)
    assert arc.length == pytest.approx(20 / math.sqrt(2) * math.pi / 2)   # chord 20, quarter circle
    assert d.extent() == pytest.approx((0, 0, 90, 50))
    with pytest.raises(ValueError, match="one finite bulge per vertex"):
        type(slot)(Operation.CUT, [[0, 0], [1, 0], [1, 1]], closed=True, bulges=[0, 1])
    with pytest.raises(ValueError):
        slot.points[0, 0] = 5.0                                           # read-only arrays


def test_svg_writes_true_circles_arcs_and_fitted_text():
    from rebo_fold.formats.svg import drawing_to_svg

    d = arced_drawing()
    root = ET.fromstring(drawing_to_svg(d, PROFILES["laser"]))
    h = float(root.get("height").removesuffix("mm"))
    circles = {c.get("id") or c.get("r"): c for c in root.iter("{http://www.w3.org/2000/svg}circle")}
    hole = circles["hole"]
    assert (float(hole.get("cx")), h - float(hole.get("cy")), float(hole.get("r"))) == (30, 20, 4)
    assert hole.get("stroke") == PROFILES["laser"].styles[Operation.CUT].colour and hole.get("fill") == "none"
    slot = root.find(".//s:path[@id='slot']", NS).get("d")
    assert slot.startswith("M 20 40 L 60 40 A 10 10 0 0 0 60 20 L 20 20 A 10 10 0 0 0 20 40") and slot.endswith("Z")
    text = root.find(".//s:text", NS)
    assert text.get("textLength") == "30" and text.get("lengthAdjust") == "spacingAndGlyphs"
    layers = [g.get("id") for g in root.findall("s:g", NS)]
    assert layers == ["label", "mountain", "valley", "glue", "cut"]
    assert [el.get("id") for el in root.find("s:g[@id='cut']", NS)] == ["hole", "slot"]   # holes, then outline


def test_dxf_writes_circles_bulged_polylines_and_fit_text():
    from ezdxf import bbox
    from ezdxf.enums import TextEntityAlignment

    from rebo_fold.formats.dxf import drawing_to_dxf

    doc = ezdxf.read(io.StringIO(drawing_to_dxf(arced_drawing(), PROFILES["laser"]).decode()))
    assert not doc.audit().has_errors and doc.header["$INSUNITS"] == 4
    msp = list(doc.modelspace())
    assert [e.dxftype() for e in msp] == ["TEXT", "CIRCLE", "LWPOLYLINE", "CIRCLE", "LWPOLYLINE"]
    text, ring, arc, hole, slot = msp
    assert (ring.dxf.layer, ring.dxf.radius) == ("LABEL", 6) and (hole.dxf.layer, hole.dxf.radius) == ("CUT", 4)
    assert tuple(hole.dxf.center)[:2] == (30, 20)
    assert slot.closed and slot.dxf.layer == "CUT" and slot is msp[-1]                   # outline last
    arcs = [e for e in slot.virtual_entities() if e.dxftype() == "ARC"]
    assert sorted((round(a.dxf.center.x, 9), a.dxf.radius) for a in arcs) == [(20, 10), (60, 10)]
    quarter = next(e for e in arc.virtual_entities() if e.dxftype() == "ARC")
    assert quarter.dxf.radius == pytest.approx(10 * math.sqrt(2)) and tuple(quarter.dxf.center)[:2] == \
        pytest.approx((30, 30))                      # clockwise going +x: it bows up, the centre below the chord
    assert text.get_placement()[0] == TextEntityAlignment.FIT
    box = bbox.extents([text])
    assert box.extmin.x == pytest.approx(5) and box.extmax.x == pytest.approx(35)     # exactly its width


def test_dxf_bytes_are_the_same_in_any_thread_and_touch_no_global_option(monkeypatch):
    from concurrent.futures import ThreadPoolExecutor
    from datetime import datetime

    from ezdxf.tools import juliandate

    from rebo_fold.assembly.plates import plate_layout
    from rebo_fold.assembly.robot import RobotSpec
    from rebo_fold.formats.drawing import build_drawing, plate_drawing
    from rebo_fold.formats.dxf import drawing_to_dxf

    options = type(ezdxf.options)
    switch = options.write_fixed_meta_data_for_testing

    def refuse(self, value):
        raise AssertionError("a DXF writer flipped ezdxf's process-wide reproducibility option")

    monkeypatch.setattr(options, "write_fixed_meta_data_for_testing", property(switch.fget, refuse))
    assert not ezdxf.options.write_fixed_meta_data_for_testing
    laser = PROFILES["laser"]
    drawings = [build_drawing(build_pattern(s), laser) for s in SPECS] + \
        [plate_drawing(plate_layout(RobotSpec(), "top")), arced_drawing()]
    serial = [drawing_to_dxf(d, laser) for d in drawings]
    assert len(set(serial)) == len(serial)
    with ThreadPoolExecutor(max_workers=4) as pool:
        parallel = list(pool.map(lambda d: drawing_to_dxf(d, laser), drawings * 4))
    assert parallel == serial * 4
    # the header as written (ezdxf.read would stamp its own clock on $TDCREATE): fixed dates and GUIDs
    lines = serial[-1].decode().splitlines()
    header = {lines[i]: lines[i + 2] for i in range(len(lines) - 2) if lines[i].startswith("$")}
    for var in ("$TDCREATE", "$TDUCREATE", "$TDUPDATE", "$TDUUPDATE"):
        assert float(header[var]) == pytest.approx(juliandate(datetime(2000, 1, 1)))
    assert header["$VERSIONGUID"] == header["$FINGERPRINTGUID"] == "{00000000-0000-0000-0000-000000000000}"


def test_a_profile_draws_only_its_own_layers():
    from rebo_fold.formats.dxf import drawing_to_dxf
    from rebo_fold.formats.svg import drawing_to_svg

    sim = PROFILES["simulator"]                      # cut, mountain, valley: no label layer
    root = ET.fromstring(drawing_to_svg(arced_drawing(), sim))
    assert not root.findall(".//s:text", NS) and len(root.findall(".//s:circle", NS)) == 1   # the hole, no ring
    assert all(el.tag.split("}")[1] != "g" for el in root)
    doc = ezdxf.read(io.StringIO(drawing_to_dxf(arced_drawing(), sim).decode()))
    assert {e.dxf.layer for e in doc.modelspace()} == {"CUT", "VALLEY"} and "LABEL" not in doc.layers


def _chain_pairs(chains) -> list[tuple]:
    return [tuple(sorted((tuple(a), tuple(b)))) for c in chains for a, b in zip(c[:-1], c[1:])]


@pytest.mark.parametrize("seed", range(40))
def test_chains_cover_every_edge_once_and_pass_only_through_vertices_where_two_meet(seed):
    from rebo_fold.formats.drawing import chain_edges

    rng = np.random.default_rng(seed)
    n = int(rng.integers(4, 30))
    coords = rng.uniform(0, 100, (n, 2))             # random points: no three on a line, so none is dropped
    pairs = {tuple(sorted(rng.choice(n, 2, replace=False).tolist())) for _ in range(int(rng.integers(1, 3 * n)))}
    edges = np.array(sorted(pairs))
    chains = chain_edges(edges, coords)
    expected = sorted(tuple(sorted((tuple(coords[a]), tuple(coords[b])))) for a, b in edges)
    assert sorted(_chain_pairs(chains)) == expected
    degree = np.bincount(edges.ravel(), minlength=n)
    index = {tuple(p): i for i, p in enumerate(coords)}
    for c in chains:
        inner = [index[tuple(p)] for p in c[1:-1]]
        assert all(degree[v] == 2 for v in inner)
        ends = [index[tuple(c[0])], index[tuple(c[-1])]]
        assert all(degree[v] != 2 for v in ends) or ends[0] == ends[1]      # a chain stops only where it must
    edge_index = {tuple(sorted(e)): k for k, e in enumerate(edges.tolist())}
    firsts = [min(edge_index[tuple(sorted((index[tuple(a)], index[tuple(b)])))] for a, b in zip(c[:-1], c[1:]))
              for c in chains]
    assert firsts == sorted(firsts)                                        # in the order of their first edge


def test_a_chain_stops_at_a_vertex_of_three_edges_even_when_one_of_them_stands_alone():
    from rebo_fold.formats.drawing import chain_edges

    coords = np.array([[0, 0], [10, 1], [20, 0], [30, 2], [10, 20], [12, -30]], dtype=float)
    # vertex 2 meets three edges: 1-2, 2-3 (each reached through a vertex of two) and 2-5 on its own
    edges = np.array([[0, 1], [1, 2], [2, 3], [3, 4], [2, 5]])
    chains = chain_edges(edges, coords)
    assert [c.tolist() for c in chains] == [[[0, 0], [10, 1], [20, 0]], [[20, 0], [30, 2], [10, 20]],
                                            [[20, 0], [12, -30]]]


def test_every_coordinate_is_written_as_it_is_formatted_even_a_negative_zero():
    """The SVG writer formats each coordinate once; 0.0 and -0.0 are one key of that memo but two texts."""
    from rebo_fold.formats.drawing import Drawing, Path2D
    from rebo_fold.formats.svg import _num, drawing_to_svg

    prof = PROFILES["laser"]
    lines = [Path2D(Operation.MOUNTAIN, [[0.0, 1.0], [5.0, 2.0]]),
             Path2D(Operation.MOUNTAIN, [[-0.0, 3.0], [5.0, 4.0]])]
    svg = ET.fromstring(drawing_to_svg(Drawing(10.0, 10.0, lines, [], "t", "d"), prof))
    written = [el.get("x1") for el in svg.iter("{http://www.w3.org/2000/svg}line")]
    assert written == [_num(0.0), _num(-0.0)] == ["0", "-0"]
