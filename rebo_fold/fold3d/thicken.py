"""The sheet's thickness: per-face slabs, mitred where faces meet, stacked where plies lie on each other.

Every pattern face becomes a slab of the sheet thickness ``t`` across its own
plane.  Where two faces meet on a fold, each slab ends on the plane that
bisects the fold of their (ply-shifted) mid-planes (a mitre), so neighbours
meet instead of overlapping on the inside of the fold and gaping on the
outside.  On the outline and on the 180-degree folds the slab ends square.
(Square ends at the diagonals, between plies of different levels, bulge past
``area * t`` at 3 and 4 sides, where one strip vertex must serve two
differently squared faces.)

The plies that coincide in the zero-thickness rest state are stacked by ply
order instead of merged (merging would lose the fins' second ply, ~15 % of
the sheet): the fin folds 180 degrees as a mountain seen from the printed
side, so the inner fin ply lies one thickness inside its panel (level 1).
At the seam the glue tab lies glued under face 0 (level 1) and the last fin
ply, hinged to the tab by another 180-degree mountain fold, under the tab
(level 2).  Stacked plies overlap by ``PLY_OVERLAP * t`` so that touching
plies fuse into one body whatever the rounding.

The sheet keeps its length.  Where a panel (level 0) folds into a fin ply
(level 1 or 2) at a diagonal, the two ply-shifted mid-planes cross inside
the corner, so both faces' mid-surfaces come out shorter than the sheet
(the panel's by ``t / sin(phi)`` per mm of diagonal and ply step, for a
dihedral ``phi`` between neighbouring faces).  The fin is a free flap, so in a real
thick sheet that length pushes its 180-degree fold outward: here every
face's free edge (its fin fold, the tab hinge, the seam's cut edge) creeps
outward until the face's mid-surface has its rest-state area again, by at
most ``MAX_CREEP * t`` (see docs/fold3d.md for the numbers and for what the
cap leaves out).  ``FacePlanes.taken`` and ``.missing`` record both.

``sheet_pieces`` builds one closed shell per strip of mitred faces (fast);
``face_prisms`` one prism per face (the sturdy fallback).  ``solid`` unions them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..pattern.layout import edge_faces
from ..tolerances import TOL
from .mesh import FIN, TAB, FoldedRebo, face_cells

PLY_OVERLAP = 0.02        # fraction of t by which stacked plies overlap so that they fuse
MITRE_OVERLAP = 0.005     # fraction of t by which mitred neighbours overlap, for the same reason
FLAT_FOLD_DEG = 179.0     # folds sharper than this are stacked plies, not mitres
REGULARISE = 1e-3         # weight pulling an ill-conditioned corner towards the plain offset
TIP_OVERLAP = 0.25        # thicknesses by which tip-to-tip fin triangles overrun each other
MAX_CREEP = 5.0          # thicknesses a free fold may creep (1 mm at 0.2 mm): further, the juggler's inner
                         # seam column (2.1 mm) would reach the outer layer
MAX_MITRE_REACH = 40.0    # a corner mitred further than this many thicknesses is a sliver: keep it plain
                          # (crept tuck-0 fin tips legitimately reach ~15-30 t on flat many-sided cones)


def ply_levels(folded: FoldedRebo) -> np.ndarray:
    """Stacking level of each pattern face: 0 panels, 1 fin plies and tab, 2 the seam's fin ply."""
    kind, number = folded.face_kinds()
    level = np.zeros(len(kind), dtype=int)
    level[(kind == FIN) | (kind == TAB)] = 1
    level[(kind == FIN) & (number == 0)] = 2      # fin ply of corner n, under the tab
    return level


