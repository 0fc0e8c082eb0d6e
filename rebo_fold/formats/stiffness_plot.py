"""The force-stroke plot of one or more springs (PNG bytes, matplotlib Agg)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from ..stiffness.curve import ForceStrokeCurve


def plot_png(curves: Sequence[tuple[str, ForceStrokeCurve]], *, title: str = "REBO force-stroke",
             dpi: int = 120, paths: Sequence[tuple[str, Any, Any]] = ()) -> bytes:
    """A PNG of one or more force-stroke curves with their regions marked; ``paths`` adds computed
    force-stroke paths (label, strokes mm, forces N), e.g. the physics model's nonlinear solve."""
    import io
    import textwrap

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=dpi)
    top = 0.0
    for label, c in curves:
        x, f = c.sample()
        line, = ax.plot(x, f, label=f"{label}: K = {c.stiffness:.0f} N/m")
        ax.axvline(c.usable_stroke, color=line.get_color(), ls="--", lw=0.8)
        top = max(top, 2.5 * float(c.force(c.usable_stroke)))
    for label, strokes, forces in paths:
        ax.plot(strokes, forces, "k-", lw=1.4, label=label)
        top = max(top, 1.2 * float(max(forces)))
    first = curves[0][1]
    ax.axvspan(0, first.usable_stroke, color="tab:green", alpha=0.08, lw=0)
    ax.axvspan(first.usable_stroke, first.solid_stroke, color="tab:orange", alpha=0.12, lw=0)
    ax.axvspan(first.solid_stroke, first.solid_stroke * 1.02, color="tab:red", alpha=0.15, lw=0)
    ax.text(first.usable_stroke * 0.5, top * 0.6, "Hookean", ha="center", fontsize=8)
    ax.text(first.solid_stroke, top * 0.6, "lock-up / solid ", ha="right", fontsize=8)
    ax.set_ylim(0, top)
    ax.set_xlim(0, first.solid_stroke * 1.02)
    ax.set_xlabel("stroke (mm)")
    ax.set_ylabel("force (N)")
    # a model's name and discretisation can be long: wrap them to the figure's width
    ax.set_title("\n".join(textwrap.fill(line, 84) for line in title.splitlines()), fontsize=9)
    ax.legend(fontsize=8, loc="upper left")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    plt.close(fig)
    return buf.getvalue()
