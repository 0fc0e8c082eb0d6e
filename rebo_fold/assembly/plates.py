"""The top and bottom plates: outline, slots, holes and engraving, as exact geometry (mm).

Both plates share one outline: the equilateral triangle through the three
spring axes (circumradius ``d``) grown by a corner radius that clears each
spring's footprint (fin tips, ``spring_outer_radius``) and, on the bottom
plate, the motor brackets' holes, by ``plate.edge_margin``.  That shape is
exactly three arcs joined by the triangle's offset sides.

Slots come from the tabbed crease patterns themselves (``tab_hinges``): one
per tab, centred on the tab's hinge line, ``tab width + clearance`` long and
``2 sheet thicknesses + clearance`` wide, so a plate and its springs cannot
disagree.  Both plates are described as seen from above (+z).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..pattern.layout import CreasePattern, build_pattern
from ..pattern.mount_tabs import add_mount_tabs, tab_hinges
from .robot import RobotSpec

PLATES = ("bottom", "top")
QUAD_SEGS = 64          # shapely arc resolution for the checks (not for the output)


def rotation(deg: float) -> np.ndarray:
    a = math.radians(deg)
    return np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])


def _pt(p) -> tuple[float, float]:
    return float(p[0]), float(p[1])


@dataclass(frozen=True)
class Hole:
    name: str
    centre: tuple[float, float]
    diameter: float
    engrave: bool = False          # True: an engraved locating circle, not a through hole
    leg: int | None = None


@dataclass(frozen=True)
class Slot:
    name: str
    centre: tuple[float, float]
    direction: tuple[float, float]   # unit vector along the slot's length
    length: float
    width: float
    leg: int
    layer: str                       # outer or inner
    panel: int
    tab_width: float
    sheet_thickness: float

    def corners(self, grow: float = 0.0) -> np.ndarray:
        """(4, 2) corners counter-clockwise; ``grow`` moves every side outward."""
        c, u = np.asarray(self.centre), np.asarray(self.direction)
        v = np.array([-u[1], u[0]])
        hl, hw = self.length / 2.0 + grow, self.width / 2.0 + grow
        return np.array([c - hl * u - hw * v, c + hl * u - hw * v, c + hl * u + hw * v, c - hl * u + hw * v])


@dataclass(frozen=True)
class Label:
    text: str
    x: float
    y: float
    height: float


@dataclass(frozen=True)
class PlateLayout:
    """One plate: rounded-triangle outline, cuts and engraving (mm, plate centre at the origin)."""

    name: str                        # bottom or top
    corners: np.ndarray              # (3, 2) spring axes, counter-clockwise
    corner_radius: float
    thickness: float
    holes: list[Hole] = field(default_factory=list)
    slots: list[Slot] = field(default_factory=list)
    labels: list[Label] = field(default_factory=list)

    @property
    def part(self) -> str:
        return f"{self.name}-plate"

    def outline_arcs(self, grow: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """Outline as vertices and bulges (DXF LWPOLYLINE style), counter-clockwise.

        For corner i the arc runs from ``P_i + R n_(i-1)`` to ``P_i + R n_i``
        (n: outward side normals), then a straight side to the next corner.
        """
        r = self.corner_radius + grow
        p = self.corners
        normals = []
        for i in range(3):
            e = p[(i + 1) % 3] - p[i]
            normals.append(np.array([e[1], -e[0]]) / np.linalg.norm(e))
        pts, bulges = [], []
        for i in range(3):
            n_in, n_out = normals[i - 1], normals[i]
            sweep = math.atan2(n_in[0] * n_out[1] - n_in[1] * n_out[0], n_in @ n_out)
            pts += [p[i] + r * n_in, p[i] + r * n_out]
            bulges += [math.tan(sweep / 4.0), 0.0]
        return np.asarray(pts), np.asarray(bulges)

    @cached_property
    def outline_polygon(self):
        from shapely.geometry import Polygon

        return Polygon(self.corners).buffer(self.corner_radius, quad_segs=QUAD_SEGS)

    def cut_shapes(self) -> list[tuple[str, object]]:
        """Every through cut as a shapely polygon, with its name."""
        from shapely.geometry import Point, Polygon

        out = [(h.name, Point(h.centre).buffer(h.diameter / 2.0, quad_segs=QUAD_SEGS))
               for h in self.holes if not h.engrave]
        out += [(s.name, Polygon(s.corners())) for s in self.slots]
        return out

    @cached_property
    def polygon(self):
        """The cut plate: outline minus every through cut."""
        from shapely.ops import unary_union

        return self.outline_polygon.difference(unary_union([g for _, g in self.cut_shapes()]))

    @property
    def area(self) -> float:
        return float(self.polygon.area)

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        r = self.corner_radius
        lo, hi = self.corners.min(axis=0) - r, self.corners.max(axis=0) + r
        return float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])

    def holes_named(self, prefix: str) -> list[Hole]:
        return [h for h in self.holes if h.name.startswith(prefix)]


def tabbed_patterns(robot: RobotSpec) -> dict[str, CreasePattern]:
    """The outer and inner crease patterns with their mounting tabs."""
    tabs = robot.layer_tabs()
    return {layer: add_mount_tabs(build_pattern(spec), tabs=tabs[layer])
            for layer, spec in robot.spring.parts().items()}


def corner_radius(robot: RobotSpec) -> float:
    """Outline corner radius: clear the spring footprint and the motor bracket holes."""
    m = robot.motor
    reach = float(np.linalg.norm(m.local_holes(), axis=1).max()) + m.hole_diameter / 2.0
    return max(robot.spring_outer_radius, reach) + robot.plate.edge_margin


def slots_for(robot: RobotSpec, end: str, patterns: dict[str, CreasePattern] | None = None) -> list[Slot]:
    patterns = patterns or tabbed_patterns(robot)
    clearance = robot.plate.slot_clearance
    out = []
    for leg, (angle, pos) in enumerate(zip(robot.leg_angles(), robot.leg_positions()), 1):
        rot = rotation(angle)
        for layer, pat in patterns.items():
            t = pat.spec.thickness
            for h in tab_hinges(pat):
                if h.end != end:
                    continue
                centre = pos + rot @ h.centre[:2]
                direction = rot @ h.direction[:2]
                out.append(Slot(f"slot-{leg}-{layer}-{h.panel}", _pt(centre), _pt(direction),
                                h.width + clearance, 2.0 * t + clearance, leg, layer, h.panel, h.width, t))
    return out


def _title(robot: RobotSpec, name: str, corners: np.ndarray, r: float) -> list[Label]:
    """Two engraved lines in the free band beside the side between legs 2 and 3."""
    side_x = float(corners[1:, 0].mean()) - r      # the plate's left edge (legs 2 and 3 share it)
    h = 2.5
    x = side_x + robot.plate.edge_margin + 1.0
    lines = [f"REBO juggler {name.upper()}", f"d={robot.d:g} mm, {robot.plate.thickness:g} mm acrylic"]
    return [Label(lines[0], x, 1.0, h), Label(lines[1], x, -1.0 - h, h)]


def plate_layout(robot: RobotSpec, name: str, patterns: dict[str, CreasePattern] | None = None) -> PlateLayout:
    """The bottom or top plate of ``robot``."""
    if name not in PLATES:
        raise ValueError(f"plate {name!r}: one of {PLATES}")
    corners = robot.leg_positions()
    r = corner_radius(robot)
    plate = robot.plate
    holes = [Hole(f"tendon-{i}", _pt(p), plate.tendon_hole, leg=i) for i, p in enumerate(corners, 1)]
    labels = _title(robot, name, corners, r)
    for i, (angle, p) in enumerate(zip(robot.leg_angles(), corners), 1):
        q = p + rotation(angle) @ np.array([plate.tendon_hole + 2.0, -1.0])
        labels.append(Label(str(i), float(q[0]), float(q[1]), 2.0))
    if name == "top":
        s = robot.sensor
        holes.append(Hole("sensor-outline", (0.0, 0.0), s.diameter, engrave=True))
        reach = s.diameter / 2.0 + plate.min_web + s.wire_hole / 2.0 + 0.5
        a = math.radians(60.0)                      # between legs 1 and 2, clear of both springs
        holes.append(Hole("sensor-wire", (reach * math.cos(a), reach * math.sin(a)), s.wire_hole))
    else:
        for i, (angle, p) in enumerate(zip(robot.leg_angles(), corners), 1):
            for j, local in enumerate(robot.motor.local_holes(), 1):
                centre = p + rotation(angle) @ local
                holes.append(Hole(f"motor-{i}-{j}", _pt(centre), robot.motor.hole_diameter, leg=i))
    return PlateLayout(name=name, corners=corners, corner_radius=r, thickness=plate.thickness, holes=holes,
                       slots=slots_for(robot, name, patterns), labels=labels)
