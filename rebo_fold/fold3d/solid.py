"""Printable solids: the folded sheet thickened into watertight manifolds.

``thicken`` turns every face into a slab (mitred at folds, stacked where plies
coincide); here manifold3d unions the slabs into one solid per layer, checks
that it stays one body and survives float32 export, and adds optional end
caps: a plate at each end (a disc around the fins with a hole for the
tendon) so that a printed spring can be loaded on a bench.  The volume is
``area * t`` to within a few tenths of a percent wherever the fins' creep
(see ``thicken``) is not capped; see docs/fold3d.md.
"""

from __future__ import annotations

import io
import weakref
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from .mesh import FoldedRebo
from .thicken import face_prisms, ply_levels, sheet_pieces

if TYPE_CHECKING:  # pragma: no cover
    import manifold3d
    import trimesh


@dataclass(frozen=True)
class CapOptions:
    """End plates for bench tests (mm)."""

    thickness: float = 2.0
    margin: float = 2.0          # beyond the outermost fin tip
    hole_diameter: float = 3.0   # tendon hole; 0 for a closed plate
    segments: int = 96


def _manifold(verts: np.ndarray, tris: np.ndarray) -> manifold3d.Manifold:
    import manifold3d

    return manifold3d.Manifold(manifold3d.Mesh64(np.ascontiguousarray(verts, dtype=np.float64),
                                                 np.ascontiguousarray(tris, dtype=np.uint64)))


def union(parts: list[manifold3d.Manifold]) -> manifold3d.Manifold:
    import manifold3d

    return manifold3d.Manifold.batch_boolean(parts, manifold3d.OpType.Add)


def _from_pieces(pieces: list[tuple[np.ndarray, np.ndarray]]) -> manifold3d.Manifold:
    """One manifold from disjoint closed meshes (vertices, triangles), side by side in one mesh."""
    offsets = np.cumsum([0] + [len(v) for v, _ in pieces[:-1]])
    tris = np.concatenate([np.asarray(f, dtype=np.uint64) + np.uint64(off) for (_, f), off in zip(pieces, offsets)])
    return _manifold(np.concatenate([v for v, _ in pieces]), tris)


def compose(parts: list[manifold3d.Manifold]) -> manifold3d.Manifold:
    """Disjoint solids as one manifold, without a boolean (manifold3d 3's ``Manifold.compose``,
    which 4 dropped; this works on both)."""
    if len(parts) == 1:
        return parts[0]
    meshes = [p.to_mesh64() for p in parts]
    return _from_pieces([(np.asarray(m.vert_properties)[:, :3], np.asarray(m.tri_verts)) for m in meshes])


def _fails() -> tuple[type[BaseException], ...]:
    """What manifold3d raises for a mesh it cannot take (4 raises; 3 returns an error status)."""
    import manifold3d

    error = getattr(manifold3d, "ManifoldError", None)
    return (error,) if isinstance(error, type) else ()


def _colour_classes(prisms: list[tuple[np.ndarray, np.ndarray]]) -> list[list[int]]:
    """Split prisms into classes whose members are far apart (greedy colouring of the
    bounding-sphere overlap graph): a class can be composed without any boolean."""
    from scipy.spatial import cKDTree

    centres = np.asarray([v.mean(axis=0) for v, _ in prisms])
    radii = np.asarray([np.linalg.norm(v - c, axis=1).max() for (v, _), c in zip(prisms, centres)])
    pairs = cKDTree(centres).query_pairs(2 * radii.max(), output_type="ndarray")
    near = np.linalg.norm(centres[pairs[:, 0]] - centres[pairs[:, 1]], axis=1) <= radii[pairs].sum(axis=1)
    neighbours: list[list[int]] = [[] for _ in prisms]
    for i, j in pairs[near].tolist():
        neighbours[i].append(j)
        neighbours[j].append(i)
    colour = np.full(len(prisms), -1)
    for i in range(len(prisms)):
        used = {colour[j] for j in neighbours[i]}
        c = 0
        while c in used:
            c += 1
        colour[i] = c
    return [np.flatnonzero(colour == c).tolist() for c in range(colour.max() + 1)]


_SHEETS: weakref.WeakKeyDictionary[FoldedRebo, manifold3d.Manifold] = weakref.WeakKeyDictionary()


def _float32_safe(solid: manifold3d.Manifold) -> bool:
    """Does the solid survive a float32 STL round trip as a closed, consistently wound volume?"""
    import trimesh
    from scipy.spatial import cKDTree
    from trimesh.exchange.stl import export_stl, load_stl

    from .cleanup import export_spacing

    v = np.asarray(solid.to_mesh64().vert_properties)[:, :3]
    if not len(cKDTree(v).query_pairs(export_spacing(v))):
        return True                 # a valid manifold with no near-coincident vertices
    back = trimesh.Trimesh(**load_stl(io.BytesIO(export_stl(to_trimesh(solid)))))
    return bool(back.is_watertight and back.is_volume)


SLIVER_VOLUME = 1e-9      # bodies smaller than this share of the solid are rounding debris


