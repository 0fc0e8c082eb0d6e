"""Pictures of a study, drawn from its table: K against each swept parameter, and a heat map of K
over two parameters when the study is a grid of two."""

from __future__ import annotations

import io
from collections.abc import Sequence
from typing import Any


def _figure(width: float = 6.4, height: float = 4.2) -> Any:
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), dpi=120)


def _wrapped(title: str) -> str:
    import textwrap

    return textwrap.fill(title, 72)


def _png(fig: Any) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    return buf.getvalue()


def k_against(table: Any, name: str, title: str) -> bytes:
    """K (N/m) of every feasible design against ``name``; refused designs as crosses on the axis."""
    rows = table.to_pylist()
    fig = _figure()
    ax = fig.add_subplot()
    ok = [r for r in rows if r["feasible"] and isinstance(r[name], (int, float))]
    bad = [r for r in rows if not r["feasible"] and isinstance(r[name], (int, float))]
    ax.plot([r[name] for r in ok], [r["stiffness_N_per_m"] for r in ok], "o", ms=4, label="solved")
    if bad:
        ax.plot([r[name] for r in bad], [0.0] * len(bad), "x", color="tab:red", label="refused (see the table)")
    ax.set_xlabel(name)
    ax.set_ylabel("K (N/m)")
    ax.set_title(_wrapped(title), fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return _png(fig)


def heat_map(table: Any, x: str, y: str, title: str) -> bytes:
    """K over a grid of two parameters (blank where a design was refused)."""
    import numpy as np

    rows = table.to_pylist()
    xs = sorted({r[x] for r in rows})
    ys = sorted({r[y] for r in rows})
    grid = np.full((len(ys), len(xs)), np.nan)
    for r in rows:
        if r["feasible"]:
            grid[ys.index(r[y]), xs.index(r[x])] = r["stiffness_N_per_m"]
    fig = _figure(6.4, 4.8)
    ax = fig.add_subplot()
    image = ax.imshow(np.ma.masked_invalid(grid), origin="lower", aspect="auto", cmap="viridis")
    ax.set_xticks(range(len(xs)), [f"{v:g}" if isinstance(v, (int, float)) else str(v) for v in xs], fontsize=7)
    ax.set_yticks(range(len(ys)), [f"{v:g}" if isinstance(v, (int, float)) else str(v) for v in ys], fontsize=7)
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    ax.set_title(_wrapped(title), fontsize=9)
    fig.colorbar(image, ax=ax, label="K (N/m)")
    fig.tight_layout()
    return _png(fig)


def sweep_pictures(table: Any, axes: Sequence[str], grid: bool, title: str) -> dict[str, bytes]:
    """File name -> PNG: one K plot per numeric swept parameter, and a heat map for a grid of two."""
    out = {}
    rows = table.to_pylist()
    for name in axes:
        if any(isinstance(r[name], (int, float)) for r in rows):
            out[f"k_vs_{name.replace('.', '_')}.png"] = k_against(table, name, title)
    if grid and len(axes) == 2:
        out["k_heatmap.png"] = heat_map(table, axes[0], axes[1], title)
    return out
