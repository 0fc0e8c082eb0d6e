"""Bill of materials: masses follow from the geometry and the stated densities."""

from __future__ import annotations

import json

import pytest
from shapely.geometry import Polygon
from shapely.ops import unary_union

from rebo_fold.assembly.bom import ACRYLIC_DENSITY, PAPER_BODY_MASS_G, build_bom, tendon_length
from rebo_fold.assembly.checks import stroke_report
from rebo_fold.assembly.params import JugglerParams
from rebo_fold.assembly.plates import plate_layout, tabbed_patterns
from rebo_fold.assembly.pulley import pulley_mesh
from rebo_fold.assembly.robot import PlateSpec, RobotSpec
from rebo_fold.fold3d.measure import AREAL_DENSITY_G_M2
from rebo_fold.formats.bom import bom_json, bom_markdown


def make_bom(robot: RobotSpec):
    patterns = tabbed_patterns(robot)
    plates = {n: plate_layout(robot, n, patterns) for n in ("bottom", "top")}
    volume = float(pulley_mesh(robot.params.pulley_radius, robot.pulley).volume)
    return build_bom(robot, patterns, plates, volume), patterns, plates, volume


@pytest.mark.parametrize("robot", [RobotSpec(), RobotSpec(plate=PlateSpec(thickness=5.0))], ids=["3mm", "5mm"])
def test_masses_follow_areas_volumes_and_densities(robot):
    bom, patterns, plates, volume = make_bom(robot)
    items = {it["part"]: it for it in bom["items"]}
    spring = 0.0
    for layer, pat in patterns.items():
        # the sheet's area, independently: the union of its faces
        area = unary_union([Polygon(pat.vertices_coords[list(f)]) for f in pat.faces_vertices]).area
        item = items[f"spring-{layer}"]
        assert item["quantity"] == 3
        assert item["unit_mass_g"] == pytest.approx(area * 1e-6 * AREAL_DENSITY_G_M2, rel=1e-9)
        w, h = (float(v) for v in item["size_mm"].split(" x "))
        assert w >= pat.width and h >= pat.height
        spring += item["unit_mass_g"]
    for plate in plates.values():
        cut = plate.outline_polygon.area - sum(g.area for _, g in plate.cut_shapes())
        assert items[plate.part]["mass_g"] == pytest.approx(cut * plate.thickness * 1e-3 * ACRYLIC_DENSITY, rel=1e-9)
    assert items["pulley"]["unit_mass_g"] == pytest.approx(volume * 1e-3 * robot.pulley.density)
    m = bom["masses"]
    assert m["spring_g"] == pytest.approx(spring)
    body = 3 * spring + sum(items[p.part]["mass_g"] for p in plates.values()) + robot.sensor.mass \
        + items["tendon"]["mass_g"]
    assert m["compliant_body_g"] == pytest.approx(body)
    # the paper's 16 g springs and 220 g body are the same order: our sheet-only estimates stay below
    assert 0.5 < m["spring_ratio"] < 1.0 and m["compliant_body_paper_g"] == PAPER_BODY_MASS_G
    assert 0.3 < m["compliant_body_ratio"] < 1.5
    assert bom["densities"]["paper_g_per_m2"] == AREAL_DENSITY_G_M2
    # fasteners: one screw and nut per bracket hole, a set screw per pulley
    assert items["motor-screw"]["quantity"] == items["motor-nut"]["quantity"] == 3 * robot.motor.holes
    assert items["set-screw"]["quantity"] == 3
    assert items["tendon"]["size_mm"] == f"{tendon_length(robot):.0f}"
    assert tendon_length(robot) > robot.spring_length + 2 * robot.plate.thickness + robot.params.stroke


def test_json_and_markdown_say_the_same():
    bom, *_ = make_bom(RobotSpec())
    data = json.loads(bom_json(bom))
    assert data["units"]["mass"] == "g" and data["units"]["length"] == "mm"
    md = bom_markdown(bom)
    for it in data["items"]:
        assert f"| {it['part']} | {it['quantity']} |" in md
    assert f"| one double-layer spring | {data['masses']['spring_g']:.1f} | 16 |" in md
    assert all(c["ok"] for c in data["checks"]) and "l_min" in md


def test_torque_limited_stroke():
    robot = RobotSpec(motor_torque=0.2)
    s = stroke_report(robot)
    expected = 88.0 - (0.2 / 0.010) / 1035.0 * 1e3
    assert s["l_min_mm"] == pytest.approx(expected) and robot.params.l_min == pytest.approx(expected)
    assert s["tendon_force_N"] == pytest.approx(20.0)
    # without a torque, the paper's l_min gives the torque back
    s = stroke_report(RobotSpec(params=JugglerParams()))
    assert s["l_min_mm"] == pytest.approx(66.0) and s["torque_limit_Nm"] == pytest.approx(1035 * 0.022 * 0.010)