def _drop_slivers(solid: manifold3d.Manifold) -> manifold3d.Manifold:
    """Remove zero-volume shells that a union can leave where strip tips nearly meet."""

    bodies = solid.decompose()
    if len(bodies) < 2:
        return solid
    total = solid.volume()
    kept = [b for b in bodies if b.volume() > SLIVER_VOLUME * total]
    return compose(kept) if len(kept) != len(bodies) else solid


def sheet_solid(folded: FoldedRebo) -> manifold3d.Manifold:
    """The thickened sheet of one layer as a manifold3d solid (mm), built once per layer.

    The fast route unions one shell per strip of faces (``sheet_pieces``).  Where
    that leaves more than one body or a solid that would not survive float32
    export, the sturdier route unions one prism per face (``face_prisms``).
    """
    if folded in _SHEETS:
        return _SHEETS[folded]
    try:
        solid = _drop_slivers(union([_manifold(v, f) for v, f in sheet_pieces(folded)]))
        fast_ok = solid.status().name == "NoError" and len(solid.decompose()) == 1 and _float32_safe(solid)
    except _fails():
        fast_ok = False
    if not fast_ok:
        prisms = face_prisms(folded)
        solid = union([_from_pieces([prisms[i] for i in members]) for members in _colour_classes(prisms)])
    if solid.status().name != "NoError":
        raise RuntimeError(f"manifold3d could not build the solid: {solid.status()}")
    _SHEETS[folded] = solid
    return solid


def sheet_radius(folded: FoldedRebo) -> float:
    """Largest distance of the thick sheet from the axis (mm): its fin tips, which creep
    out past the rest state's by what the ply joints take (see ``thicken``)."""
    verts = np.asarray(sheet_solid(folded).to_mesh64().vert_properties)[:, :2]
    return float(np.hypot(verts[:, 0], verts[:, 1]).max())


def end_caps(layers: list[FoldedRebo], options: CapOptions = CapOptions()) -> manifold3d.Manifold:
    """A plate at each end of the spring, fused into the sheet ends."""
    import manifold3d

    spec = layers[0].spec
    t = max(f.spec.thickness for f in layers)
    radius = max(sheet_radius(f) for f in layers) + options.margin
    hole = options.hole_diameter / 2.0
    bore = min(f.spec.geometry.waist_apothem for f in layers) - t
    if hole >= bore:
        hole = 0.5 * bore
    length = spec.geometry.rest_length
    plate_h = options.thickness + t                       # sinks t into the sheet's end so they fuse
    plate = manifold3d.Manifold.cylinder(plate_h, radius, radius, options.segments)
    if hole > 0:
        plate = plate - manifold3d.Manifold.cylinder(plate_h * 3, hole, hole, options.segments).translate(
            (0.0, 0.0, -plate_h))
    bottom = plate.translate((0.0, 0.0, -options.thickness))
    top = plate.translate((0.0, 0.0, length - t))
    return union([bottom, top])


def to_trimesh(solid: manifold3d.Manifold) -> trimesh.Trimesh:
    """The solid as a trimesh, cleaned so that float32 files of it stay watertight (see ``cleanup``)."""
    import trimesh

    from .cleanup import export_ready

    m = solid.to_mesh64()
    v, f = export_ready(np.asarray(m.vert_properties)[:, :3], np.asarray(m.tri_verts))
    return trimesh.Trimesh(v, f, process=False, metadata={"units": "mm"})


@dataclass(frozen=True, eq=False)
class Solid:
    """A printable solid (mm): the manifold3d object, its trimesh and its numbers."""

    manifold: manifold3d.Manifold
    sheet_area: float          # mm^2, the flat sheet's area (one side)
    thickness: float           # mm
    caps: bool

    @property
    def volume(self) -> float:
        return float(self.manifold.volume())

    @property
    def expected_volume(self) -> float:
        """Sheet area times thickness: the volume without end caps."""
        return self.sheet_area * self.thickness

    @property
    def bodies(self) -> int:
        return len(self.manifold.decompose())

    @cached_property
    def mesh(self) -> trimesh.Trimesh:
        """Triangle mesh for export (mm), cleaned for float32 formats."""
        return to_trimesh(self.manifold)


def solidify(layers: list[FoldedRebo], caps: bool = False, cap_options: CapOptions = CapOptions()) -> Solid:
    """Thicken one or more concentric layers (each by its own thickness), optionally capped."""
    parts = [sheet_solid(f) for f in layers]
    if caps:
        solid = union(parts + [end_caps(layers, cap_options)])
    else:
        # nested layers are checked apart (fold_pair), so they need no boolean
        solid = compose(parts)
    area = sum(f.sheet_area for f in layers)
    # stacking uses each layer's own thickness; the headline number is area-weighted
    t = sum(f.sheet_area * f.spec.thickness for f in layers) / area
    return Solid(manifold=solid, sheet_area=area, thickness=t, caps=caps)


__all__ = [
    "CapOptions",
    "Solid",
    "end_caps",
    "face_prisms",
    "ply_levels",
    "sheet_pieces",
    "sheet_radius",
    "sheet_solid",
    "solidify",
]
