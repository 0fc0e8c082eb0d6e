"""The folded rest state as a triangle mesh built from the crease pattern itself.

Vertex ``i`` of the mesh is vertex ``i`` of the crease pattern, placed where
``rest_state`` puts it (mm, z = tube axis, printed side outside).  Every
pattern face is split into triangles by a fan from its first vertex, and
``FoldedRebo.triangle_face`` maps each triangle back to its pattern face, so
flat and folded can be compared element by element.  Nothing is merged: the
two pattern vertices that meet at the glue seam stay two mesh vertices.

Under the exact rule the fold is an isometry (edge lengths and planar faces
checked to ``TOL``).  Under the paper rule the flat pattern has no exact 3D
state; we place its vertices on the same exact frustum (the shape the
folded sheet is forced into) and report the edge strain between the flat
and folded lengths instead of hiding it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from ..pattern.layout import CreasePattern, build_pattern
from ..pattern.spec import ReboSpec, ThetaRule
from ..tolerances import TOL

if TYPE_CHECKING:  # pragma: no cover
    import trimesh

# Ply kinds of a pattern face, from its slot pair (see pattern.layout).
PANEL, FIN, TAB = "panel", "fin", "tab"


def triangulate(faces: Sequence[tuple[int, ...]]) -> tuple[np.ndarray, np.ndarray]:
    """Fan-triangulate convex faces: (T, 3) vertex indices and (T,) owning face."""
    tris, owner = [], []
    for fi, loop in enumerate(faces):
        for j in range(1, len(loop) - 1):
            tris.append((loop[0], loop[j], loop[j + 1]))
            owner.append(fi)
    return np.asarray(tris, dtype=np.int64), np.asarray(owner, dtype=np.int64)


def face_cells(spec: ReboSpec, n_faces: int) -> tuple[np.ndarray, np.ndarray]:
    """Half-layer band and slot of every pattern face (faces are laid out band by band)."""
    per_band = 2 * spec.n_sides + 1
    idx = np.arange(n_faces)
    return idx // per_band, idx % per_band


def face_kinds(spec: ReboSpec, n_faces: int) -> tuple[np.ndarray, np.ndarray]:
    """Ply kind (PANEL/FIN/TAB) and corner or face number of every pattern face.

    Slot pair (2k, 2k+1) is panel k, (2k-1, 2k) the inner fin ply of corner k
    (corner n is corner 0), (2n, 2n+1) the glue tab.
    """
    n = spec.n_sides
    _, slot = face_cells(spec, n_faces)
    kind = np.where(slot == 2 * n, TAB, np.where(slot % 2 == 0, PANEL, FIN)).astype("<U5")
    number = np.where(slot % 2 == 0, slot // 2, (slot + 1) // 2) % n
    number[kind == TAB] = 0
    return kind, number


@dataclass(frozen=True, eq=False)
class FoldedRebo:
    """One folded REBO layer at its rest state.

    ``pattern`` and ``coords3d`` ((V, 3), mm) are what the FOLD exporter reads
    to write the folded frame; ``mesh`` is a ``trimesh.Trimesh`` on the same
    vertices (built on first use, never merged or reordered).
    """

    spec: ReboSpec
    pattern: CreasePattern
    coords3d: np.ndarray
    triangles: np.ndarray           # (T, 3) vertex indices
    triangle_face: np.ndarray       # (T,) pattern face of each triangle
    part: str = "single"

    @cached_property
    def mesh(self) -> trimesh.Trimesh:
        import trimesh

        return trimesh.Trimesh(self.coords3d, self.triangles, process=False, validate=False,
                               metadata={"units": "mm", "part": self.part})

    @property
    def layers(self) -> list[FoldedRebo]:
        """The layers of this fold (one), as ``FoldedDouble.layers`` lists two."""
        return [self]

    # -- checks ------------------------------------------------------------
    def edge_strain(self) -> np.ndarray:
        """(folded - flat) / flat length of every crease-pattern edge."""
        flat = self.pattern.edge_lengths()
        return self.pattern.edge_lengths(self.coords3d) / flat - 1.0

    @property
    def max_strain(self) -> float:
        return float(np.abs(self.edge_strain()).max())

    def planarity(self) -> np.ndarray:
        """Largest out-of-plane distance of each face's vertices / face size."""
        out = np.zeros(len(self.pattern.faces_vertices))
        for size in {len(f) for f in self.pattern.faces_vertices}:
            if size == 3:
                continue
            idx = [i for i, f in enumerate(self.pattern.faces_vertices) if len(f) == size]
            p = self.coords3d[np.asarray([self.pattern.faces_vertices[i] for i in idx])]
            centre = p.mean(axis=1, keepdims=True)
            # the plane's normal is the smallest singular direction of the centred points
            _, sv, _ = np.linalg.svd(p - centre)
            size_mm = np.linalg.norm(p - centre, axis=2).max(axis=1)
            out[idx] = sv[:, -1] / size_mm
        return out

    @property
    def max_planarity(self) -> float:
        return float(self.planarity().max())

    @property
    def is_isometric(self) -> bool:
        return self.max_strain <= TOL.isometry and self.max_planarity <= TOL.planarity

    def face_kinds(self) -> tuple[np.ndarray, np.ndarray]:
        return face_kinds(self.spec, len(self.pattern.faces_vertices))

    def face_bands(self) -> np.ndarray:
        return face_cells(self.spec, len(self.pattern.faces_vertices))[0]

    @property
    def sheet_area(self) -> float:
        """Area of one side of the flat sheet (mm^2), overlapping plies counted each."""
        p = self.pattern.vertices_coords[self.triangles]
        d1, d2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
        return float(0.5 * np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]).sum())


def fold_layer(spec: ReboSpec, part: str = "single") -> FoldedRebo:
    """The folded rest state of one REBO layer (see module doc for the paper rule)."""
    pat = build_pattern(spec)
    tris, owner = triangulate(pat.faces_vertices)
    folded = FoldedRebo(spec=spec, pattern=pat, coords3d=pat.rest_coords(), triangles=tris,
                        triangle_face=owner, part=part)
    return folded


def strain_note(folded: FoldedRebo) -> str:
    if folded.spec.theta_rule is ThetaRule.EXACT:
        return f"exact rule: isometric fold (max edge strain {folded.max_strain:.1e})"
    return (f"paper rule: the flat pattern is not developable onto the exact frustum; "
            f"largest edge strain {100 * folded.max_strain:.2f} %")


def intended_ply_pairs(folded: FoldedRebo, ti: np.ndarray, tj: np.ndarray) -> np.ndarray:
    """Per triangle pair: are they plies meant to lie on each other?

    Within one half-layer band, panel k, the inner fin ply of corner k and (for
    k = 0) the glue tab share a plane by design; no other faces may.
    """
    kind, number = folded.face_kinds()
    band = folded.face_bands()
    fi, fj = folded.triangle_face[ti], folded.triangle_face[tj]
    return (band[fi] == band[fj]) & (number[fi] == number[fj]) & (kind[fi] != kind[fj])


def check_self_contacts(folded: FoldedRebo):
    """Crossings and unintended coincident plies of one layer (see ``contact``)."""
    from .contact import self_contacts

    return self_contacts(folded.coords3d[folded.triangles],
                         lambda i, j: intended_ply_pairs(folded, i, j))
