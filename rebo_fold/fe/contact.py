"""Penalty contact between the plies of a shell: nodes against faces, as the plies close on each other.

Which nodes may touch which faces is the caller's rule (``may_touch``: groups of
nodes, each with the faces it is tested against); nothing here knows what a ply
is.  A node may not come closer than one sheet thickness t to the mid-surface
of a face it is tested against (two half-thicknesses).
Each node is tested against every face of its group that may be closer
than t (a k-d tree of the current face centroids): its distance to a face is
the distance to the face's closest point (on the face, or on its nearest edge past it), so the
distance does not jump where a node slides over a face's edge.  Every face
closer than t pushes the node out (in a fold's groove two faces do), along
the direction from the closest point, with the penalty of the gap g = distance
- t < 0: its stiffness rises from 0 to k over ``ONSET`` thicknesses, then
stays k, so neither force nor tangent jumps as a node touches.  The reaction
goes to the face's corners by the closest point's barycentric weights (the
energy's exact gradient).  k is the through-thickness stiffness of the
compacted stack, ``modulus_MPa`` x the node's share of the sheet area / t.
The distance is unsigned: to pass through a ply a node would have to cross
the penalty's whole band of t, some k t = thousands of N per node, where the
springs carry tens, so no side needs keeping (a side taken at rest was wrong
for faces that turn towards a node from their other side as the fold closes).
``distance_at_rest`` measures what a rule may use to leave out nodes whose
closeness at rest is a fold itself.

The tangent of each node-face pair is the derivative of its forces on its four
points, by central differences of the exact forces (the normal turning with
the face included): Newton and the arc-length corrector converge quadratically
while plies touch, where the path is close to a limit point.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from . import vec3

NEAREST = 4            # faces each node is tested against at rest (which nodes are on a crease)
INSIDE = 1e-6          # barycentric slack of "the projection is on the face" (the exclusion at rest)
ONSET = 0.5            # thicknesses over which the penalty's stiffness rises from 0 to k
STEP = 1e-6            # mm: the central differences of a pair's tangent


def closest(pt: np.ndarray, q: np.ndarray):
    """Points ``pt`` (..., 3) against triangles ``q`` (..., 3, 3): the signed distance to the plane, the
    closest point of the triangle as barycentric weights, the distance to it, the unit vector from it to
    the point, and whether the plane's foot is on the face within ``INSIDE``.  Worked component-first
    (``vec3``)."""
    pt, q = np.broadcast_arrays(pt[..., None, :], q)                     # the same leading axes for both
    P = np.ascontiguousarray(np.moveaxis(pt[..., 0, :], -1, 0))          # (3, ...)
    Q = np.ascontiguousarray(np.moveaxis(q, (-1, -2), (0, 1)))           # (3, corner, ...)
    e1, e2 = Q[:, 1] - Q[:, 0], Q[:, 2] - Q[:, 0]
    nrm = vec3.cross(e1, e2)
    nrm /= vec3.norm(nrm)
    d = P - Q[:, 0]
    signed = vec3.dot(d, nrm)
    foot = d - signed * nrm
    d00, d01, d11 = vec3.dot(e1, e1), vec3.dot(e1, e2), vec3.dot(e2, e2)
    d20, d21 = vec3.dot(foot, e1), vec3.dot(foot, e2)
    den = d00 * d11 - d01 ** 2
    v = (d11 * d20 - d01 * d21) / den
    w = (d00 * d21 - d01 * d20) / den
    bary = np.stack([1.0 - v - w, v, w])
    inside = np.all(bary >= -INSIDE, axis=0)
    on_face = np.all(bary >= 0, axis=0)
    # off the face, the closest point is on the nearest edge
    best = np.full(signed.shape, np.inf)
    edge_bary = np.zeros_like(bary)
    for a, b in ((0, 1), (1, 2), (2, 0)):
        ab = Q[:, b] - Q[:, a]
        s = np.clip(vec3.dot(P - Q[:, a], ab) / vec3.dot(ab, ab), 0.0, 1.0)
        off = P - (Q[:, a] + s * ab)
        dist2 = vec3.dot(off, off)
        nearer = dist2 < best
        best = np.where(nearer, dist2, best)
        wts = np.zeros_like(bary)
        wts[a], wts[b] = 1.0 - s, s
        edge_bary = np.where(nearer, wts, edge_bary)
    bary = np.where(on_face, bary, edge_bary)
    off = P - (bary[0] * Q[:, 0] + bary[1] * Q[:, 1] + bary[2] * Q[:, 2])
    dist = np.where(on_face, np.abs(signed), vec3.norm(off))
    along_normal = on_face | (dist == 0)
    unit = np.where(along_normal, np.where(signed < 0, -1.0, 1.0) * nrm, off / np.where(dist > 0, dist, 1.0))
    return signed, np.moveaxis(bary, 0, -1), dist, np.moveaxis(unit, 0, -1), inside


def distance_at_rest(xyz: np.ndarray, tri: np.ndarray, nodes: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Each node's distance to the nearest of its ``NEAREST`` faces (by centroid) it projects onto (inf if
    none): how a contact rule tells the nodes on a fold from the nodes that may touch."""
    p = xyz[tri[faces]]
    _, idx = cKDTree(p.mean(axis=1)).query(xyz[nodes], k=min(NEAREST, len(faces)))
    signed, _, _, _, inside = closest(xyz[nodes][:, None, :], p[idx.reshape(len(nodes), -1)])
    return np.where(inside, np.abs(signed), np.inf).min(axis=1)