def _oriented_loops(folded: FoldedRebo, loops: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Loops reordered counter-clockwise about their outward normal, and that normal."""
    p = folded.coords3d[loops]
    nrm = np.cross(p, np.roll(p, -1, axis=1)).sum(axis=1)
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    radial = p.mean(axis=1) * np.array([1.0, 1.0, 0.0])
    flip = np.einsum("ij,ij->i", nrm, radial) < 0          # fin plies face inward as drawn
    loops = np.where(flip[:, None], loops[:, ::-1], loops)
    return loops, np.where(flip[:, None], -nrm, nrm)


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _inward(p: np.ndarray, q: np.ndarray, centre: np.ndarray) -> np.ndarray:
    """Unit direction from edge pq towards ``centre``, perpendicular to the edge."""
    e = _unit(q - p)
    w = centre - p
    return _unit(w - np.sum(w * e, axis=-1, keepdims=True) * e)


def _edge_lookup(folded: FoldedRebo, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Index of the pattern edge joining vertices a and b (arrays of equal shape)."""
    pat = folded.pattern
    n_v = len(pat.vertices_coords)
    e = np.sort(pat.edges_vertices, axis=1)
    keys = e[:, 0] * n_v + e[:, 1]
    order = np.argsort(keys)
    want = np.minimum(a, b) * n_v + np.maximum(a, b)
    return order[np.searchsorted(keys[order], want)]


@dataclass(frozen=True)
class FacePlanes:
    """One face of the thick sheet: loop (CCW about ``normal``, outward), the
    offsets of its two surfaces along the normal from ``base`` (its plane), and
    per loop edge j (loop[j] -> loop[j+1]) a side plane ``side_n . x >= side_d``."""

    loop: np.ndarray
    normal: np.ndarray
    hi: float
    lo: float
    base: float
    side_n: np.ndarray
    side_d: np.ndarray
    mitred: np.ndarray          # per loop edge: a mitre with a neighbour of the same ply level
    neighbour: np.ndarray       # per loop edge: the face across it, -1 on the outline
    taken: float = 0.0          # mm^2 of mid-surface the ply-level joints take from the face (before creep)
    missing: float = 0.0        # mm^2 still short after its free fold has crept (creep capped)


def face_planes(folded: FoldedRebo, thickness: float | None = None) -> list[FacePlanes]:
    """Every face's oriented loop, outward normal, ply offsets and one bounding plane per edge.

    A prism's side on a crease is the plane bisecting the two faces' (ply-shifted)
    mid-planes, so neighbours meet on a shared mitre instead of overlapping on the
    inside of the fold and gaping on the outside.  Sides on the outline and on
    flat (180 degree) folds are perpendicular to the face.
    """
    t = folded.spec.thickness if thickness is None else thickness
    pat, x = folded.pattern, folded.coords3d
    faces = pat.faces_vertices
    levels = ply_levels(folded)
    # every face's outward normal and centre, for the neighbour lookups
    normal = np.zeros((len(faces), 3))
    centre = np.zeros((len(faces), 3))
    groups = {}
    for m in sorted({len(f) for f in faces}):
        idx = np.asarray([i for i, f in enumerate(faces) if len(f) == m])
        loops, nrm = _oriented_loops(folded, np.asarray([faces[i] for i in idx]))
        normal[idx], centre[idx] = nrm, x[loops].mean(axis=1)
        groups[m] = (idx, loops)
    ef = edge_faces(pat)
    fold = pat.edges_foldAngle
    planes: list[FacePlanes | None] = [None] * len(faces)
    for idx, loops in groups.values():
        a, b = loops, np.roll(loops, -1, axis=1)                      # (F, m) edge j = a -> b
        edge = _edge_lookup(folded, a, b)
        f_id = np.broadcast_to(idx[:, None], a.shape)
        g = np.where(ef[edge, 0] == f_id, ef[edge, 1], ef[edge, 0])
        o = np.broadcast_to(normal[idx][:, None, :], a.shape + (3,))
        lv = levels[idx][:, None]
        u_f = _inward(x[a], x[b], centre[idx][:, None, :])
        perpendicular = (g < 0) | (np.abs(fold[edge]) > FLAT_FOLD_DEG)
        gg = np.where(g < 0, idx[:, None], g)
        u_g = _inward(x[a], x[b], centre[gg])
        o_g = normal[gg]
        d_f = np.sum(o * x[a], axis=-1) - lv * t
        d_g = np.sum(o_g * x[a], axis=-1) - levels[gg] * t
        want = u_f - u_g
        # the two bisectors of the shifted mid-planes; the mitre is the one across the fold
        c1, c2 = o - o_g, o + o_g
        s1 = np.abs(np.sum(c1 * want, -1)) / (np.linalg.norm(c1, axis=-1) + 1e-300)
        s2 = np.abs(np.sum(c2 * want, -1)) / (np.linalg.norm(c2, axis=-1) + 1e-300)
        use1 = (s1 >= s2)[..., None]
        c = np.where(use1, c1, c2)
        d = np.where(use1[..., 0], d_f - d_g, d_f + d_g)
        scale = np.linalg.norm(c, axis=-1) + 1e-300
        c, d = c / scale[..., None], d / scale
        sign = np.where(np.sum(c * want, -1) < 0, -1.0, 1.0)
        c, d = c * sign[..., None], d * sign
        plane_n = np.where(perpendicular[..., None], u_f, c)
        plane_d = np.where(perpendicular, np.sum(u_f * x[a], -1), d)
        mid = np.sum(o[:, 0] * x[loops[:, 0]], -1) - levels[idx] * t               # each face's mid-plane
        free = (np.abs(fold[edge]) > FLAT_FOLD_DEG) & (g >= 0)
        free |= (g < 0) & (pat.vertices_slots[a] == 0) & (pat.vertices_slots[b] == 0)
        plane_n, plane_d, taken, left = _conserve_area(x, a, b, o[:, 0], mid, plane_n, plane_d, u_f, free,
                                          _tips(folded, a), _tips(folded, b), t)
        plane_d = plane_d - np.where(perpendicular, 0.0, MITRE_OVERLAP * t)
        hi = (0.5 - lv) * t + np.where(lv > 0, PLY_OVERLAP * t, 0.0)
        lo = (-0.5 - lv) * t
        base = d_f + lv * t                                            # the face's own plane
        for row, fi in enumerate(idx):
            planes[fi] = FacePlanes(loop=loops[row], normal=o[row, 0], hi=float(hi[row, 0]), lo=float(lo[row, 0]),
                                    base=float(base[row, 0]), side_n=plane_n[row], side_d=plane_d[row],
                                    mitred=~perpendicular[row] & (levels[gg[row]] == levels[fi]),
                                    neighbour=g[row], taken=float(taken[row]), missing=float(left[row]))
    return [p for p in planes if p is not None]


def _mid_polygon(n: np.ndarray, d: np.ndarray, o: np.ndarray, mid: np.ndarray) -> np.ndarray:
    """(F, m, 3) corners where consecutive side planes cut each face's mid-plane."""
    m = n.shape[1]
    mats = np.stack([np.roll(n, 1, axis=1), n, np.broadcast_to(o[:, None, :], n.shape)], axis=2)
    rhs = np.stack([np.roll(d, 1, axis=1), d, np.broadcast_to(mid[:, None], d.shape)], axis=2)
    return np.linalg.solve(mats.reshape(-1, 3, 3), rhs.reshape(-1, 3, 1)).reshape(-1, m, 3)


def _area(p: np.ndarray, o: np.ndarray) -> np.ndarray:
    return 0.5 * np.einsum("fj,fj->f", np.cross(p, np.roll(p, -1, axis=1)).sum(axis=1), o)


def _tips(folded: FoldedRebo, v: np.ndarray) -> np.ndarray:
    """Fin tips that must stay put: tuck-0 fins end in a point on every layer boundary."""
    if folded.spec.geometry.fin > 0:
        return np.zeros(v.shape, dtype=bool)
    return folded.pattern.vertices_rows[v] % 2 == 0


def _conserve_area(x, a, b, o, mid, plane_n, plane_d, u_f, free, tip_a, tip_b, t):
    """Move each face's free edge (its 180-degree fold, or the seam's cut edge) outward
    until the face's mid-surface has the area it has in the zero-thickness rest state.

    Where plies of different levels meet at a diagonal, the shifted mid-planes cross
    inside the corner, so the thick sheet's mid-surface there is shorter than the
    sheet itself (the panel's by t / sin(phi) per mm of diagonal and ply step, at a
    dihedral phi).  The sheet does not shrink: a fin is a free flap, so the length
    the corner takes pushes its 180-degree fold outward.  A tuck-0 fin turns about
    its tip (the point on the layer boundary), any other fin edge moves parallel;
    no edge moves more than ``MAX_CREEP * t``.  Returns the side planes and, per
    face, the mid-surface area short of the rest state before and after the creep.
    """
    plane_n, plane_d = plane_n.copy(), plane_d.copy()
    area0 = _area(x[a], o)                                   # zero-thickness face area

    def short() -> np.ndarray:
        return area0 - _area(_mid_polygon(plane_n, plane_d, o, mid), o)

    taken = short()
    rows, cols = np.nonzero(free)
    if not len(rows):
        return plane_n, plane_d, taken, taken
    w_a = np.where(tip_a[rows, cols], 0.0, 1.0)
    w_b = np.where(tip_b[rows, cols], 0.0, 1.0)
    pa, pb, u = x[a[rows, cols]], x[b[rows, cols]], u_f[rows, cols]
    gain = np.linalg.norm(pb - pa, axis=1) * 0.5 * (w_a + w_b)      # d(area) / d(creep)
    gain = np.bincount(rows, gain, minlength=len(area0))[rows]        # all free edges of the face

    def place(s: np.ndarray) -> None:
        qa, qb = pa - (s * w_a)[:, None] * u, pb - (s * w_b)[:, None] * u
        nn = _unit(np.cross(o[rows], qb - qa))
        nn *= np.where(np.sum(nn * u, -1) < 0, -1.0, 1.0)[:, None]
        plane_n[rows, cols], plane_d[rows, cols] = nn, np.sum(nn * qa, -1)

    s = np.zeros(len(rows))
    missing = taken
    for _ in range(4):                    # Newton steps on the exact mid-surface polygon
        s = np.clip(s + missing[rows] / np.maximum(gain, TOL.tiny), -MAX_CREEP * t, MAX_CREEP * t)
        place(s)
        missing = short()
    return plane_n, plane_d, taken, missing


def face_prisms(folded: FoldedRebo, thickness: float | None = None) -> list[tuple[np.ndarray, np.ndarray]]:
    """(vertices, triangles) of one closed, outward-oriented prism per pattern face."""
    t = folded.spec.thickness if thickness is None else thickness
    prisms = []
    for fp in face_planes(folded, t):
        m = len(fp.loop)
        prev_n, prev_d = np.roll(fp.side_n, 1, axis=0), np.roll(fp.side_d, 1, axis=0)
        caps = []
        for off in (fp.hi, fp.lo):
            mats = np.stack([prev_n, fp.side_n, np.broadcast_to(fp.normal, (m, 3))], axis=1)
            rhs = np.stack([prev_d, fp.side_d, np.full(m, fp.base + off)], axis=1)
            caps.append(np.linalg.solve(mats, rhs[..., None])[..., 0])
        top, bottom = caps
        x = folded.coords3d[fp.loop]
        plain_top, plain_bottom = x + fp.hi * fp.normal, x + fp.lo * fp.normal
        if max(np.abs(top - plain_top).max(), np.abs(bottom - plain_bottom).max()) > 4 * t:
            top, bottom = plain_top, plain_bottom      # a sliver: nearly parallel sides
        prisms.append((np.concatenate([top, bottom]), _prism_triangles(m)))
    return prisms




def _pieces(fps: list[FacePlanes], slot: np.ndarray) -> np.ndarray:
    """Strip number of every face: faces of one slot joined across same-level mitres."""
    parent = list(range(len(fps)))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for f, fp in enumerate(fps):
        for g, joined in zip(fp.neighbour.tolist(), fp.mitred.tolist()):
            if joined and g >= 0 and slot[g] == slot[f]:
                parent[root(g)] = root(f)
    return np.unique([root(f) for f in range(len(fps))], return_inverse=True)[1].reshape(-1)


def sheet_pieces(folded: FoldedRebo, thickness: float | None = None) -> list[tuple[np.ndarray, np.ndarray]]:
    """The thick sheet as a few closed shells: one per strip of faces joined by mitres.

    Faces of one slot (a panel column, a fin column, the tab) meet their neighbours
    above and below on mitres, so each such strip is one thickened disc, built
    directly: a top and a bottom vertex per pattern vertex, at the least-squares
    meeting point of the faces' offset planes and the strip's side planes.  Only
    the strips then need a boolean union, which keeps the cost low.
    """
    t = folded.spec.thickness if thickness is None else thickness
    fps = face_planes(folded, t)
    x = folded.coords3d
    n_v = len(x)
    _, slot = face_cells(folded.spec, len(fps))
    piece = _pieces(fps, slot)
    # one row per face corner; corner c's outgoing edge is loop[j] -> loop[j+1]
    sizes = np.array([len(fp.loop) for fp in fps])
    face_of = np.repeat(np.arange(len(fps)), sizes)
    first = np.repeat(np.cumsum(sizes) - sizes, sizes)
    pos = np.arange(len(face_of)) - first
    nxt = first + (pos + 1) % sizes[face_of]
    prv = first + (pos - 1) % sizes[face_of]
    vert = np.concatenate([fp.loop for fp in fps])
    side_n = np.concatenate([fp.side_n for fp in fps])
    side_d = np.concatenate([fp.side_d for fp in fps])
    neighbour = np.concatenate([fp.neighbour for fp in fps])
    seam = np.concatenate([fp.mitred for fp in fps]) & (neighbour >= 0)
    seam &= piece[np.maximum(neighbour, 0)] == piece[face_of]          # inner edge of its strip
    normal = np.stack([fp.normal for fp in fps])[face_of]
    base = np.array([fp.base for fp in fps])[face_of]
    offsets = {"top": base + np.array([fp.hi for fp in fps])[face_of],
               "bottom": base + np.array([fp.lo for fp in fps])[face_of]}
    keys, corner_key = np.unique(piece[face_of] * n_v + vert, return_inverse=True)
    corner_key = corner_key.reshape(-1)
    n_k = len(keys)

    def gram(rows_n: np.ndarray, idx: np.ndarray) -> np.ndarray:
        out = np.zeros((n_k, 3, 3))
        np.add.at(out, idx, rows_n[:, :, None] * rows_n[:, None, :])
        return out

    def rhs(rows_n: np.ndarray, rows_d: np.ndarray, idx: np.ndarray) -> np.ndarray:
        out = np.zeros((n_k, 3))
        np.add.at(out, idx, rows_n * rows_d[:, None])
        return out

    out_side = ~seam                   # this corner's outgoing edge bounds the strip
    in_side = ~seam[prv]               # so does its incoming edge
    side_rows = (np.concatenate([corner_key[out_side], corner_key[in_side]]),
                 np.concatenate([side_n[out_side], side_n[prv][in_side]]),
                 np.concatenate([side_d[out_side], side_d[prv][in_side]]))
    a_side = gram(side_rows[1], side_rows[0])
    b_side = rhs(side_rows[1], side_rows[2], side_rows[0])
    a_face = gram(normal, corner_key)
    count = np.bincount(corner_key, minlength=n_k).astype(float)
    mean_n = _unit(rhs(normal, np.ones(len(normal)), corner_key))
    key_vert = keys % n_v
    x_k = x[key_vert]
    # a tuck-0 fin is a chain of triangles meeting tip to tip on the layer boundaries:
    # push such tips a little past each other so that neighbouring strips overlap
    # instead of kissing at a point (a non-manifold spot once written in float32)
    rows = folded.pattern.vertices_rows[key_vert]
    tip = (count == 1) & (rows > 0) & (rows < 2 * folded.spec.n_layers)
    centre = np.zeros((n_k, 3))
    face_centre = np.stack([x[fp.loop].mean(axis=0) for fp in fps])
    centre[corner_key] = face_centre[face_of]
    push = TIP_OVERLAP * t * _unit(x_k - centre) * tip[:, None]
    surfaces = []
    for name in ("top", "bottom"):
        off = offsets[name] - np.einsum("ij,ij->i", normal, x[vert])
        plain = x_k + (np.bincount(corner_key, off, minlength=n_k) / count)[:, None] * mean_n
        lhs = a_face + a_side + REGULARISE ** 2 * np.eye(3)
        b = rhs(normal, offsets[name], corner_key) + b_side + REGULARISE ** 2 * plain
        p = np.linalg.solve(lhs, b[..., None])[..., 0]
        wild = np.linalg.norm(p - plain, axis=1) > MAX_MITRE_REACH * t
        p[wild] = plain[wild]
        surfaces.append(p + push)
    verts_all = np.concatenate(surfaces)                                     # top keys, then bottom keys
    # triangles: fans of each face on both surfaces, walls on the strip's boundary edges
    tris = []
    owner = []
    for m in sorted(set(sizes.tolist())):
        faces_m = np.flatnonzero(sizes == m)
        ck = corner_key[first[np.searchsorted(face_of, faces_m)][:, None] + np.arange(m)]   # (F, m)
        for j in range(1, m - 1):
            tris.append(np.stack([ck[:, 0], ck[:, j], ck[:, j + 1]], axis=1))
            tris.append(np.stack([ck[:, 0], ck[:, j + 1], ck[:, j]], axis=1) + n_k)
            owner += [faces_m, faces_m]
    a_c, b_c = corner_key[out_side], corner_key[nxt[out_side]]
    tris.append(np.stack([a_c, a_c + n_k, b_c + n_k], axis=1))
    tris.append(np.stack([a_c, b_c + n_k, b_c], axis=1))
    owner += [face_of[out_side], face_of[out_side]]
    tris_all = np.concatenate(tris)
    tri_piece = piece[np.concatenate(owner)]
    key_piece = keys // n_v
    shells = []
    for p_id in range(int(piece.max()) + 1):
        ks = np.flatnonzero(key_piece == p_id)
        local = np.full(2 * n_k, -1)
        local[ks] = np.arange(len(ks))
        local[ks + n_k] = len(ks) + np.arange(len(ks))
        t_p = local[tris_all[tri_piece == p_id]]
        shells.append((np.concatenate([verts_all[ks], verts_all[ks + n_k]]), t_p.astype(np.uint64)))
    return shells


def _prism_triangles(m: int) -> np.ndarray:
    tri = [(0, j, j + 1) for j in range(1, m - 1)]            # top cap, CCW about +out
    tri += [(m, m + j + 1, m + j) for j in range(1, m - 1)]   # bottom cap, reversed
    for j in range(m):
        k = (j + 1) % m
        tri += [(j, m + j, m + k), (j, m + k, k)]             # side wall
    return np.asarray(tri, dtype=np.uint64)
