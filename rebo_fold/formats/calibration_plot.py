"""The plot of a lab calibration: 1/K of every test against its number of layers, measured and calibrated."""

from __future__ import annotations

from typing import Any


def calibration_png(report: dict[str, Any], dpi: int = 110) -> bytes:
    """Measured (points) and calibrated (crosses, joined per cone angle) compliance 1/K in mm/N against the
    number of layers: the ends are where the lines meet zero layers."""
    import io

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cal = report["calibration"]
    fig, ax = plt.subplots(figsize=(6.0, 4.0), dpi=dpi)
    betas = sorted({r["cone_angle_deg"] for r in cal["tests"]})
    for beta in betas:
        rows = sorted((r for r in cal["tests"] if r["cone_angle_deg"] == beta), key=lambda r: r["n_layers"])
        n = [r["n_layers"] for r in rows]
        line, = ax.plot(n, [1000 / r["calibrated_N_per_m"] for r in rows], "x-", lw=1.0,
                        label=f"{beta:g} deg, calibrated")
        ax.plot(n, [1000 / r["measured_N_per_m"] for r in rows], "o", color=line.get_color(), mfc="none",
                label=f"{beta:g} deg, measured")
    ends = cal["end_compliance_mm_per_N"]
    if "ends" in cal["fitted"]:
        ax.axhline(ends, color="0.4", ls=":", lw=1.0, label=f"ends: {ends:.3g} mm/N")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.set_xlabel("layers")
    ax.set_ylabel("compliance 1/K (mm/N)")
    ax.set_title(f"rebo calibrate: E = {cal['E_MPa']:.0f} MPa, rms residual {cal['rms_relative_residual']:.1%}",
                 fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", bbox_inches="tight", metadata={"Software": "rebo_fold"})
    plt.close(fig)
    return buf.getvalue()
