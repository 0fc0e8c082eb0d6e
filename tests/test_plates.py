"""Plates re-read from DXF and SVG: holes on the spring axes, slots on the tabs' hinges,
true circles and arcs, cut order, and refusals for robots that cannot be built."""

from __future__ import annotations

import io
import math
import re
import xml.etree.ElementTree as ET

import ezdxf
import numpy as np
import pytest
from ezdxf import path as dxfpath
from shapely.geometry import Point, Polygon

from rebo_fold.assembly.checks import require, robot_checks
from rebo_fold.assembly.plates import plate_layout, tabbed_patterns
from rebo_fold.assembly.robot import MotorMount, PlateSpec, RobotSpec
from rebo_fold.errors import SpecError
from rebo_fold.formats.drawing import plate_drawing
from rebo_fold.formats.dxf import drawing_to_dxf
from rebo_fold.formats.layers import PROFILES
from rebo_fold.formats.svg import drawing_to_svg
from rebo_fold.pattern.mount_tabs import MountTabs, tab_hinges

NS = "{http://www.w3.org/2000/svg}"
LASER = PROFILES["laser"]


def render_plate_dxf(drawing) -> bytes:
    return drawing_to_dxf(drawing, LASER)


def render_plate_svg(drawing) -> bytes:
    return drawing_to_svg(drawing, LASER)


def origin_of(drawing) -> np.ndarray:
    return np.asarray(drawing.metadata["plate_centre_mm"])
ROBOTS = [RobotSpec(), RobotSpec().replace(params=RobotSpec().params.__class__(d=45.0),
                                           plate=PlateSpec(thickness=4.0, slot_clearance=0.2))]


def expected_slots(robot: RobotSpec, end: str) -> list[tuple[np.ndarray, np.ndarray, float, float]]:
    """Slot centre, direction, length, width computed straight from the tabbed patterns."""
    out = []
    for angle, pos in zip(robot.leg_angles(), robot.leg_positions()):
        a = math.radians(angle)
        rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
        for pat in tabbed_patterns(robot).values():
            for h in tab_hinges(pat):
                if h.end == end:
                    out.append((pos + rot @ h.centre[:2], rot @ h.direction[:2],
                                robot.tabs.width + robot.plate.slot_clearance,
                                2 * pat.spec.thickness + robot.plate.slot_clearance))
    return out


def read_dxf(data: bytes):
    doc = ezdxf.read(io.StringIO(data.decode()))
    auditor = doc.audit()
    assert not auditor.has_errors and not auditor.fixes
    assert doc.header["$INSUNITS"] == 4
    return doc, list(doc.modelspace())


