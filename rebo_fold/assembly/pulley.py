"""The tendon spool: a watertight printable solid built with manifold3d (mm).

Frame: the shaft axis is +z.  From z = 0 up: front flange, winding core of
radius ``r_p`` (the pulley radius of the kinematics: tendon travel =
``r_p * motor angle``), rear flange, then the hub that carries a radial
set-screw hole onto the shaft.  The tendon anchors through a chordal hole
across the core (parallel to x, midway between the bore and the winding
surface), so it enters on one side, is knotted on the other and winds
from there.  The files (STL, 3MF) are written by ``formats.mesh3d``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .robot import PulleySpec

if TYPE_CHECKING:  # pragma: no cover
    import manifold3d
    import trimesh


@dataclass(frozen=True)
class PulleyGeometry:
    """The spool's dimensions along its axis (mm)."""

    radius: float
    spec: PulleySpec

    @property
    def flange_radius(self) -> float:
        return self.radius + self.spec.flange_height

    @property
    def core_start(self) -> float:
        return self.spec.flange_thickness

    @property
    def core_end(self) -> float:
        return self.spec.flange_thickness + self.spec.width

    @property
    def length(self) -> float:
        return 2.0 * self.spec.flange_thickness + self.spec.width + self.spec.hub_length

    @property
    def winding_centre(self) -> float:
        """Axial position of the middle of the winding (where the tendon leaves)."""
        return 0.5 * (self.core_start + self.core_end)


def pulley_solid(radius: float, spec: PulleySpec = PulleySpec()) -> manifold3d.Manifold:
    """The spool as one manifold solid."""
    from manifold3d import Manifold

    spec.check_radius(radius)
    g = PulleyGeometry(radius, spec)
    n, f, w = spec.segments, spec.flange_thickness, spec.width

    def disc(r: float, z0: float, h: float) -> Manifold:
        return Manifold.cylinder(h, r, r, n).translate((0.0, 0.0, z0))

    body = Manifold.batch_boolean(
        [disc(g.flange_radius, 0.0, f), disc(radius, f - 0.01, w + 0.02),
         disc(g.flange_radius, f + w, f), disc(spec.hub_diameter / 2.0, 2 * f + w - 0.01, spec.hub_length + 0.01)],
        _op("Add"))
    bore = disc(spec.bore / 2.0, -1.0, g.length + 2.0)
    # set screw: radial along +y through the hub wall, centred in the hub
    z_screw = 2 * f + w + spec.hub_length / 2.0
    screw = Manifold.cylinder(spec.hub_diameter, spec.set_screw_hole / 2.0, spec.set_screw_hole / 2.0, 32) \
        .rotate((-90.0, 0.0, 0.0)).translate((0.0, 0.0, z_screw))
    # tendon anchor: a chord across the core parallel to x, at y = anchor offset
    h = spec.anchor_offset(radius)
    anchor = Manifold.cylinder(4.0 * radius, spec.anchor_hole / 2.0, spec.anchor_hole / 2.0, 24, center=True) \
        .rotate((0.0, 90.0, 0.0)).translate((0.0, h, g.winding_centre))
    solid = body - Manifold.batch_boolean([bore, screw, anchor], _op("Add"))
    if solid.status().name != "NoError":
        raise RuntimeError(f"manifold3d could not build the pulley: {solid.status()}")
    return solid


def _op(name: str):
    import manifold3d

    return getattr(manifold3d.OpType, name)


def pulley_mesh(radius: float, spec: PulleySpec = PulleySpec()) -> trimesh.Trimesh:
    import trimesh

    m = pulley_solid(radius, spec).to_mesh64()
    return trimesh.Trimesh(np.asarray(m.vert_properties)[:, :3], np.asarray(m.tri_verts), process=False,
                           metadata={"units": "mm", "part": "pulley"})


def pulley_mass(radius: float, spec: PulleySpec = PulleySpec()) -> float:
    """Grams, solid print at ``spec.density`` (g/cm^3)."""
    return float(pulley_solid(radius, spec).volume()) * 1e-3 * spec.density


def winding_turns(radius: float, stroke: float) -> float:
    """Turns of tendon on the spool at full stroke (mm, mm)."""
    return stroke / (2.0 * math.pi * radius)
