"""Labelled explanatory figures drawn from a real spec (used by the docs).

``parameter_figure`` shows where each spec parameter lives: one column of
the flat pattern (a = base_side, b = tuck, W = a + b, c, l1, h, alpha), the
developed frustum face (theta, a, a - 2c) and the side view (beta, dz).
"""

from __future__ import annotations

import io
import math

import numpy as np

from ..pattern.layout import build_pattern
from ..pattern.spec import ReboSpec

MOUNTAIN, VALLEY, CUT = "#d62728", "#1f5fd6", "#000000"


def _dim(ax, p, q, text, offset=(0, 0), colour="#333333"):
    ax.annotate("", xy=q, xytext=p, arrowprops=dict(arrowstyle="<->", color=colour, lw=0.8))
    mid = (np.asarray(p) + np.asarray(q)) / 2 + np.asarray(offset)
    ax.text(mid[0], mid[1], text, ha="center", va="center", fontsize=8, color=colour,
            bbox=dict(fc="white", ec="none", pad=0.5))


def parameter_figure(spec: ReboSpec | None = None, dpi: int = 110) -> bytes:
    """PNG bytes of the labelled parameter figure for ``spec`` (default: juggler outer)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    spec = spec or ReboSpec()
    g = spec.geometry
    pat = build_pattern(spec.replace(n_layers=1))
    xy = pat.vertices_coords
    w, f, c, l1, a = g.column_width, g.fin, g.c, g.l1, g.base_side
    fig = Figure(figsize=(13, 4.6))
    ax1, ax2, ax3 = fig.subplots(1, 3, gridspec_kw={"width_ratios": [2.2, 1.1, 0.7]})

    # 1. one column of the flat pattern: column 1 runs from x = W to 2W
    x0, x1 = w - c - 1.5, 2 * w + f + 1.5
    for (i, j), asg in zip(pat.edges_vertices, pat.edges_assignment):
        p, q = xy[i], xy[j]
        if max(p[0], q[0]) < x0 or min(p[0], q[0]) > x1:
            continue
        p, q = np.clip(p, [x0, -1], [x1, 1e9]), np.clip(q, [x0, -1], [x1, 1e9])
        colour = {"M": MOUNTAIN, "V": VALLEY}.get(asg, CUT)
        ax1.plot([p[0], q[0]], [p[1], q[1]], color=colour, lw=1.2)
    top = 2 * l1
    _dim(ax1, (w, -3), (2 * w, -3), f"W = a + b = {w:g}")
    _dim(ax1, (w + 2 * f, top + 3), (2 * w, top + 3), f"a = base_side = {a:g}")
    _dim(ax1, (w, top + 7), (w + 2 * f, top + 7), f"b = tuck = {spec.tuck:g}", (0, 1.8))
    _dim(ax1, (2 * w - c, l1 + 2.0), (2 * w, l1 + 2.0), f"c = {c:.2f}", (0, 1.6))
    _dim(ax1, (2 * w + f + 2, 0), (2 * w + f + 2, l1), f"l1 = {l1:.2f}", (3.2, 0))
    _dim(ax1, (w - c - 3, 0), (w - c - 3, top), f"h = {top:.2f}", (-3.4, 0))
    arc = np.linspace(np.pi - g.alpha, np.pi, 20)
    ax1.plot(2 * w + 5 * np.cos(arc), 5 * np.sin(arc), color="#333", lw=0.7)
    ax1.text(2 * w - 7.5, 1.2, "α", fontsize=10)
    ax1.text(w + f / 2, l1 / 2, "fin", rotation=90, fontsize=7, ha="center", va="center", color="#555")
    ax1.text(1.5 * w + f, l1 / 2, "panel (face k)", fontsize=7, ha="center", color="#555")
    ax1.set_xlim(w - c - 9, 2 * w + f + 9)
    ax1.set_ylim(-6, top + 10)
    ax1.set_title("one column of the flat pattern (printed side up)", fontsize=9)

    # 2. the developed face of one half-layer: an isosceles trapezoid with apex angle theta
    small = a - 2 * g.c_exact
    trap = np.array([[0, 0], [a, 0], [a - g.c_exact, l1], [g.c_exact, l1], [0, 0]])
    ax2.fill(trap[:, 0], trap[:, 1], color="#eef3fb", ec="#333", lw=1)
    ext = 1.8      # legs extended toward their apex, where they meet at theta
    ax2.plot([g.c_exact, g.c_exact * ext], [l1, l1 * ext], color="#999", lw=0.7, ls="--")
    ax2.plot([a - g.c_exact, a - g.c_exact * ext], [l1, l1 * ext], color="#999", lw=0.7, ls="--")
    ax2.text(a / 2, l1 * ext, "legs meet at θ ↑", ha="center", fontsize=8, color="#555")
    _dim(ax2, (0, -1.5), (a, -1.5), f"a = {a:g}")
    _dim(ax2, (g.c_exact, l1 + 1.5), (a - g.c_exact, l1 + 1.5), f"a − 2c = {small:.2f}")
    ax2.set_xlim(-3, a + 3)
    ax2.set_ylim(-4, l1 * 2)
    ax2.set_title(f"developed face: θ = {math.degrees(g.theta):.2f}°, α = (180° − θ)/2", fontsize=9)

    # 3. side view of one layer: the cone angle beta between base and side
    dz, run = spec.layer_height, spec.layer_height / 2 / math.tan(g.beta)
    prof = np.array([[0, 0], [-run, dz / 2], [0, dz]])
    ax3.plot(prof[:, 0], prof[:, 1], color="#333", lw=1.5)
    ax3.plot([-run - 2, 3], [0, 0], color="#aaa", lw=0.7)
    ax3.text(-1.6 - 0.5 * run * 0.3, 0.7, "β", fontsize=10)
    _dim(ax3, (1.5, 0), (1.5, dz), f"Δz = {dz:g}", (1.8, 0))
    ax3.set_xlim(-run - 3, 7)
    ax3.set_ylim(-1, dz + 1)
    ax3.set_title(f"side view: β = {spec.cone_angle:g}°, l1 = Δz/(2 sin β)", fontsize=9)
    for ax in (ax1, ax2, ax3):
        ax.set_aspect("equal")
        ax.axis("off")
    fig.suptitle("REBO parameters (reading B: a = base_side, b = tuck); mm, degrees", fontsize=10)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight", metadata={"Software": None})
    return buf.getvalue()
