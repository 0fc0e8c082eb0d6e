"""Refine the folded rest state into a conforming shell mesh with creases.

Every pattern face (panel, fin ply, glue tab) of ``fold3d`` becomes a structured
grid of flat triangles: ``level`` element rows per half-layer slant edge of a
45-degree layer (proportionally more on the longer slant edges of flatter
layers, so a level is one element size, h = l1 / rows) and, per slot column,
as many columns as keep the elements about square.  Panel 0 is
split along the glue tab's free edge so that the tab's grid coincides node for
node with the part of panel 0 it is glued under; the tab's elements then share
panel 0's nodes (the seam: two plies moving together).

Each face owns its nodes.  Where two faces meet along a crease of the pattern
(never by mere proximity: the fin plies and the tab lie on other plies), the
nodes are paired, each pair carrying its share of the crease length, the
crease direction and the rest fold angle; ``crease`` turns a pair into a
zero-length line spring.  The pattern's M/V creases, fin folds and tab creases
are all creases; the glue seam is the only place where two plies share nodes.

Triangles of a tuck-0 fin (a face with a collapsed edge) that degenerate are
dropped after merging the collapsed nodes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ....errors import SpecError
from ....fold3d.mesh import FoldedRebo, fold_layer
from ....pattern.layout import CLASSES
from ....pattern.rest_state import rest_state
from ....pattern.spec import ReboSpec

MIN_LEVEL, MAX_LEVEL = 1, 40
KINDS = ("panel", "fin", "tab")


@dataclass(frozen=True, eq=False)
class ShellMesh:
    """Nodes, triangles and crease pairs of one folded layer (mm)."""

    spec: ReboSpec
    level: int
    row_height: float            # element size along the slant edge (mm): the h of the convergence study
    xyz: np.ndarray              # (N, 3) node positions at rest
    tri: np.ndarray              # (T, 3) node ids, counter-clockwise seen from the printed side
    tri_face: np.ndarray         # (T,) pattern face of each triangle
    tri_kind: np.ndarray         # (T,) index into KINDS
    pair_a: np.ndarray           # (P,) crease pairs: node on one side ...
    pair_b: np.ndarray           # ... and on the other
    pair_axis: np.ndarray        # (P, 3) unit crease direction
    pair_length: np.ndarray      # (P,) tributary crease length (mm)
    pair_rho: np.ndarray         # (P,) rest fold angle, deviation from flat (rad)
    pair_class: np.ndarray       # (P,) index into pattern CLASSES
    node_face: np.ndarray        # (N,) owning pattern face
    node_row: np.ndarray         # (N,) float row coordinate (0 .. 2 n_layers): rings are integers
    vertex_node: np.ndarray      # (V,) a mesh node at every crease-pattern vertex
    folded: FoldedRebo = field(repr=False)
    seam: bool = True

    @property
    def n_nodes(self) -> int:
        return len(self.xyz)

    @property
    def n_elements(self) -> int:
        return len(self.tri)

    @cached_property
    def element_size(self) -> float:
        e = self.xyz[self.tri]
        lengths = np.linalg.norm(e - np.roll(e, 1, axis=1), axis=2)
        return float(lengths.max(axis=1).mean())

    def ring(self, row: int) -> np.ndarray:
        """Nodes on layer-boundary or waist row ``row`` (0 = bottom)."""
        return np.flatnonzero(np.abs(self.node_row - row) < 1e-9)

    def describe(self) -> dict:
        return {"level": self.level, "element_size_mm": round(self.row_height, 4), "elements": self.n_elements,
                "nodes": self.n_nodes, "crease_pairs": len(self.pair_a),
                "mean_element_size_mm": round(self.element_size, 4), "seam": self.seam}


def _label_vertex(folded: FoldedRebo) -> dict[tuple[int, int], int]:
    pat = folded.pattern
    table = {(int(r), int(s)): i for i, (r, s) in enumerate(zip(pat.vertices_rows, pat.vertices_slots)) if r >= 0}
    n = folded.spec.n_sides
    # tuck 0: a boundary Y slot is the X slot to its right (see pattern.layout)
    for r in range(0, 2 * folded.spec.n_layers + 1, 2):
        for s in range(1, 2 * n + 1, 2):
            table.setdefault((r, s), table.get((r, s + 1), -1))
    return table


def check_level(level: object) -> int:
    if isinstance(level, bool) or not isinstance(level, (int, np.integer)) or not MIN_LEVEL <= level <= MAX_LEVEL:
        raise SpecError("level", f"= {level!r} must be a whole number in [{MIN_LEVEL}, {MAX_LEVEL}]", "level = 6")
    return int(level)


def grid_layout(spec: ReboSpec, level: int, seam: bool):
    """Label positions P (rows, slots, 3), element rows per slant edge, element size h and the column
    breakpoints of every slot column (fractions along its bottom and top edges) -- the grid's shape."""
    n, nl = spec.n_sides, spec.n_layers
    n_rows = 2 * nl + 1
    geo = spec.geometry
    # 3D position of every (row, slot) label, merged slots included
    rows_g, slots_g = np.meshgrid(np.arange(n_rows), np.arange(2 * n + 2), indexing="ij")
    P = rest_state(spec, rows_g.ravel(), slots_g.ravel()).reshape(n_rows, 2 * n + 2, 3)

    # rows per slant edge: `level` for a 45-degree layer, proportionally more for flatter (longer) ones,
    # so that one level means about one element size whatever the cone angle
    rows = max(level, math.ceil(level * geo.l1 / (spec.layer_height / math.sqrt(2.0)) - 1e-9))
    h = geo.l1 / rows
    n_cols = 2 * n + 1 if seam else 2 * n
    # column breakpoints (fractions along the bottom and top edges) per slot column
    fractions: list[tuple[np.ndarray, np.ndarray]] = []
    tab_cols = 0
    for s in range(n_cols):
        w0 = np.linalg.norm(P[0, s + 1] - P[0, s])
        w1 = np.linalg.norm(P[1, s + 1] - P[1, s])
        if s == 0 and seam:
            g = spec.glue_tab
            p1 = max(1, math.ceil(g / h - 1e-9))
            p2 = max(1, math.ceil((max(w0, w1) - g) / h - 1e-9))
            f0 = np.concatenate([np.linspace(0, g / w0, p1 + 1), np.linspace(g / w0, 1, p2 + 1)[1:]])
            f1 = np.concatenate([np.linspace(0, g / w1, p1 + 1), np.linspace(g / w1, 1, p2 + 1)[1:]])
            fractions.append((f0, f1))
            tab_cols = p1
        elif s == 2 * n:
            f = np.linspace(0, 1, tab_cols + 1)
            fractions.append((f, f))
        else:
            p = max(1, math.ceil(max(w0, w1) / h - 1e-9))
            f = np.linspace(0, 1, p + 1)
            fractions.append((f, f))
    return P, rows, h, fractions, tab_cols