@pytest.mark.parametrize("robot", ROBOTS, ids=["default", "d45-t4"])
@pytest.mark.parametrize("name", ["bottom", "top"])
def test_dxf_holes_and_slots_match_the_springs(robot, name):
    layout = plate_layout(robot, name)
    drawing = plate_drawing(layout)
    origin = origin_of(drawing)
    _doc, ents = read_dxf(render_plate_dxf(drawing))
    legs = robot.leg_positions() + origin
    circles = [e for e in ents if e.dxftype() == "CIRCLE" and e.dxf.layer == "CUT"]
    centres = np.array([(c.dxf.center.x, c.dxf.center.y) for c in circles])
    radii = np.array([c.dxf.radius for c in circles])
    # a tendon hole on every spring axis
    for p in legs:
        hit = np.linalg.norm(centres - p, axis=1) < 1e-6
        assert hit.sum() == 1 and radii[hit][0] == pytest.approx(robot.plate.tendon_hole / 2)
    # slots: closed 4-vertex polylines, one per tab, where the tab's hinge is
    slots = [e for e in ents if e.dxftype() == "LWPOLYLINE" and e.dxf.layer == "CUT" and len(e) == 4]
    want = expected_slots(robot, name)
    assert len(slots) == len(want) == 3 * 2 * robot.tabs.count
    got = [np.array([p[:2] for p in s.get_points()]) for s in slots]
    for centre, direction, length, width in want:
        match = [g for g in got if np.linalg.norm(g.mean(axis=0) - (centre + origin)) < 1e-6]
        assert len(match) == 1
        g = match[0]
        sides = sorted(np.linalg.norm(np.roll(g, -1, axis=0) - g, axis=1))
        assert sides[0] == pytest.approx(width, abs=1e-6) and sides[-1] == pytest.approx(length, abs=1e-6)
        long_side = g[1] - g[0] if np.linalg.norm(g[1] - g[0]) > width + 1e-6 else g[2] - g[1]
        assert abs(abs(long_side @ direction) / np.linalg.norm(long_side) - 1) < 1e-9
        assert length - robot.tabs.width == pytest.approx(robot.plate.slot_clearance)
    # plate-specific features
    motor = [c for c, r in zip(centres, radii) if r == pytest.approx(robot.motor.hole_diameter / 2)]
    engraved = [e for e in ents if e.dxftype() == "CIRCLE" and e.dxf.layer == "LABEL"]
    if name == "bottom":
        assert len(motor) == 3 * robot.motor.holes and not engraved
        r_s = robot.spring_outer_radius
        for c in motor:          # screw heads stay off every spring's footprint
            assert np.linalg.norm(legs - c, axis=1).min() >= r_s + robot.motor.head_diameter / 2
    else:
        assert len(engraved) == 1 and engraved[0].dxf.radius == pytest.approx(robot.sensor.diameter / 2)
        assert np.allclose((engraved[0].dxf.center.x, engraved[0].dxf.center.y), origin)
        wire = [c for c, r in zip(centres, radii) if r == pytest.approx(robot.sensor.wire_hole / 2)]
        assert len(wire) == 1 and np.linalg.norm(wire[0] - origin) > robot.sensor.diameter / 2


@pytest.mark.parametrize("name", ["bottom", "top"])
def test_dxf_outline_is_three_true_arcs_round_the_springs_and_cut_last(name):
    robot = RobotSpec()
    layout = plate_layout(robot, name)
    drawing = plate_drawing(layout)
    origin = origin_of(drawing)
    _, ents = read_dxf(render_plate_dxf(drawing))
    outline = ents[-1]
    assert outline.dxftype() == "LWPOLYLINE" and outline.closed and outline.dxf.layer == "CUT"
    arcs = [e for e in outline.virtual_entities() if e.dxftype() == "ARC"]
    assert len(arcs) == 3
    for arc in arcs:
        centre = np.array([arc.dxf.center.x, arc.dxf.center.y]) - origin
        assert np.linalg.norm(robot.leg_positions() - centre, axis=1).min() < 1e-6
        assert arc.dxf.radius == pytest.approx(layout.corner_radius, abs=1e-6)
    assert layout.corner_radius >= robot.spring_outer_radius + robot.plate.edge_margin
    flat = Polygon(np.asarray(list(dxfpath.make_path(outline).flattening(0.001)))[:, :2])
    exact = Polygon(layout.corners).buffer(layout.corner_radius, quad_segs=256).area
    assert flat.area == pytest.approx(exact, rel=1e-4)
    # every spring footprint lies inside the plate
    for p in robot.leg_positions() + origin:
        assert flat.contains(Point(p).buffer(robot.spring_outer_radius))
    # cut order: engraving, inner cuts, outline last
    layers = [e.dxf.layer for e in ents]
    assert layers.index("CUT") > max(i for i, lay in enumerate(layers) if lay == "LABEL")


def svg_arc_centre(p, q, r, large, sweep):
    """Centre of an SVG arc (rx = ry = r, no rotation), per SVG 1.1 appendix F.6.5."""
    x1, y1 = (p - q) / 2
    k = math.sqrt(max(r * r - x1 * x1 - y1 * y1, 0.0) / (x1 * x1 + y1 * y1))
    sign = 1.0 if large != sweep else -1.0
    return np.array([sign * k * y1, -sign * k * x1]) + (p + q) / 2


