"""The assembled juggler at its rest state: a 3D scene (GLB) and a picture (PNG).

Robot frame in mm, z up, the bottom plate's top face at z = 0 (see
``robot``): plates are their cut polygons extruded by their thickness;
springs are the tabbed crease patterns at their rest state, fan-triangulated
(``fold3d.mesh.triangulate``), rotated and placed on their legs; pulleys are
the printable solid, axis radial, with their top tangent on the spring's
axis; tendons are thin rods down each axis.  The GLB is in metres with +Y up
(glTF), one named node per part.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from .bom import pulley_drop
from .plates import PlateLayout
from .pulley import PulleyGeometry, pulley_mesh
from .robot import RobotSpec

if TYPE_CHECKING:  # pragma: no cover
    import trimesh

COLOURS = {"plate": (170, 210, 235, 200), "spring-outer": (245, 245, 240, 255), "spring-inner": (240, 190, 90, 255),
           "pulley": (70, 70, 80, 255), "tendon": (200, 30, 30, 255), "sensor": (40, 40, 40, 255)}
TENDON_RADIUS = 0.5      # drawn thicker than the real line so it shows


@dataclass
class Part:
    name: str
    kind: str                 # plate, spring-outer, spring-inner, pulley, tendon, sensor
    mesh: trimesh.Trimesh   # mm, robot frame


def _z_rotation(deg: float) -> np.ndarray:
    a = math.radians(deg)
    return np.array([[math.cos(a), -math.sin(a), 0.0], [math.sin(a), math.cos(a), 0.0], [0.0, 0.0, 1.0]])


def _trimesh(vertices, faces, kind: str) -> trimesh.Trimesh:
    import trimesh

    m = trimesh.Trimesh(np.asarray(vertices, dtype=float), np.asarray(faces), process=False)
    m.visual = trimesh.visual.ColorVisuals(m, face_colors=COLOURS[kind])
    return m


def _manifold_mesh(solid, kind: str) -> trimesh.Trimesh:
    m = solid.to_mesh64()
    return _trimesh(np.asarray(m.vert_properties)[:, :3], np.asarray(m.tri_verts), kind)


def plate_solid(plate: PlateLayout, z0: float):
    """The cut plate extruded from z0 by its thickness (manifold3d)."""
    from manifold3d import CrossSection, Manifold
    from shapely.geometry.polygon import orient

    poly = orient(plate.polygon, 1.0)
    rings = [np.asarray(poly.exterior.coords)[:-1]] + [np.asarray(r.coords)[:-1] for r in poly.interiors]
    section = CrossSection(rings)      # oriented rings: the positive fill rule (manifold3d 3 and 4) holes the holes
    return Manifold.extrude(section, plate.thickness).translate((0.0, 0.0, z0))


def spring_parts(robot: RobotSpec, patterns: dict[str, Any]) -> list[Part]:
    from ..fold3d.mesh import triangulate

    out = []
    for leg, (angle, pos) in enumerate(zip(robot.leg_angles(), robot.leg_positions()), 1):
        rot = _z_rotation(angle)
        for layer, pat in patterns.items():
            tris, _ = triangulate(pat.faces_vertices)
            verts = pat.rest_coords() @ rot.T + [pos[0], pos[1], 0.0]
            out.append(Part(f"spring-{leg}-{layer}", f"spring-{layer}", _trimesh(verts, tris, f"spring-{layer}")))
    return out


def pulley_frames(robot: RobotSpec) -> list[np.ndarray]:
    """4x4 placement of each pulley: local +z (shaft, toward the hub) radially outward,
    the winding's mid-plane through the spring axis, its +e_t side tangent to the tendon."""
    g = PulleyGeometry(robot.params.pulley_radius, robot.pulley)
    frames = []
    for angle, pos in zip(robot.leg_angles(), robot.leg_positions()):
        a = math.radians(angle)
        e_r = np.array([math.cos(a), math.sin(a), 0.0])
        e_t = np.array([-math.sin(a), math.cos(a), 0.0])
        e_z = np.array([0.0, 0.0, 1.0])
        centre = np.array([pos[0], pos[1], -pulley_drop(robot)]) - robot.params.pulley_radius * e_t
        m = np.eye(4)
        m[:3, :3] = np.column_stack([e_t, e_z, e_r])
        m[:3, 3] = centre - m[:3, :3] @ np.array([0.0, 0.0, g.winding_centre])
        frames.append(m)
    return frames


def _rod(p: np.ndarray, q: np.ndarray, radius: float, kind: str) -> trimesh.Trimesh:
    import trimesh

    m = trimesh.creation.cylinder(radius=radius, segment=np.stack([p, q]), sections=12)
    m.visual.face_colors = COLOURS[kind]
    return m


def assembly_parts(robot: RobotSpec, patterns: dict[str, Any], plates: dict[str, PlateLayout],
                   pulley=None) -> list[Part]:
    """Every part of the robot at its rest state (mm, z up)."""
    import trimesh

    length = robot.spring_length
    t = robot.plate.thickness
    parts = [Part("bottom-plate", "plate", _manifold_mesh(plate_solid(plates["bottom"], -t), "plate")),
             Part("top-plate", "plate", _manifold_mesh(plate_solid(plates["top"], length), "plate"))]
    parts += spring_parts(robot, patterns)
    base = pulley if pulley is not None else pulley_mesh(robot.params.pulley_radius, robot.pulley)
    for leg, frame in enumerate(pulley_frames(robot), 1):
        m = base.copy()
        m.apply_transform(frame)
        m.visual = trimesh.visual.ColorVisuals(m, face_colors=COLOURS["pulley"])
        parts.append(Part(f"pulley-{leg}", "pulley", m))
    for leg, pos in enumerate(robot.leg_positions(), 1):
        top = np.array([pos[0], pos[1], length + t + 1.0])
        bottom = np.array([pos[0], pos[1], -pulley_drop(robot)])
        parts.append(Part(f"tendon-{leg}", "tendon", _rod(bottom, top, TENDON_RADIUS, "tendon")))
    s = robot.sensor
    disc = trimesh.creation.cylinder(radius=s.diameter / 2.0, height=s.thickness, sections=48)
    disc.apply_translation((0.0, 0.0, length + t + s.thickness / 2.0))
    disc.visual.face_colors = COLOURS["sensor"]
    parts.append(Part("force-sensor", "sensor", disc))
    return parts