def estimate_nodes(spec: ReboSpec, level: int, *, seam: bool = True) -> int:
    """Mesh nodes of one layer at ``level`` without building it (an upper bound: collapsed tuck-0 rows
    are counted unmerged); what the work bounds count."""
    _, rows, _, fractions, _ = grid_layout(spec, check_level(level), seam)
    own = [len(f0) for s, (f0, _) in enumerate(fractions) if not (seam and s == 2 * spec.n_sides)]
    return 2 * spec.n_layers * (rows + 1) * sum(own)


def build_mesh(spec: ReboSpec, level: int = 6, *, seam: bool = True) -> ShellMesh:
    """The shell mesh of one layer; ``seam=False`` joins the last fin straight to panel 0
    (no glue tab), which keeps the exact n-fold symmetry of the spec."""
    level = check_level(level)
    folded = fold_layer(spec)
    n, nl = spec.n_sides, spec.n_layers
    P, rows, h, fractions, tab_cols = grid_layout(spec, level, seam)
    n_cols = 2 * n + 1 if seam else 2 * n

    kind_of = {}
    for s in range(n_cols):
        kind_of[s] = 2 if s == 2 * n else (0 if s % 2 == 0 else 1)

    xyz_parts, row_parts, face_parts, tris, tri_face, tri_kind = [], [], [], [], [], []
    grids: dict[tuple[int, int], np.ndarray] = {}      # (band, slot) -> (q+1, p+1) node ids
    count = 0
    per_band = 2 * n + 1
    t = np.linspace(0.0, 1.0, rows + 1)
    for b in range(2 * nl):
        for s in range(n_cols):
            f0, f1 = fractions[s]
            s_right = s + 1 if not (not seam and s == 2 * n - 1) else 2 * n   # no seam: last fin ends on X_n
            bottom = P[b, s] + f0[:, None] * (P[b, s_right] - P[b, s])
            top = P[b + 1, s] + f1[:, None] * (P[b + 1, s_right] - P[b + 1, s])
            if b % 2 == 1:                  # odd bands run waist -> boundary; fractions belong to the rows
                bottom = P[b, s] + (f1 if b % 2 else f0)[:, None] * (P[b, s_right] - P[b, s])
                top = P[b + 1, s] + (f0 if b % 2 else f1)[:, None] * (P[b + 1, s_right] - P[b + 1, s])
            face = b * per_band + s
            if s == 2 * n and seam:
                # the tab's nodes are the nodes of panel 0's first sub-column, same band
                grids[(b, s)] = grids[(b, 0)][:, : tab_cols + 1]
                ids = grids[(b, s)]
            else:
                pts = (1 - t)[:, None, None] * bottom[None] + t[:, None, None] * top[None]   # (q+1, p+1, 3)
                ids = count + np.arange(pts.shape[0] * pts.shape[1]).reshape(pts.shape[:2])
                # collapsed edges (tuck-0 fins): merge nodes that coincide with their left neighbour
                flat = pts.reshape(-1, 3)
                for j in (0, rows):
                    row = pts[j]
                    if np.linalg.norm(row[-1] - row[0]) < 1e-9:
                        ids[j, 1:] = ids[j, 0]
                keep = np.unique(ids)
                remap = {int(old): count + k for k, old in enumerate(keep)}
                ids = np.vectorize(remap.get)(ids)
                xyz_parts.append(flat[keep - count])
                row_parts.append((b + t[:, None] * np.ones(pts.shape[1])[None]).ravel()[keep - count])
                face_parts.append(np.full(len(keep), face))
                count += len(keep)
                grids[(b, s)] = ids
            # triangles, alternating diagonals
            q, p = ids.shape[0] - 1, ids.shape[1] - 1
            jj, ii = np.meshgrid(np.arange(q), np.arange(p), indexing="ij")
            a, bb = ids[jj, ii], ids[jj, ii + 1]
            c, d = ids[jj + 1, ii + 1], ids[jj + 1, ii]
            flip = ((ii + jj) % 2 == 1)
            t1 = np.where(flip[..., None], np.stack([a, bb, d], -1), np.stack([a, bb, c], -1))
            t2 = np.where(flip[..., None], np.stack([bb, c, d], -1), np.stack([a, c, d], -1))
            both = np.concatenate([t1.reshape(-1, 3), t2.reshape(-1, 3)])
            good = (both[:, 0] != both[:, 1]) & (both[:, 1] != both[:, 2]) & (both[:, 0] != both[:, 2])
            both = both[good]
            tris.append(both)
            tri_face.append(np.full(len(both), face))
            tri_kind.append(np.full(len(both), kind_of[s]))
    xyz = np.concatenate(xyz_parts)
    node_row = np.concatenate(row_parts)
    node_face = np.concatenate(face_parts)
    tri = np.concatenate(tris)
    # orient every triangle so its normal points to the printed side (outside), as the pattern faces do
    tri = _orient(tri, xyz, folded)

    pairs = _crease_pairs(spec, grids, xyz, n_cols, seam)
    pat = folded.pattern
    rho_by_class = np.zeros(len(CLASSES))
    np.maximum.at(rho_by_class, pat.edges_class, np.radians(np.abs(pat.edges_foldAngle)))
    rho_by_class[CLASSES.index("fin_fold")] = math.pi          # also the seamless model's last fin
    pairs["pair_rho"] = rho_by_class[pairs["pair_class"]]
    vertex_node = _vertex_nodes(folded, grids, xyz)
    return ShellMesh(spec=spec, level=level, row_height=h, xyz=xyz, tri=tri, tri_face=np.concatenate(tri_face),
                     tri_kind=np.concatenate(tri_kind), node_face=node_face, node_row=node_row,
                     vertex_node=vertex_node, folded=folded, seam=seam, **pairs)