@pytest.mark.parametrize("name", ["bottom", "top"])
def test_svg_true_size_circles_and_arc_outline(name):
    robot = RobotSpec()
    layout = plate_layout(robot, name)
    drawing = plate_drawing(layout)
    root = ET.fromstring(render_plate_svg(drawing))
    w, h = (float(root.get(k).removesuffix("mm")) for k in ("width", "height"))
    assert root.get("viewBox") == f"0 0 {root.get('width')[:-2]} {root.get('height')[:-2]}"
    assert w == pytest.approx(drawing.width) and h == pytest.approx(drawing.height)
    to_svg = lambda p: np.array([p[0], h - p[1]])            # noqa: E731
    circles = root.findall(f".//{NS}circle")
    centres = {c.get("id"): np.array([float(c.get("cx")), float(c.get("cy"))]) for c in circles}
    for i, p in enumerate(robot.leg_positions() + origin_of(drawing), 1):
        np.testing.assert_allclose(centres[f"tendon-{i}"], to_svg(p), atol=1e-6)
    for c in circles:
        assert c.get("fill") == "none" and c.get("stroke") and c.get("transform") is None
    red = [c for c in circles if c.get("stroke") == "#FF0000"]
    assert len(red) == len([x for x in layout.holes if not x.engrave])
    outline = root.find(f".//{NS}path[@id='outline']")
    d = outline.get("d")
    assert d.endswith("Z") and d.count("A") == 3
    nums = lambda s: [float(v) for v in s.split()]           # noqa: E731
    cmds = re.findall(r"([MLA])([^MLAZ]*)", d)
    cur = None
    legs_svg = [to_svg(p) for p in robot.leg_positions() + origin_of(drawing)]
    for cmd, args in cmds:
        v = nums(args)
        if cmd == "A":
            r, _, _, large, sweep, x, y = v
            centre = svg_arc_centre(cur, np.array([x, y]), r, int(large), int(sweep))
            assert min(np.linalg.norm(centre - q) for q in legs_svg) < 1e-4
            cur = np.array([x, y])
        else:
            cur = np.array(v[-2:])
    slots = [p for p in root.findall(f".//{NS}path") if (p.get("id") or "").startswith("slot-")]
    assert len(slots) == 3 * 2 * robot.tabs.count


def test_default_robot_passes_every_check():
    checks = robot_checks(RobotSpec())
    assert checks and all(c.ok for c in checks), [c for c in checks if not c.ok]
    require(checks)


@pytest.mark.parametrize("robot,parameter", [
    (lambda: RobotSpec().replace(params=RobotSpec().params.__class__(d=22.0)), "d"),
    (lambda: RobotSpec(motor=MotorMount(offset=20.0)), "motor.offset"),
    (lambda: RobotSpec(tabs=MountTabs(length=3.0)), "tabs.length"),
    (lambda: RobotSpec(plate=PlateSpec(tendon_hole=14.0)), "plate.tendon_hole"),
])
def test_robots_that_cannot_be_built_are_refused(robot, parameter):
    with pytest.raises(SpecError) as err:
        require(robot_checks(robot()))
    assert err.value.parameter == parameter


def test_kerf_shrinks_holes_and_grows_the_outline():
    robot = RobotSpec(plate=PlateSpec(kerf=0.2))
    layout = plate_layout(robot, "bottom")
    drawing = plate_drawing(layout, kerf=0.2)
    tendon = next(c for c in drawing.circles if c.name == "tendon-1")
    assert tendon.radius == pytest.approx(robot.plate.tendon_hole / 2 - 0.1)
    outline = next(p for p in drawing.paths if p.role == "outline")
    r = np.linalg.norm(outline.points[0] - (origin_of(drawing) + layout.corners[0]))
    assert r == pytest.approx(layout.corner_radius + 0.1)


# -- plates on the cutter's sheets -----------------------------------------------------------------

def turned_plate_build(kerf: float = 0.2):
    """One bottom plate without text (so it may turn) on a 170 x 160 mm sheet: it fits only turned."""
    from rebo_fold.fabrication.bundle import build_bundle
    from rebo_fold.fabrication.project import project_from_dict

    project = project_from_dict({
        "machine": {"bed": "170x160", "kerf": kerf},
        "materials": {"acrylic": {"thickness": 3, "density": 1.19}},
        "parts": [{"kind": "plate", "plates": "bottom", "engrave_text": False}],
        "output": {"formats": ["svg", "dxf"], "jobsheet": False}})
    return build_bundle(project)


