"""The assembled juggler as a glTF scene (GLB) and a shaded picture (PNG)."""

from __future__ import annotations

import io

import numpy as np

from ..assembly.preview import COLOURS, Part
from ..tolerances import TOL


def glb_bytes(parts: list[Part]) -> bytes:
    """A glTF binary scene: metres, +Y up, one node per part named after it."""
    from .mesh3d import glb_scene

    return glb_scene([(part.name, part.mesh, COLOURS[part.kind]) for part in parts])


def preview_png(parts: list[Part], title: str = "REBO juggler at rest", dpi: int = 110) -> bytes:
    """A shaded 3D picture of the assembly (matplotlib Agg)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    fig = Figure(figsize=(7.5, 7.0))
    ax = fig.add_subplot(projection="3d")
    light = np.array([0.4, -0.5, 0.8]) / np.linalg.norm([0.4, -0.5, 0.8])
    lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
    for part in parts:
        m = part.mesh
        tri = m.vertices[m.faces]
        n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), TOL.tiny)
        shade = 0.45 + 0.55 * np.abs(n @ light)
        base = np.asarray(COLOURS[part.kind][:3]) / 255.0
        alpha = COLOURS[part.kind][3] / 255.0
        colours = np.column_stack([np.clip(base * shade[:, None], 0, 1), np.full(len(tri), alpha)])
        ax.add_collection3d(Poly3DCollection(tri, facecolors=colours, edgecolors="none"), autolim=False)
        lo, hi = np.minimum(lo, m.bounds[0]), np.maximum(hi, m.bounds[1])
    centre, half = (lo + hi) / 2.0, (hi - lo).max() / 2.0
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=18, azim=-60)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_zlabel("z (mm)")
    ax.set_title(title)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, metadata={"Software": None})
    return buf.getvalue()
