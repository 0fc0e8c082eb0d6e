"""Contact checks on triangle meshes: crossings, coincident plies and clearance.

The rest state is a zero-thickness sheet in which some plies are meant to
touch: the two plies of every corner fin lie in one plane, the glue tab on
the start of face 0, and each panel's diagonal edge runs along the next
panel at the corner.  A *crossing* is different: two triangles whose
interiors pass through each other.  So we classify every nearby pair:

* non-coplanar pairs cross when each strictly straddles the other's plane and
  their cuts along the planes' common line overlap (Moller's interval test);
  touching along an edge or at a vertex is contact, not a crossing;
* coplanar pairs whose interiors overlap are coincident plies; the caller
  says which of those are intended (``allowed``) and the rest are reported.

Distances between two meshes are exact for non-crossing meshes: the minimum
over vertex-triangle and edge-edge pairs.  Candidate pairs come from a k-d
tree on triangle centres, so the cost grows with the number of neighbours,
not with the product of the mesh sizes.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

LENGTH_TOL = 1e-7      # mm: closer than this counts as touching
CHUNK = 200_000        # pairs per vectorised batch (bounds memory)


def _centres_radii(tris: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    c = tris.mean(axis=1)
    return c, np.linalg.norm(tris - c[:, None, :], axis=2).max(axis=1)


def candidate_pairs(a: np.ndarray, b: np.ndarray | None = None, margin: float = 0.0) -> np.ndarray:
    """(P, 2) index pairs of triangles whose bounding spheres come within ``margin``."""
    from scipy.spatial import cKDTree

    ca, ra = _centres_radii(a)
    if b is None:
        pairs = cKDTree(ca).query_pairs(2 * ra.max() + margin, output_type="ndarray")
        keep = np.linalg.norm(ca[pairs[:, 0]] - ca[pairs[:, 1]], axis=1) <= ra[pairs[:, 0]] + ra[pairs[:, 1]] + margin
        pairs = pairs[keep]
        lo, hi = a.min(axis=1), a.max(axis=1)
        keep = ((lo[pairs[:, 0]] <= hi[pairs[:, 1]] + margin)
                & (lo[pairs[:, 1]] <= hi[pairs[:, 0]] + margin)).all(axis=1)
        return pairs[keep]
    cb, rb = _centres_radii(b)
    hits = cKDTree(ca).query_ball_tree(cKDTree(cb), ra.max() + rb.max() + margin)
    i = np.repeat(np.arange(len(hits)), [len(h) for h in hits])
    j = np.fromiter((x for h in hits for x in h), dtype=np.int64, count=len(i))
    pairs = np.column_stack([i, j]).astype(np.int64)
    keep = np.linalg.norm(ca[pairs[:, 0]] - cb[pairs[:, 1]], axis=1) <= ra[pairs[:, 0]] + rb[pairs[:, 1]] + margin
    pairs = pairs[keep]
    # boxes are much tighter than spheres for the long, thin triangles of a REBO
    lo_a, hi_a = a.min(axis=1)[pairs[:, 0]], a.max(axis=1)[pairs[:, 0]]
    lo_b, hi_b = b.min(axis=1)[pairs[:, 1]], b.max(axis=1)[pairs[:, 1]]
    keep = ((lo_a <= hi_b + margin) & (lo_b <= hi_a + margin)).all(axis=1)
    return pairs[keep]


def _normals(t: np.ndarray) -> np.ndarray:
    n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def _interval(t: np.ndarray, d: np.ndarray, direction: np.ndarray, tol: float) -> tuple[np.ndarray, np.ndarray]:
    """Where triangle ``t`` (signed plane distances ``d``) meets the plane, projected on ``direction``."""
    proj = np.einsum("pkj,pj->pk", t, direction)
    lo = np.full(len(t), np.inf)
    hi = np.full(len(t), -np.inf)
    on = np.abs(d) <= tol
    lo = np.minimum(lo, np.where(on, proj, np.inf).min(axis=1))
    hi = np.maximum(hi, np.where(on, proj, -np.inf).max(axis=1))
    for a, b in ((0, 1), (1, 2), (2, 0)):
        cut = ((d[:, a] > tol) & (d[:, b] < -tol)) | ((d[:, a] < -tol) & (d[:, b] > tol))
        s = d[:, a] / np.where(cut, d[:, a] - d[:, b], 1.0)
        x = proj[:, a] + s * (proj[:, b] - proj[:, a])
        lo = np.where(cut, np.minimum(lo, x), lo)
        hi = np.where(cut, np.maximum(hi, x), hi)
    return lo, hi


def crossings(ta: np.ndarray, tb: np.ndarray, tol: float = LENGTH_TOL) -> tuple[np.ndarray, np.ndarray]:
    """Per pair (ta[p], tb[p]): (interiors cross, coplanar)."""
    na, nb = _normals(ta), _normals(tb)
    da = np.einsum("pkj,pj->pk", ta - tb[:, :1], nb)      # A's vertices against B's plane
    db = np.einsum("pkj,pj->pk", tb - ta[:, :1], na)
    coplanar = (np.abs(da) <= tol).all(axis=1) & (np.abs(db) <= tol).all(axis=1)
    straddle = ((da > tol).any(axis=1) & (da < -tol).any(axis=1)
                & (db > tol).any(axis=1) & (db < -tol).any(axis=1))
    line = np.cross(na, nb)
    norm = np.linalg.norm(line, axis=1, keepdims=True)
    line = line / np.where(norm > 0, norm, 1.0)
    lo_a, hi_a = _interval(ta, da, line, tol)
    lo_b, hi_b = _interval(tb, db, line, tol)
    overlap = np.minimum(hi_a, hi_b) - np.maximum(lo_a, lo_b)
    return straddle & ~coplanar & (overlap > tol), coplanar


def coplanar_overlap(ta: np.ndarray, tb: np.ndarray, tol: float = LENGTH_TOL) -> np.ndarray:
    """Per coplanar pair: do the interiors overlap (no separating edge axis, 2D SAT)?"""
    n = _normals(ta)
    separated = np.zeros(len(ta), dtype=bool)
    for t in (ta, tb):
        for a, b in ((0, 1), (1, 2), (2, 0)):
            axis = np.cross(n, t[:, b] - t[:, a])
            axis /= np.linalg.norm(axis, axis=1, keepdims=True)
            pa = np.einsum("pkj,pj->pk", ta, axis)
            pb = np.einsum("pkj,pj->pk", tb, axis)
            separated |= (pa.max(axis=1) <= pb.min(axis=1) + tol) | (pb.max(axis=1) <= pa.min(axis=1) + tol)
    return ~separated


def _segment_distance(p1, q1, p2, q2) -> np.ndarray:
    """Distance between segments p1q1 and p2q2, vectorised (Ericson 5.1.9)."""
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a = np.einsum("ij,ij->i", d1, d1)
    e = np.einsum("ij,ij->i", d2, d2)
    f = np.einsum("ij,ij->i", d2, r)
    c = np.einsum("ij,ij->i", d1, r)
    b = np.einsum("ij,ij->i", d1, d2)
    denom = a * e - b * b
    s = np.where(denom > 1e-18 * a * e, np.clip((b * f - c * e) / np.where(denom > 0, denom, 1.0), 0, 1), 0.0)
    t = (b * s + f) / e
    s = np.where(t < 0, np.clip(-c / a, 0, 1), np.where(t > 1, np.clip((b - c) / a, 0, 1), s))
    t = np.clip(t, 0, 1)
    return np.linalg.norm(p1 + d1 * s[:, None] - (p2 + d2 * t[:, None]), axis=1)


def pair_distance(ta: np.ndarray, tb: np.ndarray) -> np.ndarray:
    """Exact distance of each non-crossing triangle pair (vertex-face and edge-edge minima)."""
    from trimesh.triangles import closest_point

    best = np.full(len(ta), np.inf)
    for k in range(3):
        best = np.minimum(best, np.linalg.norm(closest_point(tb, ta[:, k]) - ta[:, k], axis=1))
        best = np.minimum(best, np.linalg.norm(closest_point(ta, tb[:, k]) - tb[:, k], axis=1))
    for i in range(3):
        for j in range(3):
            best = np.minimum(best, _segment_distance(ta[:, i], ta[:, (i + 1) % 3], tb[:, j], tb[:, (j + 1) % 3]))
    return best


@dataclass(frozen=True)
class SelfContact:
    """Result of ``self_contacts``: counts of pairs by kind, and the offending pairs."""

    crossings: np.ndarray           # (K, 2) triangle pairs whose interiors cross
    unintended_plies: np.ndarray    # (K, 2) coplanar overlapping pairs not in the allowed set
    intended_plies: int             # coplanar overlapping pairs that are meant to be there
    pairs_checked: int

    @property
    def ok(self) -> bool:
        return len(self.crossings) == 0 and len(self.unintended_plies) == 0


def self_contacts(tris: np.ndarray, allowed: Callable[[np.ndarray, np.ndarray], np.ndarray]) -> SelfContact:
    """Classify every nearby triangle pair of one mesh (see module doc).

    ``allowed(i, j)`` says, per pair of triangle indices, whether a coplanar
    overlap of those two triangles is an intended ply contact.
    """
    pairs = candidate_pairs(tris, margin=LENGTH_TOL)
    cross, bad_ply, good = [], [], 0
    for start in range(0, len(pairs), CHUNK):
        p = pairs[start:start + CHUNK]
        ta, tb = tris[p[:, 0]], tris[p[:, 1]]
        crossing, coplanar = crossings(ta, tb)
        cross.append(p[crossing])
        cp = p[coplanar]
        overlap = coplanar_overlap(tris[cp[:, 0]], tris[cp[:, 1]])
        ok = allowed(cp[:, 0], cp[:, 1])
        bad_ply.append(cp[overlap & ~ok])
        good += int((overlap & ok).sum())
    empty = np.zeros((0, 2), dtype=np.int64)
    return SelfContact(crossings=np.concatenate(cross) if cross else empty,
                       unintended_plies=np.concatenate(bad_ply) if bad_ply else empty,
                       intended_plies=good, pairs_checked=len(pairs))


@dataclass(frozen=True)
class Clearance:
    """Smallest distance between two meshes (mm) and whether they cross."""

    distance: float          # 0 if they cross; ``>= search`` if no pair came that close
    crossing_pairs: int
    search: float            # pairs farther apart than this were not examined
    where: np.ndarray | None  # (2, 3) closest points' triangle centres, for messages

    @property
    def crosses(self) -> bool:
        return self.crossing_pairs > 0


def mesh_clearance(a: np.ndarray, b: np.ndarray, search: float) -> Clearance:
    """Exact minimum distance between triangle soups ``a`` and ``b`` ((T, 3, 3) mm)."""
    pairs = candidate_pairs(a, b, margin=search)
    best, where, n_cross = np.inf, None, 0
    for start in range(0, len(pairs), CHUNK):
        p = pairs[start:start + CHUNK]
        ta, tb = a[p[:, 0]], b[p[:, 1]]
        crossing, _ = crossings(ta, tb)
        n_cross += int(crossing.sum())
        d = pair_distance(ta, tb)
        k = int(np.argmin(d)) if len(d) else -1
        if k >= 0 and d[k] < best:
            best, where = float(d[k]), np.stack([ta[k].mean(axis=0), tb[k].mean(axis=0)])
    if n_cross:
        best = 0.0
    return Clearance(distance=min(best, search) if np.isfinite(best) else search, crossing_pairs=n_cross,
                     search=search, where=where)
