"""Consistency checks across springs, plates, motors and pulleys (mm, N, N·m).

Each check states what it compares, the value, the bound and whether it
holds; ``require`` turns the first failure into a ``SpecError`` naming the
parameter to change, so ``rebo robot`` refuses a robot that cannot be built.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from itertools import combinations
from typing import Any

from ..errors import SpecError
from ..tolerances import TOL
from .plates import PlateLayout, plate_layout, tabbed_patterns
from .robot import RobotSpec

TAB_FOLD_OVER = 2.0      # mm of tab beyond the plate, to fold flat and tape under it


@dataclass(frozen=True)
class Check:
    name: str
    ok: bool
    value: float
    bound: float
    unit: str
    text: str
    parameter: str           # what to change if it fails
    feasible: str | None = None

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)



def _axis(plate: PlateLayout, hole: Any) -> tuple[float, float]:
    """Where the spring axis of a leg's hole is on the plate (mm)."""
    assert hole.leg is not None, f"hole {hole.name} belongs to no leg"
    x, y = plate.corners[hole.leg - 1]
    return float(x), float(y)

def _min_gap(shapes: list[tuple[str, Any]]) -> tuple[float, str]:
    best, names = math.inf, ""
    for (na, a), (nb, b) in combinations(shapes, 2):
        gap = a.distance(b)
        if gap < best:
            best, names = gap, f"{na} / {nb}"
    return best, names


def plate_checks(robot: RobotSpec, plate: PlateLayout) -> list[Check]:
    from shapely.geometry import Point

    out: list[Check] = []
    r_s = robot.spring_outer_radius
    boundary = plate.outline_polygon.exterior
    inside = min(boundary.distance(Point(p)) - r_s for p in plate.corners)
    out.append(Check(f"{plate.name}.spring_inside", inside >= 0, inside, 0.0, "mm",
                     "spring footprint (fin tips) inside the plate edge", "plate.edge_margin",
                     "plate.edge_margin >= 1"))
    axis_err = max(math.dist(h.centre, _axis(plate, h)) for h in plate.holes_named("tendon-"))
    out.append(Check(f"{plate.name}.tendon_on_axis", axis_err <= TOL.merge, axis_err, TOL.merge, "mm",
                     "distance of the tendon hole centre from the spring axis", "d"))
    if plate.name == "bottom":
        head = robot.motor.head_diameter / 2.0
        clear = min(math.dist(h.centre, _axis(plate, h)) - head - r_s
                    for h in plate.holes_named("motor-"))
        out.append(Check("bottom.motor_screws_clear_spring", clear >= 0, clear, 0.0, "mm",
                         "motor-bracket screw heads beyond the spring footprint", "motor.offset",
                         f"motor.offset >= {robot.motor.offset - clear:.2f}"))
    else:
        s = robot.sensor
        clear = robot.d - r_s - s.diameter / 2.0
        out.append(Check("top.sensor_clear_springs", clear >= 0, clear, 0.0, "mm",
                         "force sensor outline clear of the springs' footprints", "sensor.diameter",
                         f"sensor.diameter <= {2 * (robot.d - r_s):.2f}"))
    web = robot.plate.min_web
    cuts = plate.cut_shapes()
    gap, between = _min_gap(cuts)
    edge = min(plate.outline_polygon.exterior.distance(g) for _, g in cuts)
    blame, fix = _web_blame(robot, between, web - gap)
    out += [
        Check(f"{plate.name}.web", gap >= web, gap, web, "mm",
              f"narrowest acrylic between two cuts ({between})", blame, fix),
        Check(f"{plate.name}.edge_web", edge >= web, edge, web, "mm", "narrowest acrylic between a cut and the "
              "plate edge", "plate.edge_margin", f"plate.edge_margin >= {robot.plate.edge_margin + web - edge:.2f}"),
    ]
    return out


def _web_blame(robot: RobotSpec, between: str, short: float) -> tuple[str, str]:
    """Which parameter to change when two cuts come too close."""
    names = between.split(" / ")
    if all(n.startswith("slot-") for n in names) and len({n.rsplit("-", 1)[1] for n in names}) == 1:
        n = robot.spring.outer.n_sides          # outer and inner tabs on the same panel
        return "tabs.count", f"tabs.count <= {n // 2}"
    if "motor-" in between and "slot-" in between:
        return "motor.offset", f"motor.offset >= {robot.motor.offset + short:.2f}"
    if "motor-" in between:
        return "motor.spacing", f"motor.spacing >= {robot.motor.spacing + short:.2f}"
    if "sensor" in between:
        return "sensor.wire_hole", f"sensor.wire_hole <= {max(robot.sensor.wire_hole - 2 * short, 0.5):.2f}"
    if "tendon" in between:
        return "plate.tendon_hole", f"plate.tendon_hole <= {max(robot.plate.tendon_hole - 2 * short, 0.5):.2f}"
    return "tabs.width", f"tabs.width <= {robot.tabs.width - short:.2f}"