def _orient(tri: np.ndarray, xyz: np.ndarray, folded: FoldedRebo) -> np.ndarray:
    p = xyz[tri]
    normal = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    centre = p.mean(axis=1)
    outward = centre.copy()
    outward[:, 2] = 0.0
    # all plies are planes whose outward side faces away from the axis (fins lie in their face's plane)
    flip = np.einsum("ij,ij->i", normal, outward) < 0
    tri = tri.copy()
    tri[flip] = tri[flip][:, [0, 2, 1]]
    return tri


def _segment_pairs(side_a: np.ndarray, side_b: np.ndarray, xyz: np.ndarray, cls: int, out: dict) -> None:
    """Pair the nodes of two coincident sides (same order), with tributary lengths."""
    pa, pb = np.asarray(side_a), np.asarray(side_b)
    if len(pa) != len(pb):
        raise RuntimeError("crease sides do not conform")
    pts = xyz[pa]
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    if seg.sum() < 1e-12:
        return
    trib = np.zeros(len(pa))
    trib[:-1] += seg / 2
    trib[1:] += seg / 2
    axis = (pts[-1] - pts[0]) / np.linalg.norm(pts[-1] - pts[0])
    keep = trib > 1e-12          # collapsed (tuck-0) end nodes carry no crease length
    out["a"].append(pa[keep])
    out["b"].append(pb[keep])
    out["axis"].append(np.repeat(axis[None], keep.sum(), axis=0))
    out["length"].append(trib[keep])
    out["cls"].append(np.full(keep.sum(), cls))


