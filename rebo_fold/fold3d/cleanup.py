"""Make a float64 union safe to write in float32 formats (STL, PLY, GLB) and in text.

A union of many prisms has a few edges far shorter than a micrometre, where
mitres of neighbouring faces meet, and a few spots where the surface almost
touches itself.  Once coordinates are rounded to float32, such vertices fall
on top of each other, and a reader that merges vertices by position (every
STL reader, every slicer) sees a non-manifold mesh.  So before writing we
collapse edges shorter than ``q`` (only where the link condition keeps the
mesh manifold) and push apart non-adjacent vertices closer than ``q`` (each
into its own material by ``q``).  ``q`` is below a micrometre for springs
of ordinary size, so shape and volume change by far less than print
resolution (tests check the volume to 1e-4).
"""

from __future__ import annotations

import numpy as np

FLOAT32_MARGIN = 64 * np.finfo(np.float32).eps     # relative spacing we keep between vertices
MIN_SPACING = 1e-4                                 # mm: a tenth of a micrometre


def export_spacing(vertices: np.ndarray) -> float:
    """Smallest vertex spacing (mm) that survives float32 rounding at this size."""
    return max(MIN_SPACING, float(FLOAT32_MARGIN) * float(np.abs(vertices).max()))


def _edges(f: np.ndarray) -> np.ndarray:
    return np.unique(np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1), axis=0)


def collapse_short_edges(v: np.ndarray, f: np.ndarray, q: float, max_passes: int = 20):
    v, f = v.copy(), f.copy()
    for _ in range(max_passes):
        e = _edges(f)
        length = np.linalg.norm(v[e[:, 0]] - v[e[:, 1]], axis=1)
        short = e[length < q][np.argsort(length[length < q])]
        if not len(short):
            break
        # faces around the short edges' vertices, and around their neighbours (link test)
        near = np.isin(f, np.unique(short)).any(axis=1)
        near = np.isin(f, np.unique(f[near])).any(axis=1)
        vf: dict[int, list[int]] = {}
        for fi in np.flatnonzero(near).tolist():
            for x in f[fi].tolist():
                vf.setdefault(x, []).append(fi)
        touched: set[int] = set()
        dead = np.zeros(len(f), dtype=bool)
        done = 0
        for a, b in short.tolist():
            if a in touched or b in touched:
                continue
            fa = [i for i in vf[a] if not dead[i]]
            fb = [i for i in vf[b] if not dead[i]]
            shared = set(fa) & set(fb)
            if len(shared) != 2:
                continue
            na = {x for i in fa for x in f[i].tolist()} - {a}
            nb = {x for i in fb for x in f[i].tolist()} - {b}
            opposite = {x for i in shared for x in f[i].tolist()} - {a, b}
            if (na & nb) != opposite:        # link condition: the collapse keeps a manifold
                continue
            v[a] = 0.5 * (v[a] + v[b])
            for i in fb:
                f[i][f[i] == b] = a
            dead[list(shared)] = True
            touched |= {a, b} | na | nb
            done += 1
        f = f[~dead]
        if not done:
            break
    used = np.unique(f)
    remap = np.full(len(v), -1)
    remap[used] = np.arange(len(used))
    return v[used], remap[f]


def _vertex_normals(v: np.ndarray, f: np.ndarray) -> np.ndarray:
    fn = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])      # area-weighted
    vn = np.zeros_like(v)
    for k in range(3):
        np.add.at(vn, f[:, k], fn)
    return vn / np.maximum(np.linalg.norm(vn, axis=1, keepdims=True), 1e-300)


def separate_near_vertices(v: np.ndarray, f: np.ndarray, q: float) -> np.ndarray:
    from scipy.spatial import cKDTree

    pairs = cKDTree(v).query_pairs(q, output_type="ndarray")
    if not len(pairs):
        return v
    v = v.copy()
    idx = np.unique(pairs)
    v[idx] -= q * _vertex_normals(v, f)[idx]
    return v


def export_ready(v: np.ndarray, f: np.ndarray, q: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(vertices, faces) with no two vertices closer than the float32-safe spacing."""
    from scipy.spatial import cKDTree

    q = export_spacing(v) if q is None else q
    if not len(cKDTree(v).query_pairs(q)):
        return np.asarray(v, dtype=float), np.asarray(f, dtype=np.int64)
    v, f = collapse_short_edges(np.asarray(v, dtype=float), np.asarray(f, dtype=np.int64), q)
    for _ in range(3):
        moved = separate_near_vertices(v, f, q)
        if moved is v:
            break
        v = moved
    return v, f
