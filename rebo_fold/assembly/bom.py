"""Bill of materials: sheets, printed parts, tendon, fasteners, and estimated masses.

Masses come from the geometry: a spring's sheet area (its cut outline,
tabs included) times the paper's areal density, a plate's cut area times
its thickness and the acrylic's density, a pulley's solid volume times the
print density.  Densities (stated in every BOM):

* synthetic paper, 8 mil polyester-coated: 250 g/m² (``fold3d.measure``);
* cast acrylic (PMMA): 1.19 g/cm³;
* PLA: 1.24 g/cm³, printed solid (a lighter infill only lowers it).

The paper reports about 16 g per spring and about 220 g for the compliant
body; our estimates are lower (sheet alone, no transfer tape or trimming;
the paper's plates and paddle are not specified), and the BOM says by how much.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..fold3d.measure import AREAL_DENSITY_G_M2, PAPER_DOUBLE_REBO_MASS_G
from .checks import robot_checks, stroke_report
from .plates import PlateLayout
from .robot import N_LEGS, RobotSpec

ACRYLIC_DENSITY = 1.19        # g/cm^3
PAPER_BODY_MASS_G = 220.0     # the paper's compliant body
SHEET_MARGIN = 5.0            # mm of stock round every part, as in the drawings
PULLEY_DROP = 4.0             # mm between the bottom plate and the pulley's flange
PAPER_NAME = "8 mil (0.2 mm) polyester-coated synthetic paper"


def pattern_area(pat) -> float:
    """Area of the cut sheet (mm^2): the outline polygon, tabs included."""
    p = pat.vertices_coords[pat.outline()]
    return float(0.5 * abs(np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1])))


def plate_mass(plate: PlateLayout) -> float:
    return plate.area * plate.thickness * 1e-3 * ACRYLIC_DENSITY


def tendon_length(robot: RobotSpec) -> float:
    """One leg (mm): top knot to spool anchor at rest, plus the full stroke wound on the spool."""
    p = robot.plate.thickness
    flange = robot.params.pulley_radius + robot.pulley.flange_height
    drop = PULLEY_DROP + flange          # plate underside to the tangent point, level with the pulley axis
    return robot.spring_length + 2 * p + drop + robot.params.stroke + robot.tendon.knot_allowance


def pulley_drop(robot: RobotSpec) -> float:
    """Depth of the pulley axis below the bottom plate's top face (mm)."""
    return robot.plate.thickness + PULLEY_DROP + robot.params.pulley_radius + robot.pulley.flange_height


def _item(category: str, part: str, description: str, quantity: int, size: str = "", unit_mass: float | None = None,
          file: str | None = None) -> dict[str, Any]:
    return {"category": category, "part": part, "description": description, "quantity": quantity,
            "size_mm": size, "unit_mass_g": unit_mass,
            "mass_g": None if unit_mass is None else unit_mass * quantity, "files": file}


