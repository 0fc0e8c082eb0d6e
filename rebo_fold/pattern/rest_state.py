"""The folded rest state, built from the frustum geometry alone.

This module never looks at flat x/y coordinates: it places every pattern
vertex, named by its (row, slot) label, on the stacked frusta of the true
(exact) REBO.  Comparing edge lengths of the flat pattern with these 3D
positions is the proof that a pattern folds isometrically (tests do it).

Frame: z is the tube axis, the first layer boundary at z = 0; corner k of
the larger polygon sits at angle (2k - 1) pi / n, so face 0 faces +x; the
columns run counter-clockwise seen from +z, which puts the printed side of
the sheet (its +z side when flat) on the outside of the tube.

Labels: row ``i`` in 0..2 n_layers (even = layer boundary, odd = waist);
slot ``s`` in 0..2n+1 along the row: ``2k`` is the fin fold line of corner k
(X), ``2k - 1`` the foot of the diagonal crease at corner k (Y), ``2n + 1``
the free edge of the glue tab (T).
"""

from __future__ import annotations

import numpy as np

from .spec import ReboSpec


def corner_frames(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unit vectors per face k: corner direction, along-side u_k, outward normal."""
    k = np.arange(n)
    phi = (2 * k - 1) * np.pi / n
    corner = np.stack([np.cos(phi), np.sin(phi)], axis=1)
    psi = 2 * np.pi * k / n
    normal = np.stack([np.cos(psi), np.sin(psi)], axis=1)
    along = np.stack([-np.sin(psi), np.cos(psi)], axis=1)
    return corner, along, normal


def rest_state(spec: ReboSpec, rows: np.ndarray, slots: np.ndarray) -> np.ndarray:
    """3D positions (mm) of the labelled vertices at the rest state, (N, 3)."""
    geo = spec.geometry
    n, dz = spec.n_sides, spec.layer_height
    rows = np.asarray(rows, dtype=int)
    slots = np.asarray(slots, dtype=int)
    corner, along, normal = corner_frames(n)
    waist = rows % 2 == 1
    z = rows * (dz / 2.0)

    is_tab = slots == 2 * n + 1
    is_x = (slots % 2 == 0) | is_tab          # fold line of the fin (tab: offset from X_0)
    k = np.where(is_tab, 0, (slots + 1) // 2) % n
    radius = np.where(waist, geo.waist_circumradius, geo.circumradius)
    xy = corner[k] * radius[:, None]
    # X vertices: the fin's fold line stands `fin` before the corner along face k ...
    run_in = (dz / 2.0) / np.tan(geo.beta)     # ... and, at the waist, on face k's slope
    x_xy = corner[k] * geo.circumradius - geo.fin * along[k] - (waist * run_in)[:, None] * normal[k]
    xy = np.where(is_x[:, None], x_xy, xy)
    xy = xy + (is_tab * geo.glue_tab)[:, None] * along[0]
    return np.column_stack([xy, z])
