"""True-size and tiled PDFs of a sheet, drawn with matplotlib's PDF backend.

A figure of W x H mm is W/25.4 x H/25.4 inches with one axes spanning it and
limits in mm, so one data unit is one printed millimetre.  Lines use the
``print`` profile (solid cut, dash-dot mountain, dashed valley, dotted glue)
so the pages read in black and white; dash lengths are in mm, not scaled by
line width.  PDF metadata is fixed (no creation date, a fixed producer) and
nothing random is written, so the same sheet always gives the same bytes.
"""

from __future__ import annotations

import functools
import io
from collections.abc import Iterable
from typing import Any

import numpy as np

from ..formats.drawing import Drawing
from ..formats.layers import CUT_ORDER, PROFILES, Operation
from ..version import __version__
from .tiles import Tile, alignment_marks, tile_grid

PT = 72.0 / 25.4            # points per mm
INK = PROFILES["print"]
METADATA = {"Creator": "rebo_fold", "Producer": f"rebo_fold {__version__} (matplotlib)", "CreationDate": None}
RC = {"lines.scale_dashes": False, "path.simplify": False, "pdf.compression": 6, "font.family": "DejaVu Sans",
      "svg.hashsalt": "rebo_fold"}
LEGEND = ((Operation.CUT, "cut"), (Operation.MOUNTAIN, "mountain"), (Operation.VALLEY, "valley"),
          (Operation.GLUE, "glue area"))


def _mpl():
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    return matplotlib, Figure


def _linestyle(op: Operation):
    style = INK.styles[op]
    if not style.dasharray:
        return "solid"
    return (0.0, tuple(float(v) * PT for v in style.dasharray.split()))


def draw_drawing(ax, drawing: Drawing, region: tuple[float, float, float, float] | None = None,
                 colours: dict[Operation, str] | None = None, width_scale: float = 1.0) -> None:
    """Every path, circle and text of ``drawing`` in print style (or in ``colours``, solid but for
    glue); ``region`` skips what lies wholly outside it."""
    from matplotlib.collections import LineCollection

    def outside(lo, hi) -> bool:
        return region is not None and (hi[0] < region[0] or lo[0] > region[2] or hi[1] < region[1]
                                       or lo[1] > region[3])

    for op in CUT_ORDER:
        segs = [pts for pts in drawing.polylines(op) if not outside(pts.min(axis=0), pts.max(axis=0))]
        if segs:
            style = INK.styles[op]
            colour = colours[op] if colours else style.colour
            dash = _linestyle(op) if (not colours or op is Operation.GLUE) else "solid"
            ax.add_collection(LineCollection(segs, colors=colour, linewidths=style.width * PT * width_scale,
                                             linestyles=[dash], capstyle="butt"))
    for t in drawing.texts:
        if outside(*t.bounds()):
            continue
        ax.text(t.x, t.y, t.text, fontsize=_fitted_size(t.text, t.height, t.width) * PT, clip_on=True,
                color=colours[t.op] if colours else INK.styles[t.op].colour)


@functools.lru_cache(maxsize=4096)
def _fitted_size(text: str, height: float, width: float | None) -> float:
    """The text height (mm) at which ``text`` in the PDFs' font is no longer than ``width``
    (matplotlib cannot squeeze glyphs as SVG's textLength and DXF's FIT do, so it shrinks)."""
    if width is None:
        return height
    from matplotlib.font_manager import FontProperties
    from matplotlib.textpath import TextPath

    font = FontProperties(family=str(RC["font.family"]))
    natural = TextPath((0, 0), text, size=height, prop=font).get_extents().width
    return height if natural <= width else height * width / natural


def _mm_axes(fig, box: tuple[float, float, float, float], page_w: float, page_h: float,
             lims: tuple[float, float, float, float]):
    """Axes at ``box`` (page mm: x0, y0, x1, y1) showing ``lims`` (x0, y0, x1, y1) at 1:1."""
    ax = fig.add_axes((box[0] / page_w, box[1] / page_h, (box[2] - box[0]) / page_w, (box[3] - box[1]) / page_h))
    ax.set_xlim(lims[0], lims[2])
    ax.set_ylim(lims[1], lims[3])
    ax.set_axis_off()
    return ax