class PenaltyContact:
    """Contact of the shell ``xyz`` (N, 3) rest nodes, ``tri`` (T, 3): every group of ``may_touch``, a pair
    (node ids, face ids), has its nodes tested against its faces (see module doc)."""

    def __init__(self, xyz: np.ndarray, tri: np.ndarray, thickness: float, modulus_MPa: float,
                 may_touch: list[tuple[np.ndarray, np.ndarray]]):
        self.tri, self.t = tri, float(thickness)
        self.n_nodes = len(xyz)
        p = xyz[tri]
        area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
        node_area = np.zeros(len(xyz))
        np.add.at(node_area, tri.ravel(), np.repeat(area / 3.0, 3))
        self.k = modulus_MPa * node_area / self.t                       # N/mm per node
        self.active = 0
        self.candidates = list(may_touch)

    def _within(self, x: np.ndarray, nodes: np.ndarray, tris: np.ndarray) -> np.ndarray:
        """(node, corner, corner, corner) of every node and face of ``tris`` closer than t: each face within
        t + its circumradius of a node by centroid is tested, so no face closer than t is ever left out (a
        face entering or leaving a fixed number of nearest ones would make the force jump)."""
        tri = self.tri[tris]
        p = x[tri]
        centre = p.mean(axis=1)
        reach = float(np.linalg.norm(p - centre[:, None], axis=2).max())
        near = cKDTree(centre).query_ball_point(x[nodes], r=self.t + reach)
        counts = np.fromiter((len(n) for n in near), dtype=int, count=len(near))
        if not counts.sum():
            return np.zeros((0, 4), dtype=int)
        node = np.repeat(nodes, counts)
        face = np.concatenate([np.asarray(n, dtype=int) for n in near])
        dist = closest(x[node], p[face])[2]
        hit = dist < self.t
        return np.column_stack([node[hit], tri[face[hit]]])

    def _penalty(self, g: np.ndarray, k: np.ndarray) -> np.ndarray:
        """The penalty's force at gap g: 0 for g >= 0, -k g^2 / 2d over the onset d (its stiffness rising
        from 0 to k), then k (g + d/2)."""
        d = ONSET * self.t
        force = np.where(g > -d, -k * g * g / (2.0 * d), k * (g + 0.5 * d))
        return np.where(g < 0, force, 0.0)

    def _pair_forces(self, P: np.ndarray, k: np.ndarray) -> np.ndarray:
        """The forces (..., 4, 3) of node-face pairs on their node and the face's corners, P (..., 4, 3)."""
        _, bary, dist, unit, _ = closest(P[..., 0, :], P[..., 1:, :])
        fn = self._penalty(dist - self.t, k)[..., None] * unit        # the energy's gradient on the node
        return np.concatenate([fn[..., None, :], -bary[..., :, None] * fn[..., None, :]], axis=-2)

    def _pair_tangents(self, P: np.ndarray, k: np.ndarray) -> np.ndarray:
        """d(forces)/d(P) of each pair, (m, 12, 12), by central differences, symmetrised."""
        m = len(P)
        h = STEP * np.eye(12).reshape(12, 4, 3)
        both = np.concatenate([P[:, None] + h[None], P[:, None] - h[None]], axis=1)         # (m, 24, 4, 3)
        f = self._pair_forces(both, k[:, None]).reshape(m, 2, 12, 12)
        J = (f[:, 0] - f[:, 1]) / (2.0 * STEP)                      # J[m, b, a] = d f_a / d P_b
        return 0.5 * (J + J.transpose(0, 2, 1))

    def forces(self, x: np.ndarray, tangent: bool = True):
        """Contact force (6N,) and the tangent's COO entries (values, rows, columns)."""
        f = np.zeros(6 * self.n_nodes)
        pts, ks = [], []
        for nodes, faces in self.candidates:
            if len(nodes):
                pairs = self._within(x, nodes, faces)
                pts.append(pairs)
                ks.append(self.k[pairs[:, 0]])
        points = np.concatenate(pts) if pts else np.zeros((0, 4), dtype=int)
        self.active = len(np.unique(points[:, 0]))
        empty = np.zeros(0)
        if not len(points):
            return f, (empty, empty.astype(int), empty.astype(int))
        k_ = np.concatenate(ks)
        P = x[points]                                               # (m, 4, 3)
        dofs = (6 * points[:, :, None] + np.arange(3)).reshape(-1, 12)
        np.add.at(f, dofs.ravel(), self._pair_forces(P, k_).ravel())
        if not tangent:
            return f, (empty, empty.astype(int), empty.astype(int))
        J = self._pair_tangents(P, k_)
        rows_ = np.broadcast_to(dofs[:, :, None], J.shape)
        cols_ = np.broadcast_to(dofs[:, None, :], J.shape)
        return f, (J.ravel(), rows_.ravel(), cols_.ravel())
