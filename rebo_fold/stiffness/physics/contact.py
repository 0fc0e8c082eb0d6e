"""Penalty contact between the plies of neighbouring half-layers as the spring closes.

A half-layer's nodes may not come closer than one sheet thickness t to the
mid-surface of the half-layers above and below it (two half-thicknesses).
Each node is tested against the nearest faces of each neighbour (a k-d tree
of the current face centroids), projected onto the face plane, and, where
the projection falls on the face and the gap g = distance - t is negative,
pushed out with the energy 1/2 k g^2 -- the reaction spread over the face's
corners by the projection's barycentric weights.  k is the through-thickness
stiffness of the compacted stack, ``STACK_MODULUS_MPA`` x the node's share of
the sheet area / t, the modulus the stack model of ``stiffness.curve`` uses
for the solid.  The side of each face a node must stay on is the side of that
face's plane it is on at rest (plies never pass through each other).
Nodes closer to a neighbour at rest than ``EXCLUDE`` thicknesses or half an
element (along their shared crease) are never tested: that closeness is the
fold itself, whose rounded crease keeps the plies apart there.

The tangent is k n n^T on the node and the face corners (the change of the
normal is left out: Newton converges a little slower, the forces are exact).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from ..curve import STACK_MODULUS_MPA
from .mesh import ShellMesh

NEAREST = 4            # faces tested per node and neighbour
EXCLUDE = 3.0          # thicknesses: nodes this close to a neighbour at rest are on its crease
INSIDE = 1e-6          # barycentric slack of "the projection is on the face"


class PlyContact:
    def __init__(self, mesh: ShellMesh, thickness: float, modulus_MPa: float = STACK_MODULUS_MPA):
        self.mesh, self.t = mesh, float(thickness)
        # a node's band is its face's band (ring nodes belong to the face that owns them)
        per_band = 2 * mesh.spec.n_sides + 1
        self.node_band = mesh.node_face // per_band
        self.tri_band = mesh.tri_face // per_band
        p = mesh.xyz[mesh.tri]
        area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
        node_area = np.zeros(mesh.n_nodes)
        np.add.at(node_area, mesh.tri.ravel(), np.repeat(area / 3.0, 3))
        self.k = modulus_MPa * node_area / self.t                       # N/mm per node
        self.n_bands = 2 * mesh.spec.n_layers
        self.active = 0
        # the candidates: (node, neighbour band) and each node's side of every neighbour face at rest;
        # nodes along the shared crease excluded
        self.candidates: list[tuple[np.ndarray, int, np.ndarray]] = []
        for b in range(self.n_bands):
            nodes = np.flatnonzero(self.node_band == b)
            for nb in (b - 1, b + 1):
                if not 0 <= nb < self.n_bands:
                    continue
                tris = np.flatnonzero(self.tri_band == nb)
                keep = self._nearest(mesh.xyz, nodes, tris) > max(EXCLUDE * self.t, 0.5 * mesh.row_height)
                p = mesh.xyz[mesh.tri[tris]]
                nrm = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
                nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
                d = mesh.xyz[nodes[keep]][:, None, :] - p[None, :, 0]
                side = np.where(np.einsum("nfi,fi->nf", d, nrm) >= 0, 1, -1).astype(np.int8)
                self.candidates.append((nodes[keep], nb, side))

    def _project(self, x: np.ndarray, nodes: np.ndarray, tris: np.ndarray):
        """For each node the NEAREST faces of ``tris``: signed distance, normal, barycentric weights."""
        tri = self.mesh.tri[tris]
        p = x[tri]
        centre = p.mean(axis=1)
        k = min(NEAREST, len(tris))
        _, idx = cKDTree(centre).query(x[nodes], k=k)
        idx = idx.reshape(len(nodes), k)
        self._last_idx = idx
        q = p[idx]                                                      # (n, k, 3, 3)
        e1, e2 = q[:, :, 1] - q[:, :, 0], q[:, :, 2] - q[:, :, 0]
        nrm = np.cross(e1, e2)
        nrm /= np.linalg.norm(nrm, axis=2, keepdims=True)
        d = x[nodes][:, None, :] - q[:, :, 0]
        signed = np.einsum("nki,nki->nk", d, nrm)
        foot = d - signed[..., None] * nrm
        # barycentric coordinates of the foot in each face
        d00, d01, d11 = (np.einsum("nki,nki->nk", a, b) for a, b in ((e1, e1), (e1, e2), (e2, e2)))
        d20, d21 = np.einsum("nki,nki->nk", foot, e1), np.einsum("nki,nki->nk", foot, e2)
        den = d00 * d11 - d01 ** 2
        v = (d11 * d20 - d01 * d21) / den
        w = (d00 * d21 - d01 * d20) / den
        bary = np.stack([1.0 - v - w, v, w], axis=-1)
        inside = np.all(bary >= -INSIDE, axis=-1)
        return signed, nrm, bary, inside, tri[idx]

    def _nearest(self, x: np.ndarray, nodes: np.ndarray, tris: np.ndarray) -> np.ndarray:
        """Each node's distance to the nearest face it projects onto (inf if none)."""
        signed, _, _, inside, _ = self._project(x, nodes, tris)[:5]
        return np.where(inside, np.abs(signed), np.inf).min(axis=1)

    def forces(self, x: np.ndarray, tangent: bool = True):
        """Contact force (6N,) and the tangent's COO entries (values, rows, columns)."""
        f = np.zeros(6 * self.mesh.n_nodes)
        vals, rows, cols = [], [], []
        active = 0
        for nodes, nb, side in self.candidates:
            if not len(nodes):
                continue
            tris = np.flatnonzero(self.tri_band == nb)
            signed, nrm, bary, inside, corners = self._project(x, nodes, tris)
            face_side = np.take_along_axis(side, self._last_idx, axis=1).astype(float)     # (n, k)
            gap = face_side * signed - self.t                          # < 0: closer than a sheet
            hit = inside & (gap < 0)
            # one face per node: the deepest
            depth = np.where(hit, gap, 0.0)
            j = np.argmin(depth, axis=1)
            rows_ = np.flatnonzero(depth[np.arange(len(nodes)), j] < 0)
            if not len(rows_):
                continue
            jj = j[rows_]
            g = gap[rows_, jj]
            nvec = face_side[rows_, jj][:, None] * nrm[rows_, jj]       # pushes the node out, to its side
            kk = self.k[nodes[rows_]]
            wts = bary[rows_, jj]                                       # (m, 3)
            cn = corners[rows_, jj]                                     # (m, 3)
            active += len(rows_)
            # the energy 1/2 k g^2; its gradient on the node is k g n (g < 0: it pushes the node out)
            fn = (kk * g)[:, None] * nvec
            np.add.at(f, (6 * nodes[rows_][:, None] + np.arange(3)).ravel(), fn.ravel())
            for c in range(3):
                np.add.at(f, (6 * cn[:, c][:, None] + np.arange(3)).ravel(), (-wts[:, c:c + 1] * fn).ravel())
            if tangent:
                # dofs of the 4 points, coefficients (1, -w1, -w2, -w3) along n
                pts = np.column_stack([nodes[rows_], cn])                               # (m, 4)
                coef = np.column_stack([np.ones(len(rows_)), -wts])                     # (m, 4)
                nn = np.einsum("mi,mj->mij", nvec, nvec) * kk[:, None, None]             # (m, 3, 3)
                blk = np.einsum("ma,mb,mij->mabij", coef, coef, nn)                      # (m, 4, 4, 3, 3)
                r = (6 * pts[:, :, None, None, None] + np.arange(3)[None, None, None, :, None])
                c_ = (6 * pts[:, None, :, None, None] + np.arange(3)[None, None, None, None, :])
                r = np.broadcast_to(r, blk.shape)
                c_ = np.broadcast_to(c_, blk.shape)
                vals.append(blk.ravel())
                rows.append(r.ravel())
                cols.append(c_.ravel())
        self.active = active
        if vals:
            return f, (np.concatenate(vals), np.concatenate(rows), np.concatenate(cols))
        empty = np.zeros(0)
        return f, (empty, empty.astype(int), empty.astype(int))