def build_bom(robot: RobotSpec, patterns: dict[str, Any], plates: dict[str, PlateLayout],
              pulley_volume: float, files: dict[str, str] | None = None) -> dict[str, Any]:
    """The BOM as a JSON-ready dict (mm, g)."""
    files = files or {}
    items = []
    spring_mass = 0.0
    for layer, pat in patterns.items():
        area = pattern_area(pat)
        mass = area * 1e-6 * AREAL_DENSITY_G_M2
        spring_mass += mass
        w, h = pat.width + 2 * SHEET_MARGIN, pat.height + 2 * SHEET_MARGIN
        items.append(_item("sheet", f"spring-{layer}", f"{PAPER_NAME}; {layer} layer of the juggler spring "
                           f"(cut area {area:.0f} mm²)", N_LEGS, f"{w:.1f} x {h:.1f}", mass,
                           files.get(f"spring-{layer}")))
    acrylic = {}
    for name, plate in plates.items():
        x0, y0, x1, y1 = plate.bounds
        acrylic[name] = plate_mass(plate)
        items.append(_item("sheet", plate.part, f"cast acrylic {plate.thickness:g} mm, laser cut "
                           f"(cut area {plate.area:.0f} mm²)", 1,
                           f"{x1 - x0 + 2 * SHEET_MARGIN:.1f} x {y1 - y0 + 2 * SHEET_MARGIN:.1f} x {plate.thickness:g}",
                           acrylic[name], files.get(plate.part)))
    pulley_mass = pulley_volume * 1e-3 * robot.pulley.density
    pr = robot.pulley
    flange_d = 2 * (robot.params.pulley_radius + pr.flange_height)
    items.append(_item("printed", "pulley", f"tendon spool r_p = {robot.params.pulley_radius:g} mm, PLA solid "
                       f"({pulley_volume:.0f} mm³), bore {pr.bore:g} mm", N_LEGS,
                       f"Ø{flange_d:g} x {2 * pr.flange_thickness + pr.width + pr.hub_length:g}", pulley_mass,
                       files.get("pulley")))
    leg = tendon_length(robot)
    tendon_mass = leg * 1e-3 * robot.tendon.mass_per_metre
    items.append(_item("tendon", "tendon", f"{robot.tendon.material}; {leg:.0f} mm per leg incl. "
                       f"{robot.tendon.knot_allowance:g} mm for knots", N_LEGS, f"{leg:.0f}", tendon_mass))
    m = robot.motor
    screws = N_LEGS * m.holes
    items += [
        _item("fastener", "motor-screw", f"{m.screw}, bracket to bottom plate", screws),
        _item("fastener", "motor-nut", "M3 hex nut", screws),
        _item("fastener", "set-screw", pr.set_screw + ", pulley to motor shaft", N_LEGS),
        _item("fastener", "tendon-washer", "M2 washer under the tendon's top knot", N_LEGS),
        _item("consumable", "transfer-tape", "double-sided transfer tape for the glue seams and tabs",
              2 * N_LEGS, f"{max(p.height for p in patterns.values()):.0f} long"),
        _item("bought", "motor", f"gearmotor with {pr.bore - 0.2:g} mm shaft, stall torque >= "
              f"{robot.params.torque_limit:.3f} N·m", N_LEGS),
        _item("bought", "motor-bracket", f"L bracket, {m.holes} x Ø{m.hole_diameter:g} on "
              f"{m.spacing:g} x {m.pitch:g} mm", N_LEGS),
        _item("bought", "force-sensor", f"round force sensor Ø{robot.sensor.diameter:g} mm (FSR 402 class)", 1,
              f"Ø{robot.sensor.diameter:g}", robot.sensor.mass),
    ]
    body = N_LEGS * spring_mass + sum(acrylic.values()) + robot.sensor.mass + N_LEGS * tendon_mass
    masses = {
        "spring_g": spring_mass,
        "spring_paper_g": PAPER_DOUBLE_REBO_MASS_G,
        "spring_ratio": spring_mass / PAPER_DOUBLE_REBO_MASS_G,
        "plates_g": sum(acrylic.values()),
        "pulleys_g": N_LEGS * pulley_mass,
        "compliant_body_g": body,
        "compliant_body_paper_g": PAPER_BODY_MASS_G,
        "compliant_body_ratio": body / PAPER_BODY_MASS_G,
        "compliant_body_includes": "3 springs, both plates, force sensor and tendons; no motors, brackets or pulleys",
    }
    return {
        "units": {"length": "mm", "mass": "g", "area": "mm^2", "volume": "mm^3", "torque": "N·m"},
        "densities": {"paper_g_per_m2": AREAL_DENSITY_G_M2, "acrylic_g_per_cm3": ACRYLIC_DENSITY,
                      "pla_g_per_cm3": robot.pulley.density, "tendon_g_per_m": robot.tendon.mass_per_metre},
        "items": items,
        "masses": masses,
        "stroke": stroke_report(robot),
        "checks": [c.as_dict() for c in robot_checks(robot, plates, patterns)],
    }
