"""PNG figures of the juggler (matplotlib, Agg backend, returned as bytes).

Every function returns the PNG's bytes so callers can write them atomically
(``OutputSet`` or ``atomic_write``).  Default 100 dpi keeps files small.
"""

from __future__ import annotations

import io

import numpy as np

LEG_COLOURS = ("#d62728", "#1f77b4", "#2ca02c")


def _figure(width: float, height: float):
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height))


def _png(fig, dpi: int) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, metadata={"Software": None})
    return buf.getvalue()


def workspace_png(params, edges, mesh=None, paths=(), title: str | None = None, dpi: int = 100) -> bytes:
    """3D view and top view: the 12 boundary edges (coloured by the moving leg), surface, optional paths."""
    fig = _figure(10.0, 4.8)
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    top = fig.add_subplot(1, 2, 2)
    if mesh is not None:
        ax.plot_trisurf(mesh.vertices[:, 0], mesh.vertices[:, 1], mesh.vertices[:, 2], triangles=mesh.faces,
                        color="#9ecae1", alpha=0.15, linewidth=0)
        from scipy.spatial import ConvexHull

        xy = mesh.vertices[:, :2]
        hull = xy[ConvexHull(xy).vertices]          # shade of the footprint (its outline is the edges)
        top.fill(hull[:, 0], hull[:, 1], color="#deebf7", zorder=0)
    seen = set()
    for e in edges:
        leg = e["moving"]
        label = f"l{leg} sweeps, others held" if leg not in seen else None
        seen.add(leg)
        p = e["points"]
        ax.plot(p[:, 0], p[:, 1], p[:, 2], color=LEG_COLOURS[leg - 1], lw=1.6, label=label)
        top.plot(p[:, 0], p[:, 1], color=LEG_COLOURS[leg - 1], lw=1.4)
    for name, pts in paths:
        ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], color="k", lw=1.2, ls="--", label=name)
        top.plot(pts[:, 0], pts[:, 1], color="k", lw=1.0, ls="--")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_zlabel("z (mm)")
    if mesh is not None:
        ax.set_box_aspect(tuple(np.ptp(mesh.vertices, axis=0)))
    ax.view_init(elev=18, azim=-35)
    ax.legend(loc="upper left", fontsize=7, frameon=False)
    top.set_aspect("equal")
    top.set_xlabel("x (mm)")
    top.set_ylabel("y (mm)")
    top.set_title("top view: threefold symmetric (leg 1 on +x, legs 120° apart)", fontsize=9)
    fig.suptitle(title or f"Workspace: image of [{params.l_min:g}, {params.l_max:g}]³ mm, d = {params.d:g} mm",
                 fontsize=9)
    fig.subplots_adjust(left=0.02, right=0.97, wspace=0.3)
    return _png(fig, dpi)


def tracking_png(traj, measured_t=None, measured_points=None, dpi: int = 100) -> bytes:
    """Commanded path in its plane (and a measurement if given), plus the motor angles over time."""
    from ..assembly.trajectory import PLANES

    fig = _figure(9.0, 3.8)
    ax1, ax2 = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    a, b = PLANES.get(traj.plane or "horizontal", (0, 1))
    names = "xyz"
    ax1.plot(traj.points[:, a], traj.points[:, b], "k-", lw=1.2, label="commanded")
    if measured_points is not None:
        mp = np.asarray(measured_points)
        ax1.plot(mp[:, a], mp[:, b], ".", color="#d62728", ms=2.5, label="measured")
    ax1.set_aspect("equal", adjustable="datalim")
    ax1.set_xlabel(f"{names[a]} (mm)")
    ax1.set_ylabel(f"{names[b]} (mm)")
    ax1.legend(fontsize=7, frameon=False)
    ax1.set_title(f"{traj.kind}" + (f", r = {traj.radius:g} mm, {traj.plane}" if traj.radius else ""), fontsize=9)
    for k, style in zip(range(3), ("-", "-", "--")):    # dashed 3 stays visible when it equals 2
        ax2.plot(traj.t, traj.motor_angles[:, k], style, color=LEG_COLOURS[k], label=f"motor {k + 1}")
    lo, _ = traj.params.motor_angle_range
    ax2.axhline(lo, color="0.5", ls=":", lw=1, label="l_min limit")
    ax2.axhline(0.0, color="0.5", ls="--", lw=1, label="l_max (rest)")
    ax2.set_xlabel("t (s)")
    ax2.set_ylabel("motor angle (deg)")
    ax2.set_ylim(lo * 1.08, -0.25 * lo)          # room for the legend above the rest line
    ax2.legend(fontsize=7, frameon=False, ncol=3, loc="upper center")
    fig.tight_layout()
    return _png(fig, dpi)