def spring_checks(robot: RobotSpec, patterns: dict[str, Any]) -> list[Check]:
    r_s = robot.spring_outer_radius
    spacing = robot.d * math.sqrt(3.0) - 2.0 * r_s
    out = [Check("springs_apart", spacing >= 0, spacing, 0.0, "mm",
                 "gap between neighbouring springs' footprints (axes d·√3 apart)", "d",
                 f"d >= {2 * r_s / math.sqrt(3):.2f}")]
    bore = min(s.geometry.waist_apothem - s.thickness for s in robot.spring.parts().values())
    hole = robot.plate.tendon_hole / 2.0
    out.append(Check("tendon_hole_inside_bore", hole < bore, hole, bore, "mm",
                     "tendon hole radius inside the spring's clear bore", "plate.tendon_hole",
                     f"plate.tendon_hole < {2 * bore:.2f}"))
    for layer, pat in patterns.items():
        clearance = robot.plate.slot_clearance
        out.append(Check(f"slot_fit.{layer}", clearance >= 0, clearance, 0.0, "mm",
                         f"{layer} tab {robot.tabs.width:g} mm wide, {pat.spec.thickness:g} mm sheet, in a "
                         f"{robot.tabs.width + clearance:g} x {2 * pat.spec.thickness + clearance:g} mm slot",
                         "plate.slot_clearance"))
    need = robot.plate.thickness + TAB_FOLD_OVER
    out.append(Check("tab_through_plate", robot.tabs.length >= need, robot.tabs.length, need, "mm",
                     f"tab long enough to pass the plate and fold {TAB_FOLD_OVER:g} mm flat under it",
                     "tabs.length", f"tabs.length >= {need:g}"))
    return out


def pulley_checks(robot: RobotSpec) -> list[Check]:
    flange = robot.params.pulley_radius + robot.pulley.flange_height
    gap = robot.d * math.sqrt(3.0) - 2.0 * flange
    return [Check("pulleys_apart", gap >= 0, gap, 0.0, "mm", "gap between neighbouring pulleys' flanges",
                  "pulley.flange_height")]


def stroke_report(robot: RobotSpec) -> dict[str, float]:
    """Torque-limited stroke: l_min = l_max − (τ_c / r_p) / K_s."""
    p = robot.params
    tau = p.torque_limit
    force = tau / (p.pulley_radius * 1e-3)
    l_min = p.l_max - force / p.spring_stiffness * 1e3
    geometric = robot.spring_length + robot.plate.thickness
    return {
        "torque_limit_Nm": tau,
        "pulley_radius_mm": p.pulley_radius,
        "spring_stiffness_N_per_m": p.spring_stiffness,
        "tendon_force_N": force,
        "l_max_mm": p.l_max,
        "l_min_mm": l_min,
        "stroke_mm": p.l_max - l_min,
        "stroke_fraction_of_rest_length": (p.l_max - l_min) / p.l_max,
        "motor_angle_at_l_min_deg": math.degrees(-(p.l_max - l_min) / p.pulley_radius),
        "spring_rest_length_mm": robot.spring_length,
        "plate_midplane_distance_at_rest_mm": geometric,
    }


def robot_checks(robot: RobotSpec, plates: dict[str, PlateLayout] | None = None,
                 patterns: dict[str, Any] | None = None) -> list[Check]:
    patterns = patterns or tabbed_patterns(robot)
    plates = plates or {n: plate_layout(robot, n, patterns) for n in ("bottom", "top")}
    out = spring_checks(robot, patterns)
    for plate in plates.values():
        out += plate_checks(robot, plate)
    return out + pulley_checks(robot)


def require(checks: list[Check]) -> None:
    """Raise the first failed check as a SpecError."""
    for c in checks:
        if not c.ok:
            raise SpecError(c.parameter, f"{c.name} fails: {c.text} is {c.value:.3f} {c.unit} "
                            f"(need {'<' if c.name == 'tendon_hole_inside_bore' else '>='} {c.bound:g} {c.unit})",
                            c.feasible)

