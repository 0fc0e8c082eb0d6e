"""PNG preview of any drawing (a crease pattern, a plate), drawn with matplotlib (no system libraries).

Arcs and circles are drawn as polylines within ``TOL.flatten`` of the true
curve; the files for machines (SVG, DXF) keep them exact."""

from __future__ import annotations

import io
from typing import Any

from .drawing import Drawing, DrawOptions, build_drawing
from .layers import Operation
from .layers import profile as get_profile

PREVIEW_COLOURS = {Operation.CUT: "#000000", Operation.MOUNTAIN: "#d62728", Operation.VALLEY: "#1f5fd6",
                   Operation.GLUE: "#ff8c00", Operation.LABEL: "#444444"}


def render_png(pattern, profile: str = "laser", options: DrawOptions | None = None,
               dpi: int = 110, **_: Any) -> bytes:
    """A readable picture of a crease pattern (or a ready Drawing, such as a plate's):
    red mountains, blue valleys, black cuts, orange glue area, grey engraving."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.collections import LineCollection
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    drawing = pattern if isinstance(pattern, Drawing) else build_drawing(pattern, get_profile(profile), options)
    scale = 8.0 / max(drawing.width, drawing.height)       # inches per mm
    legend_h = 0.35
    fig_w, fig_h = drawing.width * scale, drawing.height * scale + legend_h
    fig = Figure(figsize=(fig_w, fig_h))
    ax = fig.add_axes((0.0, legend_h / fig_h, 1.0, 1.0 - legend_h / fig_h))
    for op, colour in PREVIEW_COLOURS.items():
        segs = drawing.polylines(op)
        if segs:
            style = "dotted" if op is Operation.GLUE else "solid"
            ax.add_collection(LineCollection(segs, colors=colour, linewidths=0.8, linestyles=style))
    for t in drawing.texts:
        ax.text(t.x, t.y, t.text, fontsize=6, color=PREVIEW_COLOURS[t.op])
    ax.set_xlim(0, drawing.width)
    ax.set_ylim(0, drawing.height)
    ax.set_aspect("equal")
    ax.axis("off")
    handles = [Line2D([], [], color=PREVIEW_COLOURS[o], label=o.value) for o in
               (Operation.CUT, Operation.MOUNTAIN, Operation.VALLEY, Operation.GLUE)]
    fig.legend(handles=handles, loc="lower center", ncol=4, fontsize=7, frameon=False)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, metadata={"Software": None})
    return buf.getvalue()