def _transient(ax, runs, fixed_apex):
    for run in runs:
        ax.plot(np.arange(len(run.apexes)), run.apexes, ".-", lw=1, ms=3)
    if fixed_apex is not None:
        ax.axhline(fixed_apex, color="k", ls="--", lw=1, label=f"fixed point {fixed_apex:.1f} mm")
        ax.legend(fontsize=7, frameon=False)
    ax.set_xlabel("bounce k")
    ax.set_ylabel("apex height (mm above paddle rest)")


def _return_map(ax, heights, next_heights, fp, cobweb=None):
    ax.plot(heights, next_heights, "b-", lw=1.5, label="return map P(h)")
    ax.plot(heights, heights, color="0.4", ls="--", lw=1, label="diagonal")
    if cobweb is not None and len(cobweb) > 1:
        xs, ys = [cobweb[0]], [cobweb[0]]
        for h0, h1 in zip(cobweb[:-1], cobweb[1:]):
            xs += [h0, h1]
            ys += [h1, h1]
        ax.plot(xs, ys, color="#ff7f0e", lw=0.8, label="cobweb")
    if fp is not None:
        state = "stable" if fp.stable else "unstable"
        ax.plot([fp.apex], [fp.apex], "ko", ms=5, label=f"h* = {fp.apex:.1f} mm, slope {fp.slope:.2f} ({state})")
    ax.set_xlabel("apex h_k (mm)")
    ax.set_ylabel("apex h_k+1 (mm)")
    ax.legend(fontsize=7, frameon=False)


def transient_png(runs, fixed_apex=None, title: str = "", dpi: int = 100) -> bytes:
    fig = _figure(5.5, 3.8)
    ax = fig.add_subplot()
    _transient(ax, runs, fixed_apex)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    return _png(fig, dpi)


def return_map_png(heights, next_heights, fp=None, cobweb=None, title: str = "", dpi: int = 100) -> bytes:
    fig = _figure(5.0, 4.2)
    ax = fig.add_subplot()
    _return_map(ax, heights, next_heights, fp, cobweb)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    return _png(fig, dpi)


def juggle_png(runs, heights, next_heights, fp, title: str = "", dpi: int = 100) -> bytes:
    """``rebo juggle --plot``: transient apexes beside the return map."""
    fig = _figure(10.0, 4.0)
    ax1, ax2 = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    _transient(ax1, runs, fp.apex if fp else None)
    _return_map(ax2, heights, next_heights, fp, runs[0].apexes if runs else None)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    return _png(fig, dpi)


def apex_vs_precompression_png(precompressions, curves, beyond=None, dpi: int = 100) -> bytes:
    """Steady apex against pre-compression, one line per ball.

    ``beyond`` (optional, per ball a boolean array) marks steady bounces that
    compress the spring past its Hookean range with open markers.
    """
    fig = _figure(5.5, 4.0)
    ax = fig.add_subplot()
    pre = np.asarray(precompressions, dtype=float)
    for name, apex in curves.items():
        line, = ax.plot(pre, apex, "o-", ms=3, lw=1.3, label=name)
        if beyond is not None and np.any(beyond[name]):
            mask = np.asarray(beyond[name], dtype=bool)
            ax.plot(pre[mask], np.asarray(apex)[mask], "o", ms=7, mfc="none", color=line.get_color())
    if beyond is not None and any(np.any(v) for v in beyond.values()):
        ax.plot([], [], "o", ms=7, mfc="none", color="0.3", label="beyond Hookean range")
    ax.set_xlabel("pre-compression p_com (mm)")
    ax.set_ylabel("steady apex (mm above paddle rest)")
    ax.legend(fontsize=7, frameon=False)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return _png(fig, dpi)
