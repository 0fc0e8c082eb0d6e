"""Text for the terminal: tables of reports and measurements, a small force-stroke plot."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..stiffness.curve import ForceStrokeCurve


def format_report(report: dict[str, Any]) -> str:
    """A two- or three-column text table of a design report."""
    names = ["outer", "inner"] if report["kind"] == "double" else ["single"]
    cols = [report[n] for n in names]
    lines = [f"{'quantity':<24}" + "".join(f"{n:>14}" for n in names)]

    def row(label: str, values: list[Any]) -> None:
        cells = "".join(f"{v:>14.4f}" if isinstance(v, float) else f"{v!s:>14}" for v in values)
        lines.append(f"{label:<24}{cells}")

    for key in cols[0]["spec"]:
        row(key, [c["spec"][key] for c in cols])
    lines.append("")
    for key in cols[0]["derived"]:
        row(key, [c["derived"][key] for c in cols])
    lines.append("")
    classes = sorted({k for c in cols for k in c["fold_angles_deg"]})
    for key in classes:
        row(f"fold {key} [deg]", [",".join(f"{a:g}" for a in c["fold_angles_deg"].get(key, [])) or "-"
                                  for c in cols])
    if report["kind"] == "double":
        lines.append("")
        row("nesting clearance_mm", [report["nesting"]["clearance_mm"], ""])
        row("nesting required_mm", [report["nesting"]["required_mm"], ""])
    lines.append("")
    lines.append(cols[0]["printed_side"])
    for n, c in zip(names, cols):
        lines.extend(f"warning ({n}): {w}" for w in c["warnings"])
    return "\n".join(lines)


def format_measurements(m: dict[str, Any]) -> str:
    lines = [f"{m['part']}:"]
    for key, value in m.items():
        if key == "part":
            continue
        text = f"{value:.4g}" if isinstance(value, float) else str(value)
        lines.append(f"  {key:<26}{text}")
    return "\n".join(lines)


def ascii_plot(curve: ForceStrokeCurve, width: int = 56, height: int = 12) -> str:
    """A small text plot of force against stroke for the terminal."""
    x = np.linspace(0.0, curve.solid_stroke * 1.01, width)
    f = curve.force(x)
    top = 2.5 * float(curve.force(curve.usable_stroke))
    rows = np.clip(np.round(f / top * (height - 1)).astype(int), 0, height)
    grid = [[" "] * width for _ in range(height)]
    for col, row in enumerate(rows):
        if row < height:
            grid[height - 1 - row][col] = "*"
        else:
            grid[0][col] = "^"          # off the top: the solid wall
    ucol = round(curve.usable_stroke / x[-1] * (width - 1))
    for r in range(height):
        if grid[r][ucol] == " ":
            grid[r][ucol] = ":"
    lines = [f"{top * (height - 1 - r) / (height - 1):7.1f} N |" + "".join(g) for r, g in enumerate(grid)]
    lines.append(" " * 10 + "+" + "-" * width)
    lines.append(" " * 10 + f"0{'stroke (mm)':^{width - 12}}{x[-1]:.1f}")
    lines.append(" " * 10 + f"':' usable stroke {curve.usable_stroke:.1f} mm, '^' solid stack beyond the plot")
    return "\n".join(lines)
