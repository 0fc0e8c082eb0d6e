"""PNG picture of a sheet (for the docs and a quick look), in the preview colours."""

from __future__ import annotations

from ..formats.drawing import Drawing


def sheet_png(drawing: Drawing, width_px: int = 1200) -> bytes:
    """The sheet on white: black cuts, red mountains, blue valleys, orange glue area, grey sheet edge."""
    from matplotlib.patches import Rectangle

    from ..formats.png import PREVIEW_COLOURS
    from .pdf import RC, _mm_axes, _mpl, draw_drawing, figure_png

    matplotlib, Figure = _mpl()
    W, H = drawing.width, drawing.height
    dpi = max(30, int(width_px / (W / 25.4)))
    with matplotlib.rc_context(RC):
        fig = Figure(figsize=(W / 25.4, H / 25.4))
        ax = _mm_axes(fig, (0, 0, W, H), W, H, (0, 0, W, H))
        ax.add_patch(Rectangle((0.5, 0.5), W - 1.0, H - 1.0, fill=False, edgecolor="0.5", linewidth=2.0))
        # hairlines would vanish at screen resolution: draw about 1.2 px wide
        draw_drawing(ax, drawing, colours=PREVIEW_COLOURS, width_scale=1.2 * 72 / dpi / (0.2 * 72 / 25.4))
    return figure_png(fig, dpi=dpi)