def _crease_pairs(spec: ReboSpec, grids, xyz, n_cols: int, seam: bool) -> dict:
    n, nl = spec.n_sides, spec.n_layers
    c = CLASSES.index
    out: dict[str, list[np.ndarray]] = {k: [] for k in ("a", "b", "axis", "length", "cls")}
    for b in range(2 * nl):
        for s in range(1, n_cols):            # slot line s between columns s-1 and s
            cls = c("diagonal") if s % 2 == 1 else (c("tab_hinge") if s == 2 * n else c("fin_fold"))
            _segment_pairs(grids[(b, s - 1)][:, -1], grids[(b, s)][:, 0], xyz, cls, out)
        if not seam:                          # the last fin folds straight onto panel 0
            _segment_pairs(grids[(b, n_cols - 1)][:, -1], grids[(b, 0)][:, 0], xyz, c("fin_fold"), out)
        else:                                 # the tab hinge: last fin ply to the tab (= panel 0's edge)
            pass
    for b in range(2 * nl - 1):               # row b+1 between bands b and b+1
        boundary = (b + 1) % 2 == 0
        for s in range(n_cols):
            if s == 2 * n:
                cls = c("tab_layer") if boundary else c("tab_waist")
            elif s % 2 == 0:
                cls = c("layer") if boundary else c("waist_long")
            else:
                cls = c("layer_fin") if boundary else c("waist_short")
            _segment_pairs(grids[(b, s)][-1], grids[(b + 1, s)][0], xyz, cls, out)
    a = np.concatenate(out["a"])
    bnode = np.concatenate(out["b"])
    return {"pair_a": a, "pair_b": bnode, "pair_axis": np.concatenate(out["axis"]),
            "pair_length": np.concatenate(out["length"]),
            "pair_class": np.concatenate(out["cls"])}


def _vertex_nodes(folded: FoldedRebo, grids, xyz: np.ndarray) -> np.ndarray:
    """A node at each crease-pattern vertex (the corner of a face grid at its (row, slot))."""
    table = _label_vertex(folded)
    out = np.full(len(folded.pattern.vertices_coords), -1)
    for (b, s), ids in grids.items():
        s_right = s + 1
        for (r, sl), node in (((b, s), ids[0, 0]), ((b, s_right), ids[0, -1]),
                              ((b + 1, s), ids[-1, 0]), ((b + 1, s_right), ids[-1, -1])):
            v = table.get((r, sl), -1)
            if v >= 0 and out[v] < 0:
                out[v] = node
    missing = np.flatnonzero(out < 0)
    if len(missing):
        # without the tab its vertices have no face of their own: they lie on panel 0, take the nearest node
        from scipy.spatial import cKDTree

        out[missing] = cKDTree(xyz).query(folded.coords3d[missing])[1]
    return out