def scale_bar(ax, x_right: float, y: float, length: float = 100.0, height: float = 1.5,
              text_height: float = 2.0) -> None:
    """A bar of ``length`` mm in 10 mm black/white blocks, right end at ``x_right``."""
    from matplotlib.patches import Rectangle

    x0 = x_right - length
    for i in range(round(length / 10.0)):
        ax.add_patch(Rectangle((x0 + 10 * i, y), 10.0, height, facecolor="black" if i % 2 == 0 else "white",
                               edgecolor="black", linewidth=0.15 * PT))
    fs = text_height * PT
    ax.text(x0, y + height + 0.6, "0", fontsize=fs, ha="left", va="bottom")
    ax.text(x_right, y + height + 0.6, f"{length:g} mm", fontsize=fs, ha="right", va="bottom")
    ax.text(x0 - 2.0, y, "at 100 % this bar is", fontsize=fs, ha="right", va="bottom")


def legend(ax, x: float, y: float, text_height: float = 2.0) -> float:
    """Line samples with names, from ``x`` along the baseline ``y``; returns the end x."""
    fs = text_height * PT
    for op, name in LEGEND:
        style = INK.styles[op]
        ax.plot([x, x + 8.0], [y + 0.35 * text_height] * 2, color=style.colour, linewidth=style.width * PT,
                linestyle=_linestyle(op), solid_capstyle="butt", dash_capstyle="butt")
        ax.text(x + 9.5, y, name, fontsize=fs, va="bottom")
        x += 11.0 + 0.6 * text_height * len(name) + 3.0
    ax.text(x, y, "(seen from the printed side = outside of the tube)", fontsize=fs, va="bottom")
    return x


def true_size_figure(drawing: Drawing, margin: float):
    """One page exactly the sheet's size, with a scale bar and a legend in the bottom margin."""
    matplotlib, Figure = _mpl()
    W, H = drawing.width, drawing.height
    with matplotlib.rc_context(RC):
        fig = Figure(figsize=(W / 25.4, H / 25.4))
        ax = _mm_axes(fig, (0, 0, W, H), W, H, (0, 0, W, H))
        draw_drawing(ax, drawing)
        th = min(2.0, 0.22 * margin)
        bar_h = min(1.5, 0.15 * margin)
        length = 100.0 if W >= 250 else 50.0
        scale_bar(ax, W - margin, 0.2 * margin, length, bar_h, th)
        if W >= 400:
            legend(ax, margin, 0.2 * margin, th)
    return fig


def tile_figure(drawing: Drawing, tile: Tile, tiles: list[Tile], overlap: float, sheet_name: str):
    """One printer page: its region of the sheet at 1:1, crop marks, registration marks, page coordinates."""
    matplotlib, Figure = _mpl()
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Rectangle

    pw, ph, m = tile.page.width, tile.page.height, tile.margin
    cw, ch = tile.x1 - tile.x0, tile.y1 - tile.y0
    with matplotlib.rc_context(RC):
        fig = Figure(figsize=(pw / 25.4, ph / 25.4))
        page = _mm_axes(fig, (0, 0, pw, ph), pw, ph, (0, 0, pw, ph))
        ax = _mm_axes(fig, (m, m, m + cw, m + ch), pw, ph, (tile.x0, tile.y0, tile.x1, tile.y1))
        hair = 0.15 * PT
        ax.add_patch(Rectangle((0, 0), drawing.width, drawing.height, fill=False, edgecolor="0.6",
                               linewidth=hair, linestyle=(0, (1.0 * PT, 1.0 * PT))))
        draw_drawing(ax, drawing, (tile.x0, tile.y0, tile.x1, tile.y1))
        # overlap strips: where this page is laid under its neighbour
        grey = dict(color="0.55", linewidth=hair, linestyle=(0, (2.0 * PT, 1.5 * PT)))
        if tile.col > 0:
            ax.axvline(tile.x0 + overlap, **grey)
        if tile.col < tile.cols - 1:
            ax.axvline(tile.x1 - overlap, **grey)
        if tile.row > 0:
            ax.axhline(tile.y1 - overlap, **grey)
        if tile.row < tile.rows - 1:
            ax.axhline(tile.y0 + overlap, **grey)
        marks = alignment_marks(tiles, overlap)
        pad = 5.0
        near = marks[(marks[:, 0] > tile.x0 - pad) & (marks[:, 0] < tile.x1 + pad) &
                     (marks[:, 1] > tile.y0 - pad) & (marks[:, 1] < tile.y1 + pad)] if len(marks) else marks
        ring = 2.5 * np.column_stack([np.cos(np.linspace(0, 2 * np.pi, 49)), np.sin(np.linspace(0, 2 * np.pi, 49))])
        segs = [ring + m for m in near] + [np.array([m - (4, 0), m + (4, 0)]) for m in near] + \
            [np.array([m - (0, 4), m + (0, 4)]) for m in near]
        if segs:
            ax.add_collection(LineCollection(segs, colors="black", linewidths=0.2 * PT))
        # crop marks at the corners of the printed region, outside it
        crop = []
        for cx, sx in ((m, -1), (m + cw, 1)):
            for cy, sy in ((m, -1), (m + ch, 1)):
                crop += [[(cx + sx * 1.0, cy), (cx + sx * 6.0, cy)], [(cx, cy + sy * 1.0), (cx, cy + sy * 6.0)]]
        page.add_collection(LineCollection(crop, colors="black", linewidths=0.2 * PT))
        _rulers(page, tile, m)
        fs = 2.2 * PT
        page.text(m + 8, ph - m + 5.0, f"{sheet_name} | page {tile.name} (column {tile.name.rstrip('0123456789')} "
                  f"of {tile.cols}, row {tile.row + 1} of {tile.rows}) | {tile.number} of {len(tiles)}",
                  fontsize=fs, va="bottom")
        page.text(m + 8, ph - m + 1.5, f"sheet x {tile.x0:.1f} to {tile.x1:.1f} mm, y {tile.y0:.1f} to "
                  f"{tile.y1:.1f} mm | overlap {overlap:g} mm: lay the next page over the dashed line and "
                  "match the circled crosses | print at 100 % (actual size)", fontsize=0.8 * fs, va="bottom")
        scale_bar(page, pw - m, 3.0, 50.0, 1.2, 1.8)
        _minimap(page, tile, m + 2, 2.5)
    return fig


