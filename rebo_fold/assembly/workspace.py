"""The juggler's workspace: the image of the length cube ``[l_min, l_max]³``.

Volume, two independent ways:

* Gauss–Legendre quadrature of ``|det J| = r² / (6√3·d²·√(1−cos²θ−cos²φ))``
  over the cube (the forward map is one-to-one, so this is the image
  volume).  The integrand is smooth, so the tensor rule converges
  spectrally; :func:`volume_convergence` shows it.
* A closed triangle mesh of the images of the cube's six faces
  (trimesh volume), which converges as ``O(h²)`` in the grid spacing.

The twelve cube edges map to the workspace's boundary edges: along each
one actuator moves between its limits while the other two are held at
theirs (the open-loop boundary test).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import product

import numpy as np

from .kinematics import jacobian_determinant, lengths_to_position
from .params import JugglerParams


def volume_quadrature(params: JugglerParams, order: int = 12) -> float:
    """Workspace volume (mm³) by an ``order``-point Gauss–Legendre rule per axis."""
    if order < 1:
        raise ValueError("order must be ≥ 1")
    x, w = np.polynomial.legendre.leggauss(order)
    half = 0.5 * params.stroke
    nodes = params.l_min + half * (x + 1.0)
    l1, l2, l3 = np.meshgrid(nodes, nodes, nodes, indexing="ij")
    det = jacobian_determinant(params, np.stack([l1, l2, l3], axis=-1))
    weights = np.einsum("i,j,k->ijk", w, w, w) * half ** 3
    return float(np.sum(weights * det))


def volume_convergence(params: JugglerParams, orders=(1, 2, 3, 4, 6, 8, 12, 16), reference_order: int = 40):
    """Rows ``(order, volume_mm3, relative_error)`` against a high-order reference."""
    ref = volume_quadrature(params, reference_order)
    return [(n, v, abs(v - ref) / ref) for n in orders for v in [volume_quadrature(params, n)]]


def _face_grids(params: JugglerParams, n: int):
    """Per cube face, an ``(n+1, n+1, 3)`` grid of lengths ordered so the normal points out."""
    t = np.linspace(params.l_min, params.l_max, n + 1)
    a, b = np.meshgrid(t, t, indexing="ij")
    faces = []
    for axis in range(3):
        for value, outward in ((params.l_min, -1), (params.l_max, +1)):
            i, j = [k for k in range(3) if k != axis]
            grid = np.empty((n + 1, n + 1, 3))
            grid[..., axis] = value
            # (i, j, axis) is a right-handed triple iff axis follows j cyclically; swap to point out.
            right_handed = (axis - j) % 3 == 1
            first, second = (a, b) if right_handed == (outward > 0) else (b, a)
            grid[..., i], grid[..., j] = first, second
            faces.append(grid)
    return faces


def boundary_mesh(params: JugglerParams, n: int = 32):
    """Closed, outward-oriented trimesh of the workspace surface (mm)."""
    import trimesh

    verts, tris = [], []
    offset = 0
    for grid in _face_grids(params, n):
        m = n + 1
        idx = np.arange(m * m).reshape(m, m) + offset
        q00, q10, q01, q11 = idx[:-1, :-1], idx[1:, :-1], idx[:-1, 1:], idx[1:, 1:]
        tris.append(np.stack([q00, q10, q11], -1).reshape(-1, 3))
        tris.append(np.stack([q00, q11, q01], -1).reshape(-1, 3))
        verts.append(grid.reshape(-1, 3))
        offset += m * m
    lengths = np.concatenate(verts)
    # The forward map is orientation preserving (det J > 0), so outward faces stay outward.
    mesh = trimesh.Trimesh(lengths_to_position(params, lengths), np.concatenate(tris), process=True)
    mesh.merge_vertices()
    return mesh


def boundary_edges(params: JugglerParams, n: int = 64) -> list[dict]:
    """The 12 boundary edges: leg ``moving`` sweeps its range, the others sit at limits.

    Each entry has ``moving`` (1-based leg), ``held`` (the two fixed lengths,
    mm), ``lengths`` ``(n, 3)`` and ``points`` ``(n, 3)`` in mm.
    """
    t = np.linspace(params.l_min, params.l_max, n)
    edges = []
    for moving in range(3):
        others = [k for k in range(3) if k != moving]
        for held in product((params.l_min, params.l_max), repeat=2):
            lengths = np.empty((n, 3))
            lengths[:, moving] = t
            lengths[:, others[0]], lengths[:, others[1]] = held
            edges.append({"moving": moving + 1, "held": dict(zip((f"l{o + 1}" for o in others), held)),
                          "lengths": lengths, "points": lengths_to_position(params, lengths)})
    return edges


@dataclass(frozen=True)
class WorkspaceSummary:
    """Everything ``rebo workspace`` reports (mm, mm³)."""

    params: JugglerParams
    volume: float                 # Gauss–Legendre, converged
    quadrature_order: int
    mesh_volume: float
    mesh_resolution: int
    hull_volume: float
    bounds: np.ndarray            # [[xmin, ymin, zmin], [xmax, ymax, zmax]]
    convergence: list = field(default_factory=list)

    @property
    def mesh_relative_difference(self) -> float:
        return abs(self.mesh_volume - self.volume) / self.volume

    def as_dict(self) -> dict:
        return {
            "units": {"length": "mm", "volume": "mm^3"},
            "params": self.params.as_dict(),
            "volume_mm3": self.volume,
            "quadrature": {"rule": "Gauss-Legendre tensor", "order": self.quadrature_order,
                           "convergence": [{"order": n, "volume_mm3": v, "relative_error": e}
                                           for n, v, e in self.convergence]},
            "mesh_volume_mm3": self.mesh_volume,
            "mesh_resolution": self.mesh_resolution,
            "mesh_relative_difference": self.mesh_relative_difference,
            "convex_hull_volume_mm3": self.hull_volume,
            "bounding_box_mm": {"min": self.bounds[0].tolist(), "max": self.bounds[1].tolist(),
                                "size": (self.bounds[1] - self.bounds[0]).tolist()},
        }


def summarize(params: JugglerParams, order: int = 16, mesh_resolution: int = 32) -> WorkspaceSummary:
    """Volume (quadrature and mesh), convex-hull volume and bounding box."""
    mesh = boundary_mesh(params, mesh_resolution)
    return WorkspaceSummary(
        params=params, volume=volume_quadrature(params, order), quadrature_order=order,
        mesh_volume=float(mesh.volume), mesh_resolution=mesh_resolution,
        hull_volume=float(mesh.convex_hull.volume), bounds=np.asarray(mesh.bounds),
        convergence=volume_convergence(params))