def test_a_turned_plate_keeps_true_circles_and_arcs_on_the_sheet():
    kerf = 0.2
    b = turned_plate_build(kerf)
    robot, layout = RobotSpec(), plate_layout(RobotSpec(), "bottom")
    (at,) = b.layouts["acrylic"].placements
    assert at.rotated and at.part == "juggler-bottom-plate"
    # expected positions straight from the layout: plate frame -> the part's footprint (the outline's
    # box, grown by kerf/2) -> turned 90 degrees counter-clockwise onto the sheet at the placement
    x0, y0, _x1, y1 = np.array(layout.bounds) + np.array([-1, -1, 1, 1]) * kerf / 2

    def on_sheet(p):
        u, v = p[0] - x0, p[1] - y0
        return np.array([at.x + (y1 - y0) - v, at.y + u])

    files = {f.path: f.data for f in b.outputs.files}
    sheet = b.sheets[0]
    _, ents = read_dxf(files[sheet.files["dxf"]])
    circles = [e for e in ents if e.dxftype() == "CIRCLE"]
    assert len(circles) == len(layout.holes)
    for hole in layout.holes:
        want = on_sheet(hole.centre)
        (hit,) = [c for c in circles if np.linalg.norm(np.array(c.dxf.center)[:2] - want) < 1e-5]
        assert hit.dxf.radius == pytest.approx(hole.diameter / 2 - kerf / 2, abs=1e-6) and hit.dxf.layer == "CUT"
    outline = ents[-1]
    assert outline.dxftype() == "LWPOLYLINE" and outline.closed
    arcs = [e for e in outline.virtual_entities() if e.dxftype() == "ARC"]
    assert len(arcs) == 3
    legs = np.array([on_sheet(p) for p in robot.leg_positions()])
    for arc in arcs:                                  # same radius, centres turned with the spring axes
        assert arc.dxf.radius == pytest.approx(layout.corner_radius + kerf / 2, abs=1e-6)
        assert np.linalg.norm(legs - np.array(arc.dxf.center)[:2], axis=1).min() < 1e-5
    slots = [e for e in ents if e.dxftype() == "LWPOLYLINE" and e is not outline]
    assert len(slots) == len(layout.slots)
    for s in layout.slots:
        want = on_sheet(s.centre)
        (hit,) = [e for e in slots if np.linalg.norm(np.array(e.get_points("xy")).mean(axis=0) - want) < 1e-5]
        assert not hit.has_arc
    # the SVG says the same: circles and arc radii in mm
    root = ET.fromstring(files[sheet.files["svg"]])
    h = float(root.get("height").removesuffix("mm"))
    svg_circles = {c.get("id"): c for c in root.iter(f"{NS}circle")}
    tendon = svg_circles["juggler-bottom-plate-1-tendon-1"]
    want = on_sheet(robot.leg_positions()[0])
    assert (float(tendon.get("cx")), h - float(tendon.get("cy"))) == pytest.approx(tuple(want), abs=1e-5)
    d = root.find(f".//{NS}path[@id='juggler-bottom-plate-1-outline']").get("d")
    radii = {round(float(r), 4) for r in re.findall(r"A (\S+) ", d)}
    assert radii == {round(layout.corner_radius + kerf / 2, 4)}


def test_plate_parts_have_the_plates_area_and_mass():
    b = turned_plate_build(kerf=0.0)
    part = b.parts["juggler-bottom-plate"]
    layout = plate_layout(RobotSpec(), "bottom")
    assert part.area == pytest.approx(layout.area, rel=1e-3)       # shapely's polygonal arcs are a bit short
    from rebo_fold.assembly.bom import plate_mass

    mass = b.project.materials["acrylic"].mass_g(part.area)
    assert mass == pytest.approx(plate_mass(layout), rel=1e-3)
