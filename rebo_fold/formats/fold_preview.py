"""Headless PNG previews of the folded rest state (matplotlib, Agg backend).

Views: isometric, side, top, a cut-away (the half of the spring on the
viewer's side removed, so nested layers show as two walls) and the exact
horizontal sections at a layer boundary and at a waist (the rows of the
pattern, where the nesting clearance is decided).  Each layer has its own
face colour; creases are drawn in a colour per crease class.  Nothing here
writes files: ``render_png`` returns bytes.
"""

from __future__ import annotations

import io
from typing import Any

import numpy as np

from ..pattern.layout import CLASSES

LAYER_FACE = {"outer": "#f4a582", "single": "#f4a582", "inner": "#92c5de"}
CLASS_COLOURS = {
    "outline": "#000000", "layer": "#b2182b", "layer_fin": "#ef8a62", "waist_long": "#2166ac",
    "waist_short": "#67a9cf", "diagonal": "#1b7837", "fin_fold": "#762a83", "tab_hinge": "#8c510a",
    "tab_layer": "#bf812d", "tab_waist": "#dfc27d",
}
VIEWS: dict[str, tuple[float, float] | None] = {  # name: (elevation, azimuth) in degrees
    "isometric": (25.0, -60.0),
    "side": (0.0, -90.0),
    "top": (90.0, -90.0),
    "cut-away": (20.0, -90.0),
    "sections": None,            # 2D plot of the boundary and waist sections
}


def _draw(ax, layers, view: str, alpha: float) -> None:
    from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection

    angles = VIEWS[view]
    assert angles is not None, f"{view} is not a 3D view"
    elev, azim = angles
    ax.view_init(elev=elev, azim=azim)
    toward = np.array([np.cos(np.radians(azim)), np.sin(np.radians(azim)), 0.0])
    # painter's order by layer: outer last (it hides the inner) except in the cut-away
    order = layers if view == "cut-away" else layers[::-1]
    for layer in order:
        x = layer.coords3d
        faces = [x[list(f)] for f in layer.pattern.faces_vertices]
        keep = np.ones(len(faces), dtype=bool)
        if view == "cut-away":      # drop faces on the viewer's side of the axis
            keep = np.asarray([f.mean(axis=0) @ toward < 0 for f in faces])
        # limits are set below, from the mesh: no autoscaling (on an empty data box it overflows)
        ax.add_collection3d(Poly3DCollection([f for f, k in zip(faces, keep) if k], alpha=alpha,
                                             facecolor=LAYER_FACE.get(layer.part, "#cccccc"),
                                             edgecolor="none"), autolim=False)
        e = layer.pattern.edges_vertices
        seg = x[e]
        if view == "cut-away":
            seg_keep = seg.mean(axis=1) @ toward < 0
        else:
            seg_keep = np.ones(len(e), dtype=bool)
        for ci, name in enumerate(CLASSES):
            sel = (layer.pattern.edges_class == ci) & seg_keep
            if sel.any():
                ax.add_collection3d(Line3DCollection(seg[sel], colors=CLASS_COLOURS[name], linewidths=0.6),
                                    autolim=False)
    pts = np.concatenate([layer.coords3d for layer in layers])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    mid, half = (lo + hi) / 2, (hi - lo) / 2
    for setter, m, h in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), mid, half):
        setter(m - h, m + h)
    ax.set_box_aspect(tuple(hi - lo), zoom=1.0)      # true proportions
    ax.set_title(view, fontsize=9)
    ax.set_axis_off()


def _sections(ax, layers) -> None:
    """The pattern rows 0 (layer boundary) and 1 (waist) of each layer, in slot order."""
    for layer in layers:
        colour = LAYER_FACE.get(layer.part, "#cccccc")
        rows, slots = layer.pattern.vertices_rows, layer.pattern.vertices_slots
        for row, style in ((0, "-"), (1, "--")):
            sel = np.flatnonzero(rows == row)
            sel = sel[np.argsort(slots[sel], kind="stable")]
            xy = layer.coords3d[sel, :2]
            ax.plot(xy[:, 0], xy[:, 1], style, color=colour, lw=1.4,
                    label=f"{layer.part} {'boundary' if row == 0 else 'waist'}")
    ax.set_aspect("equal")
    ax.set_title("sections (mm)", fontsize=9)
    ax.tick_params(labelsize=6)
    ax.legend(fontsize=6, loc="upper right", frameon=False)


def render_png(folded: Any, views: tuple[str, ...] = tuple(VIEWS), dpi: int = 110, size: float = 3.2,
               alpha: float = 0.55, title: str | None = None) -> bytes:
    """PNG bytes of ``folded`` (a FoldedRebo or FoldedDouble) in the named views."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    from matplotlib.artist import Artist
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    unknown = [v for v in views if v not in VIEWS]
    if unknown:
        raise ValueError(f"unknown view {unknown[0]!r}; known: {', '.join(VIEWS)}")
    layers = folded.layers
    fig = Figure(figsize=(size * len(views), size + 0.9), dpi=dpi)
    for i, view in enumerate(views):
        if view == "sections":
            _sections(fig.add_subplot(1, len(views), i + 1), layers)
            continue
        ax = fig.add_subplot(1, len(views), i + 1, projection="3d", computed_zorder=False)
        _draw(ax, layers, view, alpha)
    used = sorted({CLASSES[c] for layer in layers for c in np.unique(layer.pattern.edges_class)},
                  key=CLASSES.index)
    handles: list[Artist] = [Patch(facecolor=LAYER_FACE.get(l.part, "#cccccc"), label=f"{l.part} layer")
                             for l in layers]
    handles += [Line2D([], [], color=CLASS_COLOURS[c], label=c) for c in used]
    fig.legend(handles=handles, loc="lower center", ncol=min(len(handles), 7), fontsize=7, frameon=False)
    spec = layers[0].spec
    fig.subplots_adjust(left=0.02, right=0.98, bottom=0.16, top=0.88, wspace=0.05)
    fig.suptitle(title or f"{folded.part}: n={spec.n_sides}, {spec.n_layers} layers, "
                 f"rest length {spec.geometry.rest_length:g} mm", fontsize=10)
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return buf.getvalue()