TICK_SLACK = 1e-9         # mm: a tick that falls exactly on a tile's edge (or a 50 mm mark) still counts


def _rulers(page, tile: Tile, m: float) -> None:
    """Ticks every 10 mm of sheet coordinate along the left and bottom edges of the printed region."""
    from matplotlib.collections import LineCollection

    segs = []
    fs = 1.6 * PT
    for v in np.arange(np.ceil(tile.x0 / 10) * 10, tile.x1 + TICK_SLACK, 10.0):
        px = m + v - tile.x0
        big = abs(v % 50) < TICK_SLACK
        segs.append([(px, m - (3.0 if big else 1.5)), (px, m - 0.5)])
        if big:
            page.text(px, m - 3.3, f"{v:g}", fontsize=fs, ha="center", va="top")
    for v in np.arange(np.ceil(tile.y0 / 10) * 10, tile.y1 + TICK_SLACK, 10.0):
        py = m + v - tile.y0
        big = abs(v % 50) < TICK_SLACK
        segs.append([(m - (3.0 if big else 1.5), py), (m - 0.5, py)])
        if big:
            page.text(m - 3.5, py, f"{v:g}", fontsize=fs, ha="right", va="center")
    page.add_collection(LineCollection(segs, colors="black", linewidths=0.15 * PT))


def _minimap(page, tile: Tile, x: float, y: float, cell: float = 3.0) -> None:
    """A small grid of all pages with this one filled in (one grid artist: a page costs the same
    whatever the number of pages)."""
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Rectangle

    h = cell * 0.6
    x1, y1 = x + tile.cols * cell, y + tile.rows * h
    segs = [[(x + c * cell, y), (x + c * cell, y1)] for c in range(tile.cols + 1)] + \
        [[(x, y + r * h), (x1, y + r * h)] for r in range(tile.rows + 1)]
    page.add_patch(Rectangle((x + tile.col * cell, y + (tile.rows - 1 - tile.row) * h), cell, h,
                             facecolor="black", edgecolor="none"))
    page.add_collection(LineCollection(segs, colors="black", linewidths=0.1 * PT))


def figures_to_pdf(figures: Iterable) -> bytes:
    matplotlib, _ = _mpl()
    from matplotlib.backends.backend_pdf import PdfPages

    buf = io.BytesIO()
    with matplotlib.rc_context(RC), PdfPages(buf, metadata=METADATA) as pdf:
        for fig in figures:
            pdf.savefig(fig)
    return buf.getvalue()


def true_size_pdf(drawing: Drawing, margin: float) -> bytes:
    return figures_to_pdf([true_size_figure(drawing, margin)])


def tiled_pdf(drawing: Drawing, paper: Any, overlap: float, printer_margin: float,
              sheet_name: str) -> tuple[bytes, list[Tile]]:
    tiles = tile_grid(drawing.width, drawing.height, paper, overlap, printer_margin)
    figs = (tile_figure(drawing, t, tiles, overlap, sheet_name) for t in tiles)
    return figures_to_pdf(figs), tiles


def figure_png(fig, dpi: int = 100) -> bytes:
    matplotlib, _ = _mpl()
    buf = io.BytesIO()
    with matplotlib.rc_context(RC):
        fig.savefig(buf, format="png", dpi=dpi, metadata={"Software": None})
    return buf.getvalue()
